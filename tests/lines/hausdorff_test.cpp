// Hausdorff distance, PointGrid and duplicate-edge removal (thesis 6.5.2): the fast paths against brute force on
// seeded random sets, analytic cases, and the cut positions of partly overlapping chains.
#include "lines/hausdorff.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/rng.h"

using siv::EdgeChain;
using V2 = Eigen::Vector2d;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// n points uniform in [0, extent)^2, or in a few tight Gaussian clusters.
std::vector<V2> random_points(siv::Pcg32& rng, int n, double extent, bool is_clustered) {
  std::vector<V2> centres;
  for (int k = 0; k < 4; ++k) centres.emplace_back(rng.uniform(0, extent), rng.uniform(0, extent));
  std::vector<V2> v;
  for (int i = 0; i < n; ++i) {
    if (is_clustered) {
      const V2& c = centres[rng.next_u32() % 4];
      v.emplace_back(c.x() + 0.01 * extent * rng.normal(), c.y() + 0.01 * extent * rng.normal());
    } else {
      v.emplace_back(rng.uniform(0, extent), rng.uniform(0, extent));
    }
  }
  return v;
}

// An open chain from `from` to `to` sampled every `spacing` px (the last sample at or before `to`), strength = index.
EdgeChain line_chain(const V2& from, const V2& to, double spacing) {
  EdgeChain c;
  const double len = (to - from).norm();
  const int n = static_cast<int>(std::floor(len / spacing + 1e-9)) + 1;
  for (int i = 0; i < n; ++i) {
    c.points.push_back(from + (to - from) * (i * spacing / len));
    c.strength.push_back(i);
  }
  return c;
}

// A closed circle of n points.
EdgeChain circle_chain(const V2& centre, double radius, int n) {
  EdgeChain c;
  c.closed = true;
  for (int i = 0; i < n; ++i) {
    const double t = 6.283185307179586 * i / n;
    c.points.push_back(centre + radius * V2(std::cos(t), std::sin(t)));
    c.strength.push_back(100 + i);
  }
  return c;
}

double brute_nearest(const std::vector<EdgeChain>& chains, const V2& p, double max_px) {
  double best_sq = kInf;
  for (const EdgeChain& c : chains)
    for (const V2& q : c.points) {
      const double dx = p.x() - q.x(), dy = p.y() - q.y();
      best_sq = std::min(best_sq, dx * dx + dy * dy);
    }
  const double d = std::sqrt(best_sq);
  return d <= max_px ? d : kInf;
}

double segment_distance(const V2& p, const V2& a, const V2& b) {
  const V2 d = b - a;
  const double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

// Distance from p to the nearest dominant polyline, by brute force.
double brute_polyline_distance(const std::vector<EdgeChain>& chains, const V2& p) {
  double best = kInf;
  for (const EdgeChain& c : chains) {
    const auto& q = c.points;
    if (q.size() == 1) best = std::min(best, (q[0] - p).norm());
    for (std::size_t i = 1; i < q.size(); ++i) best = std::min(best, segment_distance(p, q[i - 1], q[i]));
    if (c.closed && q.size() > 2) best = std::min(best, segment_distance(p, q.back(), q.front()));
  }
  return best;
}

}  // namespace

TEST_CASE("hausdorff_distance equals brute force on random point sets", "[hausdorff]") {
  siv::Pcg32 rng = siv::derive_stream(7, 652);
  const int sizes[] = {0, 1, 2, 3, 7, 50, 400, 3000};
  int cases = 0;
  for (int na : sizes)
    for (int nb : sizes)
      for (bool is_clustered : {false, true}) {
        if (na * nb > 400 * 3000) continue;  // keep brute force quick
        const double extent = is_clustered ? 50.0 : 2048.0;
        const std::vector<V2> a = random_points(rng, na, extent, is_clustered);
        const std::vector<V2> b = random_points(rng, nb, extent, !is_clustered);
        const double fast = siv::hausdorff_distance(a, b), brute = siv::hausdorff_distance_brute(a, b);
        INFO("sizes " << na << " x " << nb << (is_clustered ? " clustered" : " spread") << ": fast " << fast << " brute " << brute);
        REQUIRE(fast == brute);  // bit for bit
        REQUIRE(siv::hausdorff_distance(b, a) == brute);
        ++cases;
      }
  CHECK(cases > 100);
}

TEST_CASE("hausdorff_distance equals brute force on large near-duplicate chains", "[hausdorff]") {
  siv::Pcg32 rng = siv::derive_stream(8, 652);
  for (int trial = 0; trial < 4; ++trial) {
    // A wandering curve of 4000 points and a noisy copy 1.5 px off, one with a few outliers
    std::vector<V2> a, b;
    V2 p(rng.uniform(200, 1800), rng.uniform(200, 1800));
    double heading = rng.uniform(0, 6.28);
    for (int i = 0; i < 4000; ++i) {
      heading += 0.05 * rng.normal();
      p += V2(std::cos(heading), std::sin(heading));
      a.push_back(p);
      b.push_back(p + V2(1.5 + 0.3 * rng.normal(), 0.3 * rng.normal()));
    }
    if (trial % 2 == 1)
      for (int k = 0; k < 3; ++k) b[rng.next_u32() % b.size()] += V2(rng.uniform(-30, 30), rng.uniform(-30, 30));
    REQUIRE(siv::hausdorff_distance(a, b) == siv::hausdorff_distance_brute(a, b));
  }
}

TEST_CASE("hausdorff_distance on analytic cases", "[hausdorff]") {
  SECTION("empty sets") {
    const std::vector<V2> none, one{V2(1, 2)};
    CHECK(siv::hausdorff_distance(none, none) == 0);
    CHECK(siv::hausdorff_distance(none, one) == kInf);
    CHECK(siv::hausdorff_distance(one, none) == kInf);
    CHECK(siv::hausdorff_distance_brute(one, none) == kInf);
  }
  SECTION("two parallel segments d apart, sampled alike") {
    for (double d : {0.5, 1.0, 3.25, 40.0}) {
      const EdgeChain a = line_chain(V2(10, 20), V2(110, 20), 0.5);
      const EdgeChain b = line_chain(V2(10, 20 + d), V2(110, 20 + d), 0.5);
      CHECK(siv::hausdorff_distance(a.points, b.points) == Approx(d).epsilon(1e-12));
    }
  }
  SECTION("a set and its subset: the farthest dropped point decides") {
    siv::Pcg32 rng = siv::derive_stream(9, 652);
    const std::vector<V2> a = random_points(rng, 500, 100, false);
    std::vector<V2> subset(a.begin(), a.begin() + 250);
    const double h = siv::hausdorff_distance(a, subset);
    CHECK(h == siv::hausdorff_distance_brute(a, subset));
    CHECK(siv::hausdorff_distance(subset, a) == h);
    CHECK(h > 0);
    CHECK(siv::hausdorff_distance(a, a) == 0);
    std::vector<V2> whole = a;
    whole.insert(whole.end(), subset.begin(), subset.end());  // repeats change nothing
    CHECK(siv::hausdorff_distance(a, whole) == 0);
  }
  SECTION("a far outlier") {
    const std::vector<V2> a{V2(0, 0), V2(1, 0), V2(2, 0)};
    const std::vector<V2> b{V2(0, 0), V2(1, 0), V2(2, 0), V2(2, 7)};
    CHECK(siv::hausdorff_distance(a, b) == 7);
  }
  SECTION("not finite points throw") {
    const std::vector<V2> bad{V2(0, std::nan(""))}, ok{V2(0, 0)};
    CHECK_THROWS_AS(siv::hausdorff_distance(bad, ok), std::invalid_argument);
    CHECK_THROWS_AS(siv::hausdorff_distance(ok, bad), std::invalid_argument);
  }
}

TEST_CASE("PointGrid nearest_distance equals brute force", "[hausdorff]") {
  siv::Pcg32 rng = siv::derive_stream(10, 652);
  for (bool is_clustered : {false, true})
    for (double cell : {0.7, 2.0, 16.0}) {
      std::vector<EdgeChain> chains(5);
      for (EdgeChain& c : chains) c.points = random_points(rng, 200, 300, is_clustered);
      const siv::PointGrid grid(chains, cell);
      for (int i = 0; i < 2000; ++i) {
        const V2 q(rng.uniform(-100, 400), rng.uniform(-100, 400));  // some beyond the points' bounds
        const double max_px = i % 4 == 0 ? kInf : rng.uniform(0, 40);
        const double fast = grid.nearest_distance(q, max_px), brute = brute_nearest(chains, q, max_px);
        INFO("query (" << q.x() << ", " << q.y() << ") max " << max_px << " cell " << cell);
        REQUIRE(fast == brute);
      }
      // A point of the set is at distance 0; far away is beyond any finite radius
      CHECK(grid.nearest_distance(chains[2].points[17], 1) == 0);
      CHECK(grid.nearest_distance(V2(1e6, -1e6), 100) == kInf);
    }
  SECTION("no points, and bad arguments") {
    const siv::PointGrid empty({}, 1.0);
    CHECK(empty.nearest_distance(V2(0, 0), kInf) == kInf);
    CHECK_THROWS_AS(siv::PointGrid({}, 0.0), std::invalid_argument);
    CHECK_THROWS_AS(empty.nearest_distance(V2(0, kInf), 1), std::invalid_argument);
  }
  SECTION("a tiny cell over a wide spread is widened, and stays exact") {
    std::vector<EdgeChain> chains(1);
    chains[0].points = {V2(0, 0), V2(1e5, 1e5), V2(5e4, 3)};
    const siv::PointGrid grid(chains, 1e-3);
    CHECK(grid.nearest_distance(V2(5e4, 5), 10) == 2);
    CHECK(grid.nearest_distance(V2(5e4, 5), 1.5) == kInf);
  }
}

TEST_CASE("remove_near_duplicates removes a duplicate 1 px away", "[hausdorff]") {
  const EdgeChain dominant = line_chain(V2(10, 10), V2(200, 60), 1.0);
  EdgeChain weaker = line_chain(V2(10, 11), V2(200, 61), 0.7);
  const auto out = siv::remove_near_duplicates({dominant}, {weaker}, 2.0);
  CHECK(out.empty());
  // At a threshold below the offset (the distance is 1 * cos of the slope < 1) it stays whole
  const auto kept = siv::remove_near_duplicates({dominant}, {weaker}, 0.5);
  REQUIRE(kept.size() == 1);
  CHECK(kept[0] == weaker);
}

TEST_CASE("remove_near_duplicates uses the dominant polyline, not only its points", "[hausdorff]") {
  // Dominant points 6 px apart: a point-only test at threshold 2 would leave the weaker chain in pieces
  const EdgeChain dominant = line_chain(V2(0, 0), V2(120, 0), 6.0);
  const EdgeChain weaker = line_chain(V2(0, 1), V2(120, 1), 0.5);
  CHECK(siv::remove_near_duplicates({dominant}, {weaker}, 2.0, 0.0).empty());
}

TEST_CASE("remove_near_duplicates keeps exactly the part that does not overlap", "[hausdorff]") {
  const double spacing = 0.5, threshold = 2.0;
  const EdgeChain dominant = line_chain(V2(30, 0), V2(60, 0), 1.0);
  const EdgeChain weaker = line_chain(V2(0, 1), V2(100, 1), spacing);
  const auto out = siv::remove_near_duplicates({dominant}, {weaker}, threshold);
  REQUIRE(out.size() == 2);
  // Analytic cuts: the points strictly within 2 px of the segment y = 0, 30 <= x <= 60, at height 1
  const double reach = std::sqrt(threshold * threshold - 1);
  CHECK(out[0].points.front() == weaker.points.front());
  CHECK(out[0].points.back().x() < 30 - reach);
  CHECK(out[0].points.back().x() > 30 - reach - spacing);
  CHECK(out[1].points.front().x() > 60 + reach);
  CHECK(out[1].points.front().x() < 60 + reach + spacing);
  CHECK(out[1].points.back() == weaker.points.back());
  for (const EdgeChain& c : out) {
    CHECK_FALSE(c.closed);
    REQUIRE(c.strength.size() == c.points.size());
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      // Strength travels with its point (line_chain's strength is the index along the chain)
      const auto index = static_cast<std::size_t>(c.strength[i]);
      CHECK(c.points[i] == weaker.points[index]);
      CHECK(brute_polyline_distance({dominant}, c.points[i]) >= threshold);
    }
  }
  // Every point removed was within the threshold
  std::size_t kept = out[0].points.size() + out[1].points.size();
  std::size_t near = 0;
  for (const V2& p : weaker.points) near += brute_polyline_distance({dominant}, p) < threshold;
  CHECK(kept + near == weaker.points.size());
}

TEST_CASE("remove_near_duplicates keeps a far chain whole and drops short pieces", "[hausdorff]") {
  const EdgeChain dominant = line_chain(V2(0, 0), V2(100, 0), 1.0);
  const EdgeChain far = line_chain(V2(0, 50), V2(100, 50), 1.0);
  EdgeChain short_far = line_chain(V2(0, 80), V2(1, 80), 1.0);  // shorter than min_length, untouched: kept
  const auto out = siv::remove_near_duplicates({dominant}, {far, short_far}, 2.0, 3.0);
  REQUIRE(out.size() == 2);
  CHECK(out[0] == far);
  CHECK(out[1] == short_far);
  // A weaker chain overlapping all but 2 px at its end loses that stub (shorter than 3 px)
  const EdgeChain stub = line_chain(V2(0, 1), V2(103.5, 1), 0.5);
  const auto cut = siv::remove_near_duplicates({dominant}, {stub}, 2.0, 3.0);
  CHECK(cut.empty());
  const auto kept = siv::remove_near_duplicates({dominant}, {stub}, 2.0, 1.0);
  REQUIRE(kept.size() == 1);
  CHECK(kept[0].points.front().x() > 101.7);
}

TEST_CASE("remove_near_duplicates on closed chains", "[hausdorff]") {
  const EdgeChain ring = circle_chain(V2(100, 100), 40, 252);  // about 1 px spacing
  SECTION("untouched: stays closed") {
    const EdgeChain dominant = line_chain(V2(0, 0), V2(50, 0), 1.0);
    const auto out = siv::remove_near_duplicates({dominant}, {ring}, 2.0);
    REQUIRE(out.size() == 1);
    CHECK(out[0] == ring);
  }
  SECTION("cut once: one open chain starting after the cut") {
    // A dominant segment touching the ring near angle 0 (points 0, 1, 2, ... and 251, 250, ...)
    const EdgeChain dominant = line_chain(V2(141, 90), V2(141, 110), 1.0);
    const auto out = siv::remove_near_duplicates({dominant}, {ring}, 2.0);
    REQUIRE(out.size() == 1);
    const EdgeChain& c = out[0];
    CHECK_FALSE(c.closed);
    // Starts just after the removed run (counter-clockwise of angle 0) and ends just before it
    CHECK(c.points.front().y() > 100);
    CHECK(c.points.back().y() < 100);
    CHECK(c.strength.front() > 100);
    CHECK(c.strength.back() < 100 + 251);
    for (std::size_t i = 1; i < c.points.size(); ++i) CHECK((c.points[i] - c.points[i - 1]).norm() < 1.1);  // no jump
    std::size_t near = 0;
    for (const V2& p : ring.points) near += brute_polyline_distance({dominant}, p) < 2.0;
    CHECK(c.points.size() + near == ring.points.size());
  }
  SECTION("cut where the removed run wraps past the first point") {
    EdgeChain rotated = ring;
    std::rotate(rotated.points.begin(), rotated.points.begin() + 240, rotated.points.end());
    std::rotate(rotated.strength.begin(), rotated.strength.begin() + 240, rotated.strength.end());
    const EdgeChain dominant = line_chain(V2(141, 90), V2(141, 110), 1.0);
    const auto a = siv::remove_near_duplicates({dominant}, {ring}, 2.0);
    const auto b = siv::remove_near_duplicates({dominant}, {rotated}, 2.0);
    REQUIRE(b.size() == 1);
    CHECK(a == b);  // the same piece, wherever the closed chain started
  }
  SECTION("cut twice: two open pieces") {
    const EdgeChain left = line_chain(V2(59, 90), V2(59, 110), 1.0), right = line_chain(V2(141, 90), V2(141, 110), 1.0);
    const auto out = siv::remove_near_duplicates({left, right}, {ring}, 2.0);
    REQUIRE(out.size() == 2);
    CHECK_FALSE(out[0].closed);
    CHECK_FALSE(out[1].closed);
    CHECK(out[0].points.front().y() > 100);  // the upper half first (after the cut at angle 0)
    CHECK(out[1].points.front().y() < 100);
  }
  SECTION("a closed dominant chain's closing segment counts") {
    EdgeChain square;
    square.closed = true;
    square.points = {V2(0, 0), V2(100, 0), V2(100, 100), V2(0, 100)};  // closing side x = 0
    square.strength = {1, 1, 1, 1};
    const EdgeChain along = line_chain(V2(1, 10), V2(1, 90), 1.0);
    CHECK(siv::remove_near_duplicates({square}, {along}, 2.0).empty());
    square.closed = false;
    CHECK(siv::remove_near_duplicates({square}, {along}, 2.0).size() == 1);
  }
}

TEST_CASE("remove_near_duplicates marks exactly the points a brute-force polyline test marks", "[hausdorff]") {
  siv::Pcg32 rng = siv::derive_stream(11, 652);
  // Random wandering chains; the weaker ones partly follow dominant ones
  auto wander = [&](V2 p, double heading, int n) {
    EdgeChain c;
    for (int i = 0; i < n; ++i) {
      heading += 0.15 * rng.normal();
      p += 1.3 * V2(std::cos(heading), std::sin(heading));
      c.points.push_back(p);
      c.strength.push_back(i);
    }
    return c;
  };
  std::vector<EdgeChain> dominant, weaker;
  for (int k = 0; k < 40; ++k) dominant.push_back(wander(V2(rng.uniform(0, 300), rng.uniform(0, 300)), rng.uniform(0, 6.3), 60));
  for (int k = 0; k < 40; ++k) {
    EdgeChain w = dominant[static_cast<std::size_t>(k)];
    for (V2& p : w.points) p += V2(rng.uniform(-3, 3), rng.uniform(-3, 3));
    weaker.push_back(k % 3 == 0 ? wander(V2(rng.uniform(0, 300), rng.uniform(0, 300)), 0, 60) : w);
  }
  const double threshold = 2.0;
  const auto out = siv::remove_near_duplicates(dominant, weaker, threshold, 0.0);
  // Every kept point is at least the threshold from the dominant polylines; every dropped one is within it
  std::size_t kept = 0, far = 0, total = 0;
  for (const EdgeChain& c : out) {
    kept += c.points.size();
    for (const V2& p : c.points) REQUIRE(brute_polyline_distance(dominant, p) >= threshold);
  }
  for (const EdgeChain& c : weaker)
    for (const V2& p : c.points) far += brute_polyline_distance(dominant, p) >= threshold, ++total;
  CHECK(kept == far);
  CHECK(far > 0);
  CHECK(far < total);
  // Deterministic: the same output twice
  CHECK(siv::remove_near_duplicates(dominant, weaker, threshold, 0.0) == out);
}

TEST_CASE("remove_near_duplicates rejects bad arguments", "[hausdorff]") {
  const EdgeChain a = line_chain(V2(0, 0), V2(10, 0), 1.0);
  EdgeChain no_strength = a;
  no_strength.strength.clear();
  CHECK_THROWS_AS(siv::remove_near_duplicates({a}, {no_strength}, 2.0), std::invalid_argument);
  CHECK_THROWS_AS(siv::remove_near_duplicates({a}, {a}, -1.0), std::invalid_argument);
  CHECK_THROWS_AS(siv::remove_near_duplicates({a}, {a}, std::nan("")), std::invalid_argument);
  CHECK(siv::remove_near_duplicates({}, {a}, 2.0) == std::vector<EdgeChain>{a});
  CHECK(siv::remove_near_duplicates({a}, {a}, 0.0) == std::vector<EdgeChain>{a});
}
