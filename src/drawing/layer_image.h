// A layer's strokes and dots as a greyscale image at G-buffer resolution, for the thesis's per-technique
// dialogs (--dump-buffers, the viewer's panels). Core only and approximate on purpose: each stroke is
// flattened and stamped as round-capped segments with a one-pixel linear ramp at their edge, each dot as an
// antialiased disc; inks combine by their maximum. The print goes through render/ (Cairo), not this.
#pragma once

#include "drawing/drawing.h"
#include "image/image.h"

namespace siv {

// Ink 0..1 of the layer's strokes and dots (its raster is left out) on a width x height image in image px.
// `px_per_pt` converts widths and radii from pt to image px; > 0. Throws InputError if it is not.
Image<float> layer_ink_image(const Layer& layer, int width, int height, double px_per_pt);

}  // namespace siv
