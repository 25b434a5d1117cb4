// The G-buffer caster on analytic phantoms: depth and normals of a voxelised sphere match the continuous
// sphere at 8x magnification with no stair-steps (the thesis's nearest-neighbour lookup has them), empty-space
// skipping changes nothing but the cost, the result does not depend on the thread count, and labels that are
// not drawn let rays through.
#include "gbuffer/raycast.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "phantom/phantoms.h"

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
  Segmentation seg = make_segmentation(volume);
  const std::uint16_t a = add_segment(seg, "a", std::nullopt, 1), b = add_segment(seg, "b", std::nullopt, 2);
  const Eigen::Affine3d world_from_voxel_ = volume.world_from_voxel();
  for (std::int64_t z = 0; z < 40; ++z)
    for (std::int64_t y = 0; y < 40; ++y)
      for (std::int64_t x = 0; x < 64; ++x) {
        const Eigen::Vector3d p = world_from_voxel_ * Eigen::Vector3d(double(x), double(y), double(z));
        if (is_inside(sphere_a(shape), p)) seg.labels(x, y, z) = a;
        else if (is_inside(sphere_b(shape), p)) seg.labels(x, y, z) = b;
      }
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
