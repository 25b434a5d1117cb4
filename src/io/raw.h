// Headerless raw volumes: the size, type, byte order and spacing come from the caller (the command line).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>

#include "core/byte_order.h"
#include "io/read_options.h"
#include "volume/volume.h"

namespace siv {

struct RawParams {
  Size3 size;                                             // voxels along x, y, z (x fastest in the file)
  ScalarType type = ScalarType::U8;
  ByteOrder byte_order = ByteOrder::Little;
  Eigen::Vector3d spacing_mm = Eigen::Vector3d::Ones();
  Eigen::Vector3d origin_mm = Eigen::Vector3d::Zero();   // world (LPS) position of voxel (0,0,0)
  std::int64_t header_bytes = 0;                          // bytes to skip first; -1 = the data are the file's last bytes
  std::string unit;
};

// Reads `path` as raw samples. The file must hold exactly header_bytes + the voxel bytes (or at least the
// voxel bytes when header_bytes = -1). Throws InputError naming the file and the parameter
// ("size", "spacing", "header bytes"), ResourceError over the limit, IoError when it cannot be read.
Volume read_raw(const std::filesystem::path& path, const RawParams& params, const ReadOptions& options = {});

}  // namespace siv
