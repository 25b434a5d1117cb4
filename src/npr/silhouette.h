// The vector outline of a label's region in the G-buffer: closed sub-pixel polygons from marching squares
// over a smooth field, used to clip the shading raster so its edge lies exactly where an outline is drawn
// (beyond the thesis: its figure 7.4 shows shading and outlines a pixel or two apart).
#pragma once

#include <cstdint>

#include "drawing/drawing.h"
#include "gbuffer/gbuffers.h"

namespace siv {

// The field f whose 0.5 level line bounds the pixels whose label is `label`: f = coverage where the pixel
// has this label or no hit at all (so against the background the line is the smooth silhouette), and
// 1 - coverage + 0.1 (below 0.5) where it hit another label, so the line between two labels is one line
// whichever side it is traced from, each region reaching a tenth of a pixel past it (no paper seam between
// abutting layers). Outside the image f = 0.
// Pixels of the label read at least 0.5 and no-hit pixels below it, so the region holds exactly the label's
// pixel centres (up to zero-area pieces) even where the coverage disagrees; empty coverage reads as the
// binary label mask. Throws Error for label 0 (no hit) and for a coverage image of another size.
Image<float> label_region_field(const GBuffers& gbuffers, std::uint8_t label);

// Closed polygons (image px, pixel centres at +0.5) around the region where `field` >= level, found by
// marching squares with linearly interpolated vertices; saddles are resolved by the cell's mean. Every
// subpath is closed and non-self-intersecting; the fill rule is EvenOdd (holes are subpaths of their own).
// An empty region gives no subpaths. Outer boundaries run anticlockwise on the page (negative shoelace area
// in y-down image px), holes clockwise. The same field gives the same subpaths in the same order: each starts
// at its first crossing of a pixel-centre row, in row-major order. O(pixels) time and memory.
// NaN samples read as 0. Throws Error unless level > 0 (the padding outside the image must lie outside).
ClipPath level_set_region(const Image<float>& field, double level = 0.5);

// label_region_field then level_set_region.
ClipPath label_region_clip(const GBuffers& gbuffers, std::uint8_t label);

}  // namespace siv
