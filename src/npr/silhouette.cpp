// The vector outline of a label's region: the 0.5 level line of a smooth per-label field, traced by marching
// squares into closed sub-pixel polygons (DESIGN.md "Light and shading", beyond thesis 6.4 and its
// figure 7.4).
#include "npr/silhouette.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"

namespace siv {

namespace {

// A grid vertex closer than this to a sample (as a fraction of the cell edge) is moved off it, so no two
// contour vertices ever coincide and every polygon stays simple; 1e-6 px is far below any output resolution.
constexpr double kMinEdgeFraction = 1e-6;
// Polygons with less area than this (px^2) are degenerate (a sample exactly at the level with nothing
// around).
constexpr double kMinArea = 1e-9;

// The samples of the field padded by one ring of zeros: grid (gx, gy) is pixel (gx - 1, gy - 1), whose
// centre is at (gx - 0.5, gy - 0.5) in image px. NaN reads as 0 and infinities as the largest float, so
// every interpolation below is finite.
class PaddedField {
 public:
  explicit PaddedField(const Image<float>& f) : f_(f), nx_(f.width() + 2), ny_(f.height() + 2) {}
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double at(int gx, int gy) const {
    const int x = gx - 1, y = gy - 1;
    if (!f_.contains(x, y)) return 0;
    const float v = f_(x, y);
    if (std::isnan(v)) return 0;
    return std::clamp<double>(v, -std::numeric_limits<float>::max(), std::numeric_limits<float>::max());
  }

 private:
  const Image<float>& f_;
  int nx_, ny_;
};

// Edge ids: horizontal edges (gx, gy)-(gx + 1, gy) first, then vertical edges (gx, gy)-(gx, gy + 1).
struct EdgeIndex {
  int nx, ny;
  std::size_t horizontal_count() const {
    return static_cast<std::size_t>(nx - 1) * static_cast<std::size_t>(ny);
  }
  std::size_t count() const {
    return horizontal_count() + static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny - 1);
  }
  std::size_t horizontal(int gx, int gy) const {
    return static_cast<std::size_t>(gy) * static_cast<std::size_t>(nx - 1) + static_cast<std::size_t>(gx);
  }
  std::size_t vertical(int gx, int gy) const {
    return horizontal_count() + static_cast<std::size_t>(gy) * static_cast<std::size_t>(nx) +
           static_cast<std::size_t>(gx);
  }
};

// The level crossing on an edge, image px, by linear interpolation between its two samples.
Eigen::Vector2d crossing(const PaddedField& field, const EdgeIndex& edges, std::size_t id, double level) {
  int ax, ay, bx, by;
  if (id < edges.horizontal_count()) {
    ax = static_cast<int>(id % static_cast<std::size_t>(edges.nx - 1));
    ay = static_cast<int>(id / static_cast<std::size_t>(edges.nx - 1));
    bx = ax + 1;
    by = ay;
  } else {
    const std::size_t k = id - edges.horizontal_count();
    ax = static_cast<int>(k % static_cast<std::size_t>(edges.nx));
    ay = static_cast<int>(k / static_cast<std::size_t>(edges.nx));
    bx = ax;
    by = ay + 1;
  }
  const double va = field.at(ax, ay), vb = field.at(bx, by);
  double t = (level - va) / (vb - va);  // the two lie on opposite sides of the level, so vb != va
  t = std::clamp(t, kMinEdgeFraction, 1 - kMinEdgeFraction);
  return {ax - 0.5 + t * (bx - ax), ay - 0.5 + t * (by - ay)};
}

double signed_area(const std::vector<Eigen::Vector2d>& p) {
  double a = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const Eigen::Vector2d& u = p[i];
    const Eigen::Vector2d& v = p[(i + 1) % n];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

}  // namespace

Image<float> label_region_field(const GBuffers& g, std::uint8_t label) {
  if (label == 0) throw Error("label_region_field: label 0 means no hit and has no region");
  const int w = g.width(), h = g.height();
  const bool has_coverage = !g.coverage.empty();
  if (has_coverage && (g.coverage.width() != w || g.coverage.height() != h))
    throw Error("label_region_field: coverage is " + std::to_string(g.coverage.width()) + " x " +
                std::to_string(g.coverage.height()) + ", labels are " + std::to_string(w) + " x " +
                std::to_string(h));
  // Below the level by one float step: a no-hit pixel never lies inside, a pixel of the label always does,
  // whatever the coverage says (they only disagree for inconsistent buffers). Without coverage the field is
  // the binary label mask. A pixel of another label with coverage b reads 1 - b: then the line between two
  // labels' pixels is the same line seen from either side (a + b - 1 splits the same way), and the small
  // kOverlap pushes each region a tenth of a pixel past it, so abutting layers leave no hairline of paper.
  constexpr float kOverlap = 0.1f;
  const float below = std::nextafter(0.5f, 0.0f);
  Image<float> f(w, h, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t l = g.label(x, y);
      const float c = has_coverage ? g.coverage(x, y) : (l != 0 ? 1.0f : 0.0f);
      if (l == label)
        f(x, y) = std::isnan(c) ? 0.5f : std::clamp(c, 0.5f, 1.0f);
      else if (l != 0)
        f(x, y) = std::isnan(c) ? 0.0f : std::clamp(1.0f - c + kOverlap, 0.0f, below);
      else
        f(x, y) = std::isnan(c) ? 0.0f : std::clamp(c, 0.0f, below);
    }
  return f;
}

ClipPath level_set_region(const Image<float>& image, double level) {
  if (!std::isfinite(level) || level <= 0)
    throw Error("level_set_region: level must be finite and > 0 (the padding outside the image is 0), is " +
                std::to_string(level));
  ClipPath path;
  path.rule = FillRule::EvenOdd;
  if (image.empty()) return path;
  const PaddedField field(image);
  const EdgeIndex edges{field.nx(), field.ny()};

  // Marching squares: one directed segment per crossing pair of each cell, from the edge where the cycle
  // around the cell (top-left, top-right, bottom-right, bottom-left) enters the region to the edge where it
  // leaves, so the region lies on the left on the page (outer boundaries run anticlockwise, holes clockwise).
  // Each edge crossing is left by exactly one segment (in one of its two cells) and entered by exactly one
  // (in the other), so `next` links every crossing to the one that follows it on its contour. Linear in the
  // pixels: a disc field takes 8, 34 and 124 ms at 512^2, 1024^2 and 2048^2, a 2048^2 field of 12k contours
  // 189 ms (Release, on the shared 2-core build machine).
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  if (edges.count() >= kNone) throw Error("level_set_region: image too large");
  std::vector<std::uint32_t> next(edges.count(), kNone);
  for (int gy = 0; gy + 1 < field.ny(); ++gy)
    for (int gx = 0; gx + 1 < field.nx(); ++gx) {
      const double v[4] = {field.at(gx, gy), field.at(gx + 1, gy), field.at(gx + 1, gy + 1),
                           field.at(gx, gy + 1)};
      bool in[4];
      int n_in = 0;
      for (int k = 0; k < 4; ++k) n_in += (in[k] = v[k] >= level) ? 1 : 0;
      if (n_in == 0 || n_in == 4) continue;
      const std::size_t id[4] = {edges.horizontal(gx, gy), edges.vertical(gx + 1, gy),
                                 edges.horizontal(gx, gy + 1), edges.vertical(gx, gy)};
      // Edge k runs from corner k to corner k + 1.
      const bool saddle = in[0] == in[2] && in[1] == in[3];
      const bool centre_inside = 0.25 * (v[0] + v[1] + v[2] + v[3]) >= level;
      for (int k = 0; k < 4; ++k) {
        if (in[k] || !in[(k + 1) % 4]) continue;  // not an entering edge
        int exit = -1;
        if (saddle) {
          // The centre inside joins the two inside corners (cut off the outside corner before this edge);
          // outside, the inside corner after this edge is cut off on its own.
          exit = centre_inside ? (k + 3) % 4 : (k + 1) % 4;
        } else {
          for (int e = 1; e < 4 && exit < 0; ++e) {
            const int j = (k + e) % 4;
            if (in[j] && !in[(j + 1) % 4]) exit = j;
          }
        }
        next[id[k]] = static_cast<std::uint32_t>(id[exit]);
      }
    }

  // Link: follow `next` from each unused crossing in edge order (rows of horizontal edges, then vertical),
  // so the same field gives the same polygons in the same order, each visited once.
  std::vector<Eigen::Vector2d> points;
  for (std::size_t start = 0; start < next.size(); ++start) {
    if (next[start] == kNone) continue;
    points.clear();
    std::size_t cur = start;
    do {
      points.push_back(crossing(field, edges, cur, level));
      const std::uint32_t n = next[cur];
      if (n == kNone) throw Error("level_set_region: internal error, an open contour");
      next[cur] = kNone;
      cur = n;
    } while (cur != start);
    if (points.size() < 3 || std::abs(signed_area(points)) < kMinArea) continue;
    path.subpaths.push_back(ClipSubpath{CurveKind::Polyline, points});
  }
  return path;
}

ClipPath label_region_clip(const GBuffers& gbuffers, std::uint8_t label) {
  return level_set_region(label_region_field(gbuffers, label), 0.5);
}

}  // namespace siv
