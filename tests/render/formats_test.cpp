// Each format's file on its own: PNG size and pHYs, reproducible PDF/PS/SVG bytes, qpdf --check, SVG layers and
// mm units, EPS bounding box (against Ghostscript's bbox device), no raster fallback, atomic writing, errors.
#include <catch2/catch.hpp>
#include <regex>
#include <set>
#include <string>

#include "core/error.h"
#include "io/file_io.h"
#include "render/render.h"
#include "support/clients.h"
#include "support/phantom_drawings.h"
#include "support/raster_compare.h"

namespace {

using siv::render::Format;
using siv::render::RenderOptions;

std::string as_text(const std::vector<std::byte>& b) { return std::string(reinterpret_cast<const char*>(b.data()), b.size()); }

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

RenderOptions options_150() {
  RenderOptions o;
  o.png_dpi = 150;
  return o;
}

}  // namespace

TEST_CASE("PNG has the page's pixel size, 8-bit grey and its DPI in pHYs", "[render][png]") {
  const auto dir = siv::test::render_scratch("png_phys");
  const auto d = siv::test::skull_phantom();
  siv::render::write_drawing(d, dir / "skull.png", options_150());
  const auto img = siv::test::read_png(dir / "skull.png");
  CHECK(img.width == 300);
  CHECK(img.height == 225);
  const auto phys = siv::test::read_png_phys(dir / "skull.png");
  CHECK(phys.first == 5906);  // 150 / 0.0254 pixels per metre
  CHECK(phys.second == 5906);
  const auto bytes = siv::read_file(dir / "skull.png");
  CHECK(static_cast<int>(bytes[25]) == 0);  // IHDR colour type 0: greyscale
  CHECK(siv::render::render_drawing(d, Format::Png, options_150()) == bytes);  // the same pixels, the same bytes
}

TEST_CASE("A page that is not a whole number of pixels keeps paper in its last column and row", "[render][png]") {
  for (const siv::Polarity polarity : {siv::Polarity::BlackOnWhite, siv::Polarity::WhiteOnBlack}) {
    siv::Drawing d;
    d.width_mm = 10.1;  // 59.65 px at 150 dpi: 60 px, the last one 65 % page
    d.height_mm = 7.7;  // 45.47 px: 45 px
    d.polarity = polarity;
    const siv::render::GreyImage g = siv::render::render_grey(d, options_150());
    REQUIRE(g.width == 60);
    const std::uint8_t paper = polarity == siv::Polarity::BlackOnWhite ? 255 : 0;
    for (int y = 0; y < g.height; ++y) {
      CHECK(g.grey[static_cast<std::size_t>(y) * 60 + 59] == paper);
      CHECK(g.grey[static_cast<std::size_t>(y) * 60] == paper);
    }
  }
}

TEST_CASE("White-on-black is the exact inverse of black-on-white", "[render][png]") {
  const auto dir = siv::test::render_scratch("polarity");
  siv::render::write_drawing(siv::test::skull_phantom(siv::Polarity::BlackOnWhite), dir / "bw.png", options_150());
  siv::render::write_drawing(siv::test::skull_phantom(siv::Polarity::WhiteOnBlack), dir / "wb.png", options_150());
  const auto bw = siv::test::read_png(dir / "bw.png");
  auto wb = siv::test::read_png(dir / "wb.png");
  for (auto& v : wb.v) v = static_cast<std::uint8_t>(255 - v);
  const auto diff = siv::test::compare(bw, wb);
  INFO(siv::test::to_string(diff));
  CHECK(diff.mean < 0.5);  // rounding of the two grey conversions and of antialiasing
  CHECK(diff.max <= 2);
  // The paper really is black: the page corner.
  CHECK(siv::test::read_png(dir / "wb.png").at(0, 0) == 0);
  CHECK(bw.at(0, 0) == 255);
}

TEST_CASE("PDF bytes are identical across runs and qpdf --check passes", "[render][pdf]") {
  const auto dir = siv::test::render_scratch("pdf_repeat");
  const auto d = siv::test::skull_phantom();
  const auto a = siv::render::render_drawing(d, Format::Pdf);
  const auto b = siv::render::render_drawing(d, Format::Pdf);
  CHECK(a == b);
  const std::string text = as_text(a);
  CHECK(text.find("/CreationDate (D:200001010000Z)") != std::string::npos);
  CHECK(text.find("/MediaBox [ 0 0 144 108 ]") != std::string::npos);
  CHECK(count(text, "/Subtype /Image") == 1);  // the raster, embedded once
  CHECK(text.find("/Interpolate true") != std::string::npos);
  siv::render::write_drawing(d, dir / "skull.pdf");
  siv::test::require_tool("qpdf");
  const auto check = siv::test::run_command("qpdf --check " + siv::test::quote(dir / "skull.pdf"));
  INFO(check.output);
  CHECK(check.exit_code == 0);
}

TEST_CASE("SVG has one named Inkscape layer per Drawing layer, mm units and unique ids", "[render][svg]") {
  auto d = siv::test::skull_phantom();
  d.layers.push_back({"empty & <odd> \"name\"", {}, {}, {}, {}});
  const std::string svg = as_text(siv::render::render_drawing(d, Format::Svg));
  CHECK(svg.find("width=\"50.8mm\" height=\"38.1mm\" viewBox=\"0 0 144 108") != std::string::npos);
  // (an empty layer is written <g ... />)
  const std::regex layer_re("<g inkscape:groupmode=\"layer\" id=\"layer[0-9]+\" inkscape:label=\"([^\"]*)\" ?/?>");
  std::vector<std::string> labels;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), layer_re); it != std::sregex_iterator(); ++it)
    labels.push_back((*it)[1]);
  REQUIRE(labels.size() == d.layers.size());
  for (std::size_t i = 0; i + 1 < d.layers.size(); ++i) CHECK(labels[i] == d.layers[i].name);
  CHECK(labels.back() == "empty &amp; &lt;odd> &quot;name&quot;");  // pugixml: '>' needs no escape in attributes
  // Every id unique; every reference resolves.
  std::set<std::string> ids;
  const std::regex id_re("id=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), id_re); it != std::sregex_iterator(); ++it) {
    INFO((*it)[1]);
    CHECK(ids.insert((*it)[1]).second);
  }
  const std::regex ref_re("(?:url\\(#|href=\"#)([^\")]+)");
  std::size_t refs = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), ref_re); it != std::sregex_iterator(); ++it, ++refs) {
    INFO((*it)[1]);
    CHECK(ids.count((*it)[1]) == 1);
  }
  CHECK(refs >= 3);  // the raster's two clips and its image
  CHECK(count(svg, "<image") == 1);  // no page-wide raster fallback: the only image is the shading raster
  CHECK(svg.find("stroke-linecap:round") != std::string::npos);  // constant-width strokes stay strokes
  CHECK(std::regex_search(svg, std::regex("stroke-width:0\\.6[^;]*;[^>]*d=\"M [-0-9. ]+ C ")));  // and Béziers
  CHECK(siv::render::render_drawing(d, Format::Svg) == siv::render::render_drawing(d, Format::Svg));
}

TEST_CASE("PS bytes are identical across runs, with no raster fallback", "[render][ps]") {
  const auto d = siv::test::skull_phantom();
  const auto a = siv::render::render_drawing(d, Format::Ps);
  CHECK(a == siv::render::render_drawing(d, Format::Ps));
  const std::string text = as_text(a);
  CHECK(text.rfind("%!PS-Adobe-3.0\n", 0) == 0);
  CHECK(text.find("%%CreationDate: Sat Jan  1 00:00:00 2000\n") != std::string::npos);
  CHECK(count(text, "/ImageType 1") == 1);  // only the shading raster: opaque greys never fall back to images
}

TEST_CASE("EPS bounding box is tight around the ink (the page only with black paper)", "[render][eps]") {
  const auto dir = siv::test::render_scratch("eps_bbox");
  siv::render::write_drawing(siv::test::skull_phantom(siv::Polarity::WhiteOnBlack), dir / "page.eps");
  const std::string page = as_text(siv::read_file(dir / "page.eps"));
  CHECK(page.rfind("%!PS-Adobe-3.0 EPSF-3.0\n", 0) == 0);
  CHECK(page.find("%%BoundingBox: 0 0 144 108\n%%HiResBoundingBox: 0.000 0.000 144.000 108.000\n") !=
        std::string::npos);
  // Black on white: the white paper is not painted, and both boxes are the ink's, within 1 pt of what
  // Ghostscript's bbox device measures.
  siv::render::write_drawing(siv::test::skull_phantom(), dir / "ink.eps");
  const std::string ink = as_text(siv::read_file(dir / "ink.eps"));
  std::smatch hi;
  REQUIRE(std::regex_search(ink, hi, std::regex("%%HiResBoundingBox: ([-0-9.]+) ([-0-9.]+) ([-0-9.]+) ([-0-9.]+)\n")));
  const auto gs_ink = siv::test::run_command("gs -q -dSAFER -dBATCH -dNOPAUSE -r720 -sDEVICE=bbox " + siv::test::quote(dir / "ink.eps"));
  std::smatch gi;
  INFO(gs_ink.output);
  REQUIRE(std::regex_search(gs_ink.output, gi, std::regex("%%HiResBoundingBox: ([-0-9.]+) ([-0-9.]+) ([-0-9.]+) ([-0-9.]+)")));
  for (int k = 1; k <= 4; ++k) CHECK(std::stod(hi[k]) == Approx(std::stod(gi[k])).margin(1.0));
  CHECK(std::stod(hi[3]) - std::stod(hi[1]) < 140);  // tighter than the 144 pt page

  // One dot of radius 5 pt centred at (40, 30) pt from the top-left: ink box [35, 45] x [73, 83] in PS (y up).
  siv::Drawing d;
  d.width_mm = 50.8;
  d.height_mm = 38.1;
  d.page_from_image = siv::Affine2::scale(25.4 / 72, 25.4 / 72);  // image px = pt
  d.layers.push_back({"dot", {}, {}, {{{40, 30}, 5, 1}}, {}});
  RenderOptions o;
  o.paint_paper = false;
  siv::render::write_drawing(d, dir / "dot.eps", o);
  const std::string dot = as_text(siv::read_file(dir / "dot.eps"));
  std::smatch m;
  REQUIRE(std::regex_search(dot, m, std::regex("%%BoundingBox: (-?[0-9]+) (-?[0-9]+) (-?[0-9]+) (-?[0-9]+)\n")));
  const int x0 = std::stoi(m[1]), y0 = std::stoi(m[2]), x1 = std::stoi(m[3]), y1 = std::stoi(m[4]);
  INFO(m[0]);
  CHECK(x0 == 35);
  CHECK(x1 == 45);
  CHECK(y0 == 73);
  CHECK(y1 == 83);
  // Ghostscript's own measure of the ink (at its bbox resolution) lies inside the declared box.
  siv::test::require_tool("gs");
  const auto gs = siv::test::run_command("gs -q -dSAFER -dBATCH -dNOPAUSE -sDEVICE=bbox " + siv::test::quote(dir / "dot.eps"));
  std::smatch g;
  INFO(gs.output);
  REQUIRE(std::regex_search(gs.output, g, std::regex("%%HiResBoundingBox: ([-0-9.]+) ([-0-9.]+) ([-0-9.]+) ([-0-9.]+)")));
  CHECK(std::stod(g[1]) >= x0 - 0.05);
  CHECK(std::stod(g[2]) >= y0 - 0.05);
  CHECK(std::stod(g[3]) <= x1 + 0.05);
  CHECK(std::stod(g[4]) <= y1 + 0.05);
  CHECK(std::stod(g[1]) == Approx(35).margin(0.5));
  CHECK(std::stod(g[3]) == Approx(45).margin(0.5));
}

TEST_CASE("Writing is atomic and errors are typed", "[render][errors]") {
  const auto dir = siv::test::render_scratch("errors");
  const auto d = siv::test::skull_phantom();
  CHECK_THROWS_AS(siv::render::write_drawing(d, dir / "missing" / "x.pdf"), siv::IoError);
  CHECK_THROWS_AS(siv::render::write_drawing(d, dir / "x.tiff"), siv::InputError);
  auto bad = d;
  bad.layers[1].strokes[0].nodes[0].width_pt = -1;
  CHECK_THROWS_AS(siv::render::write_drawing(bad, dir / "bad.pdf"), siv::InputError);
  RenderOptions o;
  o.shade_levels = 1;
  CHECK_THROWS_AS(siv::render::write_drawing(d, dir / "bad.svg", o), siv::InputError);
  o = {};
  o.png_dpi = 1e7;
  CHECK_THROWS_AS(siv::render::write_drawing(d, dir / "huge.png", o), siv::InputError);
  CHECK(std::filesystem::is_empty(dir));  // no partial or temporary file left behind
  siv::render::write_drawing(d, dir / "ok.PDF");
  CHECK(siv::test::list_dir_names(dir) == std::vector<std::string>{"ok.PDF"});
  CHECK(siv::render::format_from_name("EPS") == Format::Eps);
  CHECK_FALSE(siv::render::format_from_path("x").has_value());
}

TEST_CASE("An empty drawing writes every format", "[render][errors]") {
  siv::Drawing d;
  d.width_mm = 10;
  d.height_mm = 5;
  for (Format f : siv::render::all_formats()) {
    INFO(siv::render::format_name(f));
    CHECK_FALSE(siv::render::render_drawing(d, f).empty());
  }
}

TEST_CASE("A phantom round-trips through its dump to all five formats", "[render][roundtrip]") {
  const auto d = siv::test::skull_phantom();
  const auto back = siv::parse_drawing_dump(siv::dump_drawing(d));
  REQUIRE(back == d);
  for (Format f : siv::render::all_formats()) {
    INFO(siv::render::format_name(f));
    CHECK(siv::render::render_drawing(back, f, options_150()) == siv::render::render_drawing(d, f, options_150()));
  }
}
