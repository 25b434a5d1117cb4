// libFuzzer target for the NRRD reader: any bytes, read as a .nrrd file, must give a volume or throw a
// siv::Error; anything else (a crash, a sanitizer report, another exception) is a bug. Detached data files
// named by the input are looked up in the scratch folder.
#include "fuzz_input.h"
#include "io/nrrd.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto path = siv::fuzz::scratch_folder() / "input.nrrd";
  if (!siv::fuzz::write_input(path, data, size)) return 0;
  siv::fuzz::expect_volume_or_error([&] { return siv::read_nrrd(path, siv::fuzz::fuzz_read_options()); });
  return 0;
}
