// A walk over a DICOM Part 10 file's element headers before GDCM reads it: every declared length must fit in
// the bytes that are left (in the file, or in the sequence or item that holds it), sequences and items must be
// closed, nesting is bounded. GDCM allocates an element's declared length before it reads the value, so a
// hostile 800-byte file could make it ask for 3 GB; after this walk no single allocation exceeds the file.
#pragma once

#include <filesystem>

namespace siv::dicom {

// Throws InputError naming `file` and the tag ("PixelData (7FE0,0010)") when a length does not fit. Files without the
// Part 10 preamble ("DICM" at byte 128) and deflated transfer syntaxes are left to GDCM (their element headers
// cannot be walked without guessing or inflating).
void check_element_lengths(const std::filesystem::path& file);

}  // namespace siv::dicom
