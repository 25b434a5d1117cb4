// Tolerance-bounded, corner-keeping smoothing of traced curves (see curve_smoothing.h).
#include "lines/curve_smoothing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace siv {
namespace {

// One Gaussian pass over samples (s, p) sorted by s; weights are the Gaussian times each sample's share of the
// arc length, so unevenly spaced points weigh by the length they stand for. Output for samples [lo, hi).
std::vector<Eigen::Vector2d> gauss_pass(const std::vector<double>& s, const std::vector<Eigen::Vector2d>& p,
                                        double sigma, std::size_t lo, std::size_t hi) {
  const std::size_t n = s.size();
  std::vector<double> ds(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const double a = k > 0 ? s[k] - s[k - 1] : 0, b = k + 1 < n ? s[k + 1] - s[k] : 0;
    ds[k] = 0.5 * (a + b) + 1e-9;
  }
  std::vector<Eigen::Vector2d> out;
  out.reserve(hi - lo);
  std::size_t a = 0, b = 0;
  const double r = 3 * sigma, inv = 1 / (2 * sigma * sigma);
  for (std::size_t k = lo; k < hi; ++k) {
    while (a < n && s[a] < s[k] - r) ++a;
    while (b < n && s[b] <= s[k] + r) ++b;
    Eigen::Vector2d sum(0, 0);
    double wsum = 0;
    for (std::size_t j = a; j < b; ++j) {
      const double d = s[j] - s[k];
      const double w = std::exp(-d * d * inv) * ds[j];
      sum += w * p[j];
      wsum += w;
    }
    out.push_back(sum / wsum);
  }
  return out;
}

// Smooths points [first, last] (inclusive indices into `pts`, walking forward, modulo n) with both ends fixed
// and point-reflected beyond them; writes into `out`.
void smooth_run(const std::vector<Eigen::Vector2d>& pts, std::size_t first, std::size_t count, double sigma,
                std::vector<Eigen::Vector2d>& out) {
  const std::size_t n = pts.size();
  std::vector<Eigen::Vector2d> run(count);
  for (std::size_t k = 0; k < count; ++k) run[k] = pts[(first + k) % n];
  std::vector<double> s(count, 0);
  for (std::size_t k = 1; k < count; ++k) s[k] = s[k - 1] + (run[k] - run[k - 1]).norm();
  const double total = s.back();
  if (count < 3 || total <= 0) return;
  // Reflect: p(-t) = 2 p(0) - p(t), p(L + t) = 2 p(L) - p(L - t), as far as 6 sigma (or the run's length).
  std::vector<double> es;
  std::vector<Eigen::Vector2d> ep;
  const double reach = 6 * sigma;
  for (std::size_t k = count - 1; k >= 1; --k)
    if (s[k] <= reach) es.push_back(-s[k]), ep.push_back(2 * run[0] - run[k]);
  const std::size_t lo = es.size();
  for (std::size_t k = 0; k < count; ++k) es.push_back(s[k]), ep.push_back(run[k]);
  const std::size_t hi = es.size();
  for (std::size_t k = count - 1; k-- > 0;)
    if (total - s[k] <= reach) es.push_back(2 * total - s[k]), ep.push_back(2 * run[count - 1] - run[k]);
  // Twicing: 2 G p - G (G p), the second pass over the whole extended run.
  const std::vector<Eigen::Vector2d> g1 = gauss_pass(es, ep, sigma, 0, es.size());
  const std::vector<Eigen::Vector2d> g2 = gauss_pass(es, g1, sigma, lo, hi);
  for (std::size_t k = 1; k + 1 < count; ++k) out[(first + k) % n] = 2 * g1[lo + k] - g2[k];
}

}  // namespace

std::vector<Eigen::Vector2d> smooth_curve(const std::vector<Eigen::Vector2d>& pts, bool closed,
                                          const CurveSmoothingParams& params) {
  if (!(params.sigma_px >= 0) || !std::isfinite(params.sigma_px) || !(params.tolerance_px >= 0) ||
      !std::isfinite(params.tolerance_px) || !(params.corner_angle_deg >= 0 && params.corner_angle_deg <= 180))
    throw std::invalid_argument("smooth_curve: sigma and tolerance must be finite and >= 0, the corner angle 0..180");
  for (const Eigen::Vector2d& p : pts)
    if (!p.allFinite()) throw std::invalid_argument("smooth_curve: a point is not finite");
  const std::size_t n = pts.size();
  std::vector<Eigen::Vector2d> out = pts;
  if (params.sigma_px <= 0 || params.tolerance_px <= 0 || n < 3) return out;

  // Corners: the turn between the directions to the points about 2 px behind and ahead.
  const double cos_corner = std::cos(params.corner_angle_deg * M_PI / 180);
  std::vector<char> corner(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (!closed && (k == 0 || k + 1 == n)) continue;
    const auto walk = [&](int dir) -> Eigen::Vector2d {
      std::size_t j = k;
      for (std::size_t step = 0; step < n; ++step) {
        if (!closed && ((dir < 0 && j == 0) || (dir > 0 && j + 1 == n))) break;
        j = (j + n + static_cast<std::size_t>(dir < 0 ? n - 1 : 1)) % n;
        if ((pts[j] - pts[k]).norm() >= 2) break;
      }
      return pts[j] - pts[k];
    };
    const Eigen::Vector2d a = walk(-1), b = walk(+1);
    if (a.norm() > 0 && b.norm() > 0 && (-a).normalized().dot(b.normalized()) < cos_corner) corner[k] = 1;
  }

  // Runs between fixed points (the ends of an open curve and the corners).
  std::vector<std::size_t> fixed;
  for (std::size_t k = 0; k < n; ++k)
    if (corner[k] || (!closed && (k == 0 || k + 1 == n))) fixed.push_back(k);
  std::vector<Eigen::Vector2d> smooth = pts;
  if (fixed.empty()) {
    // A closed curve without corners: three turns laid end to end, the middle one kept.
    std::vector<double> s(3 * n);
    std::vector<Eigen::Vector2d> p(3 * n);
    double total = 0;
    for (std::size_t k = 0; k < n; ++k) total += (pts[(k + 1) % n] - pts[k]).norm();
    double acc = 0;
    for (std::size_t k = 0; k < n; ++k) {
      for (int r = 0; r < 3; ++r) s[r * n + k] = acc + (r - 1) * total, p[r * n + k] = pts[k];
      acc += (pts[(k + 1) % n] - pts[k]).norm();
    }
    const std::vector<Eigen::Vector2d> g1 = gauss_pass(s, p, params.sigma_px, 0, 3 * n);
    const std::vector<Eigen::Vector2d> g2 = gauss_pass(s, g1, params.sigma_px, n, 2 * n);
    for (std::size_t k = 0; k < n; ++k) smooth[k] = 2 * g1[n + k] - g2[k];
  } else {
    for (std::size_t f = 0; f + (closed ? 0 : 1) < fixed.size(); ++f) {
      const std::size_t a = fixed[f], b = fixed[(f + 1) % fixed.size()];
      const std::size_t count = (b + n - a) % n + 1 + (closed && fixed.size() == 1 ? n : 0);
      if (count >= 3) smooth_run(pts, a, std::min(count, n + 1), params.sigma_px, smooth);
    }
  }

  // Bound the move by the tolerance.
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d d = smooth[k] - pts[k];
    const double len = d.norm();
    out[k] = len > params.tolerance_px ? Eigen::Vector2d(pts[k] + d * (params.tolerance_px / len)) : smooth[k];
  }
  return out;
}

}  // namespace siv
