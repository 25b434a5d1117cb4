// The scanned volume: voxels, geometry and summary statistics.
#include "volume/volume.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace siv {

Size3 Volume::size() const {
  return visit_voxels(*this, [](const auto& a) { return a.size(); });
}

ScalarType Volume::type() const {
  return visit_voxels(*this, [](const auto& a) {
    using T = typename std::decay_t<decltype(a.data())>::value_type;
    return scalar_type_of<std::remove_const_t<T>>();
  });
}

Eigen::Affine3d Volume::world_from_voxel() const { return affine_from_geometry(spacing_mm, direction, origin_mm); }

double Volume::value(std::int64_t x, std::int64_t y, std::int64_t z) const {
  return visit_voxels(*this, [&](const auto& a) { return static_cast<double>(a(x, y, z)); });
}

Eigen::Affine3d affine_from_geometry(const Eigen::Vector3d& spacing_mm, const Eigen::Matrix3d& direction,
                                     const Eigen::Vector3d& origin_mm) {
  Eigen::Affine3d m = Eigen::Affine3d::Identity();
  m.linear() = direction * spacing_mm.asDiagonal();
  m.translation() = origin_mm;
  return m;
}

void set_geometry_from_axes(Volume& volume, const Eigen::Matrix3d& axes_mm, const Eigen::Vector3d& origin_mm,
                            const std::filesystem::path& file, const std::string& field) {
  if (!axes_mm.allFinite()) throw InputError(file, field, "axis vectors must be finite numbers");
  if (!origin_mm.allFinite()) throw InputError(file, field, "origin must be finite numbers");
  Eigen::Vector3d spacing;
  Eigen::Matrix3d direction;
  // Voxels from a nanometre to a kilometre, and an origin within a million kilometres: anything beyond is
  // a broken header, and would only reach the camera as an unexplained failure or a blank picture.
  constexpr double kMinSpacing = 1e-6, kMaxSpacing = 1e6, kMaxOrigin = 1e12;
  if (origin_mm.cwiseAbs().maxCoeff() > kMaxOrigin)
    throw InputError(file, field,
                     "the origin (" + std::to_string(origin_mm.x()) + ", " + std::to_string(origin_mm.y()) + ", " +
                         std::to_string(origin_mm.z()) + ") mm lies more than 1e12 mm from zero");
  for (int c = 0; c < 3; ++c) {
    const double len = axes_mm.col(c).norm();
    if (!(len > 0)) throw InputError(file, field, "axis " + std::to_string(c) + " has zero length");
    if (len < kMinSpacing || len > kMaxSpacing) {
      char text[64];
      std::snprintf(text, sizeof text, "%g", len);
      throw InputError(file, field,
                       "the voxel spacing along axis " + std::to_string(c) + " is " + text +
                           " mm; SIV reads spacings of 1e-6 to 1e6 mm");
    }
    spacing[c] = len;
    direction.col(c) = axes_mm.col(c) / len;
  }
  if (std::abs(direction.determinant()) < 1e-6)
    throw InputError(file, field, "the three axis vectors are linearly dependent");
  volume.spacing_mm = spacing;
  volume.direction = direction;
  volume.origin_mm = origin_mm;
}

VoxelArray make_voxel_array(ScalarType type, Size3 size) {
  switch (type) {
    case ScalarType::U8: return Array3<std::uint8_t>(size);
    case ScalarType::I8: return Array3<std::int8_t>(size);
    case ScalarType::U16: return Array3<std::uint16_t>(size);
    case ScalarType::I16: return Array3<std::int16_t>(size);
    case ScalarType::U32: return Array3<std::uint32_t>(size);
    case ScalarType::I32: return Array3<std::int32_t>(size);
    case ScalarType::F32: return Array3<float>(size);
    case ScalarType::F64: return Array3<double>(size);
  }
  throw Error("make_voxel_array: bad scalar type");
}

std::span<const std::byte> voxel_bytes(const Volume& v) {
  return visit_voxels(v, [](const auto& a) { return std::as_bytes(a.data()); });
}

std::span<std::byte> voxel_bytes(Volume& v) {
  return visit_voxels(v, [](auto& a) { return std::as_writable_bytes(a.data()); });
}

ValueRange value_range(const Volume& v) {
  return visit_voxels(v, [](const auto& a) {
    ValueRange r;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto s : a.data()) {
      const double d = static_cast<double>(s);
      if (!std::isfinite(d)) {
        ++(std::isnan(d) ? r.nan_count : r.infinite_count);
        continue;
      }
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    if (lo <= hi) {
      r.min = lo;
      r.max = hi;
    }
    return r;
  });
}

std::vector<std::int64_t> histogram(const Volume& v, const ValueRange& range, int bins) {
  std::vector<std::int64_t> counts(static_cast<std::size_t>(std::max(bins, 1)), 0);
  const double width = range.max - range.min;
  visit_voxels(v, [&](const auto& a) {
    for (const auto s : a.data()) {
      const double d = static_cast<double>(s);
      if (!(d >= range.min && d <= range.max)) continue;  // NaN and the infinities too (the range is finite)
      // The bin as a double first, clamped before the cast. Halves where max - min overflows (doubles
      // spanning more than the double range).
      const double n = static_cast<double>(counts.size());
      const double f = !(width > 0)          ? 0.0
                       : std::isfinite(width) ? (d - range.min) / width * n
                                              : (d / 2 - range.min / 2) / (range.max / 2 - range.min / 2) * n;
      const double clamped = std::clamp(f, 0.0, static_cast<double>(counts.size() - 1));
      ++counts[static_cast<std::size_t>(clamped)];
    }
  });
  return counts;
}

bool same_voxels(const Volume& a, const Volume& b) {
  if (a.type() != b.type() || !(a.size() == b.size())) return false;
  const auto x = voxel_bytes(a), y = voxel_bytes(b);
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size()) == 0;
}

std::string describe(const Volume& v) {
  std::ostringstream os;
  os.precision(6);
  const Size3 s = v.size();
  os << "size:      " << to_string(s) << " voxels (" << s.count() << ")\n";
  os << "type:      " << long_name(v.type()) << "\n";
  os << "spacing:   " << v.spacing_mm.x() << " " << v.spacing_mm.y() << " " << v.spacing_mm.z() << " mm\n";
  os << "origin:    " << v.origin_mm.x() << " " << v.origin_mm.y() << " " << v.origin_mm.z() << " mm (LPS)\n";
  os << "direction:";
  for (int c = 0; c < 3; ++c)
    os << " (" << v.direction(0, c) << ", " << v.direction(1, c) << ", " << v.direction(2, c) << ")";
  os << "\n";
  os << "unit:      " << (v.unit.empty() ? "(unknown)" : v.unit) << "\n";
  return os.str();
}

}  // namespace siv
