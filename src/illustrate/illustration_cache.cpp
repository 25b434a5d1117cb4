#include "illustrate/illustration_cache.h"

#include <algorithm>
#include <variant>

#include "core/error.h"
#include "drawing/layer_image.h"
#include "npr/copperplate.h"
#include "npr/hatching.h"
#include "npr/shading.h"
#include "npr/stipple.h"

namespace siv {
namespace {

void check_cancel(const std::atomic<bool>* cancel) {
  if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
}

// A technique's parameter error names the label's key path in the style ("labels.2.stipple.spacing_mm").
template <class F>
auto for_label(int label, const F& make) {
  try {
    return make();
  } catch (const InputError& e) {
    throw InputError(e.file(), "labels." + std::to_string(label) + "." + e.field(), e.message());
  }
}

// Looks the key up in the memo; on a miss runs `make` (which returns the layer, maybe empty) and stores the
// layer with its own image when it draws anything. Returns whether it was made.
template <class Key, class Make, class ImageOf>
bool refresh(IllustrationCache::Memo<Key>& memo, const Key& key, const Make& make, const ImageOf& image_of) {
  if (memo.key && *memo.key == key) return false;
  memo.key.reset();  // a throw below leaves the memo empty, never stale
  Layer layer = make();
  if (layer.strokes.empty() && layer.dots.empty() && !layer.raster) {
    memo.layer.reset();
    memo.image.reset();
  } else {
    memo.image = image_of(layer);
    memo.layer = std::move(layer);
  }
  memo.key = key;
  return true;
}

}  // namespace

void IllustrationCache::clear() { *this = IllustrationCache(); }

Illustration IllustrationCache::take() {
  Illustration out = std::move(result_);
  clear();
  return out;
}

const Illustration& IllustrationCache::update(const Volume& volume, const Segmentation& segmentation,
                                              std::uint64_t segmentation_version, const Camera& camera, const Style& style,
                                              const StageProgressFn& progress, const std::atomic<bool>* cancel) {
  stats_ = {};
  check_cancel(cancel);
  GBufferKey key{camera, segmentation_version, style.gbuffer, style.drawn_labels(segmentation.label_count)};
  if (!gbuffer_key_ || !(*gbuffer_key_ == key) || adopted_) {
    gbuffer_key_.reset();
    // The ray cast polls the flag itself (its threads stop taking rows) and throws Cancelled.
    GBuffers g = cast_gbuffers(volume, segmentation, camera, style, progress, cancel);
    result_.gbuffers = std::move(g);
    gbuffer_key_ = std::move(key);
    adopted_ = false;
    gbuffer_gen_ = ++generation_;
    stats_.cast = true;
  }
  return run(segmentation, camera, style, progress, cancel);
}

const Illustration& IllustrationCache::update(GBuffers gbuffers, const Segmentation& segmentation, const Camera& camera,
                                              const Style& style, const StageProgressFn& progress,
                                              const std::atomic<bool>* cancel) {
  stats_ = {};
  if (gbuffers.width() != camera.width_px || gbuffers.height() != camera.height_px)
    throw Error("illustrate: the G-buffers are " + std::to_string(gbuffers.width()) + " x " +
                std::to_string(gbuffers.height()) + " px, the camera " + std::to_string(camera.width_px) + " x " +
                std::to_string(camera.height_px));
  result_.gbuffers = std::move(gbuffers);
  gbuffer_key_.reset();
  adopted_ = true;
  gbuffer_gen_ = ++generation_;
  return run(segmentation, camera, style, progress, cancel);
}

const Illustration& IllustrationCache::run(const Segmentation& segmentation, const Camera& camera, const Style& style,
                                           const StageProgressFn& progress, const std::atomic<bool>* cancel) {
  const auto report = [&](const char* stage, double f) {
    if (progress) progress(stage, f);
  };
  const GBuffers& g = result_.gbuffers;
  const std::vector<int> drawn = style.drawn_labels(segmentation.label_count);
  Illustration& out = result_;
  out.camera = camera;
  out.techniques.clear();
  out.drawing = Drawing{};

  // The light map; its blur is set on the page in mm, so it keeps its look at any G-buffer size.
  out.drawing.page_from_image = page_from_image(style, camera.width_px, camera.height_px);
  const double page_mm_per_px = out.drawing.page_from_image.xx;
  LightParams light = style.light;
  light.blur_sigma_px = std::min(64.0, style.light_blur_sigma_mm / page_mm_per_px);
  light.ao_radius_px = std::min(512.0, style.light_ao_radius_mm / page_mm_per_px);
  check_cancel(cancel);
  const LightKey light_key{gbuffer_gen_, light, camera};
  if (!light_key_ || !(*light_key_ == light_key)) {
    light_key_.reset();
    report("lighting", 0);
    out.light = compute_light_map(g, camera, light);
    report("lighting", 1);
    light_key_ = light_key;
    light_gen_ = ++generation_;
    stats_.lit = true;
  }

  out.drawing.width_mm = style.page.width_mm;
  out.drawing.height_mm = style.page.height_mm;
  out.drawing.polarity = style.background;
  const LayerBase common{gbuffer_gen_, light_gen_, 0, page_mm_per_px, {}};
  const auto base = [&](int label, const char* technique) {
    LayerBase b = common;
    b.name = layer_name(style, segmentation, label, technique);
    return b;
  };
  const auto count = [&](bool made, const std::string& name) {
    ++(made ? stats_.layers_made : stats_.layers_reused);
    if (made) stats_.made.push_back(name);
  };
  // Puts a memo's layer into the drawing (labels with no pixel in view have none).
  const auto add = [&](const auto& memo) {
    if (!memo.layer) return;
    out.techniques.push_back({memo.layer->name, *memo.image});
    out.drawing.layers.push_back(*memo.layer);
  };

  // Greyscale shading first, one raster per label; its own image is the raster (one pixel per G-buffer pixel).
  const auto raster_image = [](const Layer& layer) {
    const auto& ink = std::get<std::vector<float>>(layer.raster->shade);
    Image<float> image(layer.raster->width, layer.raster->height);
    std::copy(ink.begin(), ink.end(), image.pixels().begin());
    return image;
  };
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    const int label = drawn[i];
    const LabelStyle ls = style.label_style(label);
    if (!ls.shading) continue;
    check_cancel(cancel);
    const ShadingKey key{base(label, "shading"), *ls.shading, style.shading};
    auto& memo = shading_[label];
    count(refresh(memo, key, [&] {
      return shading_layer(g, out.light, static_cast<std::uint8_t>(label), *ls.shading, style.shading, key.base.name,
                           page_mm_per_px);
    }, raster_image), key.base.name);
    add(memo);
    report("techniques", static_cast<double>(i + 1) / static_cast<double>(drawn.size()));
  }

  // Line and dot techniques, above every wash: copper plate, hatching, stippling, then outlines on top. Each
  // layer's own image is its strokes stamped at G-buffer resolution.
  const double px_per_pt = (25.4 / 72.0) / page_mm_per_px;
  const auto stamp = [&](const Layer& layer) { return layer_ink_image(layer, camera.width_px, camera.height_px, px_per_pt); };
  // The seeded techniques take the style's seed; each runs over every label that has it.
  const auto seeded = [&](auto LabelStyle::*technique, auto& memos, const char* name, const char* stage, const auto& make_layer) {
    for (const int label : drawn) {
      const LabelStyle ls = style.label_style(label);
      if (!(ls.*technique)) continue;
      check_cancel(cancel);
      auto p = *(ls.*technique);
      p.seed = style.seed;
      using Key = typename std::decay_t<decltype(memos[label])>::KeyType;
      const Key key{base(label, name), p};
      auto& memo = memos[label];
      count(refresh(memo, key, [&] {
        return for_label(label, [&] {
          return make_layer(g, camera, out.light, static_cast<std::uint8_t>(label), p, page_mm_per_px, key.base.name);
        });
      }, stamp), key.base.name);
      add(memo);
    }
    report(stage, 1);
  };
  seeded(&LabelStyle::copperplate, copperplate_, "copperplate", "copper plate", copperplate_layer);
  seeded(&LabelStyle::hatching, hatching_, "hatching", "hatching", hatching_layer);
  seeded(&LabelStyle::stipple, stipple_, "stipple", "stippling", stipple_layer);

  // Outlines: edges found once over the whole image, then each label keeps the pieces in front of it.
  const bool any_outline = std::any_of(drawn.begin(), drawn.end(), [&](int l) { return style.label_style(l).outline.has_value(); });
  if (!any_outline) {
    out.edges = OutlineEdges{};
    edge_key_.reset();
  } else {
    check_cancel(cancel);
    const OutlineGlobalParams outline_px = in_pixels(style.outline, page_mm_per_px);  // page-mm keys for this size
    const EdgeKey edge_key{gbuffer_gen_, outline_px};
    if (!edge_key_ || !(*edge_key_ == edge_key)) {
      edge_key_.reset();
      report("outlines", 0);
      out.edges = detect_outline_edges(g, camera, outline_px);
      edge_key_ = edge_key;
      edge_gen_ = ++generation_;
      stats_.edges = true;
    }
    for (const int label : drawn) {
      const LabelStyle ls = style.label_style(label);
      if (!ls.outline) continue;
      check_cancel(cancel);
      OutlineKey key{base(label, "outline"), *ls.outline, outline_px, style.seed};
      key.base.edges = edge_gen_;
      auto& memo = outline_[label];
      count(refresh(memo, key, [&] {
        return outline_layer(out.edges, g, out.light, static_cast<std::uint8_t>(label), *ls.outline, outline_px,
                             page_mm_per_px, style.seed, key.base.name);
      }, stamp), key.base.name);
      add(memo);
    }
    report("outlines", 1);
  }
  return out;
}

}  // namespace siv
