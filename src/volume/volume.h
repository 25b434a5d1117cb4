// The scanned volume: voxels of one scalar type, x fastest, with their place in world space.
// World space is patient LPS in mm (x to the patient's left, y posterior, z superior), as in DICOM, ITK
// and 3D Slicer; readers of RAS formats (NIfTI) convert.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>

#include "core/array3.h"
#include "core/scalar_type.h"

namespace siv {

using VoxelArray = std::variant<Array3<std::uint8_t>, Array3<std::int8_t>, Array3<std::uint16_t>,
                                Array3<std::int16_t>, Array3<std::uint32_t>, Array3<std::int32_t>,
                                Array3<float>, Array3<double>>;

struct Volume {
  VoxelArray voxels;                                         // samples, x fastest, in the file's own units
  Eigen::Vector3d spacing_mm = Eigen::Vector3d::Ones();      // distance between voxel centres along i, j, k
  Eigen::Vector3d origin_mm = Eigen::Vector3d::Zero();       // world position of the centre of voxel (0,0,0)
  Eigen::Matrix3d direction = Eigen::Matrix3d::Identity();   // columns: unit world directions of axes i, j, k
  std::string unit;                                          // sample unit, "HU" for CT; empty = unknown
  std::filesystem::path source_path;                         // where it was read from; empty if made in code

  Size3 size() const;
  ScalarType type() const;
  std::int64_t voxel_count() const { return size().count(); }
  // world_mm = world_from_voxel * (i, j, k): direction * diag(spacing) then origin.
  Eigen::Affine3d world_from_voxel() const;
  // Sample at (x, y, z) converted to double. Bounds are the caller's business.
  double value(std::int64_t x, std::int64_t y, std::int64_t z) const;
};

// Builds world_from_voxel from the three axis vectors (columns, mm per voxel step) and the origin, and the
// reverse: splits an affine into spacing (column lengths), unit directions and origin. Throws InputError
// naming `file`/`field` if an axis vector is zero or not finite.
Eigen::Affine3d affine_from_geometry(const Eigen::Vector3d& spacing_mm, const Eigen::Matrix3d& direction,
                                     const Eigen::Vector3d& origin_mm);
void set_geometry_from_axes(Volume& volume, const Eigen::Matrix3d& axes_mm, const Eigen::Vector3d& origin_mm,
                            const std::filesystem::path& file, const std::string& field);

// Makes a zero-filled voxel array of the given type and size.
VoxelArray make_voxel_array(ScalarType type, Size3 size);

// Calls f(Array3<T>&) with the concrete array.
template <class F>
decltype(auto) visit_voxels(Volume& v, F&& f) {
  return std::visit(std::forward<F>(f), v.voxels);
}
template <class F>
decltype(auto) visit_voxels(const Volume& v, F&& f) {
  return std::visit(std::forward<F>(f), v.voxels);
}

// Raw bytes of the voxel array (host byte order).
std::span<const std::byte> voxel_bytes(const Volume& v);
std::span<std::byte> voxel_bytes(Volume& v);

// Smallest and largest sample; NaNs are skipped (and counted).
// The range of the finite samples; NaN and infinite samples are counted apart.
struct ValueRange {
  double min = 0, max = 0;
  std::int64_t nan_count = 0;
  std::int64_t infinite_count = 0;
};
ValueRange value_range(const Volume& v);

// Samples counted in `bins` equal bins over [range.min, range.max] (NaN and infinite samples not counted).
std::vector<std::int64_t> histogram(const Volume& v, const ValueRange& range, int bins);

// Whether two volumes hold the same voxels (type, size and every sample bit for bit; NaN equals NaN).
bool same_voxels(const Volume& a, const Volume& b);

// Multi-line human summary: size, type, spacing, origin, direction, unit (no statistics: see value_range).
std::string describe(const Volume& v);

}  // namespace siv
