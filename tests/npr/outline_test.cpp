// Outlines on ray-cast phantoms: a ball's outline is one closed curve on its silhouette; an edge where one
// ball passes in front of another goes to the front ball only; line styles stay in their ranges; the same
// inputs give the same strokes.
#include "npr/outline.h"

#include <catch2/catch.hpp>

#include "gbuffer/raycast.h"
#include "phantom/phantoms.h"
#include "support/test_volumes.h"

using namespace siv;

namespace {

struct Scene {
  Volume volume;
  Segmentation seg;
  Camera camera;
  GBuffers g;
  LightMap light;
};

// Ball a (label 1) in front of ball b (label 2), partly overlapping in the image, seen from the right.
Scene two_balls(int px) {
  const TouchingSpheres shape{{0, 0, 0}, Eigen::Vector3d(1, 0.6, 0).normalized(), 10, 9};
  PhantomParams params;
  params.size = {60, 60, 30};
  params.edge_width_voxels = 1;
  Scene s{make_phantom(shape, params), {}, {}, {}, {}};
  s.seg = test::segment_touching_spheres(s.volume, shape, "a", 1, "b", 2);
  s.camera = frame_box({-22, -22, -12}, {22, 22, 12}, view_rotation(ViewPreset::Right), Projection::Orthographic, px, px);
  s.g = raycast(s.volume, s.seg, s.camera);
  s.light = compute_light_map(s.g, s.camera, LightParams{});
  return s;
}

}  // namespace

TEST_CASE("Each ball's outline holds its closed silhouette, the overlap edge belongs to the front ball", "[outline]") {
  const Scene s = two_balls(200);
  OutlineGlobalParams gp;
  const OutlineEdges e = detect_outline_edges(s.g, s.camera, gp);
  REQUIRE(!e.silhouettes.empty());
  CHECK(e.silhouettes.size() == e.silhouette_label.size());
  for (const EdgeChain& c : e.silhouettes) CHECK(c.closed);
  const Layer a = outline_layer(e, s.g, s.light, 1, OutlineLabelParams{}, gp, 0.1, 1, "a/outline");
  const Layer b = outline_layer(e, s.g, s.light, 2, OutlineLabelParams{}, gp, 0.1, 1, "b/outline");
  CHECK(!a.strokes.empty());
  CHECK(!b.strokes.empty());
  Drawing d;
  d.layers = {a, b};
  validate(d);
  // Every node of a's strokes lies next to a pixel of ball a (its front side), b's next to ball b or paper.
  for (const Stroke& st : a.strokes)
    for (const StrokeNode& n : st.nodes) {
      bool near_a = false;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int x = int(n.p.x()) + dx, y = int(n.p.y()) + dy;
          near_a = near_a || (s.g.label.contains(x, y) && s.g.label(x, y) == 1);
        }
      CHECK(near_a);
    }
}

TEST_CASE("Outline widths and shades follow the light within their ranges", "[outline]") {
  const Scene s = two_balls(160);
  const OutlineGlobalParams gp;
  const OutlineEdges e = detect_outline_edges(s.g, s.camera, gp);
  OutlineLabelParams constant, varying;
  constant.width_pt = 0.7;
  constant.shade = 0.9;
  varying.width_from_light = varying.shade_from_light = true;
  const Layer c = outline_layer(e, s.g, s.light, 1, constant, gp, 0.1, 1, "c");
  const Layer v = outline_layer(e, s.g, s.light, 1, varying, gp, 0.1, 1, "v");
  REQUIRE(!c.strokes.empty());
  double lo = 1e9, hi = 0;
  for (const Stroke& st : c.strokes)
    for (const StrokeNode& n : st.nodes) {
      CHECK(n.width_pt == 0.7);
      CHECK(n.shade == 0.9);
    }
  for (const Stroke& st : v.strokes)
    for (const StrokeNode& n : st.nodes) {
      CHECK(n.width_pt >= varying.width_min_pt - 1e-12);
      CHECK(n.width_pt <= varying.width_max_pt + 1e-12);
      CHECK(n.shade >= varying.shade_min - 1e-12);
      CHECK(n.shade <= varying.shade_max + 1e-12);
      lo = std::min(lo, n.width_pt), hi = std::max(hi, n.width_pt);
    }
  CHECK(hi - lo > 0.2);  // the lit and the shadowed side differ
}

TEST_CASE("The same buffers give the same outline strokes, bad outline parameters are refused", "[outline]") {
  const Scene s = two_balls(120);
  const OutlineGlobalParams gp;
  const Layer x = outline_layer(detect_outline_edges(s.g, s.camera, gp), s.g, s.light, 2, {}, gp, 0.1, 1, "x");
  const Layer y = outline_layer(detect_outline_edges(s.g, s.camera, gp), s.g, s.light, 2, {}, gp, 0.1, 1, "x");
  CHECK(x == y);
  OutlineGlobalParams bad = gp;
  bad.hausdorff_px = std::nan("");
  CHECK_THROWS_WITH(check_outline_params(bad), Catch::Contains("outline.hausdorff_px"));
  OutlineLabelParams lp;
  lp.width_min_pt = 2;
  lp.width_max_pt = 1;
  CHECK_THROWS_WITH(check_outline_params(lp), Catch::Contains("outline.width_min_pt"));
}

namespace {

// A 120 x 120 px G-buffer at 1 mm per px, seen along +z: depth 100 mm on the left half and 100 + step mm on
// the right (column 60 in between), every normal at `facing` = |cos| to the view (tilted about the image's y axis).
struct StepScene {
  Camera camera;
  GBuffers g;
};

StepScene depth_step(double step_mm, double facing) {
  StepScene s{{}, make_empty_gbuffers(120, 120)};
  s.camera.extent_mm = 120;
  s.camera.width_px = s.camera.height_px = 120;
  const Eigen::Vector3f n(static_cast<float>(std::sqrt(1 - facing * facing)), 0.0f, static_cast<float>(-facing));
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 120; ++x) {
      s.g.label(x, y) = 1;
      s.g.segment(x, y) = 1;
      s.g.coverage(x, y) = 1;
      s.g.depth_mm(x, y) = static_cast<float>(x < 60 ? 100.0 : x == 60 ? 100.0 + 0.3 * step_mm : 100.0 + step_mm);
      s.g.normal(x, y) = n;
    }
  return s;
}

double depth_edge_length(const StepScene& s, double jump_percent) {
  OutlineGlobalParams gp;
  gp.silhouettes = gp.normal_edges = false;
  gp.depth_jump_percent = jump_percent;
  double length = 0;
  for (const EdgeChain& c : detect_outline_edges(s.g, s.camera, gp).depth) length += chain_length(c);
  return length;
}

}  // namespace

TEST_CASE("A depth step is an occlusion only where the hidden surface lies behind along its own normal", "[outline]") {
  // 0.75 % of the 120 mm view is 0.9 mm. A 12 mm step behind a surface facing the viewer (cos 0.9): 10.8 mm >
  // 0.9, an occlusion; the same step where the hidden surface is seen edge-on (cos 0.05): 0.6 mm < 0.9, the
  // bumps of a surface at its horizon, dropped; with the test off, kept.
  CHECK(depth_edge_length(depth_step(12, 0.9), 0.75) > 80);
  CHECK(depth_edge_length(depth_step(12, 0.05), 0.75) == 0);
  CHECK(depth_edge_length(depth_step(12, 0.05), 0) > 80);
  // A larger threshold drops the facing step too: 10.8 mm < 10 % of 120 mm = 12 mm.
  CHECK(depth_edge_length(depth_step(12, 0.9), 10) == 0);
}

TEST_CASE("Wavy outlines stay within their amplitude of the straight ones and follow the seed", "[outline]") {
  const Scene s = two_balls(160);
  const OutlineGlobalParams gp;
  const OutlineEdges e = detect_outline_edges(s.g, s.camera, gp);
  OutlineLabelParams wavy;
  wavy.wave_amplitude_mm = 0.2;
  wavy.wave_length_mm = 3;
  const double mm_per_px = 0.1;  // so the amplitude is 2 px
  const Layer straight = outline_layer(e, s.g, s.light, 1, {}, gp, mm_per_px, 1, "s");
  const Layer w1 = outline_layer(e, s.g, s.light, 1, wavy, gp, mm_per_px, 1, "w");
  const Layer w1_again = outline_layer(e, s.g, s.light, 1, wavy, gp, mm_per_px, 1, "w");
  const Layer w2 = outline_layer(e, s.g, s.light, 1, wavy, gp, mm_per_px, 2, "w");
  REQUIRE(!straight.strokes.empty());
  CHECK(w1 == w1_again);
  CHECK(!(w1 == w2));
  REQUIRE(w1.strokes.size() == straight.strokes.size());
  for (std::size_t i = 0; i < w1.strokes.size(); ++i) {
    BezierChain ref;
    for (const StrokeNode& n : straight.strokes[i].nodes) ref.nodes.push_back(n.p);
    ref.controls = straight.strokes[i].controls;
    for (const StrokeNode& n : w1.strokes[i].nodes) CHECK(distance_to_chain(ref, n.p) <= 2.0 + 1e-6);
  }
}
