// libFuzzer target for the NRRD reader (src/io/nrrd_*.cpp): each input is written to a per-process
// temporary .nrrd and read back; only siv::Error may escape the reader, anything else (a crash, a sanitizer
// report, another exception) is a bug. Detached data files named by the input are looked up in /tmp.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "io/nrrd.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/fuzz_nrrd_" + std::to_string(::getpid()) + ".nrrd";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  const bool written = std::fwrite(data, 1, size, f) == size;
  if (std::fclose(f) != 0 || !written) return 0;
  try {
    const siv::Volume v = siv::read_nrrd(path, siv::ReadOptions{.max_volume_bytes = 64 << 20});
    (void)v.voxel_count();
  } catch (const siv::Error&) {
    // Bad input, reported as such: what the reader is meant to do.
  }
  return 0;
}
