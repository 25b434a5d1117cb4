// Plates made by the pipeline on a phantom with three segments, and by make_plate from synthetic panels: one
// scale across views (checked against the volume), every visible segment labelled from deep inside it, no
// leaders crossing and no texts overlapping over many random plates, and a golden file of a small plate.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/rng.h"
#include "drawing/drawing_bounds.h"
#include "illustrate/illustrate.h"
#include "plate/plate_pipeline.h"
#include "plate/plate_views.h"
#include "plate_test_support.h"

using namespace siv;
using Vec2 = Eigen::Vector2d;

namespace {

struct PhantomPlate {
  PlateResult result;
  std::vector<Camera> cameras;
  std::vector<GBuffers> buffers;  // copies, for checking the anchors
};

PhantomPlate phantom_plate(double width_mm, int size_px) {
  static const auto phantom = test::three_segment_phantom();
  const auto& [volume, seg] = phantom;
  const Style style = test::plate_test_style(size_px);
  const std::optional<WorldBox> box = drawn_world_box(seg, style.drawn_labels(seg.label_count));
  REQUIRE(box);
  PhantomPlate out;
  out.cameras = common_scale_cameras(*box, {ViewPreset::Anterior, ViewPreset::Left, ViewPreset::Superior},
                                     {size_px, 0.03});
  std::vector<PlateView> views;
  for (const Camera& c : out.cameras) {
    GBuffers g = cast_gbuffers(volume, seg, c, style);
    out.buffers.push_back(g);
    views.push_back({c, std::move(g)});
  }
  PlatePipelineParams params;
  params.plate.layout.width_mm = width_mm;
  out.result = plate_from_views(std::move(views), seg, style, params, estimate_text_metrics);
  return out;
}

// The ink box of the plate's layers named `name`, mm.
PageBox layer_ink(const Drawing& plate, const std::string& name) {
  Drawing d = plate;
  d.layers.clear();
  for (const Layer& l : plate.layers)
    if (l.name == name) d.layers.push_back(l);
  REQUIRE(d.layers.size() == 1);
  const std::optional<PageBox> b = ink_bounds_mm(d, 0);
  REQUIRE(b);
  return *b;
}

}  // namespace

TEST_CASE("The views share one scale: each segment's extent in every view is its size in the volume",
          "[plate][phantom]") {
  const PhantomPlate p = phantom_plate(175, 200);
  const Plate& plate = p.result.plate;
  for (const Camera& c : p.cameras) CHECK(mm_per_px(c) == Approx(p.result.world_mm_per_px).epsilon(1e-12));
  const double k = plate.layout.scale, px = p.result.world_mm_per_px;
  INFO(to_string(plate.layout) << ", " << px << " mm per px");
  // The block's extents, mm: x 24, y 16, z 24 (voxel faces). Anterior shows x by z, left y by z, superior x
  // by y.
  const double size[3] = {test::kBlockHi[0] - test::kBlockLo[0], test::kBlockHi[1] - test::kBlockLo[1],
                          test::kBlockHi[2] - test::kBlockLo[2]};
  const struct {
    const char* layer;
    double w, h;
  } expected[] = {{"A/block/shading", size[0], size[2]},
                  {"B/block/shading", size[1], size[2]},
                  {"C/block/shading", size[0], size[1]},
                  {"A/ball/shading", 14, 14},
                  {"B/ball/shading", 14, 14},
                  {"C/ball/shading", 14, 14}};
  // The silhouette (the shading's clip path) lies within a voxel's smoothing and a pixel of the shape's
  // faces.
  const double tolerance_mm = 0.6 + px;
  for (const auto& e : expected) {
    const PageBox b = layer_ink(plate.drawing, e.layer);
    INFO(e.layer << ": " << b.width() / k << " x " << b.height() / k << " mm in the world, expected " << e.w
                 << " x " << e.h);
    CHECK(std::abs(b.width() / k - e.w) <= tolerance_mm);
    CHECK(std::abs(b.height() / k - e.h) <= tolerance_mm);
  }
  // The same extent seen in two views: the block's height in A and B, its width in A and C.
  const PageBox a = layer_ink(plate.drawing, "A/block/shading"),
                b = layer_ink(plate.drawing, "B/block/shading"),
                c = layer_ink(plate.drawing, "C/block/shading");
  CHECK(std::abs(a.height() - b.height()) <= 2 * px * k);
  CHECK(std::abs(a.width() - c.width()) <= 2 * px * k);
  CHECK(plate.drawing.width_mm == 175);
}

TEST_CASE("Every visible segment is labelled from a point deep inside it, leaders and texts keep clear",
          "[plate][phantom]") {
  const PhantomPlate p = phantom_plate(120, 160);
  const PlateResult& r = p.result;
  REQUIRE(r.anchors.size() == 3);
  for (std::size_t v = 0; v < 3; ++v) {
    INFO("view " << v);
    CHECK(r.anchors[v].size() == 3);  // block, ball and rod show in every view
    for (const SegmentAnchor& a : r.anchors[v]) {
      const GBuffers& g = p.buffers[v];
      CHECK(g.segment(static_cast<int>(a.image_px.x()), static_cast<int>(a.image_px.y())) == a.segment);
      CHECK(a.depth_px >= 4);  // the smallest region, the rod, is about 14 px across here
    }
  }
  CHECK(r.plate.labels.size() == 9);
  CHECK_FALSE(first_plate_conflict(r.plate));
  // Texts: the panel letters, nine labels and the scale bar's, all in the annotation layer.
  const Layer& annotation = r.plate.drawing.layers.back();
  CHECK(annotation.name == "annotation");
  CHECK(annotation.texts.size() == 3 + 9 + 1);
  CHECK(annotation.texts[0].utf8 == "A");
  for (std::size_t i = 0; i + 1 < r.plate.drawing.layers.size(); ++i)
    CHECK(r.plate.drawing.layers[i].texts.empty());
}

TEST_CASE("Random plates: no two leaders cross and no text overlaps another or a figure", "[plate][labels]") {
  Pcg32 rng = derive_stream(23, 4);
  PlateParams params;
  const char* names[] = {"skull", "brain",      "mandible", "ventricle",
                         "orbit", "cerebellum", "C1",       "maxillary sinus"};
  int labels = 0, made = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // Panels in world mm: ellipses with labels anchored inside them.
    struct WorldPanel {
      double w, h, rx, ry;
      std::vector<PlateLabel> labels;
    };
    std::vector<WorldPanel> world;
    const int n = 1 + static_cast<int>(rng.next_u32() % 4);
    for (int i = 0; i < n; ++i) {
      WorldPanel wp;
      wp.w = rng.uniform(40, 200), wp.h = rng.uniform(40, 200);
      wp.rx = rng.uniform(8, 0.5 * wp.w - 2), wp.ry = rng.uniform(8, 0.5 * wp.h - 2);
      const Box figure{0.5 * wp.w - wp.rx, 0.5 * wp.h - wp.ry, 0.5 * wp.w + wp.rx, 0.5 * wp.h + wp.ry};
      const int m = static_cast<int>(rng.next_u32() % 7);
      for (int j = 0; j < m; ++j) {
        const double t = rng.uniform(0, 6.283), s = std::sqrt(rng.uniform(0, 0.9));
        const Vec2 a(0.5 * wp.w + s * wp.rx * std::cos(t), 0.5 * wp.h + s * wp.ry * std::sin(t));
        wp.labels.push_back({names[rng.next_u32() % 8], a, label_side(a, figure)});
      }
      labels += m;
      world.push_back(std::move(wp));
    }
    params.layout.width_mm = rng.uniform() < 0.5 ? 175 : 85;
    params.layout.columns = 0;
    // The scale, as plate_from_views chooses it: the largest at which the panels fit. The ellipse's ink is
    // 2 r at the scale plus its line width (0.8 pt).
    std::vector<PanelSize> sizes;
    const double line_mm = 0.8 / kPtPerMm;
    for (const WorldPanel& wp : world)
      sizes.push_back(panel_size(Vec2(2 * wp.rx, 2 * wp.ry), Vec2::Constant(line_mm + 2 * params.ink_pad_mm),
                                 wp.labels, params, estimate_text_metrics));
    INFO("trial " << trial);
    PlateLayout l;
    try {
      l = layout_plate(sizes, layout_params(params, estimate_text_metrics));
    } catch (const Error& e) {
      // Only when the labels alone are wider than the page.
      CHECK(std::string(e.what()).find("more than the") != std::string::npos);
      continue;
    }
    params.layout.columns = l.columns;
    // The panels drawn at that scale.
    std::vector<PlatePanel> panels;
    for (const WorldPanel& wp : world) {
      std::vector<PlateLabel> ls = wp.labels;
      for (PlateLabel& pl : ls) pl.anchor_mm *= l.scale;
      panels.push_back(test::ellipse_panel(wp.w * l.scale, wp.h * l.scale, 0.5 * wp.w * l.scale,
                                           0.5 * wp.h * l.scale, wp.rx * l.scale, wp.ry * l.scale, ls));
    }
    Plate plate;
    REQUIRE_NOTHROW(plate = make_plate(panels, l.scale, params, estimate_text_metrics));
    CHECK_FALSE(first_plate_conflict(plate));
    CHECK(plate.drawing.width_mm == params.layout.width_mm);
    ++made;
  }
  CHECK(made > 250);
  CHECK(labels > 800);
}

TEST_CASE("Golden: a small plate of two panels, its canonical dump", "[plate][golden]") {
  PlateParams params;
  params.layout.width_mm = 120;
  const std::vector<PlatePanel> panels = {
      test::ellipse_panel(40, 30, 20, 15, 16, 11,
                          {{"outer", {10, 12}, Side::Left}, {"inner", {24, 18}, Side::Right}}),
      test::ellipse_panel(30, 30, 15, 15, 11, 11,
                          {{"outer", {20, 9}, Side::Right}, {"core", {17, 19}, Side::Right}})};
  const Plate plate = make_plate(panels, 1.0, params, estimate_text_metrics);
  const std::string dump = dump_drawing(plate.drawing);
  const std::filesystem::path golden = std::filesystem::path(SIV_GOLDEN_DIR) / "plate" / "small_plate.dump";
  const char* update = std::getenv("SIV_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    std::filesystem::create_directories(golden.parent_path());
    std::ofstream(golden, std::ios::binary) << dump;
  }
  std::ifstream in(golden, std::ios::binary);
  INFO("golden " << golden.string() << " (regenerate with SIV_UPDATE_GOLDEN=1 after looking at it)");
  REQUIRE(in);
  std::stringstream text;
  text << in.rdbuf();
  const Drawing expected = parse_drawing_dump(text.str(), golden);
  const std::optional<std::string> diff = first_difference(plate.drawing, expected, 1e-9);
  if (diff) {
    const std::filesystem::path actual = test::plate_scratch("golden_failures") / "small_plate.dump";
    std::ofstream(actual, std::ios::binary) << dump;
    FAIL("the plate differs from the golden: " << *diff << " (actual: " << actual.string() << ")");
  }
  CHECK(plate.layout.columns == 2);
  CHECK(plate.labels.size() == 4);
}

TEST_CASE("Panels wider than the page are shrunk together: one scale, the scale bar true to it",
          "[plate][labels]") {
  PlateParams params;
  params.layout.width_mm = 85;
  params.layout.columns = 2;
  // Drawn at 1 page mm per world mm, 60 + 50 mm wide: too wide for 85 mm with labels.
  const std::vector<PlatePanel> panels = {
      test::ellipse_panel(64, 40, 32, 20, 30, 18, {{"outer", {12, 20}, Side::Left}}),
      test::ellipse_panel(54, 40, 27, 20, 25, 18, {{"inner", {40, 22}, Side::Right}})};
  const Plate plate = make_plate(panels, 1.0, params, estimate_text_metrics);
  INFO(to_string(plate.layout));
  CHECK(plate.layout.scale < 0.9);
  CHECK(plate.drawing.width_mm == 85);
  CHECK_FALSE(first_plate_conflict(plate));
  // The figures shrank by the plate's scale: panel A's ellipse (60 mm across its stroke's centre line) is now
  // 60 x scale across, plus its line width.
  Drawing a = plate.drawing;
  a.layers = {plate.drawing.layers[0]};
  REQUIRE(a.layers[0].name == "A/shape/outline");
  const std::optional<PageBox> ink = ink_bounds_mm(a, 0);
  REQUIRE(ink);
  const double line_mm = a.layers[0].strokes[0].nodes[0].width_pt / kPtPerMm;
  CHECK(ink->width() == Approx(60 * plate.layout.scale + line_mm).epsilon(1e-9));
  REQUIRE(plate.bar);
  CHECK(plate.bar->page_length_mm == Approx(plate.bar->length_mm * plate.layout.scale).epsilon(1e-12));
}
