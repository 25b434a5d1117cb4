// The distance transform and the anchors.
#include "plate/label_anchor.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace siv {
namespace {

// 1D squared distance transform of f (Felzenszwalb and Huttenlocher, Algorithm 1) into d; v, z scratch.
void dt_1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
           std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  v.assign(static_cast<std::size_t>(n), 0);
  z.assign(static_cast<std::size_t>(n) + 1, 0);
  d.assign(static_cast<std::size_t>(n), kInf);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;
    if (k < 0) {
      k = 0, v[0] = q, z[0] = -kInf, z[1] = kInf;
      continue;
    }
    double s = 0;
    for (;;) {
      const int p = v[k];
      s = ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
      if (s <= z[k] && k > 0)
        --k;
      else
        break;
    }
    if (s <= z[k]) {  // k == 0: q replaces the only parabola
      v[0] = q, z[0] = -kInf, z[1] = kInf;
      continue;
    }
    ++k;
    v[k] = q, z[k] = s, z[k + 1] = kInf;
  }
  if (k < 0) return;
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const double dq = q - v[j];
    d[q] = dq * dq + f[v[j]];
  }
}

}  // namespace

Image<double> squared_distance_to_outside(const Image<std::uint8_t>& inside) {
  const int w = inside.width(), h = inside.height();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Pad by one pixel of "outside" on every side: the border counts as outside.
  const int pw = w + 2, ph = h + 2;
  std::vector<double> grid(static_cast<std::size_t>(pw) * ph, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) grid[static_cast<std::size_t>(y + 1) * pw + x + 1] = inside(x, y) ? kInf : 0;
  std::vector<double> f, d, z;
  std::vector<int> v;
  // Columns, then rows.
  f.resize(static_cast<std::size_t>(ph));
  for (int x = 0; x < pw; ++x) {
    for (int y = 0; y < ph; ++y) f[y] = grid[static_cast<std::size_t>(y) * pw + x];
    dt_1d(f, d, v, z);
    for (int y = 0; y < ph; ++y) grid[static_cast<std::size_t>(y) * pw + x] = d[y];
  }
  f.resize(static_cast<std::size_t>(pw));
  for (int y = 0; y < ph; ++y) {
    for (int x = 0; x < pw; ++x) f[x] = grid[static_cast<std::size_t>(y) * pw + x];
    dt_1d(f, d, v, z);
    for (int x = 0; x < pw; ++x) grid[static_cast<std::size_t>(y) * pw + x] = d[x];
  }
  Image<double> out(w, h, 0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      out(x, y) = inside(x, y) ? grid[static_cast<std::size_t>(y + 1) * pw + x + 1] : 0;
  return out;
}

std::vector<SegmentAnchor> segment_anchors(const Image<std::uint16_t>& segment, std::int64_t min_pixels) {
  const int w = segment.width(), h = segment.height();
  struct Tally {
    std::int64_t n = 0;
    double sx = 0, sy = 0;
  };
  std::map<std::uint16_t, Tally> tallies;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (const std::uint16_t s = segment(x, y)) {
        Tally& t = tallies[s];
        ++t.n, t.sx += x + 0.5, t.sy += y + 0.5;
      }
  std::vector<SegmentAnchor> out;
  Image<std::uint8_t> mask(w, h, 0);
  for (const auto& [id, tally] : tallies) {
    if (tally.n < min_pixels) continue;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) mask(x, y) = segment(x, y) == id;
    const Image<double> d2 = squared_distance_to_outside(mask);
    const Eigen::Vector2d centroid(tally.sx / tally.n, tally.sy / tally.n);
    double best = -1, best_centre = INFINITY;
    Eigen::Vector2d at(0, 0);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (!mask(x, y)) continue;
        const Eigen::Vector2d p(x + 0.5, y + 0.5);
        const double c = (p - centroid).squaredNorm();
        if (d2(x, y) > best || (d2(x, y) == best && c < best_centre))
          best = d2(x, y), best_centre = c, at = p;
      }
    out.push_back({id, at, std::sqrt(best), tally.n});
  }
  return out;
}

std::string to_string(const SegmentAnchor& a) {
  char text[160];
  std::snprintf(text, sizeof text, "segment %u at (%.1f, %.1f) px, %.1f px deep, %lld px",
                unsigned(a.segment), a.image_px.x(), a.image_px.y(), a.depth_px,
                static_cast<long long>(a.pixels));
  return text;
}

}  // namespace siv
