// Edge chains: ordered sub-pixel points along one edge of an image, the common currency of the outline
// technique (thesis 6.5): Canny makes them, de-duplication trims them, the Bézier fitter turns them into curves.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace siv {

struct EdgeChain {
  std::vector<Eigen::Vector2d> points;  // image px (pixel centres at +0.5), in order along the edge
  std::vector<double> strength;         // gradient magnitude at each point (the detector's units); same size
  bool closed = false;                  // the last point joins the first
  friend bool operator==(const EdgeChain&, const EdgeChain&) = default;
};

// Polyline length in px (closing segment included when closed).
double chain_length(const EdgeChain& chain);

std::string to_string(const EdgeChain& chain);  // "chain of 42 points, 37.5 px, open"

}  // namespace siv
