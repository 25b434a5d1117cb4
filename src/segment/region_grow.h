// Seeded region growing with a threshold (thesis 4.2.1 and 5.3.1): a 3D flood from one seed voxel over the
// voxels whose value lies within a tolerance of the seed's (or in an absolute range), optionally cut by a
// clipping plane. A scanline flood: whole runs of voxels along x join at once, found 64 at a time in bit
// rows (see region_grow.cpp); no per-voxel queue and, with a reused workspace, no allocation.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "segment/region.h"
#include "volume/volume.h"

namespace siv {

// Which neighbours conduct growth: the 6 that share a face, or all 26 that share a face, edge or corner.
enum class Connectivity { Face6, Full26 };
std::string to_string(Connectivity c);  // "6-connected" / "26-connected"

// A half space in voxel index coordinates: only voxels with normal · (x, y, z) <= d may join the region or
// conduct growth (the thesis's cutaway views). The dot product is evaluated in double, left to right:
// (normal.x * x + normal.y * y) + normal.z * z <= d. The normal need not be unit length but must be finite
// and non-zero; d must be finite.
struct ClipPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // voxel index space
  double d = 0;                                       // voxel index units times |normal|
};

struct GrowParams {
  Index3 seed;           // voxel indices (0-based, x fastest); must lie in the volume
  double tolerance = 0;  // volume units (HU on CT); a voxel joins when
                         // v(seed) - tolerance <= v <= v(seed) + tolerance; >= 0
  std::optional<std::pair<double, double>> range;  // volume units; if set, a voxel joins when
                                                   // first <= v <= second instead (tolerance unused, but
                                                   // still validated); first <= second, neither NaN
  Connectivity connectivity = Connectivity::Face6;
  std::optional<ClipPlane> clip;  // unset = no clipping
};
// "seed (1, 2, 3), tolerance 200, 6-connected" / "seed (...), range [300, 3000], 26-connected, clip ...".
std::string to_string(const GrowParams& p);

// Buffers kept between grows so that repeated grows neither allocate nor fault in fresh pages. Sized for the
// largest grid seen; between grows every row is back to "untouched", so a grow costs in proportion to the
// rows it reaches, not to the volume. One workspace serves any volume, but one grow at a time. Its content is
// of no meaning to the caller.
struct GrowWorkspace {
  struct Row {
    std::int32_t y, z;  // voxel row (y, z) of the grid
  };
  std::vector<std::uint64_t> row_bits;  // per row r = y + ny * z, 2 * ceil(nx / 64) words from a 64-byte
                                        // boundary: first bit x = voxel x passes the value test and the clip
                                        // plane (valid once the row is touched), then bit x = voxel x joined
  std::vector<std::uint8_t> row_state;  // per row: kTouched (passes computed) | kQueued (on `queue`)
  std::vector<std::int32_t> touched_rows;  // the rows with kTouched, to reset them afterwards
  std::vector<Row> queue;                  // rows to look at again (a neighbour row gained members), a stack
  std::vector<std::uint64_t> gained;  // ceil(nx / 64) words: what the row being looked at has just gained
  bool is_clean = true;               // false while a grow runs (a throw mid-grow forces a full reset)
  static constexpr std::uint8_t kTouched = 1, kQueued = 2;
};

// Grows the region of `params.seed` in `volume` into `out`:
//   out.mask        1 for every member voxel, 0 elsewhere, on the volume's grid. If out.mask already has the
//                   volume's size it is reused and cleared only inside the previous out.bounds (so the cost
//                   is proportional to the old and new regions, not the volume; the caller must keep the
//                   Region invariant that every 1 lies inside bounds); otherwise it is reallocated.
//   out.bounds      the smallest box holding every member voxel (never empty: the seed is a member);
//   out.voxel_count the number of members;  out.seed_value  v(seed) in the volume's units.
// A voxel N joins when it passes the value test (above; a NaN never passes), lies on the allowed side of the
// clip plane, and is a neighbour (per `connectivity`) of a member. For integer voxel types the interval is
// rounded inwards to [ceil(lo), floor(hi)] and clamped to the type's range before comparing.
// Throws InputError (no file) naming the field: "tolerance" (NaN or negative), "range" (a NaN end, first >
// second, or the seed's value outside the range), "clip" (zero or non-finite normal, non-finite d, or the
// seed on the clipped side), "seed" (outside the volume, with the volume's size; or the seed's value is NaN),
// "volume" (more than 2^31 - 1 rows); `out` is then left as it was.
void grow_region(const Volume& volume, const GrowParams& params, Region& out, GrowWorkspace& workspace);

// The same with fresh buffers.
Region grow_region(const Volume& volume, const GrowParams& params);

// What the thesis prints after each grow (5.3.1): "seed value 3 HU, 123456 voxels" (unit left out if empty).
std::string grow_summary(const Region& region, const std::string& unit);

}  // namespace siv
