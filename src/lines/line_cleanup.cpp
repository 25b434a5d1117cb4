// A draughtsman's clean-up of outline pieces (issue 17): ghosts, tiny loops, near-miss gaps, T- and Y-junctions,
// loose specks. Small numbers of pieces (hundreds), so the nearest pairs are found by brute force over ends.
#include "lines/line_cleanup.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "lines/edge_chain.h"
#include "lines/hausdorff.h"

namespace siv {
namespace {

LineRole rank(const LinePiece& p) {
  LineRole r = LineRole::Crease;
  for (const LineRole x : p.role) r = std::min(r, x);
  return r;
}

double hw(const LineCleanupParams& c, LineRole r) { return c.half_width_px[static_cast<int>(r)]; }

// The end of an open piece: its point and the unit direction out of the piece there (from a point about 3 px in).
struct End {
  std::size_t piece;
  bool at_back;
  Eigen::Vector2d p, out;
  LineRole role;
};

End end_of(const std::vector<LinePiece>& pieces, std::size_t i, bool at_back) {
  const LinePiece& c = pieces[i];
  const std::size_t n = c.points.size();
  const std::size_t e = at_back ? n - 1 : 0;
  Eigen::Vector2d q = c.points[e];
  double walked = 0;
  for (std::size_t k = 1; k < n; ++k) {
    const std::size_t j = at_back ? n - 1 - k : k;
    walked = (c.points[j] - c.points[e]).norm();
    q = c.points[j];
    if (walked >= 3) break;
  }
  Eigen::Vector2d out = c.points[e] - q;
  out = out.norm() > 0 ? Eigen::Vector2d(out.normalized()) : Eigen::Vector2d(0, 0);
  return {i, at_back, c.points[e], out, c.role[e]};
}

// The piece reversed.
LinePiece reversed(LinePiece p) {
  std::reverse(p.points.begin(), p.points.end());
  std::reverse(p.role.begin(), p.role.end());
  return p;
}

struct Target {
  std::size_t piece;
  Eigen::Vector2d point;
  double gap;  // edge to edge, px
};

// The nearest point, ahead of end `e`, on any other line (or on its own piece farther than `own_skip_px` along
// it) whose stroke edge lies within the snap distance: join_gap, or ghost + join_gap towards a more dominant line.
std::optional<Target> snap_target(const std::vector<LinePiece>& pieces, const std::vector<char>& alive, const End& e,
                                  const LineCleanupParams& c) {
  std::optional<Target> best;
  const double reach = c.ghost_px + c.join_gap_px + 2 * std::max({c.half_width_px[0], c.half_width_px[1], c.half_width_px[2]});
  for (std::size_t j = 0; j < pieces.size(); ++j) {
    if (!alive[j]) continue;
    const LinePiece& q = pieces[j];
    const std::size_t n = q.points.size();
    // Skip own points near this end: along the piece within 3 reach of the end.
    std::vector<char> skip;
    if (j == e.piece) {
      skip.assign(n, 0);
      double s = 0;
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t idx = e.at_back ? n - 1 - k : k;
        if (k > 0) s += (q.points[idx] - q.points[e.at_back ? idx + 1 : idx - 1]).norm();
        skip[idx] = s < 3 * reach + c.min_piece_px;
      }
    }
    const std::size_t segs = q.closed ? n : n - 1;
    for (std::size_t k = 0; k < segs; ++k) {
      const std::size_t k1 = (k + 1) % n;
      if (!skip.empty() && (skip[k] || skip[k1])) continue;
      const Eigen::Vector2d a = q.points[k], b = q.points[k1];
      const Eigen::Vector2d ab = b - a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp((e.p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const Eigen::Vector2d x = a + t * ab;
      const double d = (x - e.p).norm();
      if (d > reach + c.join_gap_px) continue;
      const LineRole tr = q.role[t < 0.5 ? k : k1];
      const double gap = d - hw(c, e.role) - hw(c, tr);
      const double limit = (tr < e.role ? c.ghost_px : 0.0) + c.join_gap_px;
      if (gap >= limit) continue;
      // Ahead: within about 70 degrees of the end's direction, unless the strokes already touch.
      if (gap > 0.25 * c.join_gap_px && d > 0 && e.out.dot((x - e.p) / d) < 0.35) continue;
      if (!best || gap < best->gap) best = Target{j, x, gap};
    }
  }
  return best;
}

// A small open piece that curls: less than min_loop_px across, and either more than twice as long as it is
// across (it folds back on itself: a hook) or touching itself (two of its points more than 3 reaches apart along it
// lie closer than one reach on the page: their strokes' half widths plus a quarter join gap), so its ink
// closes round a speck of paper or folds into a wedge: a scribble, not a line.
bool is_small_curl(const LinePiece& p, const LineCleanupParams& c) {
  if (p.closed || p.points.size() < 3) return false;
  Eigen::Vector2d lo = p.points.front(), hi = lo;
  for (const Eigen::Vector2d& q : p.points) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  if (!((hi - lo).norm() < c.min_loop_px)) return false;
  if (piece_length(p) > 2 * (hi - lo).norm()) return true;  // folds back on itself: a hook, not a line
  std::vector<double> arc(p.points.size(), 0);
  for (std::size_t k = 1; k < p.points.size(); ++k) arc[k] = arc[k - 1] + (p.points[k] - p.points[k - 1]).norm();
  for (std::size_t i = 0; i < p.points.size(); ++i)
    for (std::size_t j = i + 1; j < p.points.size(); ++j) {
      const double reach = hw(c, p.role[i]) + hw(c, p.role[j]) + 0.25 * c.join_gap_px;
      if (arc[j] - arc[i] > 3 * reach && (p.points[j] - p.points[i]).norm() < reach) return true;
    }
  return false;
}

}  // namespace

double piece_length(const LinePiece& p) {
  double len = 0;
  for (std::size_t i = 1; i < p.points.size(); ++i) len += (p.points[i] - p.points[i - 1]).norm();
  if (p.closed && p.points.size() > 2) len += (p.points.front() - p.points.back()).norm();
  return len;
}

std::string to_string(const LinePiece& p) {
  std::ostringstream out;
  out.precision(4);
  out << "piece of " << p.points.size() << " points, " << piece_length(p) << " px, " << (p.closed ? "closed" : "open");
  return out.str();
}

std::vector<LinePiece> clean_lines(const std::vector<LinePiece>& input, const LineCleanupParams& c) {
  for (const double v : {c.ghost_px, c.join_gap_px, c.min_piece_px, c.min_loop_px, c.half_width_px[0],
                         c.half_width_px[1], c.half_width_px[2]})
    if (!(v >= 0) || !std::isfinite(v)) throw std::invalid_argument("clean_lines: distances must be finite and >= 0");
  for (const LinePiece& p : input)
    if (p.role.size() != p.points.size()) throw std::invalid_argument("clean_lines: " + to_string(p) + " has a role vector of another size");

  // (1) Ghosts: each role trimmed near the more dominant ones.
  std::vector<LinePiece> pieces;
  for (const LinePiece& p : input)
    if (p.points.size() >= 2 && rank(p) == LineRole::Silhouette) pieces.push_back(p);
  for (const LineRole r : {LineRole::Contour, LineRole::Crease}) {
    std::vector<EdgeChain> dominant, weaker;
    for (const LinePiece& p : pieces) dominant.push_back(EdgeChain{p.points, std::vector<double>(p.points.size(), 0), p.closed});
    for (const LinePiece& p : input) {
      if (p.points.size() < 2 || rank(p) != r) continue;
      EdgeChain e{p.points, {}, p.closed};
      for (const LineRole x : p.role) e.strength.push_back(static_cast<double>(x));
      weaker.push_back(std::move(e));
    }
    const std::vector<EdgeChain> kept = c.ghost_px > 0 ? remove_near_duplicates(dominant, weaker, c.ghost_px, 0) : weaker;
    for (const EdgeChain& e : kept) {
      if (e.points.size() < 2) continue;
      LinePiece p{e.points, {}, e.closed};
      for (const double s : e.strength) p.role.push_back(static_cast<LineRole>(static_cast<int>(s)));
      pieces.push_back(std::move(p));
    }
  }

  // (2) Small closed contours (again after the joins, which may close a piece).
  std::vector<LinePiece> next;
  const auto drop_small_loops = [&] {
    std::vector<LinePiece> out;
    for (LinePiece& p : pieces) {
      if (p.closed) {
        Eigen::Vector2d lo = p.points[0], hi = p.points[0];
        for (const Eigen::Vector2d& q : p.points) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
        if ((hi - lo).norm() < c.min_loop_px) continue;
      }
      out.push_back(std::move(p));
    }
    pieces = std::move(out);
  };
  drop_small_loops();

  // (3) Join ends that nearly meet, the nearest pair first.
  if (c.join_gap_px > 0) {
    std::vector<char> alive(pieces.size(), 1);
    for (;;) {
      std::vector<End> ends;
      for (std::size_t i = 0; i < pieces.size(); ++i)
        if (alive[i] && !pieces[i].closed) ends.push_back(end_of(pieces, i, false)), ends.push_back(end_of(pieces, i, true));
      double best_gap = std::numeric_limits<double>::infinity();
      std::size_t ba = 0, bb = 0;
      for (std::size_t a = 0; a < ends.size(); ++a)
        for (std::size_t b = a + 1; b < ends.size(); ++b) {
          const End &ea = ends[a], &eb = ends[b];
          const Eigen::Vector2d v = eb.p - ea.p;
          const double d = v.norm();
          const double gap = d - hw(c, ea.role) - hw(c, eb.role);
          if (gap >= c.join_gap_px || gap >= best_gap) continue;
          if (ea.piece == eb.piece && piece_length(pieces[ea.piece]) <= 3 * c.join_gap_px + 2 * hw(c, ea.role)) continue;
          if (gap > 0.25 * c.join_gap_px && d > 0 && (ea.out.dot(v / d) < -0.3 || eb.out.dot(-v / d) < -0.3)) continue;
          best_gap = gap, ba = a, bb = b;
        }
      if (!std::isfinite(best_gap)) break;
      const End ea = ends[ba], eb = ends[bb];
      if (ea.piece == eb.piece) {
        pieces[ea.piece].closed = true;
        continue;
      }
      LinePiece a = ea.at_back ? pieces[ea.piece] : reversed(pieces[ea.piece]);
      const LinePiece b = eb.at_back ? reversed(pieces[eb.piece]) : pieces[eb.piece];
      const bool same = (a.points.back() - b.points.front()).norm() < 1e-9;
      a.points.insert(a.points.end(), b.points.begin() + (same ? 1 : 0), b.points.end());
      a.role.insert(a.role.end(), b.role.begin() + (same ? 1 : 0), b.role.end());
      pieces[ea.piece] = std::move(a);
      alive[eb.piece] = 0;
    }
    next.clear();
    for (std::size_t i = 0; i < pieces.size(); ++i)
      if (alive[i]) next.push_back(std::move(pieces[i]));
    pieces = std::move(next);
    drop_small_loops();
  }

  // (4) Short loose pieces (neither end reaches another line).
  const auto drop_short = [&](const std::vector<char>& attached) {
    std::vector<LinePiece> out;
    for (std::size_t i = 0; i < pieces.size(); ++i)
      if (pieces[i].closed || attached[i] || (piece_length(pieces[i]) >= c.min_piece_px && !is_small_curl(pieces[i], c)))
        out.push_back(std::move(pieces[i]));
    pieces = std::move(out);
  };
  {
    std::vector<char> alive(pieces.size(), 1), reaches(pieces.size(), 0);
    for (std::size_t i = 0; i < pieces.size(); ++i)
      if (!pieces[i].closed && piece_length(pieces[i]) < c.min_piece_px)
        for (const bool back : {false, true})
          if (snap_target(pieces, alive, end_of(pieces, i, back), c)) reaches[i] = 1;
    drop_short(reaches);
  }

  // (5) Snap ends onto the line just ahead (T- and Y-junctions), then (6) drop what is still short and loose.
  {
    std::vector<char> alive(pieces.size(), 1), attached(pieces.size(), 0);
    std::vector<std::pair<std::size_t, std::optional<Target>>> snaps[2];
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      if (pieces[i].closed) continue;
      for (const bool back : {false, true}) snaps[back].push_back({i, snap_target(pieces, alive, end_of(pieces, i, back), c)});
    }
    for (const bool back : {false, true})
      for (const auto& [i, t] : snaps[back]) {
        if (!t) continue;
        LinePiece& p = pieces[i];
        // An end that snaps onto its own piece closes it round: that holds a small curl to nothing else.
        if (t->piece != i || !is_small_curl(p, c)) attached[i] = 1;
        if ((t->point - (back ? p.points.back() : p.points.front())).norm() < 1e-9) continue;
        if (back) {
          p.points.push_back(t->point);
          p.role.push_back(p.role.back());
        } else {
          p.points.insert(p.points.begin(), t->point);
          p.role.insert(p.role.begin(), p.role.front());
        }
      }
    drop_short(attached);
  }
  return pieces;
}

}  // namespace siv
