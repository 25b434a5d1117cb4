// The ink of a Drawing on its page, and pages fitted to it (issue 18, "figures that fit"): what LaTeX's
// \includegraphics and an EPS %%BoundingBox need is the figure alone, not the page it was drawn on.
#pragma once

#include <optional>

#include "drawing/drawing.h"

namespace siv {

// A box on the page, mm, origin top-left, y down.
struct PageBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
};

// The smallest box holding every mark: strokes (their exact Bézier or polyline extent, grown by half their
// widest width, floored at `min_width_pt`), dots (grown by their radius, floored likewise), rasters (their clip
// path's extent, or the raster's corners), texts (their baseline origin grown by their size, an estimate).
// Nothing when the drawing has no mark.
std::optional<PageBox> ink_bounds_mm(const Drawing& d, double min_width_pt = 0.15);

// Moves the drawing so that its ink sits `margin_mm` from the page's left and top edges, and makes the page the
// ink plus the margin on every side. With `width_mm` (> 0), the page is that wide instead and the ink is centred
// in it horizontally. A drawing with no ink keeps its page. Throws InputError for a margin < 0 or a width that
// is not finite.
void fit_page_to_ink(Drawing& d, double margin_mm, std::optional<double> width_mm = std::nullopt);

}  // namespace siv
