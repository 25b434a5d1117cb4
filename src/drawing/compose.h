// Placing one Drawing inside another (contact sheets, figure plates): every layer of the cell copied with its
// geometry mapped into the sheet's image space and its widths, radii and font sizes scaled with it, so the cell
// looks on the sheet as its own page would, shrunk.
#pragma once

#include <string>

#include "drawing/drawing.h"

namespace siv {

// Appends `cell`'s layers to `sheet`, named prefix + the cell's layer name. `sheet_image_from_cell_page` maps
// the cell's page mm to the sheet's image px; it must be a uniform scale s (any rotation, translation):
// widths, radii and font sizes are multiplied by s / (the sheet's page mm per image px), so they keep their
// proportion to the picture. The cell's paper is not painted (the sheet's is). Throws Error for a map that is
// not a uniform scale or is singular.
void place_drawing(Drawing& sheet, const Drawing& cell, const Affine2& sheet_image_from_cell_page, const std::string& prefix);

}  // namespace siv
