// The light map (thesis 6.3): the light direction's frame, Phong values on hand-made G-buffers, and the
// mask-normalised separable Gaussian blur against a direct 2D convolution.
#include "light/light_map.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "core/rng.h"

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// G-buffers of the given size with every pixel "no hit" (built by hand: make_empty_gbuffers is another stage's).
siv::GBuffers no_hits(int width, int height) {
  siv::GBuffers g;
  g.depth_mm = siv::Image<float>(width, height, std::numeric_limits<float>::infinity());
  g.normal = siv::Image<Eigen::Vector3f>(width, height, Eigen::Vector3f::Zero());
  g.world_mm = siv::Image<Eigen::Vector3f>(width, height, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  g.label = siv::Image<std::uint8_t>(width, height, 0);
  g.segment = siv::Image<std::uint16_t>(width, height, 0);
  g.value = siv::Image<float>(width, height, std::numeric_limits<float>::quiet_NaN());
  g.coverage = siv::Image<float>(width, height, 0.0f);
  return g;
}

void set_hit(siv::GBuffers& g, int x, int y, const Eigen::Vector3d& normal, double value = 0,
             const Eigen::Vector3d& world_mm = Eigen::Vector3d::Zero()) {
  g.label(x, y) = 1;
  g.segment(x, y) = 1;
  g.depth_mm(x, y) = 100;
  g.normal(x, y) = normal.normalized().cast<float>();
  g.world_mm(x, y) = world_mm.cast<float>();
  g.value(x, y) = static_cast<float>(value);
  g.coverage(x, y) = 1;
}

// An anterior view of LPS world, built by hand: the camera looks along +y (posterior), the image's right is
// the patient's left (+x), the image's down is inferior (-z).
siv::Camera anterior_camera() {
  Eigen::Matrix3d world_from_camera;
  world_from_camera.col(0) = Eigen::Vector3d(1, 0, 0);
  world_from_camera.col(1) = Eigen::Vector3d(0, 0, -1);
  world_from_camera.col(2) = Eigen::Vector3d(0, 1, 0);
  siv::Camera c;
  c.world_from_camera = Eigen::Quaterniond(world_from_camera);
  return c;
}

siv::LightParams no_blur() {
  siv::LightParams p;
  p.blur_sigma_px = 0;
  return p;
}

// Direct 2D normalised convolution with the kernel of equation 6.4, radius ceil(3 sigma), over the pixels
// inside the image and the mask.
float direct_blur(const siv::Image<float>& image, double sigma, const siv::Image<std::uint8_t>* mask, int x, int y) {
  if (mask && (*mask)(x, y) == 0) return 0;
  const int r = static_cast<int>(std::ceil(3 * sigma));
  double num = 0, den = 0;
  for (int j = -r; j <= r; ++j)
    for (int i = -r; i <= r; ++i) {
      if (!image.contains(x + i, y + j) || (mask && (*mask)(x + i, y + j) == 0)) continue;
      const double w = std::exp(-(i * i + j * j) / (2 * sigma * sigma));
      num += w * image(x + i, y + j);
      den += w;
    }
  return static_cast<float>(num / den);
}

siv::Image<float> random_image(int width, int height, std::uint64_t seed) {
  siv::Image<float> image(width, height);
  siv::Pcg32 rng = siv::derive_stream(seed, 11);
  for (float& v : image.pixels()) v = static_cast<float>(rng.uniform());
  return image;
}

siv::Image<std::uint8_t> random_mask(int width, int height, std::uint64_t seed) {
  siv::Image<std::uint8_t> mask(width, height);
  siv::Pcg32 rng = siv::derive_stream(seed, 12);
  for (auto& m : mask.pixels()) m = rng.uniform() < 0.7 ? 1 : 0;
  return mask;
}

}  // namespace

TEST_CASE("light_direction follows the camera's image frame", "[light]") {
  const siv::Camera camera = anterior_camera();
  // (90, 0) rakes from the image's left: the patient's right, world -x.
  REQUIRE((siv::light_direction(camera, 90, 0) - Eigen::Vector3d(-1, 0, 0)).norm() < 1e-12);
  // (90, 90) comes from the image's top: superior, world +z.
  REQUIRE((siv::light_direction(camera, 90, 90) - Eigen::Vector3d(0, 0, 1)).norm() < 1e-12);
  // (0, any) points toward the viewer: anterior, world -y; (180, any) away from it.
  for (double phi : {0.0, 37.0, 90.0, -120.0}) {
    REQUIRE((siv::light_direction(camera, 0, phi) - Eigen::Vector3d(0, -1, 0)).norm() < 1e-12);
    REQUIRE((siv::light_direction(camera, 180, phi) - Eigen::Vector3d(0, 1, 0)).norm() < 1e-12);
  }
  // Halfway: (45, 0) bisects the viewer and the image's left.
  REQUIRE((siv::light_direction(camera, 45, 0) - Eigen::Vector3d(-1, -1, 0).normalized()).norm() < 1e-12);
  // Always a unit vector, with the angle theta from the viewer direction, for any rotation.
  siv::Camera rotated;
  rotated.world_from_camera = Eigen::Quaterniond(Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Vector3d toward_viewer = -(rotated.world_from_camera * Eigen::Vector3d::UnitZ());
  siv::Pcg32 rng = siv::derive_stream(5, 1);
  for (int i = 0; i < 100; ++i) {
    const double theta = rng.uniform(0, 180), phi = rng.uniform(-360, 360);
    const Eigen::Vector3d l = siv::light_direction(rotated, theta, phi);
    REQUIRE(l.norm() == Approx(1).margin(1e-12));
    REQUIRE(std::acos(std::clamp(l.dot(toward_viewer), -1.0, 1.0)) * 180 / 3.14159265358979323846 ==
            Approx(theta).margin(1e-6));
  }
}

TEST_CASE("The light map is Lambertian with ambient, 0 where nothing was hit", "[light]") {
  siv::Camera camera;  // identity: toward the viewer is world -z, the image's left world -x
  siv::GBuffers g = no_hits(4, 1);
  set_hit(g, 0, 0, {-1, 0, 0});                                    // faces the light
  set_hit(g, 1, 0, {0, 0, -1});                                    // faces the viewer, grazing the light
  set_hit(g, 2, 0, {-std::cos(1.0471975511965976), 0, -std::sin(1.0471975511965976)});  // 60 deg off the light
  siv::LightParams p = no_blur();
  p.ambient = 0.1;
  p.diffuse = 0.8;
  const siv::LightMap map = siv::compute_light_map(g, camera, p);
  REQUIRE(map.raw(0, 0) == Approx(0.9).margin(1e-6));
  REQUIRE(map.raw(1, 0) == Approx(0.1).margin(1e-6));
  REQUIRE(map.raw(2, 0) == Approx(0.1 + 0.8 * 0.5).margin(1e-6));
  REQUIRE(map.raw(3, 0) == 0.0f);
  REQUIRE(map.blurred == map.raw);  // sigma 0

  // A normal facing away from the light gets the ambient term only, not a negative diffuse one.
  siv::GBuffers back = no_hits(1, 1);
  set_hit(back, 0, 0, {1, 0, 0});
  REQUIRE(siv::compute_light_map(back, camera, p).raw(0, 0) == Approx(0.1).margin(1e-6));
}

TEST_CASE("The light map clamps to 0..1", "[light]") {
  siv::GBuffers g = no_hits(2, 1);
  set_hit(g, 0, 0, {-1, 0, 0});
  set_hit(g, 1, 0, {1, 0, 0});
  siv::LightParams p = no_blur();
  p.ambient = 0.7;
  p.diffuse = 0.9;
  p.specular = 2;
  const siv::LightMap map = siv::compute_light_map(g, siv::Camera{}, p);
  REQUIRE(map.raw(0, 0) == 1.0f);
  REQUIRE(map.raw(1, 0) == Approx(0.7).margin(1e-6));
  for (float v : map.raw.pixels()) REQUIRE((v >= 0 && v <= 1));
}

TEST_CASE("The specular highlight of a sphere lies where the normal bisects light and viewer", "[light]") {
  const int size = 81;
  const double centre = size / 2.0, radius = 36;
  siv::GBuffers g = no_hits(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double u = (x + 0.5 - centre) / radius, v = (y + 0.5 - centre) / radius;
      if (u * u + v * v >= 1) continue;
      set_hit(g, x, y, {u, v, -std::sqrt(1 - u * u - v * v)});  // camera = world: the visible half faces -z
    }
  siv::LightParams p = no_blur();
  p.ambient = 0;
  p.diffuse = 0;
  p.specular = 1;
  p.specular_exponent = 50;
  for (const auto& [theta, phi] : std::vector<std::pair<double, double>>{{50, 0}, {60, 90}, {30, 225}}) {
    const siv::Camera camera;
    int best_x = 0, best_y = 0;
    p.theta_deg = theta;
    p.phi_deg = phi;
    const siv::LightMap lit = siv::compute_light_map(g, camera, p);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        if (lit.raw(x, y) > lit.raw(best_x, best_y)) best_x = x, best_y = y;
    const Eigen::Vector3d half = (siv::light_direction(camera, theta, phi) + Eigen::Vector3d(0, 0, -1)).normalized();
    INFO("theta " << theta << " phi " << phi << ": brightest pixel " << best_x << ", " << best_y);
    REQUIRE(lit.raw(best_x, best_y) > 0.95f);  // the pixel grid misses the exact peak by under half a px
    REQUIRE(std::abs(best_x + 0.5 - (centre + radius * half.x())) < 1.0);
    REQUIRE(std::abs(best_y + 0.5 - (centre + radius * half.y())) < 1.0);
  }
}

TEST_CASE("A surface facing away from the light has no highlight", "[light]") {
  // n.l < 0 but r.v > 0: only a back-facing normal can do this; the plain formula would light it.
  siv::GBuffers g = no_hits(1, 1);
  set_hit(g, 0, 0, {0.6, 0, 0.8});
  siv::LightParams p = no_blur();
  p.ambient = 0.2;
  p.specular = 1;
  REQUIRE(siv::compute_light_map(g, siv::Camera{}, p).raw(0, 0) == Approx(0.2).margin(1e-6));
}

TEST_CASE("Perspective specular uses the direction from each hit to the eye", "[light]") {
  // A flat wall facing the camera, lit from the viewer: with orthographic rays every pixel reflects the light
  // straight back; with perspective only the pixel under the eye does, and the highlight falls off outward.
  const int size = 21;
  siv::GBuffers g = no_hits(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) set_hit(g, x, y, {0, 0, -1}, 0, {(x - 10) * 5.0, (y - 10) * 5.0, 0.0});
  siv::LightParams p = no_blur();
  p.theta_deg = 0;
  p.ambient = 0;
  p.diffuse = 0;
  p.specular = 1;
  p.specular_exponent = 10;
  siv::Camera camera;
  camera.centre_mm = Eigen::Vector3d::Zero();
  camera.distance_mm = 100;
  const siv::LightMap ortho = siv::compute_light_map(g, camera, p);
  for (float v : ortho.raw.pixels()) REQUIRE(v == Approx(1).margin(1e-6));
  camera.projection = siv::Projection::Perspective;
  const siv::LightMap persp = siv::compute_light_map(g, camera, p);
  REQUIRE(persp.raw(10, 10) == Approx(1).margin(1e-6));
  // At (x, y) mm from the axis, the eye is at angle a with cos a = 100 / sqrt(100^2 + x^2 + y^2) off the normal,
  // and r = n, so r.v = cos a.
  const double cos_corner = 100 / std::sqrt(100.0 * 100 + 2 * 50.0 * 50);
  REQUIRE(persp.raw(0, 0) == Approx(std::pow(cos_corner, 10)).margin(1e-5));
  for (int x = 11; x < size; ++x) REQUIRE(persp.raw(x, 10) < persp.raw(x - 1, 10));
}

TEST_CASE("value_weight scales the light by the value over the hits' range", "[light]") {
  siv::GBuffers g = no_hits(4, 1);
  set_hit(g, 0, 0, {-1, 0, 0}, 10);
  set_hit(g, 1, 0, {-1, 0, 0}, 20);
  set_hit(g, 2, 0, {-1, 0, 0}, 30);
  g.value(3, 0) = 1000;  // not a hit: outside the range
  siv::LightParams p = no_blur();
  p.ambient = 0;
  p.diffuse = 0.8;
  p.value_weight = 1;
  siv::LightMap map = siv::compute_light_map(g, siv::Camera{}, p);
  REQUIRE(map.raw(0, 0) == Approx(0).margin(1e-6));
  REQUIRE(map.raw(1, 0) == Approx(0.4).margin(1e-6));
  REQUIRE(map.raw(2, 0) == Approx(0.8).margin(1e-6));
  REQUIRE(map.raw(3, 0) == 0.0f);
  p.value_weight = 0.5;
  map = siv::compute_light_map(g, siv::Camera{}, p);
  REQUIRE(map.raw(0, 0) == Approx(0.4).margin(1e-6));
  REQUIRE(map.raw(1, 0) == Approx(0.6).margin(1e-6));
  REQUIRE(map.raw(2, 0) == Approx(0.8).margin(1e-6));
  p.value_weight = 1.5;
  REQUIRE_THROWS_AS(siv::compute_light_map(g, siv::Camera{}, p), siv::InputError);
}

TEST_CASE("The blurred light map stays on the hits", "[light]") {
  siv::GBuffers g = no_hits(30, 20);
  for (int y = 5; y < 15; ++y)
    for (int x = 5; x < 25; ++x) set_hit(g, x, y, {-1.0, (y % 2) * 0.5, -0.3});
  siv::LightParams p;
  p.blur_sigma_px = 2;
  const siv::LightMap map = siv::compute_light_map(g, siv::Camera{}, p);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 30; ++x)
      if (!g.is_hit(x, y)) REQUIRE(map.blurred(x, y) == 0.0f);
  siv::Image<std::uint8_t> mask(30, 20, 0);
  for (int y = 5; y < 15; ++y)
    for (int x = 5; x < 25; ++x) mask(x, y) = 1;
  for (int y = 5; y < 15; ++y)
    for (int x = 5; x < 25; ++x) REQUIRE(map.blurred(x, y) == Approx(direct_blur(map.raw, 2, &mask, x, y)).margin(1e-5));
}

TEST_CASE("gaussian_blur preserves a constant, also at the image's edge", "[light][blur]") {
  const siv::Image<float> image(37, 23, 0.625f);
  for (double sigma : {0.5, 1.0, 3.0, 20.0}) {
    const siv::Image<float> out = siv::gaussian_blur(image, sigma);
    for (float v : out.pixels()) REQUIRE(v == Approx(0.625).margin(1e-6));
  }
}

TEST_CASE("gaussian_blur without a mask preserves the sum of content away from the edge", "[light][blur]") {
  siv::Image<float> image(64, 48, 0.0f);
  siv::Pcg32 rng = siv::derive_stream(6, 1);
  for (int y = 20; y < 28; ++y)
    for (int x = 25; x < 39; ++x) image(x, y) = static_cast<float>(rng.uniform());
  double before = 0, after = 0;
  for (float v : image.pixels()) before += v;
  const siv::Image<float> out = siv::gaussian_blur(image, 2.5);  // radius 8: the content lies 20 px or more from every edge
  for (float v : out.pixels()) after += v;
  REQUIRE(after == Approx(before).epsilon(1e-5));
  REQUIRE(out != image);
}

TEST_CASE("gaussian_blur matches a direct 2D convolution on random data", "[light][blur]") {
  const siv::Image<float> image = random_image(41, 29, 1);
  const siv::Image<std::uint8_t> mask = random_mask(41, 29, 1);
  for (double sigma : {0.4, 1.0, 2.7}) {
    const siv::Image<float> plain = siv::gaussian_blur(image, sigma);
    const siv::Image<float> masked = siv::gaussian_blur(image, sigma, &mask);
    for (int y = 0; y < 29; ++y)
      for (int x = 0; x < 41; ++x) {
        INFO("sigma " << sigma << " pixel " << x << ", " << y);
        REQUIRE(plain(x, y) == Approx(direct_blur(image, sigma, nullptr, x, y)).margin(1e-5));
        REQUIRE(masked(x, y) == Approx(direct_blur(image, sigma, &mask, x, y)).margin(1e-5));
      }
  }
}

TEST_CASE("gaussian_blur on a large image is deterministic and matches the direct convolution", "[light][blur]") {
  // Over 2^16 pixels: the tiles run on several threads where the machine has them.
  const siv::Image<float> image = random_image(403, 317, 2);
  const siv::Image<std::uint8_t> mask = random_mask(403, 317, 2);
  const siv::Image<float> a = siv::gaussian_blur(image, 1.5, &mask);
  const siv::Image<float> b = siv::gaussian_blur(image, 1.5, &mask);
  REQUIRE(a == b);
  siv::Pcg32 rng = siv::derive_stream(7, 1);
  for (int i = 0; i < 300; ++i) {
    const int x = static_cast<int>(rng.uniform(0, 403)), y = static_cast<int>(rng.uniform(0, 317));
    REQUIRE(a(x, y) == Approx(direct_blur(image, 1.5, &mask, x, y)).margin(1e-5));
  }
}

TEST_CASE("Masked gaussian_blur keeps a constant region constant up to its edge and writes 0 outside",
          "[light][blur]") {
  // A disc of 0.8 on a background of 5: the background must not bleed into the disc.
  siv::Image<float> image(40, 40, 5.0f);
  siv::Image<std::uint8_t> mask(40, 40, 0);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x)
      if ((x - 17) * (x - 17) + (y - 21) * (y - 21) < 12 * 12) {
        image(x, y) = 0.8f;
        mask(x, y) = 1;
      }
  const siv::Image<float> out = siv::gaussian_blur(image, 3, &mask);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      if (mask(x, y)) REQUIRE(out(x, y) == Approx(0.8).margin(1e-6));
      else REQUIRE(out(x, y) == 0.0f);
    }
}

TEST_CASE("gaussian_blur with sigma 0 is the identity under the mask", "[light][blur]") {
  const siv::Image<float> image = random_image(13, 9, 3);
  REQUIRE(siv::gaussian_blur(image, 0) == image);
  const siv::Image<std::uint8_t> mask = random_mask(13, 9, 3);
  const siv::Image<float> out = siv::gaussian_blur(image, 0, &mask);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 13; ++x) REQUIRE(out(x, y) == (mask(x, y) ? image(x, y) : 0.0f));
}

TEST_CASE("gaussian_blur refuses a bad sigma or a mask of the wrong size", "[light][blur]") {
  const siv::Image<float> image(8, 8, 1.0f);
  REQUIRE_THROWS_AS(siv::gaussian_blur(image, -1), siv::Error);
  REQUIRE_THROWS_AS(siv::gaussian_blur(image, kNaN), siv::Error);
  const siv::Image<std::uint8_t> mask(7, 8, 1);
  REQUIRE_THROWS_AS(siv::gaussian_blur(image, 1, &mask), siv::Error);
  // A kernel far wider than the image is cut at the image's size and still averages.
  const siv::Image<float> out = siv::gaussian_blur(image, 1e6);
  for (float v : out.pixels()) REQUIRE(v == Approx(1).margin(1e-6));
}

// Issue 19: lighting as illustrators light, and the blur that keeps to each surface.

namespace {

// An orthographic sphere of radius r px filling an n x n image, seen by the anterior camera: analytic normals
// (camera-space (cx, cy, -sqrt(1 - cx^2 - cy^2)) rotated to world), depth 100 - r_mm sqrt(...) in mm.
siv::GBuffers sphere_gbuffers(int n, double r_px, const siv::Camera& camera) {
  siv::GBuffers g = no_hits(n, n);
  const double c = n / 2.0, px_mm = siv::mm_per_px(camera);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double cx = (x + 0.5 - c) / r_px, cy = (y + 0.5 - c) / r_px, s2 = cx * cx + cy * cy;
      if (s2 >= 1) continue;
      const double cz = -std::sqrt(1 - s2);
      set_hit(g, x, y, camera.world_from_camera * Eigen::Vector3d(cx, cy, cz));
      g.depth_mm(x, y) = static_cast<float>(100 + cz * r_px * px_mm);
    }
  return g;
}

siv::Camera sized(siv::Camera c, int n) {
  c.width_px = c.height_px = n;
  c.extent_mm = n;  // 1 mm per px
  return c;
}

}  // namespace

TEST_CASE("The fill light gives the shadow side of a sphere a gradient toward its far contour", "[light][fill]") {
  const int n = 101;
  const siv::Camera camera = sized(anterior_camera(), n);
  const siv::GBuffers g = sphere_gbuffers(n, 48, camera);
  siv::LightParams p = no_blur();  // key from the image's left (theta 90, phi 0); its shadow is the right half
  p.ambient = 0.1;
  p.diffuse = 0.9;
  const siv::LightMap thesis = siv::compute_light_map(g, camera, p);
  p.fill = 0.3;
  p.wrap = 0.15;
  const siv::LightMap lit = siv::compute_light_map(g, camera, p);

  // Along the horizontal through the centre, the shadow side (the key's wrapped term is 0 where
  // s = n_x > wrap) is one flat ambient plateau with the thesis's light ...
  const int y = n / 2;
  std::vector<float> shadow_thesis, shadow_lit;
  for (int x = 0; x < n; ++x) {
    if (!g.is_hit(x, y)) continue;
    const double s = (x + 0.5 - n / 2.0) / 48;
    if (s <= 0.2) continue;
    shadow_thesis.push_back(thesis.raw(x, y));
    shadow_lit.push_back(lit.raw(x, y));
  }
  REQUIRE(shadow_lit.size() > 20);
  const auto [t_lo, t_hi] = std::minmax_element(shadow_thesis.begin(), shadow_thesis.end());
  REQUIRE(*t_hi - *t_lo < 1e-6);
  REQUIRE(*t_lo == Approx(0.1).margin(1e-6));
  // ... and with the fill it never darkens toward the contour, and the rim is lit well above the core shadow.
  for (std::size_t i = 1; i < shadow_lit.size(); ++i) REQUIRE(shadow_lit[i] >= shadow_lit[i - 1] - 1e-6f);
  REQUIRE(shadow_lit.back() - shadow_lit.front() > 0.15);
  REQUIRE(shadow_lit.front() == Approx(0.1).margin(0.02));  // the core shadow stays dark
  // The lit side is unchanged by the fill (it faces away from it) where the key still lights it fully.
  REQUIRE(lit.raw(n / 2 - 30, y) == Approx(std::min(1.0, 0.1 + 0.9 * (30.0 / 48 + 0.15) / 1.15)).margin(1e-5));
}

TEST_CASE("wrap moves the terminator past 90 degrees and keeps the light monotone in n.l", "[light][fill]") {
  siv::Camera camera;  // identity: the image's left is world -x
  siv::GBuffers g = no_hits(5, 1);
  const double angles[] = {0, 60, 90, 100, 120};  // angle between normal and light, degrees
  for (int i = 0; i < 5; ++i) {
    const double a = angles[i] * 3.14159265358979323846 / 180;
    set_hit(g, i, 0, Eigen::Vector3d(-std::cos(a), 0, -std::sin(a)));
  }
  siv::LightParams p = no_blur();
  p.ambient = 0;
  p.diffuse = 1;
  p.wrap = 0.25;
  const siv::LightMap m = siv::compute_light_map(g, camera, p);
  REQUIRE(m.raw(0, 0) == Approx(1).margin(1e-6));
  REQUIRE(m.raw(2, 0) == Approx(0.25 / 1.25).margin(1e-6));  // at 90 degrees, lit by the wrap
  REQUIRE(m.raw(3, 0) > 0);                                  // 100 degrees: still lit
  REQUIRE(m.raw(4, 0) == 0);                                 // 120 degrees: cos = -0.5 < -wrap
  for (int i = 1; i < 5; ++i) REQUIRE(m.raw(i, 0) < m.raw(i - 1, 0));
}

TEST_CASE("The edge-aware blur leaves a depth step's two sides apart", "[light][blur][edges]") {
  const int n = 40;
  const siv::Camera camera = sized(anterior_camera(), n);
  const Eigen::Vector3d toward_viewer = camera.world_from_camera * Eigen::Vector3d(0, 0, -1);
  siv::GBuffers g = no_hits(n, n);
  siv::Image<float> light(n, n, 0.0f);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      set_hit(g, x, y, toward_viewer);
      const bool is_near = x < n / 2;  // a facing plane in front of another, 20 mm (20 px) behind
      g.depth_mm(x, y) = is_near ? 100.0f : 120.0f;
      light(x, y) = is_near ? 0.9f : 0.2f;
    }
  const double sigma = 3;
  const siv::Image<float> plain = siv::gaussian_blur(light, sigma);
  const siv::Image<float> kept = siv::edge_aware_blur(light, sigma, g, siv::surface_links(g, camera));
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) REQUIRE(kept(x, y) == Approx(light(x, y)).margin(1e-6));
  // The plain blur mixes them at the step (the halo the edge-aware one removes).
  REQUIRE(plain(n / 2 - 1, n / 2) < 0.9f - 0.2f);
  REQUIRE(plain(n / 2, n / 2) > 0.2f + 0.2f);

  // The same for a label boundary at one depth.
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      g.depth_mm(x, y) = 100;
      if (x >= n / 2) g.label(x, y) = 2;
    }
  const siv::Image<float> by_label = siv::edge_aware_blur(light, sigma, g, siv::surface_links(g, camera));
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) REQUIRE(by_label(x, y) == Approx(light(x, y)).margin(1e-6));
}

TEST_CASE("The edge-aware blur blurs a steep smooth surface as the plain blur does", "[light][blur][edges]") {
  // A plane tilted 75 degrees about the image's vertical: depth grows 3.7 mm per px, as its normals predict.
  const int n = 32;
  const siv::Camera camera = sized(anterior_camera(), n);
  const double a = 75 * 3.14159265358979323846 / 180;
  const Eigen::Vector3d normal = camera.world_from_camera * Eigen::Vector3d(-std::sin(a), 0, -std::cos(a));
  siv::GBuffers g = no_hits(n, n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      set_hit(g, x, y, normal);
      g.depth_mm(x, y) = static_cast<float>(100 + x * std::tan(a));
    }
  const siv::SurfaceLinks links = siv::surface_links(g, camera);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      if (x + 1 < n) REQUIRE(links.right(x, y) == 1);
      if (y + 1 < n) REQUIRE(links.down(x, y) == 1);
    }
  const siv::Image<float> image = random_image(n, n, 3);
  const siv::Image<float> plain = siv::gaussian_blur(image, 2.0);
  const siv::Image<float> aware = siv::edge_aware_blur(image, 2.0, g, links);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) REQUIRE(aware(x, y) == Approx(plain(x, y)).margin(1e-5));
}

TEST_CASE("The light map's blur follows blur_stops_at_edges", "[light][blur][edges]") {
  const int n = 101;
  const siv::Camera camera = sized(anterior_camera(), n);
  siv::GBuffers g = sphere_gbuffers(n, 30, camera);
  // A second, facing plane far behind the sphere: its pixels next to the sphere's rim must keep their light.
  const Eigen::Vector3d toward_viewer = camera.world_from_camera * Eigen::Vector3d(0, 0, -1);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if (!g.is_hit(x, y)) {
        set_hit(g, x, y, toward_viewer);
        g.depth_mm(x, y) = 300;
      }
  siv::LightParams p;  // key from the left, raking: the plane behind is lit at ambient + 0 = 0.15
  p.blur_sigma_px = 2;
  p.blur_stops_at_edges = true;
  const siv::LightMap kept = siv::compute_light_map(g, camera, p);
  p.blur_stops_at_edges = false;
  const siv::LightMap plain = siv::compute_light_map(g, camera, p);
  float kept_shift = 0, plain_shift = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if (g.depth_mm(x, y) == 300) {
        kept_shift = std::max(kept_shift, std::abs(kept.blurred(x, y) - kept.raw(x, y)));
        plain_shift = std::max(plain_shift, std::abs(plain.blurred(x, y) - plain.raw(x, y)));
      }
  REQUIRE(kept_shift < 1e-6f);
  REQUIRE(plain_shift > 0.1f);
}
