// The result of growing one region: which voxels it holds, as a byte mask over the volume's grid, with the
// box that bounds them (so later passes touch only that box) and the figures the thesis prints (5.3.1).
#pragma once

#include <cstdint>
#include <string>

#include "core/array3.h"

namespace siv {

// A voxel index triple (x fastest in memory).
struct Index3 {
  std::int64_t x = 0, y = 0, z = 0;
  friend bool operator==(const Index3&, const Index3&) = default;
};
std::string to_string(const Index3& i);  // "(x, y, z)"

// A half-open box of voxels [lo, hi) per axis; empty when any hi <= lo.
struct Box3 {
  Index3 lo, hi;
  bool empty() const { return hi.x <= lo.x || hi.y <= lo.y || hi.z <= lo.z; }
  friend bool operator==(const Box3&, const Box3&) = default;
};

struct Region {
  Array3<std::uint8_t> mask;     // the volume's grid; 1 = in the region, 0 = not
  Box3 bounds;                   // holds every member voxel (empty if none)
  std::int64_t voxel_count = 0;  // number of 1s in mask
  double seed_value = 0;         // v(S), in the volume's units
};

}  // namespace siv
