// Short hatching (thesis 6.7): placement on a jittered grid by the tone rule (6.7.1), orientation, length and
// taper (6.7.2 and beyond), exact clipping to the label's region polygon through a bucketed edge grid.
#include "npr/hatching.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/checks.h"
#include "core/error.h"
#include "core/rng.h"
#include "npr/placement_checks.h"
#include "npr/silhouette.h"

namespace siv {

namespace {

using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

// The light at a point's pixel, NaN read as fully lit (no strokes).
double light_at(const LightMap& light, int x, int y) {
  const float i = light.blurred(x, y);
  return std::isnan(i) ? 1.0 : std::clamp(static_cast<double>(i), 0.0, 1.0);
}

// The unit world normal bilinearly interpolated at p from the pixel centres around it that have `label`;
// zero when none has a usable normal.
V3 normal_at(const GBuffers& g, std::uint8_t label, const V2& p) {
  const double u = p.x() - 0.5, v = p.y() - 0.5;
  const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
  const double fx = u - x0, fy = v - y0;
  V3 sum = V3::Zero();
  for (int dy = 0; dy <= 1; ++dy)
    for (int dx = 0; dx <= 1; ++dx) {
      const int x = x0 + dx, y = y0 + dy;
      if (!g.label.contains(x, y) || g.label(x, y) != label) continue;
      const double w = (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy);
      sum += w * g.normal(x, y).cast<double>();
    }
  const double n = sum.norm();
  return n > 1e-12 ? V3(sum / n) : V3::Zero();
}

// A unit image direction at angle_deg anticlockwise on the page (image y points down).
V2 direction_from_angle(double angle_deg) {
  const double a = angle_deg * kPi / 180.0;
  return {std::cos(a), -std::sin(a)};
}

// The foreshortening of image direction d over a surface with camera-space unit normal n: the projected
// length of the surface tangent whose image is d, per unit of its true length (orthographic).
double foreshortening(const V2& d, const V3& n_camera) {
  if (std::abs(n_camera.z()) < 1e-9) return 0;
  const double tz = -(d.x() * n_camera.x() + d.y() * n_camera.y()) / n_camera.z();
  return 1.0 / std::sqrt(1.0 + tz * tz);
}

}  // namespace

CurvatureDirection principal_direction(const GBuffers& g, const Camera& camera, std::uint8_t label, int x, int y,
                                       int radius_px) {
  CurvatureDirection out;
  if (!g.label.contains(x, y) || g.label(x, y) != label) return out;
  const V3 p0 = g.world_mm(x, y).cast<double>(), n0 = g.normal(x, y).cast<double>();
  if (!p0.allFinite() || n0.norm() < 0.5) return out;
  // An orthonormal tangent basis (e1, e2) at the centre pixel.
  const V3 n = n0.normalized();
  const V3 e1 = (std::abs(n.x()) < 0.9 ? V3::UnitX() : V3::UnitY()).cross(n).normalized();
  const V3 e2 = n.cross(e1);
  Eigen::Matrix2d aa = Eigen::Matrix2d::Zero(), ba = Eigen::Matrix2d::Zero();
  int count = 0;
  for (int dy = -radius_px; dy <= radius_px; ++dy)
    for (int dx = -radius_px; dx <= radius_px; ++dx) {
      const int u = x + dx, v = y + dy;
      if ((dx == 0 && dy == 0) || !g.label.contains(u, v) || g.label(u, v) != label) continue;
      const V3 pq = g.world_mm(u, v).cast<double>(), nq = g.normal(u, v).cast<double>();
      if (!pq.allFinite() || nq.norm() < 0.5) continue;
      const Eigen::Vector2d a(e1.dot(pq - p0), e2.dot(pq - p0));
      const Eigen::Vector2d b(e1.dot(nq - n0), e2.dot(nq - n0));
      aa += a * a.transpose();
      ba += b * a.transpose();
      ++count;
    }
  if (count < 3 || std::abs(aa.determinant()) < 1e-12 * std::max(1.0, aa.squaredNorm())) return out;
  Eigen::Matrix2d s = ba * aa.inverse();
  s = 0.5 * (s + s.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(s);
  const double k0 = eig.eigenvalues()(0), k1 = eig.eigenvalues()(1);
  const int big = std::abs(k1) >= std::abs(k0) ? 1 : 0;
  out.k_max_per_mm = big ? k1 : k0;
  out.k_min_per_mm = big ? k0 : k1;
  if (std::max(std::abs(k0), std::abs(k1)) < 1e-6 || std::abs(k1 - k0) < 0.05 * (std::abs(k0) + std::abs(k1)))
    return out;
  const Eigen::Vector2d v = eig.eigenvectors().col(big);
  const V3 d_world = (v.x() * e1 + v.y() * e2).normalized();
  out.direction_camera = camera.world_from_camera.conjugate() * d_world;
  out.is_defined = true;
  return out;
}

// The tone.

HatchingTone hatching_tone(const HatchingParams& p, double light) {
  if (!p.tone_curve) {
    const double l = std::isnan(light) ? 1.0 : std::clamp(light, 0.0, 1.0);
    const double keep = p.tone_high > p.tone_low ? std::clamp((p.tone_high - l) / (p.tone_high - p.tone_low), 0.0, 1.0)
                                                 : (l <= p.tone_low ? 1.0 : 0.0);
    return {keep, 1.0};
  }
  constexpr double kMmPerPt = 25.4 / 72, kMaxWidthFactor = 3;
  const double stroke_mm2 = p.length_mm * p.width_pt * kMmPerPt * (1 - p.taper * (1 - p.taper_end_width));
  const double full = stroke_mm2 / (p.spacing_mm * p.spacing_mm);  // area fraction of every point kept
  const double needed = overlapping_area_for_ink(tone_ink(*p.tone_curve, light));
  if (needed <= full) return {needed / full, 1.0};
  return {1.0, std::min(kMaxWidthFactor, needed / full)};
}

// The layer.

Layer hatching_layer(const GBuffers& g, const Camera& camera, const LightMap& light, std::uint8_t label,
                     const HatchingParams& p, double page_mm_per_px, std::string name) {
  check_hatching_params(p);
  check_placement_inputs(g, light, label, page_mm_per_px, "hatching_layer", "hatching");
  const int w = g.width(), h = g.height();
  Layer layer;
  layer.name = std::move(name);
  const auto labels = g.label.pixels();
  if (std::find(labels.begin(), labels.end(), label) == labels.end()) return layer;

  const double spacing_px = p.spacing_mm / page_mm_per_px, length_px = p.length_mm / page_mm_per_px;
  check_grid_size(w, h, p.spacing_mm, spacing_px, "hatching.spacing_mm");
  const double nx = std::ceil(w / spacing_px), ny = std::ceil(h / spacing_px);
  const LabelRegion region(g, label, std::clamp(0.5 * length_px, 2.0, 64.0));
  if (region.is_empty()) return layer;
  const Eigen::Quaterniond camera_from_world = camera.world_from_camera.conjugate();
  const V2 static_a = direction_from_angle(p.angle_a_deg), static_b = direction_from_angle(p.angle_b_deg);
  const int curvature_radius_px = static_cast<int>(std::clamp(std::lround(0.2 * length_px), 2L, 5L));

  Pcg32 rng = derive_stream(p.seed, kHatchingStage, label);
  std::size_t kept = 0;
  for (int j = 0; j < static_cast<int>(ny); ++j)
    for (int i = 0; i < static_cast<int>(nx); ++i) {
      // Placement: jitter, label, tone rule (every point draws three numbers, kept or not).
      const double jx = rng.normal(), jy = rng.normal(), u = rng.uniform();
      const V2 c((i + 0.5 + p.jitter * jx) * spacing_px, (j + 0.5 + p.jitter * jy) * spacing_px);
      if (!region.contains(c)) continue;
      const int px = static_cast<int>(std::floor(c.x())), py = static_cast<int>(std::floor(c.y()));
      // Without a tone curve the thesis's rule: kept where the light is at most s ~ U[tone_low, tone_high].
      double width_pt = p.width_pt;
      if (p.tone_curve) {
        const HatchingTone tone = hatching_tone(p, light_at(light, px, py));
        if (u >= tone.keep) continue;
        width_pt *= tone.width_factor;
      } else if (light_at(light, px, py) > p.tone_low + (p.tone_high - p.tone_low) * u) {
        continue;
      }

      // Orientation.
      const V3 n_world = normal_at(g, label, c);
      const V3 n_camera = n_world.isZero() ? V3(0, 0, -1) : V3(camera_from_world * n_world);
      const bool crossed = light_at(light, px, py) < p.cross_below || p.cross_below >= 1;
      V2 d = crossed && kept % 2 == 1 ? static_b : static_a;
      if (p.orientation != HatchOrientation::Static) {
        const V2 along_normal(n_camera.x(), n_camera.y());
        if (along_normal.norm() > 1e-3) d = along_normal.normalized();
        else d = static_a;
        if (p.orientation == HatchOrientation::Curvature) {
          const CurvatureDirection k = principal_direction(g, camera, label, px, py, curvature_radius_px);
          const V2 along_k(k.direction_camera.x(), k.direction_camera.y());
          if (k.is_defined && along_k.norm() > 1e-3) d = along_k.normalized();
        }
      }
      ++kept;

      // Length, clipping to the region, taper.
      double half = 0.5 * length_px;
      if (p.foreshorten) half *= std::max(p.foreshorten_min, foreshortening(d, n_camera));
      const V2 hv = half * d;
      const auto [t_lo, t_hi] = region.clip(c, hv);
      const V2 a = c + t_lo * hv, b = c + t_hi * hv;
      if ((b - a).norm() < 1e-6) continue;
      Stroke st;
      st.kind = CurveKind::Polyline;
      const double end_width = width_pt * p.taper_end_width;
      if (p.taper == 0) {
        st.nodes = {{a, width_pt, p.shade}, {b, width_pt, p.shade}};
      } else if (p.taper >= 0.5) {
        st.nodes = {{a, end_width, p.shade}, {0.5 * (a + b), width_pt, p.shade}, {b, end_width, p.shade}};
      } else {
        st.nodes = {{a, end_width, p.shade},
                    {a + p.taper * (b - a), width_pt, p.shade},
                    {b - p.taper * (b - a), width_pt, p.shade},
                    {b, end_width, p.shade}};
      }
      layer.strokes.push_back(std::move(st));
    }
  return layer;
}

// Parameter checks.

void check_hatching_params(const HatchingParams& p, const std::filesystem::path& file, const std::string& where) {
  require_above(p.spacing_mm, 0, 1000, file, where + ".spacing_mm");
  require_in(p.jitter, 0, 2, file, where + ".jitter");
  require_in(p.tone_high, 0, 1, file, where + ".tone_high");
  require_in(p.tone_low, 0, 1, file, where + ".tone_low");
  if (p.tone_low > p.tone_high) throw InputError(file, where + ".tone_low", "must not exceed tone_high");
  require_above(p.length_mm, 0, 1000, file, where + ".length_mm");
  require_above(p.width_pt, 0, 50, file, where + ".width_pt");
  require_in(p.shade, 0, 1, file, where + ".shade");
  require_in(p.angle_a_deg, -360, 360, file, where + ".angle_a_deg");
  require_in(p.angle_b_deg, -360, 360, file, where + ".angle_b_deg");
  require_in(p.foreshorten_min, 0, 1, file, where + ".foreshorten_min");
  require_in(p.taper, 0, 0.5, file, where + ".taper");
  require_above(p.taper_end_width, 0, 1, file, where + ".taper_end_width");
  require_in(p.cross_below, 0, 1, file, where + ".cross_below");
  if (p.tone_curve) check_tone_curve(*p.tone_curve, file, where + ".tone_curve");
  switch (p.orientation) {
    case HatchOrientation::Static:
    case HatchOrientation::Normal:
    case HatchOrientation::Curvature:
      break;
    default:
      throw InputError(file, where + ".orientation", "must be static, normal or curvature");
  }
}

}  // namespace siv
