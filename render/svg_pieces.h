// Cairo 1.16's SVG output taken apart and put together with an XML library (pugixml), never by string edits:
// paint into a Cairo SVG document of its own, parse it, rename its ids, move its elements into a document of
// our own (named Inkscape layers, ids per object) and write that. Used by svg_format.cpp and plot_svg.cpp.
#pragma once

#include <cairo.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <pugixml.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "drawing/drawing.h"
#include "render/paint.h"

namespace siv::render {

// One Cairo SVG document of the page's size, parsed: its <defs> and the elements of its root group
// (<g id="surfaceN">), in painting order. Cairo 1.16 writes one element per fill, stroke, paint (clipped:
// one <g clip-path> around it) or line of text.
struct CairoSvg {
  std::unique_ptr<pugi::xml_document> doc;  // owns the nodes below
  pugi::xml_node defs;                      // null when Cairo wrote none
  std::vector<pugi::xml_node> body;
};

// Paints with `paint` (user space = page pt) into a Cairo SVG surface and parses the result. Throws
// siv::Error naming `what` when Cairo fails or its output is not <svg> holding <defs> and one <g
// id="surface…">. (A page-filling path is drawn before `paint` and left out of `body`: it keeps Cairo's
// analysis of many small operations linear in their number.)
CairoSvg paint_cairo_svg(const PageSizePt& page, const std::function<void(cairo_t*)>& paint,
                         const std::string& what);

// Renames every id in `root` (defs and body, in document order), and every reference to one (url(#X),
// href="#X"), to PREFIX + N, N counting up from `next` in order of first appearance (Cairo numbers some ids
// from process-wide counters, so this also makes the bytes the same on every run). `next` is advanced, so
// several documents can share one prefix without collisions.
void rename_ids(const CairoSvg& svg, const std::string& prefix, int& next);

// An XML id (NCName) from a name: each run of characters other than ASCII letters and digits becomes one '-',
// none at either end; "skull/outline" -> "skull-outline". A name that gives no letter first is prefixed
// "layer-" ("3d view" -> "layer-3d-view"). Never holds '_' (generated defs ids use it).
std::string xml_id_slug(std::string_view name);

// Copies `elements` (from another document) into `parent` as one object with id `id`: the element itself,
// id set, when it is one element without an id; else a <g id="…"> holding them. Nothing when empty.
void append_object(pugi::xml_node parent, std::span<const pugi::xml_node> elements, const std::string& id);

// A new document: the XML declaration and the <svg> root, width and height in mm, viewBox in pt, with the
// xlink and inkscape namespaces. Returns the root.
pugi::xml_node begin_svg_document(pugi::xml_document& out, const Drawing& drawing);

// <g inkscape:groupmode="layer" id="ID" inkscape:label="LABEL"> appended to `parent`.
pugi::xml_node append_inkscape_layer(pugi::xml_node parent, const std::string& id, const std::string& label);

// Copies the children of Cairo's <defs> into `defs`.
void append_defs(pugi::xml_node defs, const CairoSvg& svg);

// The document's bytes: UTF-8, one element per line, no indentation.
std::vector<std::byte> save_svg(const pugi::xml_document& doc);

// The shortest decimal that reads back to `v`.
std::string svg_number(double v);

}  // namespace siv::render
