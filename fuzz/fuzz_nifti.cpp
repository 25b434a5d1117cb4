// libFuzzer target for the NIfTI-1 reader: any bytes, read as a .nii file, must either give a volume or
// throw a siv::Error; anything else (a crash, a sanitizer report, another exception) is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "io/nifti.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // One scratch file per process, so parallel fuzzing jobs do not share it
  static const std::string path = "/tmp/siv_fuzz_nifti_" + std::to_string(::getpid()) + ".nii";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  const bool written = size == 0 || std::fwrite(data, 1, size, f) == size;
  if (std::fclose(f) != 0 || !written) return 0;
  try {
    const siv::Volume volume = siv::read_nifti(path, siv::ReadOptions{.max_volume_bytes = 64 << 20});
    (void)volume;
  } catch (const siv::Error&) {
  }
  return 0;
}
