// The draughtsman's clean-up on hand-made pieces: near-miss ends are joined, an end short of a line is snapped
// onto it, specks and tiny loops go, a ghost beside the silhouette goes, pieces that continue a line stay.
#include "lines/line_cleanup.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace siv;

namespace {

LinePiece segment(Eigen::Vector2d a, Eigen::Vector2d b, LineRole role, double step = 0.5) {
  LinePiece p;
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  for (int k = 0; k <= n; ++k) p.points.push_back(a + (b - a) * (double(k) / n));
  p.role.assign(p.points.size(), role);
  return p;
}

LinePiece circle(Eigen::Vector2d c, double r, LineRole role) {
  LinePiece p;
  for (int k = 0; k < 200; ++k) p.points.push_back(c + r * Eigen::Vector2d(std::cos(2 * M_PI * k / 200), std::sin(2 * M_PI * k / 200)));
  p.role.assign(p.points.size(), role);
  p.closed = true;
  return p;
}

LineCleanupParams params() {
  LineCleanupParams c;
  c.ghost_px = 5;
  c.join_gap_px = 4;
  c.min_piece_px = 20;
  c.min_loop_px = 30;
  c.half_width_px[0] = 1.5, c.half_width_px[1] = 1, c.half_width_px[2] = 0.5;
  return c;
}

}  // namespace

TEST_CASE("Ends that nearly meet are joined into one piece, a loop that nearly closes is closed", "[line_cleanup]") {
  // Two creases on one line with a 3 px gap between their stroke ends (centres 4 px apart, half widths 0.5).
  const std::vector<LinePiece> out = clean_lines({segment({0, 0}, {50, 0}, LineRole::Crease), segment({54, 0}, {100, 0}, LineRole::Crease)}, params());
  REQUIRE(out.size() == 1);
  CHECK(piece_length(out[0]) == Approx(100));
  // A gap wider than the join distance stays (centres 8 px apart: a 7 px gap between the strokes).
  CHECK(clean_lines({segment({0, 0}, {50, 0}, LineRole::Crease), segment({58, 0}, {100, 0}, LineRole::Crease)}, params()).size() == 2);
  // A C whose ends are 3 px apart becomes a closed loop.
  LinePiece c = circle({0, 0}, 40, LineRole::Contour);
  c.points.resize(198), c.role.resize(198), c.closed = false;
  const std::vector<LinePiece> closed = clean_lines({c}, params());
  REQUIRE(closed.size() == 1);
  CHECK(closed[0].closed);
}

TEST_CASE("An end short of a line is snapped onto it, a loose speck and a tiny loop go", "[line_cleanup]") {
  const LinePiece wall = segment({0, 0}, {0, 100}, LineRole::Contour);
  const LinePiece stub = segment({3.5, 50}, {60, 50}, LineRole::Crease);  // ends 2 px (edge to edge) from the wall
  const LinePiece speck = segment({30, 80}, {35, 80}, LineRole::Crease);  // 5 px long, far from everything
  const LinePiece short_t = segment({80, 3}, {80, 12}, LineRole::Crease);  // 9 px, but meets a line: stays
  const LinePiece top = segment({60, 0}, {100, 0}, LineRole::Contour);
  const LinePiece tiny = circle({50, 20}, 5, LineRole::Crease);            // 14 px across: dropped
  const LinePiece big = circle({150, 150}, 30, LineRole::Crease);          // kept
  const std::vector<LinePiece> out = clean_lines({wall, stub, speck, short_t, top, tiny, big}, params());
  REQUIRE(out.size() == 5);
  bool stub_snapped = false, short_kept = false, has_speck = false, has_tiny = false;
  for (const LinePiece& p : out) {
    for (const Eigen::Vector2d& q : p.points) {
      if (q.x() == 0 && q.y() == 50 && p.role.front() == LineRole::Crease) stub_snapped = true;
      if ((q - Eigen::Vector2d(32, 80)).norm() < 3) has_speck = true;
      if ((q - Eigen::Vector2d(50, 20)).norm() < 6) has_tiny = true;
    }
    if (p.points.front().x() == 80 && p.points.front().y() == 0) short_kept = true;
  }
  CHECK(stub_snapped);
  CHECK(short_kept);
  CHECK(!has_speck);
  CHECK(!has_tiny);
}

TEST_CASE("A ghost beside the silhouette goes, a crease crossing it is trimmed and snapped back", "[line_cleanup]") {
  const LinePiece sil = circle({0, 0}, 100, LineRole::Silhouette);
  LinePiece ghost = circle({0, 0}, 97, LineRole::Crease);  // 3 px inside: a ghost
  ghost.points.resize(60), ghost.role.resize(60), ghost.closed = false;
  const LinePiece radial = segment({0, 0}, {100, 0}, LineRole::Crease);  // meets the silhouette at (100, 0)
  const std::vector<LinePiece> out = clean_lines({sil, ghost, radial}, params());
  REQUIRE(out.size() == 2);
  CHECK(out[0].closed);
  // The radial crease ends on the silhouette again, after the ghost trim cut it 5 px short.
  CHECK((out[1].points.back() - Eigen::Vector2d(100, 0)).norm() < 0.2);
  // The same input gives the same output; bad parameters are refused.
  CHECK(clean_lines({sil, ghost, radial}, params()) == out);
  LineCleanupParams bad = params();
  bad.join_gap_px = -1;
  CHECK_THROWS_AS(clean_lines({sil}, bad), std::invalid_argument);
  LinePiece broken = radial;
  broken.role.pop_back();
  CHECK_THROWS_AS(clean_lines({broken}, params()), std::invalid_argument);
}
