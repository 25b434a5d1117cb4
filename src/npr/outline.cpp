// Outlines: edge detection once per image, de-duplication, assignment to labels, Bézier fitting, line styles.
#include "npr/outline.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "core/checks.h"
#include "core/rng.h"
#include "lines/curve_smoothing.h"
#include "lines/hausdorff.h"
#include "lines/line_cleanup.h"
#include "lines/waviness.h"
#include "npr/silhouette.h"

namespace siv {
namespace {

constexpr double kSilhouetteStrength = 1e9;  // silhouettes are not thresholded: they dominate everything

// The hit pixel nearest the viewer among the 3 x 3 pixels around image point p, or {-1, -1}.
Eigen::Vector2i front_pixel(const GBuffers& g, const Eigen::Vector2d& p) {
  const int cx = static_cast<int>(std::floor(p.x())), cy = static_cast<int>(std::floor(p.y()));
  Eigen::Vector2i best(-1, -1);
  float best_depth = std::numeric_limits<float>::infinity();
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = cx + dx, y = cy + dy;
      if (!g.label.contains(x, y) || !g.is_hit(x, y)) continue;
      if (g.depth_mm(x, y) < best_depth) best_depth = g.depth_mm(x, y), best = {x, y};
    }
  return best;
}

// Whether the depth edge through image point p, running along unit `tangent`, is an occlusion. On each side
// the depth is extrapolated linearly to the edge from the pixels 1.5 and 3 px away across it (a smooth surface,
// however steep, extrapolates to itself); the gap between the two, times the cosine between the far side's
// normal (3 px out) and the view direction, is how far the occluded surface lies behind the occluder along its
// own normal. It must exceed `jump_mm`. So the bumps of a surface seen at its horizon (the top of a skull seen
// from the front), whose gaps are large along the ray but whose height over the surface behind is small, are
// not occlusions, while an orbit's rim over the orbit is. Background or the image border on a side is an
// occlusion (the silhouette).
bool is_occlusion(const GBuffers& g, const Eigen::Matrix3f& camera_from_world, const Eigen::Vector2d& p,
                  const Eigen::Vector2d& tangent, double jump_mm) {
  const Eigen::Vector2d across(-tangent.y(), tangent.x());
  double side_depth[2] = {0, 0}, facing[2] = {0, 0};
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? -1.0 : 1.0;
    double d[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d q = p + across * (sign * (k == 0 ? 1.5 : 3.0));
      const int x = static_cast<int>(std::floor(q.x())), y = static_cast<int>(std::floor(q.y()));
      if (!g.label.contains(x, y) || !g.is_hit(x, y)) return true;
      d[k] = g.depth_mm(x, y);
      if (k == 1) facing[side] = std::abs((camera_from_world * g.normal(x, y)).z());
    }
    side_depth[side] = 2 * d[0] - d[1];
  }
  const int far = side_depth[0] > side_depth[1] ? 0 : 1;
  return std::abs(side_depth[0] - side_depth[1]) * facing[far] > jump_mm;
}

// The unit tangent of a chain at point k (central difference; one-sided at open ends).
Eigen::Vector2d chain_tangent(const EdgeChain& c, std::size_t k) {
  const std::size_t n = c.points.size();
  if (n < 2) return {1, 0};
  const std::size_t a = k > 0 ? k - 1 : (c.closed ? n - 1 : 0);
  const std::size_t b = k + 1 < n ? k + 1 : (c.closed ? 0 : n - 1);
  const Eigen::Vector2d t = c.points[b] - c.points[a];
  const double len = t.norm();
  return len > 0 ? Eigen::Vector2d(t / len) : Eigen::Vector2d(1, 0);
}

// Each point's flag replaced by the majority of the flags of the points within `radius_px` of it along the
// chain (arc length; around the closing segment of a closed chain). Ties keep the point.
std::vector<char> majority_along(const EdgeChain& c, const std::vector<char>& flags, double radius_px) {
  const std::size_t n = c.points.size();
  if (n == 0) return {};
  // Arc length at each point, and for a closed chain the points repeated once before and after (shifted by
  // the total length) so one sliding window serves every point.
  std::vector<double> s(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) s[k] = s[k - 1] + (c.points[k] - c.points[k - 1]).norm();
  const double total = s[n - 1] + (c.closed ? (c.points[0] - c.points[n - 1]).norm() : 0.0);
  const std::size_t copies = c.closed ? 3 : 1, first = c.closed ? n : 0;
  std::vector<double> at(copies * n);
  std::vector<int> vote(copies * n);
  for (std::size_t r = 0; r < copies; ++r)
    for (std::size_t k = 0; k < n; ++k) {
      at[r * n + k] = s[k] + (static_cast<double>(r) - (c.closed ? 1.0 : 0.0)) * total;
      vote[r * n + k] = flags[k] ? 1 : -1;
    }
  std::vector<char> out(n);
  std::size_t lo = 0, hi = 0;
  int sum = 0;  // votes of the points in [lo, hi)
  for (std::size_t k = first; k < first + n; ++k) {
    while (hi < at.size() && at[hi] <= at[k] + radius_px) sum += vote[hi++];
    while (at[lo] < at[k] - radius_px) sum -= vote[lo++];
    out[k - first] = sum >= 0;
  }
  return out;
}

// Keeps the runs of a chain's points that pass `keep`.
std::vector<EdgeChain> filter_chain_points(const std::vector<EdgeChain>& chains, double min_length_px,
                                           const std::function<bool(std::size_t chain, std::size_t point)>& keep) {
  std::vector<EdgeChain> out;
  for (std::size_t i = 0; i < chains.size(); ++i) {
    const EdgeChain& c = chains[i];
    EdgeChain run;
    const auto flush = [&] {
      if (run.points.size() >= 2 && chain_length(run) >= min_length_px) out.push_back(run);
      run = {};
    };
    bool all = true;
    for (std::size_t k = 0; k < c.points.size(); ++k) {
      if (keep(i, k)) {
        run.points.push_back(c.points[k]);
        run.strength.push_back(c.strength[k]);
      } else {
        all = false;
        flush();
      }
    }
    if (all) run.closed = c.closed;
    flush();
  }
  return out;
}

// Whether the silhouette through image point p (running along unit `tangent`) has the paper on one side: no hit
// (or the image's edge) 1.5 px across it on either side.
bool against_paper(const GBuffers& g, const Eigen::Vector2d& p, const Eigen::Vector2d& tangent) {
  const Eigen::Vector2d across(-tangent.y(), tangent.x());
  for (const double sign : {-1.0, 1.0}) {
    const Eigen::Vector2d q = p + across * (1.5 * sign);
    const int x = static_cast<int>(std::floor(q.x())), y = static_cast<int>(std::floor(q.y()));
    if (!g.label.contains(x, y) || !g.is_hit(x, y)) return true;
  }
  return false;
}

// The index of the point of `points` nearest p: a walk from `hint` in both directions (the fitted nodes run along
// the traced points in order) that stops once 64 points past the best without improvement, then checked
// against the whole set when the walk's best is farther than 2 px (a closed piece's seam).
std::size_t nearest_point(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& p, std::size_t hint) {
  const std::size_t n = points.size();
  hint = std::min(hint, n - 1);
  std::size_t best = hint;
  double best_d = (points[hint] - p).squaredNorm();
  for (const int dir : {-1, 1}) {
    std::size_t since = 0;
    for (std::size_t k = hint; since < 64;) {
      if (dir < 0 ? k == 0 : k + 1 >= n) break;
      k = dir < 0 ? k - 1 : k + 1;
      const double d = (points[k] - p).squaredNorm();
      if (d < best_d) best_d = d, best = k, since = 0;
      else ++since;
    }
  }
  if (best_d > 4)
    for (std::size_t k = 0; k < n; ++k)
      if ((points[k] - p).squaredNorm() < best_d) best_d = (points[k] - p).squaredNorm(), best = k;
  return best;
}

std::vector<EdgeChain> concat(const std::vector<EdgeChain>& a, const std::vector<EdgeChain>& b) {
  std::vector<EdgeChain> out = a;
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

// Whether image point p lies on a cut of `label`: a pixel of the label among the 3 x 3 around it is cut.
bool on_cut(const GBuffers& g, const Eigen::Vector2d& p, std::uint8_t label) {
  if (g.cut.empty()) return false;
  const int cx = static_cast<int>(std::floor(p.x())), cy = static_cast<int>(std::floor(p.y()));
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = cx + dx, y = cy + dy;
      if (g.label.contains(x, y) && g.label(x, y) == label && g.cut(x, y) != 0) return true;
    }
  return false;
}

// Splits `piece` where it runs along a cut: the runs off the cut go to `kept`, the runs on it to `cuts` (open
// pieces both; a closed piece with no cut point stays whole and closed).
void split_at_cuts(const GBuffers& g, std::uint8_t label, LinePiece piece, std::vector<LinePiece>& kept,
                   std::vector<LinePiece>& cuts) {
  const std::size_t n = piece.points.size();
  std::vector<char> cut(n);
  std::size_t first_cut = n;
  for (std::size_t k = 0; k < n; ++k)
    if ((cut[k] = on_cut(g, piece.points[k], label)) && first_cut == n) first_cut = k;
  if (first_cut == n) {
    kept.push_back(std::move(piece));
    return;
  }
  // A closed piece is walked from a cut point once round, so no run is split by the start.
  const std::size_t start = piece.closed ? first_cut : 0;
  const std::size_t count = piece.closed ? n + 1 : n;
  LinePiece run;
  bool run_cut = cut[start] != 0;
  const auto flush = [&] {
    if (run.points.size() >= 2) (run_cut ? cuts : kept).push_back(run);
    run = {};
  };
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t k = (start + i) % n;
    if ((cut[k] != 0) != run_cut) {
      // The last point before the change starts the next run too, so the cut line meets the line it continues.
      flush();
      run_cut = cut[k] != 0;
      if (i > 0) {
        const std::size_t prev = (k + n - 1) % n;
        run.points.push_back(piece.points[prev]);
        run.role.push_back(piece.role[prev]);
      }
    }
    run.points.push_back(piece.points[k]);
    run.role.push_back(piece.role[k]);
  }
  flush();
}

// Section hatching of `label`'s cut faces: 45-degree lines every spacing_px (image px) across the region where
// the cut face is seen, clipped to it exactly (even-odd over its marching-squares outline).
std::vector<Stroke> cut_hatching(const GBuffers& g, std::uint8_t label, double spacing_px, double width_pt, double shade,
                                 double min_length_px) {
  std::vector<Stroke> out;
  if (g.cut.empty()) return out;
  Image<float> field(g.width(), g.height(), 0.0f);
  bool any = false;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g.label(x, y) == label && g.cut(x, y) == kCutFace) field(x, y) = 1.0f, any = true;
  if (!any) return out;
  const ClipPath region = level_set_region(field, 0.5);
  const Eigen::Vector2d dir = Eigen::Vector2d(1, -1).normalized(), across(-dir.y(), dir.x());  // rising lines
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const ClipSubpath& sp : region.subpaths)
    for (const Eigen::Vector2d& p : sp.points) lo = std::min(lo, across.dot(p)), hi = std::max(hi, across.dot(p));
  // Lines on a grid fixed to the image (not to the region), so a region that grows keeps its lines.
  for (double c = std::ceil(lo / spacing_px) * spacing_px; c <= hi; c += spacing_px) {
    std::vector<double> ts;
    for (const ClipSubpath& sp : region.subpaths)
      for (std::size_t i = 0; i < sp.points.size(); ++i) {
        const Eigen::Vector2d& a = sp.points[i];
        const Eigen::Vector2d& b = sp.points[(i + 1) % sp.points.size()];
        const double sa = across.dot(a) - c, sb = across.dot(b) - c;
        if ((sa < 0) == (sb < 0)) continue;
        ts.push_back(dir.dot(a + (b - a) * (sa / (sa - sb))));
      }
    std::sort(ts.begin(), ts.end());
    for (std::size_t i = 0; i + 1 < ts.size(); i += 2) {
      if (ts[i + 1] - ts[i] < min_length_px) continue;
      Stroke s;
      for (const double t : {ts[i], ts[i + 1]}) {
        StrokeNode node;
        node.p = across * c + dir * t;
        node.width_pt = width_pt;
        node.shade = shade;
        s.nodes.push_back(node);
      }
      out.push_back(std::move(s));
    }
  }
  return out;
}

}  // namespace

bool operator==(const OutlineGlobalParams& a, const OutlineGlobalParams& b) {
  const auto canny_eq = [](const CannyParams& x, const CannyParams& y) {
    return x.sigma_px == y.sigma_px && x.high == y.high && x.low == y.low && x.min_length_px == y.min_length_px &&
           x.junction_gap_px == y.junction_gap_px;
  };
  return a.silhouettes == b.silhouettes && a.depth_edges == b.depth_edges && a.normal_edges == b.normal_edges &&
         canny_eq(a.depth, b.depth) && canny_eq(a.normal, b.normal) && a.depth_jump_percent == b.depth_jump_percent &&
         a.hausdorff_px == b.hausdorff_px &&
         a.dominance == b.dominance && a.fit.tolerance_px == b.fit.tolerance_px &&
         a.fit.corner_angle_deg == b.fit.corner_angle_deg && a.fit.max_iterations == b.fit.max_iterations &&
         a.min_length_px == b.min_length_px && a.ghost_mm == b.ghost_mm && a.join_gap_mm == b.join_gap_mm &&
         a.min_piece_mm == b.min_piece_mm && a.min_loop_mm == b.min_loop_mm && a.smooth_mm == b.smooth_mm &&
         a.smooth_tolerance_mm == b.smooth_tolerance_mm && a.page == b.page;
}

OutlineGlobalParams in_pixels(const OutlineGlobalParams& params, double page_mm_per_px) {
  if (!(page_mm_per_px > 0) || !std::isfinite(page_mm_per_px))
    throw InputError({}, "page_mm_per_px", "must be positive and finite");
  OutlineGlobalParams p = params;
  const OutlineGlobalParams::PageUnits& u = params.page;
  const double px = 1 / page_mm_per_px;
  const auto set = [](double& field, const std::optional<double>& value, double scale) {
    if (value) field = *value * scale;
  };
  set(p.depth.sigma_px, u.depth_sigma_mm, px);
  set(p.depth.min_length_px, u.depth_min_length_mm, px);
  set(p.depth.junction_gap_px, u.depth_junction_gap_mm, px);
  set(p.normal.sigma_px, u.normal_sigma_mm, px);
  set(p.normal.high, u.normal_high_per_mm, page_mm_per_px);
  set(p.normal.low, u.normal_low_per_mm, page_mm_per_px);
  set(p.normal.min_length_px, u.normal_min_length_mm, px);
  set(p.normal.junction_gap_px, u.normal_junction_gap_mm, px);
  set(p.hausdorff_px, u.hausdorff_mm, px);
  set(p.fit.tolerance_px, u.fit_tolerance_mm, px);
  set(p.min_length_px, u.min_length_mm, px);
  p.depth.sigma_px = std::min(p.depth.sigma_px, 10.0);
  p.normal.sigma_px = std::min(p.normal.sigma_px, 10.0);
  p.depth.junction_gap_px = std::min(p.depth.junction_gap_px, 20.0);
  p.normal.junction_gap_px = std::min(p.normal.junction_gap_px, 20.0);
  p.hausdorff_px = std::min(p.hausdorff_px, 20.0);
  p.fit.tolerance_px = std::min(p.fit.tolerance_px, 20.0);
  p.page = {};
  return p;
}

void check_outline_params(const OutlineGlobalParams& p, const std::filesystem::path& file, const std::string& where) {
  check_canny_params(p.depth, file, where + ".depth");
  check_canny_params(p.normal, file, where + ".normal");
  require_in(p.depth_jump_percent, 0, 100, file, where + ".depth_jump_percent");
  require_in(p.hausdorff_px, 0, 20, file, where + ".hausdorff_px");
  require_above(p.fit.tolerance_px, 0, 20, file, where + ".fit_tolerance_px");
  require_in(p.fit.corner_angle_deg, 0, 180, file, where + ".corner_angle_deg");
  require_int_in(p.fit.max_iterations, 0, 100, file, where + ".fit_iterations");
  require_in(p.min_length_px, 0, 1000, file, where + ".min_length_px");
  require_in(p.ghost_mm, 0, 5, file, where + ".ghost_mm");
  require_in(p.join_gap_mm, 0, 5, file, where + ".join_gap_mm");
  require_in(p.min_piece_mm, 0, 50, file, where + ".min_piece_mm");
  require_in(p.min_loop_mm, 0, 50, file, where + ".min_loop_mm");
  require_in(p.smooth_mm, 0, 10, file, where + ".smooth_mm");
  require_in(p.smooth_tolerance_mm, 0, 1, file, where + ".smooth_tolerance_mm");
  const OutlineGlobalParams::PageUnits& u = p.page;
  const auto in = [&](const std::optional<double>& v, double lo, double hi, const std::string& field) {
    if (v) require_in(*v, lo, hi, file, where + field);
  };
  in(u.depth_sigma_mm, 0, 2, ".depth.sigma_mm");
  in(u.depth_min_length_mm, 0, 50, ".depth.min_length_mm");
  in(u.depth_junction_gap_mm, 0, 2, ".depth.junction_gap_mm");
  in(u.normal_sigma_mm, 0, 2, ".normal.sigma_mm");
  in(u.normal_low_per_mm, 0, 1000, ".normal.low_per_mm");
  in(u.normal_high_per_mm, 0, 1000, ".normal.high_per_mm");
  if (u.normal_high_per_mm.has_value() != u.normal_low_per_mm.has_value())
    throw InputError(file, where + (u.normal_high_per_mm ? ".normal.low_per_mm" : ".normal.high_per_mm"),
                     "is missing: give high_per_mm and low_per_mm together");
  if (u.normal_high_per_mm && !(*u.normal_high_per_mm > *u.normal_low_per_mm))
    throw InputError(file, where + ".normal.high_per_mm", "must exceed low_per_mm");
  in(u.normal_min_length_mm, 0, 50, ".normal.min_length_mm");
  in(u.normal_junction_gap_mm, 0, 2, ".normal.junction_gap_mm");
  in(u.hausdorff_mm, 0, 2, ".hausdorff_mm");
  if (u.fit_tolerance_mm) require_above(*u.fit_tolerance_mm, 0, 2, file, where + ".fit_tolerance_mm");
  in(u.min_length_mm, 0, 50, ".min_length_mm");
}

void check_outline_params(const OutlineLabelParams& p, const std::filesystem::path& file, const std::string& where) {
  require_above(p.width_pt, 0, 50, file, where + ".width_pt");
  require_above(p.width_min_pt, 0, 50, file, where + ".width_min_pt");
  require_above(p.width_max_pt, 0, 50, file, where + ".width_max_pt");
  if (p.width_min_pt > p.width_max_pt)
    throw InputError(file, where + ".width_min_pt", "must not exceed width_max_pt");
  require_in(p.shade, 0, 1, file, where + ".shade");
  require_in(p.shade_min, 0, 1, file, where + ".shade_min");
  require_in(p.shade_max, 0, 1, file, where + ".shade_max");
  if (p.shade_min > p.shade_max) throw InputError(file, where + ".shade_min", "must not exceed shade_max");
  require_in(p.wave_amplitude_mm, 0, 5, file, where + ".wave_amplitude_mm");
  require_in(p.wave_length_mm, 0.5, 500, file, where + ".wave_length_mm");
  require_above(p.silhouette_width_pt, 0, 50, file, where + ".silhouette_width_pt");
  require_above(p.contour_width_pt, 0, 50, file, where + ".contour_width_pt");
  require_above(p.crease_width_pt, 0, 50, file, where + ".crease_width_pt");
  require_in(p.light_swell, 0, 0.9, file, where + ".light_swell");
  require_in(p.taper_mm, 0, 20, file, where + ".taper_mm");
  require_in(p.taper_end, 0.05, 1, file, where + ".taper_end");
  require_above(p.cut_width_pt, 0, 50, file, where + ".cut_width_pt");
  require_in(p.cut_shade, 0, 1, file, where + ".cut_shade");
  require_in(p.cut_hatch_spacing_mm, 0.1, 10, file, where + ".cut_hatch_spacing_mm");
}

OutlineEdges detect_outline_edges(const GBuffers& g, const Camera& camera, const OutlineGlobalParams& params) {
  check_outline_params(params);
  OutlineEdges e;
  const int w = g.width(), h = g.height();

  // Depth in px (so its gradient is a slope), the background well behind the farthest hit: silhouettes are
  // steps. Normals as they are, the background (0, 0, 0).
  const double mm_px = mm_per_px(camera);
  float far = -std::numeric_limits<float>::infinity();
  std::vector<std::uint8_t> present(256, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (g.is_hit(x, y)) far = std::max(far, static_cast<float>(g.depth_mm(x, y) / mm_px)), present[g.label(x, y)] = 1;
  if (!std::isfinite(far)) return e;
  Image<float> depth(w, h, far + 50.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (g.is_hit(x, y)) depth(x, y) = static_cast<float>(g.depth_mm(x, y) / mm_px);

  // Silhouettes: the outline of every label region, sub-pixel, from the coverage field.
  if (params.silhouettes)
    for (int label = 1; label < 256; ++label) {
      if (!present[static_cast<std::size_t>(label)]) continue;
      for (const ClipSubpath& s : label_region_clip(g, static_cast<std::uint8_t>(label)).subpaths) {
        EdgeChain c;
        c.points = s.points;
        c.strength.assign(s.points.size(), kSilhouetteStrength);
        c.closed = true;
        e.silhouettes.push_back(std::move(c));
        e.silhouette_label.push_back(static_cast<std::uint8_t>(label));
      }
    }

  if (params.depth_edges) {
    e.depth_raw = canny_chains(depth, params.depth);
    if (params.depth_jump_percent > 0) {
      // The test flickers along a contour where it is near its thresholds; deciding by the majority of the
      // points within 4 px along the chain keeps contours whole instead of dashed.
      const Eigen::Matrix3f camera_from_world = camera.world_from_camera.toRotationMatrix().transpose().cast<float>();
      const double jump_mm = params.depth_jump_percent / 100.0 * mm_px * w;
      std::vector<std::vector<char>> occlusion(e.depth_raw.size());
      for (std::size_t i = 0; i < e.depth_raw.size(); ++i) {
        const EdgeChain& c = e.depth_raw[i];
        std::vector<char> raw(c.points.size());
        for (std::size_t k = 0; k < c.points.size(); ++k)
          raw[k] = is_occlusion(g, camera_from_world, c.points[k], chain_tangent(c, k), jump_mm);
        occlusion[i] = majority_along(c, raw, 4.0);
      }
      e.depth_raw = filter_chain_points(e.depth_raw, params.min_length_px,
                                        [&](std::size_t i, std::size_t k) { return occlusion[i][k] != 0; });
    }
    e.depth_gradient = canny_gradient_magnitude(depth, params.depth.sigma_px);
  }
  if (params.normal_edges) {
    e.normal_raw = canny_chains(g.normal, params.normal);
    e.normal_gradient = canny_gradient_magnitude(g.normal, params.normal.sigma_px);
  }

  // De-duplication: silhouettes dominate both, then the user's dominance decides between depth and normal.
  const double t = params.hausdorff_px;
  if (params.dominance == EdgeDominance::Depth) {
    e.depth = remove_near_duplicates(e.silhouettes, e.depth_raw, t, params.min_length_px);
    e.normal = remove_near_duplicates(concat(e.silhouettes, e.depth), e.normal_raw, t, params.min_length_px);
  } else {
    e.normal = remove_near_duplicates(e.silhouettes, e.normal_raw, t, params.min_length_px);
    e.depth = remove_near_duplicates(concat(e.silhouettes, e.normal), e.depth_raw, t, params.min_length_px);
  }
  return e;
}

Layer outline_layer(const OutlineEdges& edges, const GBuffers& g, const LightMap& light, std::uint8_t label,
                    const OutlineLabelParams& lp, const OutlineGlobalParams& global, double page_mm_per_px,
                    std::uint64_t seed, std::string name) {
  check_outline_params(lp);
  check_outline_params(global);
  if (!(page_mm_per_px > 0) || !std::isfinite(page_mm_per_px))
    throw InputError({}, "page_mm_per_px", "must be positive and finite");
  Pcg32 wave_rng = derive_stream(seed, kOutlineWaveStage, label);
  const WaveParams wave{lp.wave_amplitude_mm / page_mm_per_px, lp.wave_length_mm / page_mm_per_px};
  const double px_per_mm = 1 / page_mm_per_px;
  Layer layer;
  layer.name = std::move(name);

  // The pieces of this label: its silhouettes whole (against the paper, or an occluding contour where another
  // label lies across them), its depth edges (occluding contours) and normal edges (creases) where its pixel is
  // in front.
  // Where the volume's border cuts the label, the lines stop; the runs along the cut go to cut_runs.
  std::vector<LinePiece> pieces, cut_runs;
  for (std::size_t i = 0; i < edges.silhouettes.size(); ++i)
    if (edges.silhouette_label[i] == label) {
      const EdgeChain& c = edges.silhouettes[i];
      std::vector<char> paper(c.points.size());
      for (std::size_t k = 0; k < c.points.size(); ++k) paper[k] = against_paper(g, c.points[k], chain_tangent(c, k));
      paper = majority_along(c, paper, 4.0);
      LinePiece p{c.points, {}, c.closed};
      for (const char f : paper) p.role.push_back(f ? LineRole::Silhouette : LineRole::Contour);
      split_at_cuts(g, label, std::move(p), pieces, cut_runs);
    }
  for (const auto* set : {&edges.depth, &edges.normal}) {
    const LineRole role = set == &edges.depth ? LineRole::Contour : LineRole::Crease;
    for (const EdgeChain& c : *set) {
      LinePiece run;
      const auto flush = [&] {
        if (run.points.size() >= 2 && piece_length(run) >= global.min_length_px) {
          std::vector<LinePiece> kept;
          split_at_cuts(g, label, std::move(run), kept, cut_runs);
          for (LinePiece& k : kept)
            if (piece_length(k) >= global.min_length_px) pieces.push_back(std::move(k));
        }
        run = {};
      };
      for (std::size_t k = 0; k < c.points.size(); ++k) {
        const Eigen::Vector2i f = front_pixel(g, c.points[k]);
        if (f.x() >= 0 && g.label(f.x(), f.y()) == label) {
          run.points.push_back(c.points[k]);
          run.role.push_back(role);
        } else {
          flush();
        }
      }
      const bool whole = run.points.size() == c.points.size();
      if (whole) run.closed = c.closed;
      flush();
    }
  }

  // Role widths in pt, and (for gaps measured between the strokes' edges) half of them in image px.
  const double role_width[3] = {lp.weight_by_role ? lp.silhouette_width_pt : lp.width_pt,
                                lp.weight_by_role ? lp.contour_width_pt : lp.width_pt,
                                lp.weight_by_role ? lp.crease_width_pt : lp.width_pt};
  LineCleanupParams clean;
  clean.ghost_px = global.ghost_mm * px_per_mm;
  clean.join_gap_px = global.join_gap_mm * px_per_mm;
  clean.min_piece_px = global.min_piece_mm * px_per_mm;
  clean.min_loop_px = global.min_loop_mm * px_per_mm;
  for (int r = 0; r < 3; ++r) clean.half_width_px[r] = 0.5 * role_width[r] / kPtPerMm * px_per_mm;
  pieces = clean_lines(pieces, clean);
  const CurveSmoothingParams smoothing{global.smooth_mm * px_per_mm, global.smooth_tolerance_mm * px_per_mm,
                                       global.fit.corner_angle_deg};

  // The depth range of the label's hits, for width from depth.
  float near = std::numeric_limits<float>::infinity(), far = -near;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g.label(x, y) == label) near = std::min(near, g.depth_mm(x, y)), far = std::max(far, g.depth_mm(x, y));

  const double taper_px = lp.taper_mm * px_per_mm;
  for (LinePiece& piece : pieces) {
    piece.points = smooth_curve(piece.points, piece.closed, smoothing);
    BezierChain fit = fit_bezier_chain(piece.points, piece.closed, global.fit);
    if (fit.nodes.size() < 2) continue;
    // Open strokes taper: nodes close enough together near the ends that the width can follow.
    const bool tapers = !piece.closed && taper_px > 0;
    if (tapers) fit = subdivide(fit, std::max(0.5, taper_px / 3));
    fit = make_wavy(fit, wave, wave_rng);
    // Arc length at each node (each segment sampled at 16 points).
    std::vector<double> arc(fit.nodes.size(), 0);
    for (std::size_t i = 0; i + 1 < fit.nodes.size(); ++i) {
      double len = 0;
      Eigen::Vector2d prev = fit.nodes[i];
      for (int k = 1; k <= 16; ++k) {
        const Eigen::Vector2d q = bezier_point(fit, i, k / 16.0);
        len += (q - prev).norm();
        prev = q;
      }
      arc[i + 1] = arc[i] + len;
    }
    const double total = arc.back();
    const double taper_len = std::min(taper_px, 0.5 * total);
    Stroke s;
    s.kind = CurveKind::Bezier;
    s.controls = fit.controls;
    std::size_t hint = 0;
    for (std::size_t i = 0; i < fit.nodes.size(); ++i) {
      const Eigen::Vector2d& p = fit.nodes[i];
      StrokeNode n;
      n.p = p;
      // The role of the nearest traced point (searched from the previous node's, the nodes run along the piece).
      hint = nearest_point(piece.points, p, hint);
      const LineRole role = piece.role[hint];
      const Eigen::Vector2i f = front_pixel(g, p);
      const double darkness = f.x() >= 0 ? 1.0 - std::clamp(double(light.blurred(f.x(), f.y())), 0.0, 1.0) : 0.5;
      const double t_depth = f.x() >= 0 && far > near ? (g.depth_mm(f.x(), f.y()) - near) / (far - near) : 0.5;
      double width = lp.width_pt;
      if (lp.weight_by_role) {
        width = role_width[static_cast<int>(role)];
        if (lp.width_from_light) width *= 1 + lp.light_swell * darkness;  // swells in shadow, never thins
        if (lp.width_from_depth) width *= 1 + lp.light_swell * (1 - 2 * t_depth);
      } else {
        if (lp.width_from_light) width = lp.width_min_pt + darkness * (lp.width_max_pt - lp.width_min_pt);
        if (lp.width_from_depth && f.x() >= 0 && far > near) {
          const double by_depth = lp.width_max_pt - t_depth * (lp.width_max_pt - lp.width_min_pt);
          width = lp.width_from_light ? 0.5 * (width + by_depth) : by_depth;
        }
      }
      if (tapers && taper_len > 0) {
        const double u = std::clamp(std::min(arc[i], total - arc[i]) / taper_len, 0.0, 1.0);
        const double smooth = u * u * (3 - 2 * u);
        width *= lp.taper_end + (1 - lp.taper_end) * smooth;
      }
      n.width_pt = width;
      n.shade = lp.shade_from_light ? lp.shade_min + darkness * (lp.shade_max - lp.shade_min) : lp.shade;
      s.nodes.push_back(n);
    }
    layer.strokes.push_back(std::move(s));
  }

  // The cut, drawn as its style says: a light constant line along it, and the section hatched.
  if (lp.cut != CutStyle::None) {
    for (LinePiece& run : cut_runs) {
      if (piece_length(run) < global.min_piece_mm * px_per_mm * 0.5) continue;
      const BezierChain fit = fit_bezier_chain(smooth_curve(run.points, false, smoothing), false, global.fit);
      if (fit.nodes.size() < 2) continue;
      Stroke s;
      s.kind = CurveKind::Bezier;
      s.controls = fit.controls;
      for (const Eigen::Vector2d& p : fit.nodes) {
        StrokeNode n;
        n.p = p;
        n.width_pt = lp.cut_width_pt;
        n.shade = lp.cut_shade;
        s.nodes.push_back(n);
      }
      layer.strokes.push_back(std::move(s));
    }
    if (lp.cut == CutStyle::Hatch)
      for (Stroke& s : cut_hatching(g, label, lp.cut_hatch_spacing_mm * px_per_mm, lp.cut_width_pt, lp.cut_shade,
                                    0.3 * px_per_mm))
        layer.strokes.push_back(std::move(s));
  }
  return layer;
}

Image<float> draw_chains(const std::vector<EdgeChain>& chains, int width, int height) {
  Image<float> img(width, height, 0.0f);
  const auto plot = [&](const Eigen::Vector2d& p) {
    const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
    if (img.contains(x, y)) img(x, y) = 1.0f;
  };
  for (const EdgeChain& c : chains) {
    const std::size_t n = c.points.size();
    for (std::size_t i = 0; i + 1 < n + (c.closed ? 1 : 0); ++i) {
      const Eigen::Vector2d a = c.points[i], b = c.points[(i + 1) % n];
      const int steps = std::max(1, static_cast<int>(std::ceil(2 * (b - a).norm())));
      for (int k = 0; k <= steps; ++k) plot(a + (b - a) * (static_cast<double>(k) / steps));
    }
    if (n == 1) plot(c.points[0]);
  }
  return img;
}

}  // namespace siv
