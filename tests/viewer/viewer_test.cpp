// siv-viewer end to end under Xvfb (tests/viewer/CMakeLists.txt wraps these in xvfb-run): a scripted click on
// a phantom seeds the expected voxel, growing matches the core's count, a saved session's camera renders with
// `siv render --session` to the silhouette on screen, the sample CT's default view matches a golden picture,
// and bad scripts or a missing volume fail clearly. SIV_UPDATE_GOLDEN=1 rewrites golden/viewer/ instead.
#include <catch2/catch.hpp>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "io/file_io.h"
#include "io/seg_nrrd.h"
#include "io/volume_io.h"
#include "phantom/phantoms.h"
#include "segment/region_grow.h"
#include "support/raster_compare.h"
#include "viewer_support.h"

using namespace siv;
using namespace siv::test;

namespace {

// A torus about z (major 18 mm, minor 6 mm): from an oblique view its silhouette is a tilted ring.
std::filesystem::path write_torus(const std::filesystem::path& dir) {
  PhantomParams p;
  p.size = {65, 65, 33};
  p.spacing_mm = Eigen::Vector3d(1, 1, 2);
  const auto path = dir / "torus.nrrd";
  write_volume(make_phantom(Torus{}, p), path);
  return path;
}

std::optional<Index3> seed_in(const std::string& out) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(R"(seed \((\d+), (\d+), (\d+)\))"))) return std::nullopt;
  return Index3{std::stoll(m[1]), std::stoll(m[2]), std::stoll(m[3])};
}

long long grown_voxels(const std::string& out) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(R"(, (\d+) voxels)"))) return -1;
  return std::stoll(m[1]);
}

// Pixels brighter than `level` (screenshots: dark background) or darker (renderer buffers inverted).
struct Mask {
  int width = 0, height = 0;
  std::vector<bool> on;
  int count() const { return static_cast<int>(std::count(on.begin(), on.end(), true)); }
};
Mask mask_of(const test::GreyImage& g, int level, int rows) {
  Mask m{g.width, rows, std::vector<bool>(static_cast<std::size_t>(g.width * rows))};
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < g.width; ++x) m.on[static_cast<std::size_t>(y * g.width + x)] = g.at(x, y) > level;
  return m;
}

// Share of pixels in one mask but not the other, over the union.
double mismatch(const Mask& a, const Mask& b) {
  int both = 0, either = 0;
  for (std::size_t i = 0; i < a.on.size(); ++i) {
    both += a.on[i] && b.on[i];
    either += a.on[i] || b.on[i];
  }
  return either ? 1.0 - static_cast<double>(both) / either : 0;
}

}  // namespace

TEST_CASE("A scripted click on the phantom seeds the voxel under the pixel", "[viewer][gl][click]") {
  const auto dir = scratch("click");
  const auto ball = write_ball(dir);
  // Anterior view: the centre pixel's ray runs along +y through voxel column (32, *, 16); the ball's front
  // voxel is y = 32 - 20 = 12, the box's entry voxel y = 0.
  const Run r = viewer(dir, "load " + ball.string() + "\nsize 400 400\nview anterior\nclick 200 200\npick entry\nclick 200 200\n");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const auto first = seed_in(r.out);
  REQUIRE(first);
  CHECK(*first == Index3{32, 12, 16});
  const auto second = seed_in(r.out.substr(r.out.find("seed") + 4));
  REQUIRE(second);
  CHECK(*second == Index3{32, 0, 16});
}

TEST_CASE("Growing from a click gives the core's voxel count, saved in the .seg.nrrd", "[viewer][gl][grow]") {
  const auto dir = scratch("grow");
  const auto ball = write_ball(dir);
  const Run r = viewer(dir, "load " + ball.string() + "\nsize 400 400\nclick 200 200\ntolerance 100\ngrow-new ball\nlabel 2\n"
                            "save-seg " + (dir / "ball.seg.nrrd").string() + "\n");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const Volume v = read_volume(ball);
  GrowParams p;
  p.seed = {32, 12, 16};
  p.tolerance = 100;
  const Region core = grow_region(v, p);
  CHECK(grown_voxels(r.out) == core.voxel_count);
  const Segmentation seg = read_seg_nrrd(dir / "ball.seg.nrrd");
  REQUIRE(seg.segments.size() == 1);
  CHECK(seg.segments[0].name == "ball");
  CHECK(seg.segments[0].interest_label == 2);
  CHECK(segment_voxel_counts(seg).at(seg.segments[0].id) == core.voxel_count);
}

TEST_CASE("A saved session's camera renders with siv render to the silhouette on screen", "[viewer][gl][session]") {
  for (const std::string projection : {"orthographic", "perspective"}) {
    const auto dir = scratch("session_" + projection);
    const auto torus = write_torus(dir);
    // The torus tube at world (18, 0, 0) = voxel (50, 32, 16).
    const Run r = viewer(dir, "load " + torus.string() + "\nsize 360 300\nbox off\nprojection " + projection +
                                  "\nrotate x -55\nrotate y 25\nzoom 1.3\npan 15 -10\nseed 50 32 16\ntolerance 100\ngrow-new ring\n"
                                  "save-session " + (dir / "ring.session.json").string() + "\nscreenshot " + (dir / "screen.png").string() + "\n");
    INFO(projection << "\n" << r.out << r.err);
    REQUIRE(r.status == 0);
    const Run render = run(std::string(SIV_BINARY) + " render --session " + quoted(dir / "ring.session.json") + " -q -o " +
                               quoted(dir / "render.png") + " --dump-buffers " + quoted(dir / "buffers"),
                           dir);
    INFO(render.out << render.err);
    REQUIRE(render.status == 0);
    const auto screen = test::read_png(dir / "screen.png");
    const auto labels = test::read_png(dir / "buffers" / "labels.png");  // the G-buffer, a legend strip below
    REQUIRE(screen.width == 360);
    REQUIRE(screen.height == 300);
    REQUIRE(labels.width == 360);
    REQUIRE(labels.height >= 300);
    const Mask on_screen = mask_of(screen, 45, 300), rendered = mask_of(labels, 10, 300);
    INFO("screen " << on_screen.count() << " px, rendered " << rendered.count() << " px");
    CHECK(on_screen.count() > 3000);
    CHECK(std::abs(on_screen.count() - rendered.count()) < 0.08 * rendered.count());
    CHECK(mismatch(on_screen, rendered) < 0.1);
  }
}

TEST_CASE("The sample CT's default view is not blank and matches its golden picture", "[viewer][gl][golden]") {
  const auto dir = scratch("golden");
  const auto shot = dir / "sample_ct.png";
  const Run r = run(std::string(SIV_VIEWER_BINARY) + " " + quoted(SIV_SAMPLE_CT) + " --size 400x400 --screenshot " + quoted(shot), dir);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const auto full = test::read_png(shot);
  REQUIRE(full.width == 400);
  // Compared at half size (200 x 200 grey): small golden files, and antialiasing differences average out.
  test::GreyImage half{200, 200, std::vector<std::uint8_t>(200 * 200)};
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x)
      half.v[static_cast<std::size_t>(y * 200 + x)] = static_cast<std::uint8_t>(
          (full.at(2 * x, 2 * y) + full.at(2 * x + 1, 2 * y) + full.at(2 * x, 2 * y + 1) + full.at(2 * x + 1, 2 * y + 1) + 2) / 4);
  const Mask bright = mask_of(half, 60, 200);
  CHECK(bright.count() > 0.15 * 200 * 200);  // the skull fills a good part of the view
  const auto golden = std::filesystem::path(SIV_GOLDEN_DIR) / "viewer" / "sample_ct_default.png";
  const char* update = std::getenv("SIV_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    std::filesystem::create_directories(golden.parent_path());
    test::write_png(golden, half);
    return;
  }
  INFO("golden " << golden.string() << " (regenerate with SIV_UPDATE_GOLDEN=1)");
  REQUIRE(std::filesystem::exists(golden));
  const auto want = test::read_png(golden);
  const auto diff = test::compare(half, want);
  if (diff.mean >= 2 || diff.blurred_max >= 32) {
    test::write_png(dir / "actual.png", half);
    test::write_png(dir / "diff.png", test::difference_image(half, want));
  }
  INFO(test::to_string(diff) << "; actual and diff in " << dir.string());
  CHECK(diff.mean < 2);
  CHECK(diff.blurred_max < 32);
}

TEST_CASE("Bad script lines and a missing volume fail clearly with a non-zero exit", "[viewer][gl][errors]") {
  const auto dir = scratch("errors");
  const auto ball = write_ball(dir);
  Run r = viewer(dir, "load " + ball.string() + "\nzoom 2\nfly to the moon\n");
  CHECK(r.status == 2);
  CHECK(r.err.find("line 3") != std::string::npos);
  CHECK(r.err.find("unknown command \"fly\"") != std::string::npos);
  CHECK(r.out.find("opened") == std::string::npos);  // checked before anything ran
  r = viewer(dir, "load " + ball.string() + "\nclick 1 2 3\n");
  CHECK(r.status == 2);
  CHECK(r.err.find("line 2") != std::string::npos);
  r = viewer(dir, "load " + (dir / "no_such.nrrd").string() + "\n");
  CHECK(r.status == 2);
  CHECK(r.err.find("no_such.nrrd") != std::string::npos);
  r = run(std::string(SIV_VIEWER_BINARY) + " " + quoted(dir / "missing.nrrd") + " --screenshot " + quoted(dir / "x.png"), dir);
  CHECK(r.status != 0);
  CHECK(r.err.find("missing.nrrd") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "x.png"));
  r = viewer(dir, "load " + ball.string() + "\nsize 200 200\nclick 2 2\n");  // a corner: nothing there
  CHECK(r.status == 2);
  CHECK(r.err.find("found no voxel") != std::string::npos);
  r = viewer(dir, "load " + ball.string() + "\ngrow\n");  // no seed
  CHECK(r.status == 2);
  CHECK(r.err.find("pick a seed first") != std::string::npos);
}

TEST_CASE("Lighting shades the ball brighter towards the light, and lighting off leaves it flat", "[viewer][gl][golden]") {
  const auto dir = scratch("lighting");
  const auto ball = write_ball(dir);
  // The light sits above and left of the eye: the ball's upper-left quarter faces it, its lower-right
  // quarter faces away. Without lighting the two are mirror images of one flat disc.
  const Run r = viewer(dir, "load " + ball.string() + "\nsize 240 240\nbox off\nlighting off\nscreenshot " + (dir / "flat.png").string() +
                                "\nlighting on\nscreenshot " + (dir / "lit.png").string() + "\n");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const auto quarter_means = [](const test::GreyImage& g) {
    // The mean of the disc's pixels (brighter than the background) in the upper-left and lower-right quarters.
    double sum[2] = {0, 0};
    int n[2] = {0, 0};
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        if (g.at(x, y) <= 45) continue;
        const int q = x < g.width / 2 && y < g.height / 2 ? 0 : x >= g.width / 2 && y >= g.height / 2 ? 1 : -1;
        if (q < 0) continue;
        sum[q] += g.at(x, y);
        ++n[q];
      }
    return std::array<double, 3>{n[0] ? sum[0] / n[0] : 0, n[1] ? sum[1] / n[1] : 0, static_cast<double>(std::min(n[0], n[1]))};
  };
  const auto flat = quarter_means(test::read_png(dir / "flat.png"));
  const auto lit = quarter_means(test::read_png(dir / "lit.png"));
  INFO("flat: upper-left " << flat[0] << ", lower-right " << flat[1] << "; lit: " << lit[0] << ", " << lit[1]);
  REQUIRE(flat[2] > 1000);  // the disc is there in both
  REQUIRE(lit[2] > 1000);
  CHECK(std::abs(flat[0] - flat[1]) < 3);
  CHECK(lit[0] > lit[1] + 15);
  // A bad argument is refused before anything runs.
  const Run bad = viewer(dir, "load " + ball.string() + "\nlighting maybe\n");
  CHECK(bad.status == 2);
  CHECK(bad.err.find("expected on or off") != std::string::npos);
}

TEST_CASE("The walk-through on the sample CT: cut open, grow the skull, add the teeth, label, save, render", "[viewer][gl][session]") {
  // The issue's newcomer, scripted: a sagittal plane hides the patient's left half (the side +x points to),
  // the skull is grown from its inner vault on the cut side, truncated by the plane, the teeth (denser than
  // the bone window) are added from the outside, the segment labelled, and the session rendered.
  const auto dir = scratch("walk_through");
  const auto seg_path = dir / "head.seg.nrrd", session = dir / "head.session.json";
  const Run r = viewer(dir, "load " + std::string(SIV_SAMPLE_CT) +
                                "\nsize 800 800\nview anterior\nclip on\nclip-normal 1 0 0\nclip-offset 0\nrotate y 35\n"
                                "click 420 300\nrange 250 1500\ngrow-new skull\nrotate y -70\nclick 440 620\nrange 1200 3100\ngrow\n"
                                "label 3\nsave-seg " + seg_path.string() + "\nsave-session " + session.string() + "\n");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  std::vector<std::pair<long long, long long>> grows;  // (voxels grown, voxels changed) per grow
  const std::regex grow_line(R"(, (\d+) voxels in [-0-9.]+\.\.[-0-9.]+, (\d+) changed)");
  for (auto it = std::sregex_iterator(r.out.begin(), r.out.end(), grow_line); it != std::sregex_iterator(); ++it)
    grows.emplace_back(std::stoll((*it)[1]), std::stoll((*it)[2]));
  REQUIRE(grows.size() == 2);
  CHECK(grows[0].first > 100000);       // half a skull
  CHECK(grows[0].second == grows[0].first);
  CHECK(grows[1].second > 100);         // the teeth were not in the bone window's segment
  CHECK(grows[1].second < grows[1].first);  // and the grow met the skull

  const Segmentation seg = read_seg_nrrd(seg_path);
  REQUIRE(seg.segments.size() == 1);
  CHECK(seg.segments[0].name == "skull");
  CHECK(seg.segments[0].interest_label == 3);
  CHECK(segment_voxel_counts(seg).at(seg.segments[0].id) == grows[0].first + grows[1].second);
  // Nothing of the first grow lies on the hidden side: the plane (through the volume's centre) truncated it.
  const Eigen::Affine3d w = world_from_voxel(seg);
  const Eigen::Vector3d centre = w * (0.5 * Eigen::Vector3d(static_cast<double>(seg.labels.size().x - 1),
                                                            static_cast<double>(seg.labels.size().y - 1),
                                                            static_cast<double>(seg.labels.size().z - 1)));
  long long beyond = 0, near_side = 0;
  for (std::int64_t k = 0; k < seg.labels.size().z; ++k)
    for (std::int64_t j = 0; j < seg.labels.size().y; ++j)
      for (std::int64_t i = 0; i < seg.labels.size().x; ++i)
        if (seg.labels(i, j, k)) {
          const double x = (w * Eigen::Vector3d(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k))).x();
          beyond += x > centre.x() + 1;
          near_side += x < centre.x() - 20;
        }
  INFO(beyond << " voxels beyond the plane, " << near_side << " well inside the kept half");
  CHECK(beyond == 0);
  CHECK(near_side > 50000);

  const Run render = run(std::string(SIV_BINARY) + " render --session " + quoted(session) + " -o " + quoted(dir / "head.png"), dir);
  INFO(render.out << render.err);
  REQUIRE(render.status == 0);
  std::smatch m;
  const std::string said = render.out + render.err;
  REQUIRE(std::regex_search(said, m, std::regex(R"((\d+) of (\d+) pixels hit)")));
  CHECK(std::stod(m[1]) > 0.1 * std::stod(m[2]));
  const auto png = test::read_png(dir / "head.png");
  long long ink = 0;
  for (const std::uint8_t v : png.v) ink += v < 128;
  CHECK(ink > 1000);
}
