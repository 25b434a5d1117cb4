// Sub-pixel Canny chains on analytic phantoms: a straight step at an arbitrary angle and offset (localisation
// against the true line), a disc (one closed chain on the circle), a Y of three normal regions (junction
// gaps), a ramp in normal-like channels (Di Zenzo magnitude against the analytic one), hysteresis.
#include "lines/canny.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>

#include "core/error.h"
#include "core/rng.h"

namespace {

using siv::CannyParams;
using siv::EdgeChain;
using siv::Image;
using Eigen::Vector2d;
using Eigen::Vector3f;

constexpr double kPi = 3.14159265358979323846;

// Pixel values as the mean of f over an n x n grid of samples in the pixel (anti-aliased phantoms).
template <class T>
Image<T> supersample(int w, int h, int n, const std::function<T(Vector2d)>& f) {
  Image<T> image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      T sum = f({x + 0.5, y + 0.5}) * 0.0f;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) sum = sum + f({x + (i + 0.5) / n, y + (j + 0.5) / n});
      image(x, y) = sum * (1.0f / static_cast<float>(n * n));
    }
  return image;
}

double point_segment_distance(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Distance from point p to chain c's polyline.
double distance_to_chain(const Vector2d& p, const EdgeChain& c) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < c.points.size(); ++i) d = std::min(d, (c.points[i] - p).norm());
  for (std::size_t i = 1; i < c.points.size(); ++i)
    d = std::min(d, point_segment_distance(p, c.points[i - 1], c.points[i]));
  return d;
}

// The largest distance from an open chain end within `radius` of `centre` to any other chain: the gap
// the lines leave at a junction (0 when every end there lies on another line).
double junction_gap(const std::vector<EdgeChain>& chains, const Vector2d& centre, double radius) {
  double worst = 0;
  for (std::size_t c = 0; c < chains.size(); ++c) {
    if (chains[c].closed) continue;
    for (const Vector2d& end : {chains[c].points.front(), chains[c].points.back()}) {
      if ((end - centre).norm() > radius) continue;
      double d = std::numeric_limits<double>::infinity();
      for (std::size_t o = 0; o < chains.size(); ++o)
        if (o != c) d = std::min(d, distance_to_chain(end, chains[o]));
      worst = std::max(worst, d);
    }
  }
  return worst;
}

struct Errors {
  double max_subpixel = 0, mean_subpixel = 0, max_centre = 0, mean_centre = 0;
  int count = 0;
};

// Distances of the chain points from the line n.p = offset, for points at least `margin` px inside.
Errors line_errors(const std::vector<EdgeChain>& chains, const Vector2d& n, double offset, int w, int h,
                   double margin) {
  Errors e;
  for (const EdgeChain& c : chains)
    for (const Vector2d& p : c.points) {
      if (p.x() < margin || p.y() < margin || p.x() > w - margin || p.y() > h - margin) continue;
      const Vector2d centre(std::floor(p.x()) + 0.5, std::floor(p.y()) + 0.5);
      const double ds = std::abs(n.dot(p) - offset), dc = std::abs(n.dot(centre) - offset);
      e.max_subpixel = std::max(e.max_subpixel, ds);
      e.max_centre = std::max(e.max_centre, dc);
      e.mean_subpixel += ds;
      e.mean_centre += dc;
      ++e.count;
    }
  if (e.count > 0) {
    e.mean_subpixel /= e.count;
    e.mean_centre /= e.count;
  }
  return e;
}

}  // namespace

TEST_CASE("A straight step at an angle is located to a few hundredths of a pixel", "[canny]") {
  const int w = 96, h = 96;
  for (const double angle : {0.35, 1.1, 2.4}) {
    const Vector2d n(std::cos(angle), std::sin(angle));
    const double offset = n.dot(Vector2d(48.3, 47.71));
    const Image<float> image = supersample<float>(w, h, 16, [&](Vector2d p) { return n.dot(p) < offset ? 10.0f : 11.0f; });
    const std::vector<EdgeChain> chains = siv::canny_chains(image, CannyParams{});
    REQUIRE(chains.size() == 1);
    CHECK_FALSE(chains[0].closed);
    CHECK(chains[0].points.size() == chains[0].strength.size());
    const Errors e = line_errors(chains, n, offset, w, h, 8);
    INFO("angle " << angle << ": sub-pixel max " << e.max_subpixel << " mean " << e.mean_subpixel
                  << "; pixel centres max " << e.max_centre << " mean " << e.mean_centre << " over " << e.count);
    REQUIRE(e.count > 60);
    // Measured: max 0.025 / 0.025 / 0.010 px, mean 0.016 / 0.016 / 0.006 px at the three angles.
    CHECK(e.max_subpixel < 0.05);
    CHECK(e.mean_subpixel < 0.03);
    // The same points at their pixel centres are several times worse: the fit is what localises them.
    CHECK(e.max_centre > 0.3);
    CHECK(e.mean_centre > 3 * e.mean_subpixel);
    // The chain is ordered: consecutive points are neighbours.
    for (std::size_t i = 1; i < chains[0].points.size(); ++i)
      CHECK((chains[0].points[i] - chains[0].points[i - 1]).norm() < 1.75);
  }
}

TEST_CASE("A disc in a depth-like image gives one closed chain on its circle", "[canny]") {
  const int w = 64, h = 64;
  const Vector2d centre(32.3, 31.6);
  const double radius = 18;
  Image<float> depth(w, h, 50.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if ((Vector2d(x + 0.5, y + 0.5) - centre).norm() < radius) depth(x, y) = 10.0f;
  const std::vector<EdgeChain> chains = siv::canny_chains(depth, CannyParams{});
  REQUIRE(chains.size() == 1);
  CHECK(chains[0].closed);
  double worst = 0, mean = 0;
  for (const Vector2d& p : chains[0].points) {
    const double d = std::abs((p - centre).norm() - radius);
    worst = std::max(worst, d);
    mean += d / static_cast<double>(chains[0].points.size());
  }
  INFO("radius error: max " << worst << " mean " << mean << " px, " << chains[0].points.size() << " points");
  CHECK(worst < 0.5);
  CHECK(mean < 0.25);
  CHECK(siv::chain_length(chains[0]) == Approx(2 * kPi * radius).epsilon(0.08));
}

TEST_CASE("Three normal regions meeting in a Y give lines that meet at the junction", "[canny]") {
  const int w = 64, h = 64;
  const Vector2d junction(32.2, 31.7);
  const Vector3f normals[3] = {Vector3f(0.8f, 0.0f, 0.6f), Vector3f(-0.4f, 0.69f, 0.6f), Vector3f(-0.4f, -0.69f, 0.6f)};
  const Image<Vector3f> image = supersample<Vector3f>(w, h, 4, [&](Vector2d p) {
    const double a = std::atan2(p.y() - junction.y(), p.x() - junction.x());  // -pi..pi, y down
    const int sector = a >= -kPi / 2 && a < kPi / 6 ? 0 : (a >= kPi / 6 && a < 5 * kPi / 6 ? 1 : 2);
    return normals[sector];
  });
  CannyParams params;
  params.junction_gap_px = 0;
  const std::vector<EdgeChain> open = siv::canny_chains(image, params);
  params.junction_gap_px = CannyParams{}.junction_gap_px;
  const std::vector<EdgeChain> joined = siv::canny_chains(image, params);
  const double gap_off = junction_gap(open, junction, 6), gap_on = junction_gap(joined, junction, 6);
  INFO("gap at the junction: " << gap_off << " px without closing, " << gap_on << " px with");
  CHECK(gap_off > 0.5);
  CHECK(gap_on <= 0.5);
  // All three edges reach the junction.
  for (const double a : {-kPi / 2, kPi / 6, 5 * kPi / 6}) {
    const Vector2d dir(std::cos(a), std::sin(a));
    bool is_near = false;
    for (const EdgeChain& c : joined)
      for (const Vector2d& p : c.points) {
        const Vector2d v = p - junction;
        if (v.norm() < 3 && v.dot(dir) > -0.5) is_near = true;
      }
    CHECK(is_near);
  }
  // Far from the junction every chain point lies on one of the three rays.
  for (const EdgeChain& c : joined)
    for (const Vector2d& p : c.points) {
      const Vector2d v = p - junction;
      if (v.norm() < 5 || p.minCoeff() < 6 || p.maxCoeff() > w - 6) continue;
      double d = std::numeric_limits<double>::infinity();
      for (const double a : {-kPi / 2, kPi / 6, 5 * kPi / 6}) {
        const Vector2d dir(std::cos(a), std::sin(a));
        if (v.dot(dir) > 0) d = std::min(d, std::abs(dir.x() * v.y() - dir.y() * v.x()));
      }
      CHECK(d < 0.3);
    }
}

TEST_CASE("A ramp in normal-like channels has the structure tensor's analytic magnitude", "[canny]") {
  // Channel 0 rises and channel 1 falls across the ramp: a crease whose channel sum is flat.
  const int w = 64, h = 64;
  const Vector2d n(std::cos(0.4), std::sin(0.4));
  auto ramp = [&](double width, double a) {
    const double c = n.dot(Vector2d(32.2, 31.9));
    return supersample<Vector3f>(w, h, 1, [=](Vector2d p) {
      const double t = std::clamp((n.dot(p) - c) / width + 0.5, 0.0, 1.0);
      return Vector3f(static_cast<float>(0.2 + a * t), static_cast<float>(0.7 - a * t), 0.6f);
    });
  };
  auto channel_sum = [](const Image<Vector3f>& image) {
    Image<float> sum(image.width(), image.height());
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) sum(x, y) = image(x, y).sum();
    return sum;
  };
  SECTION("the magnitude inside a wide ramp is sqrt(2) a / width, the channel sum's is 0") {
    const Image<Vector3f> image = ramp(24, 0.6);
    const Image<float> tensor = siv::canny_gradient_magnitude(image, 1.0);
    const Image<float> summed = siv::canny_gradient_magnitude(channel_sum(image), 1.0);
    const double analytic = std::sqrt(2.0) * 0.6 / 24;
    for (const auto& [x, y] : {std::pair{32, 31}, std::pair{30, 35}, std::pair{35, 28}}) {
      CHECK(tensor(x, y) == Approx(analytic).epsilon(1e-3));
      CHECK(summed(x, y) < 1e-5);
    }
  }
  SECTION("a narrow ramp is found on its centre line; the channel sum finds nothing") {
    const Image<Vector3f> image = ramp(3, 1.0);
    const std::vector<EdgeChain> chains = siv::canny_chains(image, CannyParams{});
    REQUIRE(chains.size() == 1);
    const Errors e = line_errors(chains, n, n.dot(Vector2d(32.2, 31.9)), w, h, 8);
    INFO("ramp centre: max " << e.max_subpixel << " mean " << e.mean_subpixel << " px");
    CHECK(e.count > 30);
    CHECK(e.max_subpixel < 0.15);
    CHECK(siv::canny_chains(channel_sum(image), CannyParams{}).empty());
  }
}

TEST_CASE("Hysteresis keeps weak edges connected to strong ones and drops isolated weak ones", "[canny]") {
  const int w = 96, h = 48;
  // A step at y = 20.4 whose height falls from 1 (gradient peak about 0.4 > high) to 0.3 (about 0.12:
  // between low and high) over x = 30 .. 50, slowly enough that the fall makes no edge of its own.
  auto image_of = [&](bool is_strong_part) {
    return supersample<float>(w, h, 8, [=](Vector2d p) {
      const double height = is_strong_part ? 1.0 - 0.7 * std::clamp((p.x() - 30) / 20, 0.0, 1.0) : 0.3;
      return p.y() < 20.4 ? 0.0f : static_cast<float>(height);
    });
  };
  const std::vector<EdgeChain> connected = siv::canny_chains(image_of(true), CannyParams{});
  REQUIRE(connected.size() == 1);
  double x_max = 0;
  for (const Vector2d& p : connected[0].points) x_max = std::max(x_max, p.x());
  CHECK(x_max > w - 3);
  CHECK(siv::canny_chains(image_of(false), CannyParams{}).empty());
  // With low above the weak part, the chain stops where the edge weakens.
  CannyParams strict;
  strict.low = 0.15;
  const std::vector<EdgeChain> cut = siv::canny_chains(image_of(true), strict);
  REQUIRE(cut.size() == 1);
  x_max = 0;
  for (const Vector2d& p : cut[0].points) x_max = std::max(x_max, p.x());
  CHECK(x_max < 50);
}

TEST_CASE("Canny chains are deterministic", "[canny]") {
  const int w = 80, h = 70;
  siv::Pcg32 rng = siv::derive_stream(7, 3);
  Image<float> image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double r = (Vector2d(x + 0.5, y + 0.5) - Vector2d(40, 33)).norm();
      image(x, y) = static_cast<float>((r < 25 ? 10.0 : 50.0) + (r < 12 ? 5.0 : 0.0) + rng.uniform(-1.5, 1.5));
    }
  const std::vector<EdgeChain> a = siv::canny_chains(image, CannyParams{});
  const std::vector<EdgeChain> b = siv::canny_chains(image, CannyParams{});
  REQUIRE(a.size() > 1);
  CHECK(a == b);
}

TEST_CASE("Bad Canny parameters are refused naming the field", "[canny]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto refused = [](const CannyParams& p, const std::string& field) {
    REQUIRE_THROWS_AS(siv::check_canny_params(p, "style.json", "labels.3.outline"), siv::InputError);
    REQUIRE_THROWS_WITH(siv::check_canny_params(p, "style.json", "labels.3.outline"),
                        Catch::Contains("labels.3.outline." + field) && Catch::Contains("style.json"));
    REQUIRE_THROWS_WITH(siv::canny_chains(Image<float>(4, 4), p), Catch::Contains("canny." + field));
  };
  CannyParams p;
  p.sigma_px = -0.5;
  refused(p, "sigma_px");
  p.sigma_px = 10.5;
  refused(p, "sigma_px");
  p.sigma_px = nan;
  refused(p, "sigma_px");
  p = {};
  p.low = -0.1;
  refused(p, "low");
  p = {};
  p.high = p.low;
  refused(p, "high");
  p.high = std::numeric_limits<double>::infinity();
  refused(p, "high");
  p = {};
  p.min_length_px = -1;
  refused(p, "min_length_px");
  p = {};
  p.junction_gap_px = 20.5;
  refused(p, "junction_gap_px");
  p.junction_gap_px = nan;
  refused(p, "junction_gap_px");
  CHECK_NOTHROW(siv::check_canny_params(CannyParams{}));
  Image<float> holey(8, 8, 1.0f);
  holey(3, 4) = std::numeric_limits<float>::infinity();
  CHECK_THROWS_AS(siv::canny_chains(holey, CannyParams{}), siv::Error);
}

TEST_CASE("An empty or flat image gives no chains", "[canny]") {
  CHECK(siv::canny_chains(Image<float>(), CannyParams{}).empty());
  CHECK(siv::canny_chains(Image<Vector3f>(), CannyParams{}).empty());
  CHECK(siv::canny_gradient_magnitude(Image<float>(), 1.0).empty());
  CHECK(siv::canny_chains(Image<float>(1, 1, 3.0f), CannyParams{}).empty());
  CHECK(siv::canny_chains(Image<float>(40, 30, 3.0f), CannyParams{}).empty());
  CHECK(siv::canny_chains(Image<Vector3f>(40, 30, Vector3f(0, 0, 1)), CannyParams{}).empty());
}

TEST_CASE("Canny refuses a pixel that is not finite, naming the pixel", "[canny]") {
  for (const int x : {0, 5, 39}) {
    Image<float> depth(40, 30, 1.0f);
    depth(x, 7) = std::numeric_limits<float>::quiet_NaN();
    depth(x, 20) = std::numeric_limits<float>::infinity();  // a later row: the first one in scan order is named
    CHECK_THROWS_WITH(siv::canny_chains(depth, CannyParams{}), Catch::Contains("(" + std::to_string(x) + ", 7)"));
    Image<Vector3f> normal(40, 30, Vector3f(0, 0, -1));
    normal(x, 9).y() = -std::numeric_limits<float>::infinity();
    CHECK_THROWS_WITH(siv::canny_chains(normal, CannyParams{}), Catch::Contains("(" + std::to_string(x) + ", 9)"));
  }
}
