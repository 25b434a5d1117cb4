// MetaImage volumes (ITK's .mha with the data inside, .mhd with the data in a separate file or list of
// files), raw or zlib-compressed, either byte order.
#pragma once

#include <filesystem>

#include "io/read_options.h"
#include "volume/volume.h"

namespace siv {

// Reads a MetaImage header and its data. Throws InputError naming the file and the header key for
// anything malformed or unsupported, ResourceError over options.max_volume_bytes, IoError on I/O failure.
Volume read_metaimage(const std::filesystem::path& path, const ReadOptions& options = {});

// Writes `volume` as MetaImage: ".mha" (data inside) or ".mhd" (+ ".raw" or ".zraw" beside it),
// zlib-compressed when `compress`. Atomic: all or nothing.
void write_metaimage(const Volume& volume, const std::filesystem::path& path, bool compress = true);

}  // namespace siv
