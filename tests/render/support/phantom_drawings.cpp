// Synthetic phantom Drawings for the backend tests.
#include "support/phantom_drawings.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "illustrate/illustrate.h"
#include "phantom/phantoms.h"

namespace siv::test {
namespace {

constexpr double kPi = std::numbers::pi;
using V = Eigen::Vector2d;

// An ellipse as 4 cubic arcs (the standard kappa approximation), starting at angle 0, clockwise on the page
// (y down). Returns 13 points: on, c1, c2, on, ...
std::vector<V> ellipse_points(V c, double rx, double ry) {
  const double k = 0.5522847498307936;
  return {c + V(rx, 0),      c + V(rx, k * ry),  c + V(k * rx, ry),  c + V(0, ry),
          c + V(-k * rx, ry), c + V(-rx, k * ry), c + V(-rx, 0),      c + V(-rx, -k * ry),
          c + V(-k * rx, -ry), c + V(0, -ry),     c + V(k * rx, -ry), c + V(rx, -k * ry),
          c + V(rx, 0)};
}

Stroke bezier_from_points(const std::vector<V>& pts, double (*width)(double), double (*shade)(double)) {
  Stroke s;
  s.kind = CurveKind::Bezier;
  const std::size_t n = (pts.size() - 1) / 3;
  for (std::size_t i = 0; i <= n; ++i) {
    const double u = static_cast<double>(i) / static_cast<double>(n);
    s.nodes.push_back({pts[3 * i], width(u), shade(u)});
    if (i < n) {
      s.controls.push_back(pts[3 * i + 1]);
      s.controls.push_back(pts[3 * i + 2]);
    }
  }
  return s;
}

Layer shading_layer() {
  Layer l;
  l.name = "skull/shading";
  Raster r;
  r.width = 64;
  r.height = 48;
  std::vector<std::uint8_t> px;
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      // A sphere lit from the upper left: ink = 1 - lambert, scaled to 0..0.6.
      const double nx = (x + 0.5 - 32) / 24.0, ny = (y + 0.5 - 24) / 19.0;
      const double rr = nx * nx + ny * ny;
      const double nz = rr < 1 ? std::sqrt(1 - rr) : 0;
      const double lambert = std::max(0.0, (-0.6 * nx - 0.5 * ny + 0.62 * nz));
      px.push_back(static_cast<std::uint8_t>(std::lround(255 * 0.6 * (1 - std::min(1.0, lambert)))));
    }
  r.shade = std::move(px);
  r.image_from_raster = Affine2::scale(4, 4);
  r.clip = ClipPath{FillRule::NonZero, {{CurveKind::Bezier, ellipse_points({128, 96}, 96, 76)}}};
  l.raster = std::move(r);
  return l;
}

}  // namespace

Drawing skull_phantom(Polarity polarity) {
  Drawing d;
  d.width_mm = 50.8;
  d.height_mm = 38.1;
  d.page_from_image = Affine2::scale(50.8 / 256, 50.8 / 256);
  d.polarity = polarity;
  d.layers.push_back(shading_layer());

  // Copper plate: gently curved lines inside the skull, constant width; every third with shade varying.
  Layer copper;
  copper.name = "skull/copperplate";
  for (int i = 0; i < 9; ++i) {
    const double y = 44 + 13 * i;
    const double half = 96 * std::sqrt(std::max(0.0, 1 - std::pow((y - 96) / 76, 2))) - 8;
    Stroke s;
    s.kind = CurveKind::Bezier;
    const double shade0 = i % 3 == 0 ? 0.25 : 0.8, shade1 = i % 3 == 0 ? 1.0 : 0.8;
    s.nodes = {{{128 - half, y}, 0.6, shade0}, {{128 + half, y + 4}, 0.6, shade1}};
    s.controls = {{128 - half / 3, y - 9}, {128 + half / 3, y + 12}};
    copper.strokes.push_back(s);
  }
  d.layers.push_back(copper);

  // The outline: the skull ellipse, width 0.5..2.4 pt and shade 0.55..1 around it.
  Layer outline;
  outline.name = "skull/outline";
  outline.strokes.push_back(bezier_from_points(
      ellipse_points({128, 96}, 96, 76), [](double u) { return 1.45 - 0.95 * std::cos(2 * kPi * u); },
      [](double u) { return 0.775 + 0.225 * std::cos(2 * kPi * u); }));
  d.layers.push_back(outline);

  // An "orbit": its outline, short cross-hatching inside it, and stipples.
  Layer orbit;
  orbit.name = "orbit/outline";
  orbit.strokes.push_back(bezier_from_points(
      ellipse_points({96, 84}, 26, 20), [](double u) { return 0.8 + 0.6 * std::sin(kPi * u); },
      [](double) { return 1.0; }));
  d.layers.push_back(orbit);
  Layer hatch;
  hatch.name = "orbit/hatching";
  for (int i = -3; i <= 3; ++i)
    for (int dir = 0; dir < 2; ++dir) {
      Stroke s;
      const double x = 96 + 6.0 * i;
      s.nodes = {{{x - 8, dir ? 72.0 : 96.0}, 0.4, 0.9}, {{x + 8, dir ? 96.0 : 72.0}, 0.4, 0.9}};
      hatch.strokes.push_back(s);
    }
  d.layers.push_back(hatch);
  Layer stipple;
  stipple.name = "jaw/stipple";
  for (int i = 0; i < 40; ++i) {
    const double a = 2.399963229728653 * i, rad = 3.2 * std::sqrt(static_cast<double>(i));
    stipple.dots.push_back({{160 + rad * std::cos(a), 124 + 0.8 * rad * std::sin(a)}, 0.35 + 0.02 * (i % 10), 1.0});
  }
  d.layers.push_back(stipple);
  return d;
}

Drawing stroke_sheet() {
  Drawing d;
  d.width_mm = 50.8;
  d.height_mm = 38.1;
  d.page_from_image = Affine2::scale(50.8 / 256, 50.8 / 256);
  Layer l;
  l.name = "sheet/hard cases";
  // A cubic with a cusp (controls crossed), width 3 pt.
  Stroke cusp;
  cusp.kind = CurveKind::Bezier;
  cusp.nodes = {{{20, 60}, 3, 1}, {{80, 60}, 3, 1}};
  cusp.controls = {{90, 10}, {10, 10}};
  l.strokes.push_back(cusp);
  // The same cusp with varying width.
  Stroke cusp2 = cusp;
  for (auto& p : cusp2.controls) p.x() += 90;
  cusp2.nodes[0].p.x() += 90;
  cusp2.nodes[1].p.x() += 90;
  cusp2.nodes[0].width_pt = 0.5;
  cusp2.nodes[1].width_pt = 5;
  l.strokes.push_back(cusp2);
  // A zigzag polyline with sharp corners and varying width and shade.
  Stroke zig;
  for (int i = 0; i < 9; ++i)
    zig.nodes.push_back({{20.0 + 25 * i, i % 2 ? 100.0 : 80.0}, 1 + 0.4 * i, 0.3 + 0.085 * i});
  l.strokes.push_back(zig);
  // A loop (self-crossing cubic), width tapering to the floor.
  Stroke loop;
  loop.kind = CurveKind::Bezier;
  loop.nodes = {{{200, 40}, 4, 0.6}, {{250, 40}, 0.01, 1}};
  loop.controls = {{290, 90}, {160, 90}};
  l.strokes.push_back(loop);
  // A shade ramp 0..1 at constant width (real strokes) and with varying width (outlines).
  Stroke ramp;
  ramp.kind = CurveKind::Bezier;
  ramp.nodes = {{{20, 130}, 2.5, 0}, {{236, 130}, 2.5, 1}};
  ramp.controls = {{90, 110}, {160, 150}};
  l.strokes.push_back(ramp);
  Stroke ramp2 = ramp;
  for (auto& n : ramp2.nodes) n.p.y() += 25;
  for (auto& c : ramp2.controls) c.y() += 25;
  ramp2.nodes[0].width_pt = 0.8;
  ramp2.nodes[1].width_pt = 4;
  l.strokes.push_back(ramp2);
  // One-node strokes (dots) and hairlines below the floor.
  for (int i = 0; i < 5; ++i) l.strokes.push_back(Stroke{CurveKind::Polyline, {{{30.0 + 12 * i, 180}, 1.0 + i, 1}}, {}});
  for (int i = 0; i < 4; ++i)
    l.strokes.push_back(Stroke{CurveKind::Polyline, {{{110.0 + 10 * i, 172}, 0.001, 1}, {{118.0 + 10 * i, 188}, 0.001, 1}}, {}});
  d.layers.push_back(l);
  return d;
}

Drawing shade_ramp(double s0, double s1, double w0_pt, double w1_pt, bool bezier) {
  Drawing d;
  d.width_mm = 50.8;
  d.height_mm = 12.7;
  d.page_from_image = Affine2{};
  Layer l;
  l.name = "ramp";
  Stroke s;
  s.nodes = {{{5, 6.35}, w0_pt, s0}, {{45.8, 6.35}, w1_pt, s1}};
  if (bezier) {
    s.kind = CurveKind::Bezier;
    s.controls = {{5 + 40.8 / 3, 6.35}, {5 + 2 * 40.8 / 3, 6.35}};
  }
  l.strokes.push_back(s);
  d.layers.push_back(l);
  return d;
}

Drawing shaded_phantom_illustration() {
  const Torus torus{{0, 0, 0}, {0.3, -0.5, 1}, 14, 5};
  const Sphere ball{{0, 0, 0}, 6};
  PhantomParams params;
  params.size = {56, 56, 30};
  params.spacing_mm = {0.8, 0.8, 1.5};
  params.edge_width_voxels = 1.5;
  Volume volume = make_phantom(torus, params);
  const Volume ball_volume = make_phantom(ball, params);
  Segmentation seg = make_segmentation(volume);
  const std::uint16_t ring = add_segment(seg, "ring", std::nullopt, 1), core = add_segment(seg, "core", std::nullopt, 2);
  const Size3 n = volume.size();
  auto& torus_voxels = std::get<Array3<std::int16_t>>(volume.voxels);
  const auto& ball_voxels = std::get<Array3<std::int16_t>>(ball_volume.voxels);
  for (std::int64_t z = 0; z < n.z; ++z)
    for (std::int64_t y = 0; y < n.y; ++y)
      for (std::int64_t x = 0; x < n.x; ++x) {
        const std::int16_t t = torus_voxels(x, y, z), b = ball_voxels(x, y, z);
        if (b > 0) seg.labels(x, y, z) = core;
        else if (t > 0) seg.labels(x, y, z) = ring;
        torus_voxels(x, y, z) = std::max(t, b);  // one volume holding both shapes
      }
  Style style;
  style.page = {60, 45, 3, 150};
  style.gbuffer.size_px = 160;
  style.default_label = LabelStyle{};
  style.default_label->shading = ShadingLabelParams{0.05};
  style.labels[2].shading = ShadingLabelParams{0.3};
  style.shading.shade_maximum = 0.85;
  const Eigen::Quaterniond oblique = view_rotation(ViewPreset::Superior) *
                                     Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 1, 0).normalized()));
  const auto box = drawn_world_box(seg, {});
  const PixelExtent size = gbuffer_size(style);
  const Camera camera = frame_box(box->lo_mm, box->hi_mm, oblique, Projection::Orthographic, size.width_px, size.height_px);
  return illustrate(volume, seg, camera, style).drawing;
}

}  // namespace siv::test
