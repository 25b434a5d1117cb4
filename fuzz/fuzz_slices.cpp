// libFuzzer target for the slice-sequence reader (src/io/slice_sequence): the input becomes the one slice
// of a folder, decoded as PNG or TIFF, and anything but a typed siv::Error is a finding.
// Input: byte 0 picks the decoder (odd: s_000.tif, even: s_000.png), the rest is the file. A selector byte
// rather than the file's own first byte, because PNG (0x89) and TIFF ("II", "MM") signatures all start odd.
#include "fuzz_input.h"
#include "io/slice_sequence.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const auto folder = siv::fuzz::scratch_folder() / "slices";
  std::error_code ec;
  std::filesystem::remove_all(folder, ec);
  std::filesystem::create_directories(folder, ec);
  if (!siv::fuzz::write_input(folder / ((data[0] & 1) ? "s_000.tif" : "s_000.png"), data + 1, size - 1)) return 0;
  siv::fuzz::expect_volume_or_error([&] { return siv::read_slice_sequence(folder, {}, siv::fuzz::fuzz_read_options()); });
  return 0;
}
