// Galleries: variations keep what the ray cast depends on and each changes the picture's parameters; the
// dispersion pick takes the most different first; the contact sheet places every cell with its caption; a
// placed drawing keeps its proportions.
#include "illustrate/gallery.h"

#include <catch2/catch.hpp>

#include "drawing/compose.h"

using namespace siv;

namespace {

Style two_label_style() {
  Style s;
  s.default_label = LabelStyle{};
  s.default_label->shading = ShadingLabelParams{};
  s.default_label->outline = OutlineLabelParams{};
  s.labels[2].copperplate = CopperplateParams{};
  s.labels[2].inherits_shading = s.labels[2].inherits_outline = true;
  s.labels[3].hatching = HatchingParams{};
  s.labels[3].stipple = StippleParams{};
  return s;
}

Drawing one_stroke_drawing() {
  Drawing d;
  d.width_mm = 100;
  d.height_mm = 50;
  d.page_from_image = Affine2::scale(0.5, 0.5);  // 200 x 100 px
  Layer l;
  l.name = "lines";
  Stroke s;
  s.nodes = {{{20, 20}, 1.0, 1.0}, {{180, 80}, 2.0, 0.5}};
  l.strokes.push_back(s);
  l.dots.push_back({{100, 50}, 0.8, 1.0});
  d.layers.push_back(l);
  return d;
}

}  // namespace

TEST_CASE("Style variations keep the ray cast's inputs and each changes something", "[gallery]") {
  const Style base = two_label_style();
  const std::vector<StyleVariant> v = style_variants(base, 3);
  REQUIRE(v.size() > 10);
  CHECK(v[0].caption == "as given");
  CHECK(v[0].style == base);
  bool copper = false, hatching = false, stipple = false;
  for (std::size_t i = 1; i < v.size(); ++i) {
    INFO(v[i].caption);
    CHECK(!(v[i].style == base));
    CHECK(v[i].style.gbuffer == base.gbuffer);
    CHECK(v[i].style.drawn_labels(3) == base.drawn_labels(3));
    copper = copper || v[i].caption.find("copper") != std::string::npos;
    hatching = hatching || v[i].caption.find("hatching") != std::string::npos;
    stipple = stipple || v[i].caption.find("stipple") != std::string::npos;
    CHECK(parse_style(style_to_json(v[i].style)) == v[i].style);  // every variation is a valid style
  }
  CHECK(copper);
  CHECK(hatching);
  CHECK(stipple);
  // A style with shading alone varies only the light and the shading.
  Style wash;
  wash.default_label = LabelStyle{};
  wash.default_label->shading = ShadingLabelParams{};
  for (const StyleVariant& x : style_variants(wash, 1))
    CHECK((x.caption.find("light") != std::string::npos || x.caption.find("shading") != std::string::npos ||
           x.caption == "as given"));
}

TEST_CASE("The dispersion pick takes the most different picture next", "[gallery]") {
  const std::vector<std::uint8_t> white(100, 255), almost(100, 250), black(100, 0), grey(100, 128);
  const auto picks = pick_most_different({white, almost, black, grey}, 3);
  CHECK(picks == std::vector<std::size_t>{0, 2, 3});  // black is farthest from white, then grey from both
  CHECK(pick_most_different({white, almost}, 5).size() == 2);
  CHECK_THROWS_AS(pick_most_different({white, std::vector<std::uint8_t>(3)}, 2), Error);
}

TEST_CASE("A placed drawing keeps its proportions and the sheet captions every cell", "[gallery]") {
  const Drawing cell = one_stroke_drawing();
  Drawing sheet;
  sheet.width_mm = sheet.height_mm = 200;
  sheet.page_from_image = Affine2{};  // 1 px = 1 mm
  place_drawing(sheet, cell, Affine2{0.5, 0, 0, 0.5, 10, 20}, "a: ");
  REQUIRE(sheet.layers.size() == 1);
  CHECK(sheet.layers[0].name == "a: lines");
  const Stroke& s = sheet.layers[0].strokes[0];
  // Cell px (20, 20) is cell mm (10, 10), on the sheet 10 + 0.5 * 10 = 15, 20 + 0.5 * 10 = 25.
  CHECK(s.nodes[0].p.x() == Approx(15));
  CHECK(s.nodes[0].p.y() == Approx(25));
  CHECK(s.nodes[1].width_pt == Approx(1.0));  // 2 pt at half size
  CHECK(sheet.layers[0].dots[0].radius_pt == Approx(0.4));
  CHECK_THROWS_AS(place_drawing(sheet, cell, Affine2{1, 0, 0, 2, 0, 0}, "b: "), Error);  // not uniform

  const Drawing grid = contact_sheet({cell, cell, cell, cell, cell}, {{"1. as given"}, {"2. x"}, {"3. y"}, {"4. z"}, {"5. w", "second line"}});
  validate(grid);
  int captions = 0, lines = 0;
  for (const Layer& l : grid.layers)
    if (!l.texts.empty()) ++captions, lines += static_cast<int>(l.texts.size());
  CHECK(captions == 5);
  CHECK(lines == 6);
  // 3 columns (ceil sqrt 5), 2 rows of 60 mm cells with 5 mm gaps and 10 mm margins.
  CHECK(grid.width_mm == Approx(2 * 10 + 3 * 60 + 2 * 5));
  CHECK(grid.height_mm > 2 * 10 + 2 * 30);
  // The dump keeps texts.
  CHECK(parse_drawing_dump(dump_drawing(grid)) == grid);
  Drawing bad = grid;
  bad.layers.back().texts[0].utf8 = "two\nlines";
  CHECK_THROWS_WITH(validate(bad), Catch::Contains("utf8"));
}
