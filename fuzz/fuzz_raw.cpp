// libFuzzer target for headerless raw volumes (src/io/raw): the RawParams come from the input's first bytes,
// the file from the rest, and anything but a volume of the asked size or a siv::Error is a finding. Read
// with the CLI's default 8 GiB limit: the sizes may ask for gigabytes, and tools/fuzz.sh runs this target
// under -malloc_limit_mb, so allocating them before counting the file's bytes is a finding too.
// Input (parameters first, the file is the rest):
//   byte 0      bits 0-2 type (ScalarType order), bit 3 big-endian, bits 4-5 how the sizes are chosen
//               (0: sizes that fit the file, 1: each 1..16, 2: each 1..2^20, 3: any 32-bit value),
//               bit 6 header bytes = -1 ("the last bytes"), bit 7 odd spacing and origin
//   bytes 1-12  x, y, z as 32-bit little-endian (ignored for "fit")
//   byte 13     header bytes (0..255) unless bit 6; with bit 7: bytes 14-15 pick spacing and origin
// Seeds: fuzz/corpus/raw (make_fuzz_seeds.cpp).
#include <limits>

#include "fuzz_input.h"
#include "io/raw.h"

namespace {

constexpr std::size_t kParamBytes = 16;

std::int64_t word(const std::uint8_t* p) {
  return static_cast<std::int64_t>(static_cast<std::int32_t>(p[0] | p[1] << 8 | p[2] << 16 | static_cast<std::uint32_t>(p[3]) << 24));
}

// Spacing and origin values worth trying: ordinary ones and the ones a reader must refuse.
double odd_value(std::uint8_t b) {
  constexpr double kValues[] = {1, 0.5, 0, -1, 1e-300, 1e300, std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::quiet_NaN()};
  return kValues[b % 8];
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < kParamBytes) return 0;
  static const auto path = siv::fuzz::scratch_folder() / "input.raw";
  const std::uint8_t flags = data[0];
  siv::RawParams p;
  p.type = siv::kAllScalarTypes[flags & 7];
  p.byte_order = (flags & 8) ? siv::ByteOrder::Big : siv::ByteOrder::Little;
  p.header_bytes = (flags & 64) ? -1 : data[13];
  const std::size_t file_bytes = size - kParamBytes;
  switch ((flags >> 4) & 3) {
    case 0: {
      const std::int64_t skip = p.header_bytes < 0 ? 0 : p.header_bytes;
      const std::int64_t n = (static_cast<std::int64_t>(file_bytes) - skip) / static_cast<std::int64_t>(siv::scalar_size(p.type));
      p.size = {n, 1, 1};
      break;
    }
    case 1: p.size = {1 + data[1] % 16, 1 + data[5] % 16, 1 + data[9] % 16}; break;
    case 2: p.size = {1 + (word(data + 1) & 0xfffff), 1 + (word(data + 5) & 0xfffff), 1 + (word(data + 9) & 0xfffff)}; break;
    default: p.size = {word(data + 1), word(data + 5), word(data + 9)}; break;
  }
  if (flags & 128) {
    p.spacing_mm = {odd_value(data[14]), odd_value(data[14] >> 3), odd_value(data[15])};
    p.origin_mm = {odd_value(data[15] >> 3), 0, odd_value(data[14] >> 6)};
  }
  if (!siv::fuzz::write_input(path, data + kParamBytes, file_bytes)) return 0;

  siv::Volume v;
  if (!siv::fuzz::returns_or_throws_error([&] { v = siv::read_raw(path, p, siv::fuzz::large_read_options()); })) return 0;
  if (!(v.size() == p.size) || v.type() != p.type) __builtin_trap();
  return 0;
}
