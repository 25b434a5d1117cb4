// Ambient occlusion from the G-buffers (issue 19): a spherical pit (the Sphere phantom's surface seen from
// inside) in a flat surface is darker than the flat surface around it, which is open; an occluder across a
// depth step does not darken the surface behind it; the estimate means the same at twice the resolution.
#include "light/ambient_occlusion.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "light/light_map.h"
#include "phantom/phantoms.h"
#include "support/test_gbuffers.h"

namespace {

// G-buffers of a flat surface (world z = 0, facing the camera, 1 mm per px at scale 1) with a hemispherical
// pit of radius `pit_mm` at the image centre, going away from the camera; scale = px per mm. Inside the pit
// the visible point is the sphere's far side, its normal the sphere's inward one (toward the camera).
struct PitScene {
  siv::GBuffers g;
  siv::Camera camera;
  siv::Sphere pit;
};

PitScene pit_scene(int size_mm, double pit_mm, int scale) {
  PitScene s;
  const int n = size_mm * scale;
  s.g = siv::test::flat_gbuffers(n, n);
  s.camera.width_px = s.camera.height_px = n;
  s.camera.extent_mm = size_mm;
  s.camera.centre_mm = Eigen::Vector3d(0.5 * size_mm, 0.5 * size_mm, 0);
  s.pit = siv::Sphere{Eigen::Vector3d(0.5 * size_mm, 0.5 * size_mm, 0), pit_mm};
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double wx = (x + 0.5) / scale, wy = (y + 0.5) / scale;
      const double rho2 = std::pow(wx - s.pit.centre_mm.x(), 2) + std::pow(wy - s.pit.centre_mm.y(), 2);
      Eigen::Vector3d p(wx, wy, 0);
      Eigen::Vector3d normal(0, 0, -1);
      if (rho2 < pit_mm * pit_mm) {
        p.z() = std::sqrt(pit_mm * pit_mm - rho2);
        REQUIRE(std::abs(siv::signed_distance_mm(s.pit, p)) < 1e-9);
        normal = -siv::outward_normal(s.pit, p);
      }
      s.g.world_mm(x, y) = p.cast<float>();
      s.g.normal(x, y) = normal.cast<float>();
      s.g.depth_mm(x, y) = static_cast<float>(100 + p.z());
    }
  return s;
}

// Mean of `image` over the pixels whose world distance from the pit's axis lies in [lo, hi) mm.
double ring_mean(const PitScene& s, const siv::Image<float>& image, double lo, double hi) {
  double sum = 0;
  int count = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const Eigen::Vector3f p = s.g.world_mm(x, y);
      const double rho = std::hypot(p.x() - s.pit.centre_mm.x(), p.y() - s.pit.centre_mm.y());
      if (rho < lo || rho >= hi) continue;
      sum += image(x, y);
      ++count;
    }
  REQUIRE(count > 0);
  return sum / count;
}

}  // namespace

TEST_CASE("ambient occlusion: darker inside a phantom cavity than on the outer surface around it") {
  const PitScene s = pit_scene(120, 20, 1);
  const siv::Image<float> occ = siv::ambient_occlusion(s.g, s.camera, 16);
  const double inside = ring_mean(s, occ, 0, 14);        // the pit's floor and walls
  const double outside = ring_mean(s, occ, 40, 1e9);     // open flat surface, beyond the disc's reach
  INFO("inside " << inside << " outside " << outside);
  REQUIRE(outside < 0.01);
  REQUIRE(inside > 0.1);
  REQUIRE(inside > 10 * outside);
  for (float v : occ.pixels()) {
    REQUIRE(v >= 0.0f);
    REQUIRE(v <= 1.0f);
  }

  // Through the light map: the pit's floor faces the camera as the flat surface does, yet with AO it is
  // darker (the issue: a crevice no darker than open bone facing the same way), and without AO it is not.
  siv::LightParams p;
  p.theta_deg = 0;  // a frontal light: the floor and the flat surface get the same Lambert term
  p.blur_sigma_px = 0;
  const siv::LightMap plain = siv::compute_light_map(s.g, s.camera, p);
  REQUIRE(plain.ao.pixels().empty());
  p.ao_strength = 1;
  p.ao_radius_px = 16;
  const siv::LightMap lit = siv::compute_light_map(s.g, s.camera, p);
  REQUIRE(ring_mean(s, plain.raw, 0, 3) == Approx(ring_mean(s, plain.raw, 40, 1e9)).margin(0.02));
  REQUIRE(ring_mean(s, lit.raw, 0, 3) < ring_mean(s, lit.raw, 40, 1e9) - 0.05);
  REQUIRE(ring_mean(s, lit.ao, 40, 1e9) > 0.99);
}

TEST_CASE("ambient occlusion: the same at twice the resolution when the radius scales with it") {
  const PitScene coarse = pit_scene(120, 20, 1), fine = pit_scene(120, 20, 2);
  const siv::Image<float> a = siv::ambient_occlusion(coarse.g, coarse.camera, 12);
  const siv::Image<float> b = siv::ambient_occlusion(fine.g, fine.camera, 24);
  for (const auto& [lo, hi] : {std::pair{0.0, 8.0}, {8.0, 16.0}, {16.0, 20.0}, {40.0, 1e9}})
    REQUIRE(ring_mean(coarse, a, lo, hi) == Approx(ring_mean(fine, b, lo, hi)).margin(0.03));
}

TEST_CASE("ambient occlusion: an occluder far in front does not darken the surface behind it") {
  // Left half a plane 300 mm nearer the camera than the right half: an occluding contour, no crevice.
  siv::GBuffers g = siv::test::flat_gbuffers(80, 60);
  siv::Camera camera;
  camera.width_px = 80;
  camera.height_px = 60;
  camera.extent_mm = 60;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 40; ++x) {
      g.world_mm(x, y).z() = -300;
      g.depth_mm(x, y) = -200;
    }
  const siv::Image<float> occ = siv::ambient_occlusion(g, camera, 12);
  float most = 0;
  for (float v : occ.pixels()) most = std::max(most, v);
  REQUIRE(most < 1e-6f);
}

TEST_CASE("ambient occlusion: radius 0 is none, bad inputs are refused") {
  const PitScene s = pit_scene(40, 10, 1);
  const siv::Image<float> none = siv::ambient_occlusion(s.g, s.camera, 0);
  REQUIRE(none.width() == 40);
  for (float v : none.pixels()) REQUIRE(v == 0.0f);
  REQUIRE_THROWS_AS(siv::ambient_occlusion(s.g, s.camera, -1), siv::InputError);
  REQUIRE_THROWS_AS(siv::ambient_occlusion(s.g, s.camera, std::numeric_limits<double>::quiet_NaN()), siv::InputError);
  siv::GBuffers bad = s.g;
  bad.normal = siv::Image<Eigen::Vector3f>(3, 3, Eigen::Vector3f::Zero());
  REQUIRE_THROWS_AS(siv::ambient_occlusion(bad, s.camera, 4), siv::Error);
  siv::LightParams p;
  p.ao_strength = 1.5;
  REQUIRE_THROWS_AS(siv::check_light_params(p), siv::InputError);
}
