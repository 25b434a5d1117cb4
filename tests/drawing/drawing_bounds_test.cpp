// The ink box of a Drawing (exact Bézier extrema, widths, dots, rasters) and pages fitted to it.
#include "drawing/drawing_bounds.h"

#include <catch2/catch.hpp>

#include "core/error.h"

namespace {

siv::Drawing mm_drawing() {
  siv::Drawing d;
  d.width_mm = 100;
  d.height_mm = 80;
  d.page_from_image = siv::Affine2::scale(0.5, 0.5);  // image px -> mm
  return d;
}

}  // namespace

TEST_CASE("Ink bounds follow the curve, not its control polygon, grown by half the width", "[drawing][bounds]") {
  siv::Drawing d = mm_drawing();
  CHECK_FALSE(siv::ink_bounds_mm(d).has_value());
  siv::Stroke s;
  s.kind = siv::CurveKind::Bezier;
  // An arch from (20, 100) to (100, 100) px with controls at y = 20: its top is at y = 40 px (t = 1/2), 20 mm.
  s.nodes = {{{20, 100}, 72 / 25.4, 1}, {{100, 100}, 72 / 25.4, 1}};  // 1 mm wide: grown by 0.5 mm
  s.controls = {{20, 20}, {100, 20}};
  d.layers.push_back({"arch", {}, {s}, {}, {}});
  const auto box = siv::ink_bounds_mm(d);
  REQUIRE(box);
  CHECK(box->x0 == Approx(10 - 0.5));
  CHECK(box->x1 == Approx(50 + 0.5));
  CHECK(box->y0 == Approx(20 - 0.5));  // the curve's top, not the controls' (10 mm)
  CHECK(box->y1 == Approx(50 + 0.5));
  // A dot and a raster widen it.
  d.layers[0].dots.push_back({{180, 60}, 72 / 25.4, 1});  // radius 1 mm at (90, 30) mm
  siv::Raster r;
  r.width = 2;
  r.height = 2;
  r.shade = std::vector<float>(4, 0.5f);
  r.image_from_raster = siv::Affine2::translate(0, 140) * siv::Affine2::scale(10, 10);  // 20 x 20 px at y 140
  d.layers[0].raster = r;
  const auto wide = siv::ink_bounds_mm(d);
  REQUIRE(wide);
  CHECK(wide->x0 == Approx(0));
  CHECK(wide->x1 == Approx(91));
  CHECK(wide->y1 == Approx(80));
}

TEST_CASE("A fitted page is the ink plus the margin, or exactly the width asked", "[drawing][bounds]") {
  siv::Drawing d = mm_drawing();
  siv::Stroke s;
  s.nodes = {{{40, 40}, 0.15, 1}, {{120, 100}, 0.15, 1}};  // (20, 20) .. (60, 50) mm
  d.layers.push_back({"line", {}, {s}, {}, {}});
  const auto before = *siv::ink_bounds_mm(d);
  siv::Drawing fitted = d;
  siv::fit_page_to_ink(fitted, 3);
  CHECK(fitted.width_mm == Approx(before.width() + 6));
  CHECK(fitted.height_mm == Approx(before.height() + 6));
  const auto after = *siv::ink_bounds_mm(fitted);
  CHECK(after.x0 == Approx(3));
  CHECK(after.y0 == Approx(3));
  CHECK(after.width() == Approx(before.width()));  // moved, not scaled
  siv::Drawing column = d;
  siv::fit_page_to_ink(column, 3, 85.0);
  CHECK(column.width_mm == 85);
  const auto centred = *siv::ink_bounds_mm(column);
  CHECK(centred.x0 == Approx(85 - centred.x1));
  CHECK_THROWS_AS(siv::fit_page_to_ink(column, -1), siv::InputError);
  CHECK_THROWS_AS(siv::fit_page_to_ink(column, 3, std::nan("")), siv::InputError);
}
