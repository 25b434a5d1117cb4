// Empty-space skipping for the slicer: the volume's min/max per 8^3 brick, and the box of the bricks that the
// classification makes visible, so slices cover only that box (on the sample CT the air around the head).
#pragma once

#include <array>
#include <vector>

#include "slicing.h"
#include "volume/volume.h"

namespace siv::viewer {

inline constexpr int kBrick = 8;  // voxels per brick side

struct BrickRanges {
  std::array<long, 3> bricks{0, 0, 0};  // brick counts along x, y, z
  std::vector<float> lo, hi;            // per brick, x fastest: the smallest / largest value in the brick and
                                        // its one-voxel rim (trilinear filtering reaches that far)
};
BrickRanges brick_ranges(const Volume& volume);

// The smallest box (voxel index coordinates, cell faces) holding every brick in which some value in
// [lo, hi] has opacity > 0 according to `alpha_table` (entries spread evenly over [table_lo, table_hi]).
// Empty if nothing is visible.
VoxelBox visible_box(const BrickRanges& ranges, const Size3& size, const std::vector<float>& alpha_table,
                     double table_lo, double table_hi);

}  // namespace siv::viewer
