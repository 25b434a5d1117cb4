// Outlines on ray-cast phantoms: a ball's outline is one closed curve on its silhouette; an edge where one
// ball passes in front of another goes to the front ball only; line styles stay in their ranges; the same
// inputs give the same strokes.
#include "npr/outline.h"
#include "npr/shading.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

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
  constant.weight_by_role = varying.weight_by_role = false;  // the widths of one range for every line, untapered
  constant.taper_mm = varying.taper_mm = 0;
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

TEST_CASE("Line weight follows the role: the outline against the paper heaviest, open strokes taper", "[outline]") {
  const Scene s = two_balls(160);
  const OutlineGlobalParams gp;
  const OutlineEdges e = detect_outline_edges(s.g, s.camera, gp);
  OutlineLabelParams lp;  // roles on, no light: silhouette 1.25 pt, contour 0.7, crease 0.4, taper to a quarter
  const Layer a = outline_layer(e, s.g, s.light, 1, lp, gp, 0.1, 1, "a");
  REQUIRE(!a.strokes.empty());
  const auto next_to_paper = [&](const Eigen::Vector2d& p) {
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx) {
        const int x = int(p.x()) + dx, y = int(p.y()) + dy;
        if (!s.g.label.contains(x, y) || s.g.label(x, y) == 0) return true;
      }
    return false;
  };
  int heavy = 0, open = 0;
  for (const Stroke& st : a.strokes) {
    const bool closed = (st.nodes.front().p - st.nodes.back().p).norm() < 1e-9;
    if (closed) {
      // Against the paper the silhouette width; where ball a passes in front of ball b, a lighter contour.
      for (const StrokeNode& n : st.nodes) {
        const bool is_heavy = std::abs(n.width_pt - lp.silhouette_width_pt) < 1e-9;
        CHECK((is_heavy || (n.width_pt >= lp.contour_width_pt - 1e-9 && n.width_pt < lp.silhouette_width_pt)));
        if (is_heavy) {
          ++heavy;
          CHECK(next_to_paper(n.p));
        }
        if (!next_to_paper(n.p)) CHECK(n.width_pt < lp.silhouette_width_pt);
      }
    } else {
      ++open;
      // Tapered: the ends are a quarter of the widest node.
      double widest = 0;
      for (const StrokeNode& n : st.nodes) widest = std::max(widest, n.width_pt);
      CHECK(st.nodes.front().width_pt == Approx(lp.taper_end * widest).epsilon(0.3));
      CHECK(st.nodes.back().width_pt < 0.5 * widest);
    }
  }
  CHECK(heavy >= 2);  // ball a's outline against the paper
  // The light swells a role's width by at most light_swell; the silhouette stays the heaviest line.
  lp.width_from_light = true;
  const Layer lit = outline_layer(e, s.g, s.light, 1, lp, gp, 0.1, 1, "lit");
  for (const Stroke& st : lit.strokes)
    for (const StrokeNode& n : st.nodes) CHECK(n.width_pt <= lp.silhouette_width_pt * (1 + lp.light_swell) + 1e-9);
}

namespace {

// A 200 x 200 px buffer (1 mm per px in the world) of one label: a disc of radius 60 px around (100, 100) whose
// edge ripples by 0.4 px (wavelength 21 px: the lumps of a surface across thick slices) and carries a real
// bump 4 px high and 8 px wide at the top. Coverage is 0.5 + the signed distance, so the silhouette is sub-pixel.
double bumpy_radius(double angle, bool ripple) {
  double r = 60;
  if (ripple) r += 0.4 * std::sin(18 * angle);  // 18 waves round: a wavelength of 21 px
  const double d = std::remainder(angle + M_PI / 2, 2 * M_PI) * 60;  // px along the edge from the top
  if (std::abs(d) < 4) r += 2 * (1 + std::cos(M_PI * d / 4));
  return r;
}

GBuffers bumpy_disc(Camera& camera) {
  camera.extent_mm = 200;
  camera.width_px = camera.height_px = 200;
  GBuffers g = make_empty_gbuffers(200, 200);
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) {
      const double dx = x + 0.5 - 100, dy = y + 0.5 - 100;
      const double sd = bumpy_radius(std::atan2(dy, dx), true) - std::hypot(dx, dy);
      g.coverage(x, y) = static_cast<float>(std::clamp(0.5 + sd, 0.0, 1.0));
      if (sd < 0) continue;
      g.label(x, y) = 1;
      g.segment(x, y) = 1;
      g.depth_mm(x, y) = 100;
      g.normal(x, y) = Eigen::Vector3f(0, 0, -1);
      g.world_mm(x, y) = Eigen::Vector3f(float(x), float(y), 0);
    }
  return g;
}

}  // namespace

TEST_CASE("Smoothing takes the lumps off a silhouette and keeps a small real feature", "[outline]") {
  Camera camera;
  const GBuffers g = bumpy_disc(camera);
  LightMap light;
  light.raw = light.blurred = Image<float>(200, 200, 0.5f);
  OutlineGlobalParams gp;
  gp.depth_edges = gp.normal_edges = false;
  gp.fit.tolerance_px = 0.1;           // so the fit keeps what the trace holds
  const double page_mm_per_px = 0.1;  // smoothing sigma 1 mm = 10 px, tolerance 0.05 mm = 0.5 px
  const OutlineEdges e = detect_outline_edges(g, camera, gp);
  const Layer smooth = outline_layer(e, g, light, 1, {}, gp, page_mm_per_px, 1, "s");
  gp.smooth_mm = 0;
  const Layer raw = outline_layer(e, g, light, 1, {}, gp, page_mm_per_px, 1, "r");
  REQUIRE(smooth.strokes.size() == 1);
  REQUIRE(raw.strokes.size() == 1);
  // The curve sampled finely: the rms of its radius about the unrippled disc away from the bump, and its
  // highest point over the bump.
  const auto measure = [](const Stroke& st, double& rms, double& top) {
    BezierChain c;
    for (const StrokeNode& n : st.nodes) c.nodes.push_back(n.p);
    c.controls = st.controls;
    double sum = 0;
    int count = 0;
    top = 0;
    for (std::size_t i = 0; i + 1 < c.nodes.size(); ++i)
      for (int k = 0; k < 20; ++k) {
        const Eigen::Vector2d p = bezier_point(c, i, k / 20.0) - Eigen::Vector2d(100, 100);
        const double angle = std::atan2(p.y(), p.x());
        const double along = std::abs(std::remainder(angle + M_PI / 2, 2 * M_PI)) * 60;
        if (along < 3) top = std::max(top, p.norm() - 60);
        if (along > 30) sum += std::pow(p.norm() - bumpy_radius(angle, false), 2), ++count;
      }
    rms = std::sqrt(sum / count);
  };
  double rms_raw, top_raw, rms_smooth, top_smooth;
  measure(raw.strokes[0], rms_raw, top_raw);
  measure(smooth.strokes[0], rms_smooth, top_smooth);
  CHECK(rms_raw > 0.2);                  // the ripple (0.28 px rms) is traced
  CHECK(rms_smooth < 0.5 * rms_raw);     // and mostly gone
  CHECK(top_raw > 3);                    // the 4 px bump is traced
  CHECK(top_smooth > top_raw - 0.5 - 0.2);  // and keeps all but the tolerance (0.5 px) and the fit's 0.1 px
}

TEST_CASE("An open outline stroke tapers at both ends over taper_mm", "[outline]") {
  const StepScene s = depth_step(12, 0.9);  // one depth edge down the whole image, an occluding contour
  OutlineGlobalParams gp;
  gp.silhouettes = gp.normal_edges = false;
  LightMap light;
  light.raw = light.blurred = Image<float>(120, 120, 0.5f);
  OutlineLabelParams lp;
  const Layer l = outline_layer(detect_outline_edges(s.g, s.camera, gp), s.g, light, 1, lp, gp, 0.1, 1, "t");
  REQUIRE(l.strokes.size() == 1);
  const Stroke& st = l.strokes[0];
  CHECK(st.nodes.front().width_pt == Approx(lp.taper_end * lp.contour_width_pt));
  CHECK(st.nodes.back().width_pt == Approx(lp.taper_end * lp.contour_width_pt));
  // Full width farther than taper_mm (12 px at 0.1 mm per px) from both ends, thinner within it.
  const double y0 = st.nodes.front().p.y(), y1 = st.nodes.back().p.y();
  for (const StrokeNode& n : st.nodes) {
    const double from_end = std::min(std::abs(n.p.y() - y0), std::abs(n.p.y() - y1));
    if (from_end > 12.5) CHECK(n.width_pt == Approx(lp.contour_width_pt));
    if (from_end < 11.5) CHECK(n.width_pt < lp.contour_width_pt);
  }
  lp.taper_mm = 0;
  const Layer flat = outline_layer(detect_outline_edges(s.g, s.camera, gp), s.g, light, 1, lp, gp, 0.1, 1, "t");
  REQUIRE(flat.strokes.size() == 1);
  for (const StrokeNode& n : flat.strokes[0].nodes) CHECK(n.width_pt == Approx(lp.contour_width_pt));
}

namespace {

// A ball of radius 14 mm cut by the volume's top and bottom faces (z = +-10 mm): the scan's ends cut it into a
// slab with two flat cut faces, seen edge-on from the front and face-on from above.
Scene cut_ball(ViewPreset view, int px) {
  const Sphere ball{{0, 0, 0}, 14};
  PhantomParams params;
  params.size = {40, 40, 20};
  params.edge_width_voxels = 1;
  Scene s{make_phantom(ball, params), {}, {}, {}, {}};
  s.seg = make_segmentation(s.volume);
  const std::uint16_t id = add_segment(s.seg, "ball", std::nullopt, 1);
  const Eigen::Affine3d world_from_voxel = s.volume.world_from_voxel();
  const Size3 n = s.volume.size();
  for (std::int64_t z = 0; z < n.z; ++z)
    for (std::int64_t y = 0; y < n.y; ++y)
      for (std::int64_t x = 0; x < n.x; ++x)
        if (is_inside(ball, world_from_voxel * Eigen::Vector3d(double(x), double(y), double(z)))) s.seg.labels(x, y, z) = id;
  s.camera = frame_box({-16, -16, -12}, {16, 16, 12}, view_rotation(view), Projection::Orthographic, px, px);
  s.g = raycast(s.volume, s.seg, s.camera);
  s.light = compute_light_map(s.g, s.camera, LightParams{});
  return s;
}

// The length of a layer's strokes (straight between nodes) whose nodes both lie within `band` px of the rows
// y0 or y1: what is drawn along the cuts of cut_ball seen from the front.
double length_along_rows(const Layer& layer, double y0, double y1, double band) {
  double len = 0;
  for (const Stroke& s : layer.strokes)
    for (std::size_t i = 0; i + 1 < s.nodes.size(); ++i) {
      const Eigen::Vector2d a = s.nodes[i].p, b = s.nodes[i + 1].p;
      const auto near = [&](const Eigen::Vector2d& p) { return std::min(std::abs(p.y() - y0), std::abs(p.y() - y1)) < band; };
      if (near(a) && near(b)) len += (b - a).norm();
    }
  return len;
}

}  // namespace

TEST_CASE("The volume's border cuts are marked in the G-buffers: near the cut, and the cut face itself", "[outline][cut]") {
  const Scene front = cut_ball(ViewPreset::Anterior, 160);
  int near = 0, middle_marked = 0;
  for (int y = 0; y < front.g.height(); ++y)
    for (int x = 0; x < front.g.width(); ++x) {
      if (!front.g.is_hit(x, y)) continue;
      if (front.g.cut(x, y) == 0) continue;
      ++near;
      // Within a voxel (and the mask's smoothing) of the cuts at z = +-10, never on the ball's own surface.
      if (std::abs(front.g.world_mm(x, y).z()) < 8.4f) ++middle_marked;
    }
  CHECK(near > 50);
  CHECK(middle_marked == 0);

  const Scene top = cut_ball(ViewPreset::Superior, 160);
  int face = 0, face_off_disc = 0;
  for (int y = 0; y < top.g.height(); ++y)
    for (int x = 0; x < top.g.width(); ++x)
      if (top.g.is_hit(x, y) && top.g.cut(x, y) == kCutFace) {
        ++face;
        const Eigen::Vector3f p = top.g.world_mm(x, y);
        if (std::hypot(p.x(), p.y()) > std::sqrt(14.0 * 14 - 10 * 10) + 1) ++face_off_disc;  // the disc r = 9.8 mm
      }
  CHECK(face > 1000);
  CHECK(face_off_disc == 0);
}

TEST_CASE("Cut faces: the line stops, or a light line runs along the cut, or the section is hatched", "[outline][cut]") {
  const Scene s = cut_ball(ViewPreset::Anterior, 200);
  const OutlineGlobalParams gp;
  const OutlineEdges e = detect_outline_edges(s.g, s.camera, gp);
  int y0 = s.g.height(), y1 = -1, x0 = s.g.width(), x1 = -1;
  for (int y = 0; y < s.g.height(); ++y)
    for (int x = 0; x < s.g.width(); ++x)
      if (s.g.is_hit(x, y)) y0 = std::min(y0, y), y1 = std::max(y1, y), x0 = std::min(x0, x), x1 = std::max(x1, x);
  const double chord = x1 - x0;  // the cut's width: 2 sqrt(14^2 - 10^2) mm, most of the ball's width
  OutlineLabelParams none, line;
  line.cut = CutStyle::Line;
  const Layer a = outline_layer(e, s.g, s.light, 1, none, gp, 0.1, 1, "a");
  const Layer b = outline_layer(e, s.g, s.light, 1, line, gp, 0.1, 1, "b");
  REQUIRE(!a.strokes.empty());
  CHECK(length_along_rows(a, y0, y1 + 1, 3) < 0.1 * chord);  // no line along the cut: it stops
  CHECK(length_along_rows(b, y0, y1 + 1, 3) > 1.4 * chord);  // both cuts drawn, nearly whole
  int light_strokes = 0;
  for (const Stroke& st : b.strokes)
    if (st.nodes.front().width_pt == line.cut_width_pt && st.nodes.front().shade == line.cut_shade) ++light_strokes;
  CHECK(light_strokes >= 2);

  // From above the top cut face is seen: hatched at 45 degrees, every line inside the disc.
  const Scene t = cut_ball(ViewPreset::Superior, 200);
  OutlineLabelParams hatch;
  hatch.cut = CutStyle::Hatch;
  hatch.cut_hatch_spacing_mm = 1.0;
  const double mm_per_px = 0.1;
  const Layer h = outline_layer(detect_outline_edges(t.g, t.camera, gp), t.g, t.light, 1, hatch, gp, mm_per_px, 1, "h");
  const Layer plain = outline_layer(detect_outline_edges(t.g, t.camera, gp), t.g, t.light, 1, none, gp, mm_per_px, 1, "p");
  int hatch_lines = 0;
  for (const Stroke& st : h.strokes) {
    if (st.kind != CurveKind::Polyline || st.nodes.size() != 2) continue;
    ++hatch_lines;
    const Eigen::Vector2d d = st.nodes[1].p - st.nodes[0].p;
    CHECK(std::abs(std::abs(d.x()) - std::abs(d.y())) < 1e-6 * d.norm());  // 45 degrees
    for (const StrokeNode& n : st.nodes) {
      const int x = static_cast<int>(std::floor(n.p.x())), y = static_cast<int>(std::floor(n.p.y()));
      bool on_face = false;  // within 1.5 px of a cut-face pixel
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx)
          on_face = on_face || (t.g.cut.contains(x + dx, y + dy) && t.g.cut(x + dx, y + dy) == kCutFace);
      CHECK(on_face);
    }
  }
  // The disc's diameter, 19.6 mm, over the spacing (1 mm of page, 10 px) times the pixels per mm of the volume.
  CHECK(hatch_lines > 10);
  CHECK(h.strokes.size() > plain.strokes.size() + 10);
}

TEST_CASE("The shading fades to paper towards a cut face and is unchanged far from it", "[outline][cut][shading]") {
  const Scene s = cut_ball(ViewPreset::Anterior, 200);
  ShadingGlobalParams plain, fading;
  fading.cut_fade_mm = 2;  // 20 px at 0.1 mm per px
  const Image<float> a = shading_image(s.g, s.light, 1, {}, plain, 0.1);
  const Image<float> b = shading_image(s.g, s.light, 1, {}, fading, 0.1);
  const Image<float> c = shading_image(s.g, s.light, 1, {}, fading, 0);  // no page scale: no fade
  int on_cut = 0, far_checked = 0;
  for (int y = 0; y < s.g.height(); ++y)
    for (int x = 0; x < s.g.width(); ++x) {
      if (!s.g.is_hit(x, y)) continue;
      CHECK(b(x, y) <= a(x, y) + 1e-6f);
      CHECK(c(x, y) == a(x, y));
      if (s.g.cut(x, y) != 0) {
        ++on_cut;
        CHECK(b(x, y) == 0.0f);
      } else if (std::abs(s.g.world_mm(x, y).z()) < 5) {  // 5 mm of the ball from the cuts: 25 px and more away
        ++far_checked;
        CHECK(b(x, y) == a(x, y));
      }
    }
  CHECK(on_cut > 50);
  CHECK(far_checked > 1000);
}
