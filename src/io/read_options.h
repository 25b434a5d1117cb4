// Options every volume reader takes, and the guard that refuses absurd sizes before allocating.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "core/array3.h"
#include "core/byte_order.h"
#include "core/scalar_type.h"
#include "io/compression.h"
#include "volume/volume.h"

namespace siv {

// The memory a reader may allocate for voxels unless told otherwise: 8 GiB, or the value of the
// environment variable SIV_MAX_VOLUME_BYTES (a byte count) when set. Throws InputError naming the variable
// if it is set to anything but a positive whole number.
std::uint64_t default_max_volume_bytes();

struct ReadOptions {
  std::uint64_t max_volume_bytes = default_max_volume_bytes();  // refuse larger volumes before allocating
};

// Checks that every extent is at least 1 and below 2^31 and that the voxels fit in the limit.
// Returns the byte count. Throws InputError (bad sizes) or ResourceError (over the limit) naming file/field.
std::uint64_t checked_voxel_bytes(Size3 size, ScalarType type, const ReadOptions& options,
                                  const std::filesystem::path& file, const std::string& field);

// Copies exactly size.count() samples of `type` stored in `order` from `bytes` into a new voxel array.
// Throws InputError naming `source` when bytes.size() is not exactly the expected count.
VoxelArray decode_voxels(std::span<const std::byte> bytes, ScalarType type, Size3 size, ByteOrder order,
                         const DataSource& source);

}  // namespace siv
