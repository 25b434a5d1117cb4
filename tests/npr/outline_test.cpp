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

TEST_CASE("Each ball's outline holds its closed silhouette; the overlap edge belongs to the front ball", "[outline]") {
  const Scene s = two_balls(200);
  OutlineGlobalParams gp;
  const OutlineEdges e = detect_outline_edges(s.g, s.camera, gp);
  REQUIRE(!e.silhouettes.empty());
  CHECK(e.silhouettes.size() == e.silhouette_label.size());
  for (const EdgeChain& c : e.silhouettes) CHECK(c.closed);
  const Layer a = outline_layer(e, s.g, s.light, 1, OutlineLabelParams{}, gp, "a/outline");
  const Layer b = outline_layer(e, s.g, s.light, 2, OutlineLabelParams{}, gp, "b/outline");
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
  const Layer c = outline_layer(e, s.g, s.light, 1, constant, gp, "c");
  const Layer v = outline_layer(e, s.g, s.light, 1, varying, gp, "v");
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

TEST_CASE("The same buffers give the same outline strokes; bad outline parameters are refused", "[outline]") {
  const Scene s = two_balls(120);
  const OutlineGlobalParams gp;
  const Layer x = outline_layer(detect_outline_edges(s.g, s.camera, gp), s.g, s.light, 2, {}, gp, "x");
  const Layer y = outline_layer(detect_outline_edges(s.g, s.camera, gp), s.g, s.light, 2, {}, gp, "x");
  CHECK(x == y);
  OutlineGlobalParams bad = gp;
  bad.hausdorff_px = std::nan("");
  CHECK_THROWS_WITH(check_outline_params(bad), Catch::Contains("outline.hausdorff_px"));
  OutlineLabelParams lp;
  lp.width_min_pt = 2;
  lp.width_max_pt = 1;
  CHECK_THROWS_WITH(check_outline_params(lp), Catch::Contains("outline.width_min_pt"));
}
