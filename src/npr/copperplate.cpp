// Copper-plate lines (thesis 6.6): the level field of a plane family, its integer contours in one
// marching-squares pass (and the one-plane-at-a-time reference), tone and depth cuts, fitting and line styles.
#include "npr/copperplate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/checks.h"
#include "core/error.h"
#include "core/rng.h"
#include "lines/bezier_fit.h"
#include "lines/waviness.h"
#include "npr/label_region.h"

namespace siv {
namespace {

using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kJumpRatio = 2.5;          // an occlusion's depth step against its neighbours' (depth_jump_px)
constexpr double kMinSlope = 0.1;           // page mode: |grad h| floor, in mm per px of the camera
constexpr double kMinEdgeFraction = 1e-6;   // crossings are kept this far off the samples (as silhouette.cpp)
constexpr double kExtendPx = 2.0;           // open ends reach at most this far to the region outline
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

double radians(double deg) { return deg * kPi / 180.0; }

// Edge ids over the pixel-centre grid of the field: horizontal edges (x, y)-(x + 1, y) first, then vertical
// edges (x, y)-(x, y + 1).
struct EdgeGrid {
  int w, h;
  std::size_t horizontal_count() const { return static_cast<std::size_t>(w - 1) * static_cast<std::size_t>(h); }
  std::size_t count() const { return horizontal_count() + static_cast<std::size_t>(w) * static_cast<std::size_t>(h - 1); }
  std::size_t horizontal(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(w - 1) + static_cast<std::size_t>(x);
  }
  std::size_t vertical(int x, int y) const {
    return horizontal_count() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
  }
  // The edge's two pixels (a first) and whether it is joined in the field.
  void ends(std::size_t id, int& ax, int& ay, int& bx, int& by) const {
    if (id < horizontal_count()) {
      ax = static_cast<int>(id % static_cast<std::size_t>(w - 1));
      ay = static_cast<int>(id / static_cast<std::size_t>(w - 1));
      bx = ax + 1, by = ay;
    } else {
      const std::size_t k = id - horizontal_count();
      ax = static_cast<int>(k % static_cast<std::size_t>(w));
      ay = static_cast<int>(k / static_cast<std::size_t>(w));
      bx = ax, by = ay + 1;
    }
  }
};

bool is_joined(const LevelField& field, const EdgeGrid& grid, std::size_t id) {
  int ax, ay, bx, by;
  grid.ends(id, ax, ay, bx, by);
  return (field.joins(ax, ay) & (id < grid.horizontal_count() ? kJoinRight : kJoinDown)) != 0;
}

// The crossing of level k on edge id, image px, by linear interpolation between the two samples (which lie on
// opposite sides of k). Both extractors call this, so their vertices agree bit for bit.
V2 crossing_point(const LevelField& field, const EdgeGrid& grid, std::size_t id, long long k, double offset) {
  int ax, ay, bx, by;
  grid.ends(id, ax, ay, bx, by);
  const double va = field.f(ax, ay) - offset, vb = field.f(bx, by) - offset;
  const double t = std::clamp((static_cast<double>(k) - va) / (vb - va), kMinEdgeFraction, 1 - kMinEdgeFraction);
  return {ax + 0.5 + t * (bx - ax), ay + 0.5 + t * (by - ay)};
}

// The levels an edge with samples a and b crosses: the integers k with exactly one sample >= k, i.e.
// min < k <= max: first = floor(min) + 1, count = floor(max) - floor(min).
struct LevelRange {
  long long first = 0, count = 0;
};
LevelRange crossed_levels(double a, double b) {
  const double lo = std::floor(std::min(a, b)), hi = std::floor(std::max(a, b));
  return {static_cast<long long>(lo) + 1, static_cast<long long>(hi - lo)};
}

// The cell whose top-left sample is (x, y): its four edge ids in the cycle top, right, bottom, left (edge i runs
// from corner i to corner i + 1 of top-left, top-right, bottom-right, bottom-left), its samples, and whether all
// four edges are joined.
struct Cell {
  std::size_t edge[4];
  double v[4];
};
bool cell_at(const LevelField& field, const EdgeGrid& grid, int x, int y, double offset, Cell& c) {
  const std::uint8_t j00 = field.joins(x, y), j10 = field.joins(x + 1, y), j01 = field.joins(x, y + 1);
  if (!(j00 & kJoinRight) || !(j00 & kJoinDown) || !(j10 & kJoinDown) || !(j01 & kJoinRight)) return false;
  c.edge[0] = grid.horizontal(x, y);
  c.edge[1] = grid.vertical(x + 1, y);
  c.edge[2] = grid.horizontal(x, y + 1);
  c.edge[3] = grid.vertical(x, y);
  c.v[0] = field.f(x, y) - offset;
  c.v[1] = field.f(x + 1, y) - offset;
  c.v[2] = field.f(x + 1, y + 1) - offset;
  c.v[3] = field.f(x, y + 1) - offset;
  return true;
}

// The directed segments of level k in a cell, as emit(entry edge slot, exit edge slot): from the edge where the
// cycle enters the side >= k to the edge where it leaves (the rule of level_set_region, saddles by the mean).
template <class Emit>
void level_segments(const Cell& c, long long k, Emit&& emit) {
  const double level = static_cast<double>(k);
  bool in[4];
  int n_in = 0;
  for (int i = 0; i < 4; ++i) n_in += (in[i] = c.v[i] >= level) ? 1 : 0;
  if (n_in == 0 || n_in == 4) return;
  const bool saddle = in[0] == in[2] && in[1] == in[3];
  const bool centre_inside = 0.25 * (c.v[0] + c.v[1] + c.v[2] + c.v[3]) >= level;
  for (int i = 0; i < 4; ++i) {
    if (in[i] || !in[(i + 1) % 4]) continue;
    int exit = -1;
    if (saddle) {
      exit = centre_inside ? (i + 3) % 4 : (i + 1) % 4;
    } else {
      for (int e = 1; e < 4 && exit < 0; ++e) {
        const int j = (i + e) % 4;
        if (in[j] && !in[(j + 1) % 4]) exit = j;
      }
    }
    emit(i, exit);
  }
}

// A traced chain with its sort key.
struct Traced {
  long long level;
  std::size_t first_edge;
  EdgeChain chain;
};

std::vector<EdgeChain> sorted_chains(std::vector<Traced> traced) {
  std::sort(traced.begin(), traced.end(), [](const Traced& a, const Traced& b) {
    return a.level != b.level ? a.level < b.level : a.first_edge < b.first_edge;
  });
  std::vector<EdgeChain> out;
  out.reserve(traced.size());
  for (Traced& t : traced) out.push_back(std::move(t.chain));
  return out;
}

// Follows `next` from `start` (open: until a crossing without successor; closed: back to start), calling
// point(c) for each crossing and marking it in `used`.
template <class Point>
EdgeChain follow(std::uint32_t start, const std::vector<std::uint32_t>& next, std::vector<std::uint8_t>& used,
                 double level_value, Point&& point) {
  EdgeChain chain;
  std::uint32_t cur = start;
  while (true) {
    chain.points.push_back(point(cur));
    used[cur] = 1;
    const std::uint32_t n = next[cur];
    if (n == kNone) break;
    if (n == start) {
      chain.closed = true;
      break;
    }
    if (used[n]) throw Error("copperplate_chains: internal error, a chain runs into another");
    cur = n;
  }
  chain.strength.assign(chain.points.size(), level_value);
  return chain;
}

bool is_label_pixel(const GBuffers& g, std::uint8_t label, int x, int y) {
  if (g.label(x, y) != label) return false;
  const Eigen::Vector3f& p = g.world_mm(x, y);
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()) && std::isfinite(g.depth_mm(x, y));
}

// Masked bilinear interpolation of `image` at image point p over the label's pixels only (weights renormalised);
// the nearest pixel's value when no label pixel is among the four.
class LabelSampler {
 public:
  LabelSampler(const GBuffers& g, std::uint8_t label) : g_(g), label_(label) {}
  double operator()(const Image<float>& image, const V2& p) const {
    const double fx = p.x() - 0.5, fy = p.y() - 0.5;
    const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
    const double tx = fx - x0, ty = fy - y0;
    double sum = 0, wsum = 0;
    for (int dy = 0; dy <= 1; ++dy)
      for (int dx = 0; dx <= 1; ++dx) {
        const int x = x0 + dx, y = y0 + dy;
        if (!g_.label.contains(x, y) || g_.label(x, y) != label_) continue;
        const double w = (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty);
        sum += w * image(x, y);
        wsum += w;
      }
    if (wsum > 1e-12) return sum / wsum;
    const int x = std::clamp(static_cast<int>(std::floor(p.x())), 0, image.width() - 1);
    const int y = std::clamp(static_cast<int>(std::floor(p.y())), 0, image.height() - 1);
    return image(x, y);
  }

 private:
  const GBuffers& g_;
  std::uint8_t label_;
};

// Pieces of `c` where margin(point) >= 0, each cut at the linearly interpolated zero of the margin between a
// kept and a dropped point. A closed chain kept whole stays closed.
std::vector<EdgeChain> cut_by_margin(const EdgeChain& c, const std::vector<double>& m) {
  const std::size_t n = c.points.size();
  std::vector<EdgeChain> out;
  if (n == 0) return out;
  if (std::all_of(m.begin(), m.end(), [](double v) { return v >= 0; })) return {c};
  // Walk from a dropped point once around (closed) or from the start (open).
  std::size_t start = 0;
  if (c.closed)
    while (m[start] >= 0) ++start;
  const std::size_t steps = c.closed ? n + 1 : n;
  EdgeChain run;
  const auto flush = [&] {
    if (run.points.size() >= 2) out.push_back(run);
    run = {};
  };
  const auto add = [&](const V2& p, double s) {
    run.points.push_back(p);
    run.strength.push_back(s);
  };
  for (std::size_t i = 0; i < steps; ++i) {
    const std::size_t k = (start + i) % n;
    if (i > 0) {
      const std::size_t prev = (start + i - 1) % n;
      const bool was_in = m[prev] >= 0, is_in = m[k] >= 0;
      if (was_in != is_in) {
        const double t = m[prev] / (m[prev] - m[k]);
        const V2 q = c.points[prev] + t * (c.points[k] - c.points[prev]);
        add(q, c.strength[k]);
        if (!is_in) flush();
      }
    }
    if (m[k] >= 0 && !(c.closed && i == steps - 1)) add(c.points[k], c.strength[k]);
  }
  flush();
  return out;
}

// The local gap between consecutive levels of the field, 1 / |grad f| in image px (central differences over
// joined neighbours, one-sided at the ends); a large finite value where f is flat or undefined.
Image<float> level_gap_px(const LevelField& field) {
  constexpr float kFar = 1e6f;
  const int w = field.f.width(), h = field.f.height();
  Image<float> gap(w, h, kFar);
  const auto joined = [&](int x, int y, int dx, int dy) {
    if (dx > 0) return (field.joins(x, y) & kJoinRight) != 0;
    if (dy > 0) return (field.joins(x, y) & kJoinDown) != 0;
    if (dx < 0) return x > 0 && (field.joins(x - 1, y) & kJoinRight) != 0;
    return y > 0 && (field.joins(x, y - 1) & kJoinDown) != 0;
  };
  const auto derivative = [&](int x, int y, int dx, int dy) {
    const bool fwd = joined(x, y, dx, dy), back = joined(x, y, -dx, -dy);
    if (fwd && back) return 0.5 * (field.f(x + dx, y + dy) - field.f(x - dx, y - dy));
    if (fwd) return field.f(x + dx, y + dy) - field.f(x, y);
    if (back) return field.f(x, y) - field.f(x - dx, y - dy);
    return 0.0;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (std::isnan(field.f(x, y))) continue;
      const double slope = std::hypot(derivative(x, y, 1, 0), derivative(x, y, 0, 1));
      if (slope > 1 / static_cast<double>(kFar)) gap(x, y) = static_cast<float>(1 / slope);
    }
  return gap;
}

// 2^(trailing zero bits of k), at most 2^8 (k = 0 counts as 2^8).
double level_rank_factor(long long k) {
  int zeros = 0;
  while (zeros < 8 && (k & 1) == 0) k >>= 1, ++zeros;
  return static_cast<double>(1 << zeros);
}

}  // namespace

bool operator==(const PlaneFamily& a, const PlaneFamily& b) {
  return a.axis == b.axis && a.tilt_deg == b.tilt_deg && a.azimuth_deg == b.azimuth_deg &&
         a.rotation.coeffs() == b.rotation.coeffs();
}

namespace {
void check_family(const PlaneFamily& f, const std::filesystem::path& file, const std::string& where) {
  require_in(f.tilt_deg, -180, 180, file, where + ".tilt_deg");
  require_in(f.azimuth_deg, -360, 360, file, where + ".azimuth_deg");
  const Eigen::Vector4d q = f.rotation.coeffs();
  if (!q.allFinite()) throw InputError(file, where + ".rotation", "must be finite");
  if (std::abs(q.norm() - 1) > 1e-6)
    throw InputError(file, where + ".rotation", "must be a unit quaternion, its length is " + std::to_string(q.norm()));
}
}  // namespace

void check_copperplate_params(const CopperplateParams& p, const std::filesystem::path& file, const std::string& where) {
  check_family(p.family, file, where + ".family");
  require_above(p.spacing_mm, 0, 1000, file, where + ".spacing_mm");
  require_in(p.phase, 0, 1, file, where + ".phase");
  require_in(p.depth_jump_px, 1, 1000, file, where + ".depth_jump_px");
  require_in(p.highlight_cutoff, -1, 1, file, where + ".highlight_cutoff");
  require_in(p.depth_cutoff, 0, 1, file, where + ".depth_cutoff");
  require_in(p.depth_fade, 0, 1, file, where + ".depth_fade");
  require_in(p.half_level_below, 0, 1, file, where + ".half_level_below");
  require_in(p.tone_blur_mm, 0, 10, file, where + ".tone_blur_mm");
  if (p.tone_curve) check_tone_curve(*p.tone_curve, file, where + ".tone_curve");
  require_in(p.min_gap_mm, 0, 100, file, where + ".min_gap_mm");
  require_in(p.cross_below, 0, 1, file, where + ".cross_below");
  if (p.cross_family) check_family(*p.cross_family, file, where + ".cross_family");
  require_in(p.cross_turn_deg, -180, 180, file, where + ".cross_turn_deg");
  require_above(p.fit_tolerance_px, 0, 20, file, where + ".fit_tolerance_px");
  require_in(p.min_length_px, 0, 1000, file, where + ".min_length_px");
  check_outline_params(p.line, file, where + ".line");
}

Eigen::Vector3d plane_normal(const PlaneFamily& f, const Camera& camera) {
  check_family(f, {}, "family");
  const Eigen::Matrix3d world_from_camera = camera.world_from_camera.toRotationMatrix();
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();  // columns a, u, v
  switch (f.axis) {
    case PlaneAxis::X: frame << V3::UnitX(), V3::UnitY(), V3::UnitZ(); break;
    case PlaneAxis::Y: frame << V3::UnitY(), V3::UnitZ(), V3::UnitX(); break;
    case PlaneAxis::Z: frame << V3::UnitZ(), V3::UnitX(), V3::UnitY(); break;
    case PlaneAxis::View: frame << world_from_camera.col(2), world_from_camera.col(0), world_from_camera.col(1); break;
  }
  const V3 a = frame.col(0), u = frame.col(1), v = frame.col(2);
  const double t = radians(f.tilt_deg), s = radians(f.azimuth_deg);
  const V3 n = std::cos(t) * a + std::sin(t) * (std::cos(s) * u + std::sin(s) * v);
  return (f.rotation.normalized() * n).normalized();
}

Eigen::Vector3d plane_normal(const CopperplateParams& p, const Camera& camera) { return plane_normal(p.family, camera); }

Eigen::Vector3d cross_plane_normal(const CopperplateParams& p, const Camera& camera) {
  if (p.cross_family) return plane_normal(*p.cross_family, camera);
  const V3 n = plane_normal(p.family, camera);
  V3 axis = view_direction(camera);
  if (n.cross(axis).norm() < 1e-3) axis = camera.world_from_camera.toRotationMatrix().col(0);
  return (Eigen::AngleAxisd(radians(p.cross_turn_deg), axis) * n).normalized();
}

LevelField copperplate_field(const GBuffers& g, const Camera& camera, std::uint8_t label, const Eigen::Vector3d& n,
                             const CopperplateParams& p, double page_mm_per_px) {
  check_copperplate_params(p);
  if (!(page_mm_per_px > 0) || !std::isfinite(page_mm_per_px))
    throw InputError({}, "page_mm_per_px", "must be positive and finite");
  if (label == 0) throw Error("copperplate_field: label 0 means no hit");
  if (!n.allFinite() || std::abs(n.norm() - 1) > 1e-9) throw Error("copperplate_field: the normal must be unit");
  const int w = g.width(), h = g.height();
  const double mm_px = mm_per_px(camera);
  LevelField field{Image<double>(w, h, std::numeric_limits<double>::quiet_NaN()), Image<std::uint8_t>(w, h, 0)};

  // Plane offsets h = n . p at the label's pixels.
  Image<double> offset(w, h, std::numeric_limits<double>::quiet_NaN());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (is_label_pixel(g, label, x, y)) offset(x, y) = n.dot(g.world_mm(x, y).cast<double>());

  // Joins: both pixels the label's and no occlusion between them (a depth step above the threshold and
  // kJumpRatio times the steps just before and after it along the same axis).
  const double jump_mm = p.depth_jump_px * mm_px;
  const auto step = [&](int x0, int y0, int x1, int y1) {
    if (!g.label.contains(x0, y0) || !g.label.contains(x1, y1) || std::isnan(offset(x0, y0)) || std::isnan(offset(x1, y1)))
      return -1.0;  // no step: missing
    return std::abs(static_cast<double>(g.depth_mm(x1, y1)) - g.depth_mm(x0, y0));
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (std::isnan(offset(x, y))) continue;
      for (int axis = 0; axis < 2; ++axis) {
        const int dx = axis == 0 ? 1 : 0, dy = 1 - dx;
        const double s1 = step(x, y, x + dx, y + dy);
        if (s1 < 0) continue;
        const double around = std::max({0.0, step(x - dx, y - dy, x, y), step(x + dx, y + dy, x + 2 * dx, y + 2 * dy)});
        if (s1 > jump_mm && s1 > kJumpRatio * around) continue;
        field.joins(x, y) |= axis == 0 ? kJoinRight : kJoinDown;
      }
    }

  if (p.spacing_mode == SpacingMode::World) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (!std::isnan(offset(x, y))) field.f(x, y) = offset(x, y) / p.spacing_mm - p.phase;
    return field;
  }

  // Page spacing. |grad h| in world mm per image px by central differences over joined neighbours.
  const auto joined = [&](int x, int y, int dx, int dy) {
    // whether pixel (x, y) is joined to (x + dx, y + dy), dx, dy in {-1, 0, 1} along one axis
    if (dx > 0) return (field.joins(x, y) & kJoinRight) != 0;
    if (dy > 0) return (field.joins(x, y) & kJoinDown) != 0;
    if (dx < 0) return x > 0 && (field.joins(x - 1, y) & kJoinRight) != 0;
    return y > 0 && (field.joins(x, y - 1) & kJoinDown) != 0;
  };
  const auto derivative = [&](int x, int y, int dx, int dy, bool& is_defined) {
    const bool fwd = joined(x, y, dx, dy), back = joined(x, y, -dx, -dy);
    is_defined = fwd || back;
    if (fwd && back) return 0.5 * (offset(x + dx, y + dy) - offset(x - dx, y - dy));
    if (fwd) return offset(x + dx, y + dy) - offset(x, y);
    if (back) return offset(x, y) - offset(x - dx, y - dy);
    return 0.0;
  };
  std::vector<double> offsets, slopes;
  double h_lo = std::numeric_limits<double>::infinity(), h_hi = -h_lo;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double o = offset(x, y);
      if (std::isnan(o)) continue;
      h_lo = std::min(h_lo, o), h_hi = std::max(h_hi, o);
      bool has_x, has_y;
      const double gx = derivative(x, y, 1, 0, has_x), gy = derivative(x, y, 0, 1, has_y);
      if (!has_x && !has_y) continue;
      offsets.push_back(o);
      slopes.push_back(std::max(std::hypot(gx, gy), kMinSlope * mm_px));
    }
  if (!std::isfinite(h_lo)) return field;  // the label is not in the image
  const double spacing_px = p.spacing_mm / page_mm_per_px;
  double median_slope = kMinSlope * mm_px;
  if (!slopes.empty()) {
    std::vector<double> sorted = slopes;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    median_slope = sorted[sorted.size() / 2];
  }
  // Histogram over h: pixel count and slope sum per bin, both Gaussian-smoothed; phi' = N / (D sum g).
  const double sigma_h = 0.25 * spacing_px * median_slope;
  constexpr std::size_t kMaxBins = std::size_t{1} << 20;
  double bin = sigma_h / 4;
  std::size_t bins = static_cast<std::size_t>(std::ceil((h_hi - h_lo) / bin)) + 1;
  if (bins > kMaxBins) bins = kMaxBins, bin = (h_hi - h_lo) / static_cast<double>(kMaxBins - 1);
  std::vector<double> count(bins, 0.0), slope_sum(bins, 0.0);
  const auto bin_of = [&](double o) {
    return std::min(bins - 1, static_cast<std::size_t>(std::max(0.0, std::floor((o - h_lo) / bin))));
  };
  for (std::size_t i = 0; i < offsets.size(); ++i) count[bin_of(offsets[i])] += 1, slope_sum[bin_of(offsets[i])] += slopes[i];
  const double sigma_bins = sigma_h / bin;
  const int radius = static_cast<int>(std::ceil(3 * sigma_bins));
  std::vector<double> kernel(static_cast<std::size_t>(2 * radius + 1));
  for (int k = -radius; k <= radius; ++k)
    kernel[static_cast<std::size_t>(k + radius)] = std::exp(-0.5 * k * k / (sigma_bins * sigma_bins));
  double total_count = 0, total_slope = 0;
  for (std::size_t i = 0; i < bins; ++i) total_count += count[i], total_slope += slope_sum[i];
  const double fallback = total_slope > 0 ? total_count / (spacing_px * total_slope) : 1 / (spacing_px * median_slope);
  std::vector<double> density(bins), cumulative(bins + 1, 0.0);
  for (std::size_t i = 0; i < bins; ++i) {
    double c = 0, s = 0;
    for (int k = -radius; k <= radius; ++k) {
      const long long j = static_cast<long long>(i) + k;
      if (j < 0 || j >= static_cast<long long>(bins)) continue;
      const double wk = kernel[static_cast<std::size_t>(k + radius)];
      c += wk * count[static_cast<std::size_t>(j)], s += wk * slope_sum[static_cast<std::size_t>(j)];
    }
    density[i] = s > 0 ? c / (spacing_px * s) : fallback;  // planes per world mm of h
    cumulative[i + 1] = cumulative[i] + density[i] * bin;
  }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double o = offset(x, y);
      if (std::isnan(o)) continue;
      const std::size_t i = bin_of(o);
      field.f(x, y) = cumulative[i] + density[i] * (o - h_lo - static_cast<double>(i) * bin) - p.phase;
    }
  return field;
}

std::vector<EdgeChain> copperplate_chains(const LevelField& field, double level_offset) {
  const int w = field.f.width(), h = field.f.height();
  if (w < 2 || h < 2) return {};
  const EdgeGrid grid{w, h};

  // The crossings of every joined edge, consecutive per edge: crossing (edge e, level k) is
  // start[e] + k - first level of e.
  const std::size_t edges = grid.count();
  std::vector<std::uint32_t> start(edges + 1, 0);
  std::uint64_t total = 0;
  for (std::size_t e = 0; e < edges; ++e) {
    start[e] = static_cast<std::uint32_t>(total);
    if (!is_joined(field, grid, e)) continue;
    int ax, ay, bx, by;
    grid.ends(e, ax, ay, bx, by);
    total += static_cast<std::uint64_t>(crossed_levels(field.f(ax, ay) - level_offset, field.f(bx, by) - level_offset).count);
    if (total >= kNone) throw Error("copperplate_chains: too many line crossings (lines closer than a pixel?)");
  }
  start[edges] = static_cast<std::uint32_t>(total);
  const auto first_level = [&](std::size_t e) {
    int ax, ay, bx, by;
    grid.ends(e, ax, ay, bx, by);
    return crossed_levels(field.f(ax, ay) - level_offset, field.f(bx, by) - level_offset).first;
  };

  // Marching squares, all levels of each cell at once: link each segment's entry crossing to its exit.
  std::vector<std::uint32_t> next(total, kNone);
  std::vector<std::uint8_t> has_prev(total, 0);
  Cell c;
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x) {
      if (!cell_at(field, grid, x, y, level_offset, c)) continue;
      const double lo = std::min({c.v[0], c.v[1], c.v[2], c.v[3]}), hi = std::max({c.v[0], c.v[1], c.v[2], c.v[3]});
      const LevelRange levels = crossed_levels(lo, hi);
      if (levels.count == 0) continue;
      long long base[4];
      for (int i = 0; i < 4; ++i) {
        const int j = (i + 1) % 4;
        base[i] = static_cast<long long>(start[c.edge[i]]) - crossed_levels(c.v[i], c.v[j]).first;
      }
      for (long long k = levels.first; k < levels.first + levels.count; ++k)
        level_segments(c, k, [&](int entry, int exit) {
          const auto from = static_cast<std::uint32_t>(base[entry] + k), to = static_cast<std::uint32_t>(base[exit] + k);
          next[from] = to;
          has_prev[to] = 1;
        });
    }

  // Link: open chains from their starts, then the closed ones, each from its first crossing in (edge, level)
  // order, which is its least edge id.
  std::vector<std::uint32_t> edge_of(total);
  for (std::size_t e = 0; e < edges; ++e)
    for (std::uint32_t i = start[e]; i < start[e + 1]; ++i) edge_of[i] = static_cast<std::uint32_t>(e);
  const auto level_of = [&](std::uint32_t i) { return first_level(edge_of[i]) + (i - start[edge_of[i]]); };
  const auto point = [&](std::uint32_t i) { return crossing_point(field, grid, edge_of[i], level_of(i), level_offset); };
  std::vector<std::uint8_t> used(total, 0);
  std::vector<Traced> traced;
  for (int pass = 0; pass < 2; ++pass)
    for (std::uint32_t i = 0; i < total; ++i) {
      if (used[i] || next[i] == kNone || (pass == 0 && has_prev[i])) continue;
      const long long k = level_of(i);
      traced.push_back({k, edge_of[i], follow(i, next, used, static_cast<double>(k) + level_offset, point)});
    }
  return sorted_chains(std::move(traced));
}

std::vector<EdgeChain> copperplate_chains_one_plane_at_a_time(const LevelField& field, double level_offset) {
  const int w = field.f.width(), h = field.f.height();
  if (w < 2 || h < 2) return {};
  const EdgeGrid grid{w, h};
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : field.f.pixels())
    if (!std::isnan(v)) lo = std::min(lo, v - level_offset), hi = std::max(hi, v - level_offset);
  if (!std::isfinite(lo)) return {};
  const LevelRange levels = crossed_levels(lo, hi);
  std::vector<Traced> traced;
  std::vector<std::uint32_t> next(grid.count());
  std::vector<std::uint8_t> has_prev(grid.count()), used(grid.count());
  Cell c;
  for (long long k = levels.first; k < levels.first + levels.count; ++k) {
    // One plane: a full marching-squares pass, then linking over every edge.
    std::fill(next.begin(), next.end(), kNone);
    std::fill(has_prev.begin(), has_prev.end(), 0);
    std::fill(used.begin(), used.end(), 0);
    for (int y = 0; y + 1 < h; ++y)
      for (int x = 0; x + 1 < w; ++x) {
        if (!cell_at(field, grid, x, y, level_offset, c)) continue;
        level_segments(c, k, [&](int entry, int exit) {
          next[c.edge[entry]] = static_cast<std::uint32_t>(c.edge[exit]);
          has_prev[c.edge[exit]] = 1;
        });
      }
    const auto point = [&](std::uint32_t e) { return crossing_point(field, grid, e, k, level_offset); };
    for (int pass = 0; pass < 2; ++pass)
      for (std::uint32_t e = 0; e < grid.count(); ++e) {
        if (used[e] || next[e] == kNone || (pass == 0 && has_prev[e])) continue;
        traced.push_back({k, e, follow(e, next, used, static_cast<double>(k) + level_offset, point)});
      }
  }
  return sorted_chains(std::move(traced));
}

double copperplate_tone_width_pt(const CopperplateParams& p, double light, double spacing_mm, int families) {
  if (!p.tone_curve) throw Error("copperplate_tone_width_pt: the params have no tone curve");
  constexpr double kMmPerPt = 25.4 / 72;
  const double t = tone_ink(*p.tone_curve, light);
  const double per_family = 1 - std::pow(1 - t, 1.0 / std::max(1, families));
  return std::clamp(spacing_mm * per_family / kMmPerPt, p.line.width_min_pt, p.line.width_max_pt);
}

Layer copperplate_layer(const GBuffers& g, const Camera& camera, const LightMap& light, std::uint8_t label,
                        const CopperplateParams& p, double page_mm_per_px, std::string name) {
  check_copperplate_params(p);
  if (!(page_mm_per_px > 0) || !std::isfinite(page_mm_per_px))
    throw InputError({}, "page_mm_per_px", "must be positive and finite");
  if (label == 0) throw Error("copperplate_layer: label 0 means no hit");
  if (light.blurred.width() != g.width() || light.blurred.height() != g.height())
    throw Error("copperplate_layer: the light map's size differs from the G-buffers'");
  Layer layer;
  layer.name = std::move(name);

  // The line sets: main levels, half levels and the crossing family, each with its light threshold.
  struct LineSet {
    std::vector<EdgeChain> chains;
    double below;              // drawn only where the light is below this (> 1: everywhere)
    const Image<float>* gap;   // the field's level gap, px (min_gap_mm)
    bool is_half;
    bool has_half_levels;      // its family draws half levels (the main family, when half_level_below > 0)
  };
  std::vector<LineSet> sets;
  const LevelField main = copperplate_field(g, camera, label, plane_normal(p, camera), p, page_mm_per_px);
  const Image<float> main_gap = level_gap_px(main);
  sets.push_back({copperplate_chains(main, 0), 2.0, &main_gap, false, p.half_level_below > 0});
  if (p.half_level_below > 0)
    sets.push_back({copperplate_chains(main, 0.5), p.half_level_below, &main_gap, true, true});
  LevelField cross;
  Image<float> cross_gap;
  if (p.cross_below > 0) {
    cross = copperplate_field(g, camera, label, cross_plane_normal(p, camera), p, page_mm_per_px);
    cross_gap = level_gap_px(cross);
    sets.push_back({copperplate_chains(cross, 0), p.cross_below, &cross_gap, false, false});
  }
  const double min_gap_px = p.min_gap_mm / page_mm_per_px;

  // The label's depth range (depth cutoff and fade).
  float near = std::numeric_limits<float>::infinity(), far = -near;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (is_label_pixel(g, label, x, y)) near = std::min(near, g.depth_mm(x, y)), far = std::max(far, g.depth_mm(x, y));
  const double depth_range = far > near ? static_cast<double>(far - near) : 0.0;
  const LabelSampler sample(g, label);
  const auto depth_fraction = [&](const V2& q) {
    return depth_range > 0 ? std::clamp((sample(g.depth_mm, q) - near) / depth_range, 0.0, 1.0) : 0.0;
  };
  const LabelRegion region(g, label, 8.0);
  Image<std::uint8_t> mask(g.width(), g.height(), 0);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) mask(x, y) = g.label(x, y) == label ? 1 : 0;
  const Image<float> tone = gaussian_blur(light.blurred, p.tone_blur_mm / page_mm_per_px, &mask);

  Pcg32 wave_rng = derive_stream(p.seed, kCopperplateWaveStage, label);
  const WaveParams wave{p.line.wave_amplitude_mm / page_mm_per_px, p.line.wave_length_mm / page_mm_per_px};
  const BezierFitParams fit{p.fit_tolerance_px, 50, 4};
  for (const LineSet& set : sets)
    for (EdgeChain chain : set.chains) {
      // Extend open ends along their tangent (from a point at least a pixel back) to the region outline.
      if (!chain.closed && chain.points.size() >= 2 && !region.is_empty()) {
        for (int end = 0; end < 2; ++end) {
          if (end == 1) std::reverse(chain.points.begin(), chain.points.end());
          const V2 tip = chain.points.back();
          V2 back = chain.points[chain.points.size() - 2];
          for (std::size_t i = chain.points.size() - 1; i-- > 0 && (tip - chain.points[i]).norm() < 1.0;) back = chain.points[i];
          const V2 d = tip - back;
          if (d.norm() > 1e-9 && region.contains(tip)) {
            const V2 half = d.normalized() * kExtendPx;
            const double t = region.clip(tip, half).second;
            if (t < 1 && t > 1e-9) chain.points.push_back(tip + t * half);
          }
          if (end == 1) std::reverse(chain.points.begin(), chain.points.end());
        }
        chain.strength.assign(chain.points.size(), chain.strength.empty() ? 0.0 : chain.strength.front());
      }

      // The tone and depth rule as a margin per point, >= 0 where the line is drawn.
      std::vector<double> margin(chain.points.size());
      const double level = chain.strength.empty() ? 0.0 : chain.strength.front();
      const double gap_factor = set.is_half ? 0.5 : level_rank_factor(static_cast<long long>(std::llround(level)));
      for (std::size_t i = 0; i < chain.points.size(); ++i) {
        const V2& q = chain.points[i];
        const double lit = sample(tone, q);
        double m = set.below - lit;
        if (p.highlight_cutoff > 0) m = std::min(m, p.highlight_cutoff - lit);
        if (p.highlight_cutoff < 0) m = std::min(m, lit + p.highlight_cutoff);
        if (p.depth_cutoff < 1) m = std::min(m, p.depth_cutoff - depth_fraction(q));
        // The thinning margin in gaps (dimensionless, like the light's), so the cut interpolates alike.
        if (min_gap_px > 0) m = std::min(m, gap_factor * sample(*set.gap, q) / min_gap_px - 1);
        margin[i] = m;
      }

      for (const EdgeChain& piece : cut_by_margin(chain, margin)) {
        if (chain_length(piece) < p.min_length_px) continue;
        Stroke s;
        std::vector<V2> nodes;
        if (p.fit_bezier) {
          const BezierChain b = make_wavy(fit_bezier_chain(piece.points, piece.closed, fit), wave, wave_rng);
          if (b.nodes.size() < 2) continue;
          s.kind = CurveKind::Bezier;
          s.controls = b.controls;
          nodes = b.nodes;
        } else {
          s.kind = CurveKind::Polyline;
          nodes = piece.points;
          if (piece.closed) nodes.push_back(piece.points.front());
        }
        for (const V2& q : nodes) {
          StrokeNode node;
          node.p = q;
          const double darkness = 1.0 - std::clamp(sample(light.blurred, q), 0.0, 1.0);
          const double t = depth_fraction(q);
          double width = p.line.width_pt;
          if (p.tone_curve) {
            // The tone curve: the width over the spacing of this family's drawn lines at the node.
            const double lit = sample(tone, q);
            double spacing_mm = sample(*set.gap, q) * page_mm_per_px;
            if (set.has_half_levels && lit < p.half_level_below && 0.5 * spacing_mm >= p.min_gap_mm) spacing_mm *= 0.5;
            spacing_mm = std::max(spacing_mm, p.min_gap_mm);
            const int families = p.cross_below > 0 && lit < p.cross_below ? 2 : 1;
            width = copperplate_tone_width_pt(p, sample(light.blurred, q), spacing_mm, families);
          } else if (p.line.width_from_light) {
            width = p.line.width_min_pt + darkness * (p.line.width_max_pt - p.line.width_min_pt);
          }
          if (p.line.width_from_depth) {
            const double by_depth = p.line.width_max_pt - t * (p.line.width_max_pt - p.line.width_min_pt);
            width = p.line.width_from_light ? 0.5 * (width + by_depth) : by_depth;
          }
          node.width_pt = width * std::max(0.1, 1 - p.depth_fade * t);
          node.shade = p.line.shade_from_light ? p.line.shade_min + darkness * (p.line.shade_max - p.line.shade_min)
                                               : p.line.shade;
          s.nodes.push_back(node);
        }
        layer.strokes.push_back(std::move(s));
      }
    }
  return layer;
}

}  // namespace siv
