// Fitting cubic Bézier chains to digitised curves (Schneider 1990, "An algorithm for automatically fitting
// digitized curves", Graphics Gems): least-squares cubics with G1 continuity at the joints, a split at the
// point of largest error, Newton re-parametrisation, one error tolerance; real corners split the curve
// instead of being rounded.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace siv {

struct BezierFitParams {
  double tolerance_px = 0.5;     // every input point lies within this distance of the fitted curve; > 0
  double corner_angle_deg = 50;  // turning angles sharper than this (over a few points) are corners; 0..180
  int max_iterations = 4;        // Newton re-parametrisation rounds before splitting; >= 0
};

// A chain of cubic Bézier segments: nodes[i] and nodes[i + 1] are joined by the segment whose inner
// controls are controls[2i] and controls[2i + 1] (the layout of a Drawing Stroke). For a closed input the
// last node equals the first. `source` gives, for each node, the index of the input point it sits on (so
// per-point attributes such as width and shade can be carried to the nodes).
struct BezierChain {
  std::vector<Eigen::Vector2d> nodes;
  std::vector<Eigen::Vector2d> controls;
  std::vector<std::size_t> source;
};

// Fits the points (image px, in order; consecutive duplicates are ignored). Two points give one straight
// segment; one point gives one node and no segment. Throws Error for non-finite points.
BezierChain fit_bezier_chain(const std::vector<Eigen::Vector2d>& points, bool closed, const BezierFitParams& params = {});

// The point of a fitted chain at segment i, parameter t in [0, 1].
Eigen::Vector2d bezier_point(const BezierChain& chain, std::size_t segment, double t);

// Distance from p to the chain (sampled finely and refined; for tests and checks).
double distance_to_chain(const BezierChain& chain, const Eigen::Vector2d& p);

}  // namespace siv
