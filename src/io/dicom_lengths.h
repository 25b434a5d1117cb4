// A walk over a DICOM Part 10 file's element headers before GDCM reads it. GDCM allocates an element's
// declared length before it reads the value (a hostile 800-byte file could make it ask for 3 GB), and
// Debian builds it with assertions on: on a malformed file it falls back to guessing readers that abort
// the process. So the walk accepts only files GDCM reads on its first, strict path (issue 22):
// - the 128-byte preamble and "DICM", then a file meta group that opens with its group length (0002,0000)
//   and names a known transfer syntax (0002,0010), every element with a standard VR, and a data set;
// - every element of the data set with a standard VR (explicit syntaxes), a length that fits in the bytes
//   left where it stands, fixed-size VRs (US, UL, FD, ...) a whole number of values long, undefined lengths
//   only on sequences, UN and encapsulated pixel data; no implicit-VR length GDCM rewrites (13 bytes);
// - sequences and items closed by delimiters of length 0, encapsulated pixel data opening with its offset
//   table item, values that hold items (implicit-VR or UN sequences, which GDCM parses on demand) walked
//   as items, nesting at most 64 deep.
// Only headers are read, with seeks: a 1 GB multi-frame file costs a few kB.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace siv::dicom {

// What the walk learnt on the way.
struct ElementWalk {
  std::string transfer_syntax;         // (0002,0010), padding removed
  bool has_pixel_data = false;         // a top-level PixelData (7FE0,0010)
  bool is_encapsulated = false;        // ... of undefined length (fragments)
  std::uint64_t pixel_offset = 0;      // byte offset of its value in the file (native pixel data)
  std::uint64_t pixel_length = 0;      // its declared length in bytes (native pixel data)
};

// Whether the file has the DICOM Part 10 preamble: "DICM" at byte 128.
bool has_part10_preamble(const std::filesystem::path& file);

// Walks the file. Throws InputError naming `file`, the tag ("PixelData (7FE0,0010)") and its byte offset
// when the file breaks one of the rules above. Files without the Part 10 preamble, deflated data sets
// (1.2.840.10008.1.2.1.99: their element headers cannot be walked without inflating) and transfer
// syntaxes other than the native and JPEG/RLE ones are refused.
ElementWalk check_element_lengths(const std::filesystem::path& file);

}  // namespace siv::dicom
