// PostScript (Level 3) and the shared PS/EPS writer. Cairo 1.16 always writes the current time as
// "%%CreationDate:"; that DSC comment line is replaced by a fixed one, so the bytes are reproducible.
#include <cairo-ps.h>

#include <string_view>

#include "render/cairo_handles.h"
#include "render/formats.h"
#include "render/paint.h"

namespace siv::render {
namespace {

void pin_creation_date(std::vector<std::byte>& bytes) {
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  const std::string_view key = "\n%%CreationDate:";
  const std::size_t at = text.find(key);
  if (at == std::string_view::npos) return;
  const std::size_t end = text.find('\n', at + 1);
  if (end == std::string_view::npos) return;
  const std::string_view fixed = "\n%%CreationDate: Sat Jan  1 00:00:00 2000";
  std::vector<std::byte> out(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(at));
  for (char c : fixed) out.push_back(static_cast<std::byte>(c));
  out.insert(out.end(), bytes.begin() + static_cast<std::ptrdiff_t>(end), bytes.end());
  bytes = std::move(out);
}

}  // namespace

std::vector<std::byte> render_postscript(const Drawing& d, const RenderOptions& o, bool eps) {
  const char* what = eps ? "EPS" : "PS";
  ByteSink sink;
  SurfacePtr surface(
      cairo_ps_surface_create_for_stream(write_to_sink, &sink, page_size_pt(d).width, page_size_pt(d).height));
  check_surface(surface.get(), what);
  cairo_ps_surface_restrict_to_level(surface.get(), CAIRO_PS_LEVEL_3);
  cairo_ps_surface_set_eps(surface.get(), eps ? 1 : 0);
  {
    ContextPtr cr = make_context(surface.get(), what);
    paint_drawing(cr.get(), d, o);
    check_context(cr.get(), what);
  }
  finish_surface(surface.get(), what);
  pin_creation_date(sink.bytes);
  return std::move(sink.bytes);
}

std::vector<std::byte> render_ps(const Drawing& d, const RenderOptions& o) { return render_postscript(d, o, false); }

}  // namespace siv::render
