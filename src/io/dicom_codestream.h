// Checks of encapsulated DICOM pixel data (issue 22) before GDCM's codecs decode it: the codestream header
// of every frame must describe the image the DICOM header does. GDCM sizes its output buffer from the DICOM
// header but writes what the codestream declares (JPEG2000Codec::DecodeByStreamsCommon copies width x
// height samples of the stream's precision into a Columns x Rows buffer: a heap overflow when they differ,
// found by fuzz_dicom), and asserts when a stream lacks what it expects (no EOC byte in a JPEG 2000 frame,
// a JPEG of another precision than BitsStored). Pure byte checks, no GDCM here.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace siv::dicom {

// What the DICOM header says the frames are.
struct EncapsulatedImage {
  std::string transfer_syntax;  // UID of an encapsulated syntax (JPEG, JPEG-LS, JPEG 2000, RLE)
  std::int64_t columns = 0, rows = 0;
  int bits_allocated = 0, bits_stored = 0;
  int frame_count = 1;
};

// `fragments`: the pixel data fragments after the basic offset table, in file order. Throws InputError
// naming `file` and "PixelData (7FE0,0010)" when the fragments do not hold one codestream a frame (one
// fragment a frame for several frames), or a codestream's header disagrees with `image` (size,
// components, precision), is cut short or is not of the transfer syntax's kind.
void check_codestreams(const std::filesystem::path& file, const EncapsulatedImage& image,
                       const std::vector<std::string_view>& fragments);

}  // namespace siv::dicom
