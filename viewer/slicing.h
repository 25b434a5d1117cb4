// Proxy geometry for texture-based volume rendering (thesis 5.2.2): view-aligned slices through the volume's
// box, each the polygon where a plane perpendicular to the view cuts the box, clipped by the clipping plane
// and returned back to front as triangles in voxel index coordinates (the 3D texture's coordinates follow
// linearly). The thesis drew three axis-aligned stacks; view-aligned slices sample every view at the same
// distance, never go edge-on and cost one polygon per slice, computed on the CPU each frame (a few
// thousand vertices).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "camera/camera.h"
#include "segment/region_grow.h"

namespace siv::viewer {

// A box in voxel index coordinates (continuous: voxel centres at integers, the full grid is
// [-0.5, n - 0.5] per axis).
struct VoxelBox {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  bool empty() const { return (hi.array() <= lo.array()).any(); }
};

struct SliceGeometry {
  std::vector<Eigen::Vector3f> triangles;  // voxel index coordinates, 3 per triangle, farthest slice first
  int slice_count = 0;                     // slices that cut the (clipped) box
};

// Slices `spacing_mm` apart in world, perpendicular to the camera's view direction, at depths that are whole
// multiples of spacing_mm from the look-at centre (so slices do not swim as the box is cut differently).
// `clip` keeps the side normal . x <= d (voxel index space, as region_grow's ClipPlane).
SliceGeometry view_aligned_slices(const Eigen::Affine3d& world_from_voxel, const VoxelBox& box, const Camera& camera,
                                  double spacing_mm, const std::optional<ClipPlane>& clip);

// The same slices cut only from `cells` (disjoint boxes of one grid, visible_cells' output): each slice is
// the pieces where its plane crosses the cells, all of one slice before any of the next (farthest first).
// Pieces of one slice never overlap, so their order within the slice does not matter, and neighbouring
// pieces share their edge exactly (same corners, same arithmetic), so no pixel is blended twice or missed.
SliceGeometry view_aligned_slices(const Eigen::Affine3d& world_from_voxel, const std::vector<VoxelBox>& cells, const Camera& camera,
                                  double spacing_mm, const std::optional<ClipPlane>& clip);

// The polygon (ordered, convex) where the plane normal . x = d cuts the box; empty if it misses.
std::vector<Eigen::Vector3d> plane_box_polygon(const VoxelBox& box, const Eigen::Vector3d& normal, double d);

// Keeps the part of a convex polygon with normal . x <= d (Sutherland-Hodgman against one plane).
std::vector<Eigen::Vector3d> clip_polygon(const std::vector<Eigen::Vector3d>& polygon, const ClipPlane& keep);

}  // namespace siv::viewer
