// The stroke geometry against analytic truth: the filled outline (nonzero winding) covers every point within
// the brush radius of the centreline and nothing beyond it plus the tolerance (no spikes at cusps, no holes,
// no bow-ties); flattening stays within tolerance; shade pieces split exactly where the level changes.
#include "render/stroke_geometry.h"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace {

using siv::render::CubicSegment;
using siv::render::OutlinePath;
using siv::render::PathOp;
using siv::render::Vec2;

constexpr double kPi = std::numbers::pi;

Vec2 bezier_at(const CubicSegment& c, double t) {
  const double u = 1 - t;
  return u * u * u * c.p0 + 3 * u * u * t * c.p1 + 3 * u * t * t * c.p2 + t * t * t * c.p3;
}

// The outline as closed polygons (arcs sampled every 2 degrees).
std::vector<std::vector<Vec2>> polygons(const OutlinePath& path) {
  std::vector<std::vector<Vec2>> out;
  for (const PathOp& op : path.ops) {
    switch (op.kind) {
      case PathOp::Kind::MoveTo: out.push_back({op.p}); break;
      case PathOp::Kind::LineTo: out.back().push_back(op.p); break;
      case PathOp::Kind::CurveTo: {
        const Vec2 p0 = out.back().back();
        for (int k = 1; k <= 64; ++k) {
          const double t = k / 64.0, u = 1 - t;
          out.back().push_back(u * u * u * p0 + 3 * u * u * t * op.c1 + 3 * u * t * t * op.c2 + t * t * t * op.p);
        }
        break;
      }
      case PathOp::Kind::Arc: {
        const int n = std::max(2, static_cast<int>(std::ceil((op.a1 - op.a0) / (kPi / 90))));
        for (int k = 0; k <= n; ++k) {
          const double a = op.a0 + (op.a1 - op.a0) * k / n;
          out.back().push_back(op.p + op.radius * Vec2(std::cos(a), std::sin(a)));
        }
        break;
      }
      case PathOp::Kind::Close: break;
    }
  }
  return out;
}

int winding(const std::vector<std::vector<Vec2>>& polys, const Vec2& p) {
  int w = 0;
  for (const auto& poly : polys)
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec2& a = poly[i];
      const Vec2& b = poly[(i + 1) % poly.size()];
      const double side = (b.x() - a.x()) * (p.y() - a.y()) - (p.x() - a.x()) * (b.y() - a.y());
      if (a.y() <= p.y()) {
        if (b.y() > p.y() && side > 0) ++w;
      } else if (b.y() <= p.y() && side < 0) {
        --w;
      }
    }
  return w;
}

struct Sample {
  Vec2 c;
  double r;
};

std::vector<Sample> dense_samples(const std::vector<CubicSegment>& chain) {
  std::vector<Sample> s;
  for (const auto& c : chain)
    for (int k = 0; k <= 2000; ++k) {
      const double t = k / 2000.0;
      s.push_back({bezier_at(c, t), c.r0 + t * (c.r1 - c.r0)});
    }
  return s;
}

enum class Method { Polygon, Bezier };

OutlinePath outline_of(const std::vector<CubicSegment>& chain, double tol, Method method) {
  OutlinePath path;
  if (method == Method::Polygon)
    siv::render::append_outline(siv::render::flatten(chain, tol), tol, path);
  else
    siv::render::append_stroke_outline(chain, tol, path);
  return path;
}

// Checks coverage: inside at 0.9 r around the centreline, outside beyond r + tolerance + polygonisation slack.
void check_outline(const std::vector<CubicSegment>& chain, double tol, Method method) {
  INFO((method == Method::Polygon ? "polygon outline" : "Bezier outline"));
  const OutlinePath path = outline_of(chain, tol, method);
  const auto polys = polygons(path);
  const auto samples = dense_samples(chain);
  std::size_t misses = 0, spikes = 0, inside_checks = 0, outside_checks = 0;
  for (std::size_t i = 0; i < samples.size(); i += 7)
    for (int a = 0; a < 12; ++a)
      for (double f : {0.0, 0.5, 0.9}) {
        const Vec2 p = samples[i].c + f * samples[i].r * Vec2(std::cos(a * kPi / 6), std::sin(a * kPi / 6));
        ++inside_checks;
        if (winding(polys, p) == 0) ++misses;
      }
  // Grid over the bounding box (plus margin); keep points clearly outside the brush.
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9, rmax = 0;
  for (const auto& s : samples) {
    x0 = std::min(x0, s.c.x()), y0 = std::min(y0, s.c.y()), x1 = std::max(x1, s.c.x()), y1 = std::max(y1, s.c.y());
    rmax = std::max(rmax, s.r);
  }
  const double slack = tol + 0.01 * rmax + 1e-3;  // 2-degree arc sampling lies inside; slack covers the ribbon chords
  for (double y = y0 - rmax - 1; y <= y1 + rmax + 1; y += 0.173)
    for (double x = x0 - rmax - 1; x <= x1 + rmax + 1; x += 0.173) {
      double excess = 1e9;
      for (const auto& s : samples) excess = std::min(excess, (Vec2(x, y) - s.c).norm() - s.r);
      if (excess <= slack) continue;
      ++outside_checks;
      if (winding(polys, {x, y}) != 0) ++spikes;
    }
  INFO("inside checks " << inside_checks << ", outside checks " << outside_checks);
  CHECK(misses == 0);
  CHECK(spikes == 0);
  CHECK(outside_checks > 100);
}

void check_outline(const std::vector<CubicSegment>& chain, double tol) {
  check_outline(chain, tol, Method::Polygon);
  check_outline(chain, tol, Method::Bezier);
}

// The largest distance of the outline's boundary from the exact brush boundary: every sampled boundary point
// x has min_i |x - c_i| - r_i within `bound` of zero.
double boundary_error(const std::vector<CubicSegment>& chain, const OutlinePath& path) {
  const auto polys = polygons(path);
  const auto samples = dense_samples(chain);
  double worst = 0;
  for (const auto& poly : polys)
    for (const Vec2& x : poly) {
      double excess = 1e9;
      for (const auto& s : samples) excess = std::min(excess, (x - s.c).norm() - s.r);
      worst = std::max(worst, std::abs(excess));
    }
  return worst;
}

std::size_t count_ops(const OutlinePath& path, PathOp::Kind kind) {
  return static_cast<std::size_t>(
      std::count_if(path.ops.begin(), path.ops.end(), [&](const PathOp& op) { return op.kind == kind; }));
}

CubicSegment cubic(Vec2 a, Vec2 b, Vec2 c, Vec2 d, double r0, double r1) { return {a, b, c, d, r0, r1, 1, 1, false}; }

}  // namespace

TEST_CASE("The outline of a cusp has no spike and no hole", "[render][geometry]") {
  check_outline({cubic({0, 0}, {12, -8}, {0, -8}, {12, 0}, 1.5, 1.5)}, 0.03);  // crossed controls: a cusp
  check_outline({cubic({0, 0}, {12, -8}, {0, -8}, {12, 0}, 0.3, 3)}, 0.03);
}

TEST_CASE("The outline of a loop, a hairpin and a strong taper is exact", "[render][geometry]") {
  check_outline({cubic({0, 0}, {20, 12}, {-8, 12}, {12, 0}, 2, 0.1)}, 0.03);   // self-crossing loop
  check_outline({cubic({0, 0}, {15, 0}, {15, 1}, {0, 1}, 0.8, 0.8)}, 0.03);    // hairpin tighter than the width
  check_outline({cubic({0, 0}, {3, 0}, {6, 0}, {9, 0}, 4, 0.2)}, 0.03);        // taper faster than the length
}

TEST_CASE("The outline of a polyline zigzag has round joins and no spikes", "[render][geometry]") {
  std::vector<CubicSegment> chain;
  for (int i = 0; i < 5; ++i) {
    const Vec2 a(4.0 * i, i % 2 ? 3.0 : 0.0), b(4.0 * (i + 1), i % 2 ? 0.0 : 3.0);
    chain.push_back({a, a + (b - a) / 3, a + 2 * (b - a) / 3, b, 0.5 + 0.2 * i, 0.7 + 0.2 * i, 1, 1, true});
  }
  check_outline(chain, 0.03);
  // A full reversal: the path goes back on itself.
  check_outline({{{0, 0}, {1, 0}, {2, 0}, {3, 0}, 1, 1, 1, 1, true}, {{3, 0}, {2, 0}, {1, 0}, {0, 0}, 1, 0.5, 1, 1, true}}, 0.03);
}

TEST_CASE("Flattening stays within tolerance of the curve and adapts to it", "[render][geometry]") {
  const double tol = 0.03;
  const std::vector<CubicSegment> chain = {cubic({0, 0}, {50, -60}, {100, 60}, {150, 0}, 1, 1)};
  const auto flat = siv::render::flatten(chain, tol);
  const auto samples = dense_samples(chain);
  double worst = 0;
  for (const auto& s : samples) {
    double best = 1e9;
    for (std::size_t i = 0; i + 1 < flat.size(); ++i) {
      const Vec2 a = flat[i].p, b = flat[i + 1].p;
      const double t = std::clamp((s.c - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (s.c - (a + t * (b - a))).norm());
    }
    worst = std::max(worst, best);
  }
  CHECK(worst <= tol);
  CHECK(flat.size() < 400);  // adaptive: about 100 vertices for this curve, not thousands
  const auto coarse = siv::render::flatten(chain, 0.3);
  CHECK(coarse.size() < flat.size() / 2);
  const std::vector<CubicSegment> straight = {{{0, 0}, {1, 0}, {2, 0}, {3, 0}, 1, 1, 0, 0, true}};
  const auto line = siv::render::flatten(straight, tol);
  CHECK(line.size() == 2);
}

TEST_CASE("Shade pieces split where the quantised shade changes", "[render][geometry]") {
  std::vector<CubicSegment> chain = {{{0, 0}, {1, 0}, {2, 0}, {3, 0}, 1, 1, 0, 1, true},
                                     {{3, 0}, {4, 0}, {5, 0}, {6, 0}, 1, 1, 1, 1, true}};
  const auto pieces = siv::render::shade_pieces(chain, 5);  // levels at 0, .25, .5, .75, 1
  REQUIRE(pieces.size() == 5);
  CHECK(pieces.front().u0 == 0);
  CHECK(pieces.back().u1 == 2);
  for (std::size_t j = 0; j < pieces.size(); ++j) {
    CHECK(pieces[j].level == static_cast<int>(j));
    if (j > 0) CHECK(pieces[j].u0 == pieces[j - 1].u1);
  }
  CHECK(pieces[1].u0 == Approx(0.125));  // shade 0.125 = halfway between levels 0 and 1
  CHECK(pieces[4].u0 == Approx(0.875));
  chain[0].s0 = 0.5;
  chain[0].s1 = 0.5;
  chain[1].s0 = chain[1].s1 = 0.5;
  CHECK(siv::render::shade_pieces(chain, 128).size() == 1);
  CHECK(siv::render::shade_level(0.5, 3) == 1);
  CHECK(siv::render::level_shade(1, 3) == 0.5);
}

TEST_CASE("A sub-chain is the same curve between its parameters", "[render][geometry]") {
  const std::vector<CubicSegment> chain = {cubic({0, 0}, {5, 10}, {10, -10}, {15, 0}, 1, 2),
                                           cubic({15, 0}, {20, 10}, {25, 10}, {30, 0}, 2, 4)};
  const auto sub = siv::render::sub_chain(chain, 0.25, 1.5);
  REQUIRE(sub.size() == 2);
  CHECK((sub[0].p0 - bezier_at(chain[0], 0.25)).norm() < 1e-12);
  CHECK((sub[1].p3 - bezier_at(chain[1], 0.5)).norm() < 1e-12);
  CHECK((bezier_at(sub[0], 0.5) - bezier_at(chain[0], 0.625)).norm() < 1e-12);
  CHECK(sub[0].r0 == Approx(1.25));
  CHECK(sub[1].r1 == Approx(3));
  CHECK(siv::render::sub_chain(chain, 0, 2).size() == 2);
}

TEST_CASE("Stroke segments floor the width and map to page points", "[render][geometry]") {
  siv::Stroke s;
  s.nodes = {{{0, 0}, 0.01, 1}, {{10, 0}, 2, 0.5}};
  const auto chain = siv::render::stroke_segments(s, siv::Affine2::scale(2, 2), 0.15);
  REQUIRE(chain.size() == 1);
  CHECK(chain[0].r0 == Approx(0.075));
  CHECK(chain[0].r1 == Approx(1));
  CHECK(chain[0].p3.x() == Approx(20));
  CHECK(chain[0].is_line);
}

TEST_CASE("The Bezier outline of a varying-width curve follows the exact brush within 0.02 pt", "[render][geometry]") {
  // A gentle S in three G1 segments, width 0.6 .. 2.4 pt .. 1 pt (k = dr/ds changes at every joint).
  const std::vector<CubicSegment> chain = {cubic({0, 0}, {10, -6}, {20, -6}, {30, 0}, 0.3, 1.2),
                                           cubic({30, 0}, {40, 6}, {50, 6}, {60, 0}, 1.2, 0.8),
                                           cubic({60, 0}, {70, -6}, {80, -4}, {90, 2}, 0.8, 0.5)};
  check_outline(chain, 0.03, Method::Bezier);
  const OutlinePath path = outline_of(chain, 0.03, Method::Bezier);
  CHECK(boundary_error(chain, path) <= 0.02 + 0.003);  // 0.003: the brush sampled at 2000 points a segment
  // One closed run: one subpath, caps only at its ends, cubics rather than hundreds of lines.
  CHECK(count_ops(path, PathOp::Kind::MoveTo) == 1);
  CHECK(count_ops(path, PathOp::Kind::LineTo) == 0);
  const std::size_t curves = count_ops(path, PathOp::Kind::CurveTo);
  CHECK(curves >= 6);
  CHECK(curves <= 3 * 4);  // at most 3x the centre line's 4 nodes
  // The polygon outline needs far more vertices for the same tolerance.
  CHECK(count_ops(outline_of(chain, 0.03, Method::Polygon), PathOp::Kind::LineTo) > 4 * curves);
}

TEST_CASE("The Bezier outline of a polyline joins its segments with exact round joins", "[render][geometry]") {
  std::vector<CubicSegment> chain;
  const Vec2 pts[] = {{0, 0}, {10, 1}, {20, 0}, {30, 2}, {40, 1}};
  for (int i = 0; i < 4; ++i)
    chain.push_back({pts[i], pts[i] + (pts[i + 1] - pts[i]) / 3, pts[i] + 2 * (pts[i + 1] - pts[i]) / 3, pts[i + 1],
                     0.5 + 0.3 * i, 0.8 + 0.3 * i, 1, 1, true});
  check_outline(chain, 0.03, Method::Bezier);
  const OutlinePath path = outline_of(chain, 0.03, Method::Bezier);
  CHECK(boundary_error(chain, path) <= 0.02 + 0.003);
  CHECK(count_ops(path, PathOp::Kind::MoveTo) == 1);  // one run: no caps inside
  CHECK(count_ops(path, PathOp::Kind::CurveTo) == 0);  // straight sides, arcs at the joints
}

TEST_CASE("Consecutive shade pieces of one stroke meet without a nick", "[render][geometry]") {
  // Two overlapping pieces as the renderer draws them (piece 0 over [0, 1.5], piece 1 over [1, 2]): together
  // they cover exactly the brush of the whole chain, so the union's boundary is the brush's, with no notch.
  const std::vector<CubicSegment> chain = {cubic({0, 0}, {10, -6}, {20, -6}, {30, 0}, 2.0, 0.6),
                                           cubic({30, 0}, {40, 6}, {50, 6}, {60, 0}, 0.6, 1.6)};
  OutlinePath both;
  siv::render::append_stroke_outline(siv::render::sub_chain(chain, 0, 1.5), 0.03, both);
  siv::render::append_stroke_outline(siv::render::sub_chain(chain, 1, 2), 0.03, both);
  const auto polys = polygons(both);
  // Points just inside the brush boundary along the whole stroke are covered, points just outside are not.
  std::size_t misses = 0, spills = 0;
  for (const CubicSegment& c : chain)
    for (int k = 0; k <= 400; ++k) {
      const double t = k / 400.0;
      const Vec2 p = bezier_at(c, t);
      const double u = 1 - t;
      const Vec2 d = 3 * (u * u * (c.p1 - c.p0) + 2 * u * t * (c.p2 - c.p1) + t * t * (c.p3 - c.p2));
      const Vec2 n = Vec2(-d.y(), d.x()).normalized();
      const double r = c.r0 + t * (c.r1 - c.r0);
      for (int side : {-1, 1}) {
        if (winding(polys, p + side * (r - 0.03) * n) == 0) ++misses;
        // Beyond r + 0.03 along the normal is outside the brush wherever dr/ds is small (here |k| < 0.1).
        if (winding(polys, p + side * (r + 0.03) * n) != 0) ++spills;
      }
    }
  CHECK(misses == 0);
  CHECK(spills == 0);
}
