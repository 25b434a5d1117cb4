// PostScript (Level 3) and the shared PS/EPS writer. Cairo 1.16 always writes the current time as
// "%%CreationDate:"; that DSC comment line is replaced by a fixed one, so the bytes are reproducible.
// EPS: white paper is not painted (it is the page LaTeX places the figure on), and %%BoundingBox and
// %%HiResBoundingBox are the ink's extent (drawing_bounds.h), exact rather than Cairo's whole-point box.
#include <cairo-ps.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

#include "drawing/drawing_bounds.h"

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

// Replaces Cairo's "%%BoundingBox:" line by the ink's box, in whole points and at full precision.
void set_bounding_box(std::vector<std::byte>& bytes, const Drawing& d, const RenderOptions& o) {
  const PageSizePt page = page_size_pt(d);
  // Cairo's PS surface makes the page a whole number of points high (rounding up) and puts the drawing's top
  // edge at its top, so y in PS is measured from that height.
  const double height = std::ceil(page.height);
  double x0 = 0, y0 = height - page.height, x1 = page.width, y1 = height;  // PS: y up
  if (!o.paint_paper) {
    const std::optional<PageBox> ink = ink_bounds_mm(d, o.min_width_pt);
    if (!ink) return;
    x0 = ink->x0 * kPtPerMm, x1 = ink->x1 * kPtPerMm;
    y0 = height - ink->y1 * kPtPerMm, y1 = height - ink->y0 * kPtPerMm;
  }
  char line[256];
  std::snprintf(line, sizeof line, "%%%%BoundingBox: %d %d %d %d\n%%%%HiResBoundingBox: %.3f %.3f %.3f %.3f",
                static_cast<int>(std::floor(x0 + 1e-6)), static_cast<int>(std::floor(y0 + 1e-6)),
                static_cast<int>(std::ceil(x1 - 1e-6)), static_cast<int>(std::ceil(y1 - 1e-6)), x0, y0, x1, y1);
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  const std::size_t at = text.find("\n%%BoundingBox:");
  if (at == std::string_view::npos) return;
  const std::size_t end = text.find('\n', at + 1);
  if (end == std::string_view::npos) return;
  const std::string replacement = std::string("\n") + line;
  std::vector<std::byte> out(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(at));
  for (char c : replacement) out.push_back(static_cast<std::byte>(c));
  out.insert(out.end(), bytes.begin() + static_cast<std::ptrdiff_t>(end), bytes.end());
  bytes = std::move(out);
}

// Ghostscript fills every pixel a shape touches (its fill adjust, emulating the any-part-of-pixel rule of
// 300 dpi laser printers), which made hatching 25 % and stipple 22 % darker in gs-based viewers (gv, Evince's
// PostScript backend) than in every other client. One guarded line in the setup turns it off in Ghostscript
// only (`.setfilladjust2` is Ghostscript's own operator; other interpreters skip the line); the fill adjust is
// part of the graphics state, so a document that embeds the EPS in save/restore gets its own back.
void add_ghostscript_fill_rule(std::vector<std::byte>& bytes) {
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  std::size_t at = text.find("\n%%EndSetup");
  if (at == std::string_view::npos) at = text.find("\n%%EndProlog");
  if (at == std::string_view::npos) return;
  const std::string_view line = "\n/.setfilladjust2 where { pop 0 0 .setfilladjust2 } if";
  std::vector<std::byte> out(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(at));
  for (char c : line) out.push_back(static_cast<std::byte>(c));
  out.insert(out.end(), bytes.begin() + static_cast<std::ptrdiff_t>(at), bytes.end());
  bytes = std::move(out);
}

// A DSC text value: printable ASCII only, at most 200 characters.
std::string dsc_text(const std::string& s) {
  std::string out;
  for (char c : s)
    if (c >= 32 && c < 127 && out.size() < 200) out += c;
  return out;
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
  if (!o.title.empty()) cairo_ps_surface_dsc_comment(surface.get(), ("%%Title: " + dsc_text(o.title)).c_str());
  RenderOptions options = o;
  if (eps && d.polarity == Polarity::BlackOnWhite) options.paint_paper = false;
  {
    ContextPtr cr = make_context(surface.get(), what);
    cairo_set_tolerance(cr.get(), std::min(0.02, o.tolerance_pt()));  // arcs as exact as the outlines
    paint_drawing(cr.get(), d, options);
    check_context(cr.get(), what);
  }
  finish_surface(surface.get(), what);
  pin_creation_date(sink.bytes);
  add_ghostscript_fill_rule(sink.bytes);
  if (eps) set_bounding_box(sink.bytes, d, options);
  return std::move(sink.bytes);
}

std::vector<std::byte> render_ps(const Drawing& d, const RenderOptions& o) { return render_postscript(d, o, false); }

}  // namespace siv::render
