// Stroke geometry shared by every output format, with no Cairo in it: shade pieces along a stroke, adaptive
// flattening of a varying-width Bézier chain, and its filled outline with round caps and joins.
//
// The outline of a varying-width stroke is the union of pieces, each positively oriented, filled with the
// nonzero rule: "runs" (a ribbon offset along the vertex normals plus a round cap at each end) wherever the
// ribbon's quads keep their orientation and the path turns gently, and "capsules" (the convex hull of the two
// end discs) for the segments where the ribbon would fold (a cusp, a turn sharper than the width allows).
// An orientation-preserving ribbon has winding number >= 1 exactly where it covers, so the union has no spikes,
// bow-ties or holes, and every joint is round (the caps of the runs meeting there).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "drawing/drawing.h"

namespace siv::render {

using Vec2 = Eigen::Vector2d;

// One cubic segment of a stroke in page points, with the half width (pt) and shade at its ends, varying
// linearly in t. A polyline segment is a cubic with its controls at 1/3 and 2/3 (is_line set).
struct CubicSegment {
  Vec2 p0, p1, p2, p3;
  double r0 = 0, r1 = 0;  // half widths, pt
  double s0 = 0, s1 = 0;  // shades 0..1
  bool is_line = false;
};

// The segments of `stroke` mapped to page points by `pt_from_image`, half widths floored at min_width_pt / 2.
// A one-node stroke gives one degenerate segment (a dot).
std::vector<CubicSegment> stroke_segments(const Stroke& stroke, const Affine2& pt_from_image, double min_width_pt);

// The part of the chain between chain parameters u0 < u1 (u = segment index + t).
std::vector<CubicSegment> sub_chain(std::span<const CubicSegment> chain, double u0, double u1);

// A stretch of constant quantised shade: chain parameters [u0, u1], shade level 0..levels-1.
struct ShadePiece {
  double u0 = 0, u1 = 0;
  int level = 0;
};

// Shade quantisation: level = round(shade * (levels - 1)); level_shade is its inverse.
int shade_level(double shade, int levels);
double level_shade(int level, int levels);

// Splits the chain where its quantised shade changes (exactly: shade is linear in t). One piece for a
// constant shade. The renderer draws piece j over [u0_j, u1_{j+1}] so that each boundary lies on top of a
// piece that continues past it: no background can show through the seam in any renderer.
std::vector<ShadePiece> shade_pieces(std::span<const CubicSegment> chain, int levels);

// A vertex of a flattened stroke: page pt, half width pt.
struct FlatVertex {
  Vec2 p;
  double r = 0;
};

// Flattens the chain so that the outline is within `tolerance_pt` of the exact offset curve: each piece's
// control-polygon flatness plus r (1 - cos(turn / 2)) stays below the tolerance.
std::vector<FlatVertex> flatten(std::span<const CubicSegment> chain, double tolerance_pt);

// A path made of lines, cubic Béziers and circular arcs (page pt). Arc: centre, radius, from angle a0 to
// a1 >= a0 (radians, increasing angle, the direction of cairo_arc), joined to the current point by a line.
// CurveTo: controls c1, c2 and end point p.
struct PathOp {
  enum class Kind { MoveTo, LineTo, CurveTo, Arc, Close };
  Kind kind = Kind::MoveTo;
  Vec2 p{0, 0};  // MoveTo/LineTo/CurveTo: the point; Arc: the centre
  double radius = 0, a0 = 0, a1 = 0;
  Vec2 c1{0, 0}, c2{0, 0};
};

struct OutlinePath {
  std::vector<PathOp> ops;
  void move_to(const Vec2& p) { ops.push_back({PathOp::Kind::MoveTo, p, 0, 0, 0}); }
  void line_to(const Vec2& p) { ops.push_back({PathOp::Kind::LineTo, p, 0, 0, 0}); }
  void curve_to(const Vec2& c1, const Vec2& c2, const Vec2& p) {
    ops.push_back({PathOp::Kind::CurveTo, p, 0, 0, 0, c1, c2});
  }
  void arc(const Vec2& c, double r, double a0, double a1) { ops.push_back({PathOp::Kind::Arc, c, r, a0, a1}); }
  void close() { ops.push_back({PathOp::Kind::Close, {0, 0}, 0, 0, 0}); }
};

// Appends the outline of the flattened stroke (closed subpaths, all of one orientation, for the nonzero rule).
void append_outline(std::span<const FlatVertex> line, double tolerance_pt, OutlinePath& out);

// The outline of a varying-width chain as cubic Béziers (the exact brush envelope, the union of the discs
// of radius r(t) along the curve, within `tolerance_pt`) with exact round caps and joins. Each side of each
// segment is the envelope p + r (-k T +- sqrt(1 - k^2) N), k = dr/ds, fitted by Hermite cubics, split until
// within the tolerance; at a joint the outer side turns on the joint's circle and the inner sides are trimmed
// where they cross, so consecutive segments form one closed "run" with caps only at its ends. Segments whose
// envelope folds (a cusp, a turn tighter than the width, width changing nearly as fast as length) fall back
// to the flattened polygon outline (append_outline) of that segment alone; its round caps keep the union
// closed. All subpaths have the orientation of append_outline's, for the nonzero rule.
void append_stroke_outline(std::span<const CubicSegment> chain, double tolerance_pt, OutlinePath& out);

// Appends a full disc.
void append_disc(const Vec2& centre, double r, OutlinePath& out);

}  // namespace siv::render
