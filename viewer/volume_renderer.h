// Texture-based volume rendering of the classified volume (thesis 5.2.2) in OpenGL 3.3 core: the intensities
// in a 3D texture (8-bit, trilinear) beside their world-space gradient (same texel, so shading costs no extra
// fetch), classified per fragment through a lookup table of the four classification functions
// (post-classification: a change of the functions uploads 4096 texels, not the volume) and lit by a light
// fixed to the camera (ambient + diffuse + a little specular, Blinn-Phong on the gradient), segment ids in a
// second 3D texture (nearest) with a colour table, view-aligned slices cut only from the cells the
// classification makes visible and composited back to front into an off-screen target that is scaled onto
// the window, then the bounding box (back edges stippled and dim, thesis figure 5.1) and the clipping plane's
// outline at window resolution.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "camera/camera.h"
#include "empty_space.h"
#include "gl_handles.h"
#include "segment/region.h"
#include "segment/region_grow.h"
#include "segment/segmentation.h"
#include "slicing.h"
#include "transfer_function.h"
#include "volume/volume.h"

namespace siv::viewer {

struct FrameParams {
  Camera camera;                         // width_px x height_px = the window's drawing area
  std::optional<ClipPlane> clip;         // voxel index space; keeps normal . x <= d
  double slice_spacing_mm = 1;           // distance between slices, world mm; > 0
  int target_width = 0, target_height = 0;  // off-screen target the slices go to (<= the window); 0 = window size
  bool show_segments = true;
  float segment_opacity = 0.5f;          // a visible segment voxel's opacity per reference distance, times its colour's alpha
  bool show_box = true, show_clip_outline = true;
  bool skip_empty_space = true;          // slice only the cells of bricks the classification makes visible
  bool lighting = true;                  // shade by the gradient; off: the classified colour as it is
  std::array<float, 3> background{0.08f, 0.08f, 0.09f};
};

struct FrameStats {
  int slices = 0;
  std::size_t triangles = 0;
  int target_width = 0, target_height = 0;
};

class VolumeRenderer {
 public:
  VolumeRenderer();  // compiles the shaders; needs a current GL 3.3 core context; throws siv::Error

  // Uploads the intensities (normalised over `range` into 8 bits) with their gradients (shading_texels) and
  // computes the brick ranges.
  void set_volume(const Volume& volume, const ValueRange& range);
  // Uploads the labels inside `box` (all of them when the texture is new); a no-op for an empty box.
  void update_labels(const Array3<std::uint16_t>& labels, const Box3& box);
  // Colours per segment id; hidden segments (or none) get opacity 0.
  void set_segment_colours(const Segmentation& segmentation, const std::vector<std::uint16_t>& hidden_ids);
  void set_classification(const TransferFunction& tf);

  // Draws into the rectangle (x, y, width, height) (GL window px, y up) of the currently bound framebuffer;
  // width x height should be the camera's size. `reuse_slices` composites the last slices drawn at this
  // target size again instead of slicing (for frames where only the panels changed).
  FrameStats draw(const FrameParams& params, int x, int y, int width, int height, bool reuse_slices = false);

  double reference_spacing_mm() const { return reference_spacing_mm_; }  // the opacities' sample distance

 private:
  struct Target {
    GlFramebuffer fbo;
    GlTexture colour;
    int width = 0, height = 0;
  };
  void ensure_target(Target& t, int width, int height);
  void upload_tf_table(double step_ratio);
  void draw_lines(const FrameParams& params, const Eigen::Matrix4f& clip_from_world);

  GlProgram slice_program_, lit_slice_program_, composite_program_, line_program_;
  GlVertexArray slice_vao_, quad_vao_, line_vao_;
  GlBuffer slice_vbo_, line_vbo_;
  GlTexture volume_tex_, label_tex_, tf_tex_, segment_tex_;
  Target targets_[2];  // reduced (while moving) and full size, kept so switching does not reallocate
  Size3 size_;
  Eigen::Affine3d world_from_voxel_ = Eigen::Affine3d::Identity();
  ValueRange range_;
  double reference_spacing_mm_ = 1;
  BrickRanges bricks_;
  TransferFunction tf_;
  bool has_tf_ = false;
  double tf_step_ratio_ = -1;  // of the uploaded table
  std::vector<VoxelBox> visible_cells_;  // of visible_cells, for the classification and label_bounds_
  bool cells_dirty_ = true, cells_keep_labels_ = false;
  std::vector<float> alpha_table_;  // the classification's opacities (kTfTableSize over tf_'s range)
  Box3 label_bounds_;  // grows as labels arrive, so segment voxels are never skipped as empty
  bool has_labels_texture_ = false;
};

}  // namespace siv::viewer
