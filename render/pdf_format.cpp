// PDF: page size in pt from the mm page, fixed creation and modification dates so that the same Drawing gives
// the same bytes (Cairo 1.16 stamps the current time otherwise).
#include <cairo-pdf.h>

#include <algorithm>
#include <string_view>

#include "render/cairo_handles.h"
#include "render/formats.h"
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

}  // namespace

std::vector<std::byte> render_pdf(const Drawing& d, const RenderOptions& o) {
  ByteSink sink;
  SurfacePtr surface(
      cairo_pdf_surface_create_for_stream(write_to_sink, &sink, page_size_pt(d).width, page_size_pt(d).height));
  check_surface(surface.get(), "PDF");
  cairo_pdf_surface_restrict_to_version(surface.get(), CAIRO_PDF_VERSION_1_5);
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "SIV");
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATE_DATE, "2000-01-01T00:00:00Z");
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_MOD_DATE, "2000-01-01T00:00:00Z");
  {
    ContextPtr cr = make_context(surface.get(), "PDF");
    paint_drawing(cr.get(), d, o);
    check_context(cr.get(), "PDF");
  }
  finish_surface(surface.get(), "PDF");
  fix_dates(sink.bytes);
  return std::move(sink.bytes);
}

}  // namespace siv::render
