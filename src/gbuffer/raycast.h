// Ray casting the G-buffers from a volume and its segmentation (thesis 6.1.1), one ray per pixel, stopping
// at the first voxel of a segment whose interest label is drawn. Beyond the thesis: each hit is refined to
// the sub-voxel surface, the 0.5 crossing of the trilinearly interpolated, lightly smoothed mask of drawn
// segments, found by bisection along the ray; normals come from a smooth gradient. Nearest-neighbour
// lookup (the thesis) stays as an option for comparison. Empty space is skipped with a coarse grid of
// bricks that hold drawn voxels, so the cost follows the visible surface; rows are cast on every core.
#pragma once

#include <atomic>

#include <filesystem>
#include <functional>
#include <string>
#include <optional>
#include <string_view>
#include <vector>

#include "camera/camera.h"
#include "gbuffer/gbuffers.h"
#include "gbuffer/gradient.h"
#include "segment/segmentation.h"
#include "volume/volume.h"

namespace siv {

// Which surface the rays stop at.
enum class SurfaceMode {
  Isosurface,  // the drawn segments' boundary iso-surface in the volume's values (partial-volume accurate), see below
  Subvoxel,    // the 0.5 crossing of the trilinear, smoothed drawn-segment mask
  Nearest,     // the first drawn voxel (the thesis): stair-steps
};
std::string_view surface_mode_name(SurfaceMode m);  // "isosurface", "subvoxel", "nearest"
std::optional<SurfaceMode> surface_mode_from_name(std::string_view name);

// Where the normal buffer's normals come from.
enum class NormalSource {
  Mask,    // the gradient of the smoothed drawn-segment mask: follows the segment's surface exactly
  Volume,  // the gradient of the volume's values (the thesis), oriented to face out of the segment
};
std::string_view normal_source_name(NormalSource s);  // "mask", "volume"
std::optional<NormalSource> normal_source_from_name(std::string_view name);

// Progress: fraction done 0..1. Called from the calling thread only.
using ProgressFn = std::function<void(double fraction)>;

struct RaycastParams {
  std::vector<int> drawn_labels;               // interest labels whose segments stop rays; empty = all
  SurfaceMode surface = SurfaceMode::Isosurface;
  double mask_sigma_voxels = 0.6;              // Gaussian smoothing of the mask before interpolation, voxels; 0..3
  double normal_sigma_voxels = 1.2;            // smoothing of the mask whose gradient gives normals, voxels; 0..4
                                               // (wider than the surface's: terraces of coarse slices vanish)
  double step_voxels = 0.5;                    // march step, in voxels of the finest axis; [0.05, 1]
  bool shape_slices = false;                   // isosurface mode on grids whose slices are >= 1.25 times
                                               // coarser than the finest axis: shape-based interpolation
                                               // between them (raycast.cpp), for edges sharper than the slices
  GradientMethod gradient = GradientMethod::Regression;
  NormalSource normals = NormalSource::Mask;
  bool skip_empty_space = true;                // false: march every ray through the whole box (the benchmark's baseline)
  int threads = 0;                             // 0 = every core
  ProgressFn progress;                         // optional
  const std::atomic<bool>* cancel = nullptr;   // optional: once true, the threads stop and raycast throws Cancelled
};

// Throws InputError naming `file` and the field (where + ".step_voxels") for a value out of range or not finite.
void check_raycast_params(const RaycastParams& params, const std::filesystem::path& file = {},
                          const std::string& where = "raycast");

// Casts the camera's rays. The segmentation must match the volume's grid (check_matches); voxels of
// segments whose interest label is not drawn are transparent.
GBuffers raycast(const Volume& volume, const Segmentation& segmentation, const Camera& camera,
                 const RaycastParams& params = {});

// The world-space box (mm) that holds every voxel of drawn segments (voxel extents, not centres); nullopt
// when no voxel is drawn. For framing the camera.
struct WorldBox {
  Eigen::Vector3d lo_mm, hi_mm;
};
std::optional<WorldBox> drawn_world_box(const Segmentation& segmentation, const std::vector<int>& drawn_labels);

}  // namespace siv
