// Hausdorff distance between point sets and the removal of duplicate edges (thesis 6.5.2). The thesis
// compared chains by brute force; here uniform grids answer nearest-point and near-segment queries.
#include "lines/hausdorff.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/rng.h"

namespace siv {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The one squared distance every path uses, so fast and brute-force results agree to the last bit.
inline double squared_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
  const double dx = p.x() - q.x(), dy = p.y() - q.y();
  return dx * dx + dy * dy;
}

void require_finite(const std::vector<Eigen::Vector2d>& points, const char* what) {
  for (const Eigen::Vector2d& p : points)
    if (!p.allFinite()) throw std::invalid_argument(std::string(what) + ": a point is not finite");
}

// Axis-aligned bounds of a point set (not empty).
struct Bounds {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(kInf), hi = Eigen::Vector2d::Constant(-kInf);
  void add(const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

// The geometry of a uniform grid: cell (i, j) covers [origin + (i, j) * cell, origin + (i + 1, j + 1) * cell).
struct Frame {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double cell = 1;
  int nx = 0, ny = 0;

  // Cell column / row of a coordinate, clamped to the grid (a point outside lies in the nearest border cell).
  int column(double x) const { return clamp_index(std::floor((x - origin.x()) / cell), nx); }
  int row(double y) const { return clamp_index(std::floor((y - origin.y()) / cell), ny); }
  static int clamp_index(double f, int n) { return static_cast<int>(std::clamp(f, 0.0, static_cast<double>(n - 1))); }
};

// A frame over `bounds` with cells of at least `cell`, doubled until there are at most `max_cells`.
Frame make_frame(const Bounds& bounds, double cell, double max_cells) {
  Frame f;
  f.origin = bounds.lo;
  const Eigen::Vector2d extent = bounds.hi - bounds.lo;
  f.cell = cell;
  while ((std::floor(extent.x() / f.cell) + 1) * (std::floor(extent.y() / f.cell) + 1) > max_cells) f.cell *= 2;
  f.nx = static_cast<int>(std::floor(extent.x() / f.cell)) + 1;
  f.ny = static_cast<int>(std::floor(extent.y() / f.cell)) + 1;
  return f;
}

// Search rings of cells around q's cell for the smallest squared distance, calling scan(column, row, best_sq)
// for each cell (it lowers best_sq). Stops when best_sq <= stop_sq (the caller needs nothing smaller), when no
// unsearched cell can hold a point nearer than best, when every unsearched cell lies farther than `limit`, or
// when the grid is exhausted. The bound on unsearched cells is the gap from q to the searched block, less a
// margin far above rounding, so a stop never misses a nearer point.
template <class Scan>
double ring_search(const Frame& f, const Eigen::Vector2d& q, double stop_sq, double limit, Scan&& scan) {
  const int cx = f.column(q.x()), cy = f.row(q.y());
  const double margin = 1e-9 * (std::abs(q.x()) + std::abs(q.y()) + std::abs(f.origin.x()) + std::abs(f.origin.y()) +
                                f.cell * (f.nx + f.ny));
  double best_sq = kInf;
  for (int r = 0;; ++r) {
    // Scan ring r: the border of the (2r + 1)^2 block around (cx, cy), clipped to the grid
    const int x0 = cx - r, x1 = cx + r, y0 = cy - r, y1 = cy + r;
    if (r == 0) {
      scan(cx, cy, best_sq);
    } else {
      const int xa = std::max(x0, 0), xb = std::min(x1, f.nx - 1);
      if (y0 >= 0)
        for (int x = xa; x <= xb; ++x) scan(x, y0, best_sq);
      if (y1 < f.ny)
        for (int x = xa; x <= xb; ++x) scan(x, y1, best_sq);
      const int ya = std::max(y0 + 1, 0), yb = std::min(y1 - 1, f.ny - 1);
      if (x0 >= 0)
        for (int y = ya; y <= yb; ++y) scan(x0, y, best_sq);
      if (x1 < f.nx)
        for (int y = ya; y <= yb; ++y) scan(x1, y, best_sq);
    }
    if (best_sq <= stop_sq) return best_sq;

    // Lower bound on the distance to any point outside the searched block
    double gap = kInf;
    bool is_exhausted = true;
    if (x1 + 1 < f.nx) gap = std::min(gap, f.origin.x() + (x1 + 1) * f.cell - q.x()), is_exhausted = false;
    if (x0 - 1 >= 0) gap = std::min(gap, q.x() - (f.origin.x() + x0 * f.cell)), is_exhausted = false;
    if (y1 + 1 < f.ny) gap = std::min(gap, f.origin.y() + (y1 + 1) * f.cell - q.y()), is_exhausted = false;
    if (y0 - 1 >= 0) gap = std::min(gap, q.y() - (f.origin.y() + y0 * f.cell)), is_exhausted = false;
    if (is_exhausted) return best_sq;
    gap -= margin;
    if (gap > limit) return best_sq;
    if (gap > 0 && gap * gap >= best_sq) return best_sq;
  }
}

// Points bucketed by cell in one array (compressed rows): cell c holds points[start[c] .. start[c + 1]).
struct PackedGrid {
  Frame frame;
  std::vector<std::int32_t> start;
  std::vector<Eigen::Vector2d> points;

  // About one cell per point: the cell side is the larger of the area and the length per point, so a
  // set spread along a line or over an area both get a grid of at most 3n + 1 cells.
  explicit PackedGrid(const std::vector<Eigen::Vector2d>& pts) {
    Bounds bounds;
    for (const Eigen::Vector2d& p : pts) bounds.add(p);
    const Eigen::Vector2d extent = bounds.hi - bounds.lo;
    const double n = static_cast<double>(pts.size());
    double cell = std::max(std::sqrt(extent.x() * extent.y() / n), std::max(extent.x(), extent.y()) / n);
    if (!(cell > 0)) cell = 1;  // all points equal
    frame = make_frame(bounds, cell, 3 * n + 1);

    // Count per cell, prefix sums, then fill
    std::vector<std::int32_t> cell_of(pts.size());
    start.assign(static_cast<std::size_t>(frame.nx) * frame.ny + 1, 0);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      cell_of[i] = frame.row(pts[i].y()) * frame.nx + frame.column(pts[i].x());
      ++start[static_cast<std::size_t>(cell_of[i]) + 1];
    }
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
    points.resize(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) points[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] = pts[i];
  }
};

// h(a, grid's points) folded into `worst_sq`: max(worst_sq, max over a of the squared distance to the nearest
// point). A point of a whose search already found something no farther than worst_sq stops early (it cannot
// raise the maximum); points are visited in a fixed pseudo-random order so the maximum grows early.
double directed_squared(const std::vector<Eigen::Vector2d>& a, const PackedGrid& grid, double worst_sq) {
  std::vector<std::uint32_t> order(a.size());
  std::iota(order.begin(), order.end(), 0u);
  Pcg32 rng = derive_stream(0x4a05d0, 652);  // fixed: the result does not depend on it, only the speed
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.next_u32() % i]);

  const Frame& f = grid.frame;
  for (const std::uint32_t k : order) {
    const Eigen::Vector2d& q = a[k];
    const double best_sq = ring_search(f, q, worst_sq, kInf, [&](int x, int y, double& best) {
      const std::size_t c = static_cast<std::size_t>(y) * f.nx + x;
      for (std::int32_t i = grid.start[c]; i < grid.start[c + 1]; ++i)
        best = std::min(best, squared_distance(q, grid.points[static_cast<std::size_t>(i)]));
    });
    worst_sq = std::max(worst_sq, best_sq);
  }
  return worst_sq;
}

double directed_squared_brute(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b, double worst_sq) {
  for (const Eigen::Vector2d& p : a) {
    double best = kInf;
    for (const Eigen::Vector2d& q : b) best = std::min(best, squared_distance(p, q));
    worst_sq = std::max(worst_sq, best);
  }
  return worst_sq;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------------
// Hausdorff distance

double hausdorff_distance(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  require_finite(a, "hausdorff_distance");
  require_finite(b, "hausdorff_distance");
  if (a.empty() && b.empty()) return 0;
  if (a.empty() || b.empty()) return kInf;
  // h(a, b) first; h(b, a) then only needs to know where it exceeds h(a, b)
  const double worst_sq = directed_squared(a, PackedGrid(b), -1);
  return std::sqrt(directed_squared(b, PackedGrid(a), worst_sq));
}

double hausdorff_distance_brute(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  require_finite(a, "hausdorff_distance_brute");
  require_finite(b, "hausdorff_distance_brute");
  if (a.empty() && b.empty()) return 0;
  if (a.empty() || b.empty()) return kInf;
  return std::sqrt(directed_squared_brute(b, a, directed_squared_brute(a, b, -1)));
}

// ---------------------------------------------------------------------------------------------------------------
// PointGrid

PointGrid::PointGrid(const std::vector<EdgeChain>& chains, double cell_px) : cell_(cell_px), origin_(0, 0) {
  if (!(cell_px > 0) || !std::isfinite(cell_px))
    throw std::invalid_argument("PointGrid: cell_px must be positive and finite, got " + std::to_string(cell_px));
  Bounds bounds;
  std::size_t n = 0;
  for (const EdgeChain& chain : chains) {
    require_finite(chain.points, "PointGrid");
    for (const Eigen::Vector2d& p : chain.points) bounds.add(p);
    n += chain.points.size();
  }
  if (n == 0) return;  // nx_ = ny_ = 0: every query answers +infinity

  // Cells of cell_px, widened where the points spread so far that the grid would outgrow them
  const Frame f = make_frame(bounds, cell_px, std::max(4.0 * static_cast<double>(n), 65536.0));
  cell_ = f.cell;
  origin_ = f.origin;
  nx_ = f.nx;
  ny_ = f.ny;
  cells_.assign(static_cast<std::size_t>(nx_) * ny_, {});
  for (const EdgeChain& chain : chains)
    for (const Eigen::Vector2d& p : chain.points)
      cells_[static_cast<std::size_t>(f.row(p.y())) * nx_ + f.column(p.x())].push_back(p);
}

double PointGrid::nearest_distance(const Eigen::Vector2d& p, double max_px) const {
  if (!p.allFinite()) throw std::invalid_argument("PointGrid::nearest_distance: the query point is not finite");
  if (std::isnan(max_px)) throw std::invalid_argument("PointGrid::nearest_distance: max_px is NaN");
  if (nx_ == 0) return kInf;
  const Frame f{origin_, cell_, nx_, ny_};
  const double best_sq = ring_search(f, p, 0, max_px, [&](int x, int y, double& best) {
    for (const Eigen::Vector2d& q : cells_[static_cast<std::size_t>(y) * nx_ + x]) best = std::min(best, squared_distance(p, q));
  });
  const double d = std::sqrt(best_sq);
  return d <= max_px ? d : kInf;
}

// ---------------------------------------------------------------------------------------------------------------
// Removal of near duplicates

namespace {

struct Segment {
  Eigen::Vector2d p0, p1;
};

double squared_distance_to_segment(const Eigen::Vector2d& p, const Segment& s) {
  const Eigen::Vector2d d = s.p1 - s.p0;
  const double len_sq = d.squaredNorm();
  const double t = len_sq > 0 ? std::clamp((p - s.p0).dot(d) / len_sq, 0.0, 1.0) : 0.0;
  return squared_distance(s.p0 + t * d, p);
}

// The segments of the dominant chains (a lone point is a segment of length 0; a closed chain adds its
// closing segment, as chain_length counts it) bucketed into cells no narrower than the reach, packed in one
// array: cell c lists segments ids[start[c] .. start[c + 1]).
struct SegmentGrid {
  Frame frame;
  std::vector<Segment> segments;
  std::vector<std::int32_t> start, ids;

  SegmentGrid(const std::vector<EdgeChain>& chains, double reach) {
    for (const EdgeChain& chain : chains) {
      require_finite(chain.points, "remove_near_duplicates");
      const std::vector<Eigen::Vector2d>& p = chain.points;
      if (p.size() == 1) segments.push_back({p[0], p[0]});
      for (std::size_t i = 1; i < p.size(); ++i) segments.push_back({p[i - 1], p[i]});
      if (chain.closed && p.size() > 2) segments.push_back({p.back(), p.front()});
    }
    if (segments.empty()) return;
    Bounds bounds;
    for (const Segment& s : segments) bounds.add(s.p0), bounds.add(s.p1);
    // At most about 4 cells per segment: with 2^20 cells of the reach (2 px over 2048^2) siv_hausdorff_bench's
    // dedupe took 58 ms, almost all clearing memory; with 4 per segment (8 px cells) it takes 2.3 ms
    frame = make_frame(bounds, reach, 4.0 * static_cast<double>(segments.size()) + 1024);
    const std::size_t n_cells = static_cast<std::size_t>(frame.nx) * frame.ny;

    // A segment enters every cell that the bounding box of one of its pieces (each no longer than a cell) touches
    std::vector<std::pair<std::int32_t, std::int32_t>> entries;  // (cell, segment)
    std::vector<std::int32_t> mine;
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const Segment& s = segments[k];
      const Eigen::Vector2d d = s.p1 - s.p0;
      const int pieces = std::max(1, static_cast<int>(std::ceil(d.norm() / frame.cell)));
      mine.clear();
      for (int j = 0; j < pieces; ++j) {
        const Eigen::Vector2d a = s.p0 + d * (static_cast<double>(j) / pieces);
        const Eigen::Vector2d b = j + 1 == pieces ? s.p1 : Eigen::Vector2d(s.p0 + d * (static_cast<double>(j + 1) / pieces));
        const int xa = frame.column(std::min(a.x(), b.x())), xb = frame.column(std::max(a.x(), b.x()));
        const int ya = frame.row(std::min(a.y(), b.y())), yb = frame.row(std::max(a.y(), b.y()));
        for (int y = ya; y <= yb; ++y)
          for (int x = xa; x <= xb; ++x) mine.push_back(y * frame.nx + x);
      }
      std::sort(mine.begin(), mine.end());
      mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
      for (const std::int32_t c : mine) entries.emplace_back(c, static_cast<std::int32_t>(k));
    }
    start.assign(n_cells + 1, 0);
    for (const auto& [c, k] : entries) ++start[static_cast<std::size_t>(c) + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    ids.resize(entries.size());
    for (const auto& [c, k] : entries) ids[static_cast<std::size_t>(start[static_cast<std::size_t>(c)]++)] = k;
    std::copy_backward(start.begin(), start.end() - 1, start.end());  // the cursors ended at the next cell's start
    start[0] = 0;
  }

  // Whether some segment passes strictly closer than `reach` to p. A segment point that near lies in a column
  // between those of p.x -+ reach (the column of a coordinate grows with it), and every cell its piece spans
  // lists the segment; the 0.1 % widening absorbs the rounding of p.x -+ reach.
  bool is_within(const Eigen::Vector2d& p, double reach) const {
    if (segments.empty()) return false;
    const double r = reach * 1.001;
    const Eigen::Vector2d far_corner = frame.origin + frame.cell * Eigen::Vector2d(frame.nx, frame.ny);
    if (p.x() + r < frame.origin.x() || p.y() + r < frame.origin.y() || p.x() - r > far_corner.x() || p.y() - r > far_corner.y())
      return false;
    const int xa = frame.column(p.x() - r), xb = frame.column(p.x() + r);
    const int ya = frame.row(p.y() - r), yb = frame.row(p.y() + r);
    const double reach_sq = reach * reach;
    for (int y = ya; y <= yb; ++y)
      for (int x = xa; x <= xb; ++x) {
        const std::size_t c = static_cast<std::size_t>(y) * frame.nx + x;
        for (std::int32_t i = start[c]; i < start[c + 1]; ++i)
          if (squared_distance_to_segment(p, segments[static_cast<std::size_t>(ids[static_cast<std::size_t>(i)])]) < reach_sq)
            return true;
      }
    return false;
  }
};

// Appends chain's points [first, first + count) (indices modulo the size) as an open piece if it is long enough.
void emit_piece(const EdgeChain& chain, std::size_t first, std::size_t count, double min_length_px, std::vector<EdgeChain>& out) {
  EdgeChain piece;
  piece.points.reserve(count);
  piece.strength.reserve(count);
  const std::size_t n = chain.points.size();
  for (std::size_t i = 0; i < count; ++i) {
    piece.points.push_back(chain.points[(first + i) % n]);
    piece.strength.push_back(chain.strength[(first + i) % n]);
  }
  if (chain_length(piece) >= min_length_px) out.push_back(std::move(piece));
}

}  // namespace

std::vector<EdgeChain> remove_near_duplicates(const std::vector<EdgeChain>& dominant, const std::vector<EdgeChain>& weaker,
                                              double threshold_px, double min_length_px) {
  if (!std::isfinite(threshold_px) || threshold_px < 0)
    throw std::invalid_argument("remove_near_duplicates: threshold_px must be finite and >= 0, got " + std::to_string(threshold_px));
  if (std::isnan(min_length_px)) throw std::invalid_argument("remove_near_duplicates: min_length_px is NaN");
  for (const EdgeChain& chain : weaker) {
    require_finite(chain.points, "remove_near_duplicates");
    if (chain.strength.size() != chain.points.size())
      throw std::invalid_argument("remove_near_duplicates: a weaker chain has " + std::to_string(chain.points.size()) +
                                  " points but " + std::to_string(chain.strength.size()) + " strength values");
  }
  if (threshold_px == 0) return weaker;  // nothing lies strictly closer than 0
  const SegmentGrid grid(dominant, threshold_px);

  std::vector<EdgeChain> out;
  std::vector<char> is_marked;
  for (const EdgeChain& chain : weaker) {
    // Mark the points strictly within the threshold of a dominant polyline
    const std::size_t n = chain.points.size();
    is_marked.assign(n, 0);
    std::size_t marked = 0;
    for (std::size_t i = 0; i < n; ++i) marked += static_cast<std::size_t>(is_marked[i] = grid.is_within(chain.points[i], threshold_px));
    if (marked == 0) {
      out.push_back(chain);  // untouched: passes whole, closed or not, whatever its length
      continue;
    }
    if (marked == n) continue;

    // Cut into the runs of unmarked points; a closed chain is read from its first marked point on, so the run
    // that wraps past the last point continues through the closing segment
    const std::size_t begin = chain.closed ? static_cast<std::size_t>(std::find(is_marked.begin(), is_marked.end(), 1) - is_marked.begin()) : 0;
    std::size_t run_start = 0, run_length = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = (begin + k) % n;
      if (is_marked[i]) {
        if (run_length > 0) emit_piece(chain, run_start, run_length, min_length_px, out);
        run_length = 0;
      } else {
        if (run_length == 0) run_start = i;
        ++run_length;
      }
    }
    if (run_length > 0) emit_piece(chain, run_start, run_length, min_length_px, out);
  }
  return out;
}

}  // namespace siv
