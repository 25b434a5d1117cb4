// Every preset's ink (the sample CT) as the clients people open the files with draw it, against SIV's own PNG
// at 300 dpi (issue 18): mutool (MuPDF), rsvg-convert (librsvg), Inkscape and Ghostscript (the PS, with its fill
// adjust turned off by the file: ps_format.cpp) agree within 5 % on every preset. Poppler (pdftoppm: Evince,
// Okular) darkens thin marks by its own antialiasing, whatever the file says (`/SA false` changed nothing), and
// is held to a bound that says so (measured 2026-12-22 at 384 px): +0.1 % on the stipple, +1..3 % on
// default/outline/wash-hatching, +6..8 % on copperplate/engraving and +11 % on hatching.
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <string>

#include "render/render.h"
#include "support/clients.h"
#include "support/raster_compare.h"
#include "support/sample_ct_drawings.h"

namespace {

// Total ink of a grey picture: the sum of (1 - grey / 255) over its pixels.
double ink(const siv::test::GreyImage& image) {
  double sum = 0;
  for (std::uint8_t v : image.v) sum += 1.0 - v / 255.0;
  return sum;
}

siv::test::GreyImage read_any(const std::filesystem::path& path) { return siv::test::read_png(path); }

void run(const std::string& command) {
  const auto r = siv::test::run_command(command);
  INFO(command << "\n" << r.output);
  REQUIRE(r.exit_code == 0);
}

}  // namespace

TEST_CASE("Every preset's ink agrees across mutool, rsvg, Inkscape and Ghostscript within 5 %, poppler within 12 %", "[render][clients][sample_ct]") {
  for (const char* tool : {"pdftoppm", "mutool", "rsvg-convert", "gs", "inkscape"}) siv::test::require_tool(tool);
  const auto dir = siv::test::render_scratch("ink_fidelity");
  const auto q = [](const std::filesystem::path& p) { return siv::test::quote(p); };
  for (const std::string& preset : siv::test::preset_names()) {
    const siv::Drawing d = siv::test::sample_ct_drawing(preset, 384);
    siv::render::RenderOptions o;
    o.png_dpi = 300;
    const auto base = dir / preset;
    for (const char* ext : {".png", ".pdf", ".svg", ".ps"}) siv::render::write_drawing(d, base.string() + ext, o);
    const double own = ink(read_any(base.string() + ".png"));
    REQUIRE(own > 100);  // something is drawn
    run("pdftoppm -r 300 -gray -png -singlefile " + q(base.string() + ".pdf") + " " + q(base.string() + "_poppler"));
    run("mutool draw -q -r 300 -c gray -o " + q(base.string() + "_mutool.png") + " " + q(base.string() + ".pdf"));
    run("rsvg-convert --dpi-x 300 --dpi-y 300 -b white -o " + q(base.string() + "_rsvg.png") + " " +
        q(base.string() + ".svg"));
    run("gs -q -dSAFER -dBATCH -dNOPAUSE -sDEVICE=pnggray -r300 -dGraphicsAlphaBits=4 -dTextAlphaBits=4 -o " +
        q(base.string() + "_gs.png") + " " + q(base.string() + ".ps"));
    run("inkscape " + q(base.string() + ".svg") + " --export-type=png --export-dpi=300 --export-background=white "
        "--export-background-opacity=1 --export-filename=" + q(base.string() + "_inkscape.png") + " 2>/dev/null");
    struct Client {
      const char* name;
      const char* suffix;
      double bound;
    };
    for (const Client& c : {Client{"poppler", "_poppler.png", 0.12}, Client{"mutool", "_mutool.png", 0.05},
                            Client{"rsvg", "_rsvg.png", 0.05}, Client{"inkscape", "_inkscape.png", 0.05},
                            Client{"ghostscript", "_gs.png", 0.05}}) {
      const double theirs = ink(read_any(base.string() + c.suffix));
      const double ratio = theirs / own;
      std::cout << preset << ": " << c.name << " ink / SIV PNG ink = " << ratio << "\n";
      INFO(preset << ": " << c.name << " ink " << theirs << " against " << own);
      CHECK(std::abs(ratio - 1) <= c.bound);
    }
  }
}
