// The label region's clip path against analytic phantoms: smooth discs and rings whose coverage field is
// known, labels side by side, regions on the image border, saddles, empty regions, determinism and
// smoothness.
#include "npr/silhouette.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"

namespace {

using siv::ClipPath;
using siv::ClipSubpath;
using siv::GBuffers;
using siv::Image;
using Vec2 = Eigen::Vector2d;

GBuffers empty_buffers(int w, int h) { return siv::make_empty_gbuffers(w, h); }

// The smooth coverage of a disc of radius r (px) about c: 0.5 on the circle, falling linearly over 2 band px.
double disc_coverage(Vec2 p, Vec2 c, double r, double band) {
  return std::clamp(0.5 + (r - (p - c).norm()) / (2 * band), 0.0, 1.0);
}

Vec2 centre_of(int x, int y) {
  return {x + 0.5, y + 0.5};
}

// Paints a disc of `label` into the buffers (coverage is the max with what is there; hits where >= 0.5).
// band <= 0 gives the binary coverage of nearest-neighbour lookup.
void paint_disc(GBuffers& g, Vec2 c, double r, double band, std::uint8_t label) {
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const Vec2 p = centre_of(x, y);
      const double cov = band > 0 ? disc_coverage(p, c, r, band) : ((p - c).norm() <= r ? 1.0 : 0.0);
      g.coverage(x, y) = std::max(g.coverage(x, y), static_cast<float>(cov));
      if (cov >= 0.5) {
        g.label(x, y) = label;
        g.segment(x, y) = label;
      }
    }
}

double signed_area(const ClipSubpath& s) {
  double a = 0;
  for (std::size_t i = 0, n = s.points.size(); i < n; ++i) {
    const Vec2 &u = s.points[i], &v = s.points[(i + 1) % n];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

// Even-odd area of the whole path.
double area(const ClipPath& p) {
  // Subpaths are nested and disjoint, so the even-odd area is the sum of the signed areas up to one sign
  // when outer boundaries and holes run opposite ways (checked separately).
  double a = 0;
  for (const auto& s : p.subpaths) a += signed_area(s);
  return std::abs(a);
}

bool point_in(const ClipPath& p, Vec2 q) {  // even-odd
  bool in = false;
  for (const auto& s : p.subpaths)
    for (std::size_t i = 0, n = s.points.size(); i < n; ++i) {
      const Vec2 &a = s.points[i], &b = s.points[(i + 1) % n];
      if ((a.y() > q.y()) != (b.y() > q.y()) &&
          q.x() < a.x() + (q.y() - a.y()) / (b.y() - a.y()) * (b.x() - a.x()))
        in = !in;
    }
  return in;
}

double cross(Vec2 a, Vec2 b) {
  return a.x() * b.y() - a.y() * b.x();
}

bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {  // proper or touching intersection
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c),
               d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0) || d1 == 0 || d2 == 0) && ((d3 > 0) != (d4 > 0) || d3 == 0 || d4 == 0) &&
         std::min(a.x(), b.x()) <= std::max(c.x(), d.x()) &&
         std::min(c.x(), d.x()) <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= std::max(c.y(), d.y()) && std::min(c.y(), d.y()) <= std::max(a.y(), b.y());
}

// No two non-adjacent edges of the path meet (brute force): every subpath is simple and none touch.
bool is_simple(const ClipPath& p) {
  struct Edge {
    Vec2 a, b;
    std::size_t sub, i, n;
  };
  std::vector<Edge> edges;
  for (std::size_t s = 0; s < p.subpaths.size(); ++s) {
    const auto& pts = p.subpaths[s].points;
    for (std::size_t i = 0; i < pts.size(); ++i)
      edges.push_back({pts[i], pts[(i + 1) % pts.size()], s, i, pts.size()});
  }
  for (std::size_t i = 0; i < edges.size(); ++i)
    for (std::size_t j = i + 1; j < edges.size(); ++j) {
      const Edge &e = edges[i], &f = edges[j];
      if (e.sub == f.sub && ((e.i + 1) % e.n == f.i || (f.i + 1) % f.n == e.i)) continue;  // adjacent
      if (segments_cross(e.a, e.b, f.a, f.b)) return false;
    }
  return true;
}

double max_radius_error(const ClipSubpath& s, Vec2 c, double r) {
  double e = 0;
  for (const Vec2& p : s.points) e = std::max(e, std::abs((p - c).norm() - r));
  return e;
}

// The largest angle (degrees) between consecutive edges: what a magnified outline shows as corners.
double max_turning_deg(const ClipSubpath& s) {
  double worst = 0;
  const auto& p = s.points;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const Vec2 u = p[(i + 1) % n] - p[i], v = p[(i + 2) % n] - p[(i + 1) % n];
    worst = std::max(worst, std::abs(std::atan2(cross(u, v), u.dot(v))) * 180 / std::numbers::pi);
  }
  return worst;
}

}  // namespace

TEST_CASE("The clip of a smooth disc lies on the true circle", "[silhouette]") {
  struct Case {
    int w, h;
    Vec2 c;
    double r;
  };
  const double band = 1.5;
  for (const Case& k : {Case{24, 24, {12.0, 12.0}, 4.0}, Case{40, 32, {17.3, 15.8}, 9.6},
                        Case{96, 80, {47.71, 39.13}, 31.4}, Case{160, 160, {80.25, 79.6}, 70.2}}) {
    GBuffers g = empty_buffers(k.w, k.h);
    paint_disc(g, k.c, k.r, band, 3);
    const ClipPath clip = siv::label_region_clip(g, 3);
    INFO("disc r = " << k.r << " centre (" << k.c.x() << ", " << k.c.y() << ")");
    REQUIRE(clip.subpaths.size() == 1);
    CHECK(clip.rule == siv::FillRule::EvenOdd);
    const ClipSubpath& s = clip.subpaths[0];
    CHECK(s.kind == siv::CurveKind::Polyline);
    const double err = max_radius_error(s, k.c, k.r);
    INFO("max |distance - r| = " << err << " px, " << s.points.size() << " vertices");
    // The field is linear in the distance, so only the distance's own curvature along a 1 px cell edge is
    // left: linear interpolation overestimates it by at most 1 / (8 r) px.
    CHECK(err <= 1 / (8 * (k.r - 1)));
    const double exact = std::numbers::pi * k.r * k.r;
    INFO("area " << area(clip) << " vs pi r^2 " << exact);
    // Chords of at most sqrt(2) px cut pi s^2 / 6 ~ 1 px^2 off in all, the vertex error at most as much
    // again; a radius off by 0.1 px would be 2 pi r 0.1 = 2 px^2 at r = 4 and 44 px^2 at r = 70.
    CHECK(std::abs(area(clip) - exact) < 2.0);
    CHECK(signed_area(s) < 0);  // anticlockwise on the page: negative in y-down image px
    CHECK(is_simple(clip));
    // Every pixel centre of the label lies inside, every other one outside.
    for (int y = 0; y < k.h; ++y)
      for (int x = 0; x < k.w; ++x) CHECK(point_in(clip, centre_of(x, y)) == (g.label(x, y) == 3));
  }
}

TEST_CASE("A ring gives an outer boundary and a hole of opposite turns, even-odd", "[silhouette]") {
  const Vec2 c{30.4, 29.7};
  const double r_out = 22.5, r_in = 11.2, band = 1.5;
  GBuffers g = empty_buffers(64, 60);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const Vec2 p = centre_of(x, y);
      const double cov = std::min(disc_coverage(p, c, r_out, band), 1 - disc_coverage(p, c, r_in, band));
      g.coverage(x, y) = static_cast<float>(cov);
      g.label(x, y) = cov >= 0.5 ? 2 : 0;
    }
  const ClipPath clip = siv::label_region_clip(g, 2);
  REQUIRE(clip.subpaths.size() == 2);
  CHECK(clip.rule == siv::FillRule::EvenOdd);
  const ClipSubpath& outer = std::abs(signed_area(clip.subpaths[0])) > std::abs(signed_area(clip.subpaths[1]))
                                 ? clip.subpaths[0]
                                 : clip.subpaths[1];
  const ClipSubpath& hole = &outer == &clip.subpaths[0] ? clip.subpaths[1] : clip.subpaths[0];
  CHECK(max_radius_error(outer, c, r_out) <= 1 / (8 * (r_out - 1)));
  CHECK(max_radius_error(hole, c, r_in) <= 1 / (8 * (r_in - 1)));
  CHECK(signed_area(outer) < 0);
  CHECK(signed_area(hole) > 0);
  const double exact = std::numbers::pi * (r_out * r_out - r_in * r_in);
  CHECK(std::abs(area(clip) - exact) < 4.0);
  CHECK(is_simple(clip));
  CHECK_FALSE(point_in(clip, c));
  CHECK(point_in(clip, c + Vec2{0.5 * (r_in + r_out), 0}));
}

TEST_CASE("Two labels side by side share one boundary, each reaching a tenth of a pixel past it", "[silhouette]") {
  // One disc; its left half hit label 1, its right half label 2.
  const Vec2 c{20.0, 16.0};
  const double r = 12.3;
  GBuffers g = empty_buffers(40, 32);
  paint_disc(g, c, r, 1.5, 1);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 20; x < g.width(); ++x)
      if (g.label(x, y) == 1) g.label(x, y) = 2;

  const siv::Image<float> f1 = siv::label_region_field(g, 1);
  CHECK(f1(25, 16) == Approx(0.1f));  // the other label's pixel, coverage 1: 1 - 1 + 0.1
  CHECK(f1(10, 16) == 1.0f);          // deep inside
  CHECK(g.label(7, 16) == 0);
  CHECK(f1(7, 16) == g.coverage(7, 16));  // no hit: the coverage
  CHECK(f1(7, 16) > 0.3f);
  CHECK(f1(7, 16) < 0.5f);

  const ClipPath a = siv::label_region_clip(g, 1), b = siv::label_region_clip(g, 2);
  REQUIRE(a.subpaths.size() == 1);
  REQUIRE(b.subpaths.size() == 1);
  // Where both sides are fully covered the crossing lies 0.5 / 0.9 px past the pixel centre 19.5 (or 20.5).
  const double reach = 0.5 / 0.9;
  for (const Vec2& p : a.subpaths[0].points)
    if (std::abs(p.y() - c.y()) < 8 && p.x() > 19) CHECK(p.x() == Approx(19.5 + reach).margin(1e-6));
  for (const Vec2& p : b.subpaths[0].points)
    if (std::abs(p.y() - c.y()) < 8 && p.x() < 21) CHECK(p.x() == Approx(20.5 - reach).margin(1e-6));
  // The overlap stays within the thin band around x = 20; inside the disc no point is in neither region.
  for (double y = 0.05; y < 32; y += 0.1)
    for (double x = 0.05; x < 40; x += 0.1) {
      const bool in_a = point_in(a, {x, y}), in_b = point_in(b, {x, y});
      if (in_a && in_b) CHECK(std::abs(x - 20.0) < 0.06);
      if (std::hypot(x - c.x(), y - c.y()) < r - 1) CHECK((in_a || in_b));
    }
  const double exact = std::numbers::pi * r * r;
  CHECK(area(a) + area(b) > 0.99 * exact);
  CHECK(std::abs(area(a) - area(b)) < 1e-6);  // mirror images
}

TEST_CASE("A region on the image border closes along the border", "[silhouette]") {
  SECTION("a full-coverage block against three sides") {
    GBuffers g = empty_buffers(20, 10);
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 10; ++x) {
        g.label(x, y) = 4;
        g.coverage(x, y) = 1;
      }
    const ClipPath clip = siv::label_region_clip(g, 4);
    REQUIRE(clip.subpaths.size() == 1);
    bool on_left = false;
    for (const Vec2& p : clip.subpaths[0].points) {
      CHECK(p.x() >= 0);
      CHECK(p.x() <= 10);
      CHECK(p.y() >= 0);
      CHECK(p.y() <= 10);
      on_left = on_left || p.x() == 0;
    }
    CHECK(on_left);
    // The block [0, 10] x [0, 10] less the four half-pixel corner triangles (1/8 px^2 each).
    CHECK(area(clip) == Approx(100 - 4 * 0.125).margin(1e-9));
  }
  SECTION("a disc centred on the corner") {
    GBuffers g = empty_buffers(40, 36);
    paint_disc(g, {0.0, 0.0}, 15.2, 1.5, 1);
    const ClipPath clip = siv::label_region_clip(g, 1);
    REQUIRE(clip.subpaths.size() == 1);
    CHECK(clip.subpaths[0].points.size() > 20);
    for (const Vec2& p : clip.subpaths[0].points) {
      CHECK(p.x() >= 0);
      CHECK(p.y() >= 0);
      // On the circle, or on the border (within the half pixel between the border and the first centres).
      const bool on_circle = std::abs(p.norm() - 15.2) < 1 / (8 * 14.2);
      CHECK((on_circle || p.x() < 0.5 || p.y() < 0.5));
    }
    const double quarter = std::numbers::pi * 15.2 * 15.2 / 4;
    CHECK(std::abs(area(clip) - quarter) / quarter < 0.02);
    CHECK(is_simple(clip));
  }
}

TEST_CASE("Saddles follow the cell mean, the same way under mirroring", "[silhouette]") {
  // Two diagonal pixels in a 2 x 2 image, level 0.5: their cell's mean decides whether they join.
  auto diagonal = [](float a, bool main_diagonal) {
    Image<float> f(2, 2, 0.0f);
    if (main_diagonal) {
      f(0, 0) = a;
      f(1, 1) = a;
    } else {
      f(1, 0) = a;
      f(0, 1) = a;
    }
    return f;
  };
  for (bool main : {true, false}) {
    const ClipPath joined = siv::level_set_region(diagonal(1.0f, main));  // mean 0.5: inside, joined
    const ClipPath apart = siv::level_set_region(diagonal(0.9f, main));   // mean 0.45: outside, apart
    CHECK(joined.subpaths.size() == 1);
    CHECK(apart.subpaths.size() == 2);
    CHECK(is_simple(joined));
    CHECK(is_simple(apart));
    // The saddle's centre (1, 1) is inside exactly when joined.
    CHECK(point_in(joined, {1.0, 1.0}));
    CHECK_FALSE(point_in(apart, {1.0, 1.0}));
    for (const auto& s : joined.subpaths) CHECK(signed_area(s) < 0);
    for (const auto& s : apart.subpaths) CHECK(signed_area(s) < 0);
  }
  // Mirroring the image mirrors the region: the same areas.
  CHECK(area(siv::level_set_region(diagonal(1.0f, true))) ==
        Approx(area(siv::level_set_region(diagonal(1.0f, false)))).epsilon(1e-12));
  // A checkerboard of 1 and 0: every saddle joins, the inside pixels form one region with holes; its pieces
  // never touch or cross.
  Image<float> board(7, 7, 0.0f);
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 7; ++x) board(x, y) = (x + y) % 2 == 0 ? 1.0f : 0.0f;
  const ClipPath b = siv::level_set_region(board);
  CHECK(is_simple(b));
  int outer = 0, holes = 0;
  for (const auto& s : b.subpaths) (signed_area(s) < 0 ? outer : holes) += 1;
  CHECK(outer == 1);
  CHECK(holes == 12);  // the interior 0-pixels: (x + y) odd with 1 <= x, y <= 5
}

TEST_CASE("An empty region gives no subpaths", "[silhouette]") {
  CHECK(siv::level_set_region(Image<float>(16, 12, 0.0f)).subpaths.empty());
  CHECK(siv::level_set_region(Image<float>(16, 12, 0.49f)).subpaths.empty());
  CHECK(siv::level_set_region(Image<float>()).subpaths.empty());
  GBuffers g = empty_buffers(20, 20);
  paint_disc(g, {10, 10}, 6, 1.5, 1);
  CHECK(siv::label_region_clip(g, 2).subpaths.empty());  // no pixel of label 2
  // A single sample exactly at the level with nothing around is a point: a zero-area polygon, dropped.
  Image<float> point(5, 5, 0.0f);
  point(2, 2) = 0.5f;
  CHECK(siv::level_set_region(point).subpaths.empty());
  CHECK_THROWS_AS(siv::label_region_field(g, 0), siv::Error);
  CHECK_THROWS_AS(siv::level_set_region(point, 0.0), siv::Error);
}

TEST_CASE("The same field gives the same polygons in the same order", "[silhouette]") {
  GBuffers g = empty_buffers(80, 60);
  paint_disc(g, {60.3, 15.2}, 8.1, 1.5, 1);
  paint_disc(g, {18.7, 20.9}, 11.4, 1.5, 1);
  paint_disc(g, {40.2, 45.5}, 9.3, 1.5, 1);
  const ClipPath a = siv::label_region_clip(g, 1);
  const GBuffers copy = g;
  const ClipPath b = siv::label_region_clip(copy, 1);
  REQUIRE(a.subpaths.size() == 3);
  CHECK(a == b);
  // Each subpath starts at its first crossing of a horizontal grid line (pixel-centre row), in row-major
  // order.
  for (std::size_t i = 0; i + 1 < a.subpaths.size(); ++i) {
    const Vec2 p = a.subpaths[i].points[0], q = a.subpaths[i + 1].points[0];
    CHECK((p.y() < q.y() || (p.y() == q.y() && p.x() < q.x())));
  }
  // The first is the disc reaching highest, about (60.3, 15.2).
  CHECK(std::abs((a.subpaths[0].points[0] - Vec2{60.3, 15.2}).norm() - 8.1) < 1 / (8 * 7.1));
}

TEST_CASE("Magnified 8x the smooth outline has no stair steps, the binary one does", "[silhouette]") {
  const Vec2 c{70.3, 69.8};
  const double r = 60.4;
  GBuffers smooth = empty_buffers(140, 140), binary = empty_buffers(140, 140);
  paint_disc(smooth, c, r, 1.5, 1);
  paint_disc(binary, c, r, 0, 1);
  const ClipPath s = siv::label_region_clip(smooth, 1), b = siv::label_region_clip(binary, 1);
  REQUIRE(s.subpaths.size() == 1);
  REQUIRE(b.subpaths.size() == 1);
  // At 8x one image px is 8 device px: an outline error of 1/8 px is one device pixel.
  const double err_s = max_radius_error(s.subpaths[0], c, r), err_b = max_radius_error(b.subpaths[0], c, r);
  const double turn_s = max_turning_deg(s.subpaths[0]), turn_b = max_turning_deg(b.subpaths[0]);
  INFO("smooth: error " << err_s << " px, turning " << turn_s << " deg; binary: error " << err_b
                        << " px, turning " << turn_b << " deg");
  CHECK(err_s * 8 < 0.1);
  CHECK(turn_s < 2.0);  // a 1 px step along r = 60 px turns by about 1 degree
  CHECK(err_b * 8 > 2.0);
  CHECK(turn_b >= 45.0 - 1e-9);
}
