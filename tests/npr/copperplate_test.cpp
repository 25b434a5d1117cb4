// Copper-plate lines on hand-made buffers: planes across the view cut a sphere in circles of known radii; planes
// along a cylinder's axis give straight lines, equally spaced in world mode; occlusion splits a plane's line; the
// one-pass extractor equals the one-plane-at-a-time reference; page spacing is constant where world spacing
// crowds; the highlight cutoff removes exactly the lines over lit pixels; lines stay inside the label region and
// end on its outline; half levels double the lines in shadow; same inputs, same layer; bad parameters name the field.
#include "npr/copperplate.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <map>

#include "core/error.h"
#include "npr/silhouette.h"
#include "support/test_gbuffers.h"

using siv::test::flat_gbuffers;
using siv::test::ramp_light;
using siv::test::constant_light;

namespace {

using siv::CopperplateParams;
using siv::EdgeChain;
using siv::GBuffers;
using siv::Image;
using siv::Layer;
using siv::LightMap;
using siv::PlaneAxis;
using siv::SpacingMode;
using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;

siv::Camera camera_of(int w, int h) {
  siv::Camera c;  // identity rotation: world = camera axes, x right, y down, z forward (the view direction)
  c.width_px = w;
  c.height_px = h;
  c.extent_mm = h;  // 1 mm per px, as the buffers below
  return c;
}

// Paints a sphere of radius r px centred at image point c with its centre at depth `depth` (1 mm per px, world =
// camera axes, world origin at the image point (0, 0) and depth 0); nearer hits win.
void paint_sphere(GBuffers& g, V2 c, double r, double depth, std::uint8_t label = 1) {
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const V2 px(x + 0.5, y + 0.5), q = px - c;
      const double cov = std::clamp(0.5 + (r - q.norm()) / 2.0, 0.0, 1.0);
      if (q.norm() >= r) {
        if (!g.is_hit(x, y)) g.coverage(x, y) = std::max(g.coverage(x, y), static_cast<float>(cov));
        continue;
      }
      const double z = depth - std::sqrt(r * r - q.squaredNorm());
      if (g.is_hit(x, y) && g.depth_mm(x, y) <= z) continue;
      g.coverage(x, y) = static_cast<float>(std::max(cov, 0.5));
      g.label(x, y) = label;
      g.segment(x, y) = label;
      g.depth_mm(x, y) = static_cast<float>(z);
      g.normal(x, y) = V3(q.x() / r, q.y() / r, (z - depth) / r).cast<float>();
      g.world_mm(x, y) = V3(px.x(), px.y(), z).cast<float>();
    }
}

GBuffers sphere(int size, double r) {
  GBuffers g = siv::make_empty_gbuffers(size, size);
  paint_sphere(g, V2(size / 2.0, size / 2.0), r, 0);
  return g;
}

// A cylinder of radius r px along the image's y axis, centred, 1 mm per px; world x = image x.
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
      g.normal(x, y) = V3(u / r, 0, z / r).cast<float>();
      g.world_mm(x, y) = V3(x + 0.5, y + 0.5, z).cast<float>();
    }
  return g;
}

double ramp_at(const GBuffers& g, const V2& p) { return (p.x() - 0.5) / (g.width() - 1); }

// Plain lines: no cutoffs, no densification, polylines, nothing dropped for length.
CopperplateParams plain(PlaneAxis axis, SpacingMode mode, double spacing) {
  CopperplateParams p;
  p.family.axis = axis;
  p.family.tilt_deg = 0;
  p.family.azimuth_deg = 0;
  p.spacing_mode = mode;
  p.spacing_mm = spacing;
  p.highlight_cutoff = 0;
  p.half_level_below = 0;
  p.cross_below = 0;
  p.fit_bezier = false;
  p.min_length_px = 0;
  p.min_gap_mm = 0;
  return p;
}

double distance_to_clip(const siv::ClipPath& clip, const V2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const siv::ClipSubpath& s : clip.subpaths)
    for (std::size_t i = 0, n = s.points.size(); i < n; ++i) {
      const V2 a = s.points[i], b = s.points[(i + 1) % n];
      const double t = std::clamp((p - a).dot(b - a) / std::max(1e-300, (b - a).squaredNorm()), 0.0, 1.0);
      best = std::min(best, (a + t * (b - a) - p).norm());
    }
  return best;
}

// Even-odd point-in-polygon over every subpath, or within `tolerance` of an edge.
bool inside_or_on(const siv::ClipPath& clip, const V2& p, double tolerance) {
  bool inside = false;
  for (const siv::ClipSubpath& s : clip.subpaths)
    for (std::size_t i = 0, n = s.points.size(); i < n; ++i) {
      const V2 a = s.points[i], b = s.points[(i + 1) % n];
      if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
        inside = !inside;
    }
  return inside || distance_to_clip(clip, p) <= tolerance;
}

double mean_radius(const EdgeChain& c, const V2& centre) {
  double s = 0;
  for (const V2& p : c.points) s += (p - centre).norm();
  return s / static_cast<double>(c.points.size());
}

void require_same_chains(const std::vector<EdgeChain>& a, const std::vector<EdgeChain>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO("chain " << i << ": " << siv::to_string(a[i]) << " against " << siv::to_string(b[i]));
    REQUIRE(a[i].closed == b[i].closed);
    REQUIRE(a[i].points.size() == b[i].points.size());
    REQUIRE(a[i].strength.front() == b[i].strength.front());
    for (std::size_t k = 0; k < a[i].points.size(); ++k) REQUIRE((a[i].points[k] - b[i].points[k]).norm() <= 1e-6);
  }
}

std::vector<V2> all_nodes(const Layer& l) {
  std::vector<V2> out;
  for (const siv::Stroke& s : l.strokes)
    for (const siv::StrokeNode& n : s.nodes) out.push_back(n.p);
  return out;
}

}  // namespace

TEST_CASE("copperplate: planes across the view cut a sphere in circles of radius sqrt(R^2 - d^2)", "[copperplate]") {
  const int size = 256;
  const double r = 100;
  const GBuffers g = sphere(size, r);
  const siv::Camera cam = camera_of(size, size);
  const CopperplateParams p = plain(PlaneAxis::View, SpacingMode::World, 10);
  REQUIRE((siv::plane_normal(p, cam) - V3(0, 0, 1)).norm() < 1e-12);
  const siv::LevelField field = siv::copperplate_field(g, cam, 1, siv::plane_normal(p, cam), p, 0.1);
  const std::vector<EdgeChain> chains = siv::copperplate_chains(field);
  // World z runs from -100 at the pole to 0 at the rim: planes z = 10 k, k = -9 .. -1. Each is one closed
  // circle, except k = -1 (r = 99.5) in the rim's last half pixel, where the cells are not all the label's.
  const V2 centre(size / 2.0, size / 2.0);
  std::map<double, int> closed_per_level;
  for (const EdgeChain& c : chains) {
    const double k = c.strength.front(), d = 10 * k;
    REQUIRE(k >= -9);
    REQUIRE(k <= -1);
    if (c.closed) ++closed_per_level[k];
    const double expected = std::sqrt(r * r - d * d);
    // Linear interpolation of a field that is steep near the rim: the error grows as the circle nears it.
    const double tolerance = expected < 0.9 * r ? 0.02 : 0.25;
    for (const V2& q : c.points) REQUIRE(std::abs((q - centre).norm() - expected) < tolerance);
  }
  for (int k = -9; k <= -2; ++k) CHECK(closed_per_level[k] == 1);
  CHECK(chains.size() >= 9);
}

TEST_CASE("copperplate: planes containing a cylinder's axis give straight, equally spaced lines", "[copperplate]") {
  const int size = 200;
  const double r = 60;
  const GBuffers g = cylinder(size, r);
  const siv::Camera cam = camera_of(size, size);
  SECTION("world spacing, normal across the axis in the image plane: x = const, spacing apart") {
    const CopperplateParams p = plain(PlaneAxis::X, SpacingMode::World, 7);
    const std::vector<EdgeChain> chains = siv::copperplate_chains(siv::copperplate_field(g, cam, 1, V3::UnitX(), p, 0.1));
    // x from 40.5 to 159.5: planes x = 7 k, k = 6 .. 22.
    REQUIRE(chains.size() == 17);
    for (std::size_t i = 0; i < chains.size(); ++i) {
      const EdgeChain& c = chains[i];
      const double x = 7 * c.strength.front();
      CHECK(c.strength.front() == 6.0 + static_cast<double>(i));
      CHECK_FALSE(c.closed);
      for (const V2& q : c.points) REQUIRE(std::abs(q.x() - x) < 1e-6);
      CHECK(c.points.front().y() == Approx(0.5).margin(1e-6));  // from the top row to the bottom row
      CHECK(c.points.back().y() == Approx(size - 0.5).margin(1e-6));
    }
  }
  SECTION("a normal tilted toward the view direction, still perpendicular to the axis: straight lines") {
    CopperplateParams p = plain(PlaneAxis::X, SpacingMode::World, 5);
    p.family.tilt_deg = 35;
    p.family.azimuth_deg = 90;  // from x toward z
    const V3 n = siv::plane_normal(p, cam);
    REQUIRE(std::abs(n.y()) < 1e-12);
    REQUIRE(n.z() == Approx(std::sin(35 * 3.14159265358979323846 / 180)));
    const std::vector<EdgeChain> chains = siv::copperplate_chains(siv::copperplate_field(g, cam, 1, n, p, 0.1));
    REQUIRE(chains.size() >= 10);
    for (const EdgeChain& c : chains)
      for (const V2& q : c.points) REQUIRE(std::abs(q.x() - c.points.front().x()) < 1e-6);
  }
}

TEST_CASE("copperplate: lines split where a nearer object occludes the plane's intersection", "[copperplate]") {
  const int size = 240;
  GBuffers g = siv::make_empty_gbuffers(size, size);
  paint_sphere(g, V2(120, 120), 90, 300);  // behind
  paint_sphere(g, V2(150, 120), 30, 150);  // in front, same label
  const siv::Camera cam = camera_of(size, size);
  const CopperplateParams p = plain(PlaneAxis::X, SpacingMode::World, 10);
  const std::vector<EdgeChain> chains = siv::copperplate_chains(siv::copperplate_field(g, cam, 1, V3::UnitX(), p, 0.1));
  std::map<double, int> per_level;
  for (const EdgeChain& c : chains) {
    ++per_level[c.strength.front()];
    for (std::size_t i = 1; i < c.points.size(); ++i) REQUIRE((c.points[i] - c.points[i - 1]).norm() < 1.5);
  }
  // Plane x = 150 crosses the small sphere (one line) and the big one above and below it (two lines).
  CHECK(per_level[15.0] == 3);
  CHECK(per_level[5.0] == 1);  // x = 50: the big sphere only
}

TEST_CASE("copperplate: one-pass contours equal the one-plane-at-a-time reference", "[copperplate]") {
  const int size = 200;
  GBuffers g = siv::make_empty_gbuffers(size, size);
  paint_sphere(g, V2(100, 100), 80, 300);
  paint_sphere(g, V2(130, 90), 25, 150);
  const siv::Camera cam = camera_of(size, size);
  CopperplateParams p = plain(PlaneAxis::View, SpacingMode::World, 2.5);
  p.family.tilt_deg = 40;
  p.family.azimuth_deg = 30;
  p.phase = 0.3;
  const V3 n = siv::plane_normal(p, cam);
  for (const SpacingMode mode : {SpacingMode::World, SpacingMode::Page}) {
    p.spacing_mode = mode;
    const siv::LevelField field = siv::copperplate_field(g, cam, 1, n, p, 0.1);
    for (const double offset : {0.0, 0.5}) {
      const std::vector<EdgeChain> fast = siv::copperplate_chains(field, offset);
      REQUIRE(fast.size() > 10);
      require_same_chains(fast, siv::copperplate_chains_one_plane_at_a_time(field, offset));
    }
  }
}

TEST_CASE("copperplate: page spacing stays constant on the page where world spacing crowds at the rim",
          "[copperplate]") {
  const int size = 440;
  const double r = 200;
  const GBuffers g = sphere(size, r);
  const siv::Camera cam = camera_of(size, size);
  const V2 centre(size / 2.0, size / 2.0);
  // Spacing of consecutive circles (radii sorted) whose radii lie within [0.2 R, 0.97 R].
  const auto spacings = [&](const CopperplateParams& p) {
    std::vector<double> radii;
    for (const EdgeChain& c : siv::copperplate_chains(siv::copperplate_field(g, cam, 1, V3::UnitZ(), p, 0.1)))
      radii.push_back(mean_radius(c, centre));
    std::sort(radii.begin(), radii.end());
    std::vector<double> out;
    for (std::size_t i = 1; i < radii.size(); ++i)
      if (radii[i - 1] >= 0.2 * r && radii[i] <= 0.97 * r) out.push_back(radii[i] - radii[i - 1]);
    return out;
  };
  const std::vector<double> page = spacings(plain(PlaneAxis::View, SpacingMode::Page, 0.8));  // 8 px
  REQUIRE(page.size() >= 15);
  for (double s : page) CHECK(s == Approx(8.0).epsilon(0.15));
  const std::vector<double> world = spacings(plain(PlaneAxis::View, SpacingMode::World, 8));
  REQUIRE(world.size() >= 5);
  CHECK(*std::max_element(world.begin(), world.end()) > 3 * *std::min_element(world.begin(), world.end()));
}

TEST_CASE("copperplate: highlight cutoff removes exactly the lines over lit pixels", "[copperplate]") {
  const GBuffers g = flat_gbuffers(200, 120);
  const siv::Camera cam = camera_of(200, 120);
  const LightMap light = ramp_light(g);
  CopperplateParams p = plain(PlaneAxis::Z, SpacingMode::World, 5);
  p.family.tilt_deg = 90;
  p.family.azimuth_deg = 45;  // n = (x + y) / sqrt 2: diagonal lines
  const Layer all = siv::copperplate_layer(g, cam, light, 1, p, 0.1, "all");
  REQUIRE(all.strokes.size() > 20);
  const auto contains = [](const std::vector<V2>& nodes, const V2& q) {
    return std::any_of(nodes.begin(), nodes.end(), [&](const V2& m) { return (m - q).norm() < 1e-9; });
  };
  for (const double cutoff : {0.5, -0.5}) {
    INFO("cutoff " << cutoff);
    p.highlight_cutoff = cutoff;
    const std::vector<V2> kept = all_nodes(siv::copperplate_layer(g, cam, light, 1, p, 0.1, "cut"));
    REQUIRE(kept.size() > 50);
    // No node on the cut-off side (the cut ends lie on the threshold) ...
    for (const V2& q : kept) REQUIRE((cutoff > 0 ? ramp_at(g, q) - cutoff : 0.5 - ramp_at(g, q)) <= 1e-6);
    // ... and every node of the uncut lines on the other side is still there.
    for (const V2& q : all_nodes(all))
      if (cutoff > 0 ? ramp_at(g, q) < cutoff : ramp_at(g, q) > -cutoff) REQUIRE(contains(kept, q));
  }
}

TEST_CASE("copperplate: lines stay inside the label region and end on its outline", "[copperplate]") {
  const int size = 200;
  const double r = 80;
  const GBuffers g = sphere(size, r);
  const siv::Camera cam = camera_of(size, size);
  const siv::ClipPath region = siv::label_region_clip(g, 1);
  CopperplateParams p = plain(PlaneAxis::X, SpacingMode::World, 4);
  p.half_level_below = 0.5;
  p.cross_below = 0.5;
  for (const bool is_bezier : {false, true}) {
    p.fit_bezier = is_bezier;
    const Layer l = siv::copperplate_layer(g, cam, constant_light(g, 0.2f), 1, p, 0.1, "sphere");
    REQUIRE(l.strokes.size() > 50);
    for (const V2& q : all_nodes(l)) REQUIRE(inside_or_on(region, q, 1e-6));
    // Planes x = const (main, half levels) and y = const (crossing) meet the rim at an angle except near the
    // rim's tangent points: there the ends lie on the outline.
    int ends = 0;
    for (const siv::Stroke& s : l.strokes) {
      const V2 d = s.nodes.back().p - s.nodes.front().p;
      const bool is_vertical = std::abs(d.x()) < std::abs(d.y());
      for (const V2& q : {s.nodes.front().p, s.nodes.back().p})
        if (std::abs((is_vertical ? q.x() : q.y()) - size / 2.0) < 0.8 * r) {
          ++ends;
          REQUIRE(distance_to_clip(region, q) < 1e-6);
        }
    }
    CHECK(ends > 60);
  }
}

TEST_CASE("copperplate: crowded lines are thinned, every other level ending first", "[copperplate]") {
  const int size = 256;
  const double r = 100, spacing = 8;
  const GBuffers g = sphere(size, r);
  const siv::Camera cam = camera_of(size, size);
  // Planes across the view, world spacing: circles whose radial gap s sqrt(R^2 - rho^2) / rho shrinks at the rim.
  CopperplateParams p = plain(PlaneAxis::View, SpacingMode::World, spacing);
  const LightMap light = constant_light(g, 0.5f);
  const Layer all = siv::copperplate_layer(g, cam, light, 1, p, 0.1, "all");
  p.min_gap_mm = 0.5;  // 5 px
  const Layer thinned = siv::copperplate_layer(g, cam, light, 1, p, 0.1, "thinned");
  REQUIRE(thinned.strokes.size() < all.strokes.size());
  const V2 centre(size / 2.0, size / 2.0);
  int odd = 0;
  for (const siv::Stroke& s : thinned.strokes) {
    double rho = 0;
    for (const siv::StrokeNode& n : s.nodes) rho += (n.p - centre).norm() / static_cast<double>(s.nodes.size());
    const long long k = std::llround(-std::sqrt(r * r - rho * rho) / spacing);
    const double factor = k % 2 != 0 ? 1 : (k % 4 != 0 ? 2 : 4);
    odd += k % 2 != 0 ? 1 : 0;
    for (const siv::StrokeNode& n : s.nodes) {
      const double q = (n.p - centre).norm();
      REQUIRE(factor * spacing * std::sqrt(r * r - q * q) / q >= 5 * 0.9);
    }
  }
  CHECK(odd >= 3);
}

TEST_CASE("copperplate: half levels double the lines in the dark half only", "[copperplate]") {
  const int size = 200;
  const GBuffers g = cylinder(size, 80);
  const siv::Camera cam = camera_of(size, size);
  const LightMap light = ramp_light(g);  // dark on the left
  CopperplateParams p = plain(PlaneAxis::X, SpacingMode::World, 6);
  const auto count = [&](const Layer& l, bool dark) {
    int n = 0;
    for (const siv::Stroke& s : l.strokes) {
      const double x = s.nodes.front().p.x();
      n += (dark ? x < 0.45 * size : x > 0.55 * size) ? 1 : 0;
    }
    return n;
  };
  const Layer plain_lines = siv::copperplate_layer(g, cam, light, 1, p, 0.1, "plain");
  p.half_level_below = 0.5;
  const Layer dense = siv::copperplate_layer(g, cam, light, 1, p, 0.1, "dense");
  REQUIRE(count(plain_lines, true) >= 8);
  CHECK(std::abs(count(dense, true) - 2 * count(plain_lines, true)) <= 1);
  CHECK(count(dense, false) == count(plain_lines, false));
}

TEST_CASE("copperplate: layers are deterministic", "[copperplate]") {
  GBuffers g = siv::make_empty_gbuffers(160, 160);
  paint_sphere(g, V2(80, 80), 60, 300);
  paint_sphere(g, V2(100, 70), 20, 200);
  const siv::Camera cam = camera_of(160, 160);
  CopperplateParams p;  // the defaults: page spacing, cutoff, half levels, crossing family, Bézier fit
  p.line.wave_amplitude_mm = 0.2;
  const Layer a = siv::copperplate_layer(g, cam, ramp_light(g), 1, p, 0.1, "a");
  const Layer b = siv::copperplate_layer(g, cam, ramp_light(g), 1, p, 0.1, "a");
  REQUIRE(a.strokes.size() > 10);
  CHECK(a == b);
}

TEST_CASE("copperplate: orientation: axes, angles, quaternion and the crossing family", "[copperplate]") {
  siv::Camera cam = camera_of(64, 64);
  CopperplateParams p;
  p.family.axis = PlaneAxis::Z;
  p.family.tilt_deg = 90;
  p.family.azimuth_deg = 0;
  CHECK((siv::plane_normal(p, cam) - V3::UnitX()).norm() < 1e-12);
  p.family.azimuth_deg = 90;
  CHECK((siv::plane_normal(p, cam) - V3::UnitY()).norm() < 1e-12);
  p.family = {};
  p.family.axis = PlaneAxis::X;
  p.family.tilt_deg = 0;
  p.family.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(3.14159265358979323846 / 2, V3::UnitZ()));
  CHECK((siv::plane_normal(p, cam) - V3::UnitY()).norm() < 1e-12);
  // The crossing family turns the normal 90 degrees about the view direction ...
  p.family = {};
  p.family.axis = PlaneAxis::X;
  p.family.tilt_deg = 0;
  CHECK((siv::cross_plane_normal(p, cam) - V3::UnitY()).norm() < 1e-12);
  // ... or about camera x when the normal is the view direction.
  p.family.axis = PlaneAxis::View;
  CHECK(std::abs(siv::cross_plane_normal(p, cam).dot(V3::UnitZ())) < 1e-12);
  cam.world_from_camera = siv::view_rotation(siv::ViewPreset::Left);
  CHECK((siv::plane_normal(p, cam) - siv::view_direction(cam)).norm() < 1e-12);
}

TEST_CASE("copperplate: bad parameters throw InputError naming the field", "[copperplate]") {
  const auto field_of = [](const CopperplateParams& p) {
    try {
      siv::check_copperplate_params(p, "style.json", "labels.1.copperplate");
    } catch (const siv::InputError& e) {
      CHECK(e.file() == "style.json");
      return e.field();
    }
    return std::string("none");
  };
  CopperplateParams p;
  CHECK(field_of(p) == "none");
  p.spacing_mm = std::numeric_limits<double>::quiet_NaN();
  CHECK(field_of(p) == "labels.1.copperplate.spacing_mm");
  p.spacing_mm = 0;
  CHECK(field_of(p) == "labels.1.copperplate.spacing_mm");
  p = {};
  p.family.rotation = Eigen::Quaterniond(0, 0, 0, 0);
  CHECK(field_of(p) == "labels.1.copperplate.family.rotation");
  p = {};
  p.cross_family = siv::PlaneFamily{};
  p.cross_family->rotation = Eigen::Quaterniond(0, 0, 0, 0);
  CHECK(field_of(p) == "labels.1.copperplate.cross_family.rotation");
  p = {};
  p.highlight_cutoff = 1.5;
  CHECK(field_of(p) == "labels.1.copperplate.highlight_cutoff");
  p = {};
  p.line.width_min_pt = 2;
  CHECK(field_of(p) == "labels.1.copperplate.line.width_min_pt");
  const GBuffers g = flat_gbuffers(16, 16);
  p = {};
  p.spacing_mm = 0;
  CHECK_THROWS_AS(siv::copperplate_layer(g, camera_of(16, 16), constant_light(g, 0.5f), 1, p, 0.1, "x"), siv::InputError);
  CHECK_THROWS_AS(siv::copperplate_layer(g, camera_of(16, 16), constant_light(g, 0.5f), 1, {}, 0.0, "x"), siv::InputError);
}
