// Gradient estimation (thesis 6.3.1): exactness on linear fields, and accuracy of 4D linear regression against
// central differences on the Marschner–Lobb signal and a noisy sphere, measured against the analytic truth.
#include "gbuffer/gradient.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "core/rng.h"
#include "phantom/phantoms.h"
#include "volume/volume.h"

namespace {

using siv::GradientMethod;

constexpr double kDegPerRad = 57.29577951308232;
constexpr double kPi = 3.14159265358979323846;

siv::Array3<float> to_float(const siv::Volume& v) {
  return siv::visit_voxels(v, [](const auto& a) {
    siv::Array3<float> f(a.size());
    for (std::int64_t i = 0; i < a.count(); ++i) f.data()[static_cast<std::size_t>(i)] = static_cast<float>(a.data()[static_cast<std::size_t>(i)]);
    return f;
  });
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double na = a.norm(), nb = b.norm();
  if (na == 0 || nb == 0) return 180;
  return std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0)) * kDegPerRad;
}

struct ErrorStats {
  double mean = 0, p95 = 0;
  std::size_t count = 0;
};

ErrorStats stats_of(std::vector<double> errors) {
  ErrorStats s;
  s.count = errors.size();
  if (errors.empty()) return s;
  for (double e : errors) s.mean += e;
  s.mean /= static_cast<double>(errors.size());
  const auto k = static_cast<std::size_t>(0.95 * static_cast<double>(errors.size() - 1));
  std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(k), errors.end());
  s.p95 = errors[k];
  return s;
}

// World mm of continuous voxel position p for the phantoms' geometry (grid centre at world 0).
Eigen::Vector3d world_of(const siv::Volume& v, const Eigen::Vector3d& p_voxel) { return v.world_from_voxel() * p_voxel; }
Eigen::Vector3d voxel_of(const siv::Volume& v, const Eigen::Vector3d& p_mm) { return v.world_from_voxel().inverse() * p_mm; }

}  // namespace

TEST_CASE("Both gradient methods are exact on a linear field with anisotropic spacing", "[gradient]") {
  const siv::Size3 size{7, 6, 5};
  const Eigen::Vector3d spacing(0.7, 1.3, 2.1);
  const Eigen::Vector3d slope(3.0, -2.0, 0.5);  // field units per mm
  siv::Array3<float> field(size);
  for (std::int64_t z = 0; z < size.z; ++z)
    for (std::int64_t y = 0; y < size.y; ++y)
      for (std::int64_t x = 0; x < size.x; ++x) {
        const Eigen::Vector3d p_mm(x * spacing.x(), y * spacing.y(), z * spacing.z());
        field(x, y, z) = static_cast<float>(10.0 + slope.dot(p_mm));
      }
  for (GradientMethod method : {GradientMethod::Regression, GradientMethod::CentralDifference}) {
    INFO(siv::gradient_method_name(method));
    // Every voxel, the borders and corners included.
    for (std::int64_t z = 0; z < size.z; ++z)
      for (std::int64_t y = 0; y < size.y; ++y)
        for (std::int64_t x = 0; x < size.x; ++x) {
          const Eigen::Vector3d g = siv::voxel_gradient(field, spacing, x, y, z, method);
          INFO("voxel " << x << " " << y << " " << z << " gradient " << g.transpose());
          REQUIRE((g - slope).norm() < 1e-4);
        }
    // Continuous positions, some outside the grid (clamped).
    siv::Pcg32 rng = siv::derive_stream(1, 1);
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d p(rng.uniform(-1, 7), rng.uniform(-1, 6), rng.uniform(-1, 5));
      const Eigen::Vector3d g = siv::gradient_at(field, spacing, p, method);
      INFO("position " << p.transpose() << " gradient " << g.transpose());
      REQUIRE((g - slope).norm() < 1e-4);
    }
  }
}

TEST_CASE("trilinear reproduces a linear field and clamps outside the grid", "[gradient]") {
  siv::Array3<float> field(siv::Size3{4, 3, 5});
  for (std::int64_t z = 0; z < 5; ++z)
    for (std::int64_t y = 0; y < 3; ++y)
      for (std::int64_t x = 0; x < 4; ++x) field(x, y, z) = static_cast<float>(1 + 2 * x - 3 * y + 0.5 * z);
  const auto exact = [](const Eigen::Vector3d& p) { return 1 + 2 * p.x() - 3 * p.y() + 0.5 * p.z(); };
  siv::Pcg32 rng = siv::derive_stream(2, 1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(rng.uniform(0, 3), rng.uniform(0, 2), rng.uniform(0, 4));
    REQUIRE(siv::trilinear(field, p) == Approx(exact(p)).margin(1e-4));
  }
  REQUIRE(siv::trilinear(field, {3, 2, 4}) == Approx(exact({3, 2, 4})));
  REQUIRE(siv::trilinear(field, {-5, 1, 2}) == Approx(exact({0, 1, 2})));
  REQUIRE(siv::trilinear(field, {1.5, 9, 7}) == Approx(exact({1.5, 2, 4})));
}

TEST_CASE("A grid one voxel thick has a zero gradient component along that axis", "[gradient]") {
  siv::Array3<float> field(siv::Size3{5, 1, 4});
  for (std::int64_t z = 0; z < 4; ++z)
    for (std::int64_t x = 0; x < 5; ++x) field(x, 0, z) = static_cast<float>(2 * x + z);
  for (GradientMethod method : {GradientMethod::Regression, GradientMethod::CentralDifference}) {
    const Eigen::Vector3d g = siv::voxel_gradient(field, Eigen::Vector3d::Ones(), 2, 0, 0, method);
    REQUIRE((g - Eigen::Vector3d(2, 0, 1)).norm() < 1e-9);
    const Eigen::Vector3d h = siv::gradient_at(field, Eigen::Vector3d::Ones(), {1.3, 0.4, 2.2}, method);
    REQUIRE((h - Eigen::Vector3d(2, 0, 1)).norm() < 1e-9);
  }
  REQUIRE_THROWS_AS(siv::voxel_gradient(field, Eigen::Vector3d::Ones(), 5, 0, 0, GradientMethod::Regression),
                    siv::Error);
  REQUIRE_THROWS_AS(siv::gradient_at(field, Eigen::Vector3d(1, 0, 1), {1, 0, 1}, GradientMethod::Regression),
                    siv::Error);
}

namespace {

struct MethodErrors {
  ErrorStats at_voxels, off_grid;
};

// Angular error of `method` against the analytic Marschner–Lobb gradient (the default signal, f_m = 6,
// alpha = 0.25, values in 0..1, plus Gaussian noise of `noise_sigma`), at the voxels two or more voxels inside
// the grid and at random continuous positions there, skipping points whose analytic gradient is under 5 %
// of the largest radial slope (its direction is ill-defined there).
MethodErrors marschner_lobb_errors(std::int64_t samples, double noise_sigma, GradientMethod method) {
  const siv::MarschnerLobb ml;
  siv::PhantomParams params = siv::marschner_lobb_grid(ml, samples);
  params.noise_sigma = noise_sigma;
  params.seed = 3;
  const siv::Volume volume = siv::make_phantom(ml, params);
  const siv::Array3<float> field = to_float(volume);
  const double tiny = 0.05 * (ml.alpha * kPi * kPi * ml.f_m / (2 * (1 + ml.alpha)));
  std::vector<double> at_voxels, off_grid;
  for (std::int64_t z = 2; z < samples - 2; ++z)
    for (std::int64_t y = 2; y < samples - 2; ++y)
      for (std::int64_t x = 2; x < samples - 2; ++x) {
        const Eigen::Vector3d p(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z));
        const Eigen::Vector3d truth = siv::marschner_lobb_gradient(ml, world_of(volume, p));
        if (truth.norm() < tiny) continue;
        at_voxels.push_back(angle_deg(siv::voxel_gradient(field, volume.spacing_mm, x, y, z, method), truth));
      }
  siv::Pcg32 rng = siv::derive_stream(3, static_cast<std::uint64_t>(samples));
  const double hi = static_cast<double>(samples - 3);
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d p(rng.uniform(2, hi), rng.uniform(2, hi), rng.uniform(2, hi));
    const Eigen::Vector3d truth = siv::marschner_lobb_gradient(ml, world_of(volume, p));
    if (truth.norm() < tiny) continue;
    off_grid.push_back(angle_deg(siv::gradient_at(field, volume.spacing_mm, p, method), truth));
  }
  return {stats_of(std::move(at_voxels)), stats_of(std::move(off_grid))};
}

void report(const char* what, const MethodErrors& reg, const MethodErrors& cen) {
  WARN(what << " voxels (" << reg.at_voxels.count << " pts): regression mean " << reg.at_voxels.mean << " p95 "
            << reg.at_voxels.p95 << " deg; central mean " << cen.at_voxels.mean << " p95 " << cen.at_voxels.p95
            << " deg");
  WARN(what << " off-grid (" << reg.off_grid.count << " pts): regression mean " << reg.off_grid.mean << " p95 "
            << reg.off_grid.p95 << " deg; central mean " << cen.off_grid.mean << " p95 " << cen.off_grid.p95
            << " deg");
}

}  // namespace

// What the Marschner–Lobb signal shows (angular error in degrees, mean / 95th percentile, at voxels and at
// 20 000 random off-grid points through gradient_at; Release build, GCC 12):
//
//   grid, noise          regression: voxels, off-grid      central difference: voxels, off-grid
//   31^3, none           75.0 / 142.4,  68.4 / 115.4       50.7 / 120.9,  57.7 / 102.0
//   41^3, none           36.4 /  64.6,  44.7 /  77.0       22.6 /  50.1,  30.9 /  68.9
//   81^3, none            4.8 /  12.2,   6.5 /  17.2        3.7 /   7.8,   5.1 /  12.5
//   41^3, sigma 0.01     36.8 /  67.1,  44.9 /  78.3       24.9 /  54.5,  31.7 /  70.6
//   81^3, sigma 0.01      6.7 /  17.9,   7.6 /  20.2       12.3 /  37.3,   8.7 /  24.6
//
// On the noise-free signal central differences are the more accurate: a plane wave along an axis gives both
// methods the same answer, and regression's averaging across the axis adds an error from the signal's
// curvature (at 31^3 and 41^3 the ripples are near or past the grid's Nyquist limit and every 3^3
// estimator fails). Regression pays off when there is noise, which is what CT has: with 1 % noise on the
// 81^3 grid it is clearly the better one. The tests assert both facts and that both methods converge.
TEST_CASE("Gradient methods on the noise-free Marschner-Lobb signal converge, central differences ahead",
          "[gradient]") {
  std::vector<MethodErrors> reg, cen;
  for (std::int64_t samples : {31, 41, 81}) {
    reg.push_back(marschner_lobb_errors(samples, 0, GradientMethod::Regression));
    cen.push_back(marschner_lobb_errors(samples, 0, GradientMethod::CentralDifference));
    report(("ML " + std::to_string(samples) + "^3").c_str(), reg.back(), cen.back());
    REQUIRE(reg.back().at_voxels.count > 1000);
    REQUIRE(cen.back().at_voxels.mean < reg.back().at_voxels.mean);
    REQUIRE(cen.back().off_grid.mean < reg.back().off_grid.mean);
  }
  // 41^3 -> 81^3 halves the spacing: both second-order estimators improve several-fold.
  for (const auto* m : {&reg, &cen}) {
    REQUIRE((*m)[2].at_voxels.mean < (*m)[1].at_voxels.mean / 3);
    REQUIRE((*m)[2].off_grid.mean < (*m)[1].off_grid.mean / 3);
    REQUIRE((*m)[2].at_voxels.p95 < (*m)[1].at_voxels.p95 / 3);
  }
}

TEST_CASE("Regression estimates noisy Marschner-Lobb gradient directions better than central differences",
          "[gradient]") {
  const MethodErrors reg41 = marschner_lobb_errors(41, 0.01, GradientMethod::Regression);
  const MethodErrors cen41 = marschner_lobb_errors(41, 0.01, GradientMethod::CentralDifference);
  report("ML 41^3 sigma 0.01", reg41, cen41);
  const MethodErrors reg = marschner_lobb_errors(81, 0.01, GradientMethod::Regression);
  const MethodErrors cen = marschner_lobb_errors(81, 0.01, GradientMethod::CentralDifference);
  report("ML 81^3 sigma 0.01", reg, cen);
  REQUIRE(reg.at_voxels.mean < cen.at_voxels.mean);
  REQUIRE(reg.at_voxels.p95 < cen.at_voxels.p95);
  REQUIRE(reg.off_grid.mean < cen.off_grid.mean);
  REQUIRE(reg.off_grid.p95 < cen.off_grid.p95);
}

namespace {

// Angular error of the inward-pointing gradient's negation against the sphere's outward normal, at the
// voxels within 1 mm of the surface and at random points on the surface.
MethodErrors sphere_errors(const siv::Volume& volume, const siv::Sphere& sphere, GradientMethod method) {
  const siv::Array3<float> field = to_float(volume);
  const siv::Size3 n = field.size();
  std::vector<double> at_voxels, off_grid;
  for (std::int64_t z = 1; z + 1 < n.z; ++z)
    for (std::int64_t y = 1; y + 1 < n.y; ++y)
      for (std::int64_t x = 1; x + 1 < n.x; ++x) {
        const Eigen::Vector3d p_mm = world_of(volume, Eigen::Vector3d(x, y, z));
        if (std::abs(siv::signed_distance_mm(sphere, p_mm)) > 1.0) continue;
        const Eigen::Vector3d g = siv::voxel_gradient(field, volume.spacing_mm, x, y, z, method);
        at_voxels.push_back(angle_deg(-g, siv::outward_normal(sphere, p_mm)));
      }
  siv::Pcg32 rng = siv::derive_stream(4, 1);
  for (int i = 0; i < 5000; ++i) {
    Eigen::Vector3d d(rng.normal(), rng.normal(), rng.normal());
    const Eigen::Vector3d p_mm = sphere.centre_mm + sphere.radius_mm * d.normalized();
    const Eigen::Vector3d g = siv::gradient_at(field, volume.spacing_mm, voxel_of(volume, p_mm), method);
    off_grid.push_back(angle_deg(-g, siv::outward_normal(sphere, p_mm)));
  }
  return {stats_of(std::move(at_voxels)), stats_of(std::move(off_grid))};
}

}  // namespace

TEST_CASE("Regression estimates noisy sphere normals better than central differences", "[gradient]") {
  const siv::Sphere sphere{Eigen::Vector3d::Zero(), 20};
  siv::PhantomParams params;
  params.size = {56, 56, 48};
  params.spacing_mm = {1.0, 1.0, 1.25};
  params.edge_width_voxels = 2;
  params.noise_sigma = 150;  // against a 2000 HU step
  params.seed = 7;
  const siv::Volume volume = siv::make_phantom(sphere, params);
  const MethodErrors reg = sphere_errors(volume, sphere, GradientMethod::Regression);
  const MethodErrors cen = sphere_errors(volume, sphere, GradientMethod::CentralDifference);
  report("noisy sphere (off-grid: points on the surface)", reg, cen);
  REQUIRE(reg.at_voxels.count > 1000);
  REQUIRE(reg.at_voxels.mean < cen.at_voxels.mean);
  REQUIRE(reg.at_voxels.p95 < cen.at_voxels.p95);
  REQUIRE(reg.off_grid.mean < cen.off_grid.mean);
  REQUIRE(reg.off_grid.p95 < cen.off_grid.p95);
}
