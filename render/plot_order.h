// Pen-plotter path planning, with no Cairo in it: joining paths whose ends touch, and ordering paths (each
// drawn either way round) to shorten the pen-up travel between them: greedy nearest neighbour from the pen's
// home, then 2-opt moves (reverse a run of paths, each path flipped) over a k-nearest-neighbour candidate
// list, accepted only when they shorten the travel, so the travel never grows.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace siv::render {

// One cubic Bézier segment of a pen path, page pt. A straight segment has its controls on the chord.
struct PenSegment {
  Eigen::Vector2d p0, p1, p2, p3;
};

// An open centre line drawn with one pen-down, page pt; a tap (a dot) is one degenerate segment, p0 = p3.
struct PenPath {
  std::vector<PenSegment> segments;  // non-empty; segment i + 1 starts where segment i ends
  double width_pt = 0;               // the line width (mean along the path), pt
  std::size_t source = 0;            // the caller's index of the (first) path it came from

  const Eigen::Vector2d& start() const { return segments.front().p0; }
  const Eigen::Vector2d& end() const { return segments.back().p3; }
  // The same line drawn the other way round.
  void reverse();
};

// The length of the path, pt (each cubic flattened into 16 chords, exact for straight segments).
double path_length(const PenPath& path);

// Pen-up travel of drawing `paths` in this order, each from its start to its end, starting at `home` (pt):
// |home - start(0)| + sum |end(i) - start(i + 1)|. No return to home.
double pen_up_length(std::span<const PenPath> paths, const Eigen::Vector2d& home);

// Sum of path_length, pt.
double pen_down_length(std::span<const PenPath> paths);

// Joins paths whose ends lie within `tolerance_pt` of each other into one path (end to start, reversing one
// of them when their starts or their ends touch), greedily in input order: each path is joined to the
// first path already kept that it touches at either end, and joined paths can grow further. Widths are
// length-weighted means; `source` is the first path's. A path never joins itself (a closed loop stays one
// path). Taps (one degenerate segment) never join.
std::vector<PenPath> merge_touching(std::vector<PenPath> paths, double tolerance_pt);

struct PlotOrderParams {
  int neighbours = 10;  // 2-opt candidates per path end (its nearest other path ends); >= 1
  int max_passes = 50;  // 2-opt passes over all paths, stopping early at the first pass with no gain
};

// The paths reordered (and some reversed) so that pen_up_length(result, home) is short: greedy nearest
// neighbour (the closest free path end next, reversing the path when that end is its end), then 2-opt.
// The result holds the same paths, each either as given or reversed.
std::vector<PenPath> order_paths(std::vector<PenPath> paths, const Eigen::Vector2d& home,
                                 const PlotOrderParams& params = {});

// 2-opt alone on a given order: never lengthens pen_up_length(paths, home). Exposed for the tests.
void two_opt(std::vector<PenPath>& paths, const Eigen::Vector2d& home, const PlotOrderParams& params = {});

}  // namespace siv::render
