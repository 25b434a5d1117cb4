// Short hatching on hand-made buffers: density follows a tone ramp and the page, not the G-buffer resolution;
// the same seed gives the same strokes; strokes stay inside their region polygon; static strokes alternate
// two angles; normal strokes follow the projected normal of a sphere; the principal direction of a cylinder
// runs around it and a sphere's falls back to the normal; foreshortening; bad parameters name the field.
#include "npr/hatching.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "npr/silhouette.h"
#include "support/test_gbuffers.h"

using siv::test::flat_gbuffers;
using siv::test::ramp_light;
using siv::test::constant_light;

namespace {

using siv::GBuffers;
using siv::HatchingParams;
using siv::HatchOrientation;
using siv::Image;
using siv::Layer;
using siv::LightMap;
using V2 = Eigen::Vector2d;
using V3f = Eigen::Vector3f;

constexpr double kPi = 3.14159265358979323846;

siv::Camera camera_of(int w, int h) {
  siv::Camera c;  // identity rotation: world = camera axes, x right, y down, z forward
  c.width_px = w;
  c.height_px = h;
  return c;
}

// A smooth disc of `label` (coverage 0.5 on the circle), facing the viewer.
void paint_disc(GBuffers& g, V2 c, double r, std::uint8_t label) {
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const double cov = std::clamp(0.5 + (r - (V2{x + 0.5, y + 0.5} - c).norm()) / 3.0, 0.0, 1.0);
      if (cov < 0.5) {
        g.coverage(x, y) = std::max(g.coverage(x, y), static_cast<float>(cov));
        continue;
      }
      g.coverage(x, y) = static_cast<float>(cov);
      g.label(x, y) = label;
      g.segment(x, y) = label;
      g.depth_mm(x, y) = 100;
      g.normal(x, y) = V3f(0, 0, -1);
      g.world_mm(x, y) = V3f(static_cast<float>(x + 0.5), static_cast<float>(y + 0.5), 0);
    }
}

// A sphere of radius r px (1 mm per px) centred in the image, seen by camera_of: exact normals and positions.
GBuffers sphere(int size, double r) {
  GBuffers g = siv::make_empty_gbuffers(size, size);
  const V2 c(size / 2.0, size / 2.0);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const V2 q = V2(x + 0.5, y + 0.5) - c;
      const double cov = std::clamp(0.5 + (r - q.norm()) / 2.0, 0.0, 1.0);
      g.coverage(x, y) = static_cast<float>(cov);
      if (q.norm() >= r) continue;
      const double z = -std::sqrt(r * r - q.squaredNorm());
      g.label(x, y) = 1;
      g.segment(x, y) = 1;
      g.depth_mm(x, y) = static_cast<float>(100 + z);
      g.normal(x, y) = Eigen::Vector3d(q.x() / r, q.y() / r, z / r).cast<float>();
      g.world_mm(x, y) = Eigen::Vector3d(q.x(), q.y(), z).cast<float>();
    }
  return g;
}

// A cylinder of radius r px along the image's y axis, centred, 1 mm per px.
GBuffers cylinder(int size, double r) {
  GBuffers g = siv::make_empty_gbuffers(size, size);
  const double cx = size / 2.0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double u = x + 0.5 - cx;
      g.coverage(x, y) = static_cast<float>(std::clamp(0.5 + (r - std::abs(u)) / 2.0, 0.0, 1.0));
      if (std::abs(u) >= r) continue;
      const double z = -std::sqrt(r * r - u * u);
      g.label(x, y) = 1;
      g.segment(x, y) = 1;
      g.depth_mm(x, y) = static_cast<float>(100 + z);
      g.normal(x, y) = Eigen::Vector3d(u / r, 0, z / r).cast<float>();
      g.world_mm(x, y) = Eigen::Vector3d(u, y + 0.5, z).cast<float>();
    }
  return g;
}

V2 midpoint(const siv::Stroke& s) { return 0.5 * (s.nodes.front().p + s.nodes.back().p); }
V2 direction(const siv::Stroke& s) { return (s.nodes.back().p - s.nodes.front().p).normalized(); }
double cross(const V2& a, const V2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Even-odd point-in-polygon over every subpath, and the distance to the nearest edge, brute force.
bool inside_or_on(const siv::ClipPath& clip, const V2& p, double tolerance) {
  bool inside = false;
  double best = std::numeric_limits<double>::infinity();
  for (const siv::ClipSubpath& s : clip.subpaths)
    for (std::size_t i = 0, n = s.points.size(); i < n; ++i) {
      const V2 a = s.points[i], b = s.points[(i + 1) % n];
      if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
        inside = !inside;
      const double t = std::clamp((p - a).dot(b - a) / std::max(1e-300, (b - a).squaredNorm()), 0.0, 1.0);
      best = std::min(best, (a + t * (b - a) - p).norm());
    }
  return inside || best <= tolerance;
}

// Strokes per grid cell (the kept fraction) with midpoints in columns [x0, x1) and rows [y0, y1).
double kept_fraction(const Layer& l, double x0, double x1, double y0, double y1, double spacing_px) {
  int n = 0;
  for (const siv::Stroke& s : l.strokes) {
    const V2 m = midpoint(s);
    if (m.x() >= x0 && m.x() < x1 && m.y() >= y0 && m.y() < y1) ++n;
  }
  return n * spacing_px * spacing_px / ((x1 - x0) * (y1 - y0));
}

}  // namespace

TEST_CASE("Hatching stroke density follows a linear tone ramp", "[hatching]") {
  const GBuffers g = flat_gbuffers(400, 200);
  const LightMap light = ramp_light(g);
  HatchingParams p;
  p.spacing_mm = 0.4;  // 4 px at 0.1 mm per px: 450 grid points per 40 px band
  p.length_mm = 0.5;
  p.tone_low = 0;
  p.tone_high = 1;
  const Layer l = siv::hatching_layer(g, camera_of(400, 200), light, 1, p, 0.1, "flat/hatching");
  REQUIRE(!l.strokes.empty());
  // The kept fraction in each 40 px band is 1 - (mean light) within 0.1 (about 4 binomial standard deviations).
  for (int band = 0; band < 10; ++band) {
    const double x0 = band * 40.0, x1 = x0 + 40;
    const double light_mean = (0.5 * (x0 + x1) - 0.5) / 399.0;
    const double f = kept_fraction(l, std::max(x0, 10.0), std::min(x1, 390.0), 10, 190, 4);
    INFO("band " << band << ": kept " << f << ", expected " << 1 - light_mean);
    CHECK(std::abs(f - (1 - light_mean)) < 0.1);
  }
  // Narrower thresholds: everything darker than tone_low is hatched at full density, nothing brighter than tone_high.
  p.tone_low = 0.3;
  p.tone_high = 0.7;
  const Layer t = siv::hatching_layer(g, camera_of(400, 200), light, 1, p, 0.1, "flat/hatching");
  CHECK(kept_fraction(t, 10, 0.3 * 399 - 5, 10, 190, 4) == Approx(1).margin(0.06));
  for (const siv::Stroke& s : t.strokes) CHECK(std::floor(midpoint(s).x()) / 399.0 <= 0.7 + 1e-9);
}

TEST_CASE("The same seed gives the same hatching layer and another seed another", "[hatching]") {
  const GBuffers g = flat_gbuffers(200, 150);
  const LightMap light = ramp_light(g);
  HatchingParams p;
  const siv::Camera cam = camera_of(200, 150);
  const Layer a = siv::hatching_layer(g, cam, light, 1, p, 0.1, "a");
  const Layer b = siv::hatching_layer(g, cam, light, 1, p, 0.1, "a");
  CHECK(!a.strokes.empty());
  CHECK(a == b);
  p.seed = 2;
  CHECK(!(siv::hatching_layer(g, cam, light, 1, p, 0.1, "a") == a));
  // The stream depends on the label too: label 1 of one picture and label 3 of the same picture differ.
  GBuffers g3 = g;
  for (auto& v : g3.label.pixels()) v = 3;
  p.seed = 1;
  CHECK(!(siv::hatching_layer(g3, cam, light, 3, p, 0.1, "a").strokes == a.strokes));
}

TEST_CASE("No hatching stroke leaves its label region", "[hatching]") {
  GBuffers g = siv::make_empty_gbuffers(220, 200);
  paint_disc(g, {90, 100}, 60, 1);
  paint_disc(g, {165, 100}, 40, 2);  // overlaps disc 1 in the image: label 2 wins there
  const LightMap light = constant_light(g, 0);
  const siv::ClipPath clip = siv::label_region_clip(g, 1);
  for (HatchOrientation o : {HatchOrientation::Static, HatchOrientation::Normal, HatchOrientation::Curvature}) {
    HatchingParams p;
    p.orientation = o;
    p.length_mm = 3;  // 30 px at 0.1 mm per px: many strokes reach the boundary
    p.spacing_mm = 0.5;
    const Layer l = siv::hatching_layer(g, camera_of(220, 200), light, 1, p, 0.1, "disc/hatching");
    REQUIRE(l.strokes.size() > 300);
    int clipped = 0;
    for (const siv::Stroke& s : l.strokes) {
      REQUIRE(s.nodes.size() == 4);
      for (const siv::StrokeNode& n : s.nodes) CHECK(inside_or_on(clip, n.p, 1e-6));
      if ((s.nodes.back().p - s.nodes.front().p).norm() < 30 - 1e-6) ++clipped;
    }
    CHECK(clipped > 30);
  }
}

TEST_CASE("Hatching density per page area does not depend on the G-buffer resolution", "[hatching]") {
  HatchingParams p;
  p.tone_low = 0;
  p.tone_high = 1;
  p.spacing_mm = 0.3;
  double per_mm2[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const int scale = k + 1;  // the same 40 x 20 mm page at 0.1 and at 0.05 mm per px
    const GBuffers g = flat_gbuffers(400 * scale, 200 * scale);
    const double mm_per_px = 0.1 / scale;
    const Layer l = siv::hatching_layer(g, camera_of(g.width(), g.height()), ramp_light(g), 1, p, mm_per_px, "h");
    int n = 0;
    for (const siv::Stroke& s : l.strokes) {
      const V2 m = midpoint(s) * mm_per_px;
      if (m.x() >= 2 && m.x() < 38 && m.y() >= 2 && m.y() < 18) {
        ++n;
        // Unclipped strokes are length_mm long on the page at either resolution.
        CHECK((s.nodes.back().p - s.nodes.front().p).norm() * mm_per_px == Approx(p.length_mm).epsilon(1e-9));
      }
    }
    per_mm2[k] = n / (36.0 * 16.0);
  }
  INFO("strokes per mm^2: " << per_mm2[0] << " at 0.1 mm/px, " << per_mm2[1] << " at 0.05 mm/px");
  CHECK(per_mm2[0] == Approx(0.5 / (0.3 * 0.3)).epsilon(0.05));
  CHECK(per_mm2[1] == Approx(per_mm2[0]).epsilon(0.05));
}

TEST_CASE("Static hatching alternates its two orientations stroke by stroke", "[hatching]") {
  const GBuffers g = flat_gbuffers(200, 200);
  HatchingParams p;
  p.angle_a_deg = 30;
  p.angle_b_deg = 120;
  const Layer l = siv::hatching_layer(g, camera_of(200, 200), constant_light(g, 0.3f), 1, p, 0.1, "h");
  REQUIRE(l.strokes.size() > 100);
  const V2 a(std::cos(30 * kPi / 180), -std::sin(30 * kPi / 180)), b(std::cos(120 * kPi / 180), -std::sin(120 * kPi / 180));
  for (std::size_t i = 0; i < l.strokes.size(); ++i) {
    const V2 d = direction(l.strokes[i]);
    CHECK(std::abs(cross(d, i % 2 == 0 ? a : b)) < 1e-9);
  }
}

TEST_CASE("With cross_below, only the shadows are cross-hatched", "[hatching]") {
  const GBuffers g = flat_gbuffers(400, 200);
  HatchingParams p;
  p.angle_a_deg = 30;
  p.angle_b_deg = 120;
  p.tone_low = 0.9;  // keep nearly every point, so both halves have many strokes
  p.tone_high = 1.0;
  p.cross_below = 0.5;
  const LightMap light = ramp_light(g);
  const Layer l = siv::hatching_layer(g, camera_of(400, 200), light, 1, p, 0.1, "h");
  const V2 a(std::cos(30 * kPi / 180), -std::sin(30 * kPi / 180)), b(std::cos(120 * kPi / 180), -std::sin(120 * kPi / 180));
  int lit_b = 0, lit = 0, dark_a = 0, dark_b = 0;
  for (const siv::Stroke& s : l.strokes) {
    const V2 m = midpoint(s), d = direction(s);
    const bool along_b = std::abs(cross(d, b)) < 1e-9;
    CHECK((along_b || std::abs(cross(d, a)) < 1e-9));
    const double light_here = light.blurred(static_cast<int>(m.x()), static_cast<int>(m.y()));
    if (light_here > 0.55) ++lit, lit_b += along_b;  // away from the threshold: the centre's pixel decides
    if (light_here < 0.45) (along_b ? dark_b : dark_a)++;
  }
  REQUIRE(lit > 100);
  CHECK(lit_b == 0);                               // one direction in the light
  CHECK(dark_b > 100);                             // both in the shadow,
  CHECK(std::abs(dark_a - dark_b) <= 0.1 * (dark_a + dark_b) + 2);  // about half and half
}

TEST_CASE("Normal-oriented hatching on a sphere runs along the projected normal, foreshortened", "[hatching]") {
  const double r = 80;
  const GBuffers g = sphere(200, r);
  const LightMap light = constant_light(g, 0);
  HatchingParams p;
  p.orientation = HatchOrientation::Normal;
  p.length_mm = 1;  // 10 px
  p.spacing_mm = 0.3;
  p.taper = 0;
  const Layer l = siv::hatching_layer(g, camera_of(200, 200), light, 1, p, 0.1, "sphere/hatching");
  p.foreshorten = true;
  p.foreshorten_min = 0;
  const Layer f = siv::hatching_layer(g, camera_of(200, 200), light, 1, p, 0.1, "sphere/hatching");
  REQUIRE(l.strokes.size() > 2000);
  REQUIRE(f.strokes.size() == l.strokes.size());  // the same points: foreshortening changes only lengths
  int checked = 0;
  for (std::size_t i = 0; i < l.strokes.size(); ++i) {
    const V2 q = midpoint(l.strokes[i]) - V2(100, 100);
    if (q.norm() < 5 || q.norm() > r - 8) continue;
    ++checked;
    CHECK(std::abs(cross(direction(l.strokes[i]), q.normalized())) < std::sin(0.5 * kPi / 180));
    // Along the projected normal a surface stroke is shortened by |n_z| = sqrt(1 - (q / r)^2).
    const double expected = 10 * std::sqrt(1 - q.squaredNorm() / (r * r));
    const siv::Stroke& s = f.strokes[i];
    CHECK((s.nodes.back().p - s.nodes.front().p).norm() == Approx(expected).epsilon(0.03));
  }
  CHECK(checked > 1000);
}

TEST_CASE("The principal direction runs around a cylinder and a sphere falls back to the normal", "[hatching]") {
  const double r = 60;
  const GBuffers c = cylinder(200, r);
  const siv::Camera cam = camera_of(200, 200);
  for (int x : {55, 80, 100, 130, 150}) {
    const siv::CurvatureDirection k = siv::principal_direction(c, cam, 1, x, 100);
    INFO("x " << x);
    REQUIRE(k.is_defined);
    CHECK(std::abs(k.direction_camera.y()) < 1e-3);  // perpendicular to the axis (image y)
    CHECK(std::abs(k.k_max_per_mm) == Approx(1 / r).epsilon(0.02));
    CHECK(std::abs(k.k_min_per_mm) < 1e-3 / r);
  }
  const GBuffers s = sphere(200, 80);
  CHECK(!siv::principal_direction(s, cam, 1, 120, 90).is_defined);  // umbilic everywhere
  HatchingParams p;
  p.orientation = HatchOrientation::Normal;
  const LightMap light = constant_light(s, 0.2f);
  const Layer by_normal = siv::hatching_layer(s, cam, light, 1, p, 0.1, "h");
  p.orientation = HatchOrientation::Curvature;
  CHECK(siv::hatching_layer(s, cam, light, 1, p, 0.1, "h") == by_normal);
  // On the cylinder, curvature strokes run across the axis.
  const Layer across = siv::hatching_layer(c, cam, constant_light(c, 0.2f), 1, p, 0.1, "h");
  REQUIRE(across.strokes.size() > 200);
  for (const siv::Stroke& st : across.strokes)
    if (std::abs(midpoint(st).x() - 100) < 0.8 * r) CHECK(std::abs(direction(st).y()) < 1e-3);
}

TEST_CASE("Bad hatching parameters throw InputError naming the field", "[hatching]") {
  auto field_of = [](const HatchingParams& p) {
    try {
      siv::check_hatching_params(p, "style.json", "labels.3.hatching");
    } catch (const siv::InputError& e) {
      CHECK(e.file() == "style.json");
      return e.field();
    }
    return std::string("(none)");
  };
  HatchingParams p;
  CHECK(field_of(p) == "(none)");
  p.spacing_mm = std::nan("");
  CHECK(field_of(p) == "labels.3.hatching.spacing_mm");
  p = {};
  p.spacing_mm = -1;
  CHECK(field_of(p) == "labels.3.hatching.spacing_mm");
  p = {};
  p.tone_low = 0.8;
  p.tone_high = 0.5;
  CHECK(field_of(p) == "labels.3.hatching.tone_low");
  p = {};
  p.jitter = std::numeric_limits<double>::infinity();
  CHECK(field_of(p) == "labels.3.hatching.jitter");
  p = {};
  p.taper = 0.7;
  CHECK(field_of(p) == "labels.3.hatching.taper");
  p = {};
  p.width_pt = 0;
  CHECK(field_of(p) == "labels.3.hatching.width_pt");
  const GBuffers g = flat_gbuffers(20, 20);
  CHECK_THROWS_AS(siv::hatching_layer(g, camera_of(20, 20), constant_light(g, 0), 1, HatchingParams{}, 0, "h"),
                  siv::InputError);
  CHECK_THROWS_AS(siv::hatching_layer(g, camera_of(20, 20), constant_light(g, 0), 0, HatchingParams{}, 0.1, "h"),
                  siv::Error);
}
