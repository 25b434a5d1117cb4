#include "illustrate/illustrate.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "gbuffer/fill_holes.h"
#include "illustrate/illustration_cache.h"

namespace siv {

PixelExtent gbuffer_size(const Style& style) {
  const double w = style.page.width_mm - 2 * style.page.margin_mm, h = style.page.height_mm - 2 * style.page.margin_mm;
  const int n = style.gbuffer.size_px;
  if (w >= h) return {n, std::max(1, static_cast<int>(std::lround(n * h / w)))};
  return {std::max(1, static_cast<int>(std::lround(n * w / h))), n};
}

Camera default_camera(const Volume& volume, const Segmentation& segmentation, const Style& style, ViewPreset view) {
  const PixelExtent size = gbuffer_size(style);
  std::optional<WorldBox> box = drawn_world_box(segmentation, style.drawn_labels(segmentation.label_count));
  if (!box) {
    // Nothing drawn: frame the volume itself.
    const Eigen::Affine3d world_from_voxel_ = volume.world_from_voxel();
    const Size3 n = volume.size();
    WorldBox w{Eigen::Vector3d::Constant(1e300), Eigen::Vector3d::Constant(-1e300)};
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d v((c & 1) ? n.x - 0.5 : -0.5, (c & 2) ? n.y - 0.5 : -0.5, (c & 4) ? n.z - 0.5 : -0.5);
      const Eigen::Vector3d p = world_from_voxel_ * v;
      w.lo_mm = w.lo_mm.cwiseMin(p);
      w.hi_mm = w.hi_mm.cwiseMax(p);
    }
    box = w;
  }
  return frame_box(box->lo_mm, box->hi_mm, view_rotation(view), Projection::Orthographic, size.width_px, size.height_px, 0.03);
}

Affine2 page_from_image(const Style& style, int width_px, int height_px) {
  const double area_w = style.page.width_mm - 2 * style.page.margin_mm, area_h = style.page.height_mm - 2 * style.page.margin_mm;
  const double s = std::min(area_w / width_px, area_h / height_px);
  const double x0 = 0.5 * (style.page.width_mm - s * width_px), y0 = 0.5 * (style.page.height_mm - s * height_px);
  return Affine2{s, 0, 0, s, x0, y0};
}

std::string layer_name(const Style& style, const Segmentation& segmentation, int label, const std::string& technique) {
  std::string name = style.label_style(label).name;
  if (name.empty())
    for (const Segment& s : segmentation.segments)
      if (s.interest_label == label) name += (name.empty() ? "" : "+") + s.name;
  if (name.empty()) name = "label " + std::to_string(label);
  return name + "/" + technique;
}

GBuffers cast_gbuffers(const Volume& volume, const Segmentation& segmentation, const Camera& camera, const Style& style,
                       const StageProgressFn& progress, const std::atomic<bool>* cancel) {
  const auto report = [&](const char* stage, double f) {
    if (progress) progress(stage, f);
  };
  const std::vector<int> drawn = style.drawn_labels(segmentation.label_count);
  // Only drawn labels stop rays.
  RaycastParams rp;
  rp.drawn_labels = drawn;
  rp.surface = style.gbuffer.surface;
  rp.mask_sigma_voxels = style.gbuffer.mask_sigma_voxels;
  rp.normal_sigma_voxels = style.gbuffer.normal_sigma_voxels;
  rp.step_voxels = style.gbuffer.step_voxels;
  rp.gradient = style.gbuffer.gradient;
  rp.normals = style.gbuffer.normals;
  rp.shape_slices = style.gbuffer.shape_slices;
  rp.progress = [&](double f) { report("ray casting", f); };
  rp.cancel = cancel;
  if (drawn.empty()) return make_empty_gbuffers(camera.width_px, camera.height_px);
  GBuffers g = raycast(volume, segmentation, camera, rp);
  if (style.gbuffer.fill_holes_mm > 0)
    fill_small_holes(g, style.gbuffer.fill_holes_mm / page_from_image(style, camera.width_px, camera.height_px).xx);
  return g;
}

Illustration illustrate(GBuffers gbuffers, const Segmentation& segmentation, const Camera& camera, const Style& style,
                        const StageProgressFn& progress) {
  // One code path: a fresh cache computes every stage once.
  IllustrationCache cache;
  cache.update(std::move(gbuffers), segmentation, camera, style, progress);
  return cache.take();
}

std::uint64_t illustration_bytes_estimate(const Camera& camera, const Volume& volume) {
  constexpr std::uint64_t kBytesPerPixel = 128, kBytesPerVoxel = 12;
  const auto pixels = static_cast<std::uint64_t>(std::max(camera.width_px, 0)) *
                      static_cast<std::uint64_t>(std::max(camera.height_px, 0));
  return pixels * kBytesPerPixel + static_cast<std::uint64_t>(volume.size().count()) * kBytesPerVoxel;
}

void require_some_hit(const GBuffers& gbuffers, const Segmentation& segmentation, const std::filesystem::path& file) {
  for (const std::uint8_t l : gbuffers.label.pixels())
    if (l != 0) return;
  std::int64_t voxels = 0;
  for (const auto& [id, n] : segment_voxel_counts(segmentation)) voxels += id != 0 ? n : 0;
  const std::string picture = std::to_string(gbuffers.width()) + " x " + std::to_string(gbuffers.height());
  if (voxels == 0)
    throw InputError(file, "",
                     "the segmentation is empty (no voxel belongs to a segment): the " + picture +
                         " picture would be blank; nothing was written");
  throw InputError(file, "",
                   "no pixel of the " + picture + " picture hits a drawn segment, so it would be blank; nothing was "
                   "written. The segments hold " + std::to_string(voxels) +
                       " voxels: a segment needs a few voxels across to have a surface, the camera may look past "
                       "them, or the style may draw none of their labels");
}

Illustration illustrate(const Volume& volume, const Segmentation& segmentation, const Camera& camera, const Style& style,
                        const StageProgressFn& progress) {
  return illustrate(cast_gbuffers(volume, segmentation, camera, style, progress), segmentation, camera, style, progress);
}

}  // namespace siv
