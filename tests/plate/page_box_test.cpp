// The two predicates the label checks rest on, against brute force: segment crossing by dense sampling, box
// overlap by definition.
#include "plate/page_box.h"

#include <catch2/catch.hpp>

#include "core/rng.h"

using namespace siv;
using Vec2 = Eigen::Vector2d;

namespace {

// Do the segments come within `eps` of each other? Sampled densely along a.
bool near_brute(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1, double eps) {
  for (int i = 0; i <= 4000; ++i) {
    const Vec2 p = a0 + (a1 - a0) * (i / 4000.0);
    const Vec2 d = b1 - b0;
    const double t = std::clamp((p - b0).dot(d) / d.squaredNorm(), 0.0, 1.0);
    if ((b0 + t * d - p).norm() < eps) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("segments_cross agrees with sampling on random segments", "[plate][geometry]") {
  Pcg32 rng = derive_stream(7, 1);
  int crossing = 0, checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Vec2 a0(rng.uniform(0, 10), rng.uniform(0, 10)), a1(rng.uniform(0, 10), rng.uniform(0, 10));
    const Vec2 b0(rng.uniform(0, 10), rng.uniform(0, 10)), b1(rng.uniform(0, 10), rng.uniform(0, 10));
    const bool crosses = segments_cross(a0, a1, b0, b1);
    // Skip the near misses that sampling cannot decide.
    if (near_brute(a0, a1, b0, b1, 0.02) != near_brute(a0, a1, b0, b1, 1e-3)) continue;
    ++checked;
    crossing += crosses;
    INFO("trial " << trial);
    CHECK(crosses == near_brute(a0, a1, b0, b1, 0.02));
  }
  CHECK(checked > 2500);
  CHECK(crossing > 300);  // both outcomes were exercised
}

TEST_CASE("segments_cross: shared endpoints and collinear overlaps cross, parallel ones do not",
          "[plate][geometry]") {
  CHECK(segments_cross({0, 0}, {1, 1}, {1, 1}, {2, 0}));
  CHECK(segments_cross({0, 0}, {2, 0}, {1, 0}, {3, 0}));
  CHECK_FALSE(segments_cross({0, 0}, {1, 0}, {2, 0}, {3, 0}));
  CHECK_FALSE(segments_cross({0, 0}, {1, 0}, {0, 1e-9}, {1, 1e-9}));
}

TEST_CASE("boxes_overlap and segment_meets_box", "[plate][geometry]") {
  const Box a{0, 0, 2, 1};
  CHECK(boxes_overlap(a, {1, 0.5, 3, 2}));
  CHECK_FALSE(boxes_overlap(a, {2, 0, 3, 1}));   // touching edges
  CHECK(boxes_overlap(a, {2.1, 0, 3, 1}, 0.2));  // nearer than the clearance
  CHECK_FALSE(boxes_overlap(a, {2.3, 0, 3, 1}, 0.2));
  CHECK(segment_meets_box({-1, 0.5}, {3, 0.5}, a));
  CHECK(segment_meets_box({1, 0.5}, {1.5, 0.6}, a));  // inside
  CHECK_FALSE(segment_meets_box({-1, 2}, {3, 1.5}, a));
  CHECK_FALSE(segment_meets_box({3, 0}, {4, 1}, a));
}
