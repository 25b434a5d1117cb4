// Options every volume reader takes, and the guard that refuses absurd sizes before allocating.
#include "io/read_options.h"

#include <charconv>
#include <cstdlib>
#include <cstring>

#include "core/error.h"

namespace siv {

std::uint64_t default_max_volume_bytes() {
  constexpr std::uint64_t kDefault = std::uint64_t{8} << 30;
  const char* env = std::getenv("SIV_MAX_VOLUME_BYTES");
  if (!env || !*env) return kDefault;
  std::uint64_t v = 0;
  const char* end = env + std::strlen(env);
  const auto [p, ec] = std::from_chars(env, end, v);
  if (ec != std::errc() || p != end || v == 0)
    throw InputError("", "SIV_MAX_VOLUME_BYTES",
                     "the environment variable holds \"" + std::string(env) +
                         "\"; set it to a positive whole number of bytes (e.g. 17179869184 for 16 GiB) or unset it");
  return v;
}

std::uint64_t checked_voxel_bytes(Size3 size, ScalarType type, const ReadOptions& options,
                                  const std::filesystem::path& file, const std::string& field) {
  const std::int64_t ext[3] = {size.x, size.y, size.z};
  constexpr std::int64_t kMaxExtent = std::int64_t{1} << 31;
  for (int a = 0; a < 3; ++a) {
    if (ext[a] < 1)
      throw InputError(file, field, "size of axis " + std::to_string(a) + " is " + std::to_string(ext[a]) +
                                        "; every axis needs at least one sample");
    if (ext[a] >= kMaxExtent)
      throw InputError(file, field, "size of axis " + std::to_string(a) + " is " + std::to_string(ext[a]) +
                                        ", beyond the limit of 2^31 - 1");
  }
  std::uint64_t bytes = 0;
  const bool overflow =
      __builtin_mul_overflow(static_cast<std::uint64_t>(ext[0]) * static_cast<std::uint64_t>(ext[1]),
                             static_cast<std::uint64_t>(ext[2]), &bytes) ||
      __builtin_mul_overflow(bytes, static_cast<std::uint64_t>(scalar_size(type)), &bytes);
  if (overflow || bytes > options.max_volume_bytes)
    throw ResourceError(file, field,
                        to_string(size) + " voxels of " + std::string(long_name(type)) + " would need " +
                            (overflow ? std::string("more than 2^64") : std::to_string(bytes)) +
                            " bytes, more than the limit of " + std::to_string(options.max_volume_bytes) +
                            " (raise it with --max-memory or SIV_MAX_VOLUME_BYTES)");
  return bytes;
}

VoxelArray decode_voxels(std::span<const std::byte> bytes, ScalarType type, Size3 size, ByteOrder order,
                         const DataSource& source) {
  const std::uint64_t expected = static_cast<std::uint64_t>(size.count()) * scalar_size(type);
  if (bytes.size() != expected)
    throw InputError(source.file, source.field,
                     "data hold " + std::to_string(bytes.size()) + " bytes, the header declares " +
                         std::to_string(expected) + " (" + to_string(size) + " x " + std::string(long_name(type)) + ")");
  VoxelArray out = make_voxel_array(type, size);
  std::visit(
      [&](auto& a) {
        auto dst = std::as_writable_bytes(a.data());
        if (!bytes.empty()) std::memcpy(dst.data(), bytes.data(), bytes.size());
        if (order != kHostByteOrder) swap_bytes_inplace(dst, scalar_size(type));
      },
      out);
  return out;
}

}  // namespace siv
