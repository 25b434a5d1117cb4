// libFuzzer target for the slice-sequence reader (src/io/slice_sequence): the input becomes the one slice
// of a folder, decoded as PNG or TIFF, and anything but a typed siv::Error is a finding.
// Input: byte 0 picks the decoder (odd: s_000.tif, even: s_000.png), the rest is the file. A selector byte
// rather than the file's own first byte, because PNG (0x89) and TIFF ("II", "MM") signatures all start odd.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "io/slice_sequence.h"

namespace {

const std::filesystem::path& fuzz_folder() {
  static const std::filesystem::path folder = [] {
    std::filesystem::path p = "/tmp/fuzz_slices_" + std::to_string(::getpid());
    std::filesystem::create_directories(p);
    return p;
  }();
  return folder;
}

bool write_all(const std::filesystem::path& file, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(file.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::filesystem::path& folder = fuzz_folder();
  const std::filesystem::path png = folder / "s_000.png", tif = folder / "s_000.tif";
  std::error_code ec;
  std::filesystem::remove(png, ec);
  std::filesystem::remove(tif, ec);
  if (!write_all((data[0] & 1) ? tif : png, data + 1, size - 1)) return 0;

  siv::ReadOptions options;
  options.max_volume_bytes = std::uint64_t{64} << 20;
  try {
    const siv::Volume volume = siv::read_slice_sequence(folder, {}, options);
    if (volume.voxel_count() < 1) __builtin_trap();
  } catch (const siv::Error&) {
    // A refused input: what the reader is meant to do.
  }
  return 0;
}
