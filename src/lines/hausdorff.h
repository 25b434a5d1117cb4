// Hausdorff distance between point sets and the removal of duplicate edges (thesis 6.5.2): the same
// perceptual edge found in the depth and the normal buffer differs by a pixel or two and would be drawn
// twice. The thesis compared whole chains by brute force, O(pq) per pair; here a uniform grid answers
// nearest-point queries, and only the part of the weaker chain that lies near the stronger one is dropped.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "lines/edge_chain.h"

namespace siv {

// The symmetric Hausdorff distance max(h(a, b), h(b, a)), h(a, b) = max over a of the distance to the
// nearest point of b (points, not segments). Infinity if exactly one set is empty, 0 if both are.
// Equal to hausdorff_distance_brute to the last bit. Throws std::invalid_argument if a point is not finite.
double hausdorff_distance(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b);

// The same by brute force (the reference for tests and benchmarks).
double hausdorff_distance_brute(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b);

// A grid over the points of many chains that answers "distance to the nearest point" quickly.
class PointGrid {
 public:
  // Throws std::invalid_argument if cell_px is not positive and finite or a point is not finite. Cells are
  // widened (doubled) where the points spread so far that more than max(4n, 65536) cells would be needed.
  PointGrid(const std::vector<EdgeChain>& chains, double cell_px);
  // Distance from p to the nearest point of any chain, or +infinity beyond `max_px` (the search radius).
  // Exactly the brute-force minimum when that is <= max_px. Throws std::invalid_argument if p is not finite.
  double nearest_distance(const Eigen::Vector2d& p, double max_px) const;

 private:
  double cell_;
  Eigen::Vector2d origin_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<Eigen::Vector2d>> cells_;
};

// The weaker chains with every run of points lying within `threshold_px` of a dominant chain removed;
// what remains is split into pieces (pieces shorter than `min_length_px` are dropped). A weaker chain
// entirely within the threshold of the dominant ones (H < threshold) disappears. Dominant chains pass
// unchanged; the result holds only the weaker chains' pieces.
// A point is removed when it lies strictly closer than threshold_px to a dominant polyline (its segments, the
// closing one of a closed chain included, so sparse dominant points leave no gaps). A weaker chain with no point
// removed passes whole (closed stays closed, whatever its length); the pieces of a cut chain are open, carry
// their strength values, and a closed chain's pieces start after its first removed point, so a closed chain cut
// once becomes one open chain. Output order: weaker chains in order, pieces in order along each.
// Throws std::invalid_argument if threshold_px is negative or not finite, min_length_px is NaN, a point is not
// finite, or a weaker chain's strength is not the size of its points.
std::vector<EdgeChain> remove_near_duplicates(const std::vector<EdgeChain>& dominant, const std::vector<EdgeChain>& weaker,
                                              double threshold_px, double min_length_px = 3);

}  // namespace siv
