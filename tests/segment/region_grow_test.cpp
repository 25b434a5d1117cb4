// Region growing (thesis 4.2.1): voxel counts on analytic phantoms, the inclusive test, 6- against
// 26-connectivity, the clip plane, the absolute range, integer rounding, NaN voxels, every bad parameter,
// reuse of the buffers, and the three sample-CT regions checked voxel for voxel against an independent
// queue BFS written here.
#include "segment/region_grow.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <queue>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/volume_io.h"
#include "phantom/phantoms.h"
#include "support/test_paths.h"

namespace {

using siv::Array3;
using siv::Box3;
using siv::Connectivity;
using siv::GrowParams;
using siv::Index3;
using siv::Region;
using siv::Size3;
using siv::Volume;
using Vec3 = Eigen::Vector3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

template <class T>
Volume make_volume(Size3 size, T fill) {
  Volume v;
  v.voxels = Array3<T>(size, fill);
  v.unit = "HU";
  return v;
}
template <class T>
Array3<T>& voxels(Volume& v) {
  return std::get<Array3<T>>(v.voxels);
}

// The reference: the thesis's queue flood (4.2.1), one voxel at a time, comparing in double exactly as the
// spec says (v(S) - t <= v <= v(S) + t, or lo <= v <= hi; NaN never; clip n.(x, y, z) <= d).
struct Reference {
  Array3<std::uint8_t> mask;
  std::int64_t count = 0;
  Box3 bounds;
};
Reference reference_grow(const Volume& volume, const GrowParams& p) {
  const Size3 n = volume.size();
  std::vector<double> values(static_cast<std::size_t>(n.count()));
  std::size_t i = 0;
  for (std::int64_t z = 0; z < n.z; ++z)
    for (std::int64_t y = 0; y < n.y; ++y)
      for (std::int64_t x = 0; x < n.x; ++x) values[i++] = volume.value(x, y, z);
  const auto index = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    return static_cast<std::size_t>(x + n.x * (y + n.y * z));
  };
  const double s = values[index(p.seed.x, p.seed.y, p.seed.z)];
  const double lo = p.range ? p.range->first : s - p.tolerance;
  const double hi = p.range ? p.range->second : s + p.tolerance;

  Reference ref;
  ref.mask = Array3<std::uint8_t>(n);
  const auto joins = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    if (x < 0 || y < 0 || z < 0 || x >= n.x || y >= n.y || z >= n.z || ref.mask(x, y, z)) return false;
    const double v = values[index(x, y, z)];
    if (!(lo <= v && v <= hi)) return false;
    if (p.clip) {
      const Vec3& c = p.clip->normal;
      const double dot =
          c.x() * static_cast<double>(x) + c.y() * static_cast<double>(y) + c.z() * static_cast<double>(z);
      if (!(dot <= p.clip->d)) return false;
    }
    return true;
  };
  std::queue<Index3> queue;
  ref.mask(p.seed.x, p.seed.y, p.seed.z) = 1;
  queue.push(p.seed);
  const int reach = 1;
  while (!queue.empty()) {
    const Index3 v = queue.front();
    queue.pop();
    ++ref.count;
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const int steps = std::abs(dx) + std::abs(dy) + std::abs(dz);
          if (steps == 0 || (p.connectivity == Connectivity::Face6 && steps != 1)) continue;
          const Index3 w{v.x + dx, v.y + dy, v.z + dz};
          if (!joins(w.x, w.y, w.z)) continue;
          ref.mask(w.x, w.y, w.z) = 1;
          queue.push(w);
        }
  }
  // Bounds
  Index3 lo_i{n.x, n.y, n.z}, hi_i{-1, -1, -1};
  for (std::int64_t z = 0; z < n.z; ++z)
    for (std::int64_t y = 0; y < n.y; ++y)
      for (std::int64_t x = 0; x < n.x; ++x)
        if (ref.mask(x, y, z)) {
          lo_i = {std::min(lo_i.x, x), std::min(lo_i.y, y), std::min(lo_i.z, z)};
          hi_i = {std::max(hi_i.x, x), std::max(hi_i.y, y), std::max(hi_i.z, z)};
        }
  ref.bounds = Box3{lo_i, {hi_i.x + 1, hi_i.y + 1, hi_i.z + 1}};
  return ref;
}

// How many voxels the two masks disagree on.
std::int64_t mismatches(const Array3<std::uint8_t>& a, const Array3<std::uint8_t>& b) {
  if (a.size() != b.size()) return -1;
  std::int64_t n = 0;
  for (std::int64_t i = 0; i < a.count(); ++i)
    n += a.data()[static_cast<std::size_t>(i)] != b.data()[static_cast<std::size_t>(i)];
  return n;
}

void check_against_reference(const Volume& volume, const GrowParams& p, const Region& r) {
  INFO(siv::to_string(p));
  const Reference ref = reference_grow(volume, p);
  CHECK(r.voxel_count == ref.count);
  CHECK(mismatches(r.mask, ref.mask) == 0);
  CHECK(r.bounds == ref.bounds);
  CHECK(r.seed_value == volume.value(p.seed.x, p.seed.y, p.seed.z));
}

std::int64_t ones(const Array3<std::uint8_t>& m) {
  std::int64_t n = 0;
  for (const std::uint8_t b : m.data()) n += b;
  return n;
}

Vec3 voxel_centre(const Volume& v, std::int64_t x, std::int64_t y, std::int64_t z) {
  return v.world_from_voxel() * Vec3(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z));
}

// Voxel centres of the grid of `v` for which pred(world point, x, y, z) holds.
template <class F>
std::int64_t count_centres(const Volume& v, F&& pred) {
  const Size3 s = v.size();
  std::int64_t n = 0;
  for (std::int64_t z = 0; z < s.z; ++z)
    for (std::int64_t y = 0; y < s.y; ++y)
      for (std::int64_t x = 0; x < s.x; ++x) n += pred(voxel_centre(v, x, y, z), x, y, z) ? 1 : 0;
  return n;
}

GrowParams tolerance_params(Index3 seed, double tolerance, Connectivity c = Connectivity::Face6) {
  GrowParams p;
  p.seed = seed;
  p.tolerance = tolerance;
  p.connectivity = c;
  return p;
}

// The InputError field of what grow_region throws, or "" if it throws nothing of that kind.
std::string error_field(const Volume& v, const GrowParams& p, std::string* message = nullptr) {
  try {
    siv::grow_region(v, p);
  } catch (const siv::InputError& e) {
    if (message) *message = e.what();
    return e.field();
  }
  return "";
}

}  // namespace

TEST_CASE("a sphere grows to exactly the voxel centres inside it", "[grow]") {
  for (const Vec3& spacing : {Vec3(1, 1, 1), Vec3(0.8, 1.1, 1.7)}) {
    siv::PhantomParams pp;
    pp.size = {64, 60, 40};
    pp.spacing_mm = spacing;
    const siv::Sphere sphere{Vec3(1.3, -2.1, 0.4), 20};
    const Volume v = siv::make_phantom(sphere, pp);
    const Region r = siv::grow_region(v, tolerance_params({32, 30, 20}, 0));
    const std::int64_t inside =
        count_centres(v, [&](const Vec3& p, auto...) { return siv::is_inside(sphere, p); });
    INFO("spacing " << spacing.transpose());
    CHECK(r.voxel_count == inside);
    CHECK(ones(r.mask) == inside);
    CHECK(r.seed_value == 1000);
    // Close to the continuous volume (about 1 % for r = 20 voxels)
    CHECK(static_cast<double>(inside) * spacing.prod() ==
          Approx(siv::exact_volume_mm3(sphere)).epsilon(0.02));
    // The bounds: the smallest box of the inside centres
    check_against_reference(v, tolerance_params({32, 30, 20}, 0), r);
    // The air around it is the rest of the grid
    const Region air = siv::grow_region(v, tolerance_params({0, 0, 0}, 10));
    CHECK(air.voxel_count == v.voxel_count() - inside);
    CHECK(air.bounds == Box3{{0, 0, 0}, {64, 60, 40}});
  }
}

TEST_CASE("touching spheres of different values join only when the tolerance spans both", "[grow]") {
  const siv::TouchingSpheres ts{Vec3(0.2, 0.1, -0.3), Vec3(1, 0.2, 0), 12, 9};
  siv::PhantomParams pp;
  pp.size = {64, 40, 40};
  // The phantom: one value, so the pair grows as one region through the contact
  const Volume both = siv::make_phantom(ts, pp);
  const std::int64_t in_a =
      count_centres(both, [&](const Vec3& p, auto...) { return siv::is_inside(siv::sphere_a(ts), p); });
  const std::int64_t in_either =
      count_centres(both, [&](const Vec3& p, auto...) { return siv::is_inside(ts, p); });
  const Vec3 ca = siv::sphere_a(ts).centre_mm;
  const Vec3 seed_a = both.world_from_voxel().inverse() * ca;
  const Index3 seed{std::lround(seed_a.x()), std::lround(seed_a.y()), std::lround(seed_a.z())};
  REQUIRE(both.value(seed.x, seed.y, seed.z) == 1000);
  CHECK(siv::grow_region(both, tolerance_params(seed, 0)).voxel_count == in_either);

  // By hand: ball a at 1000 HU, ball b at 700 HU (a voxel in both counts as a)
  Volume v = make_volume<std::int16_t>(both.size(), -1000);
  v.origin_mm = both.origin_mm;
  for (std::int64_t z = 0; z < v.size().z; ++z)
    for (std::int64_t y = 0; y < v.size().y; ++y)
      for (std::int64_t x = 0; x < v.size().x; ++x) {
        const Vec3 p = voxel_centre(v, x, y, z);
        if (siv::is_inside(siv::sphere_a(ts), p))
          voxels<std::int16_t>(v)(x, y, z) = 1000;
        else if (siv::is_inside(siv::sphere_b(ts), p))
          voxels<std::int16_t>(v)(x, y, z) = 700;
      }
  CHECK(siv::grow_region(v, tolerance_params(seed, 299)).voxel_count == in_a);
  CHECK(siv::grow_region(v, tolerance_params(seed, 300)).voxel_count == in_either);
  CHECK(siv::grow_region(v, tolerance_params(seed, 1999)).voxel_count == in_either);
  CHECK(siv::grow_region(v, tolerance_params(seed, 2000)).voxel_count == v.voxel_count());
}

TEST_CASE("a thin gap leaks at tolerance t and not at t - 1", "[grow]") {
  // Two chambers of 100 HU in a wall of -1000 HU, joined by a two-voxel duct of 63 HU: t = 37 leaks
  Volume v = make_volume<std::int16_t>({20, 10, 10}, -1000);
  auto& a = voxels<std::int16_t>(v);
  for (std::int64_t z = 1; z < 9; ++z)
    for (std::int64_t y = 1; y < 9; ++y) {
      for (std::int64_t x = 1; x < 9; ++x) a(x, y, z) = 100;
      for (std::int64_t x = 11; x < 19; ++x) a(x, y, z) = 100;
    }
  a(9, 5, 5) = 63;
  a(10, 5, 5) = 63;
  const std::int64_t chamber = 8 * 8 * 8;
  CHECK(siv::grow_region(v, tolerance_params({2, 2, 2}, 36)).voxel_count == chamber);
  const Region leak = siv::grow_region(v, tolerance_params({2, 2, 2}, 37));
  CHECK(leak.voxel_count == 2 * chamber + 2);
  CHECK(leak.bounds == Box3{{1, 1, 1}, {19, 9, 9}});
  // A diagonal step in the duct needs 26-connectivity
  a(10, 5, 5) = -1000;
  a(10, 6, 6) = 63;
  CHECK(siv::grow_region(v, tolerance_params({2, 2, 2}, 37)).voxel_count == chamber + 1);
  CHECK(siv::grow_region(v, tolerance_params({2, 2, 2}, 37, Connectivity::Full26)).voxel_count ==
        2 * chamber + 2);
}

TEST_CASE("the test is inclusive at both ends", "[grow]") {
  SECTION("int16") {
    Volume v = make_volume<std::int16_t>({7, 1, 1}, 0);
    const std::int16_t row[7] = {-1000, 39, 40, 50, 60, 61, -1000};
    for (int x = 0; x < 7; ++x) voxels<std::int16_t>(v)(x, 0, 0) = row[x];
    const Region r = siv::grow_region(v, tolerance_params({3, 0, 0}, 10));
    CHECK(r.voxel_count == 3);
    CHECK(r.bounds == Box3{{2, 0, 0}, {5, 1, 1}});
    CHECK(siv::grow_region(v, tolerance_params({3, 0, 0}, 11)).voxel_count == 5);
  }
  SECTION("float and double: one ulp beyond v(S) +- t does not join") {
    Volume f = make_volume<float>({5, 1, 1}, 0.f);
    auto& a = voxels<float>(f);
    a(0, 0, 0) = std::nextafter(0.75f, -1.f);
    a(1, 0, 0) = 0.75f;
    a(2, 0, 0) = 1.f;
    a(3, 0, 0) = 1.25f;
    a(4, 0, 0) = std::nextafter(1.25f, 2.f);
    CHECK(siv::grow_region(f, tolerance_params({2, 0, 0}, 0.25)).voxel_count == 3);
    // Bounds between two floats: the float just inside joins, the one just outside does not
    CHECK(siv::grow_region(f, tolerance_params({2, 0, 0}, 0.25000005)).voxel_count == 3);
    CHECK(siv::grow_region(f, tolerance_params({2, 0, 0}, 0.2500001)).voxel_count ==
          4);  // 0.75 - 2^-24 joins
    CHECK(siv::grow_region(f, tolerance_params({2, 0, 0}, 0.2499999)).voxel_count == 1);

    Volume d = make_volume<double>({5, 1, 1}, 0.0);
    auto& b = voxels<double>(d);
    b(0, 0, 0) = std::nextafter(0.75, -1.0);
    b(1, 0, 0) = 0.75;
    b(2, 0, 0) = 1.0;
    b(3, 0, 0) = 1.25;
    b(4, 0, 0) = std::nextafter(1.25, 2.0);
    CHECK(siv::grow_region(d, tolerance_params({2, 0, 0}, 0.25)).voxel_count == 3);
  }
}

TEST_CASE("a diagonal-only bridge joins with 26-connectivity and not with 6", "[grow]") {
  // Two 3x3x3 cubes meeting at one edge, then at one corner
  for (const Index3 offset : {Index3{3, 3, 0}, Index3{3, 3, 3}}) {
    Volume v = make_volume<std::uint8_t>({10, 10, 10}, 0);
    auto& a = voxels<std::uint8_t>(v);
    for (std::int64_t z = 0; z < 3; ++z)
      for (std::int64_t y = 0; y < 3; ++y)
        for (std::int64_t x = 0; x < 3; ++x) {
          a(1 + x, 1 + y, 1 + z) = 200;
          a(1 + offset.x + x, 1 + offset.y + y, 1 + offset.z + z) = 200;
        }
    INFO("offset " << siv::to_string(offset));
    CHECK(siv::grow_region(v, tolerance_params({2, 2, 2}, 0)).voxel_count == 27);
    const Region r = siv::grow_region(v, tolerance_params({2, 2, 2}, 0, Connectivity::Full26));
    CHECK(r.voxel_count == 54);
    CHECK(r.bounds == Box3{{1, 1, 1}, {7, 7, 4 + offset.z}});
  }
}

TEST_CASE("a clip plane truncates growth to its allowed side", "[grow]") {
  siv::PhantomParams pp;
  pp.size = {65, 65, 65};
  const siv::Sphere sphere{Vec3::Zero(), 20};
  const Volume v = siv::make_phantom(sphere, pp);
  SECTION("half a sphere") {
    GrowParams p = tolerance_params({32, 32, 32}, 0);
    p.clip = siv::ClipPlane{Vec3(1, 0, 0), 32};  // x <= 32: the centre plane is kept
    const Region r = siv::grow_region(v, p);
    const std::int64_t half = count_centres(
        v, [&](const Vec3& c, std::int64_t x, auto...) { return siv::is_inside(sphere, c) && x <= 32; });
    const std::int64_t all =
        count_centres(v, [&](const Vec3& c, auto...) { return siv::is_inside(sphere, c); });
    CHECK(r.voxel_count == half);
    CHECK(2 * half - all == count_centres(v, [&](const Vec3& c, std::int64_t x, auto...) {
            return siv::is_inside(sphere, c) && x == 32;
          }));
    CHECK(r.bounds.hi.x == 33);
    check_against_reference(v, p, r);
  }
  SECTION("oblique planes, both connectivities, against the reference") {
    for (const Vec3& n : {Vec3(1, 2, -0.5), Vec3(-1, 0.3, 0.7), Vec3(0, 0, -1), Vec3(0, 1, 1e-9)})
      for (const Connectivity c : {Connectivity::Face6, Connectivity::Full26}) {
        GrowParams p = tolerance_params({32, 32, 32}, 0, c);
        p.clip = siv::ClipPlane{n, n.dot(Vec3(32, 32, 32)) + 3.5};
        check_against_reference(v, p, siv::grow_region(v, p));
      }
  }
  SECTION("a plane through voxel centres keeps them: n.x <= d is inclusive") {
    GrowParams p = tolerance_params({28, 32, 32}, 0);
    p.clip = siv::ClipPlane{Vec3(0.1, 0.1, 0.1), 9.6};  // x + y + z <= 96, exactly on some centres
    check_against_reference(v, p, siv::grow_region(v, p));
  }
  SECTION("the seed on the clipped side is an error") {
    GrowParams p = tolerance_params({32, 32, 32}, 0);
    p.clip = siv::ClipPlane{Vec3(1, 0, 0), 31.5};
    CHECK(error_field(v, p) == "clip");
  }
}

TEST_CASE("an absolute range replaces the tolerance", "[grow]") {
  siv::PhantomParams pp;
  pp.size = {48, 48, 48};
  pp.edge_width_voxels = 3;
  const siv::NestedShells shells{Vec3::Zero(), {0, 5, 9, 14, 18, 21}};
  const Volume v = siv::make_phantom(shells, pp);
  GrowParams p;
  p.seed = {24, 24, 24};
  p.tolerance = 0;
  p.range = std::pair{500.0, 1000.0};
  const Region r = siv::grow_region(v, p);
  CHECK(r.voxel_count > 1);
  check_against_reference(v, p, r);
  // Inclusive ends: [1000, 1000] is the binary core
  p.range = std::pair{1000.0, 1000.0};
  check_against_reference(v, p, siv::grow_region(v, p));
  // The whole range of the type: everything
  p.range = std::pair{-kInf, kInf};
  CHECK(siv::grow_region(v, p).voxel_count == v.voxel_count());
  // A range without the seed's value
  p.range = std::pair{-500.0, 999.0};
  CHECK(error_field(v, p) == "range");
}

TEST_CASE("integer voxels round the interval inwards and clamp it to the type", "[grow]") {
  SECTION("int16: tolerance 0.5 around 10 is [10, 10]; 1.5 is [9, 11]") {
    Volume v = make_volume<std::int16_t>({5, 1, 1}, 0);
    const std::int16_t row[5] = {8, 9, 10, 11, 12};
    for (int x = 0; x < 5; ++x) voxels<std::int16_t>(v)(x, 0, 0) = row[x];
    CHECK(siv::grow_region(v, tolerance_params({2, 0, 0}, 0.5)).voxel_count == 1);
    CHECK(siv::grow_region(v, tolerance_params({2, 0, 0}, 0.999)).voxel_count == 1);
    CHECK(siv::grow_region(v, tolerance_params({2, 0, 0}, 1)).voxel_count == 3);
    CHECK(siv::grow_region(v, tolerance_params({2, 0, 0}, 1.5)).voxel_count == 3);
    GrowParams p;
    p.seed = {2, 0, 0};
    p.range = std::pair{9.2, 10.9};
    CHECK(siv::grow_region(v, p).voxel_count == 1);
    p.range = std::pair{8.0, 11.0};
    CHECK(siv::grow_region(v, p).voxel_count == 4);
  }
  SECTION("uint8 and int8 at the ends of their ranges") {
    Volume u = make_volume<std::uint8_t>({4, 1, 1}, 255);
    voxels<std::uint8_t>(u)(0, 0, 0) = 0;
    voxels<std::uint8_t>(u)(1, 0, 0) = 245;
    CHECK(siv::grow_region(u, tolerance_params({3, 0, 0}, 10)).voxel_count == 3);
    CHECK(siv::grow_region(u, tolerance_params({3, 0, 0}, 1e12)).voxel_count == 4);
    CHECK(siv::grow_region(u, tolerance_params({3, 0, 0}, kInf)).voxel_count == 4);
    Volume s = make_volume<std::int8_t>({4, 1, 1}, -128);
    voxels<std::int8_t>(s)(0, 0, 0) = 127;
    CHECK(siv::grow_region(s, tolerance_params({3, 0, 0}, 254)).voxel_count == 3);
    CHECK(siv::grow_region(s, tolerance_params({3, 0, 0}, 255)).voxel_count == 4);
  }
  SECTION("uint32 and int32 far from zero") {
    Volume u = make_volume<std::uint32_t>({3, 1, 1}, 4'000'000'000u);
    voxels<std::uint32_t>(u)(0, 0, 0) = 3'999'999'999u;
    CHECK(siv::grow_region(u, tolerance_params({2, 0, 0}, 0.99)).voxel_count == 2);
    CHECK(siv::grow_region(u, tolerance_params({2, 0, 0}, 1)).voxel_count == 3);
    Volume s = make_volume<std::int32_t>({3, 1, 1}, -2'000'000'000);
    voxels<std::int32_t>(s)(0, 0, 0) = std::numeric_limits<std::int32_t>::max();
    CHECK(siv::grow_region(s, tolerance_params({2, 0, 0}, 4.2e9)).voxel_count == 3);
  }
}

TEST_CASE("NaN voxels never join, and a NaN seed is an error", "[grow]") {
  Volume v = make_volume<float>({6, 3, 3}, 5.f);
  auto& a = voxels<float>(v);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::int64_t z = 0; z < 3; ++z)
    for (std::int64_t y = 0; y < 3; ++y) a(3, y, z) = nan;  // a wall of NaN
  CHECK(siv::grow_region(v, tolerance_params({0, 0, 0}, 0)).voxel_count == 27);
  CHECK(siv::grow_region(v, tolerance_params({0, 0, 0}, kInf)).voxel_count == 27);
  GrowParams p = tolerance_params({0, 0, 0}, 0);
  p.range = std::pair{-kInf, kInf};
  CHECK(siv::grow_region(v, p).voxel_count == 27);
  a(3, 1, 1) = std::numeric_limits<float>::infinity();  // a hole of +inf: joins with an infinite tolerance
  CHECK(siv::grow_region(v, tolerance_params({0, 0, 0}, kInf)).voxel_count == 6 * 9 - 8);
  CHECK(error_field(v, tolerance_params({3, 0, 0}, 1)) == "seed");
}

TEST_CASE("bad parameters are errors that name their field", "[grow]") {
  siv::PhantomParams pp;
  pp.size = {16, 12, 8};
  const Volume v = siv::make_phantom(siv::Sphere{Vec3::Zero(), 3}, pp);
  const GrowParams good = tolerance_params({8, 6, 4}, 10);
  REQUIRE(error_field(v, good).empty());

  std::string message;
  for (const Index3 seed :
       {Index3{-1, 0, 0}, Index3{16, 0, 0}, Index3{0, 12, 0}, Index3{0, 0, 8}, Index3{0, -5, 0}}) {
    GrowParams p = good;
    p.seed = seed;
    CHECK(error_field(v, p, &message) == "seed");
    CHECK_THAT(message, Catch::Contains("16 x 12 x 8") && Catch::Contains(siv::to_string(seed)));
  }
  for (const double t : {kNaN, -1.0, -1e-300}) {
    GrowParams p = good;
    p.tolerance = t;
    CHECK(error_field(v, p) == "tolerance");
  }
  for (const auto& r : {std::pair{kNaN, 1.0}, std::pair{0.0, kNaN}, std::pair{2.0, 1.0}}) {
    GrowParams p = good;
    p.range = r;
    CHECK(error_field(v, p) == "range");
  }
  for (const siv::ClipPlane& c : {siv::ClipPlane{Vec3::Zero(), 1}, siv::ClipPlane{Vec3(kNaN, 0, 1), 1},
                                  siv::ClipPlane{Vec3(0, kInf, 1), 1}, siv::ClipPlane{Vec3(0, 0, 1), kInf},
                                  siv::ClipPlane{Vec3(0, 0, 1), kNaN}}) {
    GrowParams p = good;
    p.clip = c;
    CHECK(error_field(v, p) == "clip");
  }
}

TEST_CASE("every voxel type and connectivity agrees with the reference on noisy phantoms", "[grow]") {
  // Odd sizes: rows of 1, 2 and 3 words of 64 voxels, the last one partial
  for (const Size3 size : {Size3{37, 29, 23}, Size3{130, 21, 17}}) {
    for (const siv::ScalarType type : siv::kAllScalarTypes) {
      siv::PhantomParams pp;
      pp.size = size;
      pp.type = type;
      pp.inside_value = siv::is_signed(type) ? 100 : 200;
      pp.outside_value = siv::is_signed(type) ? -100 : 20;
      pp.edge_width_voxels = 2;
      pp.noise_sigma = 12;
      pp.seed = 7;
      const siv::Torus torus{Vec3::Zero(), Vec3(0.3, 0.2, 1), 9, 4};
      const Volume v = siv::make_phantom(torus, pp);
      const Vec3 c = v.world_from_voxel().inverse() * Vec3(9, 0, 0);  // in the tube
      const Index3 seed{std::lround(c.x()), std::lround(c.y()), std::lround(c.z())};
      for (const double t : {0.0, 15.5, 40.0})
        for (const Connectivity conn : {Connectivity::Face6, Connectivity::Full26}) {
          INFO(siv::to_string(type) << " " << siv::to_string(size));
          GrowParams p = tolerance_params(seed, t, conn);
          check_against_reference(v, p, siv::grow_region(v, p));
          p.clip =
              siv::ClipPlane{Vec3(0.5, -1, 0.25), Vec3(0.5, -1, 0.25).dot(Vec3(seed.x, seed.y, seed.z)) + 2};
          check_against_reference(v, p, siv::grow_region(v, p));
        }
    }
  }
}

TEST_CASE("a reused region and workspace give the same result as fresh ones", "[grow]") {
  siv::PhantomParams pp;
  pp.size = {70, 50, 40};
  pp.noise_sigma = 150;
  pp.seed = 3;
  const Volume v = siv::make_phantom(siv::Sphere{Vec3::Zero(), 15}, pp);
  Region region;
  siv::GrowWorkspace workspace;
  // A big region first (the noisy air), then smaller ones elsewhere: no stale voxel may survive
  const std::vector<GrowParams> runs = {tolerance_params({0, 0, 0}, 300), tolerance_params({35, 25, 20}, 200),
                                        tolerance_params({35, 25, 20}, 200, Connectivity::Full26),
                                        tolerance_params({1, 49, 39}, 100), tolerance_params({0, 0, 0}, 300)};
  for (const GrowParams& p : runs) {
    siv::grow_region(v, p, region, workspace);
    const Region fresh = siv::grow_region(v, p);
    INFO(siv::to_string(p));
    CHECK(region.voxel_count == fresh.voxel_count);
    CHECK(region.bounds == fresh.bounds);
    CHECK(mismatches(region.mask, fresh.mask) == 0);
    CHECK(ones(region.mask) == region.voxel_count);
  }
  // Another grid with the same buffers: the mask is reallocated, the workspace grows
  siv::PhantomParams big = pp;
  big.size = {150, 60, 40};
  const Volume w = siv::make_phantom(siv::Sphere{Vec3::Zero(), 25}, big);
  siv::grow_region(w, tolerance_params({75, 30, 20}, 300), region, workspace);
  CHECK(region.mask.size() == w.size());
  check_against_reference(w, tolerance_params({75, 30, 20}, 300), region);
  siv::grow_region(v, runs[1], region, workspace);
  check_against_reference(v, runs[1], region);
  // A failed grow leaves the region as it was
  const Region before = region;
  GrowParams bad = runs[1];
  bad.tolerance = -1;
  CHECK_THROWS_AS(siv::grow_region(v, bad, region, workspace), siv::InputError);
  CHECK(region.voxel_count == before.voxel_count);
  CHECK(mismatches(region.mask, before.mask) == 0);
}

TEST_CASE("params and results print themselves", "[grow]") {
  GrowParams p = tolerance_params({1, 2, 3}, 200);
  CHECK(siv::to_string(p) == "seed (1, 2, 3), tolerance 200, 6-connected");
  p.range = std::pair{300.0, 3000.0};
  p.connectivity = Connectivity::Full26;
  p.clip = siv::ClipPlane{Vec3(0, 0, 1), 54};
  CHECK(siv::to_string(p) ==
        "seed (1, 2, 3), range [300, 3000], 26-connected, clip (0, 0, 1) . (x, y, z) <= 54");
  Region r;
  r.seed_value = -998;
  r.voxel_count = 4261419;
  CHECK(siv::grow_summary(r, "HU") == "seed value -998 HU, 4261419 voxels");
  r.voxel_count = 1;
  CHECK(siv::grow_summary(r, "") == "seed value -998, 1 voxel");
}

TEST_CASE("the sample CT: air, brain and skull match an independent BFS voxel for voxel", "[grow]") {
  const Volume ct = siv::read_volume(siv::test::sample_ct_path());
  REQUIRE(ct.size() == Size3{256, 256, 108});

  // The air around the head: from the corner, -998 HU, +-200 HU
  const GrowParams air = tolerance_params({0, 0, 0}, 200);
  const Region air_r = siv::grow_region(ct, air);
  CHECK(air_r.seed_value == -998);
  CHECK(air_r.voxel_count == 4261419);
  check_against_reference(ct, air, air_r);

  // The whole skull: bone as an absolute range
  GrowParams skull;
  skull.seed = {64, 128, 54};
  skull.range = std::pair{300.0, 3000.0};
  const Region skull_r = siv::grow_region(ct, skull);
  CHECK(skull_r.seed_value == 675);
  CHECK(skull_r.voxel_count == 403367);
  check_against_reference(ct, skull, skull_r);

  // The brain: 26 HU +-8 keeps to the cranial cavity (wider tolerances leak down into the neck and face)
  const GrowParams brain = tolerance_params({150, 100, 54}, 8);
  const Region brain_r = siv::grow_region(ct, brain);
  CHECK(brain_r.seed_value == 26);
  CHECK(brain_r.voxel_count == 639694);
  check_against_reference(ct, brain, brain_r);
  // Inside the skull's box on every side, and at least 4 voxel steps from the air: a leak through the skull
  // base into the face (tolerance 20 from a darker seed does that) comes within 2
  CHECK(brain_r.bounds.lo.x > skull_r.bounds.lo.x);
  CHECK(brain_r.bounds.lo.y > skull_r.bounds.lo.y);
  CHECK(brain_r.bounds.lo.z > skull_r.bounds.lo.z);
  CHECK(brain_r.bounds.hi.x < skull_r.bounds.hi.x);
  CHECK(brain_r.bounds.hi.y < skull_r.bounds.hi.y);
  CHECK(brain_r.bounds.hi.z < skull_r.bounds.hi.z);
  Array3<std::uint8_t> near_air = air_r.mask;
  for (int step = 0; step < 3; ++step) {
    const Array3<std::uint8_t> before = near_air;
    for (std::int64_t z = 0; z < 108; ++z)
      for (std::int64_t y = 0; y < 256; ++y)
        for (std::int64_t x = 0; x < 256; ++x)
          if (before(x, y, z))
            for (const Index3 d : {Index3{1, 0, 0}, Index3{-1, 0, 0}, Index3{0, 1, 0}, Index3{0, -1, 0},
                                   Index3{0, 0, 1}, Index3{0, 0, -1}})
              if (near_air.contains(x + d.x, y + d.y, z + d.z)) near_air(x + d.x, y + d.y, z + d.z) = 1;
  }
  std::int64_t brain_near_air = 0;
  for (std::int64_t i = 0; i < ct.voxel_count(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    brain_near_air += brain_r.mask.data()[k] & near_air.data()[k];
  }
  CHECK(brain_near_air == 0);
  const Region leaky = siv::grow_region(ct, tolerance_params({128, 128, 54}, 20));
  std::int64_t leaky_near_air = 0;
  for (std::int64_t i = 0; i < ct.voxel_count(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    leaky_near_air += leaky.mask.data()[k] & near_air.data()[k];
  }
  CHECK(leaky_near_air > 1000);
}
