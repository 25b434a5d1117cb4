// Stroke geometry: shade pieces, adaptive flattening and the round-capped outline of varying-width strokes.
// The outline construction (runs + capsules, nonzero union) is explained in stroke_geometry.h.
#include "render/stroke_geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace siv::render {
namespace {

constexpr double kPi = std::numbers::pi;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

Vec2 lerp(const Vec2& a, const Vec2& b, double t) { return a + t * (b - a); }

// De Casteljau split at t: the part [0, t] into `left`, [t, 1] into `right`.
void split(const CubicSegment& c, double t, CubicSegment* left, CubicSegment* right) {
  const Vec2 a = lerp(c.p0, c.p1, t), b = lerp(c.p1, c.p2, t), d = lerp(c.p2, c.p3, t);
  const Vec2 ab = lerp(a, b, t), bd = lerp(b, d, t), m = lerp(ab, bd, t);
  const double rm = c.r0 + t * (c.r1 - c.r0), sm = c.s0 + t * (c.s1 - c.s0);
  if (left) *left = {c.p0, a, ab, m, c.r0, rm, c.s0, sm, c.is_line};
  if (right) *right = {m, bd, d, c.p3, rm, c.r1, sm, c.s1, c.is_line};
}

CubicSegment sub_segment(const CubicSegment& c, double ta, double tb) {
  CubicSegment out = c;
  if (ta > 0) split(c, ta, nullptr, &out);
  if (tb < 1) {
    const double t = ta < 1 ? (tb - ta) / (1 - ta) : 1;
    CubicSegment left;
    split(out, t, &left, nullptr);
    out = left;
  }
  return out;
}

double angle_between(const Vec2& a, const Vec2& b) {
  const double na = a.norm(), nb = b.norm();
  if (na < 1e-12 || nb < 1e-12) return 0;
  return std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0));
}

// Total turning of the control polygon (an upper bound on the curve's tangent turning when it has no
// inflection; a good estimate otherwise).
double control_turn(const CubicSegment& c) {
  Vec2 legs[3] = {c.p1 - c.p0, c.p2 - c.p1, c.p3 - c.p2};
  double turn = 0;
  const Vec2* prev = nullptr;
  for (const Vec2& leg : legs) {
    if (leg.norm() < 1e-12) continue;
    if (prev) turn += angle_between(*prev, leg);
    prev = &leg;
  }
  return turn;
}

double distance_to_line(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len = ab.norm();
  if (len < 1e-12) return (p - a).norm();
  return std::abs(cross(ab, p - a)) / len;
}

// The largest turn at a vertex whose chamfered outer offset stays within `tol` of the round join.
double max_turn(double r, double tol) {
  const double limit = 2 * std::acos(std::max(0.0, 1 - tol / std::max(r, 1e-9)));
  return std::min(limit, kPi / 4);
}

void flatten_cubic(const CubicSegment& c, double tol, int depth, std::vector<FlatVertex>& out) {
  const double len = (c.p1 - c.p0).norm() + (c.p2 - c.p1).norm() + (c.p3 - c.p2).norm();
  const double turn = control_turn(c);
  const double flat = std::max(distance_to_line(c.p1, c.p0, c.p3), distance_to_line(c.p2, c.p0, c.p3));
  const double r = std::max(c.r0, c.r1);
  const double err = flat + r * (1 - std::cos(std::min(turn, kPi) / 2));
  if (c.is_line || depth >= 18 || len < 0.5 * tol || (err <= tol && turn <= kPi / 4)) {
    out.push_back({c.p3, c.r1});
    return;
  }
  CubicSegment left, right;
  split(c, 0.5, &left, &right);
  flatten_cubic(left, tol, depth + 1, out);
  flatten_cubic(right, tol, depth + 1, out);
}

double heading(const Vec2& d) { return std::atan2(d.y(), d.x()); }

Vec2 unit_at(double angle) { return {std::cos(angle), std::sin(angle)}; }

// The convex hull of two discs (a tapered capsule), positively oriented.
void append_capsule(const Vec2& c1, double r1, const Vec2& c2, double r2, OutlinePath& out) {
  const Vec2 d = c2 - c1;
  const double dist = d.norm();
  if (dist + std::min(r1, r2) <= std::max(r1, r2) + 1e-12) {
    if (r1 >= r2)
      append_disc(c1, r1, out);
    else
      append_disc(c2, r2, out);
    return;
  }
  const double phi = heading(d);
  const double alpha = std::acos(std::clamp((r1 - r2) / dist, -1.0, 1.0));
  out.move_to(c1 + r1 * unit_at(phi - alpha));
  out.line_to(c2 + r2 * unit_at(phi - alpha));
  out.arc(c2, r2, phi - alpha, phi + alpha);
  out.line_to(c1 + r1 * unit_at(phi + alpha));
  out.arc(c1, r1, phi + alpha, phi - alpha + 2 * kPi);
  out.close();
}

}  // namespace

std::vector<CubicSegment> stroke_segments(const Stroke& stroke, const Affine2& pt_from_image, double min_width_pt) {
  std::vector<CubicSegment> out;
  const auto& nodes = stroke.nodes;
  if (nodes.empty()) return out;
  auto radius = [&](const StrokeNode& n) { return 0.5 * std::max(n.width_pt, min_width_pt); };
  if (nodes.size() == 1) {
    const Vec2 p = pt_from_image.apply(nodes[0].p);
    out.push_back({p, p, p, p, radius(nodes[0]), radius(nodes[0]), nodes[0].shade, nodes[0].shade, true});
    return out;
  }
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
    CubicSegment c;
    c.p0 = pt_from_image.apply(nodes[i].p);
    c.p3 = pt_from_image.apply(nodes[i + 1].p);
    if (stroke.kind == CurveKind::Bezier) {
      c.p1 = pt_from_image.apply(stroke.controls[2 * i]);
      c.p2 = pt_from_image.apply(stroke.controls[2 * i + 1]);
    } else {
      c.p1 = lerp(c.p0, c.p3, 1.0 / 3);
      c.p2 = lerp(c.p0, c.p3, 2.0 / 3);
      c.is_line = true;
    }
    c.r0 = radius(nodes[i]);
    c.r1 = radius(nodes[i + 1]);
    c.s0 = nodes[i].shade;
    c.s1 = nodes[i + 1].shade;
    out.push_back(c);
  }
  return out;
}

std::vector<CubicSegment> sub_chain(std::span<const CubicSegment> chain, double u0, double u1) {
  std::vector<CubicSegment> out;
  const double m = static_cast<double>(chain.size());
  u0 = std::clamp(u0, 0.0, m);
  u1 = std::clamp(u1, u0, m);
  for (std::size_t k = 0; k < chain.size(); ++k) {
    const double kd = static_cast<double>(k);
    const double ta = std::max(u0 - kd, 0.0), tb = std::min(u1 - kd, 1.0);
    if (ta >= 1 || tb <= 0 || ta >= tb) continue;
    out.push_back(sub_segment(chain[k], ta, tb));
  }
  if (out.empty() && !chain.empty()) {  // u0 == u1: a point
    const std::size_t k = std::min(static_cast<std::size_t>(u0), chain.size() - 1);
    const CubicSegment c = sub_segment(chain[k], 0, std::clamp(u0 - static_cast<double>(k), 0.0, 1.0));
    out.push_back({c.p3, c.p3, c.p3, c.p3, c.r1, c.r1, c.s1, c.s1, true});
  }
  return out;
}

int shade_level(double shade, int levels) {
  const int l = static_cast<int>(std::lround(std::clamp(shade, 0.0, 1.0) * (levels - 1)));
  return std::clamp(l, 0, levels - 1);
}

double level_shade(int level, int levels) { return static_cast<double>(level) / (levels - 1); }

std::vector<ShadePiece> shade_pieces(std::span<const CubicSegment> chain, int levels) {
  std::vector<ShadePiece> pieces;
  if (chain.empty()) return pieces;
  ShadePiece current{0, 0, shade_level(chain[0].s0, levels)};
  for (std::size_t k = 0; k < chain.size(); ++k) {
    const CubicSegment& c = chain[k];
    const int q1 = shade_level(c.s1, levels);
    int q = current.level;
    while (q != q1 && c.s1 != c.s0) {
      // The boundary between level q and its neighbour towards q1, where shade is halfway between the two.
      const int next = q1 > q ? q + 1 : q - 1;
      const double boundary = (q + next) * 0.5 / (levels - 1);
      const double t = std::clamp((boundary - c.s0) / (c.s1 - c.s0), 0.0, 1.0);
      current.u1 = static_cast<double>(k) + t;
      pieces.push_back(current);
      current = {current.u1, current.u1, next};
      q = next;
    }
    current.level = q1;
  }
  current.u1 = static_cast<double>(chain.size());
  pieces.push_back(current);
  // Drop empty pieces left by boundaries that coincide (several level steps at one node).
  std::vector<ShadePiece> out;
  for (const auto& p : pieces)
    if (p.u1 > p.u0 || pieces.size() == 1) out.push_back(p);
  if (out.empty()) out.push_back(pieces.back());
  return out;
}

std::vector<FlatVertex> flatten(std::span<const CubicSegment> chain, double tolerance_pt) {
  std::vector<FlatVertex> raw;
  if (chain.empty()) return raw;
  raw.push_back({chain[0].p0, chain[0].r0});
  for (const auto& c : chain) flatten_cubic(c, tolerance_pt, 0, raw);
  // Merge coincident vertices (keeping the larger radius) so every segment has a direction.
  std::vector<FlatVertex> out;
  for (const auto& v : raw) {
    if (!out.empty() && (v.p - out.back().p).norm() < 1e-7) {
      out.back().r = std::max(out.back().r, v.r);
      continue;
    }
    out.push_back(v);
  }
  return out;
}

void append_disc(const Vec2& centre, double r, OutlinePath& out) {
  out.move_to(centre + Vec2(r, 0));
  out.arc(centre, r, 0, 2 * kPi);
  out.close();
}

void append_outline(std::span<const FlatVertex> line, double tolerance_pt, OutlinePath& out) {
  const std::size_t n = line.size();
  if (n == 0) return;
  if (n == 1) {
    append_disc(line[0].p, line[0].r, out);
    return;
  }
  const std::size_t m = n - 1;

  // Segment directions and normals (normal = direction turned by +90 degrees)
  std::vector<Vec2> dir(m), normal(m);
  std::vector<double> len(m);
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2 d = line[i + 1].p - line[i].p;
    len[i] = d.norm();
    dir[i] = d / len[i];
    normal[i] = {-dir[i].y(), dir[i].x()};
  }

  // Breaks: the ends, turns sharper than a chamfer allows, and both ends of every capsule segment
  std::vector<char> brk(n, 0), capsule(m, 0);
  brk[0] = brk[n - 1] = 1;
  for (std::size_t v = 1; v + 1 < n; ++v)
    if (angle_between(dir[v - 1], dir[v]) > max_turn(line[v].r, tolerance_pt)) brk[v] = 1;
  for (std::size_t i = 0; i < m; ++i)
    if (std::abs(line[i + 1].r - line[i].r) > 0.3 * len[i]) capsule[i] = brk[i] = brk[i + 1] = 1;

  auto vertex_normal = [&](std::size_t v, std::size_t seg) -> Vec2 {
    if (brk[v]) return normal[seg];
    const Vec2 b = normal[v - 1] + normal[v];
    const double nb = b.norm();
    return nb < 1e-9 ? normal[seg] : Vec2(b / nb);
  };

  // Capsules where the ribbon quad would fold or lose convexity (cusps, turns tighter than the width);
  // each new break changes its neighbours' normals, so repeat until nothing changes.
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < m; ++i) {
      if (capsule[i]) continue;
      const Vec2 ns = vertex_normal(i, i), ne = vertex_normal(i + 1, i);
      const Vec2 q[4] = {line[i].p - line[i].r * ns, line[i + 1].p - line[i + 1].r * ne,
                         line[i + 1].p + line[i + 1].r * ne, line[i].p + line[i].r * ns};
      bool convex = true;
      for (int k = 0; k < 4 && convex; ++k)
        convex = cross(q[(k + 1) % 4] - q[k], q[(k + 2) % 4] - q[(k + 1) % 4]) > 0;
      if (!convex) {
        capsule[i] = brk[i] = brk[i + 1] = 1;
        changed = true;
      }
    }
  }

  // Emit runs of ribbon segments between breaks, and the capsules
  std::size_t i = 0;
  while (i < m) {
    if (capsule[i]) {
      append_capsule(line[i].p, line[i].r, line[i + 1].p, line[i + 1].r, out);
      ++i;
      continue;
    }
    const std::size_t a = i;
    std::size_t b = i + 1;
    while (b < n - 1 && !brk[b]) ++b;  // vertices a..b, segments a..b-1 (none of them capsules)
    out.move_to(line[a].p - line[a].r * normal[a]);
    for (std::size_t v = a + 1; v <= b; ++v) out.line_to(line[v].p - line[v].r * vertex_normal(v, v - 1));
    const double end_heading = heading(dir[b - 1]);
    out.arc(line[b].p, line[b].r, end_heading - kPi / 2, end_heading + kPi / 2);
    for (std::size_t v = b; v-- > a + 1;) out.line_to(line[v].p + line[v].r * vertex_normal(v, v - 1));
    out.line_to(line[a].p + line[a].r * normal[a]);
    const double start_heading = heading(dir[a]);
    out.arc(line[a].p, line[a].r, start_heading + kPi / 2, start_heading + 3 * kPi / 2);
    out.close();
    i = b;
  }
}

}  // namespace siv::render
