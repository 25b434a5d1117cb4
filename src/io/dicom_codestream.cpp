// The codestream checks (dicom_codestream.h): JPEG and JPEG-LS frame headers (ITU T.81 B.2.2, T.87 C.2.2),
// the JPEG 2000 main header (ISO 15444-1 A.5.1 SIZ, A.6.1 COD, A.6.4 QCD) and the RLE header (PS3.5 G.5),
// each against the DICOM image description.
#include "io/dicom_codestream.h"

#include "core/error.h"

namespace siv::dicom {
namespace {

constexpr const char* kField = "PixelData (7FE0,0010)";

class Checker {
 public:
  Checker(const std::filesystem::path& file, const EncapsulatedImage& image, std::string_view bytes, int frame)
      : file_(file), image_(image), s_(bytes), frame_(frame) {}

  void jpeg(bool is_ls) {
    if (s_.size() < 4 || u8(0) != 0xFF || u8(1) != 0xD8) fail("does not open with a JPEG SOI marker (FFD8)");
    std::size_t pos = 2;
    while (true) {
      if (pos + 4 > s_.size()) fail("ends before its frame header (SOF)");
      if (u8(pos) != 0xFF) fail("holds no marker at byte " + std::to_string(pos) + " of its JPEG header");
      const int marker = u8(pos + 1);
      if (marker == 0xFF) {  // fill byte
        ++pos;
        continue;
      }
      if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // standalone markers
        pos += 2;
        continue;
      }
      const std::size_t length = u16(pos + 2);
      if (length < 2 || pos + 2 + length > s_.size()) fail("has a JPEG marker segment that does not fit");
      const bool sof = is_ls ? marker == 0xF7
                             : (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC);
      if (marker == 0xDA) fail("reaches its scan (SOS) before a frame header (SOF)");
      if (sof) {
        if (length < 11) fail("has a frame header (SOF) too short for one component");
        const int precision = u8(pos + 4), components = u8(pos + 9);
        const std::int64_t rows = u16(pos + 5), columns = u16(pos + 7);
        check_size(columns, rows, components);
        if (precision != image_.bits_stored)
          fail("has a sample precision of " + std::to_string(precision) + " bits, but BitsStored (0028,0101) is " +
               std::to_string(image_.bits_stored));
        return;
      }
      pos += 2 + length;
    }
  }

  void jpeg2000() {
    static constexpr unsigned char kJp2[] = {0x00, 0x00, 0x00, 0x0C, 0x6A, 0x50, 0x20, 0x20};
    if (s_.size() >= 8 && std::string_view(s_.data(), 8) == std::string_view(reinterpret_cast<const char*>(kJp2), 8))
      fail("is a JP2 file, not a JPEG 2000 codestream (PS3.5 A.4.4)");
    if (s_.size() < 47 || u16(0) != 0xFF4F || u16(2) != 0xFF51)
      fail("does not open with the JPEG 2000 SOC and SIZ markers (FF4F FF51)");
    // SIZ: image and tile geometry, one component without subsampling.
    const std::size_t lsiz = u16(4);
    const std::uint32_t xsiz = u32(8), ysiz = u32(12), xosiz = u32(16), yosiz = u32(20);
    const std::uint32_t xtsiz = u32(24), ytsiz = u32(28), xtosiz = u32(32), ytosiz = u32(36);
    const int components = static_cast<int>(u16(40));
    if (lsiz != 38 + 3 * static_cast<std::size_t>(components) || 4 + lsiz > s_.size())
      fail("has a SIZ marker of length " + std::to_string(lsiz) + " for " + std::to_string(components) + " components");
    if (xsiz <= xosiz || ysiz <= yosiz || xtsiz == 0 || ytsiz == 0 || xtosiz > xosiz || ytosiz > yosiz ||
        std::uint64_t{xtosiz} + xtsiz <= xosiz || std::uint64_t{ytosiz} + ytsiz <= yosiz)
      fail("has an inconsistent image and tile geometry in its SIZ marker");
    check_size(xsiz - xosiz, ysiz - yosiz, components);
    const int precision = (u8(42) & 0x7F) + 1;
    if (u8(43) != 1 || u8(44) != 1) fail("subsamples its component (XRsiz, YRsiz are not 1)");
    const int allocated = precision <= 8 ? 8 : precision <= 16 ? 16 : 32;
    if (allocated != image_.bits_allocated || precision > image_.bits_allocated)
      fail("has a sample precision of " + std::to_string(precision) + " bits, which does not fit BitsAllocated " +
           "(0028,0100) " + std::to_string(image_.bits_allocated));
    // The main header up to the first tile (SOT): COD and QCD present and well formed (OpenJPEG's
    // opj_read_header fails on them otherwise, and GDCM asserts on that failure).
    std::size_t pos = 4 + lsiz;
    int levels = -1;
    bool has_qcd = false;
    while (true) {
      if (pos + 4 > s_.size()) fail("ends inside its JPEG 2000 main header (no SOT marker)");
      const std::uint32_t marker = u16(pos);
      if (marker == 0xFF90) break;
      if ((marker >> 8) != 0xFF || marker < 0xFF30) fail("holds no marker at byte " + std::to_string(pos));
      const std::size_t length = u16(pos + 2);
      if (length < 2 || pos + 2 + length > s_.size()) fail("has a JPEG 2000 marker segment that does not fit");
      if (marker == 0xFF52) {  // COD
        if (length < 12) fail("has a COD marker too short");
        const int scod = u8(pos + 4), progression = u8(pos + 5), layers = static_cast<int>(u16(pos + 6));
        const int mct = u8(pos + 8);
        levels = u8(pos + 9);
        const int xcb = u8(pos + 10), ycb = u8(pos + 11), transform = u8(pos + 13);
        if (scod > 7 || progression > 4 || layers < 1 || mct > 1 || levels > 32 || xcb > 8 || ycb > 8 ||
            xcb + ycb > 8 || transform > 1 || ((scod & 1) && length < 12 + static_cast<std::size_t>(levels) + 1))
          fail("has a COD marker with values out of range");
      } else if (marker == 0xFF5C) {  // QCD, after COD in practice; checked against its level count
        if (length < 4) fail("has a QCD marker too short");
        const int style = u8(pos + 4) & 0x1F;
        const std::size_t bands = levels >= 0 ? 3 * static_cast<std::size_t>(levels) + 1 : 1;
        const std::size_t need = style == 0 ? bands : style == 1 ? 2 : style == 2 ? 2 * bands : 0;
        if (need == 0 || length - 3 < need) fail("has a QCD marker that does not fit its quantization style");
        has_qcd = true;
      }
      pos += 2 + length;
    }
    if (levels < 0 || !has_qcd) fail("has no COD or no QCD marker in its JPEG 2000 main header");
    // GDCM trims the stream back to its EOC (FFD9) and asserts when there is none.
    std::size_t end = s_.size();
    while (end > 0 && (u8(end - 1) == 0x00 || (u8(end - 1) == 0xFF && end == s_.size()))) --end;
    if (end < 2 || u8(end - 2) != 0xFF || u8(end - 1) != 0xD9) fail("does not end with the JPEG 2000 EOC marker (FFD9)");
  }

  void rle() {
    if (s_.size() < 64) fail("is shorter than the 64-byte RLE header");
    const std::uint32_t segments = u32le(0);
    if (segments != static_cast<std::uint32_t>(image_.bits_allocated / 8))
      fail("has " + std::to_string(segments) + " RLE segments, BitsAllocated (0028,0100) " +
           std::to_string(image_.bits_allocated) + " needs " + std::to_string(image_.bits_allocated / 8));
    std::uint32_t previous = 0;
    for (std::uint32_t i = 0; i < segments; ++i) {
      const std::uint32_t offset = u32le(4 + 4 * i);
      if ((i == 0 && offset != 64) || (i > 0 && offset <= previous) || offset >= s_.size())
        fail("has an RLE segment offset (" + std::to_string(offset) + ") outside its fragment");
      previous = offset;
    }
  }

 private:
  [[noreturn]] void fail(const std::string& why) {
    throw InputError(file_, kField, "frame " + std::to_string(frame_ + 1) + " " + why);
  }
  int u8(std::size_t i) const { return static_cast<unsigned char>(s_[i]); }
  std::uint32_t u16(std::size_t i) const { return static_cast<std::uint32_t>(u8(i) << 8 | u8(i + 1)); }
  std::uint32_t u32(std::size_t i) const { return u16(i) << 16 | u16(i + 2); }
  std::uint32_t u32le(std::size_t i) const {
    return static_cast<std::uint32_t>(u8(i)) | static_cast<std::uint32_t>(u8(i + 1)) << 8 |
           static_cast<std::uint32_t>(u8(i + 2)) << 16 | static_cast<std::uint32_t>(u8(i + 3)) << 24;
  }
  void check_size(std::int64_t columns, std::int64_t rows, int components) {
    if (components != 1) fail("holds " + std::to_string(components) + " components; the image is greyscale");
    if (columns != image_.columns || rows != image_.rows)
      fail("is " + std::to_string(columns) + " x " + std::to_string(rows) + " pixels, but the header says " +
           std::to_string(image_.columns) + " x " + std::to_string(image_.rows) + " (Columns, Rows)");
  }

  const std::filesystem::path& file_;
  const EncapsulatedImage& image_;
  std::string_view s_;
  int frame_;
};

}  // namespace

void check_codestreams(const std::filesystem::path& file, const EncapsulatedImage& image,
                       const std::vector<std::string_view>& fragments) {
  const std::string& ts = image.transfer_syntax;
  const bool is_rle = ts == "1.2.840.10008.1.2.5";
  const bool is_j2k = ts == "1.2.840.10008.1.2.4.90" || ts == "1.2.840.10008.1.2.4.91";
  const bool is_ls = ts == "1.2.840.10008.1.2.4.80" || ts == "1.2.840.10008.1.2.4.81";
  if (fragments.empty()) throw InputError(file, kField, "holds no fragments");
  for (const std::string_view f : fragments)
    if (f.empty()) throw InputError(file, kField, "holds an empty fragment");
  // One codestream a frame: a single frame may span fragments (joined), several frames take one each.
  std::vector<std::string> joined;
  std::vector<std::string_view> streams;
  if (image.frame_count == 1 && !is_rle) {
    joined.emplace_back();
    for (const std::string_view f : fragments) joined.back() += f;
    streams.push_back(joined.back());
  } else {
    if (fragments.size() != static_cast<std::size_t>(image.frame_count))
      throw InputError(file, kField,
                       "holds " + std::to_string(fragments.size()) + " fragments for " +
                           std::to_string(image.frame_count) + " frames (SIV reads one fragment a frame)");
    streams = fragments;
  }
  for (std::size_t i = 0; i < streams.size(); ++i) {
    Checker c(file, image, streams[i], static_cast<int>(i));
    if (is_rle) c.rle();
    else if (is_j2k) c.jpeg2000();
    else c.jpeg(is_ls);
  }
}

}  // namespace siv::dicom
