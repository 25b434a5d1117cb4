// zlib/gzip and bzip2 streams for the volume readers and writers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace siv {

// Where a decoder's errors point: the file and the header field that chose the encoding.
struct DataSource {
  std::filesystem::path file;
  std::string field;  // e.g. "encoding" or "ElementDataFile"
};

enum class Compression { Zlib, Bzip2 };  // Zlib: gzip or zlib streams, told apart by their header

// Decompresses `compressed`, drops its first `skip` bytes and fills `out` exactly. Throws InputError
// naming `source` if the data are corrupt, end early, or hold more than skip + out.size() bytes.
void decompress_into(std::span<const std::byte> compressed, Compression compression, std::uint64_t skip,
                     std::span<std::byte> out, const DataSource& source);

// Inflates a gzip or zlib stream (detected from its header; concatenated gzip members are joined).
// Produces exactly `expected_size` bytes: throws InputError naming `source` if the stream is corrupt,
// ends early, or holds more data than expected.
std::vector<std::byte> inflate_exact(std::span<const std::byte> compressed, std::uint64_t expected_size,
                                     const DataSource& source);

// Inflates a whole gzip/zlib stream of unknown size, refusing to grow past `max_size` bytes.
std::vector<std::byte> inflate_all(std::span<const std::byte> compressed, std::uint64_t max_size,
                                   const DataSource& source);

// Decompresses a bzip2 stream to exactly `expected_size` bytes (errors as for inflate_exact).
std::vector<std::byte> bunzip2_exact(std::span<const std::byte> compressed, std::uint64_t expected_size,
                                     const DataSource& source);

enum class DeflateFormat { Gzip, Zlib };

// Deflates `raw` (level 1 = fast .. 9 = small). The gzip header carries no name and no time stamp, so the
// same input gives the same bytes.
std::vector<std::byte> deflate_bytes(std::span<const std::byte> raw, DeflateFormat format, int level = 6);

// bzip2-compresses `raw` (used by tests and `siv convert --encoding bzip2`).
std::vector<std::byte> bzip2_bytes(std::span<const std::byte> raw);

}  // namespace siv
