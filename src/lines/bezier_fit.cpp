// Fitting cubic Bézier chains to digitised curves: Schneider's algorithm (Graphics Gems 1990; thesis
// section 6.5.3) with corner detection first, end tangents from several neighbours, and G1 joints.
#include "lines/bezier_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "core/checks.h"
#include "core/error.h"

namespace siv {
namespace {

using Vec = Eigen::Vector2d;

constexpr double kPi = 3.14159265358979323846;
// Points each side for tangents: one-sided ones bend towards the curve's inside with more points, centre
// ones (symmetric chords) do not to first order, so they take more to average the noise out.
constexpr std::ptrdiff_t kOneSided = 4, kCentre = 8;

// One cubic: p0, c1, c2, p3.
struct Cubic {
  Vec p0, c1, c2, p3;
};

Vec eval(const Cubic& b, double t) {
  const double s = 1 - t;
  return s * s * s * b.p0 + 3 * s * s * t * b.c1 + 3 * s * t * t * b.c2 + t * t * t * b.p3;
}

Vec first_derivative(const Cubic& b, double t) {
  const double s = 1 - t;
  return 3 * (s * s * (b.c1 - b.p0) + 2 * s * t * (b.c2 - b.c1) + t * t * (b.p3 - b.c2));
}

Vec second_derivative(const Cubic& b, double t) {
  return 6 * ((1 - t) * (b.c2 - 2 * b.c1 + b.p0) + t * (b.p3 - 2 * b.c2 + b.c1));
}

// The points being fitted, after duplicates are dropped: open, or cyclic (index i means q[i mod m]).
struct Work {
  std::vector<Vec> q;
  std::vector<std::size_t> source;  // input index of each q
  bool is_closed = false;
  double tolerance = 0.5;
  double corner_span_px = 1;  // corner windows grow to at least this span (px) ...
  double span_px = 10;         // ... and no window reaches farther than this (px)

  std::size_t size() const { return q.size(); }
  const Vec& at(std::ptrdiff_t i) const {
    const auto m = static_cast<std::ptrdiff_t>(q.size());
    return q[static_cast<std::size_t>(((i % m) + m) % m)];
  }
};

// How many steps from i towards `step` (+1 or -1) a window takes: at least k_min and then until it spans
// min_span_px, at most k_max, never reaching farther than max_span_px (but at least one step), never more
// than `available`.
std::ptrdiff_t window_steps(const Work& w, std::ptrdiff_t i, int step, std::ptrdiff_t k_min, std::ptrdiff_t k_max,
                            double min_span_px, double max_span_px, std::ptrdiff_t available) {
  const std::ptrdiff_t hi = std::min(k_max, available);
  std::ptrdiff_t k = 1;
  while (k < hi) {
    if (k >= k_min && (w.at(i + step * k) - w.at(i)).norm() >= min_span_px) break;
    if ((w.at(i + step * (k + 1)) - w.at(i)).norm() > max_span_px) break;
    ++k;
  }
  return k;
}

// A unit vector from v, or from the fallbacks in turn when v is (nearly) zero.
Vec unit_or(const Vec& v, const Vec& fallback) {
  const double n = v.norm();
  if (n > 1e-12) return v / n;
  const double f = fallback.norm();
  return f > 0 ? Vec(fallback / f) : Vec(1, 0);
}

// Tangent leaving point i in direction `step` (+1: forward, -1: backward) from the points on that side only,
// at most `available` steps away: the sum of the chords to the next few points, so a noisy nearest point
// does not swing it.
Vec one_sided_tangent(const Work& w, std::ptrdiff_t i, int step, std::ptrdiff_t available) {
  const std::ptrdiff_t k = window_steps(w, i, step, kOneSided, kOneSided, 0, w.span_px, available);
  Vec sum = Vec::Zero();
  for (std::ptrdiff_t j = 1; j <= k; ++j) sum += w.at(i + step * j) - w.at(i);
  return unit_or(sum, w.at(i + step) - w.at(i));
}

// Tangent through point i (pointing forward) from up to `back` points before and `ahead` points after it:
// the sum of the symmetric chords p[i + j] - p[i - j], which has no first-order curvature bias.
Vec centre_tangent(const Work& w, std::ptrdiff_t i, std::ptrdiff_t back, std::ptrdiff_t ahead) {
  const std::ptrdiff_t available = std::min(back, ahead);
  if (available < 1) return ahead >= 1 ? one_sided_tangent(w, i, +1, ahead) : Vec(-one_sided_tangent(w, i, -1, back));
  const std::ptrdiff_t k = std::min(window_steps(w, i, +1, kCentre, kCentre, 0, w.span_px, available),
                                    window_steps(w, i, -1, kCentre, kCentre, 0, w.span_px, available));
  Vec sum = Vec::Zero();
  for (std::ptrdiff_t j = 1; j <= k; ++j) sum += w.at(i + j) - w.at(i - j);
  return unit_or(sum, w.at(i + 1) - w.at(i - 1));
}

// Turning angle at i (radians, 0 = straight on): between the summed chords of a short window behind and ahead.
double turning_angle(const Work& w, std::ptrdiff_t i, std::ptrdiff_t back, std::ptrdiff_t ahead, std::ptrdiff_t* reach) {
  const std::ptrdiff_t kb = window_steps(w, i, -1, 2, 6, w.corner_span_px, w.span_px, back);
  const std::ptrdiff_t ka = window_steps(w, i, +1, 2, 6, w.corner_span_px, w.span_px, ahead);
  *reach = std::max(kb, ka);
  Vec in = Vec::Zero(), out = Vec::Zero();
  for (std::ptrdiff_t j = 1; j <= kb; ++j) in += w.at(i) - w.at(i - j);
  for (std::ptrdiff_t j = 1; j <= ka; ++j) out += w.at(i + j) - w.at(i);
  const double cross = in.x() * out.y() - in.y() * out.x();
  return std::atan2(std::abs(cross), in.dot(out));
}

// Corners: points whose turning angle exceeds the threshold and is the largest within its window (the first
// of equal ones wins). Open chains have none at their ends.
std::vector<std::size_t> find_corners(const Work& w, double corner_angle, std::vector<double>* angles_out) {
  const auto m = static_cast<std::ptrdiff_t>(w.size());
  std::vector<double> angle(w.size(), 0.0);
  std::vector<std::ptrdiff_t> reach(w.size(), 0);
  const std::ptrdiff_t half = (m - 1) / 2;
  for (std::ptrdiff_t i = 0; i < m; ++i) {
    const std::ptrdiff_t back = w.is_closed ? half : i, ahead = w.is_closed ? half : m - 1 - i;
    if (back < 1 || ahead < 1) continue;
    angle[static_cast<std::size_t>(i)] = turning_angle(w, i, back, ahead, &reach[static_cast<std::size_t>(i)]);
  }
  std::vector<std::size_t> corners;
  for (std::ptrdiff_t i = 0; i < m; ++i) {
    const double a = angle[static_cast<std::size_t>(i)];
    if (!(a > corner_angle)) continue;
    bool is_max = true;
    for (std::ptrdiff_t j = -reach[static_cast<std::size_t>(i)]; j <= reach[static_cast<std::size_t>(i)] && is_max; ++j) {
      if (j == 0) continue;
      std::ptrdiff_t n = i + j;
      if (w.is_closed) n = ((n % m) + m) % m;
      if (n < 0 || n >= m) continue;
      const double b = angle[static_cast<std::size_t>(n)];
      // Ties go to the earlier index (cyclically for closed chains: the one found first from index 0).
      if (b > a || (b == a && n < i)) is_max = false;
    }
    if (is_max) corners.push_back(static_cast<std::size_t>(i));
  }
  if (angles_out) *angles_out = std::move(angle);
  return corners;
}

// Least-squares inner controls with fixed unit end tangents t1 (leaving p0) and t2 (leaving p3 backwards).
Cubic fit_cubic(const std::vector<Vec>& p, const std::vector<double>& u, const Vec& t1, const Vec& t2) {
  const Vec p0 = p.front(), p3 = p.back();
  const double chord = (p3 - p0).norm();
  double c00 = 0, c01 = 0, c11 = 0, x0 = 0, x1 = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double t = u[i], s = 1 - t;
    const double b0 = s * s * s, b1 = 3 * s * s * t, b2 = 3 * s * t * t, b3 = t * t * t;
    const Vec a1 = t1 * b1, a2 = t2 * b2;
    const Vec rest = p[i] - (p0 * (b0 + b1) + p3 * (b2 + b3));
    c00 += a1.dot(a1);
    c01 += a1.dot(a2);
    c11 += a2.dot(a2);
    x0 += a1.dot(rest);
    x1 += a2.dot(rest);
  }
  const double det = c00 * c11 - c01 * c01;
  double alpha1 = 0, alpha2 = 0;
  if (std::abs(det) > 1e-12 * std::max(1.0, c00 * c11)) {
    alpha1 = (x0 * c11 - x1 * c01) / det;
    alpha2 = (c00 * x1 - c01 * x0) / det;
  }
  // Degenerate or implausible handles: non-positive or tiny (a cusp), or crossing each other along the chord
  // (a loop). Fall back to a third of the chord on each side.
  const double eps = 1e-6 * chord;
  const Vec dir = chord > 0 ? Vec((p3 - p0) / chord) : Vec::Zero();
  const bool is_crossing = alpha1 * t1.dot(dir) - alpha2 * t2.dot(dir) > chord;
  if (!(alpha1 > eps) || !(alpha2 > eps) || is_crossing || !std::isfinite(alpha1) || !std::isfinite(alpha2)) {
    alpha1 = alpha2 = chord / 3;
  }
  return {p0, p0 + alpha1 * t1, p3 + alpha2 * t2, p3};
}

// Largest squared distance between p[i] and the curve at u[i], and where (the ends are exact, so an inner
// index whenever there is one).
std::pair<double, std::size_t> max_error(const Cubic& b, const std::vector<Vec>& p, const std::vector<double>& u) {
  double worst = 0;
  std::size_t at = p.size() / 2;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const double e = (eval(b, u[i]) - p[i]).squaredNorm();
    if (e > worst) {
      worst = e;
      at = i;
    }
  }
  return {worst, at};
}

// One Newton–Raphson step on (B(u) - p) . B'(u) = 0 for each parameter, kept in [0, 1].
void reparametrise(const Cubic& b, const std::vector<Vec>& p, std::vector<double>& u) {
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Vec d = eval(b, u[i]) - p[i], d1 = first_derivative(b, u[i]), d2 = second_derivative(b, u[i]);
    const double num = d.dot(d1), den = d1.dot(d1) + d.dot(d2);
    if (std::abs(den) > 1e-12) u[i] = std::clamp(u[i] - num / den, 0.0, 1.0);
  }
}

// How far point i sits off the smooth curve through its neighbours: the distance across the chain from p[i]
// to the mean of up to three symmetric pairs around it (at most `back` / `ahead` steps away). On a circle all
// points share the same small curvature offset, so among neighbours this ranks how noisy each one is.
double roughness(const Work& w, std::ptrdiff_t i, std::ptrdiff_t back, std::ptrdiff_t ahead) {
  const std::ptrdiff_t k = std::min<std::ptrdiff_t>({3, back, ahead});
  if (k < 1) return std::numeric_limits<double>::infinity();
  Vec mean = Vec::Zero();
  for (std::ptrdiff_t j = 1; j <= k; ++j) mean += w.at(i - j) + w.at(i + j);
  mean /= static_cast<double>(2 * k);
  const Vec along = unit_or(w.at(i + k) - w.at(i - k), w.at(i + 1) - w.at(i - 1));
  const Vec off = w.at(i) - mean;
  return std::abs(along.x() * off.y() - along.y() * off.x());
}

// A stretch of points [a, b] (indices into Work, cyclic for closed chains) and the unit tangents at its ends:
// t_start leaves p[a] into the stretch, t_end leaves p[b] backwards into it.
struct Stretch {
  std::ptrdiff_t a, b;
  Vec t_start, t_end;
};

// Fits one corner-free piece [lo, hi] with Schneider's recursion, appending the segments in order. Split
// tangents are estimated from neighbours anywhere within [lo, hi] (`unbounded`: a closed chain with no
// corners, whose neighbours wrap around).
void fit_piece(const Work& w, std::ptrdiff_t lo, std::ptrdiff_t hi, bool is_unbounded, const Vec& t_start,
               const Vec& t_end, int max_iterations, BezierChain& out) {
  const double tol2 = w.tolerance * w.tolerance;
  const double iterate2 = 16 * tol2;  // within 4 tolerances Newton is tried before splitting
  std::vector<Stretch> stack{{lo, hi, t_start, t_end}};
  std::vector<Vec> p;
  std::vector<double> u;
  while (!stack.empty()) {
    const Stretch s = stack.back();
    stack.pop_back();
    p.clear();
    for (std::ptrdiff_t i = s.a; i <= s.b; ++i) p.push_back(w.at(i));

    // Chord-length parameters and the first fit
    u.assign(p.size(), 0.0);
    for (std::size_t i = 1; i < p.size(); ++i) u[i] = u[i - 1] + (p[i] - p[i - 1]).norm();
    for (double& t : u) t /= u.back();
    Cubic best = fit_cubic(p, u, s.t_start, s.t_end);
    if (p.size() > 2) {
      auto [err, split] = max_error(best, p, u);
      if (err >= tol2 && err < iterate2) {
        // Newton re-parametrisation rounds
        for (int it = 0; it < max_iterations && err >= tol2; ++it) {
          reparametrise(best, p, u);
          const Cubic next = fit_cubic(p, u, s.t_start, s.t_end);
          const auto [e, at] = max_error(next, p, u);
          if (e < err) {
            best = next;
            err = e;
            split = at;
          }
        }
      }
      if (err >= tol2) {
        // Split at the point of largest error, one tangent for both sides (G1)
        // (the joint becomes a node on an input point, so of the points within two steps of the worst one
        // it takes the one that agrees best with its neighbours: a node on a noisy point would pin the
        // curve to the noise)
        const auto half = static_cast<std::ptrdiff_t>(w.size() - 1) / 2;
        const auto back_of = [&](std::ptrdiff_t i) { return is_unbounded ? half : i - lo; };
        const auto ahead_of = [&](std::ptrdiff_t i) { return is_unbounded ? half : hi - i; };
        const std::ptrdiff_t worst = s.a + static_cast<std::ptrdiff_t>(split);
        std::ptrdiff_t m = worst;
        double m_rough = roughness(w, m, back_of(m), ahead_of(m));
        for (std::ptrdiff_t d = 1; d <= 2; ++d)
          for (std::ptrdiff_t c : {worst - d, worst + d}) {
            if (c <= s.a || c >= s.b) continue;
            const double r = roughness(w, c, back_of(c), ahead_of(c));
            if (r < m_rough) {
              m = c;
              m_rough = r;
            }
          }
        const Vec t = centre_tangent(w, m, back_of(m), ahead_of(m));
        stack.push_back({m, s.b, t, s.t_end});
        stack.push_back({s.a, m, s.t_start, Vec(-t)});
        continue;
      }
    }

    // Accept
    out.controls.push_back(best.c1);
    out.controls.push_back(best.c2);
    out.nodes.push_back(best.p3);
    out.source.push_back(w.source[static_cast<std::size_t>(s.b % static_cast<std::ptrdiff_t>(w.size()))]);
  }
}

void validate(const BezierFitParams& params) {
  require_above(params.tolerance_px, 0, std::numeric_limits<double>::max(), {}, "tolerance_px");
  require_in(params.corner_angle_deg, 0, 180, {}, "corner_angle_deg");
  require_int_in(params.max_iterations, 0, 1000, {}, "max_iterations");
}

}  // namespace

BezierChain fit_bezier_chain(const std::vector<Eigen::Vector2d>& points, bool closed, const BezierFitParams& params) {
  validate(params);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw InputError({}, "points." + std::to_string(i), "is not finite");

  // Drop consecutive duplicates (and, closed, the points at the end that repeat the first)
  Work w;
  w.is_closed = closed;
  w.tolerance = params.tolerance_px;
  w.corner_span_px = 2 * params.tolerance_px;
  w.span_px = 20 * params.tolerance_px;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!w.q.empty() && points[i] == w.q.back()) continue;
    w.q.push_back(points[i]);
    w.source.push_back(i);
  }
  while (closed && w.q.size() > 1 && w.q.back() == w.q.front()) {
    w.q.pop_back();
    w.source.pop_back();
  }

  BezierChain out;
  const std::size_t m = w.size();
  if (m == 0) return out;
  if (m == 1) {
    out.nodes.push_back(w.q[0]);
    out.source.push_back(w.source[0]);
    return out;
  }
  // Two points: one straight segment, or there and back for a closed chain
  if (m == 2) {
    const std::size_t laps = closed ? 2 : 1;
    out.nodes.push_back(w.q[0]);
    out.source.push_back(w.source[0]);
    for (std::size_t k = 0; k < laps; ++k) {
      const Vec& a = w.q[k % 2];
      const Vec& b = w.q[(k + 1) % 2];
      out.controls.push_back(a + (b - a) / 3);
      out.controls.push_back(b + (a - b) / 3);
      out.nodes.push_back(b);
      out.source.push_back(w.source[(k + 1) % 2]);
    }
    return out;
  }

  // Corners first; closed chains start at a corner, else at the sharpest point
  const double corner_angle = params.corner_angle_deg * kPi / 180;
  std::vector<double> angle;
  std::vector<std::size_t> corners = find_corners(w, corner_angle, &angle);
  if (closed) {
    std::size_t start = 0;
    if (!corners.empty()) {
      start = corners.front();
    } else {
      // (then, as at splits, the least noisy point within two steps of it)
      for (std::size_t i = 1; i < m; ++i)
        if (angle[i] > angle[start]) start = i;
      const auto half = static_cast<std::ptrdiff_t>(m - 1) / 2, sharpest = static_cast<std::ptrdiff_t>(start);
      double best = roughness(w, sharpest, half, half);
      for (std::ptrdiff_t d = 1; d <= std::min<std::ptrdiff_t>(2, half); ++d)
        for (std::ptrdiff_t c : {sharpest - d, sharpest + d}) {
          const double r = roughness(w, c, half, half);
          if (r < best) {
            best = r;
            start = static_cast<std::size_t>((c + static_cast<std::ptrdiff_t>(m)) % static_cast<std::ptrdiff_t>(m));
          }
        }
    }
    std::rotate(w.q.begin(), w.q.begin() + static_cast<std::ptrdiff_t>(start), w.q.end());
    std::rotate(w.source.begin(), w.source.begin() + static_cast<std::ptrdiff_t>(start), w.source.end());
    for (std::size_t& c : corners) c = (c + m - start) % m;
  }
  out.nodes.push_back(w.q[0]);
  out.source.push_back(w.source[0]);
  const int iters = params.max_iterations;
  const auto sm = static_cast<std::ptrdiff_t>(m);

  if (closed && corners.empty()) {
    // A smooth loop: two halves joined G1 at the start and half way round
    const std::ptrdiff_t half = (sm - 1) / 2, mid = sm / 2;
    const Vec t0 = centre_tangent(w, 0, half, half);
    const Vec tm = centre_tangent(w, mid, half, half);
    fit_piece(w, 0, mid, true, t0, -tm, iters, out);
    fit_piece(w, mid, sm, true, tm, -t0, iters, out);
    out.nodes.back() = out.nodes.front();
    return out;
  }

  // Pieces between corners (and the chain's ends), tangents one-sided at both ends of each
  std::vector<std::ptrdiff_t> cuts;
  if (!closed) cuts.push_back(0);
  for (std::size_t c : corners) cuts.push_back(static_cast<std::ptrdiff_t>(c));
  cuts.push_back(closed ? sm : sm - 1);
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const std::ptrdiff_t lo = cuts[k], hi = cuts[k + 1];
    const Vec t_start = one_sided_tangent(w, lo, +1, hi - lo);
    const Vec t_end = one_sided_tangent(w, hi, -1, hi - lo);
    fit_piece(w, lo, hi, false, t_start, t_end, iters, out);
  }
  if (closed) out.nodes.back() = out.nodes.front();
  return out;
}

Eigen::Vector2d bezier_point(const BezierChain& chain, std::size_t segment, double t) {
  if (segment + 1 >= chain.nodes.size() || 2 * segment + 1 >= chain.controls.size())
    throw Error("bezier_point: segment " + std::to_string(segment) + " of a chain with " +
                std::to_string(chain.nodes.empty() ? 0 : chain.nodes.size() - 1) + " segments");
  const Cubic b{chain.nodes[segment], chain.controls[2 * segment], chain.controls[2 * segment + 1],
                chain.nodes[segment + 1]};
  return eval(b, t);
}

double distance_to_chain(const BezierChain& chain, const Eigen::Vector2d& p) {
  if (chain.nodes.empty()) return std::numeric_limits<double>::infinity();
  double best2 = (chain.nodes.front() - p).squaredNorm();
  const std::size_t segments = std::min(chain.nodes.size() - 1, chain.controls.size() / 2);
  for (std::size_t s = 0; s < segments; ++s) {
    const Cubic b{chain.nodes[s], chain.controls[2 * s], chain.controls[2 * s + 1], chain.nodes[s + 1]};
    // Skip segments whose control polygon's box is farther than the best so far (convex hull property)
    Vec lo = b.p0.cwiseMin(b.c1).cwiseMin(b.c2).cwiseMin(b.p3), hi = b.p0.cwiseMax(b.c1).cwiseMax(b.c2).cwiseMax(b.p3);
    const Vec gap = (lo - p).cwiseMax(p - hi).cwiseMax(Vec::Zero());
    if (gap.squaredNorm() >= best2) continue;

    // Sample finely (about one sample per px of control polygon), then refine around the best sample by
    // golden-section search (the distance is unimodal that close)
    const double length = (b.c1 - b.p0).norm() + (b.c2 - b.c1).norm() + (b.p3 - b.c2).norm();
    const int n = static_cast<int>(std::clamp(std::ceil(length), 32.0, 4096.0));
    int at = 0;
    double seg2 = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= n; ++i) {
      const double d2 = (eval(b, static_cast<double>(i) / n) - p).squaredNorm();
      if (d2 < seg2) {
        seg2 = d2;
        at = i;
      }
    }
    double a = std::max(0.0, static_cast<double>(at - 1) / n), c = std::min(1.0, static_cast<double>(at + 1) / n);
    constexpr double kGolden = 0.6180339887498949;
    double x1 = c - kGolden * (c - a), x2 = a + kGolden * (c - a);
    double f1 = (eval(b, x1) - p).squaredNorm(), f2 = (eval(b, x2) - p).squaredNorm();
    for (int it = 0; it < 60 && c - a > 1e-13; ++it) {
      if (f1 < f2) {
        c = x2;
        x2 = x1;
        f2 = f1;
        x1 = c - kGolden * (c - a);
        f1 = (eval(b, x1) - p).squaredNorm();
      } else {
        a = x1;
        x1 = x2;
        f1 = f2;
        x2 = a + kGolden * (c - a);
        f2 = (eval(b, x2) - p).squaredNorm();
      }
    }
    best2 = std::min({best2, seg2, f1, f2});
  }
  return std::sqrt(best2);
}

}  // namespace siv
