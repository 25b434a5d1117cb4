// The G-buffer caster on analytic phantoms: depth and normals of a voxelised sphere match the continuous
// sphere at 8x magnification with no stair-steps (the thesis's nearest-neighbour lookup has them), empty-space
// skipping changes nothing but the cost, the result does not depend on the thread count, and labels that are
// not drawn let rays through.
#include "gbuffer/raycast.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.h"
#include "gbuffer/fill_holes.h"
#include "phantom/phantoms.h"
#include "support/test_volumes.h"

using namespace siv;

namespace {

// A volume of `shape` and its segmentation: voxels whose value is above the midpoint belong to segment 1
// (interest label `label`).
template <class Shape>
std::pair<Volume, Segmentation> segmented(const Shape& shape, const PhantomParams& params, int label = 3) {
  Volume v = make_phantom(shape, params);
  Segmentation s = make_segmentation(v);
  const std::uint16_t id = add_segment(s, "shape", std::nullopt, label);
  const Size3 n = s.labels.size();
  for (std::int64_t z = 0; z < n.z; ++z)
    for (std::int64_t y = 0; y < n.y; ++y)
      for (std::int64_t x = 0; x < n.x; ++x)
        if (v.value(x, y, z) > 0.5 * (params.inside_value + params.outside_value)) s.labels(x, y, z) = id;
  return {std::move(v), std::move(s)};
}

// Segment id `id` gets the voxels of `v` above the midpoint of `params` for which keep(world point) holds.
template <class Keep>
void threshold_into(Segmentation& s, const Volume& v, const PhantomParams& params, std::uint16_t id, Keep&& keep) {
  const Size3 n = s.labels.size();
  const Eigen::Affine3d world_from_voxel_ = v.world_from_voxel();
  for (std::int64_t z = 0; z < n.z; ++z)
    for (std::int64_t y = 0; y < n.y; ++y)
      for (std::int64_t x = 0; x < n.x; ++x)
        if (v.value(x, y, z) > 0.5 * (params.inside_value + params.outside_value) &&
            keep(Eigen::Vector3d(world_from_voxel_ * Eigen::Vector3d(double(x), double(y), double(z)))))
          s.labels(x, y, z) = id;
}

// Distance along the ray to the sphere, or NaN if it misses.
double ray_sphere(const Ray& r, const Sphere& s) {
  const Eigen::Vector3d oc = r.origin_mm - s.centre_mm;
  const double b = oc.dot(r.direction), c = oc.squaredNorm() - s.radius_mm * s.radius_mm;
  const double disc = b * b - c;
  return disc < 0 ? std::nan("") : -b - std::sqrt(disc);
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / std::numbers::pi;
}

struct SphereErrors {
  double surface_max = 0, surface_mean = 0;  // | |hit - centre| - R |, mm: how far the hit lies off the sphere
  double depth_max = 0;                      // |depth - true depth| where the ray meets the sphere within 0.7 R
  double normal_max_deg = 0, normal_mean_deg = 0;
  double roughness = 0;  // largest |second difference| of the surface error along rows, mm (steps show here)
  int hits = 0, label_mismatches = 0;
};

// Compares the buffers with the analytic sphere on the pixels whose ray passes within 0.9 R of the centre
// (the silhouette's grazing rays are compared by the coverage test).
SphereErrors compare_with_sphere(const GBuffers& g, const Camera& cam, const Sphere& s) {
  SphereErrors e;
  double surface_sum = 0, normal_sum = 0;
  Image<double> err(g.width(), g.height(), std::nan(""));
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const Ray r = camera_ray(cam, x + 0.5, y + 0.5);
      const double t = ray_sphere(r, s);
      const Eigen::Vector3d closest = r.origin_mm + r.direction * (s.centre_mm - r.origin_mm).dot(r.direction);
      const double offset = (closest - s.centre_mm).norm() / s.radius_mm;
      if (offset >= 0.9) continue;
      if (!g.is_hit(x, y)) {
        ++e.label_mismatches;
        continue;
      }
      ++e.hits;
      const Eigen::Vector3d hit = g.world_mm(x, y).cast<double>();
      err(x, y) = (hit - s.centre_mm).norm() - s.radius_mm;
      const double a = angle_deg(g.normal(x, y).cast<double>(), outward_normal(s, hit));
      e.surface_max = std::max(e.surface_max, std::abs(err(x, y)));
      if (offset < 0.7) e.depth_max = std::max(e.depth_max, static_cast<double>(std::abs(g.depth_mm(x, y) - t)));
      e.normal_max_deg = std::max(e.normal_max_deg, a);
      surface_sum += std::abs(err(x, y));
      normal_sum += a;
    }
  for (int y = 0; y < g.height(); ++y)
    for (int x = 1; x + 1 < g.width(); ++x) {
      const double d2 = err(x - 1, y) - 2 * err(x, y) + err(x + 1, y);
      if (std::isfinite(d2)) e.roughness = std::max(e.roughness, std::abs(d2));
    }
  e.surface_mean = surface_sum / std::max(1, e.hits);
  e.normal_mean_deg = normal_sum / std::max(1, e.hits);
  return e;
}

Camera sphere_camera(const Sphere& s, ViewPreset view, int px, double extent_mm, Projection p = Projection::Orthographic) {
  Camera c;
  c.projection = p;
  c.world_from_camera = view_rotation(view);
  c.centre_mm = s.centre_mm;
  c.extent_mm = extent_mm;
  c.distance_mm = 80;
  c.fov_deg = 30;
  c.width_px = c.height_px = px;
  return c;
}

}  // namespace

TEST_CASE("Sub-voxel surfaces match the analytic sphere at 8x magnification without stair-steps", "[raycast]") {
  const Sphere sphere{{0.3, -0.2, 0.1}, 11};
  PhantomParams params;
  params.size = {32, 32, 32};
  const auto [volume, seg] = segmented(sphere, params);
  // 32 mm of view over 256 px: 8 px per voxel.
  const Camera cam = sphere_camera(sphere, ViewPreset::Anterior, 256, 32);

  RaycastParams sub;
  sub.surface = SurfaceMode::Subvoxel;
  const GBuffers g = raycast(volume, seg, cam, sub);
  const SphereErrors e = compare_with_sphere(g, cam, sphere);
  INFO("sub-voxel: surface max " << e.surface_max << " mean " << e.surface_mean << " mm, depth max " << e.depth_max
                                 << " mm, normal max " << e.normal_max_deg << " mean " << e.normal_mean_deg
                                 << " deg, roughness " << e.roughness << " mm");
  CHECK(e.hits > 19000);
  CHECK(e.label_mismatches == 0);
  // Measured: surface max 0.28, mean 0.09 mm; depth max 0.35 mm; normal max 4.3, mean 1.7 deg; roughness 0.16.
  CHECK(e.surface_max < 0.35);  // a binary voxel mask holds the surface to about a third of a voxel
  CHECK(e.surface_mean < 0.12);
  CHECK(e.depth_max < 0.45);
  CHECK(e.normal_max_deg < 6);
  CHECK(e.normal_mean_deg < 2.5);

  RaycastParams nearest;
  nearest.surface = SurfaceMode::Nearest;
  const GBuffers gn = raycast(volume, seg, cam, nearest);
  const SphereErrors en = compare_with_sphere(gn, cam, sphere);
  INFO("nearest: surface max " << en.surface_max << " roughness " << en.roughness);
  // Measured: nearest 0.81 mm off and roughness 1.26 mm: the thesis's voxel stair-steps.
  CHECK(e.roughness < 0.25);
  CHECK(en.roughness > 4 * e.roughness);
  CHECK(en.surface_max > 2 * e.surface_max);
}

TEST_CASE("Anisotropic voxels and a perspective camera still give the sphere's depth", "[raycast]") {
  const Sphere sphere{{0, 0, 0}, 10};
  PhantomParams params;
  params.size = {40, 40, 18};
  params.spacing_mm = {0.7, 0.7, 1.6};
  const auto [volume, seg] = segmented(sphere, params);
  for (Projection p : {Projection::Orthographic, Projection::Perspective})
    for (ViewPreset view : {ViewPreset::Anterior, ViewPreset::Superior, ViewPreset::Left}) {
      const Camera cam = sphere_camera(sphere, view, 160, 26, p);
      const SphereErrors e = compare_with_sphere(raycast(volume, seg, cam), cam, sphere);
      INFO("projection " << static_cast<int>(p) << " view " << view_name(view) << ": surface max " << e.surface_max
                         << " normal max " << e.normal_max_deg);
      CHECK(e.hits > (p == Projection::Orthographic ? 5000 : 2500));
      CHECK(e.label_mismatches == 0);
      CHECK(e.surface_max < 0.6);  // about a third of the coarsest spacing
      CHECK(e.normal_mean_deg < 5);  // measured up to 4.1 from above, where 1.6 mm slices make terraces
    }
}

TEST_CASE("Coverage is the smooth silhouette field: at least 0.5 on hits, below on misses", "[raycast]") {
  const Sphere sphere{{0, 0, 0}, 9};
  PhantomParams params;
  params.size = {24, 24, 24};
  const auto [volume, seg] = segmented(sphere, params);
  const Camera cam = sphere_camera(sphere, ViewPreset::Anterior, 192, 24);
  const GBuffers g = raycast(volume, seg, cam);
  int misses_near = 0;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      if (g.is_hit(x, y)) {
        CHECK(g.coverage(x, y) >= 0.5f);
        CHECK(std::isfinite(g.depth_mm(x, y)));
        CHECK(g.segment(x, y) == 1);
        CHECK(g.label(x, y) == 3);
      } else {
        CHECK(g.coverage(x, y) < 0.5f);
        CHECK(std::isinf(g.depth_mm(x, y)));
        CHECK(std::isnan(g.value(x, y)));
        CHECK(g.normal(x, y) == Eigen::Vector3f::Zero());
        if (g.coverage(x, y) > 0.2f) ++misses_near;
      }
    }
  CHECK(misses_near > 0);  // just outside the silhouette the field rises toward 0.5
  // The silhouette radius from the coverage field along the middle row: where it crosses 0.5.
  const int y = g.height() / 2;
  double crossing = -1;
  for (int x = 0; x + 1 < g.width(); ++x)
    if (g.coverage(x, y) < 0.5f && g.coverage(x + 1, y) >= 0.5f)
      crossing = x + 0.5 + (0.5 - g.coverage(x, y)) / (g.coverage(x + 1, y) - g.coverage(x, y));
  REQUIRE(crossing > 0);
  const double radius_mm = (g.width() / 2.0 - crossing) * mm_per_px(cam);
  CHECK(radius_mm == Approx(sphere.radius_mm).margin(0.4));
}

TEST_CASE("Empty-space skipping and the thread count change nothing but the time", "[raycast]") {
  const TouchingSpheres shape;
  PhantomParams params;
  params.size = {64, 40, 40};
  const auto [volume, seg] = segmented(shape, params);
  Camera cam = frame_box({-25, -15, -15}, {25, 15, 15}, view_rotation(ViewPreset::Anterior), Projection::Perspective, 160, 120);
  RaycastParams fast, brute, one_thread;
  brute.skip_empty_space = false;
  one_thread.threads = 1;
  const GBuffers a = raycast(volume, seg, cam, fast), b = raycast(volume, seg, cam, brute), c = raycast(volume, seg, cam, one_thread);
  CHECK(a.label == b.label);
  double worst = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (a.is_hit(x, y)) worst = std::max(worst, static_cast<double>(std::abs(a.depth_mm(x, y) - b.depth_mm(x, y))));
  CHECK(worst < 1e-3);
  CHECK(a.depth_mm == c.depth_mm);  // bit for bit
  CHECK(a.normal == c.normal);
  CHECK(a.coverage == c.coverage);
}

TEST_CASE("Segments whose label is not drawn let the rays through", "[raycast]") {
  const TouchingSpheres shape;  // ball a on -x, ball b on +x
  PhantomParams params;
  params.size = {64, 40, 40};
  Volume volume = make_phantom(shape, params);
  const Segmentation seg = test::segment_touching_spheres(volume, shape, "a", 1, "b", 2);
  // Looking along +x (from the right): ball a is in front, ball b behind it.
  Camera cam = frame_box({-25, -15, -15}, {25, 15, 15}, view_rotation(ViewPreset::Right), Projection::Orthographic, 100, 100);
  RaycastParams both, only_b;
  only_b.drawn_labels = {2};
  const GBuffers g_both = raycast(volume, seg, cam, both), g_b = raycast(volume, seg, cam, only_b);
  const int cx = 50, cy = 50;
  CHECK(g_both.label(cx, cy) == 1);
  CHECK(g_b.label(cx, cy) == 2);
  CHECK(g_b.depth_mm(cx, cy) > g_both.depth_mm(cx, cy) + 15);  // behind ball a's front
  for (std::uint8_t l : g_b.label.pixels()) CHECK((l == 0 || l == 2));
  RaycastParams none;
  none.drawn_labels = {4};
  const GBuffers empty = raycast(volume, seg, cam, none);
  for (std::uint8_t l : empty.label.pixels()) CHECK(l == 0);
  REQUIRE(drawn_world_box(seg, {2}));
  CHECK(drawn_world_box(seg, {2})->lo_mm.x() > -0.6);  // ball b lies on the +x side of the contact point
  CHECK(!drawn_world_box(seg, {4}));
}

TEST_CASE("Bad ray-casting parameters and mismatched segmentations are refused", "[raycast]") {
  PhantomParams params;
  params.size = {8, 8, 8};
  const auto [volume, seg] = segmented(Sphere{{0, 0, 0}, 3}, params);
  const Camera cam;
  RaycastParams p;
  p.step_voxels = 0;
  CHECK_THROWS_WITH(raycast(volume, seg, cam, p), Catch::Contains("raycast.step_voxels"));
  p = {};
  p.mask_sigma_voxels = std::nan("");
  CHECK_THROWS_WITH(raycast(volume, seg, cam, p), Catch::Contains("raycast.mask_sigma_voxels: must be a finite number"));
  p = {};
  p.drawn_labels = {0};
  CHECK_THROWS_AS(raycast(volume, seg, cam, p), InputError);
  PhantomParams other = params;
  other.size = {8, 8, 9};
  const Volume wrong = make_phantom(Sphere{{0, 0, 0}, 3}, other);
  CHECK_THROWS_WITH(raycast(wrong, seg, cam), Catch::Contains("size"));
}

// The isosurface mode (the default): the drawn segments' boundary iso-surface in the volume's values.

namespace {

// A sphere with partial-volume edges on 0.8 x 0.8 x 2 mm voxels (CT-like slices), thresholded at the midpoint.
PhantomParams partial_volume_params(double edge_width_voxels) {
  PhantomParams p;
  p.size = {44, 44, 18};
  p.spacing_mm = {0.8, 0.8, 2.0};
  p.edge_width_voxels = edge_width_voxels;
  return p;
}

std::string describe(const SphereErrors& e) {
  return "surface max " + std::to_string(e.surface_max) + " mean " + std::to_string(e.surface_mean) + " mm, depth max " +
         std::to_string(e.depth_max) + " mm, normal max " + std::to_string(e.normal_max_deg) + " mean " +
         std::to_string(e.normal_mean_deg) + " deg, roughness " + std::to_string(e.roughness) + " mm, hits " +
         std::to_string(e.hits) + ", mismatches " + std::to_string(e.label_mismatches);
}

}  // namespace

TEST_CASE("Surface mode names round-trip and the isosurface is the default", "[raycast]") {
  for (SurfaceMode m : {SurfaceMode::Isosurface, SurfaceMode::Subvoxel, SurfaceMode::Nearest})
    CHECK(surface_mode_from_name(surface_mode_name(m)) == m);
  CHECK(surface_mode_name(SurfaceMode::Isosurface) == "isosurface");
  CHECK(!surface_mode_from_name("iso"));
  CHECK(RaycastParams{}.surface == SurfaceMode::Isosurface);
}

TEST_CASE("On partial-volume data the isosurface beats the mask's terraces of 2 mm slices", "[raycast]") {
  const Sphere sphere{{0.3, -0.2, 0.1}, 11};
  for (double edge : {1.0, 2.0}) {
    const PhantomParams params = partial_volume_params(edge);
    const auto [volume, seg] = segmented(sphere, params);
    for (ViewPreset view : {ViewPreset::Superior, ViewPreset::Anterior}) {
      // 28 mm over 224 px: 8 px per 0.8 mm voxel.
      const Camera cam = sphere_camera(sphere, view, 224, 28);
      RaycastParams iso, sub;
      sub.surface = SurfaceMode::Subvoxel;
      const SphereErrors ei = compare_with_sphere(raycast(volume, seg, cam, iso), cam, sphere);
      const SphereErrors es = compare_with_sphere(raycast(volume, seg, cam, sub), cam, sphere);
      INFO("edge " << edge << " voxels, view " << view_name(view) << "\n  isosurface: " << describe(ei)
                   << "\n  subvoxel:   " << describe(es));
      CHECK(ei.hits > 14000);
      CHECK(ei.label_mismatches == 0);
      // Measured (isosurface against subvoxel), edge 1 superior: surface max 0.18 / 0.88, mean 0.072 / 0.23 mm,
      // roughness 0.047 / 0.21 mm, normal mean 2.2 / 5.4 deg; edge 1 anterior 0.14 / 0.50, 0.046 / 0.12, 0.056 /
      // 0.17, 2.1 / 3.0; edge 2 superior 0.028, 0.011, 0.016, 1.1; edge 2 anterior 0.066, 0.021, 0.022, 2.1.
      CHECK(ei.surface_max < 0.4 * es.surface_max);
      CHECK(ei.surface_mean < 0.5 * es.surface_mean);
      CHECK(ei.roughness < 0.5 * es.roughness);
      CHECK(ei.normal_mean_deg < 0.8 * es.normal_mean_deg);
      CHECK(ei.surface_max < 0.25);  // under a third of the finest spacing, an eighth of the slices
      CHECK(ei.normal_max_deg < 9);
    }
  }
}

TEST_CASE("A clip plane through a partial-volume sphere: the cut face, not an intensity edge, is still found", "[raycast]") {
  const Sphere sphere{{0, 0, 0}, 11};
  const PhantomParams params = partial_volume_params(1.5);
  const Volume volume = make_phantom(sphere, params);
  Segmentation seg = make_segmentation(volume);
  const std::uint16_t id = add_segment(seg, "half", std::nullopt, 3);
  threshold_into(seg, volume, params, id, [](const Eigen::Vector3d& p) { return p.x() <= 0; });
  // The left view looks along -x, onto the cut face at x = 0 (voxel centres at +-0.4 mm; drawn ones at x <= -0.4).
  const Camera cam = sphere_camera(sphere, ViewPreset::Left, 160, 28);
  for (SurfaceMode mode : {SurfaceMode::Isosurface, SurfaceMode::Subvoxel}) {
    RaycastParams p;
    p.surface = mode;
    const GBuffers g = raycast(volume, seg, cam, p);
    int inside = 0, hits = 0;
    double x_min = 1e9, x_max = -1e9, normal_max = 0, normal_sum = 0;
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x) {
        const Ray r = camera_ray(cam, x + 0.5, y + 0.5);
        const Eigen::Vector3d closest = r.origin_mm + r.direction * (sphere.centre_mm - r.origin_mm).dot(r.direction);
        if ((closest - sphere.centre_mm).norm() > 0.8 * sphere.radius_mm) continue;
        ++inside;
        if (!g.is_hit(x, y)) continue;
        ++hits;
        CHECK(g.segment(x, y) == id);
        x_min = std::min(x_min, static_cast<double>(g.world_mm(x, y).x()));
        x_max = std::max(x_max, static_cast<double>(g.world_mm(x, y).x()));
        const double a = angle_deg(g.normal(x, y).cast<double>(), Eigen::Vector3d::UnitX());
        normal_max = std::max(normal_max, a);
        normal_sum += a;
      }
    INFO(surface_mode_name(mode) << ": " << hits << " of " << inside << " hit, cut face at x " << x_min << ".." << x_max
                                 << " mm, normal max " << normal_max << " mean " << normal_sum / std::max(1, hits) << " deg");
    // Measured: isosurface x 0.27..0.41 mm, normal max 12.5 deg (at the rim); subvoxel -0.10..0.00, 16.2 deg.
    CHECK(hits == inside);
    // The mask's 0.5 crossing lies at x = 0; the isosurface's fallback 3 N = 0.5, 0.58 voxel (0.46 mm) further out.
    CHECK(x_min > (mode == SurfaceMode::Isosurface ? 0.15 : -0.15));
    CHECK(x_max < (mode == SurfaceMode::Isosurface ? 0.5 : 0.05));
    CHECK(normal_max < 20);
    CHECK(normal_sum / std::max(1, hits) < 4.5);  // measured 3.5 (subvoxel)
  }
}

TEST_CASE("Touching partial-volume spheres of different labels keep their labels and depths", "[raycast]") {
  const TouchingSpheres shape;  // ball a (r 12) on -x, ball b (r 9) on +x, touching at the origin
  PhantomParams params;
  params.size = {68, 36, 16};
  params.spacing_mm = {0.8, 0.8, 2.0};
  params.edge_width_voxels = 1.5;
  const Volume volume = make_phantom(shape, params);
  Segmentation seg = make_segmentation(volume);
  const std::uint16_t a = add_segment(seg, "a", std::nullopt, 1), b = add_segment(seg, "b", std::nullopt, 2);
  threshold_into(seg, volume, params, a, [](const Eigen::Vector3d& p) { return p.x() <= 0; });
  threshold_into(seg, volume, params, b, [](const Eigen::Vector3d& p) { return p.x() > 0; });
  const Camera cam = frame_box({-25, -13, -13}, {19, 13, 13}, view_rotation(ViewPreset::Anterior), Projection::Orthographic, 220, 130);
  const GBuffers g = raycast(volume, seg, cam);
  int checked = 0, wrong_label = 0;
  double depth_max = 0;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const Ray r = camera_ray(cam, x + 0.5, y + 0.5);
      const double ta = ray_sphere(r, sphere_a(shape)), tb = ray_sphere(r, sphere_b(shape));
      // Only rays that meet a ball well inside its silhouette, away from the seam (|x| > 1.5 mm).
      const auto deep = [&](const Sphere& s) {
        const Eigen::Vector3d c = r.origin_mm + r.direction * (s.centre_mm - r.origin_mm).dot(r.direction);
        return (c - s.centre_mm).norm() < 0.85 * s.radius_mm;
      };
      const bool in_a = deep(sphere_a(shape)), in_b = deep(sphere_b(shape));
      if (in_a == in_b) continue;
      const double t = in_a ? ta : tb;
      const Eigen::Vector3d p = r.origin_mm + t * r.direction;
      if (std::abs(p.x()) < 1.5) continue;
      ++checked;
      if (!g.is_hit(x, y) || g.label(x, y) != (in_a ? 1 : 2) || g.segment(x, y) != (in_a ? a : b)) {
        ++wrong_label;
        continue;
      }
      depth_max = std::max(depth_max, std::abs(static_cast<double>(g.depth_mm(x, y)) - t));
    }
  INFO(checked << " pixels checked, " << wrong_label << " wrong, depth max " << depth_max << " mm");
  CHECK(checked > 9000);
  CHECK(wrong_label == 0);
  CHECK(depth_max < 0.3);  // measured 0.18 mm
}

TEST_CASE("The isosurface does not depend on the thread count or on empty-space skipping", "[raycast]") {
  const TouchingSpheres shape;
  PhantomParams params;
  params.size = {68, 40, 20};
  params.spacing_mm = {0.8, 0.8, 2.0};
  params.edge_width_voxels = 1.5;
  params.noise_sigma = 20;
  const auto [volume, seg] = segmented(shape, params);
  Camera cam = frame_box({-25, -15, -15}, {25, 15, 15}, view_rotation(ViewPreset::Superior), Projection::Orthographic, 160, 120);
  RaycastParams fast, brute, one, three;
  brute.skip_empty_space = false;
  one.threads = 1;
  three.threads = 3;
  const GBuffers a = raycast(volume, seg, cam, fast), b = raycast(volume, seg, cam, brute);
  const GBuffers c = raycast(volume, seg, cam, one), d = raycast(volume, seg, cam, three);
  CHECK(a.label == b.label);
  double worst = 0;
  int hits = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (a.is_hit(x, y)) ++hits, worst = std::max(worst, static_cast<double>(std::abs(a.depth_mm(x, y) - b.depth_mm(x, y))));
  RaycastParams sub;
  sub.surface = SurfaceMode::Subvoxel;
  const GBuffers m = raycast(volume, seg, cam, sub);
  int mask_hits = 0;
  for (std::uint8_t l : m.label.pixels()) mask_hits += l != 0;
  INFO(hits << " hits, the mask's " << mask_hits);
  CHECK(hits > 5000);
  CHECK(std::abs(hits - mask_hits) < 0.02 * mask_hits);
  CHECK(worst < 1e-3);
  for (const GBuffers* o : {&c, &d}) {
    CHECK(a.depth_mm == o->depth_mm);  // bit for bit
    CHECK(a.normal == o->normal);
    CHECK(a.coverage == o->coverage);
    CHECK(a.label == o->label);
  }
}

TEST_CASE("Shape interpolation between coarse slices removes the treads of an under-sampled edge", "[raycast]") {
  // An edge much sharper than the 2 mm slices (a ramp of 0.3 voxel steps: 0.6 mm along z): between two slices
  // the trilinear field's crossing stays halfway over the whole gap, a flat tread per slice; shape-based
  // interpolation moves it from one slice's contour to the next instead.
  // A sphere of 14 slices' radius (a skull's is some 50 of the sample CT's).
  const Sphere sphere{{0.3, -0.2, 0.1}, 28};
  PhantomParams params = partial_volume_params(0.3);
  params.size = {80, 80, 32};
  const auto [volume, seg] = segmented(sphere, params);
  for (ViewPreset view : {ViewPreset::Anterior, ViewPreset::Left}) {
    const Camera cam = sphere_camera(sphere, view, 280, 64);
    RaycastParams linear, shape;
    shape.shape_slices = true;
    const SphereErrors el = compare_with_sphere(raycast(volume, seg, cam, linear), cam, sphere);
    const SphereErrors es = compare_with_sphere(raycast(volume, seg, cam, shape), cam, sphere);
    INFO("view " << view_name(view) << "\n  linear: " << describe(el) << "\n  shape:  " << describe(es));
    CHECK(es.hits > 14000);
    CHECK(es.label_mismatches == 0);
    // Measured (shape against linear), anterior: surface max 0.27 / 0.61 mm, mean 0.064 / 0.113, normal max
    // 3.8 / 11.8 deg, mean 1.03 / 1.50, roughness 0.42 / 0.56 mm; left alike. On a sphere of 5.5 slices'
    // radius (11 mm) the ruled surfaces' kinks cost the normals instead (mean 4.0 against 2.7 deg) and the
    // poles lose up to half a slice: hence an option, not the default.
    CHECK(es.surface_max < 0.6 * el.surface_max);
    CHECK(es.surface_mean < 0.7 * el.surface_mean);
    CHECK(es.normal_max_deg < 0.5 * el.normal_max_deg);
    CHECK(es.normal_mean_deg < 0.8 * el.normal_mean_deg);
    CHECK(es.roughness < 0.9 * el.roughness);
  }
  // Isotropic grids are left alone: the flag changes nothing there.
  PhantomParams iso;
  iso.size = {40, 40, 40};
  iso.edge_width_voxels = 1;
  const auto [v2, s2] = segmented(Sphere{{0.2, 0.1, -0.3}, 12}, iso);
  const Camera cam = sphere_camera(Sphere{{0.2, 0.1, -0.3}, 12}, ViewPreset::Anterior, 96, 30);
  RaycastParams on, off;
  on.shape_slices = true;
  off.shape_slices = false;
  const GBuffers a = raycast(v2, s2, cam, on), b = raycast(v2, s2, cam, off);
  for (int y = 0; y < cam.height_px; ++y)
    for (int x = 0; x < cam.width_px; ++x) REQUIRE(a.depth_mm(x, y) == b.depth_mm(x, y));
}

TEST_CASE("Small holes in the figure take the surface around them; large holes and the background stay", "[gbuffer][holes]") {
  // A flat 40 x 40 px hit square facing the viewer, with a 3 x 3 px hole and a 12 x 12 px hole.
  siv::GBuffers g = siv::make_empty_gbuffers(60, 60);
  for (int y = 10; y < 50; ++y)
    for (int x = 10; x < 50; ++x) {
      g.depth_mm(x, y) = 100.0f + 0.1f * static_cast<float>(x);
      g.normal(x, y) = Eigen::Vector3f(0, 0, 1);
      g.world_mm(x, y) = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), 0);
      g.label(x, y) = 1;
      g.segment(x, y) = 3;
      g.value(x, y) = 500;
      g.coverage(x, y) = 1;
    }
  const auto hole = [&](int x0, int y0, int n) {
    for (int y = y0; y < y0 + n; ++y)
      for (int x = x0; x < x0 + n; ++x) g.label(x, y) = 0, g.depth_mm(x, y) = std::numeric_limits<float>::infinity();
  };
  hole(15, 15, 3);
  hole(30, 30, 12);
  CHECK(siv::fill_small_holes(g, 0) == 0);
  CHECK(siv::fill_small_holes(g, 6.0) == 1);  // the 3 px hole (4.2 px across), not the 12 px one (17 px)
  for (int y = 15; y < 18; ++y)
    for (int x = 15; x < 18; ++x) {
      CHECK(g.label(x, y) == 1);
      CHECK(g.segment(x, y) == 3);
      CHECK(g.depth_mm(x, y) == Approx(100.0 + 0.1 * x).margin(0.11));  // the plane, inpainted from its rim
      CHECK(g.normal(x, y).z() == Approx(1));
      CHECK(g.coverage(x, y) == 1.0f);
    }
  CHECK_FALSE(g.is_hit(35, 35));  // the large hole stays
  CHECK_FALSE(g.is_hit(5, 5));    // the background touches the border: never a hole
  CHECK(siv::fill_small_holes(g, 30.0) == 1);  // now the large one
  CHECK(g.is_hit(35, 35));
  CHECK_FALSE(g.is_hit(5, 5));
}

TEST_CASE("A small island of another label inside a surface takes that surface; an island in the background stays",
          "[gbuffer][holes]") {
  siv::GBuffers g = siv::make_empty_gbuffers(60, 60);
  const auto square = [&](int x0, int y0, int n, std::uint8_t label, float depth) {
    for (int y = y0; y < y0 + n; ++y)
      for (int x = x0; x < x0 + n; ++x) {
        g.depth_mm(x, y) = depth;
        g.normal(x, y) = Eigen::Vector3f(0, 0, 1);
        g.world_mm(x, y) = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), 0);
        g.label(x, y) = label;
        g.segment(x, y) = label;
        g.value(x, y) = 500;
        g.coverage(x, y) = 1;
      }
  };
  square(10, 10, 30, 1, 100);  // the skull
  square(20, 20, 2, 2, 130);   // the brain seen through a pinhole
  square(50, 50, 3, 1, 100);   // a speck of skull in the background
  CHECK(siv::fill_small_holes(g, 6.0) == 1);
  CHECK(g.label(20, 20) == 1);
  CHECK(g.depth_mm(21, 21) == Approx(100));
  CHECK(g.label(51, 51) == 1);  // the speck stays: it is no hole
  CHECK_FALSE(g.is_hit(48, 48));
}
