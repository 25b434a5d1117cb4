// Properties of the Bézier fitter (lines/bezier_fit): every point within tolerance, few segments on a circle,
// sharp corners, G1 joints, exact closure, degenerate chains, determinism, and no lumps on a noisy circle.
#include "lines/bezier_fit.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "core/error.h"
#include "core/rng.h"

namespace {

using siv::BezierChain;
using siv::BezierFitParams;
using Vec = Eigen::Vector2d;

constexpr double kPi = 3.14159265358979323846;

std::size_t segment_count(const BezierChain& c) { return c.nodes.empty() ? 0 : c.nodes.size() - 1; }

// A random smooth open curve of n points 1 px apart: the heading is a sum of slow sines, so the radius of
// curvature never drops below 25 px; then Gaussian noise of `noise` px on each coordinate.
std::vector<Vec> smooth_curve(std::uint64_t seed, int n, double noise) {
  siv::Pcg32 rng = siv::derive_stream(seed, 601);
  double a[3], w[3], phase[3];
  for (int k = 0; k < 3; ++k) {
    w[k] = rng.uniform(0.005, 0.03);
    a[k] = rng.uniform(0.2, 1.0) * (1.0 / 25 / 3) / w[k];  // |heading'| <= sum a w <= 1/25
    phase[k] = rng.uniform(0, 2 * kPi);
  }
  const double heading0 = rng.uniform(0, 2 * kPi);
  std::vector<Vec> pts;
  Vec p(rng.uniform(0, 500), rng.uniform(0, 500));
  for (int i = 0; i < n; ++i) {
    pts.push_back(p + noise * Vec(rng.normal(), rng.normal()));
    double h = heading0;
    for (int k = 0; k < 3; ++k) h += a[k] * std::sin(w[k] * (i + 0.5) + phase[k]);
    p += Vec(std::cos(h), std::sin(h));
  }
  return pts;
}

// n points on a circle, each moved by Gaussian noise of `noise` px per coordinate, or (is_bounded) by a
// uniform random offset in a disc of radius `noise`.
std::vector<Vec> circle(Vec centre, double radius, int n, double noise = 0, std::uint64_t seed = 1,
                        bool is_bounded = false) {
  siv::Pcg32 rng = siv::derive_stream(seed, 602);
  std::vector<Vec> pts;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n;
    Vec offset(rng.normal(), rng.normal());
    if (is_bounded) {
      const double r = std::sqrt(rng.uniform()), a = rng.uniform(0, 2 * kPi);
      offset = r * Vec(std::cos(a), std::sin(a));
    }
    pts.push_back(centre + radius * Vec(std::cos(t), std::sin(t)) + noise * offset);
  }
  return pts;
}

// The outline of an axis-aligned square with corner (x0, y0), side `side`, points 1 px apart, counter-clockwise
// in image axes starting at the corner.
std::vector<Vec> square(double x0, double y0, int side) {
  std::vector<Vec> pts;
  const Vec corner[4] = {{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}};
  for (int k = 0; k < 4; ++k) {
    const Vec a = corner[k], b = corner[(k + 1) % 4];
    for (int i = 0; i < side; ++i) pts.push_back(a + (b - a) * (static_cast<double>(i) / side));
  }
  return pts;
}

// Structural invariants of every chain: 2 (n - 1) controls, one source per node, nodes on their source points.
void check_layout(const BezierChain& c, const std::vector<Vec>& pts, bool closed) {
  REQUIRE(c.source.size() == c.nodes.size());
  REQUIRE(c.controls.size() == 2 * segment_count(c));
  for (std::size_t k = 0; k < c.nodes.size(); ++k) {
    REQUIRE(c.source[k] < pts.size());
    CHECK(c.nodes[k] == pts[c.source[k]]);
  }
  if (closed && c.nodes.size() > 1) {
    CHECK(c.nodes.back() == c.nodes.front());
    CHECK(c.source.back() == c.source.front());
  }
}

double max_point_distance(const BezierChain& c, const std::vector<Vec>& pts) {
  double worst = 0;
  for (const Vec& p : pts) worst = std::max(worst, siv::distance_to_chain(c, p));
  return worst;
}

// Angle (rad) between the incoming and outgoing handle directions at inner node k (or, k == 0 on a closed
// chain, at the closing joint).
double joint_angle(const BezierChain& c, std::size_t k) {
  const std::size_t segments = segment_count(c);
  const Vec in = k == 0 ? Vec(c.nodes[segments] - c.controls[2 * segments - 1]) : Vec(c.nodes[k] - c.controls[2 * k - 1]);
  const Vec out = c.controls[2 * k] - c.nodes[k];
  return std::atan2(std::abs(in.x() * out.y() - in.y() * out.x()), in.dot(out));
}

Vec derivative(const BezierChain& c, std::size_t s, double t) {
  const Vec p0 = c.nodes[s], c1 = c.controls[2 * s], c2 = c.controls[2 * s + 1], p3 = c.nodes[s + 1];
  const double u = 1 - t;
  return 3 * (u * u * (c1 - p0) + 2 * u * t * (c2 - c1) + t * t * (p3 - c2));
}

Vec second_derivative(const BezierChain& c, std::size_t s, double t) {
  const Vec p0 = c.nodes[s], c1 = c.controls[2 * s], c2 = c.controls[2 * s + 1], p3 = c.nodes[s + 1];
  return 6 * ((1 - t) * (c2 - 2 * c1 + p0) + t * (p3 - 2 * c2 + c1));
}

double signed_curvature(const BezierChain& c, std::size_t s, double t) {
  const Vec d1 = derivative(c, s, t), d2 = second_derivative(c, s, t);
  return (d1.x() * d2.y() - d1.y() * d2.x()) / std::pow(d1.norm(), 3);
}

}  // namespace

TEST_CASE("bezier fit keeps every point of noisy smooth curves within tolerance", "[bezier]") {
  for (double tol : {0.25, 0.5, 1.0, 2.0}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const std::vector<Vec> pts = smooth_curve(seed, 200, std::min(0.1, tol / 4));
      const BezierChain c = siv::fit_bezier_chain(pts, false, {tol, 50, 4});
      INFO("tolerance " << tol << " seed " << seed << " segments " << segment_count(c));
      check_layout(c, pts, false);
      CHECK(c.nodes.front() == pts.front());
      CHECK(c.nodes.back() == pts.back());
      CHECK(max_point_distance(c, pts) < tol);
      CHECK(segment_count(c) < 40);
      for (std::size_t k = 1; k + 1 < c.nodes.size(); ++k) CHECK(c.source[k - 1] < c.source[k]);
    }
  }
}

TEST_CASE("bezier fit joints of smooth curves are G1", "[bezier]") {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const std::vector<Vec> pts = smooth_curve(seed, 200, 0.1);
    const BezierChain c = siv::fit_bezier_chain(pts, false, {0.25, 50, 4});
    INFO("seed " << seed << " segments " << segment_count(c));
    REQUIRE(segment_count(c) >= 2);  // there are joints to check
    for (std::size_t k = 1; k + 1 < c.nodes.size(); ++k) CHECK(joint_angle(c, k) < 1e-6);
  }
  // A closed smooth loop: G1 at the closing joint too.
  const std::vector<Vec> loop = circle({80, 60}, 30, 190, 0.1, 3);
  const BezierChain c = siv::fit_bezier_chain(loop, true, {0.25, 50, 4});
  REQUIRE(segment_count(c) >= 2);
  for (std::size_t k = 0; k + 1 < c.nodes.size(); ++k) CHECK(joint_angle(c, k) < 1e-6);
}

TEST_CASE("bezier fit of a dense circle uses few segments and follows the true circle between samples", "[bezier]") {
  const Vec centre(120.5, 90.25);
  const double radius = 50;
  const std::vector<Vec> pts = circle(centre, radius, 628);  // 0.5 px apart
  const double tol = 0.5;
  const BezierChain c = siv::fit_bezier_chain(pts, true, {tol, 50, 4});
  INFO("segments " << segment_count(c));
  check_layout(c, pts, true);
  CHECK(segment_count(c) >= 4);
  CHECK(segment_count(c) <= 8);
  CHECK(max_point_distance(c, pts) < tol);
  double worst = 0;
  for (std::size_t s = 0; s < segment_count(c); ++s)
    for (int i = 0; i <= 200; ++i)
      worst = std::max(worst, std::abs((siv::bezier_point(c, s, i / 200.0) - centre).norm() - radius));
  INFO("largest radial deviation " << worst << " px");
  CHECK(worst < tol);
}

TEST_CASE("bezier fit keeps the corners of a square sharp", "[bezier]") {
  const double tol = 0.5;
  const std::vector<Vec> corners = {{10, 20}, {50, 20}, {50, 60}, {10, 60}};
  std::vector<Vec> closed_pts = square(10, 20, 40);
  // Open: start half way along the first side, go round once and a bit past the start corner.
  std::vector<Vec> open_pts(closed_pts.begin() + 20, closed_pts.end());
  open_pts.insert(open_pts.end(), closed_pts.begin(), closed_pts.begin() + 30);
  for (bool is_closed : {true, false}) {
    const std::vector<Vec>& pts = is_closed ? closed_pts : open_pts;
    const BezierChain c = siv::fit_bezier_chain(pts, is_closed, {tol, 50, 4});
    INFO((is_closed ? "closed" : "open") << ", segments " << segment_count(c));
    check_layout(c, pts, is_closed);
    CHECK(max_point_distance(c, pts) < tol);
    CHECK(segment_count(c) == (is_closed ? 4u : 5u));  // one straight segment per side
    for (const Vec& corner : corners) {
      double nearest = std::numeric_limits<double>::infinity();
      std::size_t at = 0;
      for (std::size_t k = 0; k < c.nodes.size(); ++k)
        if ((c.nodes[k] - corner).norm() < nearest) {
          nearest = (c.nodes[k] - corner).norm();
          at = k;
        }
      CHECK(nearest < 0.5);
      CHECK(siv::distance_to_chain(c, corner) < tol);
      // Not rounded: the handles on the two sides of the corner node are about 90 degrees apart.
      if (at > 0 && at + 1 < c.nodes.size()) CHECK(std::abs(joint_angle(c, at) - kPi / 2) < 0.05);
    }
  }
}

TEST_CASE("bezier fit of two and three points", "[bezier]") {
  const std::vector<Vec> two = {{1, 2}, {7, 10}};
  const BezierChain c2 = siv::fit_bezier_chain(two, false);
  check_layout(c2, two, false);
  REQUIRE(segment_count(c2) == 1);
  CHECK((c2.controls[0] - Vec(3, 14.0 / 3)).norm() < 1e-12);  // a third of the chord: straight
  CHECK((c2.controls[1] - Vec(5, 22.0 / 3)).norm() < 1e-12);
  CHECK(siv::distance_to_chain(c2, {4, 6}) < 1e-9);

  const std::vector<Vec> bend = {{0, 0}, {10, 1}, {20, 0}};
  const BezierChain c3 = siv::fit_bezier_chain(bend, false, {0.1, 50, 4});
  check_layout(c3, bend, false);
  CHECK(max_point_distance(c3, bend) < 0.1);

  const std::vector<Vec> corner = {{0, 0}, {10, 0}, {10, 10}};
  const BezierChain cc = siv::fit_bezier_chain(corner, false);
  check_layout(cc, corner, false);
  REQUIRE(segment_count(cc) == 2);
  CHECK(cc.nodes[1] == Vec(10, 0));
  CHECK(siv::distance_to_chain(cc, {5, 0}) < 1e-9);  // straight sides
  CHECK(siv::distance_to_chain(cc, {10, 5}) < 1e-9);

  const std::vector<Vec> triangle = {{0, 0}, {10, 0}, {5, 8}};
  const BezierChain ct = siv::fit_bezier_chain(triangle, true);
  check_layout(ct, triangle, true);
  CHECK(segment_count(ct) == 3);
  CHECK(max_point_distance(ct, triangle) < 1e-9);
}

TEST_CASE("bezier fit of degenerate chains", "[bezier]") {
  CHECK(siv::fit_bezier_chain({}, false).nodes.empty());
  const BezierChain one = siv::fit_bezier_chain({{3, 4}, {3, 4}, {3, 4}}, true);
  CHECK(one.nodes.size() == 1);
  CHECK(one.controls.empty());
  CHECK(one.source == std::vector<std::size_t>{0});
  // Two distinct points, closed: there and back, closing exactly.
  const std::vector<Vec> two = {{0, 0}, {5, 0}};
  const BezierChain c = siv::fit_bezier_chain(two, true);
  check_layout(c, two, true);
  CHECK(segment_count(c) == 2);
}

TEST_CASE("bezier fit closes closed chains exactly", "[bezier]") {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    // With and without the first point repeated at the end.
    std::vector<Vec> pts = circle({200, 150}, 20 + 10 * static_cast<double>(seed), 150, 0.15, seed);
    for (int repeat = 0; repeat < 2; ++repeat) {
      if (repeat) pts.push_back(pts.front());
      const BezierChain c = siv::fit_bezier_chain(pts, true, {0.5, 50, 4});
      check_layout(c, pts, true);
      CHECK(max_point_distance(c, pts) < 0.5);
    }
  }
}

TEST_CASE("bezier fit ignores consecutive duplicate points", "[bezier]") {
  const std::vector<Vec> pts = smooth_curve(11, 120, 0.1);
  std::vector<Vec> doubled;
  std::vector<std::size_t> original_of;
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t r = 0; r < 1 + i % 3; ++r) {
      doubled.push_back(pts[i]);
      original_of.push_back(i);
    }
  const BezierChain a = siv::fit_bezier_chain(pts, false);
  const BezierChain b = siv::fit_bezier_chain(doubled, false);
  check_layout(b, doubled, false);
  CHECK(a.nodes == b.nodes);
  CHECK(a.controls == b.controls);
  REQUIRE(a.source.size() == b.source.size());
  for (std::size_t k = 0; k < a.source.size(); ++k) {
    CHECK(original_of[b.source[k]] == a.source[k]);
    CHECK((b.source[k] == 0 || original_of[b.source[k] - 1] != a.source[k]));  // the first of each run
  }
}

TEST_CASE("bezier fit of a straight line is one segment", "[bezier]") {
  std::vector<Vec> pts;
  for (int i = 0; i <= 150; ++i) pts.emplace_back(3 + 0.8 * i, 7 + 0.45 * i);
  for (bool is_closed : {false}) {
    const BezierChain c = siv::fit_bezier_chain(pts, is_closed);
    check_layout(c, pts, is_closed);
    CHECK(segment_count(c) == 1);
    CHECK(max_point_distance(c, pts) < 1e-6);
  }
}

TEST_CASE("bezier fit is deterministic", "[bezier]") {
  const std::vector<Vec> pts = smooth_curve(5, 300, 0.2);
  const BezierChain a = siv::fit_bezier_chain(pts, false, {0.4, 50, 4});
  (void)siv::fit_bezier_chain(smooth_curve(6, 100, 0.3), true);  // unrelated work in between
  const BezierChain b = siv::fit_bezier_chain(pts, false, {0.4, 50, 4});
  CHECK(a.nodes == b.nodes);
  CHECK(a.controls == b.controls);
  CHECK(a.source == b.source);
}

TEST_CASE("bezier fit refuses non-finite points and bad parameters", "[bezier]") {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(siv::fit_bezier_chain({{0, 0}, {nan, 1}, {2, 2}}, false), siv::Error);
  CHECK_THROWS_AS(siv::fit_bezier_chain({{0, 0}, {1, inf}}, true), siv::Error);
  CHECK_THROWS_AS(siv::fit_bezier_chain({{0, 0}, {1, 1}}, false, {0, 50, 4}), siv::InputError);
  CHECK_THROWS_AS(siv::fit_bezier_chain({{0, 0}, {1, 1}}, false, {nan, 50, 4}), siv::InputError);
  CHECK_THROWS_AS(siv::fit_bezier_chain({{0, 0}, {1, 1}}, false, {0.5, 200, 4}), siv::InputError);
  CHECK_THROWS_AS(siv::fit_bezier_chain({{0, 0}, {1, 1}}, false, {0.5, 50, -1}), siv::InputError);
  const BezierChain c = siv::fit_bezier_chain({{0, 0}, {1, 1}}, false);
  CHECK_THROWS_AS(siv::bezier_point(c, 1, 0.5), siv::Error);
}

// Magnified, a fit of a noisy circle must still look like a circle: its curvature keeps one sign (no lumps or
// wiggles from noise-swung tangents or from nodes pinned to noisy points). Two noise models: a uniform offset
// of at most 0.2 px, and Gaussian noise of 0.1 px per coordinate. Both keep every point well within the
// 0.5 px tolerance of the true circle. (Gaussian noise of 0.2 px per coordinate does not: of 314 points some
// lie beyond 0.5 px, the tolerance then forces nodes onto them, and lumps are the price of the guarantee.)
// Robustly: the curvature never turns against the circle (lowest > 0, sampled 51 times per segment), and
// falls below a quarter of the circle's on at most 2% of the samples.
TEST_CASE("bezier fit of a noisy circle has no lumps", "[bezier]") {
  const double radius = 50;
  for (bool is_bounded : {true, false}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const double noise = is_bounded ? 0.2 : 0.1;
      const std::vector<Vec> pts = circle({100, 100}, radius, 314, noise, seed, is_bounded);  // 1 px apart
      const BezierChain c = siv::fit_bezier_chain(pts, true, {0.5, 50, 4});
      check_layout(c, pts, true);
      CHECK(max_point_distance(c, pts) < 0.5);
      int samples = 0, faint = 0;
      double lowest = std::numeric_limits<double>::infinity();
      for (std::size_t s = 0; s < segment_count(c); ++s)
        for (int i = 0; i <= 50; ++i) {
          const double k = signed_curvature(c, s, i / 50.0) * radius;  // 1 = the true circle's curvature
          lowest = std::min(lowest, k);
          ++samples;
          if (k < 0.25) ++faint;
        }
      INFO((is_bounded ? "bounded" : "gaussian") << " seed " << seed << " segments " << segment_count(c)
                                                 << " lowest relative curvature " << lowest);
      CHECK(lowest > 0);
      CHECK(faint <= samples / 50);
      CHECK(segment_count(c) <= 8);
    }
  }
}
