// The GDCM edge of the DICOM reader: file discovery (DICOMDIR records), headers into plain records, and
// pixel decoding (native pixel data read by SIV itself; the compressed transfer syntaxes Debian's GDCM 3.0
// decodes: JPEG baseline and lossless, JPEG-LS, JPEG 2000, RLE). Every file is first walked by
// io/dicom_lengths, and SIV reads the values itself, so that no GDCM code path that asserts on malformed
// input runs: gdcm::StringFilter, gdcm::MediaStorage::SetFromFile and gdcm::ImageReader (whose ImageHelper
// asserts on inconsistent geometry) are not used. GDCM's messages are switched off; errors are InputError.
#include "io/dicom_files.h"

#include <gdcmDataSet.h>
#include <gdcmFile.h>
#include <gdcmImage.h>
#include <gdcmReader.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>
#include <gdcmPhotometricInterpretation.h>
#include <gdcmPixelFormat.h>
#include <gdcmTransferSyntax.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <cstdio>
#include <cstring>
#include <set>

#include "core/error.h"
#include "io/dicom_codestream.h"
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

// The text of a string-valued element (DS, IS, CS, LO, UI, ...), as its bytes, padding trimmed and control
// characters shown as '?'; nullopt if absent or empty. SIV reads the bytes itself: gdcm::StringFilter
// asserts on binary values of a length its VR does not divide.
std::optional<std::string> text(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
  if (!ds.FindDataElement(tag)) return std::nullopt;
  const gdcm::DataElement& de = ds.GetDataElement(tag);
  const gdcm::ByteValue* bv = de.GetByteValue();
  if (de.IsEmpty() || !bv || !bv->GetPointer()) return std::nullopt;
  std::string s(bv->GetPointer(), bv->GetLength());
  s = trim(s);
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  if (s.empty()) return std::nullopt;
  return s;
}

// The first value of an unsigned short element (Rows, BitsAllocated, ...). GDCM has put explicit US/SS
// values in host order; implicit-VR values (no VR) are little endian, UN values in the file's order.
// nullopt if absent or empty; InputError naming `field` for another VR or a length that is not 2k bytes.
std::optional<std::int64_t> us_value(const gdcm::DataSet& ds, const gdcm::Tag& tag, const fs::path& file,
                                     const char* field, bool is_big_endian) {
  if (!ds.FindDataElement(tag)) return std::nullopt;
  const gdcm::DataElement& de = ds.GetDataElement(tag);
  const gdcm::ByteValue* bv = de.GetByteValue();
  if (de.IsEmpty() || !bv || !bv->GetPointer()) return std::nullopt;
  const gdcm::VR vr = de.GetVR();
  if (vr != gdcm::VR::US && vr != gdcm::VR::SS && vr != gdcm::VR::INVALID && vr != gdcm::VR::UN)
    throw InputError(file, field, std::string("has VR ") + gdcm::VR::GetVRString(vr) + ", not US");
  if (bv->GetLength() < 2 || bv->GetLength() % 2 != 0)
    throw InputError(file, field, "holds " + std::to_string(bv->GetLength()) + " bytes, not a US value (2 bytes)");
  const auto* b = reinterpret_cast<const unsigned char*>(bv->GetPointer());
  const bool big = vr == gdcm::VR::UN && is_big_endian;
  return big ? (b[0] << 8 | b[1]) : (b[1] << 8 | b[0]);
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

// A required whole number in [lo, hi] (from text, or a US value when `is_us`); InputError naming `field`
// otherwise.
std::int64_t whole_number(const gdcm::DataSet& ds, const gdcm::Tag& tag, const fs::path& file, const char* field,
                          std::int64_t lo, std::int64_t hi, std::optional<std::int64_t> fallback, bool is_us,
                          bool is_big_endian) {
  std::string shown;
  std::optional<double> v;
  if (is_us) {
    if (const auto u = us_value(ds, tag, file, field, is_big_endian)) {
      v = static_cast<double>(*u);
      shown = std::to_string(*u);
    }
  } else if (const auto t = text(ds, tag)) {
    shown = *t;
    const auto n = numbers(*t);
    v = n && n->size() == 1 ? (*n)[0] : std::numeric_limits<double>::quiet_NaN();
  }
  if (!v) {
    if (fallback) return *fallback;
    throw InputError(file, field, "is missing");
  }
  if (!(std::floor(*v) == *v && *v >= static_cast<double>(lo) && *v <= static_cast<double>(hi)))
    throw InputError(file, field,
                     "holds \"" + shown.substr(0, 64) + "\", not a whole number in " + std::to_string(lo) + ".." +
                         std::to_string(hi));
  return static_cast<std::int64_t>(*v);
}

std::optional<double> one_number(const gdcm::DataSet& ds, const gdcm::Tag& tag, const fs::path& file,
                                 const char* field) {
  const auto t = text(ds, tag);
  if (!t) return std::nullopt;
  const auto v = numbers(*t);
  if (!v || v->empty()) throw InputError(file, field, "holds \"" + t->substr(0, 64) + "\", not a number");
  return (*v)[0];
}

// The sequence `tag` of `ds`, or nullptr if absent or empty. GDCM keeps implicit-VR and UN sequences of
// defined length as bytes and parses them in GetValueAsSQ, asserting on anything but items; the element
// walk has checked such bytes as items when they open with an item tag, so only those are parsed.
gdcm::SmartPointer<gdcm::SequenceOfItems> sequence(const gdcm::DataSet& ds, const gdcm::Tag& tag,
                                                   const fs::path& file, const std::string& field) {
  if (!ds.FindDataElement(tag)) return nullptr;
  const gdcm::DataElement& de = ds.GetDataElement(tag);
  if (de.IsEmpty()) return nullptr;
  if (de.GetSequenceOfFragments()) throw InputError(file, field, "holds pixel data fragments, not items");
  if (const gdcm::ByteValue* bv = de.GetByteValue()) {
    const gdcm::VR vr = de.GetVR();
    const auto* b = reinterpret_cast<const unsigned char*>(bv->GetPointer());
    const bool opens_with_item =
        b && bv->GetLength() >= 8 && b[0] == 0xFE && b[1] == 0xFF && b[2] == 0x00 && b[3] == 0xE0;
    if ((vr != gdcm::VR::INVALID && vr != gdcm::VR::UN) || !opens_with_item)
      throw InputError(file, field, "is not a sequence of items");
  }
  return de.GetValueAsSQ();
}

// The first item of sequence `seq` in `ds`, or nullptr.
const gdcm::DataSet* first_item(const gdcm::DataSet& ds, const gdcm::Tag& seq, const fs::path& file) {
  char field[32];
  std::snprintf(field, sizeof field, "(%04X,%04X)", seq.GetGroup(), seq.GetElement());
  const gdcm::SmartPointer<gdcm::SequenceOfItems> sq = sequence(ds, seq, file, field);
  if (!sq || sq->GetNumberOfItems() < 1) return nullptr;
  return &sq->GetItem(1).GetNestedDataSet();
}

// Reads position, orientation, spacing and rescale of a frame from `ds` (a file's data set, or a functional
// group item); values `ds` lacks are left as they are.
void read_plane(const gdcm::DataSet& ds, const fs::path& file, Frame& f) {
  if (const auto t = text(ds, gdcm::Tag(0x0020, 0x0032))) {
    const auto v = numbers(*t);
    if (v && v->size() == 3) {
      f.position_mm = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
      f.position_error.clear();
    } else {
      f.position_error = "holds \"" + t->substr(0, 64) + "\", not three numbers x\\y\\z";
    }
  }
  if (const auto t = text(ds, gdcm::Tag(0x0020, 0x0037))) {
    const auto v = numbers(*t);
    if (v && v->size() == 6) {
      f.orientation = std::array<double, 6>{(*v)[0], (*v)[1], (*v)[2], (*v)[3], (*v)[4], (*v)[5]};
      f.orientation_error.clear();
    } else {
      f.orientation_error = "holds \"" + t->substr(0, 64) + "\", not six numbers (row and column direction)";
    }
  }
  if (const auto t = text(ds, gdcm::Tag(0x0028, 0x0030))) {
    const auto v = numbers(*t);
    if (v && v->size() == 2 && (*v)[0] > 0 && (*v)[1] > 0) {
      f.pixel_spacing_mm = Eigen::Vector2d((*v)[1], (*v)[0]);  // DICOM: row spacing (y) first
      f.pixel_spacing_error.clear();
    } else {
      f.pixel_spacing_error = "holds \"" + t->substr(0, 64) + "\", not two positive numbers (row\\column spacing)";
    }
  }
  if (const auto s = one_number(ds, gdcm::Tag(0x0028, 0x1053), file, kRescaleSlope)) f.slope = *s;
  if (const auto i = one_number(ds, gdcm::Tag(0x0028, 0x1052), file, kRescaleIntercept)) f.intercept = *i;
}

// Functional groups of enhanced multi-frame images (PS3.3 C.7.6.16): plane position, orientation, pixel
// measures and pixel value transformation, from the shared group then the frame's own.
void read_functional_groups(const gdcm::DataSet& group, const fs::path& file, Frame& f) {
  for (const gdcm::Tag& tag : {gdcm::Tag(0x0020, 0x9113), gdcm::Tag(0x0020, 0x9116), gdcm::Tag(0x0028, 0x9110),
                              gdcm::Tag(0x0028, 0x9145)})
    if (const gdcm::DataSet* d = first_item(group, tag, file)) read_plane(*d, file, f);
}

bool read_header_only(gdcm::Reader& reader, const fs::path& file) {
  quiet_gdcm();
  check_element_lengths(file);  // before GDCM allocates what the file declares, or asserts on it
  reader.SetFileName(file.c_str());
  return reader.ReadUpToTag(gdcm::Tag(0x7fe0, 0x0010));
}

// Whether the parsed file is a DICOMDIR: its media storage SOP class (0002,0002), else (0008,0016).
bool is_directory_storage(const gdcm::File& file) {
  const auto uid = text(file.GetHeader(), gdcm::Tag(0x0002, 0x0002));
  const auto sop = text(file.GetDataSet(), gdcm::Tag(0x0008, 0x0016));
  constexpr const char* kDirectory = "1.2.840.10008.1.3.10";
  return (uid && *uid == kDirectory) || (!uid && sop && *sop == kDirectory);
}

bool is_big_endian(const std::string& transfer_syntax) { return transfer_syntax == "1.2.840.10008.1.2.2"; }

bool is_native(const std::string& transfer_syntax) {
  return transfer_syntax == "1.2.840.10008.1.2" || transfer_syntax == "1.2.840.10008.1.2.1" ||
         is_big_endian(transfer_syntax);
}

std::string pixel_shape(const ImageHeader& h) {
  return std::to_string(h.columns) + " x " + std::to_string(h.rows) + " x " + std::to_string(h.frame_count) +
         " frames of " + std::to_string(h.bits_allocated) + " bits";
}

// Native pixel data, read from the file where the element walk found it: `expected` bytes, host order.
std::vector<std::byte> read_native_pixels(const ImageHeader& h, const ElementWalk& walk, std::uint64_t expected) {
  if (!walk.has_pixel_data) throw InputError(h.file, kPixelData, "is missing");
  if (walk.is_encapsulated)
    throw InputError(h.file, kPixelData,
                     "is encapsulated (undefined length), but the transfer syntax " + h.transfer_syntax +
                         " is native");
  if (walk.pixel_length < expected)
    throw InputError(h.file, kPixelData,
                     "holds " + std::to_string(walk.pixel_length) + " bytes, the image needs " +
                         std::to_string(expected) + " (" + pixel_shape(h) + "): the file is truncated");
  std::vector<std::byte> out(expected);
  std::ifstream in(h.file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(walk.pixel_offset));
  in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(expected));
  if (!in || static_cast<std::uint64_t>(in.gcount()) != expected) throw IoError(h.file, "read failed");
  const std::size_t width = static_cast<std::size_t>(h.bits_allocated / 8);
  if (is_big_endian(h.transfer_syntax) && width > 1)
    for (std::size_t i = 0; i + width <= out.size(); i += width) std::reverse(&out[i], &out[i] + width);
  return out;
}

// Encapsulated pixel data decoded by GDCM's codecs, given the image description SIV read (a gdcm::Image
// set up by hand, so that gdcm::ImageReader's interpretation of the rest of the header never runs).
std::vector<std::byte> decode_encapsulated(const ImageHeader& h, const ElementWalk& walk, std::uint64_t expected) {
  if (!walk.has_pixel_data) throw InputError(h.file, kPixelData, "is missing");
  if (!walk.is_encapsulated)
    throw InputError(h.file, kPixelData,
                     "has a defined length, but the transfer syntax " + h.transfer_syntax + " is encapsulated");
  gdcm::Reader reader;
  reader.SetFileName(h.file.c_str());
  if (!reader.Read())
    throw InputError(h.file, kPixelData,
                     "cannot be read (truncated or malformed; transfer syntax " + h.transfer_syntax + ")");
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  const gdcm::Tag pixel_tag(0x7fe0, 0x0010);
  if (!ds.FindDataElement(pixel_tag) || !ds.GetDataElement(pixel_tag).GetSequenceOfFragments())
    throw InputError(h.file, kPixelData, "holds no fragments");
  const gdcm::SequenceOfFragments* fragments = ds.GetDataElement(pixel_tag).GetSequenceOfFragments();
  std::vector<std::string_view> bytes;
  for (unsigned int i = 0; i < fragments->GetNumberOfFragments(); ++i) {
    const gdcm::ByteValue* bv = fragments->GetFragment(i).GetByteValue();
    if (bv && bv->GetPointer()) bytes.emplace_back(bv->GetPointer(), static_cast<std::size_t>(bv->GetLength()));
    else bytes.emplace_back();
  }
  EncapsulatedImage described;
  described.transfer_syntax = h.transfer_syntax;
  described.columns = h.columns;
  described.rows = h.rows;
  described.bits_allocated = h.bits_allocated;
  described.bits_stored = h.bits_stored;
  described.frame_count = h.frame_count;
  check_codestreams(h.file, described, bytes);  // GDCM's codecs trust the stream over the header
  gdcm::Image image;
  image.SetNumberOfDimensions(h.frame_count > 1 ? 3 : 2);
  image.SetDimension(0, static_cast<unsigned int>(h.columns));
  image.SetDimension(1, static_cast<unsigned int>(h.rows));
  if (h.frame_count > 1) image.SetDimension(2, static_cast<unsigned int>(h.frame_count));
  image.SetPixelFormat(gdcm::PixelFormat(1, static_cast<unsigned short>(h.bits_allocated),
                                         static_cast<unsigned short>(h.bits_stored),
                                         static_cast<unsigned short>(h.high_bit),
                                         static_cast<unsigned short>(h.pixel_representation)));
  image.SetPhotometricInterpretation(h.photometric == "MONOCHROME1" ? gdcm::PhotometricInterpretation::MONOCHROME1
                                                                    : gdcm::PhotometricInterpretation::MONOCHROME2);
  image.SetTransferSyntax(gdcm::TransferSyntax::GetTSType(h.transfer_syntax.c_str()));
  image.SetDataElement(ds.GetDataElement(pixel_tag));
  const std::uint64_t length = image.GetBufferLength();
  if (length != expected)
    throw InputError(h.file, kPixelData,
                     "decodes to " + std::to_string(length) + " bytes, the header declares " +
                         std::to_string(expected) + " (" + pixel_shape(h) + ")");
  std::vector<std::byte> out(length);
  if (!image.GetBuffer(reinterpret_cast<char*>(out.data())))
    throw InputError(h.file, kPixelData,
                     "cannot be decoded (truncated, or a compression GDCM does not decode; transfer syntax " +
                         h.transfer_syntax + ")");
  const gdcm::PixelFormat& pf = image.GetPixelFormat();
  if (pf.GetSamplesPerPixel() != 1 || pf.GetBitsAllocated() != h.bits_allocated)
    throw InputError(h.file, kPixelData,
                     "decodes to " + std::to_string(pf.GetSamplesPerPixel()) + " samples of " +
                         std::to_string(pf.GetBitsAllocated()) + " bits, the header declares 1 of " +
                         std::to_string(h.bits_allocated));
  return out;
}

}  // namespace

bool has_dicom_magic(const fs::path& file) {
  return file.filename() == "DICOMDIR" || has_part10_preamble(file);
}

bool is_dicomdir(const fs::path& file) {
  if (file.filename() == "DICOMDIR") return true;
  if (!has_part10_preamble(file)) return false;
  gdcm::Reader reader;
  if (!read_header_only(reader, file)) return false;
  return is_directory_storage(reader.GetFile());
}

std::vector<fs::path> dicomdir_files(const fs::path& dicomdir) {
  quiet_gdcm();
  note_input_file(dicomdir);
  check_element_lengths(dicomdir);
  gdcm::Reader reader;
  reader.SetFileName(dicomdir.c_str());
  if (!reader.Read()) throw InputError(dicomdir, "DICOMDIR", "cannot be parsed as a DICOM directory");
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  const gdcm::Tag records(0x0004, 0x1220);
  const std::string records_field = "DirectoryRecordSequence (0004,1220)";
  if (!ds.FindDataElement(records))
    throw InputError(dicomdir, records_field, "is missing: the DICOMDIR lists no files");
  const gdcm::SmartPointer<gdcm::SequenceOfItems> sq = sequence(ds, records, dicomdir, records_field);
  std::vector<fs::path> out;
  std::set<fs::path> seen;
  if (!sq) return out;
  for (gdcm::SequenceOfItems::SizeType i = 1; i <= sq->GetNumberOfItems(); ++i) {
    const gdcm::DataSet& record = sq->GetItem(i).GetNestedDataSet();
    const auto id = text(record, gdcm::Tag(0x0004, 0x1500));
    if (!id) continue;
    fs::path relative;
    std::size_t begin = 0;
    while (begin <= id->size()) {
      const std::size_t end = std::min(id->find('\\', begin), id->size());
      const std::string part = trim(id->substr(begin, end - begin));
      if (part.empty() || part == "." || part == ".." || part.find('/') != std::string::npos)
        throw InputError(dicomdir, kReferencedFile,
                         "holds \"" + id->substr(0, 64) + "\", not a path inside the DICOMDIR's folder");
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
  // Files without the Part 10 preamble are not DICOM to SIV (GDCM's guessing readers assert on them).
  if (!has_part10_preamble(file)) return std::nullopt;
  gdcm::Reader reader;
  note_input_file(file);
  if (!read_header_only(reader, file))
    throw InputError(file, "header", "is not a readable DICOM data set (GDCM cannot parse it)");
  const gdcm::File& gfile = reader.GetFile();
  const gdcm::DataSet& ds = gfile.GetDataSet();
  if (is_directory_storage(gfile)) return std::nullopt;
  // An image has Rows and Columns; reports, plans and structure sets do not.
  if (!ds.FindDataElement(gdcm::Tag(0x0028, 0x0010)) && !ds.FindDataElement(gdcm::Tag(0x0028, 0x0011)))
    return std::nullopt;

  ImageHeader h;
  h.file = file;
  h.transfer_syntax = text(gfile.GetHeader(), gdcm::Tag(0x0002, 0x0010)).value_or("");
  const bool big = is_big_endian(h.transfer_syntax);
  h.series_uid = text(ds, gdcm::Tag(0x0020, 0x000e)).value_or("");
  h.series_number = text(ds, gdcm::Tag(0x0020, 0x0011)).value_or("");
  h.modality = text(ds, gdcm::Tag(0x0008, 0x0060)).value_or("");
  h.description = text(ds, gdcm::Tag(0x0008, 0x103e)).value_or("");
  h.photometric = text(ds, gdcm::Tag(0x0028, 0x0004)).value_or("");
  h.rescale_type = text(ds, gdcm::Tag(0x0028, 0x1054)).value_or("");
  h.units = text(ds, gdcm::Tag(0x0054, 0x1001)).value_or("");
  const auto us = [&](std::uint16_t element, const char* field, std::int64_t lo, std::int64_t hi,
                      std::optional<std::int64_t> fallback = std::nullopt) {
    return whole_number(ds, gdcm::Tag(0x0028, element), file, field, lo, hi, fallback, true, big);
  };
  h.rows = us(0x0010, kRows, 1, 65535);
  h.columns = us(0x0011, kColumns, 1, 65535);
  h.bits_allocated = static_cast<int>(us(0x0100, kBitsAllocated, 1, 64));
  h.bits_stored = static_cast<int>(us(0x0101, kBitsStored, 1, h.bits_allocated, h.bits_allocated));
  h.high_bit = static_cast<int>(us(0x0102, "HighBit (0028,0102)", h.bits_stored - 1, h.bits_allocated - 1,
                                   h.bits_stored - 1));
  h.pixel_representation = static_cast<int>(us(0x0103, kPixelRepresentation, 0, 1, 0));
  h.samples_per_pixel = static_cast<int>(us(0x0002, kSamplesPerPixel, 1, 4, 1));
  h.frame_count = static_cast<int>(
      whole_number(ds, gdcm::Tag(0x0028, 0x0008), file, kNumberOfFrames, 1, 1 << 20, 1, false, big));
  std::error_code size_ec;
  const std::uintmax_t file_bytes = fs::file_size(file, size_ec);
  if (!size_ec && static_cast<std::uintmax_t>(h.frame_count) > file_bytes)
    throw InputError(file, kNumberOfFrames,
                     "declares " + std::to_string(h.frame_count) + " frames, more than the file's " +
                         std::to_string(file_bytes) + " bytes can hold");
  h.gantry_tilt_deg = one_number(ds, gdcm::Tag(0x0018, 0x1120), file, kGantryTilt);
  h.slice_thickness_mm = one_number(ds, gdcm::Tag(0x0018, 0x0050), file, "SliceThickness (0018,0050)");
  h.spacing_between_slices_mm = one_number(ds, gdcm::Tag(0x0018, 0x0088), file, "SpacingBetweenSlices (0018,0088)");

  // The frames: one plane from the data set itself, then the functional groups of enhanced images, then
  // the frame offsets of legacy multi-frame files (RT dose: GridFrameOffsetVector along the normal).
  Frame base;
  base.file = file;
  read_plane(ds, file, base);
  const gdcm::DataSet* shared = first_item(ds, gdcm::Tag(0x5200, 0x9229), file);
  if (shared) read_functional_groups(*shared, file, base);
  const std::string per_frame_field = "PerFrameFunctionalGroupsSequence (5200,9230)";
  const gdcm::SmartPointer<gdcm::SequenceOfItems> per_frame =
      sequence(ds, gdcm::Tag(0x5200, 0x9230), file, per_frame_field);
  if (per_frame && per_frame->GetNumberOfItems() != static_cast<gdcm::SequenceOfItems::SizeType>(h.frame_count))
    throw InputError(file, per_frame_field,
                     "holds " + std::to_string(per_frame->GetNumberOfItems()) + " items for " +
                         std::to_string(h.frame_count) + " frames");
  std::optional<std::vector<double>> offsets;
  if (!per_frame && h.frame_count > 1) {
    if (const auto t = text(ds, gdcm::Tag(0x3004, 0x000c))) {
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
      read_functional_groups(
          per_frame->GetItem(static_cast<gdcm::SequenceOfItems::SizeType>(i) + 1).GetNestedDataSet(), file, f);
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
  const ElementWalk walk = check_element_lengths(h.file);
  const std::uint64_t expected = static_cast<std::uint64_t>(h.rows) * static_cast<std::uint64_t>(h.columns) *
                                 static_cast<std::uint64_t>(h.frame_count) *
                                 static_cast<std::uint64_t>(h.bits_allocated / 8);
  if (is_native(h.transfer_syntax)) return read_native_pixels(h, walk, expected);
  return decode_encapsulated(h, walk, expected);
}

}  // namespace siv::dicom
