// Pen-plotter path planning (render/plot_order.h): 2-opt never lengthens the pen-up travel, paths are
// reversed where that helps, the order keeps every path (as given or reversed), touching ends are joined.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/rng.h"
#include "render/plot_order.h"

namespace {

using siv::render::PenPath;
using siv::render::PenSegment;
using Vec2 = Eigen::Vector2d;

PenPath line(Vec2 a, Vec2 b, double width = 1, std::size_t source = 0) {
  return {{{a, a + (b - a) / 3, a + 2 * (b - a) / 3, b}}, width, source};
}

PenPath polyline(const std::vector<Vec2>& pts, std::size_t source = 0) {
  PenPath p{{}, 1, source};
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) p.segments.push_back(line(pts[i], pts[i + 1]).segments[0]);
  return p;
}

std::vector<PenPath> random_paths(std::uint64_t seed, int n) {
  siv::Pcg32 rng(seed);
  std::vector<PenPath> paths;
  for (int i = 0; i < n; ++i) {
    const Vec2 a(rng.uniform(0, 100), rng.uniform(0, 100));
    const Vec2 b = a + Vec2(rng.uniform(-5, 5), rng.uniform(-5, 5));
    paths.push_back(line(a, b, 1, static_cast<std::size_t>(i)));
  }
  return paths;
}

// Every input path appears once in `out`, as given or reversed (by its source index).
void check_same_paths(const std::vector<PenPath>& in, const std::vector<PenPath>& out) {
  REQUIRE(out.size() == in.size());
  std::vector<int> seen(in.size(), 0);
  for (const PenPath& p : out) {
    REQUIRE(p.source < in.size());
    const PenPath& q = in[p.source];
    ++seen[p.source];
    const bool same = p.start() == q.start() && p.end() == q.end();
    const bool reversed = p.start() == q.end() && p.end() == q.start();
    CHECK((same || reversed));
  }
  for (int s : seen) CHECK(s == 1);
}

}  // namespace

TEST_CASE("2-opt never lengthens the pen-up travel and keeps every path", "[render][plot]") {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    INFO("seed " << seed);
    const std::vector<PenPath> given = random_paths(seed, 40 + static_cast<int>(seed) * 10);
    std::vector<PenPath> paths = given;
    const double before = siv::render::pen_up_length(paths, {0, 0});
    siv::render::two_opt(paths, {0, 0});
    const double after = siv::render::pen_up_length(paths, {0, 0});
    CHECK(after <= before + 1e-9 * before);
    CHECK(after < 0.8 * before);  // random order leaves much to gain
    check_same_paths(given, paths);
    // And a second run on its own result cannot lengthen it either.
    siv::render::two_opt(paths, {0, 0});
    CHECK(siv::render::pen_up_length(paths, {0, 0}) <= after + 1e-9 * after);
  }
}

TEST_CASE("2-opt reverses a path when its far end is nearer", "[render][plot]") {
  // A from (0,0) to (10,0); B given from (20,0) back to (11,0): drawn as given the pen travels 10 up,
  // reversed 1.
  std::vector<PenPath> paths = {line({0, 0}, {10, 0}, 1, 0), line({20, 0}, {11, 0}, 1, 1)};
  CHECK(siv::render::pen_up_length(paths, {0, 0}) == Approx(10));
  siv::render::two_opt(paths, {0, 0});
  CHECK(siv::render::pen_up_length(paths, {0, 0}) == Approx(1));
  REQUIRE(paths.size() == 2);
  CHECK(paths[1].start() == Vec2(11, 0));
  CHECK(paths[1].end() == Vec2(20, 0));
}

TEST_CASE("Greedy plus 2-opt draws parallel hatching back and forth", "[render][plot]") {
  // 50 horizontal lines 100 long, 2 apart, all given left to right and shuffled: the best tour goes back and
  // forth (49 links of 2 and the way from home to the first line).
  std::vector<PenPath> given;
  siv::Pcg32 rng(7);
  std::vector<int> ys(50);
  for (int i = 0; i < 50; ++i) ys[static_cast<std::size_t>(i)] = i;
  for (int i = 49; i > 0; --i)
    std::swap(ys[static_cast<std::size_t>(i)], ys[rng.next_u32() % static_cast<std::uint32_t>(i + 1)]);
  for (int i = 0; i < 50; ++i)
    given.push_back(line({0, 10.0 + 2 * ys[static_cast<std::size_t>(i)]},
                         {100, 10.0 + 2 * ys[static_cast<std::size_t>(i)]}, 1, static_cast<std::size_t>(i)));
  const double file_order = siv::render::pen_up_length(given, {0, 0});
  const std::vector<PenPath> ordered = siv::render::order_paths(given, {0, 0});
  check_same_paths(given, ordered);
  const double up = siv::render::pen_up_length(ordered, {0, 0});
  CHECK(up == Approx(10 + 49 * 2).epsilon(1e-9));
  CHECK(up < file_order / 3);
  CHECK(siv::render::pen_down_length(ordered) == Approx(50 * 100));
}

TEST_CASE("Touching ends are joined, gaps beyond the tolerance are not", "[render][plot]") {
  SECTION("a chain given in pieces, one reversed, with a small gap") {
    const std::vector<PenPath> given = {line({0, 0}, {1, 0}, 1, 0), line({2.01, 0}, {3, 0}, 1, 1),
                                        line({2, 0}, {1, 0}, 3, 2)};  // reversed, width 3
    const std::vector<PenPath> merged = siv::render::merge_touching(given, 0.05);
    REQUIRE(merged.size() == 1);
    const PenPath& p = merged[0];
    const bool forward = p.start() == Vec2(0, 0) && p.end() == Vec2(3, 0);
    const bool backward = p.start() == Vec2(3, 0) && p.end() == Vec2(0, 0);
    CHECK((forward || backward));
    CHECK(siv::render::path_length(p) == Approx(3));  // the 0.01 gap is bridged by a straight segment
    for (std::size_t i = 0; i + 1 < p.segments.size(); ++i) CHECK(p.segments[i].p3 == p.segments[i + 1].p0);
    CHECK(p.width_pt == Approx((1 * 1 + 0.99 * 1 + 1 * 3 + 0.01 * 1) / 3).epsilon(0.02));  // length-weighted
    CHECK(p.source == 0);
  }
  SECTION("gaps wider than the tolerance stay") {
    const std::vector<PenPath> given = {line({0, 0}, {1, 0}), line({1.2, 0}, {2, 0})};
    CHECK(siv::render::merge_touching(given, 0.05).size() == 2);
    CHECK(siv::render::merge_touching(given, 0.25).size() == 1);
  }
  SECTION("a closed loop stays one path; taps never join") {
    const PenPath square = polyline({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}});
    const PenPath tap{{{Vec2(0, 0), Vec2(0, 0), Vec2(0, 0), Vec2(0, 0)}}, 1, 1};
    const std::vector<PenPath> merged = siv::render::merge_touching({square, tap}, 0.05);
    REQUIRE(merged.size() == 2);
    CHECK(merged[0].segments.size() == 4);
    CHECK(merged[1].segments.size() == 1);
  }
  SECTION("a star of three strokes at one point: two join, the third stays") {
    const std::vector<PenPath> given = {line({0, 0}, {1, 0}), line({0, 0}, {0, 1}), line({0, 0}, {-1, 0})};
    const std::vector<PenPath> merged = siv::render::merge_touching(given, 0.05);
    REQUIRE(merged.size() == 2);
    CHECK(siv::render::pen_down_length(merged) == Approx(3));
  }
}
