// Picking the seed voxel (thesis 5.3.1): the ray through a pixel, cut to the volume's box and to the kept side
// of the clipping plane; the seed is the voxel at its entry point (the thesis), or the first voxel along it
// whose classified opacity reaches a threshold (so a click lands on what is seen, not on the box's face).
#pragma once

#include <functional>
#include <optional>

#include "camera/camera.h"
#include "segment/region.h"
#include "segment/region_grow.h"
#include "volume/volume.h"

namespace siv::viewer {

enum class PickMode { EntryPoint, OpacityThreshold };

struct PickParams {
  PickMode mode = PickMode::OpacityThreshold;
  double threshold = 0.1;              // opacity in [0, 1] (per reference sample distance) that stops the ray
  std::optional<ClipPlane> clip;       // voxel index space; keeps normal . x <= d
  std::function<double(double)> opacity;  // value (volume units) -> opacity; required for OpacityThreshold
};

struct Pick {
  Index3 voxel;                  // the seed; on the kept side of the clip plane
  Eigen::Vector3d world_mm;      // where the ray reached it
  double value = 0;              // the voxel's value, volume units
};

// The pick under image point (x_px, y_px) (image px, y down; a pixel's centre at +0.5), or nullopt when the ray
// misses the clipped box or (threshold mode) meets nothing opaque enough.
std::optional<Pick> pick_voxel(const Volume& volume, const Camera& camera, double x_px, double y_px, const PickParams& params);

}  // namespace siv::viewer
