// Brick ranges and the visible box.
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

VoxelBox visible_box(const BrickRanges& ranges, const Size3& size, const std::vector<float>& alpha_table, double table_lo,
                     double table_hi) {
  // next_visible[i]: the first table entry at or after i with opacity > 0 (size() if none).
  const std::size_t m = alpha_table.size();
  std::vector<std::size_t> next_visible(m + 1, m);
  for (std::size_t i = m; i-- > 0;) next_visible[i] = alpha_table[i] > 0 ? i : next_visible[i + 1];
  const auto index = [&](double v) {
    const double t = (v - table_lo) / (table_hi - table_lo) * static_cast<double>(m - 1);
    return static_cast<std::size_t>(std::clamp(t, 0.0, static_cast<double>(m - 1)));
  };
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = Eigen::Vector3d::Constant(-1e30);
  for (long bz = 0; bz < ranges.bricks[2]; ++bz)
    for (long by = 0; by < ranges.bricks[1]; ++by)
      for (long bx = 0; bx < ranges.bricks[0]; ++bx) {
        const auto i = static_cast<std::size_t>(bx + ranges.bricks[0] * (by + ranges.bricks[1] * bz));
        if (ranges.lo[i] > ranges.hi[i]) continue;
        const std::size_t a = index(ranges.lo[i]), b = std::min(m - 1, index(ranges.hi[i]) + 1);
        if (next_visible[a] > b) continue;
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
