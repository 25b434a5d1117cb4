// The illustration pipeline on phantoms: the page layout keeps the image's aspect inside the margins, each
// drawn label gives one named, clipped shading layer, hidden labels give none, and the result is the same
// on every run.
#include "illustrate/illustrate.h"

#include <catch2/catch.hpp>

#include "phantom/phantoms.h"
#include "support/test_volumes.h"

using namespace siv;

namespace {

// Two touching balls: ball a (segment "left ball", label 1) and ball b ("right ball", label 2).
std::pair<Volume, Segmentation> two_balls() { return test::two_touching_balls(); }

Style shaded_style(int size_px) {
  Style s;
  s.page = {100, 60, 5, 150};
  s.gbuffer.size_px = size_px;
  s.default_label = LabelStyle{};
  s.default_label->shading = ShadingLabelParams{0.1};
  s.shading.shade_maximum = 0.8;
  return s;
}

}  // namespace

TEST_CASE("The G-buffer follows the drawing area's aspect and the image fits inside the margins", "[illustrate]") {
  Style s = shaded_style(400);
  const PixelExtent e = gbuffer_size(s);
  CHECK(e.width_px == 400);
  CHECK(e.height_px == 222);  // the drawing area is (100 - 10) x (60 - 10) mm: 400 * 50 / 90
  const Affine2 m = page_from_image(s, e.width_px, e.height_px);
  const Eigen::Vector2d top_left = m.apply({0, 0}), bottom_right = m.apply({double(e.width_px), double(e.height_px)});
  CHECK(top_left.x() >= 5 - 1e-9);
  CHECK(top_left.y() >= 5 - 1e-9);
  CHECK(bottom_right.x() <= 95 + 1e-9);
  CHECK(bottom_right.y() <= 55 + 1e-9);
  CHECK(0.5 * (top_left.x() + bottom_right.x()) == Approx(50));  // centred
  CHECK(0.5 * (top_left.y() + bottom_right.y()) == Approx(30));
  CHECK(m.xx == Approx(m.yy));  // square pixels
}

TEST_CASE("Each drawn label gets one shading layer named after its segments, clipped to its region", "[illustrate]") {
  const auto [volume, seg] = two_balls();
  const Style style = shaded_style(240);
  const Camera cam = default_camera(volume, seg, style, ViewPreset::Anterior);
  const Illustration ill = illustrate(volume, seg, cam, style);
  validate(ill.drawing);
  REQUIRE(ill.drawing.layers.size() == 2);
  CHECK(ill.drawing.layers[0].name == "left ball/shading");
  CHECK(ill.drawing.layers[1].name == "right ball/shading");
  for (const Layer& layer : ill.drawing.layers) {
    REQUIRE(layer.raster);
    CHECK(layer.raster->width == cam.width_px);
    CHECK(layer.raster->clip);
    CHECK(!layer.raster->clip->subpaths.empty());
  }
  REQUIRE(ill.techniques.size() == 2);
  // Ink follows the reversed light: darker where the light map is darker, never above the shade maximum.
  const Image<float>& ink = ill.techniques[0].ink;
  double darkest = 0;
  for (int y = 0; y < cam.height_px; ++y)
    for (int x = 0; x < cam.width_px; ++x) {
      if (ill.gbuffers.label(x, y) != 1) continue;
      CHECK(ink(x, y) <= 0.8f + 1e-6f);
      const double expected = 0.8 * std::clamp((1 - ill.light.blurred(x, y) - 0.1) / 0.9, 0.0, 1.0);
      CHECK(ink(x, y) == Approx(expected).margin(1e-5));
      darkest = std::max(darkest, static_cast<double>(ink(x, y)));
    }
  CHECK(darkest > 0.3);  // the side away from the light is shaded
  CHECK(page_from_image(style, cam.width_px, cam.height_px) == ill.drawing.page_from_image);
  CHECK(ill.drawing.width_mm == 100);
}

TEST_CASE("Labels that are not drawn leave no layer and let the other label show", "[illustrate]") {
  const auto [volume, seg] = two_balls();
  Style style = shaded_style(160);
  style.labels[1].draw = false;
  const Camera cam = default_camera(volume, seg, style, ViewPreset::Right);  // ball a in front of ball b
  const Illustration ill = illustrate(volume, seg, cam, style);
  REQUIRE(ill.drawing.layers.size() == 1);
  CHECK(ill.drawing.layers[0].name == "right ball/shading");
  CHECK(ill.gbuffers.label(80, 80) == 2);
  style.labels[2].draw = false;
  const Illustration none = illustrate(volume, seg, default_camera(volume, seg, style), style);
  CHECK(none.drawing.layers.empty());
  validate(none.drawing);
}

TEST_CASE("The light map's blur is set on the page, so it keeps its size in mm at any G-buffer size", "[illustrate]") {
  const auto [volume, seg] = two_balls();
  Style small = shaded_style(120), large = shaded_style(480);
  small.light_blur_sigma_mm = large.light_blur_sigma_mm = 1.0;
  const Illustration a = illustrate(volume, seg, default_camera(volume, seg, small), small);
  const Illustration b = illustrate(volume, seg, default_camera(volume, seg, large), large);
  // The same page point reads about the same blurred light at both sizes.
  double worst = 0;
  for (int y = 10; y < 60; y += 7)
    for (int x = 10; x < 120; x += 7) {
      if (a.gbuffers.label(x, y) == 0 || b.gbuffers.label(4 * x + 1, 4 * y + 1) == 0) continue;
      worst = std::max(worst, std::abs(double(a.light.blurred(x, y)) - double(b.light.blurred(4 * x + 1, 4 * y + 1))));
    }
  CHECK(worst < 0.08);
}

TEST_CASE("The same inputs give the same drawing", "[illustrate]") {
  const auto [volume, seg] = two_balls();
  const Style style = shaded_style(128);
  const Camera cam = default_camera(volume, seg, style, ViewPreset::Superior);
  CHECK(dump_drawing(illustrate(volume, seg, cam, style).drawing) == dump_drawing(illustrate(volume, seg, cam, style).drawing));
}
