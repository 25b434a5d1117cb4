// The GDCM edge of the DICOM reader: file discovery (DICOMDIR records), headers into plain records, and
// pixel decoding (native and every compressed transfer syntax Debian's GDCM 3.0 decodes: JPEG baseline and
// lossless, JPEG-LS, JPEG 2000, RLE, deflate). GDCM's own messages are switched off; errors become InputError.
#include "io/dicom_files.h"

#include <gdcmDataSet.h>
#include <gdcmFile.h>
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmMediaStorage.h>
#include <gdcmReader.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmStringFilter.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>
#include <gdcmTransferSyntax.h>

#include <Eigen/Geometry>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

#include "core/error.h"
#include "io/dicom_lengths.h"
#include "io/output_transaction.h"

namespace siv::dicom {
namespace {

namespace fs = std::filesystem;

// GDCM prints warnings and errors on std::cerr; SIV reports through its own errors instead.
void quiet_gdcm() {
  static const bool done = [] {
    gdcm::Trace::SetDebug(false);
    gdcm::Trace::SetWarning(false);
    gdcm::Trace::SetError(false);
    return true;
  }();
  (void)done;
}

std::string trim(std::string s) {
  const auto is_pad = [](char c) { return c == ' ' || c == '\0' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && is_pad(s.back())) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && is_pad(s[b])) ++b;
  return s.substr(b);
}

// The text form of an element (GDCM converts binary VRs with the file's byte order); nullopt if absent or
// empty.
std::optional<std::string> text(const gdcm::StringFilter& sf, const gdcm::DataSet& ds, const gdcm::Tag& tag) {
  if (!ds.FindDataElement(tag)) return std::nullopt;
  const gdcm::DataElement& de = ds.GetDataElement(tag);
  if (de.IsEmpty() || !de.GetByteValue()) return std::nullopt;
  std::string s = trim(sf.ToString(de));
  if (s.empty()) return std::nullopt;
  return s;
}

// Splits a multi-valued text at '\' and parses each value as a finite number; nullopt if any part is not.
std::optional<std::vector<double>> numbers(const std::string& s) {
  std::vector<double> out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = std::min(s.find('\\', begin), s.size());
    const std::string part = trim(s.substr(begin, end - begin));
    double v = 0;
    const char* first = part.data();
    const char* last = part.data() + part.size();
    if (first != last && *first == '+') ++first;
    const auto [p, ec] = std::from_chars(first, last, v);
    if (part.empty() || ec != std::errc() || p != last || !std::isfinite(v)) return std::nullopt;
    out.push_back(v);
    if (end == s.size()) break;
    begin = end + 1;
  }
  return out;
}

// A required whole number in [lo, hi]; InputError naming `field` otherwise.
std::int64_t whole_number(const gdcm::StringFilter& sf, const gdcm::DataSet& ds, const gdcm::Tag& tag,
                          const fs::path& file, const char* field, std::int64_t lo, std::int64_t hi,
                          std::optional<std::int64_t> fallback = std::nullopt) {
  const auto t = text(sf, ds, tag);
  if (!t) {
    if (fallback) return *fallback;
    throw InputError(file, field, "is missing");
  }
  const auto v = numbers(*t);
  if (!v || v->size() != 1 || std::floor((*v)[0]) != (*v)[0] || (*v)[0] < static_cast<double>(lo) ||
      (*v)[0] > static_cast<double>(hi))
    throw InputError(file, field,
                     "holds \"" + *t + "\", not a whole number in " + std::to_string(lo) + ".." + std::to_string(hi));
  return static_cast<std::int64_t>((*v)[0]);
}

std::optional<double> one_number(const gdcm::StringFilter& sf, const gdcm::DataSet& ds, const gdcm::Tag& tag,
                                 const fs::path& file, const char* field) {
  const auto t = text(sf, ds, tag);
  if (!t) return std::nullopt;
  const auto v = numbers(*t);
  if (!v || v->empty()) throw InputError(file, field, "holds \"" + *t + "\", not a number");
  return (*v)[0];
}

// The first item of sequence `seq` in `ds`, or nullptr.
const gdcm::DataSet* first_item(const gdcm::DataSet& ds, const gdcm::Tag& seq) {
  if (!ds.FindDataElement(seq)) return nullptr;
  const gdcm::SmartPointer<gdcm::SequenceOfItems> sq = ds.GetDataElement(seq).GetValueAsSQ();
  if (!sq || sq->GetNumberOfItems() < 1) return nullptr;
  return &sq->GetItem(1).GetNestedDataSet();
}

// Reads position, orientation, spacing and rescale of a frame from `ds` (a file's data set, or a functional
// group item); values `ds` lacks are left as they are.
void read_plane(const gdcm::StringFilter& sf, const gdcm::DataSet& ds, const fs::path& file, Frame& f) {
  if (const auto t = text(sf, ds, gdcm::Tag(0x0020, 0x0032))) {
    const auto v = numbers(*t);
    if (v && v->size() == 3) {
      f.position_mm = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
      f.position_error.clear();
    } else {
      f.position_error = "holds \"" + *t + "\", not three numbers x\\y\\z";
    }
  }
  if (const auto t = text(sf, ds, gdcm::Tag(0x0020, 0x0037))) {
    const auto v = numbers(*t);
    if (v && v->size() == 6) {
      f.orientation = std::array<double, 6>{(*v)[0], (*v)[1], (*v)[2], (*v)[3], (*v)[4], (*v)[5]};
      f.orientation_error.clear();
    } else {
      f.orientation_error = "holds \"" + *t + "\", not six numbers (row and column direction)";
    }
  }
  if (const auto t = text(sf, ds, gdcm::Tag(0x0028, 0x0030))) {
    const auto v = numbers(*t);
    if (v && v->size() == 2 && (*v)[0] > 0 && (*v)[1] > 0) {
      f.pixel_spacing_mm = Eigen::Vector2d((*v)[1], (*v)[0]);  // DICOM: row spacing (y) first
      f.pixel_spacing_error.clear();
    } else {
      f.pixel_spacing_error = "holds \"" + *t + "\", not two positive numbers (row\\column spacing)";
    }
  }
  if (const auto s = one_number(sf, ds, gdcm::Tag(0x0028, 0x1053), file, kRescaleSlope)) f.slope = *s;
  if (const auto i = one_number(sf, ds, gdcm::Tag(0x0028, 0x1052), file, kRescaleIntercept)) f.intercept = *i;
}

// Functional groups of enhanced multi-frame images (PS3.3 C.7.6.16): plane position, orientation, pixel
// measures and pixel value transformation, from the shared group then the frame's own.
void read_functional_groups(const gdcm::StringFilter& sf, const gdcm::DataSet& group, const fs::path& file,
                            Frame& f) {
  if (const gdcm::DataSet* d = first_item(group, gdcm::Tag(0x0020, 0x9113))) read_plane(sf, *d, file, f);
  if (const gdcm::DataSet* d = first_item(group, gdcm::Tag(0x0020, 0x9116))) read_plane(sf, *d, file, f);
  if (const gdcm::DataSet* d = first_item(group, gdcm::Tag(0x0028, 0x9110))) read_plane(sf, *d, file, f);
  if (const gdcm::DataSet* d = first_item(group, gdcm::Tag(0x0028, 0x9145))) read_plane(sf, *d, file, f);
}

// GDCM pads native pixel data that the file cuts short, so SIV measures it itself: the first PixelData
// element header in the file's bytes (explicit VR: tag, "OB"/"OW", two zero bytes, 32-bit length;
// implicit: tag, 32-bit length), and the bytes behind it. Only for the native transfer syntaxes.
void check_native_length(const ImageHeader& h, std::uint64_t expected) {
  const bool implicit = h.transfer_syntax == "1.2.840.10008.1.2";
  const bool big = h.transfer_syntax == "1.2.840.10008.1.2.2";
  if (!implicit && !big && h.transfer_syntax != "1.2.840.10008.1.2.1") return;
  std::FILE* f = std::fopen(h.file.c_str(), "rb");
  if (!f) throw IoError(h.file, "cannot open for reading: " + std::string(std::strerror(errno)));
  std::vector<unsigned char> bytes;
  unsigned char chunk[1 << 16];
  for (std::size_t n; (n = std::fread(chunk, 1, sizeof chunk, f)) > 0;) bytes.insert(bytes.end(), chunk, chunk + n);
  std::fclose(f);
  const unsigned char tag_le[4] = {0xe0, 0x7f, 0x10, 0x00}, tag_be[4] = {0x7f, 0xe0, 0x00, 0x10};
  const unsigned char* tag = big ? tag_be : tag_le;
  const std::size_t header = implicit ? 8 : 12;
  for (std::size_t p = 0; p + header <= bytes.size(); ++p) {
    if (std::memcmp(&bytes[p], tag, 4) != 0) continue;
    if (!implicit && !(bytes[p + 4] == 'O' && (bytes[p + 5] == 'W' || bytes[p + 5] == 'B') && bytes[p + 6] == 0 &&
                       bytes[p + 7] == 0))
      continue;
    const unsigned char* l = &bytes[p + header - 4];
    const std::uint64_t declared = big ? (std::uint64_t{l[0]} << 24 | std::uint64_t{l[1]} << 16 | std::uint64_t{l[2]} << 8 | l[3])
                                       : (std::uint64_t{l[3]} << 24 | std::uint64_t{l[2]} << 16 | std::uint64_t{l[1]} << 8 | l[0]);
    const std::uint64_t present = bytes.size() - (p + header);
    if (declared == 0xffffffffu) return;  // undefined length: not native data after all
    if (present < declared || declared < expected)
      throw InputError(h.file, kPixelData,
                       "holds " + std::to_string(std::min(present, declared)) + " bytes, the image needs " +
                           std::to_string(expected) + " (" + std::to_string(h.columns) + " x " +
                           std::to_string(h.rows) + " x " + std::to_string(h.frame_count) + " frames of " +
                           std::to_string(h.bits_allocated) + " bits): the file is truncated");
    return;
  }
  throw InputError(h.file, kPixelData, "is missing");
}

bool read_header_only(gdcm::Reader& reader, const fs::path& file) {
  quiet_gdcm();
  check_element_lengths(file);  // before GDCM allocates what the file declares
  reader.SetFileName(file.c_str());
  return reader.ReadUpToTag(gdcm::Tag(0x7fe0, 0x0010));
}

}  // namespace

bool has_dicom_magic(const fs::path& file) {
  if (file.filename() == "DICOMDIR") return true;
  char head[132];
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) return false;
  const std::size_t n = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  return n == sizeof head && std::memcmp(head + 128, "DICM", 4) == 0;
}

bool is_dicomdir(const fs::path& file) {
  if (file.filename() == "DICOMDIR") return true;
  gdcm::Reader reader;
  if (!read_header_only(reader, file)) return false;
  gdcm::MediaStorage ms;
  ms.SetFromFile(reader.GetFile());
  return ms == gdcm::MediaStorage::MediaStorageDirectoryStorage;
}

std::vector<fs::path> dicomdir_files(const fs::path& dicomdir) {
  quiet_gdcm();
  note_input_file(dicomdir);
  check_element_lengths(dicomdir);
  gdcm::Reader reader;
  reader.SetFileName(dicomdir.c_str());
  if (!reader.Read()) throw InputError(dicomdir, "DICOMDIR", "cannot be parsed as a DICOM directory");
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  gdcm::StringFilter sf;
  sf.SetFile(reader.GetFile());
  const gdcm::Tag records(0x0004, 0x1220);
  if (!ds.FindDataElement(records))
    throw InputError(dicomdir, "DirectoryRecordSequence (0004,1220)", "is missing: the DICOMDIR lists no files");
  const gdcm::SmartPointer<gdcm::SequenceOfItems> sq = ds.GetDataElement(records).GetValueAsSQ();
  std::vector<fs::path> out;
  std::set<fs::path> seen;
  if (!sq) return out;
  for (gdcm::SequenceOfItems::SizeType i = 1; i <= sq->GetNumberOfItems(); ++i) {
    const gdcm::DataSet& record = sq->GetItem(i).GetNestedDataSet();
    const auto id = text(sf, record, gdcm::Tag(0x0004, 0x1500));
    if (!id) continue;
    fs::path relative;
    std::size_t begin = 0;
    while (begin <= id->size()) {
      const std::size_t end = std::min(id->find('\\', begin), id->size());
      const std::string part = trim(id->substr(begin, end - begin));
      if (part.empty() || part == "." || part == ".." || part.find('/') != std::string::npos)
        throw InputError(dicomdir, kReferencedFile, "holds \"" + *id + "\", not a path inside the DICOMDIR's folder");
      relative /= part;
      begin = end + 1;
    }
    const fs::path file = dicomdir.parent_path() / relative;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      throw InputError(dicomdir, kReferencedFile, "names " + file.string() + ", which is not there");
    if (seen.insert(file).second) out.push_back(file);
  }
  return out;
}

std::optional<ImageHeader> read_image_header(const fs::path& file) {
  gdcm::Reader reader;
  const bool magic = has_dicom_magic(file);
  note_input_file(file);
  if (!read_header_only(reader, file)) {
    if (!magic) return std::nullopt;
    throw InputError(file, "header", "is not a readable DICOM data set (GDCM cannot parse it)");
  }
  const gdcm::File& gfile = reader.GetFile();
  const gdcm::DataSet& ds = gfile.GetDataSet();
  gdcm::MediaStorage ms;
  ms.SetFromFile(gfile);
  if (ms == gdcm::MediaStorage::MediaStorageDirectoryStorage) return std::nullopt;
  // An image has Rows and Columns; reports, plans and structure sets do not.
  if (!ds.FindDataElement(gdcm::Tag(0x0028, 0x0010)) && !ds.FindDataElement(gdcm::Tag(0x0028, 0x0011)))
    return std::nullopt;
  gdcm::StringFilter sf;
  sf.SetFile(gfile);

  ImageHeader h;
  h.file = file;
  h.transfer_syntax = gfile.GetHeader().GetDataSetTransferSyntax().GetString()
                          ? gfile.GetHeader().GetDataSetTransferSyntax().GetString()
                          : "";
  h.transfer_syntax = trim(h.transfer_syntax);
  h.series_uid = text(sf, ds, gdcm::Tag(0x0020, 0x000e)).value_or("");
  h.series_number = text(sf, ds, gdcm::Tag(0x0020, 0x0011)).value_or("");
  h.modality = text(sf, ds, gdcm::Tag(0x0008, 0x0060)).value_or("");
  h.description = text(sf, ds, gdcm::Tag(0x0008, 0x103e)).value_or("");
  h.photometric = text(sf, ds, gdcm::Tag(0x0028, 0x0004)).value_or("");
  h.rescale_type = text(sf, ds, gdcm::Tag(0x0028, 0x1054)).value_or("");
  h.units = text(sf, ds, gdcm::Tag(0x0054, 0x1001)).value_or("");
  h.rows = whole_number(sf, ds, gdcm::Tag(0x0028, 0x0010), file, kRows, 1, 65535);
  h.columns = whole_number(sf, ds, gdcm::Tag(0x0028, 0x0011), file, kColumns, 1, 65535);
  h.bits_allocated = static_cast<int>(whole_number(sf, ds, gdcm::Tag(0x0028, 0x0100), file, kBitsAllocated, 1, 64));
  h.bits_stored = static_cast<int>(
      whole_number(sf, ds, gdcm::Tag(0x0028, 0x0101), file, kBitsStored, 1, h.bits_allocated, h.bits_allocated));
  h.high_bit = static_cast<int>(whole_number(sf, ds, gdcm::Tag(0x0028, 0x0102), file, "HighBit (0028,0102)",
                                             h.bits_stored - 1, h.bits_allocated - 1, h.bits_stored - 1));
  h.pixel_representation = static_cast<int>(
      whole_number(sf, ds, gdcm::Tag(0x0028, 0x0103), file, kPixelRepresentation, 0, 1, 0));
  h.samples_per_pixel =
      static_cast<int>(whole_number(sf, ds, gdcm::Tag(0x0028, 0x0002), file, kSamplesPerPixel, 1, 4, 1));
  h.frame_count =
      static_cast<int>(whole_number(sf, ds, gdcm::Tag(0x0028, 0x0008), file, kNumberOfFrames, 1, 1 << 20, 1));
  std::error_code size_ec;
  const std::uintmax_t file_bytes = fs::file_size(file, size_ec);
  if (!size_ec && static_cast<std::uintmax_t>(h.frame_count) > file_bytes)
    throw InputError(file, kNumberOfFrames,
                     "declares " + std::to_string(h.frame_count) + " frames, more than the file's " +
                         std::to_string(file_bytes) + " bytes can hold");
  h.gantry_tilt_deg = one_number(sf, ds, gdcm::Tag(0x0018, 0x1120), file, kGantryTilt);
  h.slice_thickness_mm = one_number(sf, ds, gdcm::Tag(0x0018, 0x0050), file, "SliceThickness (0018,0050)");
  h.spacing_between_slices_mm =
      one_number(sf, ds, gdcm::Tag(0x0018, 0x0088), file, "SpacingBetweenSlices (0018,0088)");

  // The frames: one plane from the data set itself, then the functional groups of enhanced images, then
  // the frame offsets of legacy multi-frame files (RT dose: GridFrameOffsetVector along the normal).
  Frame base;
  base.file = file;
  read_plane(sf, ds, file, base);
  const gdcm::DataSet* shared = first_item(ds, gdcm::Tag(0x5200, 0x9229));
  if (shared) read_functional_groups(sf, *shared, file, base);
  gdcm::SmartPointer<gdcm::SequenceOfItems> per_frame;
  if (ds.FindDataElement(gdcm::Tag(0x5200, 0x9230)))
    per_frame = ds.GetDataElement(gdcm::Tag(0x5200, 0x9230)).GetValueAsSQ();
  if (per_frame && per_frame->GetNumberOfItems() != static_cast<gdcm::SequenceOfItems::SizeType>(h.frame_count))
    throw InputError(file, "PerFrameFunctionalGroupsSequence (5200,9230)",
                     "holds " + std::to_string(per_frame->GetNumberOfItems()) + " items for " +
                         std::to_string(h.frame_count) + " frames");
  std::optional<std::vector<double>> offsets;
  if (!per_frame && h.frame_count > 1) {
    if (const auto t = text(sf, ds, gdcm::Tag(0x3004, 0x000c))) {
      offsets = numbers(*t);
      if (!offsets || offsets->size() != static_cast<std::size_t>(h.frame_count))
        throw InputError(file, "GridFrameOffsetVector (3004,000C)",
                         "holds \"" + t->substr(0, 80) + "\", not " + std::to_string(h.frame_count) + " numbers");
    }
  }
  h.frames.reserve(static_cast<std::size_t>(h.frame_count));
  for (int i = 0; i < h.frame_count; ++i) {
    Frame f = base;
    f.index = i;
    if (per_frame) {
      read_functional_groups(sf, per_frame->GetItem(static_cast<gdcm::SequenceOfItems::SizeType>(i) + 1).GetNestedDataSet(),
                             file, f);
    } else if (h.frame_count > 1) {
      // Legacy multi-frame: frames stacked along the normal from the file's one position.
      double offset = 0;
      if (offsets) {
        offset = (*offsets)[static_cast<std::size_t>(i)];
      } else if (h.spacing_between_slices_mm) {
        offset = i * *h.spacing_between_slices_mm;
      } else if (f.position_mm) {
        f.position_error = "gives one position for " + std::to_string(h.frame_count) +
                           " frames, and neither GridFrameOffsetVector (3004,000C) nor SpacingBetweenSlices "
                           "(0018,0088) places the others";
        f.position_mm.reset();
      }
      if (f.position_mm && f.orientation) {
        const auto& o = *f.orientation;
        const Eigen::Vector3d n = Eigen::Vector3d(o[0], o[1], o[2]).cross(Eigen::Vector3d(o[3], o[4], o[5]));
        if (n.norm() > 0) {
          Eigen::Vector3d p = Eigen::Vector3d::Zero();
          p += f.position_mm.value();
          p += offset * n.normalized();
          f.position_mm.emplace(p);
        }
      }
    }
    h.frames.push_back(std::move(f));
  }
  return h;
}

std::vector<std::byte> decode_pixels(const ImageHeader& h) {
  quiet_gdcm();
  note_input_file(h.file);
  check_element_lengths(h.file);
  gdcm::ImageReader reader;
  reader.SetFileName(h.file.c_str());
  if (!reader.Read())
    throw InputError(h.file, kPixelData,
                     "cannot be read (truncated or malformed; transfer syntax " + h.transfer_syntax + ")");
  const gdcm::Image& image = reader.GetImage();
  const std::uint64_t expected = static_cast<std::uint64_t>(h.rows) * static_cast<std::uint64_t>(h.columns) *
                                 static_cast<std::uint64_t>(h.frame_count) *
                                 static_cast<std::uint64_t>(h.bits_allocated / 8);
  const gdcm::PixelFormat& pf = image.GetPixelFormat();
  if (pf.GetSamplesPerPixel() != 1 || pf.GetBitsAllocated() != h.bits_allocated)
    throw InputError(h.file, kPixelData,
                     "decodes to " + std::to_string(pf.GetSamplesPerPixel()) + " samples of " +
                         std::to_string(pf.GetBitsAllocated()) + " bits, the header declares 1 of " +
                         std::to_string(h.bits_allocated));
  const std::uint64_t length = image.GetBufferLength();
  if (length != expected)
    throw InputError(h.file, kPixelData,
                     "decodes to " + std::to_string(length) + " bytes, the header declares " +
                         std::to_string(expected) + " (" + std::to_string(h.columns) + " x " + std::to_string(h.rows) +
                         " x " + std::to_string(h.frame_count) + " frames of " + std::to_string(h.bits_allocated) +
                         " bits)");
  check_native_length(h, expected);
  std::vector<std::byte> out(length);
  if (!image.GetBuffer(reinterpret_cast<char*>(out.data())))
    throw InputError(h.file, kPixelData,
                     "cannot be decoded (truncated, or a compression GDCM does not decode; transfer syntax " +
                         h.transfer_syntax + ")");
  return out;
}

}  // namespace siv::dicom
