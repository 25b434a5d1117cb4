// A draughtsman's clean-up of outline pieces before they are drawn (issue 17): ghost edges beside a dominant
// line are trimmed, small closed contours dropped, ends that nearly meet joined, ends that stop just short of
// another line snapped onto it (T- and Y-junctions), and short loose pieces dropped. Every distance is given
// in image px by the caller, who converts it from page mm, so a preview and a poster clean alike.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace siv {

// What a line shows, in falling dominance: the outline against the paper, an occluding contour (a depth edge,
// or the outline between two labels), a crease (a normal edge).
enum class LineRole : std::uint8_t { Silhouette = 0, Contour = 1, Crease = 2 };

struct LinePiece {
  std::vector<Eigen::Vector2d> points;  // image px, in order
  std::vector<LineRole> role;           // per point; same size as points
  bool closed = false;
  friend bool operator==(const LinePiece&, const LinePiece&) = default;
};

struct LineCleanupParams {  // all image px (the caller converts page mm with its page_mm_per_px)
  double ghost_px = 0;       // points of a line closer than this to a more dominant line are dropped; >= 0
  double join_gap_px = 0;    // ends whose strokes' edges are closer than this are joined or snapped; >= 0
  double min_piece_px = 0;   // open pieces shorter than this are dropped unless they continue another line
  double min_loop_px = 0;    // closed pieces less than this across (bounding-box diagonal) are dropped
  double half_width_px[3] = {0, 0, 0};  // half the stroke width of each role, for edge-to-edge gaps; >= 0
};

// Polyline length, closing segment included when closed.
double piece_length(const LinePiece& piece);

// The cleaned pieces. Steps, in order: (1) ghosts: the points of Contour pieces within ghost_px of a Silhouette
// piece, and of Crease pieces within ghost_px of a Silhouette or Contour piece, are removed (a piece keeps the
// dominant role of its first point); (2) closed pieces under min_loop_px across are dropped; (3) open ends whose
// stroke edges are within join_gap_px of each other are joined, nearest pair first (a piece whose two ends meet
// is closed if it is longer than 3 join gaps, and dropped by (2) if small); (4) open pieces shorter than min_piece_px that do not reach
// another line are dropped; (5) every remaining open end whose stroke edge lies within join_gap_px (or, for an
// end left by the ghost trim, within ghost_px + join_gap_px) of another line ahead of it is extended onto that
// line's nearest point; (6) open pieces not attached at an end are dropped when shorter than min_piece_px, or
// when they are small curls: under min_loop_px across and either more than twice as long as they are across (a
// hook folded back on itself) or touching themselves (two points nearer on the page
// than their strokes' half widths plus a quarter join_gap_px, but three times that apart along the piece; an
// end that snaps onto its own curl does not count as attached), a speck of closed paper or a folded wedge that
// reads as a scribble.
// Deterministic: the same pieces give the same result. Throws std::invalid_argument for negative or
// non-finite distances or a role vector of the wrong size.
std::vector<LinePiece> clean_lines(const std::vector<LinePiece>& pieces, const LineCleanupParams& params);

std::string to_string(const LinePiece& piece);  // "piece of 42 points, 37.5 px, open"

}  // namespace siv
