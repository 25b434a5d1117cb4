// Shade varying along a stroke shows no seams: the PDF rasterised by pdftoppm and the SVG by rsvg-convert at
// 4x and 8x zoom, sampled across the middle of the stroke. A seam (background showing between pieces)
// would be a dip towards the paper far larger than one quantisation step.
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>

#include "render/render.h"
#include "support/clients.h"
#include "support/phantom_drawings.h"
#include "support/raster_compare.h"

namespace {

using siv::render::Format;

// The largest jump between neighbouring pixels along rows within the middle band of the stroke, in the
// stroke's interior (away from the caps). A smooth ramp of 0..255 over ~900 px steps by < 3 levels.
int worst_jump(const siv::test::GreyImage& img, double zoom, double half_band_pt) {
  const double px_per_pt = zoom;  // rasterised at 72 * zoom dpi
  const int yc = static_cast<int>(std::lround(6.35 * 72 / 25.4 * px_per_pt));
  const int band = std::max(1, static_cast<int>(half_band_pt * px_per_pt));
  const int x0 = static_cast<int>(9 * 72 / 25.4 * px_per_pt), x1 = static_cast<int>(41.8 * 72 / 25.4 * px_per_pt);
  int worst = 0;
  for (int y = yc - band; y <= yc + band; ++y)
    for (int x = x0; x < x1; ++x) worst = std::max(worst, std::abs(int(img.at(x + 1, y)) - int(img.at(x, y))));
  return worst;
}

void check_no_seams(const siv::Drawing& d, const std::string& name, double half_band_pt) {
  const auto dir = siv::test::render_scratch("seams_" + name);
  siv::render::write_drawing(d, dir / (name + ".pdf"));
  siv::render::write_drawing(d, dir / (name + ".svg"));
  for (double zoom : {4.0, 8.0}) {
    const int w = static_cast<int>(std::lround(144 * zoom)), h = static_cast<int>(std::lround(36 * zoom));
    const auto pdf = siv::test::rasterise_pdf(dir / (name + ".pdf"), 72 * zoom, w, h);
    const auto svg = siv::test::rasterise_svg(dir / (name + ".svg"), w, h);
    siv::test::write_png(dir / (name + "_pdf_x" + std::to_string(int(zoom)) + ".png"), pdf);
    siv::test::write_png(dir / (name + "_svg_x" + std::to_string(int(zoom)) + ".png"), svg);
    const int jp = worst_jump(pdf, zoom, half_band_pt), js = worst_jump(svg, zoom, half_band_pt);
    std::cout << "seams " << name << " x" << zoom << ": largest step along the stroke pdftoppm " << jp
              << ", rsvg " << js << " grey levels\n";
    INFO(name << " at " << zoom << "x: pdftoppm " << jp << ", rsvg " << js);
    CHECK(jp <= 6);
    CHECK(js <= 6);
  }
}

}  // namespace

TEST_CASE("No seams in a constant-width stroke whose shade ramps", "[render][seams]") {
  check_no_seams(siv::test::shade_ramp(0, 1, 6, 6, true), "constant_width", 2);
}

TEST_CASE("No seams in a varying-width stroke whose shade ramps", "[render][seams]") {
  check_no_seams(siv::test::shade_ramp(1, 0.1, 5, 9, false), "varying_width", 2);
}

TEST_CASE("No seams in a white-on-black varying-width Bezier ramp", "[render][seams]") {
  auto d = siv::test::shade_ramp(0.2, 1, 8, 5, true);
  d.polarity = siv::Polarity::WhiteOnBlack;
  check_no_seams(d, "white_on_black", 2);
}
