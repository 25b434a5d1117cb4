// siv-viewer on a DICOM folder (issue 22), under Xvfb: the sample CT written as a scanner writes it by
// tools/make_dicom_series.py (a CT series and a localizer beside it). A folder of two series is refused
// with their list; --series 2 opens the CT, and its picture is the NRRD's (same voxels, same LPS
// geometry); a session saved from it keeps the series and opens again to the same picture.
#include <catch2/catch.hpp>

#include <cstdlib>

#include "io/file_io.h"
#include "session/session.h"
#include "support/raster_compare.h"
#include "viewer_support.h"

using namespace siv;
using namespace siv::test;

namespace {

// Share of pixels brighter than `level` in one picture but not the other, over the union.
double mismatch(const GreyImage& a, const GreyImage& b, int level) {
  int both = 0, either = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const bool on_a = a.at(x, y) > level, on_b = b.at(x, y) > level;
      both += on_a && on_b;
      either += on_a || on_b;
    }
  return either ? 1.0 - static_cast<double>(both) / either : 0;
}

int bright_pixels(const GreyImage& g, int level) {
  int n = 0;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) n += g.at(x, y) > level;
  return n;
}

}  // namespace

TEST_CASE("The viewer opens a DICOM folder by its series, and sessions keep the series", "[viewer][gl][dicom]") {
  const auto dir = scratch("dicom");
  const auto folder = dir / "ct-dicom";
  const Run fixture = run("/usr/bin/python3 " + quoted(std::filesystem::path(SIV_SOURCE_DIR) / "tools/make_dicom_series.py") +
                              " sample " + quoted(SIV_SAMPLE_CT) + " " + quoted(folder),
                          dir);
  INFO(fixture.out << fixture.err);
  REQUIRE(fixture.status == 0);
  const std::string viewer_binary = SIV_VIEWER_BINARY;

  // Two series and no choice: refused with the list, nothing drawn.
  Run r = run(viewer_binary + " " + quoted(folder) + " --size 300x300 --screenshot " + quoted(dir / "none.png"), dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("--series") != std::string::npos);
  CHECK(r.err.find("Localizer") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "none.png"));

  // The CT series, and the NRRD it was written from, in the same view.
  const std::string script = "size 300 300\nview anterior\nsave-session " + (dir / "ct.session.json").string() +
                             "\nscreenshot " + (dir / "dicom.png").string() + "\n";
  r = viewer(dir, script, quoted(folder) + " --series 2");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("256 x 256 x 108 voxels") != std::string::npos);
  CHECK(r.out.find(" HU") != std::string::npos);
  r = viewer(dir, "size 300 300\nview anterior\nscreenshot " + (dir / "nrrd.png").string() + "\n", quoted(SIV_SAMPLE_CT));
  REQUIRE(r.status == 0);
  const GreyImage dicom = read_png(dir / "dicom.png"), nrrd = read_png(dir / "nrrd.png");
  REQUIRE(dicom.width == 300);
  REQUIRE(nrrd.width == 300);
  const int bright = bright_pixels(dicom, 60);
  INFO("bright pixels: " << bright << "; mismatch " << mismatch(dicom, nrrd, 60));
  CHECK(bright > 0.15 * 300 * 300);  // the skull fills a good part of the view, not a blank picture
  CHECK(mismatch(dicom, nrrd, 60) < 0.02);
  const auto diff = compare(dicom, nrrd);
  INFO(to_string(diff));
  CHECK(diff.mean < 2);

  // The saved session names the folder and the series, and opens to the same picture.
  const Session s = read_session(dir / "ct.session.json");
  CHECK(std::filesystem::equivalent(s.volume, folder));
  CHECK(s.series == "2");
  r = viewer(dir, "size 300 300\nview anterior\nscreenshot " + (dir / "again.png").string() + "\n",
             "--session " + quoted(dir / "ct.session.json"));
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const GreyImage again = read_png(dir / "again.png");
  CHECK(mismatch(again, dicom, 60) < 0.005);
}
