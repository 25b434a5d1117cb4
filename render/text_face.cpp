// Cairo's toy text API through fontconfig: "DejaVu Sans" is matched to DejaVuSans.ttf, which Cairo subsets
// and embeds in PDF, PS and EPS (and draws as glyph outlines in SVG).
#include "render/text_face.h"

#include <algorithm>

#include "drawing/drawing.h"
#include "render/cairo_handles.h"

namespace siv::render {

void set_text_face(cairo_t* cr, double size_pt) {
  cairo_select_font_face(cr, kTextFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_pt);
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
  cairo_set_font_options(cr, options);
  cairo_font_options_destroy(options);
}

TextMetrics measure_text(const std::string& utf8, double size_pt) {
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_A8, 1, 1));
  check_surface(surface.get(), "text measure");
  ContextPtr cr = make_context(surface.get(), "text measure");
  set_text_face(cr.get(), size_pt);
  cairo_text_extents_t te;
  cairo_text_extents(cr.get(), utf8.c_str(), &te);
  cairo_font_extents_t fe;
  cairo_font_extents(cr.get(), &fe);
  check_context(cr.get(), "text measure");
  // The advance, or the ink where it reaches past the advance (an italic's overhang).
  const double width_pt = std::max(te.x_advance, te.x_bearing + te.width);
  return {width_pt / kPtPerMm, fe.ascent / kPtPerMm, fe.descent / kPtPerMm};
}

}  // namespace siv::render
