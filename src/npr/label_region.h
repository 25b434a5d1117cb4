// A label's region outline (label_region_clip) indexed for fast point-in-region tests and exact clipping of
// segments against it: the techniques that place primitives inside a region (hatching, stippling, the
// copper-plate lines' ends) share it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "gbuffer/gbuffers.h"

namespace siv {

// A label's region polygon (label_region_clip) with its edges bucketed on a uniform grid, for point
// containment and exact segment clipping in time independent of the region's size. Shared by hatching and
// stippling.
class LabelRegion {
 public:
  // cell_px: the bucket size in image px (> 0); queries cost about (query length / cell_px + 1)^2 cells.
  LabelRegion(const GBuffers& g, std::uint8_t label, double cell_px);

  // True when p (image px) lies in a pixel of the label and inside the polygon: the segment from p to its
  // pixel's centre (always inside) crosses the polygon an even number of times.
  bool contains(const Eigen::Vector2d& p) const;

  // For an inside point p and the half-segment h: the parameters t_lo in [-1, 0] and t_hi in [0, 1] of the
  // nearest polygon crossings of p + t h on either side (or the segment's ends): p + t h for t in
  // [t_lo, t_hi] is the part of the segment inside the region that holds p.
  std::pair<double, double> clip(const Eigen::Vector2d& p, const Eigen::Vector2d& h) const;

  bool is_empty() const { return edges_.empty(); }

 private:
  // Calls f(t) for each crossing a + t (b - a), t in [0, 1], of segment ab with a polygon edge, once per
  // crossing (it is reported from the one cell holding the crossing point).
  template <class F>
  void for_crossings(const Eigen::Vector2d& a, const Eigen::Vector2d& b, F&& f) const;
  int cell_x(double x) const;
  int cell_y(double y) const;

  const GBuffers* g_;
  std::uint8_t label_;
  double cell_px_;
  Eigen::Vector2d origin_;  // image px of the grid's top-left corner
  int cells_x_ = 0, cells_y_ = 0;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> edges_;  // polygon edges, image px
  std::vector<std::uint32_t> cell_start_, cell_edges_;  // CSR: edges of cell c are cell_edges_[start[c]..start[c+1])
};

}  // namespace siv
