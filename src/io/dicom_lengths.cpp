// The element-length walk (dicom_lengths.h): PS3.5 section 7 data element encoding, read with seeks, so only
// headers are read (a 1 GB multi-frame file costs a few kB).
#include "io/dicom_lengths.h"

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "core/error.h"

namespace siv::dicom {
namespace {

constexpr std::uint32_t kUndefined = 0xFFFFFFFFu;
constexpr int kMaxDepth = 64;

// "PixelData (7FE0,0010)", as the reader names tags; tags without a name here are "(GGGG,EEEE)".
std::string tag_field(std::uint16_t group, std::uint16_t element) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "(%04X,%04X)", group, element);
  if (group == 0x7FE0 && element == 0x0010) return std::string("PixelData ") + buf;
  if (group == 0xFFFE && element == 0xE000) return std::string("Item ") + buf;
  if (group == 0xFFFE && element == 0xE00D) return std::string("ItemDelimitationItem ") + buf;
  if (group == 0xFFFE && element == 0xE0DD) return std::string("SequenceDelimitationItem ") + buf;
  return buf;
}

class Walker {
 public:
  explicit Walker(const std::filesystem::path& file) : file_(file), in_(file, std::ios::binary) {
    if (!in_) throw IoError(file, "cannot open for reading");
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
  }

  void run() {
    if (size_ < 132) return;
    char magic[4];
    read_at(128, magic, 4);
    if (std::memcmp(magic, "DICM", 4) != 0) return;
    // File meta information: group 0002, always explicit VR little endian.
    std::uint64_t pos = 132;
    std::string syntax;
    big_ = false;
    explicit_ = true;
    while (pos + 8 <= size_ && u16(pos) == 0x0002) {
      const std::uint16_t element = u16(pos + 2);
      std::uint32_t length = 0;
      const std::uint64_t value = header(pos, length);
      if (length == kUndefined || length > size_ - value)
        fail(0x0002, element, length, size_ - std::min(size_, value));
      if (element == 0x0010) {
        syntax.resize(length);
        read_at(value, syntax.data(), length);
        while (!syntax.empty() && (syntax.back() == '\0' || syntax.back() == ' ')) syntax.pop_back();
      }
      pos = value + length;
    }
    if (syntax == "1.2.840.10008.1.2.1.99") return;  // deflated: the data set is compressed
    explicit_ = syntax != "1.2.840.10008.1.2";
    big_ = syntax == "1.2.840.10008.1.2.2";
    walk_dataset(pos, size_, false, 0);
  }

 private:
  [[noreturn]] void fail(std::uint16_t group, std::uint16_t element, std::uint32_t length, std::uint64_t left) {
    throw InputError(file_, tag_field(group, element),
                     "declares " + (length == kUndefined ? std::string("an undefined length") :
                                                           std::to_string(length) + " bytes") +
                         ", but only " + std::to_string(left) + " are left where it stands (truncated or malformed)");
  }
  [[noreturn]] void fail(std::uint16_t group, std::uint16_t element, const std::string& why) {
    throw InputError(file_, tag_field(group, element), why);
  }

  void read_at(std::uint64_t pos, void* out, std::size_t n) {
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(pos));
    in_.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in_.gcount()) != n) throw IoError(file_, "read failed");
  }
  std::uint16_t u16(std::uint64_t pos, bool big = false) {
    unsigned char b[2];
    read_at(pos, b, 2);
    return big ? static_cast<std::uint16_t>(b[0] << 8 | b[1]) : static_cast<std::uint16_t>(b[1] << 8 | b[0]);
  }
  std::uint32_t u32(std::uint64_t pos, bool big = false) {
    unsigned char b[4];
    read_at(pos, b, 4);
    return big ? (std::uint32_t{b[0]} << 24 | std::uint32_t{b[1]} << 16 | std::uint32_t{b[2]} << 8 | b[3])
               : (std::uint32_t{b[3]} << 24 | std::uint32_t{b[2]} << 16 | std::uint32_t{b[1]} << 8 | b[0]);
  }

  // The element header at pos: its length, and where its value begins. vr_out gets the explicit VR (or "").
  std::uint64_t header(std::uint64_t pos, std::uint32_t& length, std::array<char, 2>* vr_out = nullptr) {
    const bool meta = u16(pos) == 0x0002;  // group 0002 is explicit little endian in every file
    const bool explicit_vr = meta || explicit_;
    const bool big = !meta && big_;
    if (!explicit_vr) {
      if (pos + 8 > size_) fail(u16(pos, big), u16(pos + 2, big), "ends inside its element header");
      length = u32(pos + 4, big);
      if (vr_out) *vr_out = {'\0', '\0'};
      return pos + 8;
    }
    std::array<char, 2> vr{};
    read_at(pos + 4, vr.data(), 2);
    if (vr_out) *vr_out = vr;
    static constexpr const char* kLong[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV"};
    bool long_form = false;
    for (const char* l : kLong) long_form = long_form || (vr[0] == l[0] && vr[1] == l[1]);
    if (long_form) {
      if (pos + 12 > size_) fail(u16(pos, big), u16(pos + 2, big), "ends inside its element header");
      length = u32(pos + 8, big);
      return pos + 12;
    }
    length = u16(pos + 6, big);
    return pos + 8;
  }

  // Elements from pos up to end (or up to an item delimitation item when `until_delimiter`); returns the
  // position after the last element (after the delimiter).
  std::uint64_t walk_dataset(std::uint64_t pos, std::uint64_t end, bool until_delimiter, int depth) {
    while (pos < end) {
      if (end - pos < 8) {  // GDCM asserts (aborts) on a header cut short
        if (until_delimiter) fail(0xFFFE, 0xE00D, "is missing: an item of undefined length is not closed");
        throw InputError(file_, "header", "ends inside a data element's header (" + std::to_string(end - pos) +
                                              " stray bytes at offset " + std::to_string(pos) + ")");
      }
      const std::uint16_t group = u16(pos, big_), element = u16(pos + 2, big_);
      if (group == 0xFFFE) {
        if (element == 0xE00D && until_delimiter) return pos + 8;
        fail(group, element, "stands where a data element was expected");
      }
      std::uint32_t length = 0;
      std::array<char, 2> vr{};
      const std::uint64_t value = header(pos, length, &vr);
      if (value > end) fail(group, element, "ends inside its element header");
      const bool sq = vr[0] == 'S' && vr[1] == 'Q';
      const bool pixels = group == 0x7FE0 && element == 0x0010;
      if (explicit_ && !(vr[0] >= 'A' && vr[0] <= 'Z' && vr[1] >= 'A' && vr[1] <= 'Z'))
        fail(group, element, "has no valid value representation (VR bytes " + std::to_string(+vr[0]) + " " +
                                 std::to_string(+vr[1]) + ")");
      if (pixels && explicit_ && !((vr[0] == 'O' && (vr[1] == 'B' || vr[1] == 'W')) || (vr[0] == 'U' && vr[1] == 'N')))
        fail(group, element, std::string("has VR ") + vr[0] + vr[1] + " (pixel data is OB, OW or UN)");
      if (pixels && length == kUndefined && explicit_ && !(vr[0] == 'O' && (vr[1] == 'B' || vr[1] == 'W')))
        fail(group, element, "is encapsulated (undefined length) but its VR is not OB or OW");
      if (length == kUndefined) {
        // An undefined-length UN holds its items in implicit VR little endian (PS3.5 6.2.2).
        const bool un = vr[0] == 'U' && vr[1] == 'N';
        const bool was_explicit = explicit_, was_big = big_;
        if (un) explicit_ = false, big_ = false;
        pos = walk_items(value, end, pixels, depth + 1, group, element);
        explicit_ = was_explicit, big_ = was_big;
        continue;
      }
      if (length > end - value) fail(group, element, length, end - value);
      if (sq) walk_items_defined(value, value + length, depth + 1);
      pos = value + length;
    }
    if (until_delimiter) fail(0xFFFE, 0xE00D, "is missing: an item of undefined length is not closed");
    return pos;
  }

  // Items of a sequence (or fragments of encapsulated pixel data) up to the sequence delimitation item.
  std::uint64_t walk_items(std::uint64_t pos, std::uint64_t end, bool fragments, int depth, std::uint16_t group,
                           std::uint16_t element) {
    if (depth > kMaxDepth) fail(group, element, "nests sequences deeper than " + std::to_string(kMaxDepth));
    while (true) {
      if (pos + 8 > end) fail(group, element, "has an undefined length and is never closed (no (FFFE,E0DD))");
      const std::uint16_t g = u16(pos, big_), e = u16(pos + 2, big_);
      const std::uint32_t length = u32(pos + 4, big_);
      pos += 8;
      if (g == 0xFFFE && e == 0xE0DD) return pos;
      if (g != 0xFFFE || e != 0xE000) fail(g, e, "stands where an item (FFFE,E000) was expected");
      if (length == kUndefined) {
        if (fragments) fail(g, e, "a pixel data fragment must have a defined length");
        pos = walk_dataset(pos, end, true, depth);
        continue;
      }
      if (length > end - pos) fail(g, e, length, end - pos);
      if (!fragments) walk_dataset(pos, pos + length, false, depth);
      pos += length;
    }
  }

  // Items of a sequence of defined length: exactly fills [pos, end).
  void walk_items_defined(std::uint64_t pos, std::uint64_t end, int depth) {
    if (depth > kMaxDepth) fail(0xFFFE, 0xE000, "nests sequences deeper than " + std::to_string(kMaxDepth));
    while (pos + 8 <= end) {
      const std::uint16_t g = u16(pos, big_), e = u16(pos + 2, big_);
      const std::uint32_t length = u32(pos + 4, big_);
      pos += 8;
      if (g != 0xFFFE || e != 0xE000) fail(g, e, "stands where an item (FFFE,E000) was expected");
      if (length == kUndefined) {
        pos = walk_dataset(pos, end, true, depth);
        continue;
      }
      if (length > end - pos) fail(g, e, length, end - pos);
      walk_dataset(pos, pos + length, false, depth);
      pos += length;
    }
  }

  std::filesystem::path file_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
  bool explicit_ = true, big_ = false;
};

}  // namespace

void check_element_lengths(const std::filesystem::path& file) { Walker(file).run(); }

}  // namespace siv::dicom
