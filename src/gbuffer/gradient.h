// Gradient estimation on a voxel grid (thesis 6.3.1): 4D linear regression over the 26-neighbourhood
// (Neumann, Csébfalvi, König, Gröller 2000, "Gradient estimation in volume data using 4D linear regression";
// thesis equations 6.2-6.3) and central differences as the baseline. Computed where needed: at a continuous
// position by trilinear interpolation of the gradients at the eight surrounding voxels, never for the whole grid.
#pragma once

#include <Eigen/Core>
#include <string_view>
#include <optional>

#include "core/array3.h"

namespace siv {

enum class GradientMethod { Regression, CentralDifference };
std::string_view gradient_method_name(GradientMethod m);                 // "regression", "central_difference"
std::optional<GradientMethod> gradient_method_from_name(std::string_view name);

// The gradient of `field` at voxel (x, y, z), in field units per mm along the grid's axes i, j, k (multiply
// by the volume's direction matrix for world LPS). `spacing_mm` is the distance between voxel centres along
// i, j, k: offsets and regression weights are measured in mm, so anisotropic grids are handled. Neighbours
// outside the grid repeat the border voxel (clamp). The voxel must lie inside the grid.
Eigen::Vector3d voxel_gradient(const Array3<float>& field, const Eigen::Vector3d& spacing_mm, std::int64_t x,
                               std::int64_t y, std::int64_t z, GradientMethod method);

// The gradient at continuous voxel position p (voxel centres at integer coordinates), trilinearly
// interpolated from voxel_gradient at the eight surrounding voxels (clamped to the grid).
Eigen::Vector3d gradient_at(const Array3<float>& field, const Eigen::Vector3d& spacing_mm, const Eigen::Vector3d& p_voxel,
                            GradientMethod method);

// Trilinear interpolation of `field` at continuous voxel position p (clamped to the grid).
float trilinear(const Array3<float>& field, const Eigen::Vector3d& p_voxel);

}  // namespace siv
