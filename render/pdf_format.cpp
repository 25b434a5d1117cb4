// PDF for print: Cairo draws each Drawing layer on a page of its own; qpdf (libqpdf) then makes each of those
// pages a form XObject and draws them all on one page, each inside the marked content of its own optional
// content group, so Acrobat, pdf.js and Inkscape show one layer per Drawing layer ("skull/outline"). The
// paper (if painted) is drawn first, outside every layer. Every grey that Cairo 1.16 writes as RGB
// ("0.5 0.5 0.5 rg") is rewritten as DeviceGray ("0.5 g"), so prepress prints black ink, not four-colour black.
// Title, Subject and Creator come from the options; creation and modification dates are fixed, and qpdf's
// deterministic /ID keeps the bytes the same on every run.
#include <cairo-pdf.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "render/cairo_handles.h"
#include "render/formats.h"
#include "render/pdf_layers.h"
#include "render/paint.h"

namespace siv::render {
namespace {

// Cairo 1.16 writes the dates without the "D:" that PDF date strings begin with ("(20000101000000Z)").
// Rewrite them in place to the same length, dropping the seconds ("(D:200001010000Z)"), so no offset moves.
void fix_dates(std::vector<std::byte>& bytes) {
  const std::string_view cairo_date = "(20000101000000Z)", pdf_date = "(D:200001010000Z)";
  auto* begin = reinterpret_cast<char*>(bytes.data());
  const std::string_view text(begin, bytes.size());
  for (std::size_t at = text.find(cairo_date); at != std::string_view::npos; at = text.find(cairo_date, at + 1))
    std::copy(pdf_date.begin(), pdf_date.end(), begin + at);
}

std::vector<std::byte> cairo_pages(const Drawing& d, const RenderOptions& o) {
  ByteSink sink;
  const PageSizePt page = page_size_pt(d);
  SurfacePtr surface(cairo_pdf_surface_create_for_stream(write_to_sink, &sink, page.width, page.height));
  check_surface(surface.get(), "PDF");
  cairo_pdf_surface_restrict_to_version(surface.get(), CAIRO_PDF_VERSION_1_5);
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "SIV");
  if (!o.title.empty()) cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_TITLE, o.title.c_str());
  if (!o.subject.empty())
    cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_SUBJECT, o.subject.c_str());
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATE_DATE, "2000-01-01T00:00:00Z");
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_MOD_DATE, "2000-01-01T00:00:00Z");
  {
    ContextPtr cr = make_context(surface.get(), "PDF");
    // Cairo turns arcs into cubics within its tolerance (device units, here pt): 0.02 pt keeps the round caps
    // and joins as exact as the outlines (stroke_geometry.h).
    cairo_set_tolerance(cr.get(), std::min(0.02, o.tolerance_pt()));
    // Page 1: the paper (or nothing); page 1 + i: layer i.
    // Every page is shown explicitly: Cairo drops an empty last page at finish, but not a shown one.
    if (o.paint_paper) paint_paper(cr.get(), d);
    cairo_show_page(cr.get());
    for (std::size_t i = 0; i < d.layers.size(); ++i) {
      paint_layer(cr.get(), d, i, o);
      cairo_show_page(cr.get());
    }
    check_context(cr.get(), "PDF");
  }
  finish_surface(surface.get(), "PDF");
  fix_dates(sink.bytes);
  return std::move(sink.bytes);
}

}  // namespace

std::vector<std::byte> render_pdf(const Drawing& d, const RenderOptions& o) {
  std::vector<std::string> names;
  for (const Layer& layer : d.layers) names.push_back(layer.name);
  return layered_pdf(cairo_pages(d, o), names);
}

}  // namespace siv::render
