// The Drawing model: transforms, invariants, the canonical dump and its parser, numeric comparison.
#include "drawing/drawing.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.h"

namespace {

using siv::Affine2;
using siv::CurveKind;
using siv::Drawing;

Drawing sample_drawing() {
  Drawing d;
  d.width_mm = 50.8;
  d.height_mm = 38.1;
  d.page_from_image = Affine2::translate(2.5, 1.25) * Affine2::scale(0.1, 0.1);
  d.polarity = siv::Polarity::WhiteOnBlack;
  siv::Layer shading;
  shading.name = "skull/shading";
  siv::Raster r;
  r.width = 3;
  r.height = 2;
  r.shade = std::vector<std::uint8_t>{0, 17, 255, 128, 64, 1};
  r.image_from_raster = Affine2::scale(100, 100);
  r.clip = siv::ClipPath{siv::FillRule::EvenOdd,
                         {{CurveKind::Polyline, {{0, 0}, {300, 0}, {150, 200}}},
                          {CurveKind::Bezier, {{10, 10}, {50, 0}, {90, 40}, {100, 100}}}}};
  shading.raster = r;
  d.layers.push_back(shading);
  siv::Layer outline;
  outline.name = "skull \"outer\"\\outline";
  siv::Stroke bez;
  bez.kind = CurveKind::Bezier;
  bez.nodes = {{{10, 20}, 1.5, 0.25}, {{100.125, 20}, 0.3, 1}, {{200, 180}, 2, 0.1}};
  bez.controls = {{40, -10}, {70, 50}, {150, 20}, {180, 1.0 / 3.0}};
  outline.strokes.push_back(bez);
  siv::Stroke poly;
  poly.nodes = {{{-0.0, 5}, 0.5, 0}, {{7, 8}, 0.5, 0.5}};
  outline.strokes.push_back(poly);
  outline.dots.push_back({{3, 4}, 0.75, 0.9});
  d.layers.push_back(outline);
  siv::Layer floats;
  floats.name = "float raster";
  siv::Raster fr;
  fr.width = 2;
  fr.height = 1;
  fr.shade = std::vector<float>{0.1f, 0.7f};
  fr.filter = siv::RasterFilter::Nearest;
  floats.raster = fr;
  d.layers.push_back(floats);
  return d;
}

std::string field_of_error(const Drawing& d) {
  try {
    siv::validate(d);
  } catch (const siv::InputError& e) {
    return e.field();
  }
  return "";
}

}  // namespace

TEST_CASE("Affine2 composes right to left and inverts", "[drawing]") {
  const Affine2 a{2, 0.5, -1, 3, 4, 5};
  const Affine2 b = Affine2::translate(1, -2) * Affine2::scale(3, 0.5);
  const Eigen::Vector2d p(0.7, -1.9);
  const Eigen::Vector2d ab = (a * b).apply(p), manual = a.apply(b.apply(p));
  CHECK(ab.x() == Approx(manual.x()));
  CHECK(ab.y() == Approx(manual.y()));
  const Eigen::Vector2d back = a.inverse().apply(a.apply(p));
  CHECK(back.x() == Approx(p.x()));
  CHECK(back.y() == Approx(p.y()));
  CHECK_THROWS_AS(Affine2::scale(0, 1).inverse(), siv::Error);
  CHECK(siv::to_string(Affine2{}) == "[1 0 0 1 0 0]");
}

TEST_CASE("page_pt_from_image maps image pixels to page points", "[drawing]") {
  Drawing d;
  d.page_from_image = Affine2::translate(10, 20) * Affine2::scale(0.5, 0.5);
  const auto p = siv::page_pt_from_image(d).apply({4, 6});
  CHECK(p.x() == Approx(12 * 72 / 25.4));
  CHECK(p.y() == Approx(23 * 72 / 25.4));
}

TEST_CASE("A valid drawing validates and summarises itself", "[drawing]") {
  const Drawing d = sample_drawing();
  CHECK_NOTHROW(siv::validate(d));
  CHECK(siv::to_string(d) == "Drawing 50.8 x 38.1 mm, 3 layers, 2 strokes, 1 dots, 2 rasters");
  CHECK(d.layers[0].raster->at(2, 0) == 1.0);
  CHECK(d.layers[2].raster->at(1, 0) == Approx(0.7));
}

TEST_CASE("validate names the offending field", "[drawing]") {
  Drawing d = sample_drawing();
  d.layers[1].strokes[0].nodes[1].width_pt = 0;
  CHECK(field_of_error(d) == "layers.1.strokes.0.nodes.1.width_pt");
  d = sample_drawing();
  d.layers[1].strokes[0].nodes[2].shade = 1.5;
  CHECK(field_of_error(d) == "layers.1.strokes.0.nodes.2.shade");
  d = sample_drawing();
  d.layers[1].strokes[0].controls.pop_back();
  CHECK(field_of_error(d) == "layers.1.strokes.0.controls");
  d = sample_drawing();
  d.layers[1].strokes[1].nodes[0].p.x() = std::nan("");
  CHECK(field_of_error(d) == "layers.1.strokes.1.nodes.0.p.x");
  d = sample_drawing();
  d.layers[0].raster->width = 4;
  CHECK(field_of_error(d) == "layers.0.raster.shade");
  d = sample_drawing();
  d.layers[0].raster->clip->subpaths[1].points.pop_back();
  CHECK(field_of_error(d) == "layers.0.raster.clip.subpaths.1");
  d = sample_drawing();
  d.layers[2].name.clear();
  CHECK(field_of_error(d) == "layers.2.name");
  d = sample_drawing();
  d.page_from_image = Affine2::scale(1, 0);
  CHECK(field_of_error(d) == "page_from_image");
  d = sample_drawing();
  d.layers[1].dots[0].radius_pt = -1;
  CHECK(field_of_error(d) == "layers.1.dots.0.radius_pt");
  d = sample_drawing();
  d.width_mm = 0;
  CHECK(field_of_error(d) == "width_mm");
}

TEST_CASE("The dump round-trips exactly and is canonical", "[drawing]") {
  const Drawing d = sample_drawing();
  const std::string text = siv::dump_drawing(d);
  const Drawing back = siv::parse_drawing_dump(text);
  CHECK(back == d);
  CHECK(siv::dump_drawing(back) == text);
  CHECK_FALSE(siv::first_difference(d, back, 0.0).has_value());
  // Stable formatting: shortest round-trip numbers, -0 written as 0, names quoted with escapes.
  CHECK(text.find("node 0 5 0.5 0\n") != std::string::npos);
  CHECK(text.find("node 100.125 20 0.3 1\n") != std::string::npos);
  CHECK(text.find("ctrl 150 20 180 0.3333333333333333\n") != std::string::npos);
  CHECK(text.find("layer \"skull \\\"outer\\\"\\\\outline\"\n") != std::string::npos);
  CHECK(text.find("row 0011ff\n") != std::string::npos);
  CHECK(text.find("raster 2 1 f32 nearest\n") != std::string::npos);
  CHECK(text.find("clip evenodd 2\n") != std::string::npos);
  CHECK(text.rfind("siv-drawing 1\npage 50.8 38.1\n", 0) == 0);
}

TEST_CASE("first_difference reports the first value beyond the tolerance", "[drawing]") {
  const Drawing a = sample_drawing();
  Drawing b = a;
  b.layers[1].strokes[0].nodes[1].p.y() += 1e-7;
  CHECK_FALSE(siv::first_difference(a, b, 1e-6).has_value());
  b.layers[1].strokes[0].nodes[1].p.y() += 1e-3;
  const auto diff = siv::first_difference(a, b, 1e-6);
  REQUIRE(diff.has_value());
  CHECK(diff->rfind("layers.1.strokes.0.nodes.1.p.y", 0) == 0);
  b = a;
  b.layers[1].dots.clear();
  REQUIRE(siv::first_difference(a, b, 1e-6).has_value());
  CHECK(siv::first_difference(a, b, 1e-6)->rfind("layers.1.dots", 0) == 0);
}

TEST_CASE("The dump parser rejects malformed input with the line number", "[drawing]") {
  const std::string good = siv::dump_drawing(sample_drawing());
  auto error_of = [](const std::string& text) -> std::string {
    try {
      siv::parse_drawing_dump(text, "x.dump");
    } catch (const siv::InputError& e) {
      return e.what();
    }
    return "";
  };
  CHECK(error_of("") .find("x.dump: line 0") == 0);
  CHECK(error_of("siv-drawing 2\n").find("line 1: unsupported dump version") != std::string::npos);
  std::string bad = good;
  bad.replace(bad.find("node 10 20 1.5 0.25"), 19, "node 10 20 abc 0.25");
  CHECK(error_of(bad).find("'abc' is not a number") != std::string::npos);
  bad = good;
  bad.replace(bad.find("end\n"), 4, "");
  CHECK(error_of(bad).find("unexpected end of the dump") != std::string::npos);
  bad = good;
  bad.replace(bad.find("row 0011ff"), 10, "row 0011fg");
  CHECK(error_of(bad).find("bad hex digit") != std::string::npos);
  bad = good;
  bad.replace(bad.find("node 10 20 1.5 0.25"), 19, "node 10 20 1.5 1.25");
  CHECK(error_of(bad).find("x.dump: layers.1.strokes.0.nodes.0.shade") == 0);
  bad = good + "dot 1 2 3 0.5\n";
  CHECK(error_of(bad).find("text after 'end'") != std::string::npos);
  bad = good;
  bad.replace(bad.find("layer \"float raster\""), 20, "layer \"float raster");
  CHECK(error_of(bad).find("unterminated quoted name") != std::string::npos);
  CHECK(error_of("siv-drawing 1\npage 1 1\npage_from_image 1 0 0 1 0 0\npolarity black-on-white\ndot 1 1 1 1\nend\n")
            .find("before the first layer") != std::string::npos);
}
