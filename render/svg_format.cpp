// SVG: one Inkscape layer per Drawing layer, width and height in mm. Cairo 1.16 cannot name groups, so each
// layer is drawn into an SVG surface of its own and the document is assembled from the pieces: their <defs>
// are merged (every generated id prefixed with the layer, so the pieces' clip1/image5 never collide), their
// bodies wrapped in <g inkscape:groupmode="layer" inkscape:label="NAME">. Nothing here draws a mesh pattern
// (Cairo would rasterise the whole page).
#include <cairo-svg.h>

#include <charconv>
#include <cstring>
#include <map>
#include <string>
#include <string_view>

#include "core/error.h"
#include "render/cairo_handles.h"
#include "render/formats.h"
#include "render/paint.h"

namespace siv::render {
namespace {

std::string number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

// Renames every id Cairo generated, and every reference to one (id="X", url(#X), xlink:href="#X"), to
// PREFIX + its order of first appearance: ids never collide between layers, and since Cairo numbers some ids
// from process-wide counters, this also makes the bytes the same on every run.
std::string rename_ids(std::string_view text, const std::string& prefix, std::map<std::string, int>& names) {
  static constexpr std::string_view keys[] = {"id=\"", "url(#", "href=\"#"};
  std::string out;
  out.reserve(text.size() + text.size() / 16);
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t best = std::string_view::npos, best_len = 0;
    for (auto k : keys) {
      const std::size_t at = text.find(k, i);
      if (at < best) {
        best = at;
        best_len = k.size();
      }
    }
    if (best == std::string_view::npos) {
      out.append(text.substr(i));
      break;
    }
    out.append(text.substr(i, best + best_len - i));
    i = best + best_len;
    std::size_t end = i;
    while (end < text.size() && text[end] != '"' && text[end] != ')') ++end;
    const std::string old_name(text.substr(i, end - i));
    const auto [it, inserted] = names.emplace(old_name, static_cast<int>(names.size()) + 1);
    out += prefix + std::to_string(it->second);
    i = end;
  }
  return out;
}

// The parts of one Cairo SVG document: what its <defs> hold, and what its root group <g id="surfaceN"> holds.
struct SvgPieces {
  std::string defs, body;
};

SvgPieces split_cairo_svg(std::string_view doc) {
  SvgPieces p;
  const std::size_t defs_open = doc.find("<defs>");
  const std::size_t defs_close = doc.find("</defs>");
  if (defs_open != std::string_view::npos && defs_close != std::string_view::npos && defs_close > defs_open)
    p.defs = std::string(doc.substr(defs_open + 6, defs_close - defs_open - 6));
  const std::size_t root = doc.find("<g id=\"surface");
  if (root == std::string_view::npos) {
    // An empty surface may have no root group at all.
    if (doc.find("<path") != std::string_view::npos) throw Error("SVG: unexpected structure of Cairo's SVG");
    return p;
  }
  const std::size_t body_start = doc.find('>', root);
  const std::size_t body_end = doc.rfind("</g>");
  if (body_start == std::string_view::npos || body_end == std::string_view::npos || body_end < body_start)
    throw Error("SVG: unexpected structure of Cairo's SVG");
  p.body = std::string(doc.substr(body_start + 1, body_end - body_start - 1));
  return p;
}

std::string render_layer_svg(const Drawing& d, std::size_t layer, const RenderOptions& o) {
  ByteSink sink;
  SurfacePtr surface(
      cairo_svg_surface_create_for_stream(write_to_sink, &sink, page_size_pt(d).width, page_size_pt(d).height));
  check_surface(surface.get(), "SVG");
  cairo_svg_surface_restrict_to_version(surface.get(), CAIRO_SVG_VERSION_1_1);
  {
    ContextPtr cr = make_context(surface.get(), "SVG");
    paint_layer(cr.get(), d, layer, o);
    check_context(cr.get(), "SVG");
  }
  finish_surface(surface.get(), "SVG");
  return std::string(reinterpret_cast<const char*>(sink.bytes.data()), sink.bytes.size());
}

}  // namespace

std::vector<std::byte> render_svg(const Drawing& d, const RenderOptions& o) {
  const std::string w_pt = number(page_size_pt(d).width), h_pt = number(page_size_pt(d).height);
  std::string defs, body;
  if (o.paint_paper) {
    const int g = static_cast<int>(255 * paper_grey(d.polarity));
    body += "<rect x=\"0\" y=\"0\" width=\"" + w_pt + "\" height=\"" + h_pt + "\" style=\"fill:rgb(" +
            std::to_string(g) + "," + std::to_string(g) + "," + std::to_string(g) + ");stroke:none\"/>\n";
  }
  for (std::size_t i = 0; i < d.layers.size(); ++i) {
    const std::string prefix = "l" + std::to_string(i + 1) + "-";  // l3-1, l3-2, ...
    const SvgPieces pieces = split_cairo_svg(render_layer_svg(d, i, o));
    std::map<std::string, int> names;
    defs += rename_ids(pieces.defs, prefix, names);
    body += "<g inkscape:groupmode=\"layer\" id=\"layer" + std::to_string(i + 1) + "\" inkscape:label=\"" +
            xml_escape(d.layers[i].name) + "\">" + rename_ids(pieces.body, prefix, names) + "</g>\n";
  }
  std::string doc =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
      "xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" width=\"" +
      number(d.width_mm) + "mm\" height=\"" + number(d.height_mm) + "mm\" viewBox=\"0 0 " + w_pt + " " + h_pt +
      "\" version=\"1.1\">\n";
  if (!defs.empty()) doc += "<defs>" + defs + "</defs>\n";
  doc += body + "</svg>\n";
  std::vector<std::byte> out(doc.size());
  std::memcpy(out.data(), doc.data(), doc.size());
  return out;
}

}  // namespace siv::render
