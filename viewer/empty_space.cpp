// Brick ranges, the visible box and cells, and the shading texels.
#include "empty_space.h"

#include <algorithm>
#include <cmath>

namespace siv::viewer {

BrickRanges brick_ranges(const Volume& volume) {
  BrickRanges r;
  const Size3 n = volume.size();
  r.bricks = {(n.x + kBrick - 1) / kBrick, (n.y + kBrick - 1) / kBrick, (n.z + kBrick - 1) / kBrick};
  const auto count = static_cast<std::size_t>(r.bricks[0] * r.bricks[1] * r.bricks[2]);
  r.lo.assign(count, 1e30f);
  r.hi.assign(count, -1e30f);
  visit_voxels(volume, [&](const auto& a) {
    for (long z = 0; z < n.z; ++z)
      for (long y = 0; y < n.y; ++y)
        for (long x = 0; x < n.x; ++x) {
          const auto v = static_cast<float>(a(x, y, z));
          if (std::isnan(v)) continue;
          // A voxel belongs to its brick and, as a rim, to the neighbouring bricks it touches.
          const long bx0 = std::max(0L, (x - 1) / kBrick), bx1 = std::min(r.bricks[0] - 1, (x + 1) / kBrick);
          const long by0 = std::max(0L, (y - 1) / kBrick), by1 = std::min(r.bricks[1] - 1, (y + 1) / kBrick);
          const long bz0 = std::max(0L, (z - 1) / kBrick), bz1 = std::min(r.bricks[2] - 1, (z + 1) / kBrick);
          for (long bz = bz0; bz <= bz1; ++bz)
            for (long by = by0; by <= by1; ++by)
              for (long bx = bx0; bx <= bx1; ++bx) {
                const auto i = static_cast<std::size_t>(bx + r.bricks[0] * (by + r.bricks[1] * bz));
                r.lo[i] = std::min(r.lo[i], v);
                r.hi[i] = std::max(r.hi[i], v);
              }
        }
  });
  return r;
}

namespace {

// Whether some value of brick i has opacity > 0 (the test of visible_box).
struct BrickVisibility {
  std::vector<std::size_t> next_visible;  // the first table entry at or after i with opacity > 0 (size() if none)
  double table_lo, table_hi;
  BrickVisibility(const std::vector<float>& alpha_table, double lo, double hi)
      : next_visible(alpha_table.size() + 1, alpha_table.size()), table_lo(lo), table_hi(hi) {
    for (std::size_t i = alpha_table.size(); i-- > 0;) next_visible[i] = alpha_table[i] > 0 ? i : next_visible[i + 1];
  }
  std::size_t index(double v) const {
    const std::size_t m = next_visible.size() - 1;
    const double t = (v - table_lo) / (table_hi - table_lo) * static_cast<double>(m - 1);
    return static_cast<std::size_t>(std::clamp(t, 0.0, static_cast<double>(m - 1)));
  }
  bool visible(const BrickRanges& r, std::size_t i, double margin = 0) const {
    if (r.lo[i] > r.hi[i] || next_visible.size() < 2) return false;
    const std::size_t a = index(r.lo[i] - margin), b = std::min(next_visible.size() - 2, index(r.hi[i] + margin) + 1);
    return next_visible[a] <= b;
  }
};

}  // namespace

std::vector<VoxelBox> visible_cells(const BrickRanges& ranges, const Size3& size, const std::vector<float>& alpha_table,
                                    double table_lo, double table_hi, int cell_bricks, const VoxelBox& also_keep,
                                    double value_margin) {
  const BrickVisibility vis(alpha_table, table_lo, table_hi);
  const long cb = std::max(1, cell_bricks);
  const std::array<long, 3> cells{(ranges.bricks[0] + cb - 1) / cb, (ranges.bricks[1] + cb - 1) / cb, (ranges.bricks[2] + cb - 1) / cb};
  std::vector<char> keep(static_cast<std::size_t>(cells[0] * cells[1] * cells[2]), 0);
  for (long bz = 0; bz < ranges.bricks[2]; ++bz)
    for (long by = 0; by < ranges.bricks[1]; ++by)
      for (long bx = 0; bx < ranges.bricks[0]; ++bx)
        if (vis.visible(ranges, static_cast<std::size_t>(bx + ranges.bricks[0] * (by + ranges.bricks[1] * bz)), value_margin))
          keep[static_cast<std::size_t>(bx / cb + cells[0] * (by / cb + cells[1] * (bz / cb)))] = 1;
  std::vector<VoxelBox> out;
  const long side = cb * kBrick;
  for (long cz = 0; cz < cells[2]; ++cz)
    for (long cy = 0; cy < cells[1]; ++cy)
      for (long cx = 0; cx < cells[0]; ++cx) {
        const VoxelBox box{Eigen::Vector3d(cx * side - 0.5, cy * side - 0.5, cz * side - 0.5),
                           Eigen::Vector3d(std::min((cx + 1) * side, size.x) - 0.5, std::min((cy + 1) * side, size.y) - 0.5,
                                           std::min((cz + 1) * side, size.z) - 0.5)};
        const bool overlaps = !also_keep.empty() && (box.lo.array() < also_keep.hi.array()).all() &&
                              (also_keep.lo.array() < box.hi.array()).all();
        if (keep[static_cast<std::size_t>(cx + cells[0] * (cy + cells[1] * cz))] || overlaps) out.push_back(box);
      }
  return out;
}

std::vector<std::uint8_t> shading_texels(const Volume& volume, const ValueRange& range) {
  const Size3 n = volume.size();
  std::vector<std::uint8_t> out(4 * static_cast<std::size_t>(n.count()));
  if (n.count() == 0) return out;
  const double scale = range.max > range.min ? 255.0 / (range.max - range.min) : 0;
  const Eigen::Matrix3d normal_from_voxel = volume.world_from_voxel().linear().inverse().transpose();
  const double reference = range.max > range.min ? (range.max - range.min) / (16 * volume.spacing_mm.minCoeff()) : 1;
  visit_voxels(volume, [&](const auto& a) {
    const auto value = [&](long x, long y, long z) {
      const double v = static_cast<double>(a(x, y, z));
      return std::isnan(v) ? 0.0 : v;
    };
    // Central differences, one-sided at the faces: (v(i+1) - v(i-1)) / (distance in voxels).
    const auto diff = [&](long i, long count, auto&& at) {
      const long lo = std::max(0L, i - 1), hi = std::min(count - 1, i + 1);
      return hi > lo ? (at(hi) - at(lo)) / static_cast<double>(hi - lo) : 0.0;
    };
    std::size_t k = 0;
    for (long z = 0; z < n.z; ++z)
      for (long y = 0; y < n.y; ++y)
        for (long x = 0; x < n.x; ++x, k += 4) {
          const Eigen::Vector3d g_voxel(diff(x, n.x, [&](long i) { return value(i, y, z); }),
                                        diff(y, n.y, [&](long i) { return value(x, i, z); }),
                                        diff(z, n.z, [&](long i) { return value(x, y, i); }));
          const Eigen::Vector3d g = normal_from_voxel * g_voxel;
          const double length = g.norm();
          const Eigen::Vector3d stored = length > 0 ? Eigen::Vector3d(g * (std::min(1.0, length / reference) / length)) : Eigen::Vector3d::Zero();
          for (int c = 0; c < 3; ++c) out[k + static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::lround(std::clamp(127.5 * (1 + stored[c]), 0.0, 255.0)));
          const double v = static_cast<double>(a(x, y, z));
          out[k + 3] = std::isnan(v) ? 0 : static_cast<std::uint8_t>(std::clamp((v - range.min) * scale + 0.5, 0.0, 255.0));
        }
  });
  return out;
}

VoxelBox visible_box(const BrickRanges& ranges, const Size3& size, const std::vector<float>& alpha_table, double table_lo,
                     double table_hi) {
  const BrickVisibility vis(alpha_table, table_lo, table_hi);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = Eigen::Vector3d::Constant(-1e30);
  for (long bz = 0; bz < ranges.bricks[2]; ++bz)
    for (long by = 0; by < ranges.bricks[1]; ++by)
      for (long bx = 0; bx < ranges.bricks[0]; ++bx) {
        const auto i = static_cast<std::size_t>(bx + ranges.bricks[0] * (by + ranges.bricks[1] * bz));
        if (!vis.visible(ranges, i)) continue;
        const Eigen::Vector3d blo(bx * kBrick - 0.5, by * kBrick - 0.5, bz * kBrick - 0.5);
        const Eigen::Vector3d bhi(std::min((bx + 1) * kBrick, size.x) - 0.5, std::min((by + 1) * kBrick, size.y) - 0.5,
                                  std::min((bz + 1) * kBrick, size.z) - 0.5);
        lo = lo.cwiseMin(blo);
        hi = hi.cwiseMax(bhi);
      }
  VoxelBox box;
  if (lo.x() <= hi.x()) box = {lo, hi};
  return box;
}

}  // namespace siv::viewer
