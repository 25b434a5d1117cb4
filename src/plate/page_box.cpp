// Orientation tests for segments (exact for the doubles given, up to the sign of a rounded cross product) and
// the slab test for a segment against a box.
#include "plate/page_box.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace siv {
namespace {

using Vec2 = Eigen::Vector2d;

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

int sign(double v) {
  return (v > 0) - (v < 0);
}

// q on segment p-r, given the three are collinear.
bool on_segment(const Vec2& p, const Vec2& q, const Vec2& r) {
  return q.x() <= std::max(p.x(), r.x()) && q.x() >= std::min(p.x(), r.x()) &&
         q.y() <= std::max(p.y(), r.y()) && q.y() >= std::min(p.y(), r.y());
}

}  // namespace

std::string to_string(const Box& b) {
  char text[128];
  std::snprintf(text, sizeof text, "[%.3f, %.3f] x [%.3f, %.3f] mm", b.x0, b.x1, b.y0, b.y1);
  return text;
}

bool boxes_overlap(const Box& a, const Box& b, double clearance_mm) {
  const double c = 0.5 * clearance_mm;
  return a.x0 - c < b.x1 + c && b.x0 - c < a.x1 + c && a.y0 - c < b.y1 + c && b.y0 - c < a.y1 + c;
}

bool segments_cross(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1) {
  const int d1 = sign(cross(b0, b1, a0)), d2 = sign(cross(b0, b1, a1));
  const int d3 = sign(cross(a0, a1, b0)), d4 = sign(cross(a0, a1, b1));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  if (d1 == 0 && on_segment(b0, a0, b1)) return true;
  if (d2 == 0 && on_segment(b0, a1, b1)) return true;
  if (d3 == 0 && on_segment(a0, b0, a1)) return true;
  if (d4 == 0 && on_segment(a0, b1, a1)) return true;
  return false;
}

bool segment_meets_box(const Vec2& p0, const Vec2& p1, const Box& box) {
  // Liang-Barsky: clip the parameter range [0, 1] by the four slabs.
  double t0 = 0, t1 = 1;
  const Vec2 d = p1 - p0;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {p0.x() - box.x0, box.x1 - p0.x(), p0.y() - box.y0, box.y1 - p0.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace siv
