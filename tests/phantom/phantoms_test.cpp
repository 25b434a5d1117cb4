// Properties of the analytic phantoms: voxel counts against exact volumes, sampled gradients against exact
// normals, topology (the torus's hole, the touching spheres' single contact, alternating shells), the
// Marschner–Lobb gradient, and seeded noise.
#include "phantom/phantoms.h"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <queue>
#include <vector>

#include "core/error.h"
#include "core/rng.h"

namespace {

using siv::Size3;
using siv::Volume;
using Vec3 = Eigen::Vector3d;

Vec3 voxel_centre(const Volume& v, std::int64_t x, std::int64_t y, std::int64_t z) {
  return v.world_from_voxel() * Vec3(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z));
}

// Calls f(x, y, z) for every voxel.
template <class F>
void for_each_voxel(const Volume& v, F&& f) {
  const Size3 s = v.size();
  for (std::int64_t z = 0; z < s.z; ++z)
    for (std::int64_t y = 0; y < s.y; ++y)
      for (std::int64_t x = 0; x < s.x; ++x) f(x, y, z);
}

// Fraction of "insideness" of a shape phantom's voxel: 0 = outside value, 1 = inside value.
double inside_fraction(const Volume& v, const siv::PhantomParams& p, std::int64_t x, std::int64_t y,
                       std::int64_t z) {
  return (v.value(x, y, z) - p.outside_value) / (p.inside_value - p.outside_value);
}

std::int64_t count_inside(const Volume& v, const siv::PhantomParams& p) {
  std::int64_t n = 0;
  for_each_voxel(v, [&](auto x, auto y, auto z) { n += inside_fraction(v, p, x, y, z) > 0.5 ? 1 : 0; });
  return n;
}

double voxel_volume_mm3(const siv::PhantomParams& p) { return p.spacing_mm.prod(); }

double angle_deg(const Vec3& a, const Vec3& b) {
  const double c = std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}

// Central-difference gradient in world mm (direction is identity for phantoms).
Vec3 central_gradient(const Volume& v, std::int64_t x, std::int64_t y, std::int64_t z) {
  const Vec3& s = v.spacing_mm;
  return Vec3((v.value(x + 1, y, z) - v.value(x - 1, y, z)) / (2 * s.x()),
              (v.value(x, y + 1, z) - v.value(x, y - 1, z)) / (2 * s.y()),
              (v.value(x, y, z + 1) - v.value(x, y, z - 1)) / (2 * s.z()));
}

// 6-connected flood fill over voxels where `is_in` holds, from `seed`; returns the reached mask.
template <class In>
std::vector<char> flood(const Volume& v, std::array<std::int64_t, 3> seed, In&& is_in) {
  const Size3 s = v.size();
  std::vector<char> seen(static_cast<std::size_t>(s.count()), 0);
  auto idx = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    return static_cast<std::size_t>(x + s.x * (y + s.y * z));
  };
  std::queue<std::array<std::int64_t, 3>> todo;
  if (is_in(seed[0], seed[1], seed[2])) {
    seen[idx(seed[0], seed[1], seed[2])] = 1;
    todo.push(seed);
  }
  constexpr int kSteps[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  while (!todo.empty()) {
    const auto c = todo.front();
    todo.pop();
    for (const auto& d : kSteps) {
      const std::int64_t x = c[0] + d[0], y = c[1] + d[1], z = c[2] + d[2];
      if (x < 0 || y < 0 || z < 0 || x >= s.x || y >= s.y || z >= s.z) continue;
      if (seen[idx(x, y, z)] || !is_in(x, y, z)) continue;
      seen[idx(x, y, z)] = 1;
      todo.push({x, y, z});
    }
  }
  return seen;
}

// The voxel whose centre is nearest to world point p (direction identity).
std::array<std::int64_t, 3> nearest_voxel(const Volume& v, const Vec3& p) {
  const Vec3 ijk = (p - v.origin_mm).cwiseQuotient(v.spacing_mm);
  return {std::llround(ijk.x()), std::llround(ijk.y()), std::llround(ijk.z())};
}

}  // namespace

TEST_CASE("phantom grid is centred on the world origin with identity direction", "[phantom]") {
  siv::PhantomParams p;
  p.size = {9, 10, 7};
  p.spacing_mm = Vec3(0.5, 1.25, 2.0);
  const Volume v = siv::make_phantom(siv::Sphere{Vec3::Zero(), 3.0}, p);
  CHECK(v.size() == p.size);
  CHECK(v.type() == siv::ScalarType::I16);
  CHECK(v.unit == "HU");
  CHECK(v.direction.isApprox(Eigen::Matrix3d::Identity()));
  // The grid centre ((n-1)/2 along each axis) maps to world (0, 0, 0).
  const Vec3 centre = v.world_from_voxel() * Vec3(4.0, 4.5, 3.0);
  CHECK(centre.norm() < 1e-12);
  // Opposite corners are mirror images.
  CHECK((voxel_centre(v, 0, 0, 0) + voxel_centre(v, 8, 9, 6)).norm() < 1e-12);
}

TEST_CASE("sphere voxel count matches 4/3 pi r^3 with anisotropic spacing", "[phantom]") {
  const siv::Sphere sphere{Vec3(3.0, -2.0, 1.5), 20.0};
  siv::PhantomParams p;
  p.size = {61, 50, 41};
  p.spacing_mm = Vec3(0.8, 1.0, 1.3);
  const double expected = siv::exact_volume_mm3(sphere) / voxel_volume_mm3(p);
  CHECK(siv::exact_volume_mm3(sphere) == Approx(4.0 / 3.0 * std::numbers::pi * 8000.0));

  SECTION("binary voxels") {
    const Volume v = siv::make_phantom(sphere, p);
    const auto n = static_cast<double>(count_inside(v, p));
    CHECK(n == Approx(expected).epsilon(0.02));
    // Every voxel agrees with the analytic inside test at its world centre: the shape is not distorted.
    std::int64_t disagree = 0;
    for_each_voxel(v, [&](auto x, auto y, auto z) {
      const bool sampled = v.value(x, y, z) == p.inside_value;
      const bool truth = siv::is_inside(sphere, voxel_centre(v, x, y, z));
      disagree += sampled != truth ? 1 : 0;
    });
    CHECK(disagree == 0);
  }
  SECTION("partial-volume voxels sum to the volume") {
    p.edge_width_voxels = 1.0;
    p.type = siv::ScalarType::F32;
    const Volume v = siv::make_phantom(sphere, p);
    double sum = 0;
    for_each_voxel(v, [&](auto x, auto y, auto z) { sum += inside_fraction(v, p, x, y, z); });
    CHECK(sum == Approx(expected).epsilon(0.01));
    // The values are not binary: some voxels lie strictly between inside and outside.
    std::int64_t partial = 0;
    for_each_voxel(v, [&](auto x, auto y, auto z) {
      const double t = inside_fraction(v, p, x, y, z);
      partial += (t > 0.01 && t < 0.99) ? 1 : 0;
    });
    CHECK(partial > 1000);
  }
}

TEST_CASE("smooth sphere gradient at surface voxels points along the analytic normal", "[phantom]") {
  const siv::Sphere sphere{Vec3(0.7, -0.3, 0.2), 15.0};
  siv::PhantomParams p;
  p.type = siv::ScalarType::F32;
  p.edge_width_voxels = 3.0;
  p.size = {45, 45, 45};
  const Vec3 spacing = GENERATE(Vec3(1.0, 1.0, 1.0), Vec3(0.9, 1.0, 1.2));
  p.spacing_mm = spacing;
  const Volume v = siv::make_phantom(sphere, p);

  double worst = 0;
  std::int64_t tested = 0;
  for_each_voxel(v, [&](auto x, auto y, auto z) {
    const Vec3 w = voxel_centre(v, x, y, z);
    if (std::abs(siv::signed_distance_mm(sphere, w)) > 0.5 * spacing.minCoeff()) return;
    // Values rise inwards, so the outward normal is minus the gradient.
    const Vec3 g = -central_gradient(v, x, y, z);
    worst = std::max(worst, angle_deg(g, siv::outward_normal(sphere, w)));
    ++tested;
  });
  INFO("spacing " << spacing.transpose() << ", " << tested << " surface voxels");
  CHECK(tested > 1000);
  CHECK(worst < 3.0);
}

TEST_CASE("sphere analytic answers", "[phantom]") {
  const siv::Sphere s{Vec3(1, 2, 3), 5};
  CHECK(siv::signed_distance_mm(s, Vec3(1, 2, 3)) == Approx(-5));
  CHECK(siv::signed_distance_mm(s, Vec3(1, 2, 11)) == Approx(3));
  CHECK(siv::outward_normal(s, Vec3(1, -4, 3)).isApprox(Vec3(0, -1, 0)));
  CHECK(siv::is_inside(s, Vec3(1, 2, 8)));  // on the surface counts as inside
  CHECK_FALSE(siv::is_inside(s, Vec3(1, 2, 8.001)));
  CHECK_THROWS_AS(siv::exact_volume_mm3(siv::Sphere{Vec3::Zero(), 0.0}), siv::InputError);
  CHECK_THROWS_AS(siv::make_phantom(siv::Sphere{Vec3::Zero(), std::nan("")}), siv::InputError);
}

TEST_CASE("phantom params are validated", "[phantom]") {
  siv::PhantomParams p;
  p.size = {8, 8, 8};
  SECTION("spacing") {
    p.spacing_mm = Vec3(1, 0, 1);
    CHECK_THROWS_AS(siv::make_phantom(siv::Sphere{}, p), siv::InputError);
  }
  SECTION("size") {
    p.size = {8, 0, 8};
    CHECK_THROWS_AS(siv::make_phantom(siv::Sphere{}, p), siv::InputError);
  }
  SECTION("noise") {
    p.noise_sigma = -1;
    CHECK_THROWS_AS(siv::make_phantom(siv::Sphere{}, p), siv::InputError);
  }
  SECTION("edge width") {
    p.edge_width_voxels = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(siv::make_phantom(siv::Sphere{}, p), siv::InputError);
  }
}

TEST_CASE("torus has a hole and its volume is 2 pi^2 R r^2", "[phantom]") {
  // r = 6.5, not a whole number of voxels: a tube of integer radius centred on a voxel plane loses 2.5 %
  // of its lattice points to the endpoint error of sampling sqrt(r^2 - z^2) at whole z.
  siv::Torus torus;
  torus.major_radius_mm = 18;
  torus.minor_radius_mm = 6.5;
  siv::PhantomParams p;
  p.size = {65, 65, 65};
  const double R = 18, r = 6.5;
  CHECK(siv::exact_volume_mm3(torus) == Approx(2 * std::numbers::pi * std::numbers::pi * R * r * r));

  SECTION("upright, isotropic") {
    const Volume v = siv::make_phantom(torus, p);
    // The centre voxel (world 0, 0, 0) lies in the hole; the tube's core is inside.
    CHECK(voxel_centre(v, 32, 32, 32).norm() < 1e-12);
    CHECK(v.value(32, 32, 32) == p.outside_value);
    CHECK(v.value(32 + 18, 32, 32) == p.inside_value);
    CHECK(v.value(32, 32 - 18, 32) == p.inside_value);
    // Along the x axis through the centre: outside, inside (tube), outside (hole), inside, outside.
    int changes = 0;
    for (std::int64_t x = 1; x < 65; ++x) changes += v.value(x, 32, 32) != v.value(x - 1, 32, 32) ? 1 : 0;
    CHECK(changes == 4);
    CHECK(static_cast<double>(count_inside(v, p)) == Approx(siv::exact_volume_mm3(torus)).epsilon(0.02));
  }
  SECTION("tilted axis, anisotropic spacing") {
    torus.axis = Vec3(1, 1, 2);
    torus.centre_mm = Vec3(1.5, -1, 0.5);
    p.spacing_mm = Vec3(0.7, 0.9, 1.1);
    p.size = {81, 65, 61};
    const Volume v = siv::make_phantom(torus, p);
    const auto hole = nearest_voxel(v, torus.centre_mm);
    CHECK_FALSE(siv::is_inside(torus, voxel_centre(v, hole[0], hole[1], hole[2])));
    CHECK(v.value(hole[0], hole[1], hole[2]) == p.outside_value);
    const double expected = siv::exact_volume_mm3(torus) / voxel_volume_mm3(p);
    CHECK(static_cast<double>(count_inside(v, p)) == Approx(expected).epsilon(0.02));
  }
}

TEST_CASE("torus analytic normal is the gradient of its signed distance", "[phantom]") {
  siv::Torus t;
  t.axis = Vec3(0.3, -0.2, 1.0);
  t.centre_mm = Vec3(2, 1, -1);
  siv::Pcg32 rng(7, 11);
  const double h = 1e-6;
  for (int i = 0; i < 200; ++i) {
    const Vec3 q(rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-15, 15));
    Vec3 g;
    for (int a = 0; a < 3; ++a) {
      Vec3 d = Vec3::Zero();
      d[a] = h;
      g[a] = (siv::signed_distance_mm(t, q + d) - siv::signed_distance_mm(t, q - d)) / (2 * h);
    }
    INFO("point " << q.transpose());
    CHECK(angle_deg(g, siv::outward_normal(t, q)) < 0.01);
    CHECK(g.norm() == Approx(1.0).epsilon(1e-5));  // a true distance field
  }
}

TEST_CASE("nested shells alternate inside and outside along a ray", "[phantom]") {
  const siv::NestedShells shells;  // radii 4 8 12 16 20 24 mm
  siv::PhantomParams p;
  p.size = {63, 63, 63};
  const Volume v = siv::make_phantom(shells, p);
  const std::int64_t c = 31;
  REQUIRE(voxel_centre(v, c, c, c).norm() < 1e-12);

  SECTION("along +x, boundaries exactly at the radii") {
    std::vector<std::int64_t> boundaries;  // first voxel after each change
    for (std::int64_t d = 1; c + d < 63; ++d)
      if (v.value(c + d, c, c) != v.value(c + d - 1, c, c)) boundaries.push_back(d);
    // Inside on [4, 8], [12, 16], [20, 24] mm (surface voxels count as inside).
    CHECK(boundaries == std::vector<std::int64_t>{4, 9, 12, 17, 20, 25});
    CHECK(v.value(c, c, c) == p.outside_value);
    CHECK(v.value(c + 6, c, c) == p.inside_value);
  }
  SECTION("along a diagonal ray the state alternates, starting outside") {
    const Vec3 dir = Vec3(1, 2, -2).normalized();
    const std::vector<double> radii = shells.radii_mm;
    bool previous = false;
    std::vector<bool> states;  // analytic state of each run along the ray
    states.push_back(false);
    for (int i = 0; i < 600; ++i) {
      const double t = 0.025 + 0.05 * i;  // never exactly on a boundary
      const Vec3 w = t * dir;
      const bool truth = siv::is_inside(shells, w);
      if (truth != previous) states.push_back(truth);
      previous = truth;
      // Away from the boundaries (by more than half a voxel diagonal) the voxel nearest to the ray agrees.
      double clearance = 1e9;
      for (const double r : radii) clearance = std::min(clearance, std::abs(t - r));
      if (clearance <= 0.87) continue;
      const auto ijk = nearest_voxel(v, w);
      INFO("t = " << t);
      CHECK((v.value(ijk[0], ijk[1], ijk[2]) == p.inside_value) == truth);
    }
    // Out, in, out, in, out, in, out: six boundaries, alternating.
    CHECK(states == std::vector<bool>{false, true, false, true, false, true, false});
  }
  SECTION("normals point out of the material, towards the centre on inner surfaces") {
    CHECK(siv::outward_normal(shells, Vec3(0, 0, 8.2)).isApprox(Vec3(0, 0, 1)));
    CHECK(siv::outward_normal(shells, Vec3(0, 0, 11.9)).isApprox(Vec3(0, 0, -1)));
    CHECK(siv::outward_normal(shells, Vec3(0, 0, 12.3)).isApprox(Vec3(0, 0, -1)));
    CHECK(siv::signed_distance_mm(shells, Vec3(0, 13, 0)) == Approx(-1));
    CHECK(siv::signed_distance_mm(shells, Vec3(0, 0, 10)) == Approx(2));
    CHECK(siv::signed_distance_mm(shells, Vec3::Zero()) == Approx(4));
  }
  SECTION("voxel count matches the shell volumes") {
    double expected = 0;
    for (int k = 0; k < 3; ++k) {
      const double a = 4 + 8 * k, b = a + 4;
      expected += 4.0 / 3.0 * std::numbers::pi * (b * b * b - a * a * a);
    }
    CHECK(siv::exact_volume_mm3(shells) == Approx(expected));
    CHECK(static_cast<double>(count_inside(v, p)) == Approx(expected).epsilon(0.03));
  }
  SECTION("a solid core and bad radii") {
    const siv::NestedShells core{Vec3::Zero(), {0, 5, 10, 12}};
    CHECK(siv::signed_distance_mm(core, Vec3(1, 0, 0)) == Approx(-4));
    CHECK(siv::is_inside(core, Vec3::Zero()));
    CHECK_THROWS_AS(siv::exact_volume_mm3(siv::NestedShells{Vec3::Zero(), {4, 8, 12}}), siv::InputError);
    CHECK_THROWS_AS(siv::exact_volume_mm3(siv::NestedShells{Vec3::Zero(), {4, 8, 8, 12}}), siv::InputError);
  }
}

TEST_CASE("two touching spheres meet in exactly one small region", "[phantom]") {
  siv::TouchingSpheres pair;  // radii 12 and 9 mm, contact at the origin, axis +x
  siv::PhantomParams p;
  p.size = {53, 33, 33};
  const double edge = GENERATE(0.0, 1.0);
  p.edge_width_voxels = edge;
  INFO("edge width " << edge << " voxels");
  const Volume v = siv::make_phantom(pair, p);
  const siv::Sphere a = siv::sphere_a(pair), b = siv::sphere_b(pair);
  CHECK(a.centre_mm.isApprox(Vec3(-12, 0, 0)));
  CHECK(b.centre_mm.isApprox(Vec3(9, 0, 0)));
  CHECK(siv::exact_volume_mm3(pair) == Approx(siv::exact_volume_mm3(a) + siv::exact_volume_mm3(b)));

  auto in = [&](std::int64_t x, std::int64_t y, std::int64_t z) { return inside_fraction(v, p, x, y, z) >= 0.5; };

  // Voxels inside both balls: at most the one at the contact point.
  std::int64_t both = 0;
  for_each_voxel(v, [&](auto x, auto y, auto z) {
    const Vec3 w = voxel_centre(v, x, y, z);
    both += siv::is_inside(a, w) && siv::is_inside(b, w) ? 1 : 0;
  });
  CHECK(both <= 1);

  // A line of voxels along the axis joins the two centres.
  const auto ca = nearest_voxel(v, a.centre_mm), cb = nearest_voxel(v, b.centre_mm);
  for (std::int64_t x = ca[0]; x <= cb[0]; ++x) {
    INFO("x = " << x);
    CHECK(in(x, ca[1], ca[2]));
  }
  const auto joined = flood(v, ca, in);
  const Size3 s = v.size();
  CHECK(joined[static_cast<std::size_t>(cb[0] + s.x * (cb[1] + s.y * cb[2]))] == 1);

  // The voxels where the two balls meet (an inside voxel nearer to a face-adjacent to an inside voxel nearer
  // to b) all lie within a voxel or two of the contact point.
  auto nearer_a = [&](const Vec3& w) { return siv::signed_distance_mm(a, w) <= siv::signed_distance_mm(b, w); };
  std::int64_t contact = 0;
  double farthest = 0;
  for_each_voxel(v, [&](auto x, auto y, auto z) {
    if (!in(x, y, z)) return;
    const Vec3 w0 = voxel_centre(v, x, y, z);
    const std::int64_t next[3][3] = {{x + 1, y, z}, {x, y + 1, z}, {x, y, z + 1}};
    for (const auto& q : next) {
      if (q[0] >= s.x || q[1] >= s.y || q[2] >= s.z || !in(q[0], q[1], q[2])) continue;
      const Vec3 w1 = voxel_centre(v, q[0], q[1], q[2]);
      if (nearer_a(w0) == nearer_a(w1)) continue;
      ++contact;
      farthest = std::max(farthest, (0.5 * (w0 + w1) - pair.contact_mm).norm());
    }
  });
  CHECK(contact >= 1);
  CHECK(contact <= 9);
  CHECK(farthest <= 2.0);

  // Cutting out the voxels within 2 mm of the contact separates the balls: they touch nowhere else.
  auto in_cut = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    return in(x, y, z) && (voxel_centre(v, x, y, z) - pair.contact_mm).norm() > 2.0;
  };
  const auto cut = flood(v, ca, in_cut);
  CHECK(cut[static_cast<std::size_t>(cb[0] + s.x * (cb[1] + s.y * cb[2]))] == 0);
}

TEST_CASE("Marschner-Lobb analytic gradient matches finite differences", "[phantom]") {
  const siv::MarschnerLobb ml;
  CHECK(siv::marschner_lobb_value(ml, Vec3::Zero()) == Approx(0.6));  // (1 + 0.25 * 2) / 2.5
  siv::Pcg32 rng(2024, 3);
  const double h = 1e-6;
  std::vector<Vec3> points = {Vec3::Zero(), Vec3(0, 0, 0.5), Vec3(1e-9, 0, -0.3), Vec3(1, 1, 1)};
  for (int i = 0; i < 500; ++i) points.emplace_back(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  for (const double extent : {1.0, 20.0}) {
    siv::MarschnerLobb m = ml;
    m.half_extent_mm = extent;
    for (const Vec3& q : points) {
      const Vec3 p = q * extent;
      Vec3 fd;
      for (int a = 0; a < 3; ++a) {
        Vec3 d = Vec3::Zero();
        d[a] = h * extent;
        fd[a] = (siv::marschner_lobb_value(m, p + d) - siv::marschner_lobb_value(m, p - d)) / (2 * h * extent);
      }
      const Vec3 g = siv::marschner_lobb_gradient(m, p);
      INFO("q " << q.transpose() << " extent " << extent << " analytic " << g.transpose() << " fd "
                << fd.transpose());
      CHECK((g - fd).norm() <= 1e-5 * (1.0 + g.norm()) / extent);
    }
  }
}

TEST_CASE("Marschner-Lobb volume samples the signal on the cube -1..1 mm", "[phantom]") {
  const siv::MarschnerLobb ml;
  const siv::PhantomParams p = siv::marschner_lobb_grid(ml, 41);
  const Volume v = siv::make_phantom(ml, p);
  CHECK(v.size() == Size3{41, 41, 41});
  CHECK(v.type() == siv::ScalarType::F32);
  CHECK(v.unit.empty());
  CHECK(v.spacing_mm.isApprox(Vec3::Constant(0.05)));
  CHECK(voxel_centre(v, 0, 0, 0).isApprox(Vec3(-1, -1, -1)));
  CHECK(voxel_centre(v, 40, 40, 40).isApprox(Vec3(1, 1, 1)));
  double worst = 0, lo = 1, hi = 0;
  for_each_voxel(v, [&](auto x, auto y, auto z) {
    const double s = v.value(x, y, z);
    worst = std::max(worst, std::abs(s - siv::marschner_lobb_value(ml, voxel_centre(v, x, y, z))));
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  });
  CHECK(worst < 1e-6);
  CHECK(lo >= 0.0);
  CHECK(hi <= 1.0);
  CHECK(hi - lo > 0.9);
  CHECK_THROWS_AS(siv::marschner_lobb_grid(ml, 1), siv::InputError);
}

TEST_CASE("phantom noise is seeded: same seed same voxels, other seed other noise", "[phantom]") {
  siv::PhantomParams p;
  p.size = {24, 20, 16};
  p.noise_sigma = 40;
  p.seed = 12345;
  const siv::Torus torus{Vec3::Zero(), Vec3::UnitZ(), 7, 2};
  const Volume a = siv::make_phantom(torus, p);
  const Volume b = siv::make_phantom(torus, p);
  CHECK(siv::same_voxels(a, b));
  p.seed = 12346;
  const Volume c = siv::make_phantom(torus, p);
  CHECK_FALSE(siv::same_voxels(a, c));
  std::int64_t differing = 0;
  for_each_voxel(a, [&](auto x, auto y, auto z) { differing += a.value(x, y, z) != c.value(x, y, z) ? 1 : 0; });
  CHECK(differing > a.voxel_count() * 9 / 10);
  // Without noise the seed does not matter.
  p.noise_sigma = 0;
  const Volume d = siv::make_phantom(torus, p);
  p.seed = 1;
  CHECK(siv::same_voxels(d, siv::make_phantom(torus, p)));
  // The Marschner-Lobb signal takes noise too.
  siv::PhantomParams m = siv::marschner_lobb_grid({}, 20);
  m.noise_sigma = 0.01;
  m.seed = 5;
  const Volume e = siv::make_phantom(siv::MarschnerLobb{}, m);
  CHECK(siv::same_voxels(e, siv::make_phantom(siv::MarschnerLobb{}, m)));
  m.seed = 6;
  CHECK_FALSE(siv::same_voxels(e, siv::make_phantom(siv::MarschnerLobb{}, m)));
}

TEST_CASE("phantom noise has mean 0 and std sigma in a flat region", "[phantom]") {
  siv::PhantomParams p;
  p.size = {64, 64, 64};
  p.noise_sigma = 50;
  p.seed = 99;
  const auto type = GENERATE(siv::ScalarType::I16, siv::ScalarType::F32);
  p.type = type;
  const siv::Sphere small{Vec3::Zero(), 5};
  const Volume v = siv::make_phantom(small, p);
  double sum = 0, sum2 = 0;
  std::int64_t n = 0;
  for_each_voxel(v, [&](auto x, auto y, auto z) {
    if (siv::signed_distance_mm(small, voxel_centre(v, x, y, z)) < 3) return;  // flat, outside region only
    const double e = v.value(x, y, z) - p.outside_value;
    sum += e;
    sum2 += e * e;
    ++n;
  });
  const double mean = sum / static_cast<double>(n);
  const double sd = std::sqrt(sum2 / static_cast<double>(n) - mean * mean);
  INFO("type " << siv::to_string(type) << ", n = " << n << ", mean " << mean << ", sd " << sd);
  CHECK(n > 200000);
  CHECK(std::abs(mean) < 4 * p.noise_sigma / std::sqrt(static_cast<double>(n)));
  CHECK(sd == Approx(p.noise_sigma).epsilon(0.01));
}

TEST_CASE("integer phantoms round and clamp to the type's range", "[phantom]") {
  siv::PhantomParams p;
  p.size = {21, 21, 21};
  p.type = siv::ScalarType::U8;
  p.inside_value = 300;  // beyond u8: clamps to 255
  p.outside_value = -5;  // clamps to 0
  const Volume v = siv::make_phantom(siv::Sphere{Vec3::Zero(), 5}, p);
  CHECK(v.value(10, 10, 10) == 255);
  CHECK(v.value(0, 0, 0) == 0);
}

TEST_CASE("phantom shapes print themselves", "[phantom]") {
  CHECK(siv::to_string(siv::Sphere{Vec3(1, 2, 3), 4}).find("r=4") != std::string::npos);
  CHECK(siv::to_string(siv::Torus{}).find("R=18") != std::string::npos);
  CHECK(siv::to_string(siv::NestedShells{}).find("24") != std::string::npos);
  CHECK(siv::to_string(siv::TouchingSpheres{}).find("rb=9") != std::string::npos);
  CHECK(siv::to_string(siv::MarschnerLobb{}).find("alpha=0.25") != std::string::npos);
}
