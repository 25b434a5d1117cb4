// Fixed synthetic Drawings for the backend tests and golden files: phantom-like geometry drawn directly
// (no pipeline, except shaded_phantom_illustration), with varying-width and varying-shade strokes, dots and a clipped shading raster. No text.
#pragma once

#include "drawing/drawing.h"

namespace siv::test {

// A 2 x 1.5 inch page (50.8 x 38.1 mm) over a 256 x 192 px G-buffer: a skull-like ellipse outline whose width
// and shade vary, copper-plate lines of constant width (some with varying shade), hatching and stipples in an
// "orbit", and a shading raster (64 x 48) clipped by the outline's Bézier ellipse.
Drawing skull_phantom(Polarity polarity = Polarity::BlackOnWhite);

// The same page with hard cases: a cusp, a zigzag polyline with sharp corners, a loop, strong tapers,
// a stroke with shade ramping 0..1, tiny widths below the floor, one-node strokes.
Drawing stroke_sheet();

// One horizontal straight stroke across the page whose shade ramps from `s0` to `s1` (and width from w0 to w1):
// the seam test. Page 50.8 x 12.7 mm; image px = page mm (page_from_image identity); the stroke runs along
// y = 6.35 mm from x = 5 to 45.8 mm. `bezier`: as a single cubic with collinear controls.
Drawing shade_ramp(double s0, double s1, double w0_pt, double w1_pt, bool bezier);

// The illustration pipeline itself (illustrate.h) on a phantom: a torus (label 1) and a ball through its hole
// (label 2) with partial-volume edges on anisotropic voxels, seen from an oblique view, greyscale shading on
// both labels, 160 x 120 px G-buffer on a 60 x 45 mm page.
Drawing shaded_phantom_illustration();

}  // namespace siv::test
