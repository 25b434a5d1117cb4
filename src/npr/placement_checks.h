// The checks the techniques that scatter primitives on a page grid (hatching, stippling) make before any work,
// in one place so their messages agree.
#pragma once

#include <cstdint>
#include <string>

#include "gbuffer/gbuffers.h"
#include "light/light_map.h"

namespace siv {

// page_mm_per_px positive and finite (InputError), label not 0 and the blurred light map the G-buffers' size
// (Error, the message starting "<who>: "); `noun` names the technique ("hatching").
void check_placement_inputs(const GBuffers& g, const LightMap& light, std::uint8_t label, double page_mm_per_px,
                            const std::string& who, const std::string& noun);

// A grid at spacing_px over the whole w x h G-buffer must have at most 2e7 points: InputError naming `field`
// ("hatching.spacing_mm") otherwise, with the spacing in mm and px.
void check_grid_size(int w, int h, double spacing_mm, double spacing_px, const std::string& field);

}  // namespace siv
