// SVG: one Inkscape layer per Drawing layer, width and height in mm, one object per stroke and per dot with a
// stable id. Cairo 1.16 cannot name groups, so each layer's raster, marks (strokes and dots) and texts are
// painted into Cairo SVG documents of their own, parsed with pugixml (svg_pieces.h), and their elements moved
// into our document: defs merged (ids renamed per layer, "l3_1", …), the elements of the marks assigned to
// strokes and dots by the number of Cairo calls each made (paint_layer_marks), and wrapped in
// <g inkscape:groupmode="layer" inkscape:label="NAME">. Nothing here draws a mesh pattern (Cairo would
// rasterise the whole page).
#include <algorithm>
#include <numeric>
#include <set>
#include <string>

#include "core/error.h"
#include "render/formats.h"
#include "render/paint.h"
#include "render/svg_pieces.h"

namespace siv::render {
namespace {

// The ids of one layer's objects: SLUG-<i> for stroke i, SLUG-dot-<i> for dot i, SLUG-raster, SLUG-text-<i>
// (all texts: SLUG-texts). SLUG is the layer name as an XML id, made unique in the document.
struct LayerIds {
  std::string slug;
  std::string stroke(std::size_t i) const { return slug + "-" + std::to_string(i); }
  std::string dot(std::size_t i) const { return slug + "-dot-" + std::to_string(i); }
  std::string raster() const { return slug + "-raster"; }
  std::string text(std::size_t i) const { return slug + "-text-" + std::to_string(i); }
  std::string texts() const { return slug + "-texts"; }
};

// The first of SLUG, SLUG-2, SLUG-3, … none of whose object ids is taken (two layers "a/b" and "a-b", or
// "a" and "a/dot"); records the ids it takes. The layer groups' ids ("layerN") and the defs' ("lN_M") hold no
// '-', so they never collide with these.
LayerIds unique_ids(const Layer& layer, std::set<std::string>& taken) {
  const std::string base = xml_id_slug(layer.name);
  for (int k = 1;; ++k) {
    LayerIds ids{k == 1 ? base : base + "-" + std::to_string(k)};
    std::vector<std::string> all;
    for (std::size_t i = 0; i < layer.strokes.size(); ++i) all.push_back(ids.stroke(i));
    for (std::size_t i = 0; i < layer.dots.size(); ++i) all.push_back(ids.dot(i));
    all.push_back(ids.raster());
    all.push_back(ids.texts());
    for (std::size_t i = 0; i < layer.texts.size(); ++i) all.push_back(ids.text(i));
    if (std::none_of(all.begin(), all.end(), [&](const std::string& id) { return taken.count(id) > 0; })) {
      taken.insert(all.begin(), all.end());
      return ids;
    }
  }
}

// Cairo's elements of the marks, handed to strokes and dots in Drawing order by the count of calls each made.
void append_marks(pugi::xml_node layer_group, const CairoSvg& marks, const MarkCalls& calls,
                  const LayerIds& ids, const Layer& layer) {
  const auto total = static_cast<std::size_t>(std::accumulate(calls.strokes.begin(), calls.strokes.end(), 0) +
                                              std::accumulate(calls.dots.begin(), calls.dots.end(), 0));
  if (marks.body.size() != total)
    throw Error("SVG: layer '" + layer.name + "': Cairo wrote " + std::to_string(marks.body.size()) +
                " elements for " + std::to_string(total) + " fills and strokes (" +
                std::to_string(layer.strokes.size()) + " strokes, " + std::to_string(layer.dots.size()) +
                " dots); its SVG output is not as expected");
  std::span<const pugi::xml_node> rest(marks.body);
  for (std::size_t i = 0; i < calls.strokes.size(); ++i) {
    const auto n = static_cast<std::size_t>(calls.strokes[i]);
    append_object(layer_group, rest.first(n), ids.stroke(i));
    rest = rest.subspan(n);
  }
  for (std::size_t i = 0; i < calls.dots.size(); ++i) {
    const auto n = static_cast<std::size_t>(calls.dots[i]);
    append_object(layer_group, rest.first(n), ids.dot(i));
    rest = rest.subspan(n);
  }
}

}  // namespace

std::vector<std::byte> render_svg(const Drawing& d, const RenderOptions& o) {
  pugi::xml_document out;
  pugi::xml_node svg = begin_svg_document(out, d);
  pugi::xml_node defs = svg.append_child("defs");
  const PageSizePt page = page_size_pt(d);
  if (o.paint_paper) {
    const int g = static_cast<int>(255 * paper_grey(d.polarity));
    const std::string grey = std::to_string(g);
    pugi::xml_node rect = svg.append_child("rect");
    rect.append_attribute("id").set_value("paper");
    rect.append_attribute("x").set_value("0");
    rect.append_attribute("y").set_value("0");
    rect.append_attribute("width").set_value(svg_number(page.width).c_str());
    rect.append_attribute("height").set_value(svg_number(page.height).c_str());
    rect.append_attribute("style").set_value(
        ("fill:rgb(" + grey + "," + grey + "," + grey + ");stroke:none").c_str());
  }
  std::set<std::string> taken = {"paper"};
  for (std::size_t i = 0; i < d.layers.size(); ++i) {
    const Layer& layer = d.layers[i];
    const std::string what = "SVG: layer '" + layer.name + "'";
    const LayerIds ids = unique_ids(layer, taken);
    const std::string prefix = "l" + std::to_string(i + 1) + "_";  // l3_1, l3_2, ...
    int next = 1;
    pugi::xml_node group = append_inkscape_layer(svg, "layer" + std::to_string(i + 1), layer.name);

    if (layer.raster) {
      const CairoSvg raster = paint_cairo_svg(
          page, [&](cairo_t* cr) { paint_layer_raster(cr, d, i); }, what);
      rename_ids(raster, prefix, next);
      append_defs(defs, raster);
      append_object(group, raster.body, ids.raster());
    }
    MarkCalls calls;
    const CairoSvg marks = paint_cairo_svg(
        page, [&](cairo_t* cr) { calls = paint_layer_marks(cr, d, i, o); }, what);
    rename_ids(marks, prefix, next);
    append_defs(defs, marks);
    append_marks(group, marks, calls, ids, layer);
    if (!layer.texts.empty()) {
      const CairoSvg texts = paint_cairo_svg(
          page, [&](cairo_t* cr) { paint_layer_texts(cr, d, i); }, what);
      rename_ids(texts, prefix, next);
      append_defs(defs, texts);
      // One element per line of text, unless Cairo wrote nothing for some (an empty line): then one group.
      if (texts.body.size() == layer.texts.size()) {
        for (std::size_t t = 0; t < texts.body.size(); ++t)
          append_object(group, {&texts.body[t], 1}, ids.text(t));
      } else {
        append_object(group, texts.body, ids.texts());
      }
    }
  }
  if (!defs.first_child()) svg.remove_child(defs);
  return save_svg(out);
}

}  // namespace siv::render
