// What the slicer precomputes from the volume on the CPU, once per volume: the min/max per 8^3 brick for
// empty-space skipping (the box, or the cells, of the bricks that the classification makes visible, so slices
// cover only those: on the sample CT the air around the head and the brain inside the skull under the bone
// preset), and the texels of the volume texture with the intensity gradient beside each value for shading.
#pragma once

#include <array>
#include <cstdint>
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

// Every cell of `cell_bricks`^3 bricks (a grid from voxel index -0.5, the last cells cut at the volume's
// faces) that holds a brick visible by the rule of visible_box, or that overlaps `also_keep` (cell faces,
// e.g. the labelled voxels' bounds; ignored when empty). Cells of one grid tile space without T-junctions,
// so slice pieces cut from neighbouring cells meet edge to edge. x fastest, then y, then z.
// `value_margin` widens every brick's range both ways: the texture's quantisation step, since the shader
// classifies the 8-bit value, which may lie that far above the brick's true maximum.
std::vector<VoxelBox> visible_cells(const BrickRanges& ranges, const Size3& size, const std::vector<float>& alpha_table,
                                    double table_lo, double table_hi, int cell_bricks, const VoxelBox& also_keep = {},
                                    double value_margin = 0);

// The volume texture's texels, RGBA8, x fastest. a: the value normalised over `range` (0..255, NaN as 0).
// r, g, b: the intensity gradient (central differences, one-sided at the faces) taken in voxel index space
// and carried to world space by world_from_voxel (gradient_world = A^-T gradient_voxel), so anisotropic and
// oblique grids shade by the true surface normal; stored as 127.5 * (1 + g) with g = the unit gradient
// times its strength min(1, |gradient| / gradient_reference), where gradient_reference = (range.max -
// range.min) / (16 * the smallest voxel spacing) (per mm): a strong edge is a unit vector, the noise inside a
// tissue a short one the shader can tell apart by its length.
std::vector<std::uint8_t> shading_texels(const Volume& volume, const ValueRange& range);

}  // namespace siv::viewer
