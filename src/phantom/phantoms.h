// Analytic test volumes with known answers (STYLE.md habit 11): sphere, torus, nested spherical shells, two
// touching spheres, and the Marschner–Lobb test signal (Marschner & Lobb 1994, "An evaluation of
// reconstruction filters for volume rendering"). Each shape exposes its exact signed distance, outward
// normal, inside test and volume, so tests of segmentation, ray casting, normals and silhouettes can compare
// what they measure on the voxels with the continuous truth.
//
// Geometry: every phantom is defined in WORLD mm about the centre of the volume. The generated Volume has
// direction = identity and an origin chosen so that the centre of the grid (voxel ((nx-1)/2, (ny-1)/2,
// (nz-1)/2)) lies at world (0, 0, 0); anisotropic spacing therefore samples the shapes without distorting them.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/array3.h"
#include "core/scalar_type.h"
#include "volume/volume.h"

namespace siv {

// The stage constant of the noise stream: noise = derive_stream(seed, kPhantomNoiseStage, 0).
inline constexpr std::uint64_t kPhantomNoiseStage = 0x7068616e746f6d01ULL;  // "phantom" + 1

// The grid and sampling every phantom shares.
struct PhantomParams {
  Size3 size{64, 64, 64};                                  // voxels along i, j, k; each >= 1
  Eigen::Vector3d spacing_mm = Eigen::Vector3d::Ones();    // mm between voxel centres along i, j, k; each > 0
  std::optional<ScalarType> type;                          // sample type; unset = i16 for shapes, f32 for Marschner–Lobb
  double inside_value = 1000;                              // shapes: value deep inside, volume units (HU: bone-like)
  double outside_value = -1000;                            // shapes: value far outside, volume units (HU: air)
  double edge_width_voxels = 0;                            // shapes: partial-volume ramp width across the surface, in
                                                           // voxels (see below); 0 = binary voxels
  double noise_sigma = 0;                                  // std dev of additive Gaussian noise, volume units; 0 = none
  std::uint64_t seed = 0;                                  // noise seed (stream kPhantomNoiseStage)
};

// Sampling rule for the shapes, at the centre p of each voxel (point sampling, no supersampling):
//   t = 1 if sd(p) <= 0 else 0                               when edge_width_voxels == 0,
//   t = clamp(0.5 - sd(p) / w, 0, 1), w = edge_width_voxels * |n(p) ∘ spacing_mm|   otherwise,
//   value = outside_value + t * (inside_value - outside_value) + noise_sigma * N(0, 1),
// where sd is the signed distance in mm and n the outward normal; w is one voxel step measured along the
// normal (the spacing itself for an axis-aligned surface, the same width in every direction for cubic voxels).
// So the surface is exactly where the noise-free value crosses the midpoint of inside and outside, and the
// sum of t over the grid approximates exact_volume_mm3 / voxel volume. Integer types round to nearest and
// clamp to their range. Noise is drawn in voxel order (x fastest) from one stream, so the same params give
// the same voxels bit for bit.

// A solid ball.
struct Sphere {
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();  // world mm
  double radius_mm = 20;                                // > 0
};

// A ring torus: the points within minor_radius_mm of the circle of major_radius_mm about `axis`.
struct Torus {
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();  // world mm, centre of the hole
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();      // axis of symmetry through the hole; any non-zero length
  double major_radius_mm = 18;                          // centre of the hole to the centre of the tube; > minor
  double minor_radius_mm = 6;                           // radius of the tube; > 0
};

// Concentric spherical shells. Material fills radius_mm in [radii_mm[0], radii_mm[1]], [radii_mm[2],
// radii_mm[3]], ...: an even count of strictly increasing radii; radii_mm[0] == 0 makes a solid core.
struct NestedShells {
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();  // world mm
  std::vector<double> radii_mm = {4, 8, 12, 16, 20, 24};  // boundaries, mm from the centre
};

// Two solid balls that touch at exactly one point, `contact_mm`: ball a lies on the -axis side, ball b on
// the +axis side.
struct TouchingSpheres {
  Eigen::Vector3d contact_mm = Eigen::Vector3d::Zero();  // world mm, the single common point
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();       // from centre a to centre b; any non-zero length
  double radius_a_mm = 12;                               // > 0
  double radius_b_mm = 9;                                // > 0
};
Sphere sphere_a(const TouchingSpheres& s);
Sphere sphere_b(const TouchingSpheres& s);

// The analytic answers, at a world point p (mm). signed_distance_mm is the exact Euclidean distance to the
// surface, negative inside. outward_normal is the unit gradient of the signed distance (for shells it points
// from material to the nearest empty side, so towards the centre on an inner surface); where that is not
// unique (the centre of a sphere, the axis of a torus) a fixed direction is returned. is_inside means
// sd <= 0. exact_volume_mm3 is the volume of the continuous solid. All throw InputError (field named after
// the member) for invalid shapes.
double signed_distance_mm(const Sphere& s, const Eigen::Vector3d& p_mm);
Eigen::Vector3d outward_normal(const Sphere& s, const Eigen::Vector3d& p_mm);
bool is_inside(const Sphere& s, const Eigen::Vector3d& p_mm);
double exact_volume_mm3(const Sphere& s);  // 4/3 pi r^3

double signed_distance_mm(const Torus& t, const Eigen::Vector3d& p_mm);
Eigen::Vector3d outward_normal(const Torus& t, const Eigen::Vector3d& p_mm);
bool is_inside(const Torus& t, const Eigen::Vector3d& p_mm);
double exact_volume_mm3(const Torus& t);  // 2 pi^2 R r^2

double signed_distance_mm(const NestedShells& s, const Eigen::Vector3d& p_mm);
Eigen::Vector3d outward_normal(const NestedShells& s, const Eigen::Vector3d& p_mm);
bool is_inside(const NestedShells& s, const Eigen::Vector3d& p_mm);
double exact_volume_mm3(const NestedShells& s);  // sum of 4/3 pi (outer^3 - inner^3)

double signed_distance_mm(const TouchingSpheres& s, const Eigen::Vector3d& p_mm);
Eigen::Vector3d outward_normal(const TouchingSpheres& s, const Eigen::Vector3d& p_mm);
bool is_inside(const TouchingSpheres& s, const Eigen::Vector3d& p_mm);
double exact_volume_mm3(const TouchingSpheres& s);  // 4/3 pi (ra^3 + rb^3)

// Samples a shape on the grid of `params` (rule above). Unit "HU", source_path empty.
// Throws InputError naming the bad field (size, spacing_mm, edge_width_voxels, noise_sigma, or the shape's
// member) and ResourceError if the grid would exceed the default memory limit.
Volume make_phantom(const Sphere& s, const PhantomParams& params = {});
Volume make_phantom(const Torus& t, const PhantomParams& params = {});
Volume make_phantom(const NestedShells& s, const PhantomParams& params = {});
Volume make_phantom(const TouchingSpheres& s, const PhantomParams& params = {});

// The Marschner–Lobb signal on ML coordinates q = p_mm / half_extent_mm, meant for q in [-1, 1]^3:
//   rho(q) = (1 - sin(pi qz / 2) + alpha (1 + rho_r(sqrt(qx^2 + qy^2)))) / (2 (1 + alpha)),
//   rho_r(r) = cos(2 pi f_m cos(pi r / 2)).
// Values lie in [0, 1]. The classic test samples it on 40^3 or 41^3 points over [-1, 1]^3.
struct MarschnerLobb {
  double f_m = 6;              // frequency of the radial ripples
  double alpha = 0.25;         // weight of the ripples against the slow z ramp; >= 0
  double half_extent_mm = 1;   // world mm that map to ML coordinate 1; > 0
};
double marschner_lobb_value(const MarschnerLobb& m, const Eigen::Vector3d& p_mm);
// The analytic gradient of marschner_lobb_value with respect to world position, per mm.
Eigen::Vector3d marschner_lobb_gradient(const MarschnerLobb& m, const Eigen::Vector3d& p_mm);

// The classic grid: samples^3 voxels with spacing 2 half_extent_mm / (samples - 1), so the corner voxel
// centres lie at +-half_extent_mm; type f32. Throws InputError if samples < 2.
PhantomParams marschner_lobb_grid(const MarschnerLobb& m = {}, std::int64_t samples = 41);

// Samples the signal at voxel centres (inside/outside values and edge width are not used; noise is).
// Unit empty.
Volume make_phantom(const MarschnerLobb& m, const PhantomParams& params);

// "sphere r=20 mm at (0, 0, 0)" and the like, for failed checks.
std::string to_string(const Sphere& s);
std::string to_string(const Torus& t);
std::string to_string(const NestedShells& s);
std::string to_string(const TouchingSpheres& s);
std::string to_string(const MarschnerLobb& m);

}  // namespace siv
