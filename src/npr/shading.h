// Greyscale shading (thesis 6.4): the reversed light map as a continuous-tone wash. A shade threshold per
// interest label lets lit areas fade into the paper until only the shadows remain; one shade maximum for the
// whole image sets the darkest ink. It becomes a raster layer of the Drawing clipped by the vector outline
// of its label's region.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "drawing/drawing.h"
#include "gbuffer/gbuffers.h"
#include "light/light_map.h"

namespace siv {

struct ShadingLabelParams {  // per interest label (the thesis's pink fields)
  double threshold = 0;      // 0..1 (< 1): ink = max(0, (1 - I - threshold) / (1 - threshold)) before scaling
  friend bool operator==(const ShadingLabelParams&, const ShadingLabelParams&) = default;
};
struct ShadingGlobalParams {  // for the whole image (the thesis's grey field)
  double shade_maximum = 1;   // the darkest ink, 0..1: ink is scaled into [0, shade_maximum]
  // Where the volume's border cuts a segment (GBuffers::cut) the shading fades to paper over this distance,
  // page mm (0..50; 0 = none): the scan's end is not drawn as the object's edge.
  double cut_fade_mm = 0;
  friend bool operator==(const ShadingGlobalParams&, const ShadingGlobalParams&) = default;
};

// Throw InputError naming `file` and the field (where + ".threshold", where + ".shade_maximum") for a value out of range or not finite.
void check_shading_params(const ShadingLabelParams& params, const std::filesystem::path& file = {},
                          const std::string& where = "shading");
void check_shading_params(const ShadingGlobalParams& params, const std::filesystem::path& file = {},
                          const std::string& where = "shading");

// The shading image of one label, G-buffer px: ink 0..1 from the blurred light map at the label's pixels,
// and outside them the nearest inside value carried out a few pixels (so the smooth resampling along the
// clip edge does not pull in paper); 0 elsewhere. Throws InputError for parameters out of range, Error for
// label 0 or a blurred light map of another size. `page_mm_per_px` converts cut_fade_mm (0: no fade).
Image<float> shading_image(const GBuffers& gbuffers, const LightMap& light, std::uint8_t label,
                           const ShadingLabelParams& label_params, const ShadingGlobalParams& global,
                           double page_mm_per_px = 0);

// The label's shading as a layer named `name`: a float raster of the shading image placed one raster pixel
// per G-buffer pixel (image_from_raster = identity), filter Smooth, clipped by label_region_clip.
// A label with no pixels (or only zero-area regions) gives a layer with no raster.
Layer shading_layer(const GBuffers& gbuffers, const LightMap& light, std::uint8_t label,
                    const ShadingLabelParams& label_params, const ShadingGlobalParams& global, std::string name,
                    double page_mm_per_px = 0);

}  // namespace siv
