// Golden files (golden/README.md): for fixed synthetic drawings, the Drawing dump (compared numerically), Cairo's
// PNG and the pdftoppm / rsvg-convert / gs rasters of the PDF / SVG / PS (compared by image difference).
// On failure the actual picture and a difference picture go to <build>/tests/render/scratch/golden_failures.
// SIV_UPDATE_GOLDEN=1 (tools/update_golden.sh) rewrites the golden files instead of comparing.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <functional>

#include "core/error.h"
#include "io/file_io.h"
#include "render/render.h"
#include "support/clients.h"
#include "support/phantom_drawings.h"
#include "support/raster_compare.h"

namespace {

const std::filesystem::path kGolden = SIV_GOLDEN_DIR;

bool updating() {
  const char* v = std::getenv("SIV_UPDATE_GOLDEN");
  return v && std::string(v) == "1";
}

std::filesystem::path failures_dir() {
  const auto dir = std::filesystem::path(SIV_RENDER_SCRATCH) / "golden_failures";
  std::filesystem::create_directories(dir);
  return dir;
}

void check_picture(const siv::test::GreyImage& actual, const std::string& file) {
  if (updating()) {
    siv::test::write_png(kGolden / file, actual);
    return;
  }
  INFO("golden file " << (kGolden / file).string() << " (regenerate with tools/update_golden.sh)");
  REQUIRE(std::filesystem::exists(kGolden / file));
  const auto golden = siv::test::read_png(kGolden / file);
  const bool same_size = golden.width == actual.width && golden.height == actual.height;
  siv::test::Difference diff;
  if (same_size) diff = siv::test::compare(actual, golden);
  const bool ok = same_size && diff.mean < 0.5 && diff.blurred_max < 8;
  if (!ok) {
    const auto dir = failures_dir();
    siv::test::write_png(dir / file, actual);
    if (same_size) siv::test::write_png(dir / ("diff_" + file), siv::test::difference_image(actual, golden));
  }
  INFO(file << ": " << siv::test::to_string(diff) << (ok ? "" : "; actual and diff written to " + failures_dir().string()));
  CHECK(same_size);
  CHECK(diff.mean < 0.5);
  CHECK(diff.blurred_max < 8);
}

// `tolerance`: of the numeric dump comparison (coordinates, widths, shades in their own units).
void check_golden(const siv::Drawing& d, const std::string& name, double tolerance = 1e-9) {
  const auto dir = siv::test::render_scratch("golden_" + name);
  // The dump, compared numerically (the text may differ in the last digits between compilers).
  const std::string dump = siv::dump_drawing(d);
  const auto dump_file = kGolden / (name + ".dump");
  if (updating()) {
    siv::write_file_atomic(dump_file, std::as_bytes(std::span(dump.data(), dump.size())));
  } else {
    REQUIRE(std::filesystem::exists(dump_file));
    const auto golden = siv::parse_drawing_dump(siv::read_text_file(dump_file), dump_file);
    const auto diff = siv::first_difference(d, golden, tolerance);
    if (diff) {
      const auto out = failures_dir() / (name + ".dump");
      siv::write_file_atomic(out, std::as_bytes(std::span(dump.data(), dump.size())));
    }
    INFO(name << ".dump: " << diff.value_or("same"));
    CHECK_FALSE(diff.has_value());
  }
  // The pictures: Cairo's PNG and the clients' rasters of the vector files, 150 dpi.
  siv::render::RenderOptions o;
  o.png_dpi = 150;
  for (auto f : siv::render::all_formats())
    if (f != siv::render::Format::Eps) siv::render::write_drawing(d, dir / (name + "." + siv::render::format_name(f)), o);
  const auto size = siv::render::png_size(d, 150);
  check_picture(siv::test::read_png(dir / (name + ".png")), name + ".png");
  check_picture(siv::test::rasterise_pdf(dir / (name + ".pdf"), 150, size.width, size.height), name + "_pdf.png");
  check_picture(siv::test::rasterise_svg(dir / (name + ".svg"), size.width, size.height), name + "_svg.png");
  check_picture(siv::test::rasterise_ps(dir / (name + ".ps"), 150, false), name + "_ps.png");
}

}  // namespace

TEST_CASE("Golden: skull phantom, black on white", "[render][golden]") {
  check_golden(siv::test::skull_phantom(siv::Polarity::BlackOnWhite), "skull_bw");
}

TEST_CASE("Golden: skull phantom, white on black", "[render][golden]") {
  check_golden(siv::test::skull_phantom(siv::Polarity::WhiteOnBlack), "skull_wb");
}

TEST_CASE("Golden: sheet of hard strokes", "[render][golden]") { check_golden(siv::test::stroke_sheet(), "sheet"); }

TEST_CASE("Golden: the illustration pipeline shades a torus and a ball", "[render][golden]") {
  // Ray casting, light and shading run in floating point; 1e-5 leaves room for another compiler's rounding.
  check_golden(siv::test::shaded_phantom_illustration(), "pipeline_torus", 1e-5);
}

TEST_CASE("Golden comparison notices a changed picture", "[render][golden]") {
  // Guards the metric itself: a stroke moved by 1 mm must fail the thresholds used above.
  auto moved = siv::test::skull_phantom();
  for (auto& n : moved.layers[2].strokes[0].nodes) n.p.x() += 5;
  for (auto& c : moved.layers[2].strokes[0].controls) c.x() += 5;
  const auto dir = siv::test::render_scratch("golden_guard");
  siv::render::RenderOptions o;
  o.png_dpi = 150;
  siv::render::write_drawing(siv::test::skull_phantom(), dir / "a.png", o);
  siv::render::write_drawing(moved, dir / "b.png", o);
  const auto diff = siv::test::compare(siv::test::read_png(dir / "a.png"), siv::test::read_png(dir / "b.png"));
  INFO(siv::test::to_string(diff));
  CHECK(diff.blurred_max >= 8);
}

TEST_CASE("Painting in bands on several threads gives the pixels of one painting, within one grey level", "[render][golden]") {
  // Strokes, dots, clipped rasters and both polarities; bands of uneven height (101 rows do not divide).
  for (const siv::Drawing& d : {siv::test::skull_phantom(siv::Polarity::BlackOnWhite), siv::test::skull_phantom(siv::Polarity::WhiteOnBlack),
                                siv::test::stroke_sheet(), siv::test::shaded_phantom_illustration()}) {
    siv::render::RenderOptions one, three;
    one.png_dpi = three.png_dpi = 101;
    three.raster_threads = 3;
    const auto a = siv::render::render_grey(d, one), b = siv::render::render_grey(d, three);
    REQUIRE(a.width == b.width);
    REQUIRE(a.height == b.height);
    int differ = 0, worst = 0;
    for (std::size_t i = 0; i < a.grey.size(); ++i) {
      const int e = std::abs(int(a.grey[i]) - int(b.grey[i]));
      differ += e != 0;
      worst = std::max(worst, e);
    }
    INFO(differ << " of " << a.grey.size() << " pixels differ, by up to " << worst);
    // Pixman samples a raster through the band's own matrix, so a few pixels round the other way.
    CHECK(worst <= 1);
    CHECK(differ <= static_cast<int>(a.grey.size() / 1000));
  }
  siv::render::RenderOptions bad;
  bad.raster_threads = 0;
  CHECK_THROWS_AS(siv::render::validate(bad), siv::InputError);
}
