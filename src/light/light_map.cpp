// The light map (thesis 6.3): Phong lighting of the G-buffer hits by one white key light at infinity (equation
// 6.1) with our wrap term and fill light, and the separable, mask-normalised Gaussian blur of it (6.3.2,
// equation 6.4), optionally restricted to connected surfaces (issue 19: no halos across occlusions).
#include "light/light_map.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "core/checks.h"
#include "core/error.h"
#include "light/ambient_occlusion.h"
#include "light/row_tiles.h"

namespace siv {

namespace {

constexpr double kPi = 3.14159265358979323846;

using light_detail::for_row_tiles;

// Half of the normalised Gaussian kernel of equation 6.4, taps 0..ceil(3 sigma) (the kernel is symmetric),
// cut at max_radius (taps beyond the image's size never meet a pixel).
std::vector<float> gaussian_half_kernel(double sigma, int max_radius) {
  const int radius = static_cast<int>(std::min<double>(std::ceil(3.0 * sigma), max_radius));
  std::vector<double> g(static_cast<std::size_t>(radius) + 1);
  double sum = 0;
  for (int k = 0; k <= radius; ++k) {
    g[static_cast<std::size_t>(k)] = std::exp(-0.5 * k * k / (sigma * sigma)) / (sigma * std::sqrt(2 * kPi));
    sum += (k == 0 ? 1.0 : 2.0) * g[static_cast<std::size_t>(k)];
  }
  std::vector<float> out(g.size());
  for (std::size_t k = 0; k < g.size(); ++k) out[k] = static_cast<float>(g[k] / sum);
  return out;
}

// One row of the horizontal pass: out[x] = sum_k g_|k| in[x + k] over the taps inside the row.
void convolve_row(std::span<const float> in, std::span<float> out, const std::vector<float>& g) {
  const int width = static_cast<int>(in.size());
  const int radius = static_cast<int>(g.size()) - 1;
  for (int x = 0; x < width; ++x) {
    const int lo = std::max(-radius, -x), hi = std::min(radius, width - 1 - x);
    float sum = 0;
    for (int k = lo; k <= hi; ++k) sum += g[static_cast<std::size_t>(std::abs(k))] * in[static_cast<std::size_t>(x + k)];
    out[static_cast<std::size_t>(x)] = sum;
  }
}

bool same_size(const auto& a, int width, int height) { return a.width() == width && a.height() == height; }

}  // namespace

Eigen::Vector3d light_direction(const Camera& camera, double theta_deg, double phi_deg) {
  const double theta = theta_deg * kPi / 180, phi = phi_deg * kPi / 180;
  // Camera space: x right, y down, z forward. Toward the viewer is -z, the image's left -x, its top -y.
  const Eigen::Vector3d in_plane = std::cos(phi) * Eigen::Vector3d(-1, 0, 0) + std::sin(phi) * Eigen::Vector3d(0, -1, 0);
  const Eigen::Vector3d l_camera = std::cos(theta) * Eigen::Vector3d(0, 0, -1) + std::sin(theta) * in_plane;
  return (camera.world_from_camera.normalized() * l_camera).normalized();
}

LightMap compute_light_map(const GBuffers& gbuffers, const Camera& camera, const LightParams& params) {
  check_light_params(params);
  const int width = gbuffers.width(), height = gbuffers.height();
  if (!same_size(gbuffers.normal, width, height))
    throw Error("compute_light_map: the normal buffer does not have the label buffer's size");
  const bool uses_value = params.value_weight > 0;
  if (uses_value && !same_size(gbuffers.value, width, height))
    throw Error("compute_light_map: the value buffer does not have the label buffer's size");
  const bool is_perspective = camera.projection == Projection::Perspective;
  const bool uses_position = is_perspective && params.specular > 0;
  if (uses_position && !same_size(gbuffers.world_mm, width, height))
    throw Error("compute_light_map: the world position buffer does not have the label buffer's size");

  // The constant vectors: toward the light, the view direction (camera z) and, for perspective, the eye.
  const Eigen::Vector3d l = light_direction(camera, params.theta_deg, params.phi_deg);
  const Eigen::Vector3d l_fill = light_direction(camera, params.fill_theta_deg, params.phi_deg + params.fill_phi_offset_deg);
  const double wrap = params.wrap;
  const Eigen::Vector3d forward = (camera.world_from_camera.normalized() * Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d eye_mm = camera.centre_mm - forward * camera.distance_mm;

  // The hits' value range, for V = (1 - w) + w * normalised value.
  double value_lo = std::numeric_limits<double>::infinity(), value_hi = -value_lo;
  if (uses_value) {
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        if (!gbuffers.is_hit(x, y) || !std::isfinite(gbuffers.value(x, y))) continue;
        value_lo = std::min(value_lo, static_cast<double>(gbuffers.value(x, y)));
        value_hi = std::max(value_hi, static_cast<double>(gbuffers.value(x, y)));
      }
  }
  // A hit without a finite value, or a single value over all hits, counts as the top of the range (V = 1).
  const auto value_factor = [&](int x, int y) {
    if (!uses_value) return 1.0;
    const double v = gbuffers.value(x, y);
    const double t = std::isfinite(v) && value_hi > value_lo ? (v - value_lo) / (value_hi - value_lo) : 1.0;
    return (1 - params.value_weight) + params.value_weight * t;
  };

  // I = V (k_a + k_d max(0, (n.l + w) / (1 + w)) + k_s max(0, r.v)^e + k_f max(0, n.l_f)) with r = 2 (n.l) n - l,
  // the key's mirror direction. The specular term is dropped where n.l <= 0: a surface facing away from the
  // light has no highlight (the plain formula would put one on the dark side, where r.v can be positive).
  LightMap map;
  map.raw = Image<float>(width, height, 0.0f);
  Image<std::uint8_t> hit_mask(width, height, 0);
  for_row_tiles(width, height, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < width; ++x) {
        if (!gbuffers.is_hit(x, y)) continue;
        hit_mask(x, y) = 1;
        const Eigen::Vector3d n_raw = gbuffers.normal(x, y).cast<double>();
        const double n_len = n_raw.norm();
        double intensity = params.ambient;
        if (n_len > 0 && std::isfinite(n_len)) {
          const Eigen::Vector3d n = n_raw / n_len;
          const double n_dot_l = n.dot(l);
          intensity += params.diffuse * std::max(0.0, (n_dot_l + wrap) / (1 + wrap));
          if (params.fill > 0) intensity += params.fill * std::max(0.0, n.dot(l_fill));
          if (n_dot_l > 0) {
            if (params.specular > 0) {
              Eigen::Vector3d v = -forward;
              if (uses_position) {
                const Eigen::Vector3d to_eye = eye_mm - gbuffers.world_mm(x, y).cast<double>();
                const double d = to_eye.norm();
                if (d > 0 && std::isfinite(d)) v = to_eye / d;
              }
              const Eigen::Vector3d r = 2 * n_dot_l * n - l;
              const double r_dot_v = std::max(0.0, r.dot(v));
              intensity += params.specular * std::pow(r_dot_v, params.specular_exponent);
            }
          }
        }
        map.raw(x, y) = static_cast<float>(std::clamp(value_factor(x, y) * intensity, 0.0, 1.0));
      }
  });
  // Ambient occlusion darkens the crevices before the blur smooths the light.
  if (params.ao_strength > 0) {
    const Image<float> occlusion = ambient_occlusion(gbuffers, camera, params.ao_radius_px);
    map.ao = Image<float>(width, height, 0.0f);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        if (!hit_mask(x, y)) continue;
        const float factor = static_cast<float>(1 - params.ao_strength * occlusion(x, y));
        map.ao(x, y) = factor;
        map.raw(x, y) *= factor;
      }
  }
  map.blurred = params.blur_stops_at_edges
                    ? edge_aware_blur(map.raw, params.blur_sigma_px, gbuffers, surface_links(gbuffers, camera))
                    : gaussian_blur(map.raw, params.blur_sigma_px, &hit_mask);
  return map;
}

LightParams illustrators_light() {
  LightParams p;
  p.wrap = 0.15;
  p.fill = 0.2;
  p.blur_stops_at_edges = true;
  return p;
}

SurfaceLinks surface_links(const GBuffers& g, const Camera& camera) {
  const int width = g.width(), height = g.height();
  if (!same_size(g.normal, width, height) || !same_size(g.depth_mm, width, height))
    throw Error("surface_links: the normal or depth buffer does not have the label buffer's size");
  // The tolerances of the doc comment: a depth step of 2 px plus twice the slope the normals predict, the
  // slope capped where the normal is within 3 degrees of edge-on, and normals within 60 degrees.
  constexpr double kStepFloorPx = 2, kSlopeSlack = 2, kMinNormalZ = 0.05, kMinCos = 0.5;
  const double px_mm = mm_per_px(camera);
  const Eigen::Matrix3f camera_from_world = camera.world_from_camera.normalized().toRotationMatrix().transpose().cast<float>();

  // Unit camera-space normals (zero where missing or not finite).
  Image<Eigen::Vector3f> n_cam(width, height, Eigen::Vector3f::Zero());
  for_row_tiles(width, height, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < width; ++x) {
        if (!g.is_hit(x, y)) continue;
        const Eigen::Vector3f n = g.normal(x, y);
        const float len = n.norm();
        if (len > 0 && std::isfinite(len)) n_cam(x, y) = camera_from_world * (n / len);
      }
  });
  const auto linked = [&](int xa, int ya, int xb, int yb, int axis) {
    if (!g.is_hit(xa, ya) || !g.is_hit(xb, yb) || g.label(xa, ya) != g.label(xb, yb)) return false;
    const Eigen::Vector3f &na = n_cam(xa, ya), &nb = n_cam(xb, yb);
    if (na.isZero() || nb.isZero() || na.dot(nb) < kMinCos) return false;
    const double da = g.depth_mm(xa, ya), db = g.depth_mm(xb, yb);
    if (!std::isfinite(da) || !std::isfinite(db)) return false;
    const auto slope = [&](const Eigen::Vector3f& n) {
      return std::abs(n[axis]) / std::max<double>(std::abs(n.z()), kMinNormalZ);
    };
    return std::abs(da - db) <= (kStepFloorPx + kSlopeSlack * std::min(slope(na), slope(nb))) * px_mm;
  };
  SurfaceLinks links{Image<std::uint8_t>(width, height, 0), Image<std::uint8_t>(width, height, 0)};
  for_row_tiles(width, height, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < width; ++x) {
        if (x + 1 < width) links.right(x, y) = linked(x, y, x + 1, y, 0) ? 1 : 0;
        if (y + 1 < height) links.down(x, y) = linked(x, y, x, y + 1, 1) ? 1 : 0;
      }
  });
  return links;
}

Image<float> edge_aware_blur(const Image<float>& image, double sigma_px, const GBuffers& g, const SurfaceLinks& links) {
  if (!std::isfinite(sigma_px) || sigma_px < 0)
    throw Error("edge_aware_blur: sigma_px must be a finite number >= 0, not " + std::to_string(sigma_px));
  const int width = image.width(), height = image.height();
  if (!same_size(g.label, width, height) || !same_size(links.right, width, height) ||
      !same_size(links.down, width, height))
    throw Error("edge_aware_blur: the image is " + std::to_string(width) + " x " + std::to_string(height) +
                ", the G-buffers or links are not");
  Image<float> out(width, height, 0.0f);
  if (sigma_px == 0) {
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        if (g.is_hit(x, y)) out(x, y) = image(x, y);
    return out;
  }
  const std::vector<float> g_half = gaussian_half_kernel(sigma_px, std::max(width, height));
  const int radius = static_cast<int>(g_half.size()) - 1;
  const auto tap = [&](int k) { return g_half[static_cast<std::size_t>(std::abs(k))]; };
  // The joint bilateral weight on the normals: exp(-(1 - n_a . n_b) / s^2) ~ exp(-angle^2 / (2 s^2)), s the
  // normal sigma of the doc comment (20 degrees, in radians). Unit normals; a missing one weighs 1.
  constexpr double kNormalSigmaRad = 20 * kPi / 180;
  constexpr float kInvS2 = static_cast<float>(1 / (kNormalSigmaRad * kNormalSigmaRad));
  Image<Eigen::Vector3f> unit(width, height, Eigen::Vector3f::Zero());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const Eigen::Vector3f n = g.normal(x, y);
      const float len = n.norm();
      if (g.is_hit(x, y) && len > 0 && std::isfinite(len)) unit(x, y) = n / len;
    }
  const auto range = [&](int xa, int ya, int xb, int yb) {
    const Eigen::Vector3f &a = unit(xa, ya), &b = unit(xb, yb);
    if (a.isZero() || b.isZero()) return 1.0f;
    return std::exp(-(1.0f - a.dot(b)) * kInvS2);
  };

  // Horizontal pass: each row falls into runs of linked pixels; a pixel sums the taps of its own run.
  Image<float> horizontal(width, height, 0.0f);
  for_row_tiles(width, height, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      int start = 0;
      for (int x = 0; x < width; ++x) {
        if (x > 0 && !links.right(x - 1, y)) start = x;
        if (!g.is_hit(x, y)) continue;
        int end = x;
        while (end + 1 < width && end - x < radius && links.right(end, y)) ++end;
        const int lo = std::max(-radius, start - x), hi = end - x;
        float num = 0, den = 0;
        for (int k = lo; k <= hi; ++k) {
          const float w = tap(k) * range(x, y, x + k, y);
          num += w * image(x + k, y);
          den += w;
        }
        horizontal(x, y) = num / den;
      }
    }
  });

  // Vertical pass on the horizontal result: the run's extent up and down from each pixel, capped at the
  // radius, swept a row at a time.
  Image<std::int16_t> up(width, height, 0), down(width, height, 0);
  for (int y = 1; y < height; ++y)
    for (int x = 0; x < width; ++x)
      up(x, y) = links.down(x, y - 1) ? static_cast<std::int16_t>(std::min(radius, up(x, y - 1) + 1)) : 0;
  for (int y = height - 2; y >= 0; --y)
    for (int x = 0; x < width; ++x)
      down(x, y) = links.down(x, y) ? static_cast<std::int16_t>(std::min(radius, down(x, y + 1) + 1)) : 0;
  for_row_tiles(width, height, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < width; ++x) {
        if (!g.is_hit(x, y)) continue;
        float num = 0, den = 0;
        for (int k = -up(x, y); k <= down(x, y); ++k) {
          const float w = tap(k) * range(x, y, x, y + k);
          num += w * horizontal(x, y + k);
          den += w;
        }
        out(x, y) = num / den;
      }
  });
  return out;
}

Image<float> gaussian_blur(const Image<float>& image, double sigma_px, const Image<std::uint8_t>* mask) {
  if (!std::isfinite(sigma_px) || sigma_px < 0)
    throw Error("gaussian_blur: sigma_px must be a finite number >= 0, not " + std::to_string(sigma_px));
  const int width = image.width(), height = image.height();
  if (mask && !same_size(*mask, width, height))
    throw Error("gaussian_blur: the mask is " + std::to_string(mask->width()) + " x " + std::to_string(mask->height()) +
                ", the image " + std::to_string(width) + " x " + std::to_string(height));
  const auto is_in = [&](int x, int y) { return !mask || (*mask)(x, y) != 0; };

  if (sigma_px == 0) {
    Image<float> out = image;
    if (mask)
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
          if (!is_in(x, y)) out(x, y) = 0;
    return out;
  }

  // Normalised convolution: blurred = G * (m f) / G * m, with m the mask (1 everywhere without one) and
  // pixels beyond the image's edge counted as m = 0, so the weights are renormalised there too. G is
  // separable, so numerator and denominator are each a horizontal then a vertical pass, and the quotient is
  // exactly the 2D normalised convolution.
  const std::vector<float> g = gaussian_half_kernel(sigma_px, std::max(width, height));
  const int radius = static_cast<int>(g.size()) - 1;
  Image<float> num(width, height), den(width, height);

  // Horizontal pass
  for_row_tiles(width, height, [&](int y0, int y1) {
    std::vector<float> mf(static_cast<std::size_t>(width)), m(static_cast<std::size_t>(width));
    for (int y = y0; y < y1; ++y) {
      const auto in = image.row(y);
      for (int x = 0; x < width; ++x) {
        const bool inside = is_in(x, y);
        m[static_cast<std::size_t>(x)] = inside ? 1.0f : 0.0f;
        mf[static_cast<std::size_t>(x)] = inside ? in[static_cast<std::size_t>(x)] : 0.0f;
      }
      convolve_row(mf, num.row(y), g);
      convolve_row(m, den.row(y), g);
    }
  });

  // Vertical pass, a whole row at a time, and the quotient
  Image<float> out(width, height, 0.0f);
  for_row_tiles(width, height, [&](int y0, int y1) {
    std::vector<float> n_acc(static_cast<std::size_t>(width)), d_acc(static_cast<std::size_t>(width));
    for (int y = y0; y < y1; ++y) {
      std::fill(n_acc.begin(), n_acc.end(), 0.0f);
      std::fill(d_acc.begin(), d_acc.end(), 0.0f);
      const int lo = std::max(-radius, -y), hi = std::min(radius, height - 1 - y);
      for (int k = lo; k <= hi; ++k) {
        const float w = g[static_cast<std::size_t>(std::abs(k))];
        const auto n_row = num.row(y + k), d_row = den.row(y + k);
        for (int x = 0; x < width; ++x) {
          n_acc[static_cast<std::size_t>(x)] += w * n_row[static_cast<std::size_t>(x)];
          d_acc[static_cast<std::size_t>(x)] += w * d_row[static_cast<std::size_t>(x)];
        }
      }
      const auto out_row = out.row(y);
      for (int x = 0; x < width; ++x)
        if (is_in(x, y)) out_row[static_cast<std::size_t>(x)] = n_acc[static_cast<std::size_t>(x)] / d_acc[static_cast<std::size_t>(x)];
    }
  });
  return out;
}

void check_light_params(const LightParams& p, const std::filesystem::path& file, const std::string& where) {
  require_in(p.theta_deg, 0, 180, file, where + ".theta_deg");
  require_in(p.phi_deg, -360, 360, file, where + ".phi_deg");
  require_in(p.ambient, 0, 10, file, where + ".ambient");
  require_in(p.diffuse, 0, 10, file, where + ".diffuse");
  require_in(p.specular, 0, 10, file, where + ".specular");
  require_in(p.specular_exponent, 1, 1000, file, where + ".specular_exponent");
  require_in(p.value_weight, 0, 1, file, where + ".value_weight");
  require_in(p.blur_sigma_px, 0, 64, file, where + ".blur_sigma_px");
  require_in(p.wrap, 0, 1, file, where + ".wrap");
  require_in(p.fill, 0, 10, file, where + ".fill");
  require_in(p.fill_theta_deg, 0, 180, file, where + ".fill_theta_deg");
  require_in(p.fill_phi_offset_deg, -360, 360, file, where + ".fill_phi_offset_deg");
  require_in(p.ao_strength, 0, 1, file, where + ".ao_strength");
  require_in(p.ao_radius_px, 0, 512, file, where + ".ao_radius_px");
}

}  // namespace siv
