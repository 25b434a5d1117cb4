// Stroke geometry: shade pieces, adaptive flattening and the round-capped outline of varying-width strokes.
// The outline construction (runs + capsules, nonzero union) is explained in stroke_geometry.h.
#include "render/stroke_geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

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

// ---- The Bézier outline of a varying-width chain (append_stroke_outline) ----

constexpr double kMaxSlope = 0.9;          // |dr/ds| above this: the next disc nearly contains this one
constexpr double kMaxJointTurn = 0.85 * kPi;  // sharper joints end the run with caps
constexpr int kMaxFitDepth = 6;            // at most 64 cubics per side of a segment, then the polygon

Vec2 point_at(const CubicSegment& c, double t) {
  const double u = 1 - t;
  return u * u * u * c.p0 + 3 * u * u * t * c.p1 + 3 * u * t * t * c.p2 + t * t * t * c.p3;
}

Vec2 derivative_at(const CubicSegment& c, double t) {
  const double u = 1 - t;
  return 3 * (u * u * (c.p1 - c.p0) + 2 * u * t * (c.p2 - c.p1) + t * t * (c.p3 - c.p2));
}

// A cubic piece of a side of the outline (a straight line when `line`).
struct Bez {
  Vec2 a{0, 0}, b{0, 0}, c{0, 0}, d{0, 0};
  bool line = false;
  Vec2 at(double t) const {
    const double u = 1 - t;
    return u * u * u * a + 3 * u * u * t * b + 3 * u * t * t * c + t * t * t * d;
  }
  Vec2 d1(double t) const {
    const double u = 1 - t;
    return 3 * (u * u * (b - a) + 2 * u * t * (c - b) + t * t * (d - c));
  }
  Vec2 d2(double t) const { return 6 * ((1 - t) * (c - 2 * b + a) + t * (d - 2 * c + b)); }
  Bez part(double t0, double t1) const {  // the piece [t0, t1] (de Casteljau twice)
    auto split_right = [](const Bez& z, double t) {
      const Vec2 ab = lerp(z.a, z.b, t), bc = lerp(z.b, z.c, t), cd = lerp(z.c, z.d, t);
      const Vec2 abc = lerp(ab, bc, t), bcd = lerp(bc, cd, t);
      return Bez{lerp(abc, bcd, t), bcd, cd, z.d, z.line};
    };
    auto split_left = [](const Bez& z, double t) {
      const Vec2 ab = lerp(z.a, z.b, t), bc = lerp(z.b, z.c, t), cd = lerp(z.c, z.d, t);
      const Vec2 abc = lerp(ab, bc, t), bcd = lerp(bc, cd, t);
      return Bez{z.a, ab, abc, lerp(abc, bcd, t), z.line};
    };
    Bez out = t0 > 0 ? split_right(*this, t0) : *this;
    if (t1 < 1) out = split_left(out, t0 < 1 ? (t1 - t0) / (1 - t0) : 1);
    return out;
  }
};

// The point of the brush envelope on `side` (-1: p - r N, the side drawn forward; +1: p + r N) at t, where
// N is the tangent turned by +90 degrees: p + r (-k T + side sqrt(1 - k^2) N), k = dr/ds. False where the
// curve stops (no tangent) or the width changes nearly as fast as the length (no envelope).
bool envelope_point(const CubicSegment& c, double t, int side, Vec2& out) {
  const Vec2 d = derivative_at(c, t);
  const double speed = d.norm();
  if (!(speed > 1e-9)) return false;
  const Vec2 T = d / speed, N(-T.y(), T.x());
  const double k = (c.r1 - c.r0) / speed;
  if (!(std::abs(k) <= kMaxSlope)) return false;
  const double r = c.r0 + t * (c.r1 - c.r0);
  out = point_at(c, t) + r * (-k * T + side * std::sqrt(1 - k * k) * N);
  return true;
}

bool envelope_derivative(const CubicSegment& c, double t, int side, Vec2& out) {
  constexpr double h = 1e-6;
  Vec2 a, b;
  if (!envelope_point(c, t - h, side, a) || !envelope_point(c, t + h, side, b)) return false;
  out = (b - a) / (2 * h);
  return true;
}

// The distance from q to the cubic, by Newton's method from parameter tau.
double distance_near(const Bez& z, const Vec2& q, double tau) {
  for (int it = 0; it < 5; ++it) {
    const Vec2 e = z.at(tau) - q, d1 = z.d1(tau), d2 = z.d2(tau);
    const double f = e.dot(d1), df = d1.squaredNorm() + e.dot(d2);
    if (!(df > 1e-18)) break;
    tau = std::clamp(tau - f / df, 0.0, 1.0);
  }
  return (z.at(tau) - q).norm();
}

// Hermite cubics through the envelope of side `side` over [ta, tb], split until each is within tol of the
// envelope and the envelope moves forward with the curve (no fold). False if it folds or will not fit.
bool fit_side(const CubicSegment& c, int side, double ta, double tb, double tol, int depth, std::vector<Bez>& out) {
  Vec2 p0, p3, d0, d3;
  if (!envelope_point(c, ta, side, p0) || !envelope_point(c, tb, side, p3) ||
      !envelope_derivative(c, ta, side, d0) || !envelope_derivative(c, tb, side, d3))
    return false;
  if (!(d0.dot(derivative_at(c, ta)) > 0) || !(d3.dot(derivative_at(c, tb)) > 0)) return false;
  const double h = tb - ta;
  const Bez z{p0, p0 + d0 * (h / 3), p3 - d3 * (h / 3), p3, c.is_line};
  if (c.is_line) {  // a straight segment with linear width: its envelope is straight
    out.push_back(z);
    return true;
  }
  constexpr int kSamples = 8;
  double worst = 0;
  for (int i = 1; i < kSamples; ++i) {
    const double t = ta + h * i / kSamples;
    Vec2 q, dq;
    if (!envelope_point(c, t, side, q) || !envelope_derivative(c, t, side, dq)) return false;
    if (!(dq.dot(derivative_at(c, t)) > 0)) return false;
    worst = std::max(worst, distance_near(z, q, static_cast<double>(i) / kSamples));
  }
  if (worst <= tol) {
    out.push_back(z);
    return true;
  }
  if (depth >= kMaxFitDepth) return false;
  const double tm = 0.5 * (ta + tb);
  return fit_side(c, side, ta, tm, tol, depth + 1, out) && fit_side(c, side, tm, tb, tol, depth + 1, out);
}

// An element of a side of a run, in the direction of travel along the stroke: a cubic, or an arc of the
// joint's circle from angle a0 to a1.
struct SideElement {
  bool arc = false;
  Bez z;
  Vec2 centre{0, 0};
  double radius = 0, a0 = 0, a1 = 0;
  Vec2 start() const { return arc ? Vec2(centre + radius * unit_at(a0)) : z.a; }
  Vec2 end() const { return arc ? Vec2(centre + radius * unit_at(a1)) : z.d; }
};

double wrap_angle(double a) {  // into (-pi, pi]
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

// Where two cubics cross near z1's end and z2's start: Newton's method on z1(u) = z2(v) from (1, 0).
bool crossing(const Bez& z1, const Bez& z2, double& u, double& v) {
  u = 1, v = 0;
  for (int it = 0; it < 30; ++it) {
    const Vec2 f = z1.at(u) - z2.at(v);
    if (f.norm() < 1e-10) {
      if (!(u > 1e-9 && u <= 1 + 1e-9 && v >= -1e-9 && v < 1 - 1e-9)) return false;
      u = std::min(u, 1.0);
      v = std::max(v, 0.0);
      return true;
    }
    const Vec2 a = z1.d1(u), b = -z2.d1(v);
    const double det = a.x() * b.y() - a.y() * b.x();
    if (!(std::abs(det) > 1e-18)) return false;
    // Solve [a b] (du, dv) = -f
    const double du = (-f.x() * b.y() + f.y() * b.x()) / det;
    const double dv = (-a.x() * f.y() + a.y() * f.x()) / det;
    u = std::clamp(u + du, -0.5, 1.5);
    v = std::clamp(v + dv, -0.5, 1.5);
  }
  return false;
}

struct Run {
  std::vector<SideElement> right, left;  // both in the direction of travel
  Vec2 start_centre{0, 0}, end_centre{0, 0};
  double start_r = 0, end_r = 0;
};

// Joins the sides of the next segment onto one side of the run at a joint (centre, r). `sign` tells which
// turn of the offset direction leaves a gap on this side (+1: a positive turn). Ends closer than `snap` are
// joined by moving the next piece's start (and its first control with it), which moves the outline by at
// most `snap`: most joints of a fitted curve differ only by the jump of dr/ds there. False when the inner
// sides do not cross where expected (the run must end here).
bool join_side(std::vector<SideElement>& side, std::vector<Bez> next, const Vec2& centre, double r, int sign,
               double snap) {
  const Vec2 a = side.back().end(), b = next.front().a;
  if ((a - b).norm() <= snap) {  // continuous, or within `snap` of it: move the next piece's start onto a
    next.front().b += a - next.front().a;
    next.front().a = a;
  } else {
    const double ea = heading(a - centre), eb = heading(b - centre);
    const double delta = wrap_angle(eb - ea);
    if (sign * delta > 0) {  // the outer side: turn on the joint's circle
      SideElement arc;
      arc.arc = true;
      arc.centre = centre;
      arc.radius = r;
      arc.a0 = ea;
      arc.a1 = ea + delta;
      side.push_back(arc);
    } else {  // the inner side: trim both where they cross
      if (side.back().arc) return false;
      double u = 1, v = 0;
      if (!crossing(side.back().z, next.front(), u, v)) return false;
      side.back().z = side.back().z.part(0, u);
      next.front() = next.front().part(v, 1);
      next.front().a = side.back().z.d;  // exactly continuous
    }
  }
  for (const Bez& z : next) side.push_back({false, z, {0, 0}, 0, 0, 0});
  return true;
}

void emit_run(const Run& run, OutlinePath& out) {
  out.move_to(run.right.front().start());
  for (const SideElement& e : run.right) {
    if (e.arc)
      out.arc(e.centre, e.radius, e.a0, e.a1);
    else if (e.z.line)
      out.line_to(e.z.d);
    else
      out.curve_to(e.z.b, e.z.c, e.z.d);
  }
  auto cap = [&](const Vec2& centre, double r, const Vec2& from, const Vec2& to) {
    const double a0 = heading(from - centre);
    double a1 = heading(to - centre);
    while (a1 <= a0) a1 += 2 * kPi;
    out.arc(centre, r, a0, a1);
  };
  cap(run.end_centre, run.end_r, run.right.back().end(), run.left.back().end());
  for (std::size_t i = run.left.size(); i-- > 0;) {
    const SideElement& e = run.left[i];
    if (e.arc)
      out.arc(e.centre, e.radius, e.a1, e.a0);
    else if (e.z.line)
      out.line_to(e.z.a);
    else
      out.curve_to(e.z.c, e.z.b, e.z.a);
  }
  cap(run.start_centre, run.start_r, run.left.front().start(), run.right.front().start());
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
  // Eight cubic arcs of 45 degrees (within 4e-6 r of the circle), not Cairo's arc: Cairo writes a small
  // circle as two cubics, which poppler flattens into a "+" with a quarter of a stipple's ink missing at
  // 300 dpi; with eight, poppler, mutool, rsvg and Cairo agree on a stipple's ink within 0.2 %.
  constexpr int n = 8;
  constexpr double step = 2 * kPi / n;
  const double k = 4.0 / 3.0 * std::tan(step / 4);
  out.move_to(centre + Vec2(r, 0));
  for (int i = 0; i < n; ++i) {
    const Vec2 u0 = unit_at(step * i), u1 = unit_at(step * (i + 1));
    const Vec2 t0(-u0.y(), u0.x()), t1(-u1.y(), u1.x());
    out.curve_to(centre + r * (u0 + k * t0), centre + r * (u1 - k * t1), centre + r * u1);
  }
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

namespace siv::render {

void append_stroke_outline(std::span<const CubicSegment> chain, double tolerance_pt, OutlinePath& out) {
  const double tol = std::min(0.02, tolerance_pt);
  std::optional<Run> run;
  auto finish = [&] {
    if (run) emit_run(*run, out);
    run.reset();
  };
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const CubicSegment& c = chain[i];
    std::vector<Bez> right, left;
    const bool fits = fit_side(c, -1, 0, 1, tol, 0, right) && fit_side(c, +1, 0, 1, tol, 0, left);
    if (!fits) {  // the envelope folds here (a curl tighter than the width): this segment's polygon outline
      finish();
      append_outline(flatten(chain.subspan(i, 1), tolerance_pt), tolerance_pt, out);
      continue;
    }
    if (run) {
      const double turn = angle_between(derivative_at(chain[i - 1], 1), derivative_at(c, 0));
      std::vector<SideElement> r_side = run->right, l_side = run->left;
      if (turn <= kMaxJointTurn && join_side(r_side, right, c.p0, c.r0, +1, 0.25 * tol) &&
          join_side(l_side, left, c.p0, c.r0, -1, 0.25 * tol)) {
        run->right = std::move(r_side);
        run->left = std::move(l_side);
        run->end_centre = c.p3;
        run->end_r = c.r1;
        continue;
      }
      finish();
    }
    run.emplace();
    for (const Bez& z : right) run->right.push_back({false, z, {0, 0}, 0, 0, 0});
    for (const Bez& z : left) run->left.push_back({false, z, {0, 0}, 0, 0, 0});
    run->start_centre = c.p0;
    run->start_r = c.r0;
    run->end_centre = c.p3;
    run->end_r = c.r1;
  }
  finish();
}

}  // namespace siv::render
