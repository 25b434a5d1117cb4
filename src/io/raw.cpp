// Headerless raw volumes, described by the caller.
#include "io/raw.h"

#include <cmath>

#include "core/error.h"
#include "io/file_io.h"

namespace siv {

Volume read_raw(const std::filesystem::path& path, const RawParams& params, const ReadOptions& options) {
  const std::uint64_t bytes = checked_voxel_bytes(params.size, params.type, options, path, "size");
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(params.spacing_mm[a]) && params.spacing_mm[a] > 0))
      throw InputError(path, "spacing", "every spacing must be a positive number of mm");
  if (!params.origin_mm.allFinite()) throw InputError(path, "origin", "must be finite numbers");
  if (params.header_bytes < -1) throw InputError(path, "header bytes", "must be >= 0, or -1 for \"the last bytes\"");

  const std::vector<std::byte> file = read_file(path);
  std::span<const std::byte> data = file;
  if (params.header_bytes == -1) {
    if (data.size() < bytes)
      throw InputError(path, "size", "the file holds " + std::to_string(data.size()) + " bytes, " + to_string(params.size) +
                                         " voxels of " + std::string(long_name(params.type)) + " need " + std::to_string(bytes));
    data = data.subspan(data.size() - bytes);
  } else {
    if (data.size() < static_cast<std::uint64_t>(params.header_bytes))
      throw InputError(path, "header bytes", "the file is shorter than the header to skip");
    data = data.subspan(static_cast<std::size_t>(params.header_bytes));
  }
  Volume v;
  v.voxels = decode_voxels(data, params.type, params.size, params.byte_order, {path, "size"});
  v.spacing_mm = params.spacing_mm;
  v.origin_mm = params.origin_mm;
  v.unit = params.unit;
  v.source_path = path;
  return v;
}

}  // namespace siv
