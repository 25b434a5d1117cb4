// libFuzzer target for the DICOM reader (src/io/dicom, GDCM underneath): the input becomes one file of a
// folder, read as a series; anything but a volume or a typed siv::Error is a finding.
// Input: byte 0 picks the name (odd: DICOMDIR, so the directory-record path runs; even: a.dcm), the rest is
// the file. The seeds (fuzz/corpus/dicom) are pydicom's small test files and tools/make_dicom_series.py's
// fixtures, each behind a selector byte, and the inputs it found (crash_*: GDCM asserted on two, its JPEG 2000
// codec overflowed on the third), which tests/io/dicom_malformed_test.cpp keeps refused.
#include "fuzz_input.h"
#include "io/dicom.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const auto folder = siv::fuzz::scratch_folder() / "dicom";
  std::error_code ec;
  std::filesystem::remove_all(folder, ec);
  std::filesystem::create_directories(folder, ec);
  const auto file = folder / ((data[0] & 1) ? "DICOMDIR" : "a.dcm");
  if (!siv::fuzz::write_input(file, data + 1, size - 1)) return 0;
  siv::fuzz::expect_volume_or_error([&] { return siv::read_dicom(file, {}, siv::fuzz::fuzz_read_options()); });
  siv::fuzz::expect_volume_or_error([&] { return siv::read_dicom(folder, {}, siv::fuzz::fuzz_read_options()); });
  return 0;
}
