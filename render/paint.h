// Paints a Drawing onto any Cairo context whose user space is page points (origin top-left, y down).
// Every format's file draws through this, so all of them show the same picture.
#pragma once

#include <cairo.h>

#include <cstddef>
#include <optional>
#include <vector>

#include "drawing/drawing.h"
#include "render/render.h"

namespace siv::render {

// Paper and ink grey levels 0..1 for the polarity; a shade s is painted as paper + s * (ink - paper).
double paper_grey(Polarity p);
double ink_grey(Polarity p);

// The page size in pt, rounded to 1e-6 pt: 38.1 mm is 108.00000000000001 pt in floating point, and Cairo's
// PostScript surface rounds the page height up to the next whole point (109), shifting everything by 1 pt.
struct PageSizePt {
  double width = 0, height = 0;
};
PageSizePt page_size_pt(const Drawing& drawing);

// Fills the whole page with the paper colour.
void paint_paper(cairo_t* cr, const Drawing& drawing);

// Paints one layer: its raster (clipped), strokes, dots, then texts. Shades are opaque greys (PostScript has
// no transparency). Every stroke piece and every dot is its own Cairo fill or stroke, in Drawing order (so
// each is one object in the vector files); nothing is merged. Checks the context status afterwards.
void paint_layer(cairo_t* cr, const Drawing& drawing, std::size_t layer, const RenderOptions& options);

// The three parts of paint_layer, for writers that need to tell Cairo's output apart (svg_format.cpp).
// How many Cairo calls (fills or strokes) each stroke and dot of a layer made, in Drawing order: a stroke
// makes one per shade piece (shade_pieces), a dot one; 0 for one whose box lies wholly off the page.
struct MarkCalls {
  std::vector<int> strokes, dots;
};
void paint_layer_raster(cairo_t* cr, const Drawing& drawing, std::size_t layer);
MarkCalls paint_layer_marks(cairo_t* cr, const Drawing& drawing, std::size_t layer, const RenderOptions& options);
void paint_layer_texts(cairo_t* cr, const Drawing& drawing, std::size_t layer);

// Paper (if options.paint_paper) and every layer.
void paint_drawing(cairo_t* cr, const Drawing& drawing, const RenderOptions& options);

}  // namespace siv::render
