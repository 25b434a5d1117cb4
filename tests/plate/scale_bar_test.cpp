// The scale bar: round lengths, and its ink exactly the stated length times the page scale (issue 23: within
// 0.1 %), measured on the Drawing's geometry and in Cairo's picture of it.
#include "plate/scale_bar.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "drawing/drawing_bounds.h"
#include "render/render.h"
#include "render/text_face.h"

using namespace siv;

TEST_CASE("Scale lengths are 1, 2 or 5 x 10^n mm, the nearest in ratio", "[plate][scale_bar]") {
  CHECK(round_scale_length_mm(1) == 1);
  CHECK(round_scale_length_mm(1.3) == 1);
  CHECK(round_scale_length_mm(1.5) == 2);
  CHECK(round_scale_length_mm(3.3) == 5);   // 3.3/2 = 1.65 > 5/3.3 = 1.52
  CHECK(round_scale_length_mm(3.1) == 2);   // 3.1/2 = 1.55 < 5/3.1 = 1.61
  CHECK(round_scale_length_mm(7.0) == 5);   // 7/5 = 1.4 < 10/7 = 1.43
  CHECK(round_scale_length_mm(7.2) == 10);  // 7.2/5 = 1.44 > 10/7.2 = 1.39
  CHECK(round_scale_length_mm(27.6) == 20);
  CHECK(round_scale_length_mm(0.04) == Approx(0.05));
  CHECK(round_scale_length_mm(380) == 500);
  for (double t = 0.011; t < 5000; t *= 1.37) {
    const double l = round_scale_length_mm(t);
    const double mantissa = l / std::pow(10.0, std::floor(std::log10(l) + 1e-9));
    INFO(t << " -> " << l);
    CHECK((std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 5) < 1e-9));
    CHECK(std::max(l / t, t / l) <=
          std::sqrt(5.0 / 2.0) + 1e-9);  // never further than halfway (in ratio) to the next
  }
  CHECK_THROWS(round_scale_length_mm(0));
  CHECK_THROWS(round_scale_length_mm(NAN));
  CHECK(scale_length_text(10) == "10 mm");
  CHECK(scale_length_text(0.5) == "0.5 mm");
}

TEST_CASE("The scale bar's ink is its length times the scale, on the geometry and in the picture",
          "[plate][scale_bar]") {
  for (const double scale : {0.2272, 0.5, 1.37}) {
    Drawing d;
    d.width_mm = 63.5, d.height_mm = 12.7;  // whole pixels at 2400 dpi
    d.page_from_image = Affine2{};
    Layer layer;
    layer.name = "annotation";
    const double length = round_scale_length_mm(0.2 * 120);  // a fifth of a 120 mm view: 20 mm
    const ScaleBarPlacement bar = add_scale_bar(layer, length, scale, {3, 6}, {}, render::measure_text);
    d.layers.push_back(layer);
    CHECK(bar.length_mm == 20);
    CHECK(bar.page_length_mm == Approx(20 * scale).epsilon(1e-12));
    // The Drawing's ink (the bar's stroke alone: a layer without its text).
    Drawing only_bar = d;
    only_bar.layers[0].texts.clear();
    const std::optional<PageBox> ink = ink_bounds_mm(only_bar);
    REQUIRE(ink);
    INFO("scale " << scale << ": ink " << ink->width() << " mm for " << bar.page_length_mm << " mm");
    CHECK(std::abs(ink->width() - bar.page_length_mm) <= 1e-3 * bar.page_length_mm);
    // Cairo's picture at 2400 dpi: the ink summed along the bar's centre row is its length in px.
    render::RenderOptions o;
    o.png_dpi = 2400;
    const render::GreyImage img = render::render_grey(only_bar, o);
    const double px_per_mm = 2400 / 25.4;
    const int row = static_cast<int>(std::floor(6 * px_per_mm));
    double ink_px = 0;
    for (int x = 0; x < img.width; ++x)
      ink_px += (255 - img.grey[static_cast<std::size_t>(row) * img.width + x]) / 255.0;
    const double measured_mm = ink_px / px_per_mm;
    INFO("picture: " << measured_mm << " mm");
    CHECK(std::abs(measured_mm - bar.page_length_mm) <= 1e-3 * bar.page_length_mm);
    // The text sits beside the bar, clear of it.
    CHECK(bar.text.x0 >= bar.bar.x1 + 1);
    CHECK(d.layers[0].texts.at(0).utf8 == "20 mm");
  }
}
