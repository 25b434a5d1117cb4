// Volume geometry, statistics and comparison, and the size guard readers call before allocating.
#include "volume/volume.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "core/error.h"
#include "io/read_options.h"

namespace {

using Vec3 = Eigen::Vector3d;

template <class T>
siv::Volume volume_of(siv::Size3 size, std::initializer_list<T> values) {
  siv::Array3<T> a(size);
  REQUIRE(static_cast<std::int64_t>(values.size()) == a.count());
  std::copy(values.begin(), values.end(), a.data().begin());
  siv::Volume v;
  v.voxels = std::move(a);
  return v;
}

Eigen::Matrix3d rotation() {
  return (Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(-1.1, Vec3::UnitX()))
      .toRotationMatrix();
}

// Runs f and checks that it throws an InputError (and not a ResourceError when `resource` is false)
// naming `file` and `field`.
template <class F>
void expect_input_error(F&& f, bool resource, const std::string& file = "scan.nrrd",
                        const std::string& field = "sizes") {
  try {
    f();
    FAIL("did not throw");
  } catch (const siv::ResourceError& e) {
    CHECK(resource);
    CHECK(e.file() == file);
    CHECK(e.field() == field);
  } catch (const siv::InputError& e) {
    CHECK_FALSE(resource);
    CHECK(e.file() == file);
    CHECK(e.field() == field);
    CHECK(std::string(e.what()).find(file) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("world_from_voxel of a rotated anisotropic volume", "[volume]") {
  siv::Volume v;
  v.voxels = siv::Array3<std::int16_t>(siv::Size3{4, 5, 6});
  v.spacing_mm = Vec3(0.5, 0.8, 2.5);
  v.direction = rotation();
  v.origin_mm = Vec3(10, -20, 30);
  const Eigen::Affine3d m = v.world_from_voxel();
  CHECK((m * Vec3(0, 0, 0)).isApprox(v.origin_mm));
  CHECK((m * Vec3(1, 0, 0)).isApprox(v.origin_mm + 0.5 * v.direction.col(0)));
  CHECK((m * Vec3(0, 1, 0)).isApprox(v.origin_mm + 0.8 * v.direction.col(1)));
  CHECK((m * Vec3(0, 0, 1)).isApprox(v.origin_mm + 2.5 * v.direction.col(2)));
  const Vec3 ijk(3, 1, 4);
  CHECK((m * ijk).isApprox(v.origin_mm + v.direction * v.spacing_mm.cwiseProduct(ijk)));
  // Distances between voxel centres are the spacings: the rotation does not stretch.
  CHECK(((m * Vec3(2, 0, 0)) - (m * Vec3(0, 0, 0))).norm() == Approx(1.0));
  CHECK(((m * Vec3(0, 0, 2)) - (m * Vec3(0, 0, 0))).norm() == Approx(5.0));
  CHECK(m.isApprox(siv::affine_from_geometry(v.spacing_mm, v.direction, v.origin_mm)));
}

TEST_CASE("set_geometry_from_axes splits an affine into spacing and direction", "[volume]") {
  siv::Volume v;
  v.voxels = siv::Array3<float>(siv::Size3{2, 2, 2});
  const Eigen::Matrix3d r = rotation();
  const Vec3 spacing(0.7, 1.3, 3.0);
  const Eigen::Matrix3d axes = r * spacing.asDiagonal();
  const Vec3 origin(-5, 6, 7.5);
  siv::set_geometry_from_axes(v, axes, origin, "scan.nrrd", "space directions");
  CHECK(v.spacing_mm.isApprox(spacing));
  CHECK(v.direction.isApprox(r));
  CHECK(v.origin_mm.isApprox(origin));
  CHECK(v.world_from_voxel().linear().isApprox(axes));
  for (int c = 0; c < 3; ++c) CHECK(v.direction.col(c).norm() == Approx(1.0));

  // A flipped axis stays a negative direction, not a negative spacing.
  Eigen::Matrix3d flipped = Eigen::Vector3d(-2.0, 1.0, 1.0).asDiagonal();
  siv::set_geometry_from_axes(v, flipped, origin, "scan.nrrd", "space directions");
  CHECK(v.spacing_mm.isApprox(Vec3(2, 1, 1)));
  CHECK(v.direction(0, 0) == Approx(-1.0));
}

TEST_CASE("set_geometry_from_axes rejects zero, non-finite and dependent axes", "[volume]") {
  siv::Volume v;
  v.voxels = siv::Array3<float>(siv::Size3{2, 2, 2});
  const auto bad = [&](Eigen::Matrix3d axes, Vec3 origin = Vec3::Zero()) {
    expect_input_error([&] { siv::set_geometry_from_axes(v, axes, origin, "scan.nrrd", "space directions"); }, false,
                       "scan.nrrd", "space directions");
  };
  Eigen::Matrix3d zero = Eigen::Matrix3d::Identity();
  zero.col(1).setZero();
  bad(zero);
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(2, 2) = std::nan("");
  bad(nan);
  Eigen::Matrix3d inf = Eigen::Matrix3d::Identity();
  inf(0, 1) = std::numeric_limits<double>::infinity();
  bad(inf);
  Eigen::Matrix3d dependent;
  dependent.col(0) = Vec3(1, 0, 0);
  dependent.col(1) = Vec3(0, 1, 0);
  dependent.col(2) = Vec3(2, -3, 0);  // in the plane of the other two
  bad(dependent);
  Eigen::Matrix3d parallel = Eigen::Matrix3d::Identity();
  parallel.col(2) = Vec3(-4, 0, 0);
  bad(parallel);
  bad(Eigen::Matrix3d::Identity(), Vec3(0, std::nan(""), 0));
}

TEST_CASE("value_range skips NaN and counts them", "[volume]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SECTION("float with NaNs") {
    const siv::Volume v = volume_of<float>({3, 2, 1}, {static_cast<float>(nan), -3.5f, 5.0f, 2.0f,
                                                      static_cast<float>(nan), 0.0f});
    const siv::ValueRange r = siv::value_range(v);
    CHECK(r.min == -3.5);
    CHECK(r.max == 5.0);
    CHECK(r.nan_count == 2);
  }
  SECTION("all NaN") {
    const siv::Volume v = volume_of<double>({2, 1, 1}, {nan, nan});
    const siv::ValueRange r = siv::value_range(v);
    CHECK(r.nan_count == 2);
    CHECK(r.min == 0);
    CHECK(r.max == 0);
  }
  SECTION("integers") {
    const siv::Volume v = volume_of<std::int16_t>({2, 2, 1}, {-1024, 3071, 0, 12});
    const siv::ValueRange r = siv::value_range(v);
    CHECK(r.min == -1024);
    CHECK(r.max == 3071);
    CHECK(r.nan_count == 0);
  }
}

TEST_CASE("histogram sums to the voxel count", "[volume]") {
  siv::Array3<std::int16_t> a(siv::Size3{17, 13, 5});
  for (std::size_t i = 0; i < a.data().size(); ++i) a.data()[i] = static_cast<std::int16_t>((i * 37) % 2001 - 1000);
  siv::Volume v;
  v.voxels = std::move(a);
  const siv::ValueRange r = siv::value_range(v);
  for (const int bins : {1, 7, 256, 5000}) {
    const auto h = siv::histogram(v, r, bins);
    CHECK(static_cast<int>(h.size()) == bins);
    CHECK(std::accumulate(h.begin(), h.end(), std::int64_t{0}) == v.voxel_count());
  }
  // The largest value lands in the last bin, the smallest in the first.
  const auto h = siv::histogram(v, r, 4);
  CHECK(h.front() > 0);
  CHECK(h.back() > 0);

  SECTION("NaNs are left out") {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const siv::Volume f = volume_of<float>({4, 1, 1}, {nan, 1.0f, 2.0f, 3.0f});
    const auto hf = siv::histogram(f, siv::value_range(f), 3);
    CHECK(hf == std::vector<std::int64_t>{1, 1, 1});
  }
  SECTION("a constant volume") {
    const siv::Volume c = volume_of<std::uint8_t>({3, 1, 1}, {9, 9, 9});
    const auto hc = siv::histogram(c, siv::value_range(c), 5);
    CHECK(std::accumulate(hc.begin(), hc.end(), std::int64_t{0}) == 3);
  }
}

TEST_CASE("same_voxels compares type, size and every sample", "[volume]") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const siv::Volume a = volume_of<float>({3, 2, 1}, {1, 2, 3, 4, 5, nan});
  siv::Volume b = a;
  b.spacing_mm = Vec3(9, 9, 9);  // geometry is not compared
  CHECK(siv::same_voxels(a, b));  // NaN equals NaN
  std::get<siv::Array3<float>>(b.voxels)(2, 0, 0) = 3.0001f;
  CHECK_FALSE(siv::same_voxels(a, b));
  // Same bytes, other shape.
  const siv::Volume c = volume_of<float>({2, 3, 1}, {1, 2, 3, 4, 5, nan});
  CHECK_FALSE(siv::same_voxels(a, c));
  // Same values, other type.
  const siv::Volume d = volume_of<std::int32_t>({3, 2, 1}, {1, 2, 3, 4, 5, 6});
  const siv::Volume e = volume_of<std::uint32_t>({3, 2, 1}, {1, 2, 3, 4, 5, 6});
  CHECK_FALSE(siv::same_voxels(d, e));
}

TEST_CASE("Volume reports its size, type and values", "[volume]") {
  const siv::Volume v = volume_of<std::uint16_t>({2, 2, 2}, {0, 1, 2, 3, 4, 5, 6, 65535});
  CHECK(v.size() == siv::Size3{2, 2, 2});
  CHECK(v.type() == siv::ScalarType::U16);
  CHECK(v.voxel_count() == 8);
  CHECK(v.value(1, 1, 0) == 3);
  CHECK(v.value(1, 1, 1) == 65535);
  CHECK(siv::voxel_bytes(v).size() == 16);
  for (const siv::ScalarType t : siv::kAllScalarTypes) {
    siv::Volume z;
    z.voxels = siv::make_voxel_array(t, siv::Size3{3, 1, 2});
    CHECK(z.type() == t);
    CHECK(z.size() == siv::Size3{3, 1, 2});
    CHECK(siv::voxel_bytes(z).size() == 6 * siv::scalar_size(t));
    CHECK(siv::value_range(z).max == 0);
  }
}

TEST_CASE("describe() mentions the size and the type", "[volume]") {
  siv::Volume v = volume_of<std::int16_t>({4, 3, 2}, {-1234, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                                                      0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 4321});
  v.unit = "HU";
  const std::string d = siv::describe(v);
  CHECK_THAT(d, Catch::Contains("4 x 3 x 2"));
  CHECK_THAT(d, Catch::Contains("int16"));
  CHECK_THAT(d, Catch::Contains("HU"));
}

TEST_CASE("describe() shows spacing, origin and direction", "[volume]") {
  siv::Volume v = volume_of<std::int16_t>({2, 1, 1}, {-1234, 4321});
  v.spacing_mm = {0.25, 0.5, 3};
  v.origin_mm = {-7, 8, 9};
  const std::string d = siv::describe(v);
  CHECK_THAT(d, Catch::Contains("0.25 0.5 3 mm") && Catch::Contains("-7 8 9 mm") && Catch::Contains("(unknown)"));
}

TEST_CASE("checked_voxel_bytes accepts sensible sizes", "[volume]") {
  siv::ReadOptions o;
  o.max_volume_bytes = 1000;
  CHECK(siv::checked_voxel_bytes({10, 5, 10}, siv::ScalarType::I16, o, "scan.nrrd", "sizes") == 1000);
  CHECK(siv::checked_voxel_bytes({1, 1, 1}, siv::ScalarType::U8, o, "scan.nrrd", "sizes") == 1);
}

TEST_CASE("checked_voxel_bytes rejects bad extents with InputError", "[volume]") {
  siv::ReadOptions o;
  o.max_volume_bytes = std::numeric_limits<std::uint64_t>::max();
  const std::int64_t big = std::int64_t{1} << 31;
  for (const siv::Size3 s : {siv::Size3{0, 1, 1}, siv::Size3{1, 0, 1}, siv::Size3{1, 1, 0}, siv::Size3{-1, 1, 1},
                             siv::Size3{1, -5, 1}, siv::Size3{1, 1, std::numeric_limits<std::int64_t>::min()},
                             siv::Size3{big, 1, 1}, siv::Size3{1, big, 1}, siv::Size3{1, 1, big}}) {
    INFO(siv::to_string(s));
    expect_input_error([&] { siv::checked_voxel_bytes(s, siv::ScalarType::U8, o, "scan.nrrd", "sizes"); }, false);
  }
  // 2^31 - 1 is the largest extent allowed.
  CHECK(siv::checked_voxel_bytes({big - 1, 1, 1}, siv::ScalarType::U8, o, "scan.nrrd", "sizes") ==
        static_cast<std::uint64_t>(big - 1));
}

TEST_CASE("checked_voxel_bytes rejects over-limit volumes with ResourceError, without overflow", "[volume]") {
  siv::ReadOptions o;
  o.max_volume_bytes = 999;
  expect_input_error([&] { siv::checked_voxel_bytes({10, 5, 10}, siv::ScalarType::I16, o, "scan.nrrd", "sizes"); },
                     true);
  // Products that wrap around 2^64 must not come out small.
  o.max_volume_bytes = std::uint64_t{8} << 30;
  const std::int64_t g = std::int64_t{1} << 30;
  expect_input_error([&] { siv::checked_voxel_bytes({g, g, g}, siv::ScalarType::F64, o, "scan.nrrd", "sizes"); },
                     true);
  // 2^62 voxels fit in 64 bits; times 8 bytes they do not.
  expect_input_error([&] { siv::checked_voxel_bytes({g, g, 4}, siv::ScalarType::F64, o, "scan.nrrd", "sizes"); },
                     true);
  // 2^64 exactly wraps to 0.
  expect_input_error(
      [&] { siv::checked_voxel_bytes({g, g, 16}, siv::ScalarType::U8, o, "scan.nrrd", "sizes"); }, true);
  o.max_volume_bytes = std::numeric_limits<std::uint64_t>::max();
  expect_input_error(
      [&] { siv::checked_voxel_bytes({g * 2 - 1, g * 2 - 1, g * 2 - 1}, siv::ScalarType::F64, o, "scan.nrrd", "sizes"); },
      true);
}
