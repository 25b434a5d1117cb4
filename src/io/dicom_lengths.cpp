// The element walk (dicom_lengths.h): PS3.5 section 7 data element encoding and PS3.10 section 7 (the
// file meta information), read with seeks, so only headers are read. Each rule names the GDCM code path
// it keeps the file off (GDCM 3.0.21 as Debian builds it, assertions on).
#include "io/dicom_lengths.h"

#include <array>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "core/error.h"

namespace siv::dicom {
namespace {

constexpr std::uint32_t kUndefined = 0xFFFFFFFFu;
constexpr int kMaxDepth = 64;
constexpr std::uint64_t kMetaStart = 132;  // after the 128-byte preamble and "DICM"

// "PixelData (7FE0,0010)", as the reader names tags; tags without a name here are "(GGGG,EEEE)".
std::string tag_name(std::uint16_t group, std::uint16_t element) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "(%04X,%04X)", group, element);
  const std::uint32_t tag = std::uint32_t{group} << 16 | element;
  switch (tag) {
    case 0x00020000u: return std::string("FileMetaInformationGroupLength ") + buf;
    case 0x00020010u: return std::string("TransferSyntaxUID ") + buf;
    case 0x7FE00010u: return std::string("PixelData ") + buf;
    case 0xFFFEE000u: return std::string("Item ") + buf;
    case 0xFFFEE00Du: return std::string("ItemDelimitationItem ") + buf;
    case 0xFFFEE0DDu: return std::string("SequenceDelimitationItem ") + buf;
    default: return buf;
  }
}

// The value representations of PS3.5 table 6.2-1, the ones GDCM's VR::GetVRTypeFromFile knows: any other
// two bytes make GDCM throw "INVALID VR" and retry with its guessing readers, which assert.
struct VrInfo {
  char name[3];
  bool is_long;   // 32-bit length after two reserved bytes
  int unit;       // bytes per value of a fixed-size binary VR; 0 = any length
};
constexpr VrInfo kVrs[] = {
    {"AE", false, 0}, {"AS", false, 0}, {"AT", false, 4}, {"CS", false, 0}, {"DA", false, 0}, {"DS", false, 0},
    {"DT", false, 0}, {"FD", false, 8}, {"FL", false, 4}, {"IS", false, 0}, {"LO", false, 0}, {"LT", false, 0},
    {"OB", true, 0},  {"OD", true, 8},  {"OF", true, 4},  {"OL", true, 4},  {"OV", true, 8},  {"OW", true, 2},
    {"PN", false, 0}, {"SH", false, 0}, {"SL", false, 4}, {"SQ", true, 0},  {"SS", false, 2}, {"ST", false, 0},
    {"SV", true, 8},  {"TM", false, 0}, {"UC", true, 0},  {"UI", false, 0}, {"UL", false, 4}, {"UN", true, 0},
    {"UR", true, 0},  {"US", false, 2}, {"UT", true, 0},  {"UV", true, 8},
};

const VrInfo* find_vr(const std::array<char, 2>& vr) {
  for (const VrInfo& v : kVrs)
    if (v.name[0] == vr[0] && v.name[1] == vr[1]) return &v;
  return nullptr;
}

bool is_vr(const VrInfo* v, const char* name) { return v && v->name[0] == name[0] && v->name[1] == name[1]; }

// The transfer syntaxes SIV reads: the three native ones, and the encapsulated JPEG family and RLE, whose
// data sets are explicit VR little endian. Others (deflate, private GE big endian, MPEG, JPIP) are refused.
bool is_known_syntax(const std::string& uid) {
  if (uid == "1.2.840.10008.1.2" || uid == "1.2.840.10008.1.2.1" || uid == "1.2.840.10008.1.2.2") return true;
  if (uid == "1.2.840.10008.1.2.5") return true;  // RLE lossless
  static constexpr const char* kJpeg[] = {"50", "51", "57", "70", "80", "81", "90", "91"};
  for (const char* j : kJpeg)
    if (uid == std::string("1.2.840.10008.1.2.4.") + j) return true;
  return false;
}

class Walker {
 public:
  explicit Walker(const std::filesystem::path& file) : file_(file), in_(file, std::ios::binary) {
    if (!in_) throw IoError(file, "cannot open for reading");
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
  }

  ElementWalk run() {
    // Without the preamble GDCM guesses the encoding (Reader::GuessTransferSyntax, FileMetaInformation::
    // ReadCompat), and its guesses assert on most inputs.
    char magic[4] = {};
    if (size_ >= kMetaStart) read_at(128, magic, 4);
    if (size_ < kMetaStart || std::memcmp(magic, "DICM", 4) != 0)
      throw InputError(file_, "preamble",
                       "has no \"DICM\" at byte 128: not a DICOM Part 10 file (SIV reads Part 10 files only)");
    const std::uint64_t data_set = walk_meta();
    // FileMetaInformation::Read asserts when no tag follows the meta group.
    if (size_ - data_set < 8)
      throw InputError(file_, "data set",
                       "is empty: the file ends after its file meta information (byte " + std::to_string(data_set) +
                           ")");
    walk_dataset(data_set, size_, false, 0, true);
    return result_;
  }

 private:
  [[noreturn]] void fail(std::uint16_t group, std::uint16_t element, std::uint64_t at, const std::string& why) {
    throw InputError(file_, tag_name(group, element) + " at byte " + std::to_string(at), why);
  }
  [[noreturn]] void fail_length(std::uint16_t group, std::uint16_t element, std::uint64_t at, std::uint32_t length,
                                std::uint64_t left) {
    fail(group, element, at,
         "declares " + (length == kUndefined ? std::string("an undefined length") : std::to_string(length) + " bytes") +
             ", but only " + std::to_string(left) + " are left where it stands (truncated or malformed)");
  }

  void read_at(std::uint64_t pos, void* out, std::size_t n) {
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(pos));
    in_.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in_.gcount()) != n) throw IoError(file_, "read failed");
  }
  std::uint16_t u16(std::uint64_t pos, bool big) {
    unsigned char b[2];
    read_at(pos, b, 2);
    return big ? static_cast<std::uint16_t>(b[0] << 8 | b[1]) : static_cast<std::uint16_t>(b[1] << 8 | b[0]);
  }
  std::uint32_t u32(std::uint64_t pos, bool big) {
    unsigned char b[4];
    read_at(pos, b, 4);
    return big ? (std::uint32_t{b[0]} << 24 | std::uint32_t{b[1]} << 16 | std::uint32_t{b[2]} << 8 | b[3])
               : (std::uint32_t{b[3]} << 24 | std::uint32_t{b[2]} << 16 | std::uint32_t{b[1]} << 8 | b[0]);
  }

  // An explicit-VR element header at pos (end = where the enclosing value ends): its VR, its length and
  // where its value begins.
  std::uint64_t explicit_header(std::uint64_t pos, std::uint64_t end, bool big, std::uint16_t group,
                                std::uint16_t element, std::uint32_t& length, const VrInfo*& vr) {
    std::array<char, 2> bytes{};
    read_at(pos + 4, bytes.data(), 2);
    vr = find_vr(bytes);
    if (!vr) {
      char code[16];
      std::snprintf(code, sizeof code, "%02X %02X", static_cast<unsigned char>(bytes[0]),
                    static_cast<unsigned char>(bytes[1]));
      fail(group, element, pos, std::string("has no valid value representation (VR bytes ") + code + ")");
    }
    if (vr->is_long) {
      if (end - pos < 12) fail(group, element, pos, "ends inside its element header");
      length = u32(pos + 8, big);
      return pos + 12;
    }
    length = u16(pos + 6, big);
    return pos + 8;
  }

  // The file meta information (group 0002, explicit VR little endian): returns where the data set starts.
  std::uint64_t walk_meta() {
    std::uint64_t pos = kMetaStart;
    // FileMetaInformation::Read throws without (0002,0000) UL first, and its fallback asserts.
    {
      std::array<char, 2> vr{};
      if (size_ - pos >= 12) read_at(pos + 4, vr.data(), 2);
      if (size_ - pos < 12 || u16(pos, false) != 0x0002 || u16(pos + 2, false) != 0x0000 || vr[0] != 'U' ||
          vr[1] != 'L' || u16(pos + 6, false) != 4)
        fail(0x0002, 0x0000, pos, "must open the file meta information as an UL of length 4 (PS3.10 7.1)");
    }
    bool has_syntax = false;
    while (size_ - pos >= 4 && u16(pos, false) == 0x0002) {
      const std::uint16_t element = u16(pos + 2, false);
      if (size_ - pos < 8) fail(0x0002, element, pos, "ends inside its element header");
      std::uint32_t length = 0;
      const VrInfo* vr = nullptr;
      const std::uint64_t value = explicit_header(pos, size_, false, 0x0002, element, length, vr);
      // ReadExplicitDataElement asserts on a sequence or an undefined length in the meta group.
      if (is_vr(vr, "SQ")) fail(0x0002, element, pos, "is a sequence; the file meta information holds none");
      if (length == kUndefined || length > size_ - value) fail_length(0x0002, element, pos, length, size_ - value);
      if (vr->unit && length % static_cast<std::uint32_t>(vr->unit) != 0)
        fail(0x0002, element, pos,
             "is " + std::to_string(length) + " bytes long, not a whole number of " + vr->name + " values");
      if (element == 0x0010) {
        std::string syntax(length, '\0');
        if (length) read_at(value, syntax.data(), length);
        while (!syntax.empty() && (syntax.back() == '\0' || syntax.back() == ' ')) syntax.pop_back();
        result_.transfer_syntax = syntax;
        has_syntax = true;
      }
      pos = value + length;
    }
    if (!has_syntax) fail(0x0002, 0x0010, kMetaStart, "is missing: the file names no transfer syntax");
    const std::string& ts = result_.transfer_syntax;
    if (ts == "1.2.840.10008.1.2.1.99")
      fail(0x0002, 0x0010, kMetaStart,
           "is Deflated Explicit VR Little Endian (1.2.840.10008.1.2.1.99), which SIV does not read");
    if (!is_known_syntax(ts))
      fail(0x0002, 0x0010, kMetaStart,
           "is \"" + ts.substr(0, 64) +
               "\", not a transfer syntax SIV reads (native, JPEG, JPEG-LS, JPEG 2000 or RLE)");
    explicit_ = ts != "1.2.840.10008.1.2";
    big_ = ts == "1.2.840.10008.1.2.2";
    return pos;
  }

  // Elements from pos up to end (or up to an item delimitation item when `until_delimiter`); returns the
  // position after the last element (after the delimiter). `top` marks the file's own data set.
  std::uint64_t walk_dataset(std::uint64_t pos, std::uint64_t end, bool until_delimiter, int depth, bool top) {
    while (pos < end) {
      if (end - pos < 8) {  // GDCM asserts on a header cut short
        if (until_delimiter) fail(0xFFFE, 0xE00D, pos, "is missing: an item of undefined length is not closed");
        throw InputError(file_, "header at byte " + std::to_string(pos),
                         "ends inside a data element's header (" + std::to_string(end - pos) + " stray bytes)");
      }
      const std::uint16_t group = u16(pos, big_), element = u16(pos + 2, big_);
      if (group == 0xFFFE) {
        // ImplicitDataElement::ReadValue asserts on an item tag where an element stands.
        if (element == 0xE00D && until_delimiter) {
          if (u32(pos + 4, big_) != 0) fail(group, element, pos, "has a non-zero length (it must be 0)");
          return pos + 8;
        }
        fail(group, element, pos, "stands where a data element was expected");
      }
      std::uint32_t length = 0;
      const VrInfo* vr = nullptr;
      std::uint64_t value = pos + 8;
      if (explicit_) {
        value = explicit_header(pos, end, big_, group, element, length, vr);
      } else {
        length = u32(pos + 4, big_);
        // ImplicitDataElement::ReadValue reads a length of 13 as 10 (a workaround for one workstation's
        // files) except on (0008,0070) and (0008,0080), and one Papyrus length on (031E,0324) as 202: GDCM
        // would read the rest of the file out of step with the walk.
        if ((length == 13 && !(group == 0x0008 && (element == 0x0070 || element == 0x0080))) ||
            (length == 0x31F031Cu && group == 0x031E && element == 0x0324))
          fail(group, element, pos,
               "has a length of " + std::to_string(length) + " bytes, which GDCM reads as another length");
      }
      const bool pixels = group == 0x7FE0 && element == 0x0010;
      const bool sq = is_vr(vr, "SQ"), un = is_vr(vr, "UN");
      if (explicit_) {
        // ExplicitDataElement::ReadValue asserts on pixel data of another VR, and on an undefined length
        // anywhere but on SQ, UN and encapsulated OB/OW pixel data.
        if (pixels && !is_vr(vr, "OB") && !is_vr(vr, "OW") && !un)
          fail(group, element, pos, std::string("has VR ") + vr->name + " (pixel data is OB, OW or UN)");
        if (length == kUndefined && !sq && !un && !(pixels && (is_vr(vr, "OB") || is_vr(vr, "OW"))))
          fail(group, element, pos,
               std::string("has an undefined length, which a value of VR ") + vr->name + " cannot have");
        if (pixels && length == kUndefined && un)
          fail(group, element, pos, "is encapsulated (undefined length) but its VR is not OB or OW");
        // A fixed-size binary VR that is not a whole number of values (GDCM rewrites some such lengths,
        // e.g. UL of 6 bytes in group 0009, and then reads the rest of the file out of step).
        if (length != kUndefined && vr->unit && length % static_cast<std::uint32_t>(vr->unit) != 0)
          fail(group, element, pos,
               "is " + std::to_string(length) + " bytes long, not a whole number of " + vr->name + " values");
      }
      if (top && pixels) {
        result_.has_pixel_data = true;
        result_.is_encapsulated = length == kUndefined;
        result_.pixel_offset = value;
        result_.pixel_length = length == kUndefined ? 0 : length;
      }
      if (length == kUndefined) {
        // An undefined-length UN holds its items in implicit VR little endian (PS3.5 6.2.2).
        // GDCM reads those items in the file's byte order, not little endian: refused in big endian files.
        if (un && !pixels && big_)
          fail(group, element, pos, "is an undefined-length UN in a big endian file (its items cannot be read)");
        const bool was_explicit = explicit_, was_big = big_;
        if (un && !pixels) explicit_ = false, big_ = false;
        pos = walk_items(value, end, pixels, depth + 1, group, element, pos);
        explicit_ = was_explicit, big_ = was_big;
        continue;
      }
      if (length > end - value) fail_length(group, element, pos, length, end - value);
      if (sq) {
        walk_items_defined(value, value + length, depth + 1, group, element, pos);
      } else if (!pixels && (!explicit_ || un) && length >= 8 && u16(value, false) == 0xFFFE &&
                 u16(value + 2, false) == 0xE000) {
        // A sequence GDCM keeps as bytes (implicit VR, or UN) and parses on demand in DataElement::
        // GetValueAsSQ, as implicit VR little endian; malformed items there assert.
        const bool was_explicit = explicit_, was_big = big_;
        explicit_ = false, big_ = false;
        walk_items_defined(value, value + length, depth + 1, group, element, pos);
        explicit_ = was_explicit, big_ = was_big;
      }
      pos = value + length;
    }
    if (until_delimiter) fail(0xFFFE, 0xE00D, pos, "is missing: an item of undefined length is not closed");
    return pos;
  }

  // Items of a sequence (or fragments of encapsulated pixel data) up to the sequence delimitation item.
  std::uint64_t walk_items(std::uint64_t pos, std::uint64_t end, bool fragments, int depth, std::uint16_t group,
                           std::uint16_t element, std::uint64_t at) {
    if (depth > kMaxDepth) fail(group, element, at, "nests sequences deeper than " + std::to_string(kMaxDepth));
    for (bool first = true;; first = false) {
      if (end - pos < 8) fail(group, element, at, "has an undefined length and is never closed (no (FFFE,E0DD))");
      const std::uint16_t g = u16(pos, big_), e = u16(pos + 2, big_);
      const std::uint32_t length = u32(pos + 4, big_);
      if (g == 0xFFFE && e == 0xE0DD) {
        // SequenceOfFragments::ReadValue asserts on a delimiter of non-zero length; BasicOffsetTable::Read
        // throws (and GDCM's fallback asserts) when the fragments do not open with the offset table item.
        if (length != 0) fail(g, e, pos, "has a non-zero length (it must be 0)");
        if (fragments && first)
          fail(group, element, at, "is encapsulated but has no basic offset table item (PS3.5 A.4)");
        return pos + 8;
      }
      if (g != 0xFFFE || e != 0xE000) fail(g, e, pos, "stands where an item (FFFE,E000) was expected");
      if (length == kUndefined) {
        if (fragments) fail(g, e, pos, "is a pixel data fragment of undefined length (it must be defined)");
        pos = walk_dataset(pos + 8, end, true, depth, false);
        continue;
      }
      if (length > end - pos - 8) fail_length(g, e, pos, length, end - pos - 8);
      if (!fragments) walk_dataset(pos + 8, pos + 8 + length, false, depth, false);
      pos += 8 + std::uint64_t{length};
    }
  }

  // Items of a sequence of defined length: exactly fill [pos, end).
  void walk_items_defined(std::uint64_t pos, std::uint64_t end, int depth, std::uint16_t group, std::uint16_t element,
                          std::uint64_t at) {
    if (depth > kMaxDepth) fail(group, element, at, "nests sequences deeper than " + std::to_string(kMaxDepth));
    while (pos < end) {
      if (end - pos < 8) fail(group, element, at, "ends inside an item header");
      const std::uint16_t g = u16(pos, big_), e = u16(pos + 2, big_);
      const std::uint32_t length = u32(pos + 4, big_);
      if (g != 0xFFFE || e != 0xE000) fail(g, e, pos, "stands where an item (FFFE,E000) was expected");
      if (length == kUndefined) {
        pos = walk_dataset(pos + 8, end, true, depth, false);
        continue;
      }
      if (length > end - pos - 8) fail_length(g, e, pos, length, end - pos - 8);
      walk_dataset(pos + 8, pos + 8 + length, false, depth, false);
      pos += 8 + std::uint64_t{length};
    }
  }

  std::filesystem::path file_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
  bool explicit_ = true, big_ = false;
  ElementWalk result_;
};

}  // namespace

bool has_part10_preamble(const std::filesystem::path& file) {
  char head[132];
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) return false;
  const std::size_t n = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  return n == sizeof head && std::memcmp(head + 128, "DICM", 4) == 0;
}

ElementWalk check_element_lengths(const std::filesystem::path& file) { return Walker(file).run(); }

}  // namespace siv::dicom
