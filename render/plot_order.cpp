// Pen-plotter path planning (plot_order.h): a uniform grid over the path ends answers nearest-end queries
// for the greedy tour, the 2-opt candidate lists and the merging of touching ends.
#include "render/plot_order.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "core/error.h"

namespace siv::render {
namespace {

using Vec2 = Eigen::Vector2d;
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

// Points in square cells of about two points each, any of which can be switched off.
class PointGrid {
 public:
  PointGrid(std::span<const Vec2> points, const Vec2& also_cover) : points_(points.begin(), points.end()) {
    lo_ = hi_ = also_cover;
    for (const Vec2& p : points_) lo_ = lo_.cwiseMin(p), hi_ = hi_.cwiseMax(p);
    const Vec2 span = (hi_ - lo_).cwiseMax(Vec2(1e-6, 1e-6));
    const double cells = std::max(1.0, static_cast<double>(points_.size()) / 2);
    cell_ = std::max(std::sqrt(span.x() * span.y() / cells), 1e-3 * std::max(span.x(), span.y()));
    nx_ = std::clamp(static_cast<int>(span.x() / cell_) + 1, 1, 1 << 14);
    ny_ = std::clamp(static_cast<int>(span.y() / cell_) + 1, 1, 1 << 14);
    cell_ = std::max(span.x() / nx_, span.y() / ny_) * (1 + 1e-9);
    cells_.resize(static_cast<std::size_t>(nx_) * ny_);
    active_count_.assign(cells_.size(), 0);
    active_.assign(points_.size(), true);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const std::size_t c = cell_of(points_[i]);
      cells_[c].push_back(i);
      ++active_count_[c];
    }
  }

  void activate(std::size_t i) {
    if (active_[i]) return;
    active_[i] = true;
    ++active_count_[cell_of(points_[i])];
  }
  void remove(std::size_t i) {
    if (!active_[i]) return;
    active_[i] = false;
    --active_count_[cell_of(points_[i])];
  }

  // The nearest active point to q (ties: the lowest index), kNone when none is active.
  std::size_t nearest(const Vec2& q) const {
    std::size_t best = kNone;
    double best_d2 = std::numeric_limits<double>::infinity();
    const auto [cx, cy] = cell_xy(q);
    const int max_ring = std::max({cx, nx_ - 1 - cx, cy, ny_ - 1 - cy});
    for (int r = 0; r <= max_ring; ++r) {
      for_ring(cx, cy, r, [&](std::size_t c) {
        if (active_count_[c] == 0) return;
        for (std::size_t i : cells_[c]) {
          if (!active_[i]) continue;
          const double d2 = (points_[i] - q).squaredNorm();
          if (d2 < best_d2 || (d2 == best_d2 && i < best)) best_d2 = d2, best = i;
        }
      });
      // Every point in ring r + 1 or beyond lies at least r cells away from q's cell.
      if (best != kNone && std::sqrt(best_d2) <= r * cell_) break;
    }
    return best;
  }

  // The k nearest points to q that `keep` accepts (all points, active or not), nearest first.
  template <class Keep>
  std::vector<std::size_t> k_nearest(const Vec2& q, int k, Keep keep) const {
    std::vector<std::pair<double, std::size_t>> found;
    const auto [cx, cy] = cell_xy(q);
    const int max_ring = std::max({cx, nx_ - 1 - cx, cy, ny_ - 1 - cy});
    for (int r = 0; r <= max_ring; ++r) {
      for_ring(cx, cy, r, [&](std::size_t c) {
        for (std::size_t i : cells_[c])
          if (keep(i)) found.push_back({(points_[i] - q).squaredNorm(), i});
      });
      if (static_cast<int>(found.size()) >= k) {
        std::sort(found.begin(), found.end());
        if (std::sqrt(found[static_cast<std::size_t>(k) - 1].first) <= r * cell_) break;
      }
    }
    std::sort(found.begin(), found.end());
    std::vector<std::size_t> out;
    for (std::size_t j = 0; j < found.size() && static_cast<int>(j) < k; ++j) out.push_back(found[j].second);
    return out;
  }

  // The active points within `radius` of q, nearest first (ties: the lowest index).
  std::vector<std::size_t> within(const Vec2& q, double radius) const {
    std::vector<std::pair<double, std::size_t>> found;
    const auto [x0, y0] = cell_xy(q - Vec2(radius, radius));
    const auto [x1, y1] = cell_xy(q + Vec2(radius, radius));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        for (std::size_t i : cells_[static_cast<std::size_t>(y) * nx_ + x]) {
          const double d2 = (points_[i] - q).squaredNorm();
          if (active_[i] && d2 <= radius * radius) found.push_back({d2, i});
        }
    std::sort(found.begin(), found.end());
    std::vector<std::size_t> out;
    for (const auto& f : found) out.push_back(f.second);
    return out;
  }

 private:
  std::pair<int, int> cell_xy(const Vec2& p) const {
    const int x = std::clamp(static_cast<int>(std::floor((p.x() - lo_.x()) / cell_)), 0, nx_ - 1);
    const int y = std::clamp(static_cast<int>(std::floor((p.y() - lo_.y()) / cell_)), 0, ny_ - 1);
    return {x, y};
  }
  std::size_t cell_of(const Vec2& p) const {
    const auto [x, y] = cell_xy(p);
    return static_cast<std::size_t>(y) * nx_ + x;
  }
  // Calls f(cell) for the cells at Chebyshev distance exactly r from (cx, cy), inside the grid.
  template <class F>
  void for_ring(int cx, int cy, int r, F f) const {
    for (int y = cy - r; y <= cy + r; ++y) {
      if (y < 0 || y >= ny_) continue;
      const bool edge_row = y == cy - r || y == cy + r;
      for (int x = cx - r; x <= cx + r; x += (edge_row || r == 0) ? 1 : 2 * r) {
        if (x >= 0 && x < nx_) f(static_cast<std::size_t>(y) * nx_ + x);
      }
    }
  }

  std::vector<Vec2> points_;
  Vec2 lo_, hi_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::size_t>> cells_;
  std::vector<int> active_count_;
  std::vector<bool> active_;
};

bool is_tap(const PenPath& p) {
  return p.segments.size() == 1 && p.segments[0].p0 == p.segments[0].p3 &&
         p.segments[0].p1 == p.segments[0].p0 && p.segments[0].p2 == p.segments[0].p0;
}

PenSegment line_segment(const Vec2& a, const Vec2& b) {
  return {a, a + (b - a) / 3, a + 2 * (b - a) / 3, b};
}

}  // namespace

void PenPath::reverse() {
  std::reverse(segments.begin(), segments.end());
  for (PenSegment& s : segments) {
    std::swap(s.p0, s.p3);
    std::swap(s.p1, s.p2);
  }
}

double path_length(const PenPath& path) {
  double len = 0;
  for (const PenSegment& s : path.segments) {
    const bool straight = ((s.p1 - s.p0) - (s.p3 - s.p0) / 3).norm() < 1e-12 &&
                          ((s.p2 - s.p0) - 2 * (s.p3 - s.p0) / 3).norm() < 1e-12;
    if (straight) {
      len += (s.p3 - s.p0).norm();
      continue;
    }
    Vec2 prev = s.p0;
    for (int k = 1; k <= 16; ++k) {
      const double t = k / 16.0, u = 1 - t;
      const Vec2 p = u * u * u * s.p0 + 3 * u * u * t * s.p1 + 3 * u * t * t * s.p2 + t * t * t * s.p3;
      len += (p - prev).norm();
      prev = p;
    }
  }
  return len;
}

double pen_up_length(std::span<const PenPath> paths, const Eigen::Vector2d& home) {
  double len = 0;
  Vec2 at = home;
  for (const PenPath& p : paths) {
    len += (p.start() - at).norm();
    at = p.end();
  }
  return len;
}

double pen_down_length(std::span<const PenPath> paths) {
  double len = 0;
  for (const PenPath& p : paths) len += path_length(p);
  return len;
}

// ---------------------------------------------------------------------------------------------------------
// Merging touching ends

std::vector<PenPath> merge_touching(std::vector<PenPath> paths, double tolerance_pt) {
  if (!(tolerance_pt >= 0)) throw Error("merge_touching: the tolerance must be >= 0");
  const std::size_t n = paths.size();
  // End point ids: 2i = start of path i, 2i + 1 = its end (positions as given; chains only grow at them).
  std::vector<Vec2> ends(2 * n);
  for (std::size_t i = 0; i < n; ++i) ends[2 * i] = paths[i].start(), ends[2 * i + 1] = paths[i].end();
  PointGrid grid(ends, ends.empty() ? Vec2(0, 0) : ends[0]);
  for (std::size_t e = 0; e < 2 * n; ++e)
    grid.remove(e);  // an end becomes active once it is a chain's free end

  struct Chain {
    PenPath path;
    double length = 0, width_length = 0;
    std::size_t front = kNone, back = kNone;  // end point ids of its free ends
    bool alive = true;
  };
  std::vector<Chain> chains;
  std::vector<std::size_t> chain_of(2 * n, kNone);  // chain whose free end an end point is

  // Joins chain b onto chain a where a's free end `ea` touches b's free end `eb` (b dies).
  auto join = [&](std::size_t a, std::size_t ea, std::size_t b, std::size_t eb) {
    Chain& ca = chains[a];
    Chain& cb = chains[b];
    if (ea == ca.front) {  // make ea the back of a
      ca.path.reverse();
      std::swap(ca.front, ca.back);
    }
    if (eb == cb.back) {  // make eb the front of b
      cb.path.reverse();
      std::swap(cb.front, cb.back);
    }
    if (ca.path.end() != cb.path.start())
      ca.path.segments.push_back(line_segment(ca.path.end(), cb.path.start()));
    ca.path.segments.insert(ca.path.segments.end(), cb.path.segments.begin(), cb.path.segments.end());
    ca.length += cb.length;
    ca.width_length += cb.width_length;
    grid.remove(ea);
    grid.remove(eb);
    chain_of[ea] = chain_of[eb] = kNone;
    ca.back = cb.back;
    chain_of[ca.back] = a;
    cb.alive = false;
  };
  // The nearest free end of another chain within the tolerance of end point e (of chain self).
  auto touching = [&](std::size_t e, std::size_t self) -> std::size_t {
    for (std::size_t f : grid.within(ends[e], tolerance_pt))
      if (chain_of[f] != self && chain_of[f] != kNone) return f;
    return kNone;
  };

  for (std::size_t i = 0; i < n; ++i) {
    const double len = path_length(paths[i]), width = paths[i].width_pt;
    const bool tap = is_tap(paths[i]);
    chains.push_back({std::move(paths[i]), len, len * width, 2 * i, 2 * i + 1, true});
    std::size_t self = chains.size() - 1;
    chain_of[2 * i] = chain_of[2 * i + 1] = self;
    if (tap) continue;
    // Its start onto an earlier chain's free end, then its end: the earlier chain takes it in.
    if (const std::size_t f = touching(2 * i, self); f != kNone) {
      const std::size_t a = chain_of[f];
      join(a, f, self, 2 * i);
      self = a;
    }
    if (const std::size_t f = touching(2 * i + 1, self); f != kNone) {
      const std::size_t b = chain_of[f];
      if (b < self)
        join(b, f, self, 2 * i + 1);
      else
        join(self, 2 * i + 1, b, f);
    }
    // Its ends that are still free ends can be found by the paths after it.
    for (std::size_t e : {2 * i, 2 * i + 1})
      if (chain_of[e] != kNone) grid.activate(e);
  }
  std::vector<PenPath> out;
  for (Chain& ch : chains) {
    if (!ch.alive) continue;
    if (ch.length > 0) ch.path.width_pt = ch.width_length / ch.length;
    out.push_back(std::move(ch.path));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// Ordering

std::vector<PenPath> order_paths(std::vector<PenPath> paths, const Eigen::Vector2d& home,
                                 const PlotOrderParams& params) {
  // Greedy nearest neighbour: from where the pen is, the nearest free path end next.
  const std::size_t n = paths.size();
  std::vector<Vec2> ends(2 * n);
  for (std::size_t i = 0; i < n; ++i) ends[2 * i] = paths[i].start(), ends[2 * i + 1] = paths[i].end();
  PointGrid grid(ends, home);
  std::vector<PenPath> out;
  out.reserve(n);
  Vec2 at = home;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t e = grid.nearest(at);
    const std::size_t i = e / 2;
    grid.remove(2 * i);
    grid.remove(2 * i + 1);
    if (e % 2 == 1) paths[i].reverse();
    at = paths[i].end();
    out.push_back(std::move(paths[i]));
  }
  two_opt(out, home, params);
  return out;
}

// 2-opt on open paths: reversing the run l..r (each path in it flipped) keeps the travel inside the run and
// changes only its two boundary links, A = end(l - 1) (or home) -> start(l) and end(r) -> start(r + 1) = D:
// gain = |A - start(l)| + |end(r) - D| - |A - end(r)| - |start(l) - D| (the last link is absent at the end).
// Candidates: r such that end(r) is among the nearest ends of A, and l such that start(l) is among the
// nearest ends of D. Moves are taken only when they gain, so the travel never grows.
void two_opt(std::vector<PenPath>& paths, const Eigen::Vector2d& home, const PlotOrderParams& params) {
  if (params.neighbours < 1 || params.max_passes < 0)
    throw Error("two_opt: neighbours must be >= 1, max_passes >= 0");
  const std::size_t n = paths.size();
  if (n < 2) return;
  // Fixed geometry: end point ids 2p (path p's first point as given) and 2p + 1 (its last); 2n is home.
  std::vector<Vec2> pts(2 * n + 1);
  for (std::size_t p = 0; p < n; ++p) pts[2 * p] = paths[p].start(), pts[2 * p + 1] = paths[p].end();
  pts[2 * n] = home;
  const std::span<const Vec2> ends(pts.data(), 2 * n);
  const PointGrid grid(ends, home);
  std::vector<std::vector<std::size_t>> near(2 * n + 1);
  for (std::size_t e = 0; e <= 2 * n; ++e)
    near[e] = grid.k_nearest(pts[e], params.neighbours,
                             [&](std::size_t f) { return e == 2 * n || f / 2 != e / 2; });

  // The tour: seq[i] = path at position i, flipped[p] = drawn from its last point to its first.
  std::vector<std::size_t> seq(n), pos(n);
  std::vector<bool> flipped(n, false);
  for (std::size_t i = 0; i < n; ++i) seq[i] = pos[i] = i;
  auto start_id = [&](std::size_t i) { return 2 * seq[i] + (flipped[seq[i]] ? 1 : 0); };
  auto end_id = [&](std::size_t i) { return 2 * seq[i] + (flipped[seq[i]] ? 0 : 1); };
  auto d = [&](std::size_t a, std::size_t b) { return (pts[a] - pts[b]).norm(); };
  auto gain = [&](std::size_t l, std::size_t r) {
    const std::size_t a = l == 0 ? 2 * n : end_id(l - 1), b = start_id(l), c = end_id(r);
    double g = d(a, b) - d(a, c);
    if (r + 1 < n) {
      const std::size_t dd = start_id(r + 1);
      g += d(c, dd) - d(b, dd);
    }
    return g;
  };
  auto reverse_run = [&](std::size_t l, std::size_t r) {
    std::reverse(seq.begin() + static_cast<std::ptrdiff_t>(l),
                 seq.begin() + static_cast<std::ptrdiff_t>(r) + 1);
    for (std::size_t i = l; i <= r; ++i) {
      flipped[seq[i]] = !flipped[seq[i]];
      pos[seq[i]] = i;
    }
  };
  const double eps = 1e-9;
  for (int pass = 0; pass < params.max_passes; ++pass) {
    bool improved = false;
    for (std::size_t l = 0; l < n; ++l) {
      // New link A -> end(r) for an r >= l whose end is near A.
      const std::size_t a = l == 0 ? 2 * n : end_id(l - 1);
      for (std::size_t f : near[a]) {
        const std::size_t r = pos[f / 2];
        if (r < l || end_id(r) != f) continue;
        if (gain(l, r) > eps) {
          reverse_run(l, r);
          improved = true;
          break;
        }
      }
      // New link start(l') -> D = start(l + 1) for an l' <= l whose start is near D (the run l'..l).
      if (l + 1 < n) {
        const std::size_t dd = start_id(l + 1);
        for (std::size_t f : near[dd]) {
          const std::size_t l2 = pos[f / 2];
          if (l2 > l || start_id(l2) != f) continue;
          if (gain(l2, l) > eps) {
            reverse_run(l2, l);
            improved = true;
            break;
          }
        }
      }
    }
    if (!improved) break;
  }
  std::vector<PenPath> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(std::move(paths[seq[i]]));
    if (flipped[seq[i]]) out.back().reverse();
  }
  paths = std::move(out);
}

}  // namespace siv::render
