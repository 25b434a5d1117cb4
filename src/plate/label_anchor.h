// Where a label's leader starts (issue 23): a point deep inside the segment's visible region, the maximum of
// the Euclidean distance transform of the segment's pixels in the G-buffers' segment image, so the dot sits
// well inside the region and never on its edge (the region's pole of inaccessibility, to the pixel).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "image/image.h"

namespace siv {

// Squared Euclidean distance, px^2, from each pixel's centre to the centre of the nearest pixel where
// `inside` is false; pixels outside the image count as false, so a region touching the border is 1 deep
// there. 0 for pixels that are not inside. Exact (Felzenszwalb and Huttenlocher 2012, "Distance transforms of
// sampled functions", the 1D lower envelope of parabolas, rows then columns).
Image<double> squared_distance_to_outside(const Image<std::uint8_t>& inside);

struct SegmentAnchor {
  std::uint16_t segment = 0;       // segment id
  Eigen::Vector2d image_px{0, 0};  // the deepest pixel's centre, image px
  double depth_px = 0;             // its distance to the nearest pixel outside the region, px
  std::int64_t pixels = 0;         // the region's size, px
};

// One anchor per segment id seen in `segment` (0 = no hit) with at least `min_pixels` pixels, in increasing
// id order. Ties between equally deep pixels go to the one nearest the region's centroid, then the first in
// row order, so the result is deterministic.
std::vector<SegmentAnchor> segment_anchors(const Image<std::uint16_t>& segment, std::int64_t min_pixels = 1);

std::string to_string(const SegmentAnchor& a);

}  // namespace siv
