// Hand-made G-buffers and light maps for the technique tests: a flat surface facing the camera and light maps
// whose tone is known at every pixel.
#pragma once

#include <cstdint>

#include "gbuffer/gbuffers.h"
#include "light/light_map.h"

namespace siv::test {

// Pixel (x, y) a hit of `label` with this coverage: depth 100 mm, value 0, normal (0, 0, -1) (toward a camera
// with the identity rotation), world position the pixel centre at z = 0 (1 mm per px).
void set_flat_hit(GBuffers& g, int x, int y, std::uint8_t label, float coverage = 1);

// A w x h buffer whose every pixel is set_flat_hit of label 1.
GBuffers flat_gbuffers(int w, int h);

// Blurred light rising left to right: x / (w - 1) at the hits of column x (0 elsewhere); the raw map, 0.5
// everywhere, is a decoy.
LightMap ramp_light(const GBuffers& g);

// Both maps `value` everywhere.
LightMap constant_light(const GBuffers& g, float value);

}  // namespace siv::test
