// NIfTI-1 reading and writing: .nii, .nii.gz and the .hdr/.img pair (.img.gz too), either byte order.
// Implements the NIfTI-1 header as specified in nifti1.h (NIfTI Data Format Working Group, 2004): field
// layout, datatype codes, scl_slope/scl_inter, and the three ways of placing voxels (sform, qform, pixdim).
#include "io/nifti.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/SVD>

#include "core/byte_order.h"
#include "core/error.h"
#include "io/compression.h"
#include "io/file_io.h"
#include "io/output_transaction.h"
#include "io/text_fields.h"

namespace siv {
namespace {

// Byte offsets of the fields of nifti_1_header that SIV uses (nifti1.h)
constexpr std::size_t kHeaderSize = 348;        // sizeof_hdr
constexpr std::size_t kSingleFileOffset = 352;  // header + the 4-byte extension flag of a .nii
constexpr std::size_t kAtSizeofHdr = 0;
constexpr std::size_t kAtRegular = 38;
constexpr std::size_t kAtDim = 40;  // short[8]
constexpr std::size_t kAtDatatype = 70;
constexpr std::size_t kAtBitpix = 72;
constexpr std::size_t kAtPixdim = 76;  // float[8]
constexpr std::size_t kAtVoxOffset = 108;
constexpr std::size_t kAtSclSlope = 112;
constexpr std::size_t kAtSclInter = 116;
constexpr std::size_t kAtXyztUnits = 123;
constexpr std::size_t kAtDescrip = 148;  // char[80]
constexpr std::size_t kDescripSize = 80;
constexpr std::size_t kAtQformCode = 252;
constexpr std::size_t kAtSformCode = 254;
constexpr std::size_t kAtQuatern = 256;  // quatern_b, quatern_c, quatern_d
constexpr std::size_t kAtQoffset = 268;  // qoffset_x, qoffset_y, qoffset_z
constexpr std::size_t kAtSrow = 280;     // srow_x[4], srow_y[4], srow_z[4]
constexpr std::size_t kAtMagic = 344;
constexpr std::string_view kMagicSingle{"n+1\0", 4};  // voxels in the same file, at vox_offset
constexpr std::string_view kMagicPair{"ni1\0", 4};    // voxels in a separate .img file
constexpr std::int16_t kXformScannerAnat = 1;
constexpr char kUnitsMillimetre = 2;  // NIFTI_UNITS_MM in xyzt_units
constexpr int kUnitsMetre = 1, kUnitsMicron = 3;
constexpr std::uint64_t kMaxDeflateRatio = 1032;  // deflate never expands more (zlib FAQ / RFC 1951 limits)

// Datatype codes (nifti1.h, DT_*), with the ScalarType each maps to, if any
struct DatatypeRow {
  std::int16_t code;
  std::optional<ScalarType> type;
  const char* name;
};
constexpr DatatypeRow kDatatypes[] = {
    {2, ScalarType::U8, "uint8"},       {256, ScalarType::I8, "int8"},    {4, ScalarType::I16, "int16"},
    {512, ScalarType::U16, "uint16"},   {8, ScalarType::I32, "int32"},    {768, ScalarType::U32, "uint32"},
    {16, ScalarType::F32, "float32"},   {64, ScalarType::F64, "float64"}, {1, std::nullopt, "binary"},
    {32, std::nullopt, "complex64"},    {128, std::nullopt, "rgb24"},     {1024, std::nullopt, "int64"},
    {1280, std::nullopt, "uint64"},     {1536, std::nullopt, "float128"}, {1792, std::nullopt, "complex128"},
    {2048, std::nullopt, "complex256"}, {2304, std::nullopt, "rgba32"},
};

std::int16_t datatype_code(ScalarType type) {
  for (const DatatypeRow& row : kDatatypes)
    if (row.type == type) return row.code;
  throw Error("NIfTI: no datatype code for " + std::string(long_name(type)));
}

// The header fields SIV uses, in host byte order
struct NiftiHeader {
  ByteOrder order = ByteOrder::Little;  // of the header and of the voxels
  bool is_pair = false;                 // magic "ni1": voxels in a separate .img file
  std::array<std::int16_t, 8> dim{};
  std::int16_t datatype = 0, bitpix = 0;
  std::array<float, 8> pixdim{};
  float vox_offset = 0, scl_slope = 0, scl_inter = 0;
  std::int16_t qform_code = 0, sform_code = 0;
  std::array<float, 3> quatern{};  // b, c, d
  std::array<float, 3> qoffset{};  // mm, RAS
  std::array<std::array<float, 4>, 3> srow{};
  std::string descrip;
  double mm_per_unit = 1;  // xyzt_units: metres and micrometres are converted, anything else taken as mm
  // Derived while parsing
  Size3 size;
  ScalarType type = ScalarType::U8;
  std::uint64_t data_offset = 0;  // vox_offset as a byte count
};

// Reads the fields of a raw header in its byte order
class HeaderReader {
 public:
  HeaderReader(std::span<const std::byte> bytes, ByteOrder order) : bytes_(bytes), order_(order) {}
  template <class T>
  T get(std::size_t at) const {
    std::array<std::byte, sizeof(T)> b;
    std::memcpy(b.data(), bytes_.data() + at, sizeof(T));
    if (order_ != kHostByteOrder) std::reverse(b.begin(), b.end());
    T v;
    std::memcpy(&v, b.data(), sizeof(T));
    return v;
  }

 private:
  std::span<const std::byte> bytes_;
  ByteOrder order_;
};

// Writes the fields of a raw header, little-endian
class HeaderWriter {
 public:
  explicit HeaderWriter(std::span<std::byte> bytes) : bytes_(bytes) {}
  template <class T>
  void put(std::size_t at, T v) {
    std::array<std::byte, sizeof(T)> b;
    std::memcpy(b.data(), &v, sizeof(T));
    if (kHostByteOrder != ByteOrder::Little) std::reverse(b.begin(), b.end());
    std::memcpy(bytes_.data() + at, b.data(), sizeof(T));
  }
  void put_text(std::size_t at, std::string_view text, std::size_t capacity) {
    std::memcpy(bytes_.data() + at, text.data(), std::min(text.size(), capacity));
  }

 private:
  std::span<std::byte> bytes_;
};

// Shows raw header characters safely in a message: "n+1\0" style
std::string escaped(std::string_view raw) {
  std::string out;
  for (const char ch : raw) {
    const auto u = static_cast<unsigned char>(ch);
    if (u == 0) {
      out += "\\0";
    } else if (u >= 32 && u < 127 && ch != '"' && ch != '\\') {
      out += ch;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    }
  }
  return out;
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Parse and check the 348 header bytes
NiftiHeader parse_header(std::span<const std::byte> raw, const std::filesystem::path& file) {
  NiftiHeader h;

  // Byte order: sizeof_hdr reads 348 in the header's own order
  const std::int32_t size_le = HeaderReader(raw, ByteOrder::Little).get<std::int32_t>(kAtSizeofHdr);
  const std::int32_t size_be = HeaderReader(raw, ByteOrder::Big).get<std::int32_t>(kAtSizeofHdr);
  if (size_le == static_cast<std::int32_t>(kHeaderSize)) {
    h.order = ByteOrder::Little;
  } else if (size_be == static_cast<std::int32_t>(kHeaderSize)) {
    h.order = ByteOrder::Big;
  } else if (size_le == 540 || size_be == 540) {
    throw InputError(file, "sizeof_hdr", "sizeof_hdr is 540: this is a NIfTI-2 file; SIV reads NIfTI-1 only");
  } else {
    throw InputError(file, "sizeof_hdr",
                     "sizeof_hdr is " + std::to_string(size_le) + " (" + std::to_string(size_be) +
                         " read big-endian); a NIfTI-1 header has 348: not a NIfTI-1 file");
  }
  const HeaderReader r(raw, h.order);

  // magic: single file or .hdr/.img pair
  const std::string_view magic(reinterpret_cast<const char*>(raw.data()) + kAtMagic, 4);
  if (magic == kMagicSingle) {
    h.is_pair = false;
  } else if (magic == kMagicPair) {
    h.is_pair = true;
  } else {
    const bool blank = magic == std::string_view("\0\0\0\0", 4);
    throw InputError(file, "magic",
                     "magic is \"" + escaped(magic) +
                         "\", expected \"n+1\\0\" (.nii) or \"ni1\\0\" (.hdr/.img)" +
                         (blank ? "; this looks like an Analyze 7.5 header, which SIV does not read" : ""));
  }

  // dim: a 2-D or 3-D image (extra dimensions of extent 1 are allowed)
  for (std::size_t i = 0; i < 8; ++i) h.dim[i] = r.get<std::int16_t>(kAtDim + 2 * i);
  const int ndim = h.dim[0];
  if (ndim < 2 || ndim > 5)
    throw InputError(
        file, "dim",
        "dim[0] is " + std::to_string(ndim) +
            "; SIV reads 2-D and 3-D images (dim[0] 2 or 3, or 4 and 5 with extra extents of 1)");
  for (int i = 1; i <= std::min(ndim, 3); ++i)
    if (h.dim[static_cast<std::size_t>(i)] < 1)
      throw InputError(file, "dim",
                       "dim[" + std::to_string(i) + "] is " +
                           std::to_string(h.dim[static_cast<std::size_t>(i)]) +
                           "; every axis needs at least one sample");
  for (int i = 4; i <= ndim; ++i)
    if (h.dim[static_cast<std::size_t>(i)] != 1)
      throw InputError(file, "dim",
                       "dim[" + std::to_string(i) + "] is " +
                           std::to_string(h.dim[static_cast<std::size_t>(i)]) +
                           "; SIV reads a single 3-D volume, not a time series or vector image");
  h.size = {h.dim[1], h.dim[2], ndim == 2 ? 1 : h.dim[3]};

  // datatype and bitpix
  h.datatype = r.get<std::int16_t>(kAtDatatype);
  h.bitpix = r.get<std::int16_t>(kAtBitpix);
  const DatatypeRow* row = nullptr;
  for (const DatatypeRow& d : kDatatypes)
    if (d.code == h.datatype) row = &d;
  if (!row || !row->type)
    throw InputError(
        file, "datatype",
        "datatype " + std::to_string(h.datatype) + (row ? std::string(" (") + row->name + ")" : "") +
            " is not supported; SIV reads uint8 (2), int8 (256), int16 (4), uint16 (512), int32 (8), "
            "uint32 (768), float32 (16) and float64 (64)");
  h.type = *row->type;
  const int bits = static_cast<int>(8 * scalar_size(h.type));
  if (h.bitpix != bits)
    throw InputError(file, "bitpix",
                     "bitpix is " + std::to_string(h.bitpix) + ", but datatype " +
                         std::to_string(h.datatype) + " (" + row->name + ") has " + std::to_string(bits) +
                         " bits per sample");

  // vox_offset: a whole byte count; in a .nii at least 352
  h.vox_offset = r.get<float>(kAtVoxOffset);
  const double off = h.vox_offset;
  if (!std::isfinite(off) || off < 0 || off != std::floor(off) || off > 0x1p52)
    throw InputError(file, "vox_offset",
                     "vox_offset is " + number_text(off) + "; it must be a whole, non-negative byte count");
  if (!h.is_pair && off < static_cast<double>(kSingleFileOffset))
    throw InputError(
        file, "vox_offset",
        "vox_offset is " + number_text(off) + "; a single-file NIfTI keeps its voxels at byte 352 or later");
  h.data_offset = static_cast<std::uint64_t>(off);

  // Scaling, spacing and placement
  for (std::size_t i = 0; i < 8; ++i) h.pixdim[i] = r.get<float>(kAtPixdim + 4 * i);
  h.scl_slope = r.get<float>(kAtSclSlope);
  h.scl_inter = r.get<float>(kAtSclInter);
  h.qform_code = r.get<std::int16_t>(kAtQformCode);
  h.sform_code = r.get<std::int16_t>(kAtSformCode);
  for (std::size_t i = 0; i < 3; ++i) {
    h.quatern[i] = r.get<float>(kAtQuatern + 4 * i);
    h.qoffset[i] = r.get<float>(kAtQoffset + 4 * i);
    for (std::size_t j = 0; j < 4; ++j) h.srow[i][j] = r.get<float>(kAtSrow + 16 * i + 4 * j);
  }
  const char* descrip = reinterpret_cast<const char*>(raw.data()) + kAtDescrip;
  h.descrip.assign(descrip, std::find(descrip, descrip + kDescripSize, '\0'));
  const int space_unit = static_cast<int>(std::to_integer<unsigned>(raw[kAtXyztUnits]) & 0x07u);
  h.mm_per_unit = space_unit == kUnitsMetre ? 1000.0 : space_unit == kUnitsMicron ? 0.001 : 1.0;
  return h;
}

// Geometry: sform, else qform, else pixdim alone (nifti1.h "methods" 3, 2 and 1). NIfTI's world is RAS,
// SIV's is LPS: world_LPS = diag(-1, -1, 1) * world_RAS.
void set_geometry(Volume& v, const NiftiHeader& h, const std::filesystem::path& file) {
  const Eigen::Matrix3d lps_from_ras = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  if (h.sform_code > 0) {
    Eigen::Matrix3d axes;
    Eigen::Vector3d origin;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c)
        axes(r, c) = h.srow[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
      origin[r] = h.srow[static_cast<std::size_t>(r)][3];
    }
    set_geometry_from_axes(v, h.mm_per_unit * lps_from_ras * axes, h.mm_per_unit * lps_from_ras * origin,
                           file, "srow_x");
    return;
  }

  // pixdim[1..3] (a 2-D image may leave pixdim[3] unset: taken as 1)
  Eigen::Vector3d spacing;
  for (int i = 1; i <= 3; ++i) {
    const double d = h.pixdim[static_cast<std::size_t>(i)];
    if (i == 3 && h.dim[0] == 2 && !(d > 0 && std::isfinite(d))) {
      spacing[2] = 1;
      continue;
    }
    if (!(d > 0) || !std::isfinite(d))
      throw InputError(file, "pixdim",
                       "pixdim[" + std::to_string(i) + "] is " + number_text(d) +
                           "; voxel spacing must be a positive number (mm)");
    spacing[i - 1] = d;
  }

  if (h.qform_code > 0) {
    for (std::size_t i = 0; i < 3; ++i) {
      if (!std::isfinite(h.quatern[i]))
        throw InputError(file, "qform", std::string("quatern_") + "bcd"[i] + " is not a finite number");
      if (!std::isfinite(h.qoffset[i]))
        throw InputError(file, "qform", std::string("qoffset_") + "xyz"[i] + " is not a finite number");
    }
    // The rotation from the quaternion (b, c, d), a = sqrt(1 - b² - c² - d²), as nifti_quatern_to_mat44
    double b = h.quatern[0], c = h.quatern[1], d = h.quatern[2];
    double a = 1.0 - (b * b + c * c + d * d);
    if (a < 1e-7) {  // a 180° rotation: normalise (b, c, d)
      const double n = std::sqrt(b * b + c * c + d * d);
      b /= n;
      c /= n;
      d /= n;
      a = 0;
    } else {
      a = std::sqrt(a);
    }
    Eigen::Matrix3d rot;
    rot << a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c),  //
        2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b),     //
        2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b;
    const double qfac = h.pixdim[0] < 0 ? -1.0 : 1.0;  // 0 counts as 1
    Eigen::Matrix3d axes = rot * spacing.asDiagonal();
    axes.col(2) *= qfac;
    const Eigen::Vector3d origin(h.qoffset[0], h.qoffset[1], h.qoffset[2]);
    set_geometry_from_axes(v, h.mm_per_unit * lps_from_ras * axes, h.mm_per_unit * lps_from_ras * origin,
                           file, "qform");
    return;
  }

  v.spacing_mm = h.mm_per_unit * spacing;
  v.direction = Eigen::Matrix3d::Identity();
  v.origin_mm = Eigen::Vector3d::Zero();
}

// The sample unit our writer records in descrip as "unit=XYZ"; empty if absent
std::string unit_from_descrip(const std::string& descrip) {
  const std::size_t at = descrip.find("unit=");
  if (at == std::string::npos) return "";
  const std::size_t begin = at + 5;
  std::size_t end = begin;
  while (end < descrip.size() && !std::isspace(static_cast<unsigned char>(descrip[end])) &&
         descrip[end] != ';' && descrip[end] != ',')
    ++end;
  return descrip.substr(begin, end - begin);
}

// scl_slope/scl_inter: whether they change the samples (slope 0, NaN or infinite means "no scaling")
bool has_scaling(const NiftiHeader& h, double& slope, double& inter) {
  slope = h.scl_slope;
  inter = std::isfinite(h.scl_inter) ? h.scl_inter : 0.0;
  if (!std::isfinite(slope) || slope == 0) return false;
  return !(slope == 1 && inter == 0);
}

ScalarType scaled_type(ScalarType source) {
  return source == ScalarType::F64 || source == ScalarType::I32 || source == ScalarType::U32
             ? ScalarType::F64
             : ScalarType::F32;
}

template <class Out, class In>
Array3<Out> scaled(const Array3<In>& in, double slope, double inter) {
  Array3<Out> out(in.size());
  const auto src = in.data();
  const auto dst = out.data();
  for (std::size_t i = 0; i < src.size(); ++i)
    dst[i] = static_cast<Out>(static_cast<double>(src[i]) * slope + inter);
  return out;
}

// Names: the partner of one half of a .hdr/.img pair

bool ends_with_ci(const std::string& name, std::string_view suffix) {
  return name.size() >= suffix.size() && to_lower(name.substr(name.size() - suffix.size())) == suffix;
}

// `file` with the first matching suffix (case-insensitive) removed; the whole path when none matches.
std::filesystem::path strip_suffix(const std::filesystem::path& file,
                                   std::initializer_list<std::string_view> suffixes) {
  const std::string name = file.filename().string();
  for (const std::string_view s : suffixes)
    if (ends_with_ci(name, s)) return file.parent_path() / name.substr(0, name.size() - s.size());
  return file;
}

// The first of `stem` + each suffix that exists, if any.
std::optional<std::filesystem::path> first_existing(const std::filesystem::path& stem,
                                                    std::initializer_list<std::string_view> suffixes) {
  for (const std::string_view s : suffixes) {
    std::filesystem::path p = stem;
    p += std::string(s);
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec)) return p;
  }
  return std::nullopt;
}

bool is_image_name(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  return ends_with_ci(name, ".img") || ends_with_ci(name, ".img.gz");
}

std::filesystem::path header_for_image(const std::filesystem::path& image) {
  const auto stem = strip_suffix(image, {".img.gz", ".img"});
  if (auto h = first_existing(stem, {".hdr", ".HDR", ".hdr.gz", ".HDR.GZ"})) return *h;
  throw InputError(
      image, "header",
      "this is the data half of a .hdr/.img pair, but its header " + stem.string() + ".hdr does not exist");
}

std::filesystem::path image_for_header(const std::filesystem::path& header) {
  const auto stem = strip_suffix(header, {".hdr.gz", ".hdr", ".nii.gz", ".nii"});
  if (auto i = first_existing(stem, {".img", ".IMG", ".img.gz", ".IMG.GZ"})) return *i;
  throw InputError(header, "magic",
                   "magic \"ni1\" says the voxels are in a separate file, but " + stem.string() +
                       ".img (or .img.gz) does not exist");
}

// Streams: a file read through zlib's gz* functions, plain or gzip-compressed alike (detected from the
// content; concatenated gzip members are joined and each member's CRC is checked on the way)

struct GzCloser {
  void operator()(gzFile f) const {
    if (f) gzclose(f);
  }
};
using UniqueGz = std::unique_ptr<gzFile_s, GzCloser>;

UniqueGz open_stream(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw IoError(file, "is a folder, not a file");
  errno = 0;
  UniqueGz f(gzopen(file.c_str(), "rb"));
  if (!f)
    throw IoError(file, std::string("cannot open for reading: ") + std::strerror(errno ? errno : ENOMEM));
  gzbuffer(f.get(), 1 << 16);
  note_input_file(file);
  return f;
}

// Turns the stream's error state, if any, into a typed error.
void check_stream(gzFile f, const std::filesystem::path& file) {
  int code = Z_OK;
  const char* msg = gzerror(f, &code);
  if (code == Z_OK) return;
  if (code == Z_ERRNO) throw IoError(file, std::string("read failed: ") + std::strerror(errno));
  if (code == Z_BUF_ERROR)
    throw InputError(file, "gzip",
                     "compressed data end before the gzip stream is complete (truncated file?)");
  throw InputError(file, "gzip", std::string("corrupt gzip data: ") + (msg && *msg ? msg : "zlib error"));
}

// Reads up to out.size() bytes; fewer only where the file ends.
std::uint64_t read_stream(gzFile f, std::span<std::byte> out, const std::filesystem::path& file) {
  std::uint64_t done = 0;
  while (done < out.size()) {
    const auto want =
        static_cast<unsigned>(std::min<std::uint64_t>(out.size() - done, std::uint64_t{1} << 30));
    const int got = gzread(f, out.data() + done, want);
    if (got < 0) check_stream(f, file);
    if (got <= 0) break;
    done += static_cast<std::uint64_t>(got);
  }
  check_stream(f, file);
  return done;
}

// Reads and drops `count` bytes; returns how many there were.
std::uint64_t skip_stream(gzFile f, std::uint64_t count, const std::filesystem::path& file) {
  std::vector<std::byte> scratch(static_cast<std::size_t>(std::min<std::uint64_t>(count, 1 << 16)));
  std::uint64_t done = 0;
  while (done < count) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(count - done, scratch.size()));
    const std::uint64_t got = read_stream(f, std::span(scratch).first(n), file);
    done += got;
    if (got < n) break;
  }
  return done;
}

// Reads a gzip stream to its end so that its checksum is verified (bytes after the voxels are ignored,
// but at most `limit` of them are inflated: a stream that goes on beyond is refused).
void finish_stream(gzFile f, const std::filesystem::path& file, std::uint64_t limit) {
  if (gzdirect(f)) return;
  const std::uint64_t got = skip_stream(f, limit, file);
  std::byte probe[1];
  if (got == limit && read_stream(f, probe, file) > 0)
    throw InputError(file, "gzip",
                     "the gzip stream goes on for more than " + std::to_string(limit) +
                         " bytes after the voxels; refusing to inflate it further");
}

[[noreturn]] void throw_truncated(const std::filesystem::path& file, const NiftiHeader& h,
                                  std::uint64_t have) {
  const std::uint64_t need = static_cast<std::uint64_t>(h.size.count()) * scalar_size(h.type);
  throw InputError(file, "dim",
                   "truncated: the voxels (" + to_string(h.size) + " x " + std::string(long_name(h.type)) +
                       " = " + std::to_string(need) + " bytes from byte " + std::to_string(h.data_offset) +
                       ") need the file to hold " + std::to_string(h.data_offset + need) +
                       " bytes, it holds " + std::to_string(have));
}

// Writing: the header, geometry converted back to RAS

std::array<std::byte, kHeaderSize> make_header(const Volume& volume, bool is_pair) {
  std::array<std::byte, kHeaderSize> raw{};
  HeaderWriter w(raw);
  const Size3 size = volume.size();
  const ScalarType type = volume.type();
  w.put<std::int32_t>(kAtSizeofHdr, static_cast<std::int32_t>(kHeaderSize));
  w.put<char>(kAtRegular, 'r');
  w.put<std::int16_t>(kAtDim, 3);
  w.put<std::int16_t>(kAtDim + 2, static_cast<std::int16_t>(size.x));
  w.put<std::int16_t>(kAtDim + 4, static_cast<std::int16_t>(size.y));
  w.put<std::int16_t>(kAtDim + 6, static_cast<std::int16_t>(size.z));
  for (std::size_t i = 4; i < 8; ++i) w.put<std::int16_t>(kAtDim + 2 * i, 1);
  w.put<std::int16_t>(kAtDatatype, datatype_code(type));
  w.put<std::int16_t>(kAtBitpix, static_cast<std::int16_t>(8 * scalar_size(type)));
  w.put<float>(kAtVoxOffset, is_pair ? 0.0f : static_cast<float>(kSingleFileOffset));
  w.put<float>(kAtSclSlope, 1.0f);
  w.put<float>(kAtSclInter, 0.0f);
  w.put<char>(kAtXyztUnits, kUnitsMillimetre);
  if (!volume.unit.empty()) w.put_text(kAtDescrip, "SIV unit=" + volume.unit, kDescripSize - 1);

  // sform: the affine exactly (to float precision), LPS -> RAS
  const Eigen::Matrix3d ras_from_lps = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  const Eigen::Affine3d lps = volume.world_from_voxel();
  const Eigen::Matrix3d axes = ras_from_lps * lps.linear();
  const Eigen::Vector3d origin = ras_from_lps * lps.translation();
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t c = 0; c < 3; ++c)
      w.put<float>(kAtSrow + 16 * r + 4 * c,
                   static_cast<float>(axes(static_cast<int>(r), static_cast<int>(c))));
    w.put<float>(kAtSrow + 16 * r + 12, static_cast<float>(origin[static_cast<int>(r)]));
  }
  w.put<std::int16_t>(kAtSformCode, kXformScannerAnat);

  // qform: the rotation nearest the direction (exact unless sheared); a mirrored one uses qfac = -1
  Eigen::Matrix3d rot = ras_from_lps * volume.direction;
  float qfac = 1.0f;
  if (rot.determinant() < 0) {
    qfac = -1.0f;
    rot.col(2) = -rot.col(2);
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(rot, Eigen::ComputeFullU | Eigen::ComputeFullV);
  rot = svd.matrixU() * svd.matrixV().transpose();
  if (!rot.allFinite() || rot.determinant() < 0.5) rot = Eigen::Matrix3d::Identity();
  Eigen::Quaterniond q(rot);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  w.put<float>(kAtQuatern, static_cast<float>(q.x()));
  w.put<float>(kAtQuatern + 4, static_cast<float>(q.y()));
  w.put<float>(kAtQuatern + 8, static_cast<float>(q.z()));
  for (std::size_t i = 0; i < 3; ++i)
    w.put<float>(kAtQoffset + 4 * i, static_cast<float>(origin[static_cast<int>(i)]));
  w.put<float>(kAtPixdim, qfac);
  for (std::size_t i = 0; i < 3; ++i)
    w.put<float>(kAtPixdim + 4 * (i + 1), static_cast<float>(volume.spacing_mm[static_cast<int>(i)]));
  w.put<std::int16_t>(kAtQformCode, kXformScannerAnat);

  w.put_text(kAtMagic, is_pair ? kMagicPair : kMagicSingle, 4);
  return raw;
}

// The voxel bytes little-endian
void append_voxels_le(std::vector<std::byte>& out, const Volume& volume) {
  const auto bytes = voxel_bytes(volume);
  const std::size_t at = out.size();
  out.insert(out.end(), bytes.begin(), bytes.end());
  if (kHostByteOrder != ByteOrder::Little)
    swap_bytes_inplace(std::span(out).subspan(at), scalar_size(volume.type()));
}

}  // namespace

Volume read_nifti(const std::filesystem::path& path, const ReadOptions& options) {
  // The header: given an .img, the .hdr beside it
  const bool given_image = is_image_name(path);
  const std::filesystem::path header_path = given_image ? header_for_image(path) : path;
  UniqueGz header_stream = open_stream(header_path);
  std::array<std::byte, kHeaderSize> raw{};
  const std::uint64_t header_bytes = read_stream(header_stream.get(), raw, header_path);
  if (header_bytes < kHeaderSize)
    throw InputError(header_path, "sizeof_hdr",
                     "the file ends after " + std::to_string(header_bytes) +
                         " bytes; a NIfTI-1 header has 348 (truncated, or not a NIfTI file)");
  const NiftiHeader h = parse_header(raw, header_path);

  // Refuse absurd sizes before allocating (the scaled copy too)
  const std::uint64_t data_bytes = checked_voxel_bytes(h.size, h.type, options, header_path, "dim");
  double slope = 1, inter = 0;
  const bool scale = has_scaling(h, slope, inter);
  if (scale) checked_voxel_bytes(h.size, scaled_type(h.type), options, header_path, "scl_slope");

  Volume volume;
  set_geometry(volume, h, header_path);
  volume.unit = unit_from_descrip(h.descrip);
  volume.source_path = path;

  // Find the voxels: after the header in a .nii, else in the .img
  UniqueGz image_stream;
  gzFile data = header_stream.get();
  std::filesystem::path data_path = header_path;
  std::uint64_t position = kHeaderSize;
  if (h.is_pair) {
    finish_stream(header_stream.get(), header_path, options.max_volume_bytes);
    data_path = given_image ? path : image_for_header(header_path);
    image_stream = open_stream(data_path);
    data = image_stream.get();
    position = 0;
  }
  // A file too small to hold the voxels is refused before allocating; deflate expands at most 1032:1
  {
    std::error_code ec;
    const std::uint64_t file_size = std::filesystem::file_size(data_path, ec);
    if (ec) throw IoError(data_path, "cannot tell its size: " + ec.message());
    const bool plain = gzdirect(data);
    const std::uint64_t most = plain ? file_size : file_size * kMaxDeflateRatio;
    if (most < h.data_offset || most - h.data_offset < data_bytes) {
      if (plain) throw_truncated(data_path, h, file_size);
      throw InputError(data_path, "dim",
                       "truncated: the voxels (" + to_string(h.size) + " x " +
                           std::string(long_name(h.type)) + " from byte " + std::to_string(h.data_offset) +
                           ") cannot fit in " + std::to_string(file_size) + " bytes of gzip data");
    }
  }
  if (gzdirect(data)) {
    if (gzseek(data, static_cast<z_off_t>(h.data_offset), SEEK_SET) < 0) {
      check_stream(data, data_path);
      throw IoError(data_path, "cannot seek to byte " + std::to_string(h.data_offset));
    }
  } else {
    // Inflating is work: skip at most the voxel limit of extension bytes
    if (h.data_offset - position > options.max_volume_bytes)
      throw ResourceError(header_path, "vox_offset",
                          "vox_offset is " + std::to_string(h.data_offset) +
                              ": inflating that many bytes of "
                              "extensions is more than the limit of " +
                              std::to_string(options.max_volume_bytes));
    const std::uint64_t skipped = skip_stream(data, h.data_offset - position, data_path);
    if (skipped < h.data_offset - position) throw_truncated(data_path, h, position + skipped);
  }

  // Read them straight into the array, then put them in host byte order
  VoxelArray voxels = make_voxel_array(h.type, h.size);
  std::span<std::byte> dst = std::visit([](auto& a) { return std::as_writable_bytes(a.data()); }, voxels);
  const std::uint64_t got = read_stream(data, dst, data_path);
  if (got < dst.size()) throw_truncated(data_path, h, h.data_offset + got);
  finish_stream(data, data_path, options.max_volume_bytes);
  if (h.order != kHostByteOrder) swap_bytes_inplace(dst, scalar_size(h.type));

  // scl_slope/scl_inter: v * slope + inter, as float32 (float64 for 32-bit integers and float64)
  if (scale) {
    const bool wide = scaled_type(h.type) == ScalarType::F64;
    volume.voxels = std::visit(
        [&](const auto& a) -> VoxelArray {
          if (wide) return scaled<double>(a, slope, inter);
          return scaled<float>(a, slope, inter);
        },
        voxels);
  } else {
    volume.voxels = std::move(voxels);
  }
  return volume;
}

void write_nifti(const Volume& volume, const std::filesystem::path& path) {
  // Layout from the extension
  const std::string name = path.filename().string();
  enum class Layout { Single, Gzip, Pair } layout;
  std::filesystem::path header_path = path, image_path;
  if (ends_with_ci(name, ".nii.gz")) {
    layout = Layout::Gzip;
  } else if (ends_with_ci(name, ".nii")) {
    layout = Layout::Single;
  } else if (ends_with_ci(name, ".hdr") || ends_with_ci(name, ".img")) {
    layout = Layout::Pair;
    const auto stem = strip_suffix(path, {".hdr", ".img"});
    const std::string ext = name.substr(name.size() - 4);
    const bool upper = ext == ".HDR" || ext == ".IMG";
    header_path = stem;
    header_path += upper ? ".HDR" : ".hdr";
    image_path = stem;
    image_path += upper ? ".IMG" : ".img";
  } else {
    throw InputError(path, "", "a NIfTI file name ends in .nii, .nii.gz or .hdr (with .img beside it)");
  }

  // What NIfTI-1 can hold
  const Size3 size = volume.size();
  constexpr std::int64_t kMaxExtent = std::numeric_limits<std::int16_t>::max();
  if (size.x < 1 || size.y < 1 || size.z < 1 || size.x > kMaxExtent || size.y > kMaxExtent ||
      size.z > kMaxExtent)
    throw InputError(path, "dim",
                     "the volume is " + to_string(size) + "; NIfTI-1 stores 1 to 32767 samples per axis");
  for (int i = 0; i < 3; ++i)
    if (!(volume.spacing_mm[i] > 0) || !std::isfinite(volume.spacing_mm[i]))
      throw InputError(path, "pixdim",
                       "spacing along axis " + std::to_string(i) + " is " +
                           number_text(volume.spacing_mm[i]) + "; NIfTI needs positive, finite voxel sizes");
  if (!volume.world_from_voxel().matrix().allFinite())
    throw InputError(path, "srow_x", "the volume's origin or direction is not finite");

  const auto header = make_header(volume, layout == Layout::Pair);
  if (layout == Layout::Pair) {
    std::vector<PendingFile> files(2);
    files[0].path = header_path;
    files[0].bytes.assign(header.begin(), header.end());
    files[1].path = image_path;
    append_voxels_le(files[1].bytes, volume);
    write_files_atomic(files);
    return;
  }
  std::vector<std::byte> bytes(header.begin(), header.end());
  bytes.resize(kSingleFileOffset, std::byte{0});  // extension flag: no extensions
  append_voxels_le(bytes, volume);
  if (layout == Layout::Gzip) bytes = deflate_bytes(bytes, DeflateFormat::Gzip);
  write_file_atomic(path, bytes);
}

}  // namespace siv
