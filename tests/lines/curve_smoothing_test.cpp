// Tolerance-bounded smoothing: noise along a line goes, a real bump larger than the tolerance survives, a square's
// corners stay sharp, no point moves farther than the tolerance, ends stay put.
#include "lines/curve_smoothing.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/rng.h"

using namespace siv;

namespace {

// The line y = 0 from x = 0 to 200 px, 0.5 px apart, with a lump of wavelength 40 px and amplitude `lump` and a
// real bump (a raised cosine 3 px high, 12 px wide) at x = 100.
std::vector<Eigen::Vector2d> lumpy_line(double lump, double bump) {
  std::vector<Eigen::Vector2d> p;
  for (double x = 0; x <= 200; x += 0.5) {
    double y = lump * std::sin(2 * M_PI * x / 40);
    if (std::abs(x - 100) < 6) y += bump * 0.5 * (1 + std::cos(M_PI * (x - 100) / 6));
    p.emplace_back(x, y);
  }
  return p;
}

double rms_y(const std::vector<Eigen::Vector2d>& p, double skip_lo, double skip_hi) {
  double s = 0;
  int n = 0;
  for (const Eigen::Vector2d& q : p)
    if (q.x() > 20 && q.x() < 180 && (q.x() < skip_lo || q.x() > skip_hi)) s += q.y() * q.y(), ++n;
  return std::sqrt(s / n);
}

}  // namespace

TEST_CASE("Smoothing removes lumps within its tolerance and keeps a real feature", "[curve_smoothing]") {
  const CurveSmoothingParams params{18, 1.0, 50};  // sigma 18 px (1 mm at 2048 px on a 120 mm page), 1 px
  const std::vector<Eigen::Vector2d> in = lumpy_line(0.8, 3.0);
  const std::vector<Eigen::Vector2d> out = smooth_curve(in, false, params);
  REQUIRE(out.size() == in.size());
  // Lumps: 0.8 / sqrt 2 = 0.57 px rms before, well under a third of that after (away from the bump).
  CHECK(rms_y(in, 80, 120) > 0.5);
  CHECK(rms_y(out, 80, 120) < 0.15);
  // Every point within the tolerance of where it was; the ends did not move.
  for (std::size_t k = 0; k < in.size(); ++k) CHECK((out[k] - in[k]).norm() <= 1.0 + 1e-9);
  CHECK(out.front() == in.front());
  CHECK(out.back() == in.back());
  // The bump (3 px) keeps at least its height less the tolerance.
  double top = -1e9;
  for (const Eigen::Vector2d& q : out)
    if (std::abs(q.x() - 100) < 1) top = std::max(top, q.y());
  CHECK(top >= 3.0 - 1.0 - 1e-9);
  // A straight line stays straight, to its ends (point reflection continues it).
  std::vector<Eigen::Vector2d> line;
  for (double x = 0; x <= 50; x += 0.7) line.emplace_back(x, 0.3 * x);
  for (const Eigen::Vector2d& q : smooth_curve(line, false, params)) CHECK(std::abs(q.y() - 0.3 * q.x()) < 1e-9);
}

TEST_CASE("Smoothing keeps corners and round curves, refuses bad parameters", "[curve_smoothing]") {
  // A closed square of side 60 px: its corners stay exactly where they are.
  std::vector<Eigen::Vector2d> sq;
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < 60; ++k) {
      const double t = k;
      sq.push_back(side == 0 ? Eigen::Vector2d(t, 0) : side == 1 ? Eigen::Vector2d(60, t) : side == 2 ? Eigen::Vector2d(60 - t, 60) : Eigen::Vector2d(0, 60 - t));
    }
  const std::vector<Eigen::Vector2d> s = smooth_curve(sq, true, {10, 2, 50});
  for (const std::size_t k : {0, 60, 120, 180}) CHECK((s[k] - sq[k]).norm() < 1e-9);
  for (std::size_t k = 0; k < sq.size(); ++k) CHECK((s[k] - sq[k]).norm() < 1e-4);  // straight sides stay
  // A circle of radius 40 px with a sigma of 10 px: twicing keeps its radius within 0.1 px (one pass: 1.25 px).
  std::vector<Eigen::Vector2d> circle;
  for (int k = 0; k < 500; ++k) circle.emplace_back(40 * std::cos(2 * M_PI * k / 500), 40 * std::sin(2 * M_PI * k / 500));
  for (const Eigen::Vector2d& q : smooth_curve(circle, true, {10, 5, 50})) CHECK(std::abs(q.norm() - 40) < 0.1);
  CHECK_THROWS_AS(smooth_curve(circle, true, {-1, 1, 50}), std::invalid_argument);
  CHECK_THROWS_AS(smooth_curve(circle, true, {1, NAN, 50}), std::invalid_argument);
}
