// The real clients are the judges: pdftoppm, rsvg-convert and Ghostscript rasterise our PDF, SVG, PS and EPS,
// and their pictures must agree with Cairo's own PNG of the same Drawing (stated mean and blurred maximum).
#include <catch2/catch.hpp>
#include <iostream>

#include "render/render.h"
#include "support/clients.h"
#include "support/phantom_drawings.h"
#include "support/raster_compare.h"

namespace {

using siv::render::Format;

struct Limits {
  double mean, blurred_max;
};

void check_against_cairo(const siv::Drawing& d, const std::string& name) {
  const auto dir = siv::test::render_scratch("clients_" + name);
  siv::render::RenderOptions o;
  o.png_dpi = 150;
  for (Format f : siv::render::all_formats())
    siv::render::write_drawing(d, dir / (name + "." + siv::render::format_name(f)), o);
  const auto cairo = siv::test::read_png(dir / (name + ".png"));
  REQUIRE(cairo.width == 300);
  REQUIRE(cairo.height == 225);
  struct Case {
    const char* client;
    siv::test::GreyImage image;
    Limits limits;
  };
  // Limits: the measured values (golden/README.md) with about 1.5x margin. What differs is antialiasing of
  // thin lines (gs fills every pixel a shape touches, so 0.4 pt hatching comes out darker) and poppler's
  // half-pixel shift of up-scaled images; rsvg draws through Cairo and is nearly identical.
  const Case cases[] = {
      {"pdftoppm", siv::test::rasterise_pdf(dir / (name + ".pdf"), 150, 300, 225), {2.5, 50}},
      {"rsvg-convert", siv::test::rasterise_svg(dir / (name + ".svg"), 300, 225), {0.3, 6}},
      {"gs (PS)", siv::test::rasterise_ps(dir / (name + ".ps"), 150, false), {3.0, 60}},
      {"gs (EPS)", siv::test::rasterise_ps(dir / (name + ".eps"), 150, true, d.width_mm * siv::kPtPerMm,
                                           d.height_mm * siv::kPtPerMm), {3.0, 60}},
  };
  for (const Case& c : cases) {
    const auto diff = siv::test::compare(c.image, cairo);
    std::cout << name << ": " << c.client << " vs Cairo PNG: " << siv::test::to_string(diff) << "\n";
    siv::test::write_png(dir / (name + "_" + std::string(c.client).substr(0, 2) + "_diff.png"),
                         siv::test::difference_image(c.image, cairo));
    INFO(name << " " << c.client << ": " << siv::test::to_string(diff));
    CHECK(diff.mean < c.limits.mean);
    CHECK(diff.blurred_max < c.limits.blurred_max);
  }
  siv::test::require_tool("qpdf");
  const auto q = siv::test::run_command("qpdf --check " + siv::test::quote(dir / (name + ".pdf")));
  INFO(q.output);
  CHECK(q.exit_code == 0);
}

}  // namespace

TEST_CASE("Clients agree with Cairo on the skull phantom, black on white", "[render][clients]") {
  check_against_cairo(siv::test::skull_phantom(siv::Polarity::BlackOnWhite), "skull_bw");
}

TEST_CASE("Clients agree with Cairo on the skull phantom, white on black", "[render][clients]") {
  check_against_cairo(siv::test::skull_phantom(siv::Polarity::WhiteOnBlack), "skull_wb");
}

TEST_CASE("Clients agree with Cairo on the sheet of hard strokes", "[render][clients]") {
  check_against_cairo(siv::test::stroke_sheet(), "sheet");
}
