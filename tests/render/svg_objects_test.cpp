// Issue 18, one object per stroke: every stroke and every dot is its own object in the SVG (a <path>, or a
// <g> of its shade pieces), with the id LAYER-SLUG-<i> / LAYER-SLUG-dot-<i> in Drawing order; in PDF every
// stroke piece and dot is its own fill or stroke. Inkscape (the editor people open the files in) counts the
// objects of every preset's SVG of the sample CT.
#include <catch2/catch.hpp>
#include <map>
#include <pugixml.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "core/error.h"
#include "io/file_io.h"
#include "render/render.h"
#include "render/stroke_geometry.h"
#include "support/clients.h"
#include "support/phantom_drawings.h"
#include "support/sample_ct_drawings.h"

namespace {

using siv::render::Format;

std::string as_text(const std::vector<std::byte>& b) {
  return std::string(reinterpret_cast<const char*>(b.data()), b.size());
}

// The test's own slug rule: runs of anything but ASCII letters and digits become '-'.
std::string slug(const std::string& name) {
  std::string s = std::regex_replace(name, std::regex("[^A-Za-z0-9]+"), "-");
  while (!s.empty() && s.front() == '-') s.erase(s.begin());
  while (!s.empty() && s.back() == '-') s.pop_back();
  return s;
}

// The number of Cairo calls a stroke makes: one per shade piece, one for a one-node stroke.
std::size_t pieces_of(const siv::Drawing& d, const siv::Stroke& s) {
  const siv::render::RenderOptions o;
  const auto chain = siv::render::stroke_segments(s, siv::page_pt_from_image(d), o.min_width_pt);
  if (s.nodes.size() == 1) return 1;
  return siv::render::shade_pieces(chain, o.shade_levels).size();
}

std::map<std::string, pugi::xml_node> layers_by_label(const pugi::xml_document& doc) {
  std::map<std::string, pugi::xml_node> out;
  for (pugi::xml_node g : doc.child("svg").children("g"))
    if (std::string(g.attribute("inkscape:groupmode").value()) == "layer")
      out[g.attribute("inkscape:label").value()] = g;
  return out;
}

// Every object of every layer: a single-piece stroke or a dot is one <path> with its id, a stroke of several
// shade pieces one <g> with its id holding exactly those pieces; in Drawing order.
void check_objects(const siv::Drawing& d) {
  const std::string svg = as_text(siv::render::render_drawing(d, Format::Svg));
  pugi::xml_document doc;
  REQUIRE(doc.load_string(svg.c_str()));
  const auto layers = layers_by_label(doc);
  REQUIRE(layers.size() == d.layers.size());
  std::size_t multi_piece = 0;
  for (const siv::Layer& layer : d.layers) {
    INFO("layer " << layer.name);
    REQUIRE(layers.count(layer.name) == 1);
    std::vector<pugi::xml_node> objects;
    for (pugi::xml_node n : layers.at(layer.name).children()) {
      const std::string id = n.attribute("id").value();
      if (id != slug(layer.name) + "-raster") objects.push_back(n);
    }
    REQUIRE(objects.size() == layer.strokes.size() + layer.dots.size());
    for (std::size_t i = 0; i < layer.strokes.size(); ++i) {
      const pugi::xml_node o = objects[i];
      INFO("stroke " << i);
      CHECK(std::string(o.attribute("id").value()) == slug(layer.name) + "-" + std::to_string(i));
      const std::size_t pieces = pieces_of(d, layer.strokes[i]);
      if (pieces == 1) {
        CHECK(std::string(o.name()) == "path");
      } else {
        ++multi_piece;
        CHECK(std::string(o.name()) == "g");
        CHECK(static_cast<std::size_t>(std::distance(o.children("path").begin(), o.children("path").end())) ==
              pieces);
        CHECK(o.first_child().attribute("id").empty());
      }
    }
    for (std::size_t i = 0; i < layer.dots.size(); ++i) {
      const pugi::xml_node o = objects[layer.strokes.size() + i];
      CHECK(std::string(o.name()) == "path");
      CHECK(std::string(o.attribute("id").value()) == slug(layer.name) + "-dot-" + std::to_string(i));
    }
  }
  CHECK(multi_piece > 0);  // the phantoms have strokes whose shade varies
}

// Cairo's fill ("f") and stroke ("S") operators in the PDF's content streams, uncompressed by qpdf.
std::size_t pdf_paint_operators(const std::filesystem::path& pdf) {
  const auto qdf = pdf.parent_path() / "qdf.pdf";
  siv::test::require_tool("qpdf");
  const auto r = siv::test::run_command("qpdf --qdf --object-streams=disable " + siv::test::quote(pdf) + " " +
                                        siv::test::quote(qdf));
  INFO(r.output);
  REQUIRE((r.exit_code == 0 || r.exit_code == 3));  // 3: warnings only
  std::istringstream in(as_text(siv::read_file(qdf)));
  std::size_t n = 0;
  bool in_stream = false;
  for (std::string line; std::getline(in, line);) {
    if (line == "stream")
      in_stream = true;
    else if (line == "endstream")
      in_stream = false;
    else if (in_stream) {
      std::istringstream tokens(line);
      for (std::string t; tokens >> t;) n += t == "f" || t == "S";
    }
  }
  return n;
}

}  // namespace

TEST_CASE("SVG: one object per stroke and dot, with ids in Drawing order", "[render][svg][objects]") {
  SECTION("skull phantom") {
    check_objects(siv::test::skull_phantom());
  }
  SECTION("stroke sheet") {
    check_objects(siv::test::stroke_sheet());
  }
}

TEST_CASE("SVG: ids are XML ids made from the layer names, unique, and the same on every run",
          "[render][svg][objects]") {
  siv::Drawing d = siv::test::stroke_sheet();
  REQUIRE(!d.layers.empty());
  siv::Layer copy = d.layers[0];
  d.layers.clear();
  for (const char* name : {"skull/outline", "skull-outline", "3d view", "skull/outline/dot"}) {
    copy.name = name;
    d.layers.push_back(copy);
  }
  d.layers.front().dots.push_back(
      {{10, 10}, 0.5, 1});  // skull-outline-dot-0, which layer 4's stroke 0 would be
  const std::string svg = as_text(siv::render::render_drawing(d, Format::Svg));
  CHECK(svg == as_text(siv::render::render_drawing(d, Format::Svg)));
  pugi::xml_document doc;
  REQUIRE(doc.load_string(svg.c_str()));
  std::set<std::string> ids;
  std::size_t n = 0;
  for (pugi::xpath_node x : doc.select_nodes("//*[@id]")) {
    ++n;
    ids.insert(x.node().attribute("id").value());
  }
  CHECK(ids.size() == n);  // unique
  CHECK(ids.count("skull-outline-0") == 1);
  CHECK(ids.count("skull-outline-2-0") == 1);  // the second layer whose name gives "skull-outline"
  CHECK(ids.count("layer-3d-view-0") == 1);    // an XML id starts with a letter
  CHECK(ids.count("skull-outline-dot-0") == 1);
  CHECK(ids.count("skull-outline-dot-2-0") == 1);  // so layer 4 is "skull-outline-dot-2"
  CHECK(ids.count("paper") == 1);
}

TEST_CASE("PDF paints every stroke piece and every dot on its own, in drawing order",
          "[render][pdf][objects]") {
  const auto dir = siv::test::render_scratch("pdf_objects");
  const siv::Drawing d = siv::test::skull_phantom();
  std::size_t calls = 1;  // the paper
  std::size_t strokes = 0;
  for (const siv::Layer& l : d.layers) {
    for (const siv::Stroke& s : l.strokes) calls += pieces_of(d, s);
    strokes += l.strokes.size();
    calls += l.dots.size();
  }
  siv::render::write_drawing(d, dir / "skull.pdf");
  CHECK(pdf_paint_operators(dir / "skull.pdf") == calls);
  CHECK(calls > strokes);  // pieces of varying shade are painted one by one too
}

// Inkscape 1.2 starts slowly (about 3 s): one run for all the presets' files. Its --query-all lists every
// object, "id,x,y,width,height", each file's root first (an id "svgN" that none of ours can have).
TEST_CASE("Inkscape lists one object per stroke and dot in every preset's SVG of the sample CT",
          "[render][svg][objects][inkscape]") {
  siv::test::require_tool("inkscape");
  const auto dir = siv::test::render_scratch("svg_presets");
  const std::vector<std::string> presets = siv::test::preset_names();
  REQUIRE(presets.size() >= 7);
  std::vector<siv::Drawing> drawings;
  std::string files;
  for (const std::string& p : presets) {
    drawings.push_back(siv::test::sample_ct_drawing(p, 128));
    siv::render::write_drawing(drawings.back(), dir / (p + ".svg"));
    files += " " + siv::test::quote(dir / (p + ".svg"));
  }
  const auto r = siv::test::run_command("inkscape --query-all" + files + " 2>/dev/null");
  REQUIRE(r.exit_code == 0);
  // Split the listing per file; count the objects by id in each.
  std::vector<std::map<std::string, std::size_t>> per_file;  // id pattern "SLUG-" / "SLUG-dot-" -> count
  std::istringstream in(r.output);
  const std::regex root_re("^svg[0-9]+,.*"), stroke_re("^([A-Za-z0-9-]+?)-([0-9]+),.*"),
      dot_re("^([A-Za-z0-9-]+?)-dot-([0-9]+),.*");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_match(line, root_re))
      per_file.emplace_back();
    else if (per_file.empty())
      continue;
    else if (std::regex_match(line, m, dot_re))
      ++per_file.back()[m[1].str() + " dots"];
    else if (std::regex_match(line, m, stroke_re))
      ++per_file.back()[m[1].str() + " strokes"];
  }
  REQUIRE(per_file.size() == presets.size());
  for (std::size_t f = 0; f < presets.size(); ++f) {
    std::size_t strokes = 0, dots = 0;
    for (const siv::Layer& l : drawings[f].layers) {
      INFO(presets[f] << ": layer " << l.name);
      CHECK(per_file[f][slug(l.name) + " strokes"] == l.strokes.size());
      CHECK(per_file[f][slug(l.name) + " dots"] == l.dots.size());
      strokes += l.strokes.size();
      dots += l.dots.size();
    }
    INFO(presets[f] << ": " << strokes << " strokes, " << dots << " dots");
    CHECK(strokes + dots > 10);
  }
}
