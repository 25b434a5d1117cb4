// Small holes in the drawn figure filled with the surface around them. Thin bone and partial volume leave
// specks inside a surface where the rays pass through it: to the paper (a pinhole where the vault is thinnest)
// or to another segment behind (the brain seen through a foramen of a millimetre). The outline's clean-up drops
// closed contours that small (outline.min_loop_mm), so the shading and the dots would otherwise show them as
// specks of another tone without a line. An illustrator draws the surface on across them.
#pragma once

#include "gbuffer/gbuffers.h"

namespace siv {

// Every 4-connected region of pixels of one label (no hit, or another segment's label) that does not touch the
// image's border, is enclosed by pixels of one other drawn label only, and is less than max_across_px across
// (bounding-box diagonal) takes that label's surface: filled from its rim inwards, each pixel the mean depth,
// world position, normal (renormalised) and value of its 8-neighbours of that surface, the segment of the
// nearest of them, coverage 1 and no cut. Islands in the background (enclosed by no hit) stay. Returns the
// number of regions filled. Deterministic (row-major order); O(pixels). max_across_px <= 0 fills nothing.
int fill_small_holes(GBuffers& g, double max_across_px);

}  // namespace siv
