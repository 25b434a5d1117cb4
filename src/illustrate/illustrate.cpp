#include "illustrate/illustrate.h"

#include <algorithm>
#include <cmath>
#include <variant>

#include "core/error.h"
#include "drawing/layer_image.h"
#include "npr/copperplate.h"
#include "npr/hatching.h"
#include "npr/shading.h"
#include "npr/stipple.h"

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
                       const StageProgressFn& progress) {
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
  rp.progress = [&](double f) { report("ray casting", f); };
  if (drawn.empty()) return make_empty_gbuffers(camera.width_px, camera.height_px);
  return raycast(volume, segmentation, camera, rp);
}

Illustration illustrate(GBuffers gbuffers, const Segmentation& segmentation, const Camera& camera, const Style& style,
                        const StageProgressFn& progress) {
  const auto report = [&](const char* stage, double f) {
    if (progress) progress(stage, f);
  };
  if (gbuffers.width() != camera.width_px || gbuffers.height() != camera.height_px)
    throw Error("illustrate: the G-buffers are " + std::to_string(gbuffers.width()) + " x " +
                std::to_string(gbuffers.height()) + " px, the camera " + std::to_string(camera.width_px) + " x " +
                std::to_string(camera.height_px));
  Illustration out;
  out.camera = camera;
  out.gbuffers = std::move(gbuffers);
  const std::vector<int> drawn = style.drawn_labels(segmentation.label_count);

  // The light map; its blur is set on the page in mm, so it keeps its look at any G-buffer size.
  out.drawing.page_from_image = page_from_image(style, camera.width_px, camera.height_px);
  const double page_mm_per_px = out.drawing.page_from_image.xx;
  LightParams light = style.light;
  light.blur_sigma_px = std::min(64.0, style.light_blur_sigma_mm / page_mm_per_px);
  report("lighting", 0);
  out.light = compute_light_map(out.gbuffers, camera, light);
  report("lighting", 1);

  // The page and each drawn label's techniques.
  out.drawing.width_mm = style.page.width_mm;
  out.drawing.height_mm = style.page.height_mm;
  out.drawing.polarity = style.background;
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    const int label = drawn[i];
    const LabelStyle ls = style.label_style(label);
    if (ls.shading) {
      const std::string name = layer_name(style, segmentation, label, "shading");
      const auto l8 = static_cast<std::uint8_t>(label);
      Layer layer = shading_layer(out.gbuffers, out.light, l8, *ls.shading, style.shading, name);
      if (layer.raster) {  // labels with no pixel in view get no layer and no image
        // The technique's own image is the layer's raster (one raster pixel per G-buffer pixel).
        const auto& ink = std::get<std::vector<float>>(layer.raster->shade);
        Image<float> image(layer.raster->width, layer.raster->height);
        std::copy(ink.begin(), ink.end(), image.pixels().begin());
        out.techniques.push_back({name, std::move(image)});
        out.drawing.layers.push_back(std::move(layer));
      }
    }
    report("techniques", static_cast<double>(i + 1) / static_cast<double>(drawn.size()));
  }

  // Line and dot techniques, above every wash: copper plate, hatching, stippling, then outlines on top. Each layer's
  // own image is its strokes stamped at G-buffer resolution.
  const double px_per_pt = (25.4 / 72.0) / page_mm_per_px;
  // A technique's parameter error names the label's key path in the style ("labels.2.stipple.spacing_mm").
  const auto for_label = [](int label, const auto& make) {
    try {
      return make();
    } catch (const InputError& e) {
      throw InputError(e.file(), "labels." + std::to_string(label) + "." + e.field(), e.message());
    }
  };
  const auto add_line_layer = [&](Layer layer) {
    if (layer.strokes.empty() && layer.dots.empty()) return;
    out.techniques.push_back({layer.name, layer_ink_image(layer, camera.width_px, camera.height_px, px_per_pt)});
    out.drawing.layers.push_back(std::move(layer));
  };
  // The seeded techniques take the style's seed; each runs over every label that has it.
  const auto add_seeded = [&](auto LabelStyle::*technique, const char* name, const char* stage, const auto& make_layer) {
    for (const int label : drawn) {
      const LabelStyle ls = style.label_style(label);
      if (!(ls.*technique)) continue;
      auto p = *(ls.*technique);
      p.seed = style.seed;
      add_line_layer(for_label(label, [&] {
        return make_layer(out.gbuffers, camera, out.light, static_cast<std::uint8_t>(label), p, page_mm_per_px,
                          layer_name(style, segmentation, label, name));
      }));
    }
    report(stage, 1);
  };
  add_seeded(&LabelStyle::copperplate, "copperplate", "copper plate", copperplate_layer);
  add_seeded(&LabelStyle::hatching, "hatching", "hatching", hatching_layer);
  add_seeded(&LabelStyle::stipple, "stipple", "stippling", stipple_layer);

  // Outlines: edges found once over the whole image, then each label keeps the pieces in front of it.
  const bool any_outline = std::any_of(drawn.begin(), drawn.end(), [&](int l) { return style.label_style(l).outline.has_value(); });
  if (any_outline) {
    report("outlines", 0);
    out.edges = detect_outline_edges(out.gbuffers, camera, style.outline);
    for (const int label : drawn) {
      const LabelStyle ls = style.label_style(label);
      if (!ls.outline) continue;
      add_line_layer(outline_layer(out.edges, out.gbuffers, out.light, static_cast<std::uint8_t>(label), *ls.outline,
                                   style.outline, page_mm_per_px, style.seed, layer_name(style, segmentation, label, "outline")));
    }
    report("outlines", 1);
  }
  return out;
}

Illustration illustrate(const Volume& volume, const Segmentation& segmentation, const Camera& camera, const Style& style,
                        const StageProgressFn& progress) {
  return illustrate(cast_gbuffers(volume, segmentation, camera, style, progress), segmentation, camera, style, progress);
}

}  // namespace siv
