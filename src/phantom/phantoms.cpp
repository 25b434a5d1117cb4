// Analytic test volumes: exact shape functions and their sampling onto a voxel grid.
#include "phantom/phantoms.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <type_traits>

#include "core/error.h"
#include "core/rng.h"
#include "io/read_options.h"

namespace siv {
namespace {

constexpr double kPi = std::numbers::pi;

[[noreturn]] void bad(const std::string& field, const std::string& message) {
  throw InputError("", field, message);
}

void check_positive(double v, const std::string& field) {
  if (!(std::isfinite(v) && v > 0)) bad(field, "must be a finite number > 0, not " + std::to_string(v));
}

void check_point(const Eigen::Vector3d& p, const std::string& field) {
  if (!p.allFinite()) bad(field, "must be finite numbers");
}

Eigen::Vector3d unit_axis(const Eigen::Vector3d& axis, const std::string& field) {
  const double len = axis.norm();
  if (!(std::isfinite(len) && len > 0)) bad(field, "must be a finite non-zero vector");
  return axis / len;
}

// A unit vector perpendicular to the unit vector a.
Eigen::Vector3d any_perpendicular(const Eigen::Vector3d& a) {
  const Eigen::Vector3d helper = std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return a.cross(helper).normalized();
}

void validate(const Sphere& s) {
  check_point(s.centre_mm, "sphere.centre_mm");
  check_positive(s.radius_mm, "sphere.radius_mm");
}

void validate(const Torus& t) {
  check_point(t.centre_mm, "torus.centre_mm");
  unit_axis(t.axis, "torus.axis");
  check_positive(t.minor_radius_mm, "torus.minor_radius_mm");
  check_positive(t.major_radius_mm, "torus.major_radius_mm");
  if (!(t.major_radius_mm > t.minor_radius_mm))
    bad("torus.major_radius_mm", "must exceed minor_radius_mm (" + std::to_string(t.minor_radius_mm) +
                                     ") so that the torus has a hole");
}

void validate(const NestedShells& s) {
  check_point(s.centre_mm, "shells.centre_mm");
  const auto& r = s.radii_mm;
  if (r.empty() || r.size() % 2 != 0)
    bad("shells.radii_mm", "needs an even, non-zero count of radii (inner and outer of each shell), not " +
                               std::to_string(r.size()));
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!std::isfinite(r[i]) || r[i] < 0)
      bad("shells.radii_mm." + std::to_string(i), "must be a finite number >= 0");
    if (i > 0 && !(r[i] > r[i - 1]))
      bad("shells.radii_mm." + std::to_string(i), "radii must increase strictly");
  }
}

void validate(const TouchingSpheres& s) {
  check_point(s.contact_mm, "touching_spheres.contact_mm");
  unit_axis(s.axis, "touching_spheres.axis");
  check_positive(s.radius_a_mm, "touching_spheres.radius_a_mm");
  check_positive(s.radius_b_mm, "touching_spheres.radius_b_mm");
}

void validate(const MarschnerLobb& m) {
  if (!std::isfinite(m.f_m)) bad("marschner_lobb.f_m", "must be a finite number");
  if (!(std::isfinite(m.alpha) && m.alpha >= 0)) bad("marschner_lobb.alpha", "must be a finite number >= 0");
  check_positive(m.half_extent_mm, "marschner_lobb.half_extent_mm");
}

// Unit vector from `centre` towards p; +z at the centre itself.
Eigen::Vector3d radial(const Eigen::Vector3d& centre, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - centre;
  const double len = d.norm();
  return len > 0 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitZ();
}

// Shells: index of the shell whose signed distance is the smallest, and that distance.
struct NearestShell {
  std::size_t shell = 0;
  double sd = 0;        // mm, negative inside the shell
  bool is_outer = true; // whether the nearest boundary of that shell is its outer radius
};

NearestShell nearest_shell(const NestedShells& s, const Eigen::Vector3d& p) {
  const double d = (p - s.centre_mm).norm();
  NearestShell best;
  best.sd = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < s.radii_mm.size(); k += 2) {
    const double inner = s.radii_mm[k], outer = s.radii_mm[k + 1];
    const double to_outer = d - outer;                                          // > 0 beyond the shell
    const double to_inner = inner > 0 ? inner - d : -std::numeric_limits<double>::infinity();  // > 0 in the hole
    const double sd = std::max(to_outer, to_inner);
    if (sd < best.sd) best = {k / 2, sd, to_outer >= to_inner};
  }
  return best;
}

// The grid: voxel centres placed symmetrically about world (0, 0, 0).
void validate(const PhantomParams& p) {
  if (!p.spacing_mm.allFinite() || !(p.spacing_mm.minCoeff() > 0))
    bad("spacing_mm", "every spacing must be a finite number > 0");
  if (!(std::isfinite(p.edge_width_voxels) && p.edge_width_voxels >= 0))
    bad("edge_width_voxels", "must be a finite number >= 0");
  if (!(std::isfinite(p.noise_sigma) && p.noise_sigma >= 0)) bad("noise_sigma", "must be a finite number >= 0");
  if (!std::isfinite(p.inside_value)) bad("inside_value", "must be a finite number");
  if (!std::isfinite(p.outside_value)) bad("outside_value", "must be a finite number");
}

double centre_coordinate(std::int64_t i, std::int64_t n, double spacing) {
  return (static_cast<double>(i) - 0.5 * static_cast<double>(n - 1)) * spacing;
}

template <class T>
T to_sample(double v) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(v);
  } else {
    const double r = std::nearbyint(v);
    const double lo = static_cast<double>(std::numeric_limits<T>::lowest());
    const double hi = static_cast<double>(std::numeric_limits<T>::max());
    return static_cast<T>(std::clamp(r, lo, hi));
  }
}

// Evaluates value_at(world mm) at every voxel centre, adds noise, stores in the params' type.
template <class ValueAt>
Volume sample_grid(const PhantomParams& params, ScalarType default_type, const std::string& unit,
                   ValueAt&& value_at) {
  validate(params);
  const ScalarType type = params.type.value_or(default_type);
  checked_voxel_bytes(params.size, type, ReadOptions{}, "", "size");

  Volume v;
  v.voxels = make_voxel_array(type, params.size);
  v.spacing_mm = params.spacing_mm;
  v.direction = Eigen::Matrix3d::Identity();
  for (int a = 0; a < 3; ++a) {
    const std::int64_t n = a == 0 ? params.size.x : a == 1 ? params.size.y : params.size.z;
    v.origin_mm[a] = centre_coordinate(0, n, params.spacing_mm[a]);
  }
  v.unit = unit;

  Pcg32 rng = derive_stream(params.seed, kPhantomNoiseStage, 0);
  const bool has_noise = params.noise_sigma > 0;
  const Size3 n = params.size;
  visit_voxels(v, [&](auto& array) {
    using T = std::remove_reference_t<decltype(array(0, 0, 0))>;
    for (std::int64_t z = 0; z < n.z; ++z) {
      const double pz = centre_coordinate(z, n.z, params.spacing_mm.z());
      for (std::int64_t y = 0; y < n.y; ++y) {
        const double py = centre_coordinate(y, n.y, params.spacing_mm.y());
        for (std::int64_t x = 0; x < n.x; ++x) {
          const Eigen::Vector3d p(centre_coordinate(x, n.x, params.spacing_mm.x()), py, pz);
          double value = value_at(p);
          if (has_noise) value += params.noise_sigma * rng.normal();
          array(x, y, z) = to_sample<T>(value);
        }
      }
    }
  });
  return v;
}

// The shape sampling rule of phantoms.h.
template <class Shape>
Volume sample_shape(const Shape& shape, const PhantomParams& params) {
  validate(shape);
  const double inside = params.inside_value, outside = params.outside_value;
  const double width = params.edge_width_voxels;
  const double reach_mm = 0.5 * width * params.spacing_mm.maxCoeff();  // beyond it the ramp is flat
  return sample_grid(params, ScalarType::I16, "HU", [&](const Eigen::Vector3d& p) {
    const double sd = signed_distance_mm(shape, p);
    double t = 0;
    if (width == 0) {
      t = sd <= 0 ? 1.0 : 0.0;
    } else if (sd <= -reach_mm) {
      t = 1;
    } else if (sd >= reach_mm) {
      t = 0;
    } else {
      const double w = width * outward_normal(shape, p).cwiseProduct(params.spacing_mm).norm();
      t = std::clamp(0.5 - sd / w, 0.0, 1.0);
    }
    return outside + t * (inside - outside);
  });
}

}  // namespace

// Sphere

double signed_distance_mm(const Sphere& s, const Eigen::Vector3d& p_mm) {
  validate(s);
  return (p_mm - s.centre_mm).norm() - s.radius_mm;
}

Eigen::Vector3d outward_normal(const Sphere& s, const Eigen::Vector3d& p_mm) {
  validate(s);
  return radial(s.centre_mm, p_mm);
}

bool is_inside(const Sphere& s, const Eigen::Vector3d& p_mm) { return signed_distance_mm(s, p_mm) <= 0; }

double exact_volume_mm3(const Sphere& s) {
  validate(s);
  return 4.0 / 3.0 * kPi * s.radius_mm * s.radius_mm * s.radius_mm;
}

// Torus

namespace {
// The point of the torus's core circle nearest to p (for p on the axis, a fixed one).
Eigen::Vector3d nearest_core_point(const Torus& t, const Eigen::Vector3d& p) {
  const Eigen::Vector3d a = t.axis.normalized();
  const Eigen::Vector3d d = p - t.centre_mm;
  const Eigen::Vector3d in_plane = d - a * a.dot(d);
  const double rho = in_plane.norm();
  const Eigen::Vector3d dir = rho > 0 ? Eigen::Vector3d(in_plane / rho) : any_perpendicular(a);
  return t.centre_mm + t.major_radius_mm * dir;
}
}  // namespace

double signed_distance_mm(const Torus& t, const Eigen::Vector3d& p_mm) {
  validate(t);
  return (p_mm - nearest_core_point(t, p_mm)).norm() - t.minor_radius_mm;
}

Eigen::Vector3d outward_normal(const Torus& t, const Eigen::Vector3d& p_mm) {
  validate(t);
  const Eigen::Vector3d c = nearest_core_point(t, p_mm);
  const Eigen::Vector3d d = p_mm - c;
  const double len = d.norm();
  if (len > 0) return d / len;
  return t.axis.normalized();  // on the core circle itself
}

bool is_inside(const Torus& t, const Eigen::Vector3d& p_mm) { return signed_distance_mm(t, p_mm) <= 0; }

double exact_volume_mm3(const Torus& t) {
  validate(t);
  return 2.0 * kPi * kPi * t.major_radius_mm * t.minor_radius_mm * t.minor_radius_mm;
}

// Nested shells

double signed_distance_mm(const NestedShells& s, const Eigen::Vector3d& p_mm) {
  validate(s);
  return nearest_shell(s, p_mm).sd;
}

Eigen::Vector3d outward_normal(const NestedShells& s, const Eigen::Vector3d& p_mm) {
  validate(s);
  const Eigen::Vector3d r = radial(s.centre_mm, p_mm);
  return nearest_shell(s, p_mm).is_outer ? r : Eigen::Vector3d(-r);
}

bool is_inside(const NestedShells& s, const Eigen::Vector3d& p_mm) { return signed_distance_mm(s, p_mm) <= 0; }

double exact_volume_mm3(const NestedShells& s) {
  validate(s);
  double v = 0;
  for (std::size_t k = 0; k + 1 < s.radii_mm.size(); k += 2) {
    const double a = s.radii_mm[k], b = s.radii_mm[k + 1];
    v += 4.0 / 3.0 * kPi * (b * b * b - a * a * a);
  }
  return v;
}

// Touching spheres

Sphere sphere_a(const TouchingSpheres& s) {
  validate(s);
  return {s.contact_mm - s.radius_a_mm * s.axis.normalized(), s.radius_a_mm};
}

Sphere sphere_b(const TouchingSpheres& s) {
  validate(s);
  return {s.contact_mm + s.radius_b_mm * s.axis.normalized(), s.radius_b_mm};
}

// The union's signed distance is the smaller of the two: the interiors are disjoint, so it is exact
// inside as well as outside.
double signed_distance_mm(const TouchingSpheres& s, const Eigen::Vector3d& p_mm) {
  return std::min(signed_distance_mm(sphere_a(s), p_mm), signed_distance_mm(sphere_b(s), p_mm));
}

Eigen::Vector3d outward_normal(const TouchingSpheres& s, const Eigen::Vector3d& p_mm) {
  const Sphere a = sphere_a(s), b = sphere_b(s);
  return signed_distance_mm(a, p_mm) <= signed_distance_mm(b, p_mm) ? outward_normal(a, p_mm)
                                                                     : outward_normal(b, p_mm);
}

bool is_inside(const TouchingSpheres& s, const Eigen::Vector3d& p_mm) { return signed_distance_mm(s, p_mm) <= 0; }

double exact_volume_mm3(const TouchingSpheres& s) {
  return exact_volume_mm3(sphere_a(s)) + exact_volume_mm3(sphere_b(s));
}

Volume make_phantom(const Sphere& s, const PhantomParams& params) { return sample_shape(s, params); }
Volume make_phantom(const Torus& t, const PhantomParams& params) { return sample_shape(t, params); }
Volume make_phantom(const NestedShells& s, const PhantomParams& params) { return sample_shape(s, params); }
Volume make_phantom(const TouchingSpheres& s, const PhantomParams& params) { return sample_shape(s, params); }

// Marschner–Lobb

double marschner_lobb_value(const MarschnerLobb& m, const Eigen::Vector3d& p_mm) {
  validate(m);
  const Eigen::Vector3d q = p_mm / m.half_extent_mm;
  const double r = std::hypot(q.x(), q.y());
  const double rho_r = std::cos(2.0 * kPi * m.f_m * std::cos(kPi * r / 2.0));
  return (1.0 - std::sin(kPi * q.z() / 2.0) + m.alpha * (1.0 + rho_r)) / (2.0 * (1.0 + m.alpha));
}

// d rho_r / dr = pi^2 f_m sin(pi r / 2) sin(2 pi f_m cos(pi r / 2)); the x and y parts carry x / r and
// y / r, written with sin(pi r / 2) / r, which tends to pi / 2 on the axis.
Eigen::Vector3d marschner_lobb_gradient(const MarschnerLobb& m, const Eigen::Vector3d& p_mm) {
  validate(m);
  const Eigen::Vector3d q = p_mm / m.half_extent_mm;
  const double r = std::hypot(q.x(), q.y());
  const double k = 1.0 / (2.0 * (1.0 + m.alpha));
  const double sin_over_r = r > 1e-8 ? std::sin(kPi * r / 2.0) / r : kPi / 2.0;
  const double radial_part =
      m.alpha * k * kPi * kPi * m.f_m * sin_over_r * std::sin(2.0 * kPi * m.f_m * std::cos(kPi * r / 2.0));
  const Eigen::Vector3d dq(radial_part * q.x(), radial_part * q.y(), -k * (kPi / 2.0) * std::cos(kPi * q.z() / 2.0));
  return dq / m.half_extent_mm;  // chain rule: d/dp = (d/dq) / half_extent
}

PhantomParams marschner_lobb_grid(const MarschnerLobb& m, std::int64_t samples) {
  validate(m);
  if (samples < 2) bad("samples", "the Marschner–Lobb grid needs at least 2 samples per axis");
  PhantomParams p;
  p.size = {samples, samples, samples};
  p.spacing_mm = Eigen::Vector3d::Constant(2.0 * m.half_extent_mm / static_cast<double>(samples - 1));
  p.type = ScalarType::F32;
  return p;
}

Volume make_phantom(const MarschnerLobb& m, const PhantomParams& params) {
  validate(m);
  return sample_grid(params, ScalarType::F32, "", [&](const Eigen::Vector3d& p) { return marschner_lobb_value(m, p); });
}

// Printing

namespace {
std::string point(const Eigen::Vector3d& p) {
  std::ostringstream os;
  os << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return os.str();
}
}  // namespace

std::string to_string(const Sphere& s) {
  std::ostringstream os;
  os << "sphere r=" << s.radius_mm << " mm at " << point(s.centre_mm);
  return os.str();
}

std::string to_string(const Torus& t) {
  std::ostringstream os;
  os << "torus R=" << t.major_radius_mm << " mm r=" << t.minor_radius_mm << " mm at " << point(t.centre_mm)
     << " axis " << point(t.axis);
  return os.str();
}

std::string to_string(const NestedShells& s) {
  std::ostringstream os;
  os << "shells at " << point(s.centre_mm) << " radii";
  for (const double r : s.radii_mm) os << " " << r;
  os << " mm";
  return os.str();
}

std::string to_string(const TouchingSpheres& s) {
  std::ostringstream os;
  os << "touching spheres ra=" << s.radius_a_mm << " mm rb=" << s.radius_b_mm << " mm contact "
     << point(s.contact_mm) << " axis " << point(s.axis);
  return os.str();
}

std::string to_string(const MarschnerLobb& m) {
  std::ostringstream os;
  os << "Marschner-Lobb f_m=" << m.f_m << " alpha=" << m.alpha << " half extent " << m.half_extent_mm << " mm";
  return os.str();
}

}  // namespace siv
