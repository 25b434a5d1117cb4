// Waviness: subdivision keeps the curve exactly; the wavy curve stays within its amplitude of the original,
// really moves, keeps G1 joints and closed chains closed, and depends only on the seed.
#include "lines/waviness.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace siv;

namespace {

// A circle of radius r as a closed chain of four quarter arcs, and an S-shaped open chain.
BezierChain circle(double r) {
  const double k = 0.5522847498 * r;
  BezierChain c;
  c.nodes = {{r, 0}, {0, r}, {-r, 0}, {0, -r}, {r, 0}};
  c.controls = {{r, k}, {k, r}, {-k, r}, {-r, k}, {-r, -k}, {-k, -r}, {k, -r}, {r, -k}};
  return c;
}

BezierChain s_curve() {
  BezierChain c;
  c.nodes = {{0, 0}, {100, 0}, {200, 40}};
  c.controls = {{30, 40}, {70, -40}, {130, 40}, {170, 40}};
  return c;
}

double max_distance_to(const BezierChain& from, const BezierChain& to) {
  double worst = 0;
  for (std::size_t i = 0; i + 1 < from.nodes.size(); ++i)
    for (int k = 0; k <= 8; ++k) worst = std::max(worst, distance_to_chain(to, bezier_point(from, i, k / 8.0)));
  return worst;
}

}  // namespace

TEST_CASE("Subdivision splits segments without moving the curve", "[waviness]") {
  for (const BezierChain& c : {circle(50), s_curve()}) {
    const BezierChain d = subdivide(c, 5);
    CHECK(d.nodes.size() > 4 * c.nodes.size());
    CHECK(d.controls.size() == 2 * (d.nodes.size() - 1));
    for (std::size_t i = 0; i + 1 < d.nodes.size(); ++i) {
      const double polygon = (d.controls[2 * i] - d.nodes[i]).norm() + (d.controls[2 * i + 1] - d.controls[2 * i]).norm() +
                             (d.nodes[i + 1] - d.controls[2 * i + 1]).norm();
      CHECK(polygon <= 5 + 1e-9);
    }
    CHECK(max_distance_to(d, c) < 1e-6);
    CHECK(max_distance_to(c, d) < 1e-6);
  }
  CHECK_THROWS_AS(subdivide(s_curve(), 0), std::invalid_argument);
}

TEST_CASE("A wavy curve stays within its amplitude, moves, and keeps its joints smooth", "[waviness]") {
  const WaveParams wave{2.0, 30.0};
  for (const BezierChain& c : {circle(50), s_curve()}) {
    Pcg32 rng(7, 1);
    const BezierChain w = make_wavy(c, wave, rng);
    CHECK(max_distance_to(w, c) <= wave.amplitude_px + 1e-9);  // no point moves farther than the amplitude
    CHECK(max_distance_to(w, c) > 0.3 * wave.amplitude_px);    // and the waves are there
    // G1 at every inner node: the handles on either side are collinear with it and opposite.
    for (std::size_t i = 1; i + 1 < w.nodes.size(); ++i) {
      const Eigen::Vector2d in = w.nodes[i] - w.controls[2 * i - 1], out = w.controls[2 * i] - w.nodes[i];
      if (in.norm() < 1e-9 || out.norm() < 1e-9) continue;
      CHECK(in.normalized().dot(out.normalized()) > 1 - 1e-9);
    }
  }
  Pcg32 rng(7, 1);
  const BezierChain w = make_wavy(circle(50), wave, rng);
  CHECK((w.nodes.front() - w.nodes.back()).norm() < 1e-9);  // a closed chain stays closed
}

TEST_CASE("Waviness depends only on the seed, amplitude 0 changes nothing, bad parameters are refused", "[waviness]") {
  Pcg32 a(3, 9), b(3, 9), c(4, 9);
  const WaveParams wave{1.5, 20.0};
  const BezierChain wa = make_wavy(s_curve(), wave, a), wb = make_wavy(s_curve(), wave, b), wc = make_wavy(s_curve(), wave, c);
  CHECK(wa.nodes == wb.nodes);
  CHECK(wa.controls == wb.controls);
  CHECK(wa.nodes != wc.nodes);
  Pcg32 d(3, 9);
  const BezierChain same = make_wavy(s_curve(), WaveParams{0.0, 20.0}, d);
  CHECK(same.nodes == s_curve().nodes);
  CHECK(same.controls == s_curve().controls);
  CHECK_THROWS_AS(make_wavy(s_curve(), WaveParams{std::nan(""), 20.0}, d), std::invalid_argument);
  CHECK_THROWS_AS(make_wavy(s_curve(), WaveParams{1.0, 0.0}, d), std::invalid_argument);
}
