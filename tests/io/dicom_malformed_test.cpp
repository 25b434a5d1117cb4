// Tests of the DICOM reader on malformed files (issue 22): Debian's GDCM is built with assertions on and
// aborts on many of them, so src/io/dicom_lengths.cpp's walk must refuse each before GDCM parses it. A
// GDCM abort kills this test binary, so every case also asserts "no crash". The files are built here byte
// by byte (a small Part 10 writer), plus the inputs the fuzzer found (fuzz/corpus/dicom/crash_*) and every
// test file pydicom ships.
#include <catch2/catch.hpp>
#include <cstdint>
#include <fstream>
#include <string>

#include "core/error.h"
#include "io/dicom.h"
#include "support/test_paths.h"

namespace {

namespace fs = std::filesystem;
using Catch::Contains;

const fs::path kPydicomFiles = "/usr/lib/python3/dist-packages/pydicom/data/test_files";
constexpr std::uint32_t kUndefined = 0xFFFFFFFFu;

std::string le16(std::uint32_t v) { return {static_cast<char>(v & 0xff), static_cast<char>(v >> 8 & 0xff)}; }
std::string le32(std::uint32_t v) { return le16(v & 0xffff) + le16(v >> 16); }
std::string tag(std::uint16_t g, std::uint16_t e) { return le16(g) + le16(e); }
std::string even(std::string s, char pad = ' ') {
  if (s.size() % 2) s += pad;
  return s;
}

bool is_long(const std::string& vr) {
  for (const char* l : {"OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV"})
    if (vr == l) return true;
  return false;
}

// An explicit VR little endian element; `length` overrides the value's length (kUndefined, or a lie).
std::string el(std::uint16_t g, std::uint16_t e, const std::string& vr, const std::string& value,
               std::int64_t length = -1) {
  const auto n = static_cast<std::uint32_t>(length < 0 ? static_cast<std::int64_t>(value.size()) : length);
  return tag(g, e) + vr + (is_long(vr) ? std::string(2, '\0') + le32(n) : le16(n)) + value;
}
// An implicit VR little endian element.
std::string iel(std::uint16_t g, std::uint16_t e, const std::string& value, std::int64_t length = -1) {
  return tag(g, e) + le32(static_cast<std::uint32_t>(length < 0 ? static_cast<std::int64_t>(value.size()) : length)) +
         value;
}
std::string item(const std::string& body, std::uint32_t length) { return tag(0xFFFE, 0xE000) + le32(length) + body; }
std::string delimiter(std::uint16_t e, std::uint32_t length = 0) { return tag(0xFFFE, e) + le32(length); }

// The file meta information: group length first (unless left out), then the meta elements.
std::string meta(const std::string& syntax, bool with_group_length = true) {
  const std::string rest = el(0x0002, 0x0001, "OB", std::string("\0\1", 2)) +
                           el(0x0002, 0x0002, "UI", even("1.2.840.10008.5.1.4.1.1.2", '\0')) +
                           el(0x0002, 0x0003, "UI", even("1.2.826.0.1.3680043.10.1022.9.1", '\0')) +
                           (syntax.empty() ? "" : el(0x0002, 0x0010, "UI", even(syntax, '\0')));
  return with_group_length ? el(0x0002, 0x0000, "UL", le32(static_cast<std::uint32_t>(rest.size()))) + rest : rest;
}
std::string part10(const std::string& meta_group, const std::string& body) {
  return std::string(128, '\0') + "DICM" + meta_group + body;
}

const std::string kExplicit = "1.2.840.10008.1.2.1", kImplicit = "1.2.840.10008.1.2";

// A 2 x 2 signed 16-bit CT slice, explicit VR little endian; `extra` goes between (0018,0050) and (0020,...).
std::string image_body(const std::string& extra = "", const std::string& pixel_element = "") {
  const std::string pixels = le16(1) + le16(0xFFFE) + le16(300) + le16(0xFE70);  // 1, -2, 300, -400
  return el(0x0008, 0x0016, "UI", even("1.2.840.10008.5.1.4.1.1.2", '\0')) + el(0x0008, 0x0060, "CS", "CT") +
         el(0x0018, 0x0050, "DS", "1 ") + extra + el(0x0020, 0x000E, "UI", even("1.2.826.0.1.3680043.10.1022.9.2", '\0')) +
         el(0x0020, 0x0011, "IS", "1 ") + el(0x0020, 0x0032, "DS", "0\\0\\0 ") +
         el(0x0020, 0x0037, "DS", "1\\0\\0\\0\\1\\0 ") + el(0x0028, 0x0002, "US", le16(1)) +
         el(0x0028, 0x0004, "CS", "MONOCHROME2 ") + el(0x0028, 0x0010, "US", le16(2)) +
         el(0x0028, 0x0011, "US", le16(2)) + el(0x0028, 0x0030, "DS", "1\\1 ") + el(0x0028, 0x0100, "US", le16(16)) +
         el(0x0028, 0x0101, "US", le16(16)) + el(0x0028, 0x0102, "US", le16(15)) + el(0x0028, 0x0103, "US", le16(1)) +
         (pixel_element.empty() ? el(0x7FE0, 0x0010, "OW", pixels) : pixel_element);
}

// The same slice in implicit VR little endian.
std::string implicit_body(const std::string& extra = "", const std::string& rows = le16(2)) {
  const std::string pixels = le16(1) + le16(0xFFFE) + le16(300) + le16(0xFE70);
  return iel(0x0008, 0x0060, "CT") + iel(0x0018, 0x0050, "1 ") + extra +
         iel(0x0020, 0x000E, even("1.2.826.0.1.3680043.10.1022.9.3", '\0')) + iel(0x0020, 0x0032, "0\\0\\0 ") +
         iel(0x0020, 0x0037, "1\\0\\0\\0\\1\\0 ") + iel(0x0028, 0x0004, "MONOCHROME2 ") + iel(0x0028, 0x0010, rows) +
         iel(0x0028, 0x0011, le16(2)) + iel(0x0028, 0x0030, "1\\1 ") + iel(0x0028, 0x0100, le16(16)) +
         iel(0x0028, 0x0101, le16(16)) + iel(0x0028, 0x0102, le16(15)) + iel(0x0028, 0x0103, le16(1)) +
         iel(0x7FE0, 0x0010, pixels);
}

fs::path write(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
  return file;
}

// "(GGGG,EEEE) at byte N" for the element `needle` in `bytes`.
std::string at_byte(const std::string& bytes, const std::string& needle) {
  const std::size_t at = bytes.find(needle);
  REQUIRE(at != std::string::npos);
  return " at byte " + std::to_string(at);
}

}  // namespace

TEST_CASE("DICOM malformed: the hand-made slice the cases start from reads", "[dicom]") {
  const fs::path scratch = siv::test::scratch_dir("dicom_malformed_good");
  for (const auto& [name, bytes] : {std::pair{"explicit.dcm", part10(meta(kExplicit), image_body())},
                                    std::pair{"implicit.dcm", part10(meta(kImplicit), implicit_body())}}) {
    INFO(name);
    const siv::Volume v = siv::read_dicom(write(scratch / name, bytes));
    REQUIRE(v.size() == siv::Size3{2, 2, 1});
    REQUIRE(v.value(0, 0, 0) == 1);
    REQUIRE(v.value(1, 0, 0) == -2);
    REQUIRE(v.value(0, 1, 0) == 300);
    REQUIRE(v.value(1, 1, 0) == -400);
  }
}

TEST_CASE("DICOM malformed: each defect GDCM would assert on is refused naming the file, tag and byte", "[dicom]") {
  const fs::path scratch = siv::test::scratch_dir("dicom_malformed_cases");
  const std::string bad_vr = tag(0x0008, 0x0060) + "C\x01" + le16(2) + "CT";
  const std::string long_ut = el(0x0018, 0x1030, "UT", "", kUndefined);
  const std::string odd_us = el(0x0028, 0x0010, "US", std::string("\2\0\0", 3));
  const std::string siemens_ul = el(0x0009, 0x1001, "UL", std::string(6, '\0'));
  const std::string bad_seq_end = delimiter(0xE0DD, 4);
  const std::string sequence = el(0x0008, 0x1140, "SQ", "", kUndefined) +
                               item(el(0x0008, 0x1150, "UI", even("1.2.3", '\0')) + delimiter(0xE00D), kUndefined) +
                               bad_seq_end;
  const std::string stray_item = item("", 0);
  const std::string pixel_sq = el(0x7FE0, 0x0010, "SQ", "", 0);
  const std::string no_table = el(0x7FE0, 0x0010, "OB", "", kUndefined) + delimiter(0xE0DD);
  const std::string bad_meta_vr = tag(0x0002, 0x0010) + "IU" + le16(20) + even(kExplicit, '\0');
  const std::string bad_items = iel(0x0008, 0x1140, item("ABCDEFGH", 8));
  const std::string length13 = iel(0x0010, 0x0010, "Test^Patient ");  // GDCM reads 13 bytes as 10

  struct Case {
    const char* name;
    std::string bytes;
    std::string expected;  // in the message, besides the file's name
  };
  std::string meta_bad_vr = meta("") + bad_meta_vr;
  meta_bad_vr = meta_bad_vr.substr(12);  // no group length yet
  meta_bad_vr = el(0x0002, 0x0000, "UL", le32(static_cast<std::uint32_t>(meta_bad_vr.size()))) + meta_bad_vr;
  const std::vector<Case> cases = {
      {"no_preamble", image_body(), "not a DICOM Part 10 file"},
      {"no_group_length", part10(meta(kExplicit, false), image_body()),
       "FileMetaInformationGroupLength (0002,0000) at byte 132"},
      {"meta_bad_vr", part10(meta_bad_vr, image_body()), "VR bytes 49 55"},
      {"no_transfer_syntax", part10(meta(""), image_body()), "TransferSyntaxUID (0002,0010) at byte 132: is missing"},
      {"deflated", part10(meta("1.2.840.10008.1.2.1.99"), image_body()), "Deflated Explicit VR Little Endian"},
      {"unknown_syntax", part10(meta("1.2.840.113619.5.2"), image_body()), "not a transfer syntax SIV reads"},
      {"empty_data_set", part10(meta(kExplicit), ""), "data set: is empty"},
      {"bad_vr", part10(meta(kExplicit), image_body(bad_vr)), "(0008,0060)" + at_byte(part10(meta(kExplicit), image_body(bad_vr)), bad_vr) + ": has no valid value representation (VR bytes 43 01)"},
      {"undefined_ut", part10(meta(kExplicit), image_body(long_ut)), "(0018,1030)" + at_byte(part10(meta(kExplicit), image_body(long_ut)), long_ut) + ": has an undefined length"},
      {"odd_us", part10(meta(kExplicit), image_body(odd_us)), "not a whole number of US values"},
      {"siemens_ul", part10(meta(kExplicit), image_body(siemens_ul)), "(0009,1001)" + at_byte(part10(meta(kExplicit), image_body(siemens_ul)), siemens_ul) + ": is 6 bytes long, not a whole number of UL values"},
      {"sequence_end_length", part10(meta(kExplicit), image_body(sequence)), "SequenceDelimitationItem (FFFE,E0DD)" + at_byte(part10(meta(kExplicit), image_body(sequence)), bad_seq_end) + ": has a non-zero length"},
      {"stray_item", part10(meta(kExplicit), image_body(stray_item)), "Item (FFFE,E000)" + at_byte(part10(meta(kExplicit), image_body(stray_item)), stray_item) + ": stands where a data element was expected"},
      {"pixel_data_sq", part10(meta(kExplicit), image_body("", pixel_sq)), "PixelData (7FE0,0010)" + at_byte(part10(meta(kExplicit), image_body("", pixel_sq)), pixel_sq) + ": has VR SQ"},
      {"no_offset_table", part10(meta("1.2.840.10008.1.2.4.80"), image_body("", no_table)), "has no basic offset table item"},
      {"implicit_items", part10(meta(kImplicit), implicit_body(bad_items)), "declares"},
      {"implicit_length_13", part10(meta(kImplicit), implicit_body(length13)), "(0010,0010)" + at_byte(part10(meta(kImplicit), implicit_body(length13)), length13) + ": has a length of 13 bytes"},
      {"implicit_odd_rows", part10(meta(kImplicit), implicit_body("", std::string("\2\0\0", 3))), "Rows (0028,0010): holds 3 bytes, not a US value"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const fs::path file = write(scratch / (std::string(c.name) + ".dcm"), c.bytes);
    REQUIRE_THROWS_AS(siv::read_dicom(file), siv::InputError);
    REQUIRE_THROWS_WITH(siv::read_dicom(file), Contains(file.string()) && Contains(c.expected));
  }
}

TEST_CASE("DICOM malformed: the inputs the fuzzer found are refused, as a file and in a folder", "[dicom]") {
  const fs::path scratch = siv::test::scratch_dir("dicom_malformed_fuzz");
  // name in fuzz/corpus/dicom, what the refusal of the file names (the first byte picks the fuzzer's file
  // name; the rest is the file). The first two made GDCM abort: in its guessing reader (no preamble), and
  // in FileMetaInformation::Read (a meta element whose VR is "IU").
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"crash_no_preamble", "preamble: has no \"DICM\" at byte 128"},
      {"crash_meta_bad_vr", "TransferSyntaxUID (0002,0010) at byte 234: has no valid value representation (VR bytes 49 55)"},
      // MR_small_jp2klossless with two bytes of its SIZ marker swapped: GDCM's JPEG 2000 codec wrote the
      // stream's larger image into the header's 64 x 64 buffer (a bad free under ASan).
      {"crash_j2k_siz", "PixelData (7FE0,0010): frame 1 "},
  };
  for (const auto& [seed, expected] : cases) {
    INFO(seed);
    std::ifstream in(fs::path(SIV_SOURCE_DIR) / "fuzz/corpus/dicom" / seed, std::ios::binary);
    REQUIRE(in);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE(bytes.size() > 132);
    const fs::path folder = scratch / seed;
    fs::create_directories(folder);
    const fs::path file = write(folder / "a.dcm", bytes.substr(1));
    REQUIRE_THROWS_WITH(siv::read_dicom(file), Contains(file.string()) && Contains(expected));
    REQUIRE_THROWS_AS(siv::read_dicom(folder), siv::InputError);
  }
}

TEST_CASE("DICOM malformed: every file pydicom ships reads or is refused, none aborts", "[dicom]") {
  // Among them: rtdose_1frame.dcm (FrameIncrementPointer without NumberOfFrames; gdcm::ImageHelper
  // asserted on it), SC_rgb_jpeg.dcm (a VR of bytes 18 00; GDCM's fallbacks took 20 s), rtplan_truncated.dcm.
  int read = 0, refused = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kPydicomFiles)) {
    if (!entry.is_regular_file() || entry.path().extension() == ".json" || entry.path().extension() == ".txt")
      continue;
    INFO(entry.path());
    try {
      const siv::Volume v = siv::read_dicom(entry.path());
      REQUIRE(v.size().x > 0);
      ++read;
    } catch (const siv::InputError& e) {
      REQUIRE_THAT(e.what(), Contains(entry.path().filename().string()));
      ++refused;
    }
  }
  REQUIRE(read >= 20);     // the greyscale images with positions
  REQUIRE(refused >= 40);  // colour, reports, truncated, no positions
  REQUIRE_THROWS_WITH(siv::read_dicom(kPydicomFiles / "SC_rgb_jpeg.dcm"),
                      Contains("(0008,0008) at byte 356: has no valid value representation"));
}
