// What every fuzz target shares: the input becomes a real file (the readers take paths), one per process
// so parallel fuzzing jobs do not share it, and only siv::Error may escape a reader.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "io/read_options.h"

namespace siv::fuzz {

// The scratch folder of this process under /tmp.
inline const std::filesystem::path& scratch_folder() {
  static const std::filesystem::path folder = [] {
    std::filesystem::path p = "/tmp/siv_fuzz_" + std::to_string(::getpid());
    std::filesystem::create_directories(p);
    return p;
  }();
  return folder;
}

// Writes `size` bytes to `file`; false if that fails (the input is then skipped).
inline bool write_input(const std::filesystem::path& file, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(file.c_str(), "wb");
  if (!f) return false;
  const bool ok = size == 0 || std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok;
}

// Small enough that inputs claiming huge sizes are refused quickly.
inline ReadOptions fuzz_read_options() {
  ReadOptions o;
  o.max_volume_bytes = std::uint64_t{64} << 20;
  return o;
}

// The CLI's default limit (8 GiB) whatever SIV_MAX_VOLUME_BYTES says, for the targets that look for
// allocations sized from a header before the bytes behind it are counted: tools/fuzz.sh runs those under
// -malloc_limit_mb, so such an allocation is a finding even though this limit allows it.
inline ReadOptions large_read_options() {
  ReadOptions o;
  o.max_volume_bytes = std::uint64_t{8} << 30;
  return o;
}

// Runs `f`; true if it returned, false if it threw a siv::Error (bad input, reported as such). Any other
// exception escapes, and libFuzzer reports it.
template <class F>
bool returns_or_throws_error(F&& f) {
  try {
    f();
    return true;
  } catch (const siv::Error&) {
    return false;
  }
}

// Runs `read` and swallows the typed errors a reader is meant to throw on bad input.
template <class Read>
void expect_volume_or_error(Read&& read) {
  try {
    const auto volume = read();
    if (volume.voxel_count() < 1) __builtin_trap();  // a "successful" read must hold voxels
  } catch (const siv::Error&) {
    // Bad input, reported as such.
  }
}

}  // namespace siv::fuzz
