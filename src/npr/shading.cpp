// Greyscale shading (thesis 6.4): the reversed, thresholded and scaled blurred light map of one label, as a
// raster layer clipped by the label's vector outline (npr/silhouette.h).
#include "npr/shading.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/checks.h"
#include "core/error.h"
#include "npr/silhouette.h"

namespace siv {

namespace {

// How far (px) the edge values are carried out of the label's pixels. Bilinear resampling reads one pixel
// beyond the clip edge and the clip line may lie up to about a pixel outside the pixel centres; 3 leaves room
// for a reconstruction filter wider than bilinear.
constexpr int kPaddingRings = 3;

// Distance (px) from each pixel to the nearest pixel marked cut: a two-pass chamfer transform with steps 1 and
// sqrt 2 (within 8 % of the Euclidean distance). No cut pixel: +inf everywhere.
Image<float> distance_to_cut(const GBuffers& g) {
  const int w = g.width(), h = g.height();
  const float inf = std::numeric_limits<float>::infinity(), diag = std::sqrt(2.0f);
  Image<float> d(w, h, inf);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (g.cut(x, y) != 0) d(x, y) = 0;
  const auto relax = [&](int x, int y, int dx, int dy, float step) {
    if (d.contains(x + dx, y + dy)) d(x, y) = std::min(d(x, y), d(x + dx, y + dy) + step);
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      relax(x, y, -1, 0, 1), relax(x, y, 0, -1, 1), relax(x, y, -1, -1, diag), relax(x, y, 1, -1, diag);
    }
  for (int y = h - 1; y >= 0; --y)
    for (int x = w - 1; x >= 0; --x) {
      relax(x, y, 1, 0, 1), relax(x, y, 0, 1, 1), relax(x, y, 1, 1, diag), relax(x, y, -1, 1, diag);
    }
  return d;
}

}  // namespace

Image<float> shading_image(const GBuffers& g, const LightMap& light, std::uint8_t label,
                           const ShadingLabelParams& label_params, const ShadingGlobalParams& global,
                           double page_mm_per_px) {
  check_shading_params(label_params);
  check_shading_params(global);
  if (label == 0) throw Error("shading_image: label 0 means no hit and has no shading");
  const int w = g.width(), h = g.height();
  if (light.blurred.width() != w || light.blurred.height() != h)
    throw Error("shading_image: the blurred light map is " + std::to_string(light.blurred.width()) + " x " +
                std::to_string(light.blurred.height()) + ", the G-buffers are " + std::to_string(w) + " x " +
                std::to_string(h));

  // Ink at the label's pixels: the reversed light, faded in above the threshold, scaled to the shade maximum.
  Image<float> ink(w, h, 0.0f);
  Image<std::uint8_t> is_set(w, h, 0);
  const double t = label_params.threshold, m = global.shade_maximum;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (g.label(x, y) != label) continue;
      const float i = light.blurred(x, y);
      const double light_01 = std::isnan(i) ? 1.0 : std::clamp(static_cast<double>(i), 0.0, 1.0);
      ink(x, y) = static_cast<float>(m * std::clamp((1 - light_01 - t) / (1 - t), 0.0, 1.0));
      is_set(x, y) = 1;
    }

  // Fade to paper towards the cut faces: smoothstep of the (chamfer) distance to the nearest cut pixel.
  const double fade_px = page_mm_per_px > 0 ? global.cut_fade_mm / page_mm_per_px : 0;
  if (fade_px > 0 && !g.cut.empty()) {
    const Image<float> d = distance_to_cut(g);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (!is_set(x, y) || !(d(x, y) < fade_px)) continue;
        const double u = d(x, y) / fade_px;
        ink(x, y) *= static_cast<float>(u * u * (3 - 2 * u));
      }
  }

  // Padding: ring by ring, a pixel next to set pixels (8-neighbourhood) takes the mean of their values, so
  // the nearest inside value reaches kPaddingRings px out. Each ring reads only the rings before it.
  std::vector<std::pair<int, int>> ring;
  for (int r = 0; r < kPaddingRings; ++r) {
    ring.clear();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (is_set(x, y)) continue;
        bool near = false;
        for (int dy = -1; dy <= 1 && !near; ++dy)
          for (int dx = -1; dx <= 1 && !near; ++dx)
            near = is_set.contains(x + dx, y + dy) && is_set(x + dx, y + dy);
        if (near) ring.emplace_back(x, y);
      }
    for (const auto& [x, y] : ring) {
      double sum = 0;
      int n = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (is_set.contains(x + dx, y + dy) && is_set(x + dx, y + dy) == 1) {
            sum += ink(x + dx, y + dy);
            ++n;
          }
      ink(x, y) = static_cast<float>(sum / n);
    }
    for (const auto& [x, y] : ring) is_set(x, y) = 1;
  }
  return ink;
}

Layer shading_layer(const GBuffers& g, const LightMap& light, std::uint8_t label,
                    const ShadingLabelParams& label_params, const ShadingGlobalParams& global,
                    std::string name, double page_mm_per_px) {
  Layer layer;
  layer.name = std::move(name);
  Image<float> ink = shading_image(g, light, label, label_params, global, page_mm_per_px);
  const auto labels = g.label.pixels();
  if (std::find(labels.begin(), labels.end(), label) == labels.end()) return layer;
  ClipPath clip = label_region_clip(g, label);
  if (clip.subpaths.empty()) return layer;  // only degenerate (zero-area) regions

  Raster r;
  r.width = ink.width();
  r.height = ink.height();
  const auto px = ink.pixels();
  r.shade = std::vector<float>(px.begin(), px.end());
  r.image_from_raster = Affine2{};
  r.filter = RasterFilter::Smooth;
  r.clip = std::move(clip);
  layer.raster = std::move(r);
  return layer;
}

// Parameter checks.

void check_shading_params(const ShadingLabelParams& p, const std::filesystem::path& file,
                          const std::string& where) {
  require_below(p.threshold, 0, 1, file, where + ".threshold");
}

void check_shading_params(const ShadingGlobalParams& p, const std::filesystem::path& file,
                          const std::string& where) {
  require_in(p.shade_maximum, 0, 1, file, where + ".shade_maximum");
  require_in(p.cut_fade_mm, 0, 50, file, where + ".cut_fade_mm");
}

}  // namespace siv
