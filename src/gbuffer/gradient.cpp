// Gradient estimation on a voxel grid (thesis 6.3.1): weighted 4D linear regression over the 26-neighbourhood
// (Neumann, Csébfalvi, König, Gröller 2000), central differences as the baseline, and trilinear interpolation.
#include "gbuffer/gradient.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>

namespace siv {

namespace {

// The 27 offsets of the 3 x 3 x 3 neighbourhood, dx fastest; index 13 is the centre.
constexpr int kCentre = 13;
constexpr int offset_x(int k) { return k % 3 - 1; }
constexpr int offset_y(int k) { return (k / 3) % 3 - 1; }
constexpr int offset_z(int k) { return k / 9 - 1; }

// Regression weights and the normalisers of the decoupled normal equations for one spacing.
//
// Weights: w_k = 1 / |d_k| with d_k the neighbour's offset in mm, as in Neumann et al. 2000 (weights that
// fall with distance; the thesis's "Euclidean distance" is the quantity the weight is a function of). The
// linear model is a local one, so nearer samples describe it better and the corners, which see more
// curvature, count less; yet all 26 neighbours average the noise. Mean angular error on the Marschner-Lobb
// signal at 81^3 voxels (degrees; the measure of tests/gbuffer/gradient_test.cpp, with the weight swapped in a
// copy of the interior sum), noise sigma 0 / 0.01 / 0.03:
// uniform 5.4 / 7.2 / 14.2, 1/d 4.8 / 6.7 / 14.0, 1/d^2 4.2 / 6.4 / 14.3, w = d 6.0 / 7.7 / 14.7, central
// difference 3.7 / 12.3 / 29.6. Weights growing with distance are the worst; 1/d is within 0.4 degrees of the
// best of these on noisy data, which is what CT is. Heavier face weights tend toward central differences.
// The centre sample does not enter A, B, C in the interior (its offset is 0); it gets the largest
// neighbour weight so that it counts for D and in the border solve.
//
// Minimising sum_k w_k (A x_k + B y_k + C z_k + D - f_k)^2 over a neighbourhood that is symmetric under
// each axis reflection (the weights depend only on |x_k|, |y_k|, |z_k|) decouples the normal equations:
// A = sum w f x / sum w x^2, B = sum w f y / sum w y^2, C = sum w f z / sum w z^2, D = sum w f / sum w.
// So (A, B, C) is the least-squares gradient in field units per mm (exact on a linear field).
struct RegressionKernel {
  std::array<double, 27> w{};      // weight of each neighbour
  std::array<double, 27> gx{}, gy{}, gz{};  // w_k x_k / sum w x^2 etc.: A = sum gx_k f_k
};

RegressionKernel make_kernel(const Eigen::Vector3d& spacing_mm) {
  RegressionKernel kernel;
  double max_w = 0;
  for (int k = 0; k < 27; ++k) {
    if (k == kCentre) continue;
    const Eigen::Vector3d d(offset_x(k) * spacing_mm.x(), offset_y(k) * spacing_mm.y(), offset_z(k) * spacing_mm.z());
    kernel.w[k] = 1.0 / d.norm();
    max_w = std::max(max_w, kernel.w[k]);
  }
  kernel.w[kCentre] = max_w;
  double sxx = 0, syy = 0, szz = 0;
  for (int k = 0; k < 27; ++k) {
    const double x = offset_x(k) * spacing_mm.x(), y = offset_y(k) * spacing_mm.y(), z = offset_z(k) * spacing_mm.z();
    sxx += kernel.w[k] * x * x;
    syy += kernel.w[k] * y * y;
    szz += kernel.w[k] * z * z;
  }
  for (int k = 0; k < 27; ++k) {
    kernel.gx[k] = kernel.w[k] * offset_x(k) * spacing_mm.x() / sxx;
    kernel.gy[k] = kernel.w[k] * offset_y(k) * spacing_mm.y() / syy;
    kernel.gz[k] = kernel.w[k] * offset_z(k) * spacing_mm.z() / szz;
  }
  return kernel;
}

// The kernel for the last spacing seen by this thread (callers use one spacing for many voxels).
const RegressionKernel& kernel_for(const Eigen::Vector3d& spacing_mm) {
  thread_local Eigen::Vector3d cached_spacing = Eigen::Vector3d::Constant(-1);
  thread_local RegressionKernel cached;
  if (spacing_mm != cached_spacing) {
    cached = make_kernel(spacing_mm);
    cached_spacing = spacing_mm;
  }
  return cached;
}

std::int64_t clamp_index(std::int64_t i, std::int64_t n) { return std::clamp<std::int64_t>(i, 0, n - 1); }

// Regression at a voxel whose neighbourhood leaves the grid. The clamped neighbours repeat the border
// voxel, so they are used at the position they were really taken from (offset 0 along the clamped axis)
// with the weight of their nominal place, and the full 4 x 4 weighted normal equations are solved: the
// neighbourhood is no longer symmetric, and this keeps the estimate exact on a linear field. An axis with
// a single voxel has no extent to regress over; its component is 0.
Eigen::Vector3d regression_at_border(const Array3<float>& field, const Eigen::Vector3d& spacing_mm,
                                     const RegressionKernel& kernel, std::int64_t x, std::int64_t y, std::int64_t z) {
  const Size3& n = field.size();
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (int k = 0; k < 27; ++k) {
    const std::int64_t xi = clamp_index(x + offset_x(k), n.x), yi = clamp_index(y + offset_y(k), n.y),
                       zi = clamp_index(z + offset_z(k), n.z);
    const Eigen::Vector4d row(static_cast<double>(xi - x) * spacing_mm.x(), static_cast<double>(yi - y) * spacing_mm.y(),
                              static_cast<double>(zi - z) * spacing_mm.z(), 1.0);
    normal += kernel.w[k] * row * row.transpose();
    rhs += kernel.w[k] * static_cast<double>(field(xi, yi, zi)) * row;
  }
  const std::array<bool, 3> is_flat = {n.x == 1, n.y == 1, n.z == 1};
  for (int a = 0; a < 3; ++a) {
    if (!is_flat[a]) continue;
    normal.row(a).setZero();
    normal.col(a).setZero();
    normal(a, a) = 1;
    rhs(a) = 0;
  }
  const Eigen::Vector4d solution = normal.ldlt().solve(rhs);
  return solution.head<3>();
}

Eigen::Vector3d regression_gradient(const Array3<float>& field, const Eigen::Vector3d& spacing_mm,
                                    const RegressionKernel& kernel, std::int64_t x, std::int64_t y, std::int64_t z) {
  const Size3& n = field.size();
  if (x < 1 || y < 1 || z < 1 || x + 1 >= n.x || y + 1 >= n.y || z + 1 >= n.z)
    return regression_at_border(field, spacing_mm, kernel, x, y, z);
  // Interior: the decoupled sums, rows of three along x read straight from memory.
  double a = 0, b = 0, c = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      const float* row = &field(x - 1, y + dy, z + dz);
      const int k = 9 * (dz + 1) + 3 * (dy + 1);
      for (int dx = 0; dx < 3; ++dx) {
        const double f = row[dx];
        a += kernel.gx[k + dx] * f;
        b += kernel.gy[k + dx] * f;
        c += kernel.gz[k + dx] * f;
      }
    }
  }
  return {a, b, c};
}

// Central difference along one axis; at the border the clamped sample is the voxel itself, and the
// difference is divided by the distance actually spanned (a one-sided difference), 0 for a single voxel.
double central_difference(double spacing, std::int64_t i, std::int64_t n, const auto& sample) {
  const std::int64_t lo = clamp_index(i - 1, n), hi = clamp_index(i + 1, n);
  if (hi == lo) return 0;
  return (static_cast<double>(sample(hi)) - static_cast<double>(sample(lo))) /
         (static_cast<double>(hi - lo) * spacing);
}

Eigen::Vector3d central_gradient(const Array3<float>& f, const Eigen::Vector3d& s, std::int64_t x, std::int64_t y,
                                 std::int64_t z) {
  const Size3& n = f.size();
  return {central_difference(s.x(), x, n.x, [&](std::int64_t i) { return f(i, y, z); }),
          central_difference(s.y(), y, n.y, [&](std::int64_t j) { return f(x, j, z); }),
          central_difference(s.z(), z, n.z, [&](std::int64_t k) { return f(x, y, k); })};
}

void check_voxel(const Array3<float>& field, std::int64_t x, std::int64_t y, std::int64_t z) {
  if (!field.contains(x, y, z))
    throw Error("voxel_gradient: voxel (" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) +
                ") lies outside " + to_string(field.size()));
}

// The cell of continuous position p: the lower corner (clamped so that corner + 1 is still inside, or 0 on a
// one-voxel axis) and the fractions toward the upper corner, after clamping p to the grid.
struct Cell {
  std::array<std::int64_t, 3> lo{}, hi{};
  std::array<double, 3> t{};
};

Cell cell_of(const Size3& n, const Eigen::Vector3d& p) {
  Cell c;
  const std::array<std::int64_t, 3> size = {n.x, n.y, n.z};
  for (int a = 0; a < 3; ++a) {
    const double top = static_cast<double>(size[a] - 1);
    const double q = std::isnan(p[a]) ? 0.0 : std::clamp(p[a], 0.0, top);
    const auto lo = std::min(static_cast<std::int64_t>(std::floor(q)), std::max<std::int64_t>(size[a] - 2, 0));
    c.lo[a] = lo;
    c.hi[a] = std::min(lo + 1, size[a] - 1);
    c.t[a] = q - static_cast<double>(lo);
  }
  return c;
}

void check_field(const Array3<float>& field, const char* who) {
  if (field.empty()) throw Error(std::string(who) + ": the field is empty");
}

void check_spacing(const Eigen::Vector3d& spacing_mm, const char* who) {
  if (!(spacing_mm.array() > 0).all() || !spacing_mm.allFinite())
    throw Error(std::string(who) + ": spacing_mm must be finite and > 0 along every axis");
}

}  // namespace

Eigen::Vector3d voxel_gradient(const Array3<float>& field, const Eigen::Vector3d& spacing_mm, std::int64_t x,
                               std::int64_t y, std::int64_t z, GradientMethod method) {
  check_voxel(field, x, y, z);
  check_spacing(spacing_mm, "voxel_gradient");
  if (method == GradientMethod::CentralDifference) return central_gradient(field, spacing_mm, x, y, z);
  return regression_gradient(field, spacing_mm, kernel_for(spacing_mm), x, y, z);
}

Eigen::Vector3d gradient_at(const Array3<float>& field, const Eigen::Vector3d& spacing_mm, const Eigen::Vector3d& p_voxel,
                            GradientMethod method) {
  check_field(field, "gradient_at");
  check_spacing(spacing_mm, "gradient_at");
  const Cell c = cell_of(field.size(), p_voxel);
  const RegressionKernel* kernel = method == GradientMethod::Regression ? &kernel_for(spacing_mm) : nullptr;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int corner = 0; corner < 8; ++corner) {
    const bool ux = corner & 1, uy = corner & 2, uz = corner & 4;
    const double w = (ux ? c.t[0] : 1 - c.t[0]) * (uy ? c.t[1] : 1 - c.t[1]) * (uz ? c.t[2] : 1 - c.t[2]);
    if (w == 0) continue;
    const std::int64_t x = ux ? c.hi[0] : c.lo[0], y = uy ? c.hi[1] : c.lo[1], z = uz ? c.hi[2] : c.lo[2];
    sum += w * (kernel ? regression_gradient(field, spacing_mm, *kernel, x, y, z)
                       : central_gradient(field, spacing_mm, x, y, z));
  }
  return sum;
}

float trilinear(const Array3<float>& field, const Eigen::Vector3d& p_voxel) {
  check_field(field, "trilinear");
  const Cell c = cell_of(field.size(), p_voxel);
  double sum = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const bool ux = corner & 1, uy = corner & 2, uz = corner & 4;
    const double w = (ux ? c.t[0] : 1 - c.t[0]) * (uy ? c.t[1] : 1 - c.t[1]) * (uz ? c.t[2] : 1 - c.t[2]);
    if (w == 0) continue;
    sum += w * static_cast<double>(field(ux ? c.hi[0] : c.lo[0], uy ? c.hi[1] : c.lo[1], uz ? c.hi[2] : c.lo[2]));
  }
  return static_cast<float>(sum);
}

std::string_view gradient_method_name(GradientMethod m) {
  return m == GradientMethod::Regression ? "regression" : "central_difference";
}
std::optional<GradientMethod> gradient_method_from_name(std::string_view name) {
  if (name == "regression") return GradientMethod::Regression;
  if (name == "central_difference") return GradientMethod::CentralDifference;
  return std::nullopt;
}

}  // namespace siv
