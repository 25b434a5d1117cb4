// Reading NRRD volumes: locating and decoding the samples (raw, gzip, bzip2, ascii, hex; line and byte
// skip; attached, detached, LIST and pattern data files) and turning the header into SIV's geometry.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "core/error.h"
#include "core/warnings.h"
#include "io/file_io.h"
#include "io/nrrd.h"
#include "io/nrrd_header.h"
#include "io/text_fields.h"

namespace siv {
namespace {

std::string spacing_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Total bytes of all samples, refused before allocation when over the limit.
std::uint64_t checked_sample_bytes(const NrrdHeader& h, const ReadOptions& options, const std::filesystem::path& file) {
  std::uint64_t bytes = scalar_size(h.type);
  for (const std::int64_t s : h.sizes)
    if (__builtin_mul_overflow(bytes, static_cast<std::uint64_t>(s), &bytes))
      throw ResourceError(file, "sizes", "the sizes multiply to more than 2^64 bytes");
  if (bytes > options.max_volume_bytes)
    throw ResourceError(file, "sizes",
                        "the samples would need " + std::to_string(bytes) + " bytes, more than the limit of " +
                            std::to_string(options.max_volume_bytes) +
                            " (raise it with --max-memory or SIV_MAX_VOLUME_BYTES)");
  return bytes;
}

std::span<const std::byte> skip_lines(std::span<const std::byte> data, std::int64_t lines, const std::filesystem::path& file) {
  for (std::int64_t i = 0; i < lines; ++i) {
    const auto* nl = data.empty() ? nullptr : static_cast<const std::byte*>(std::memchr(data.data(), '\n', data.size()));
    if (!nl) throw InputError(file, "line skip", "the data end after " + std::to_string(i) + " of " + std::to_string(lines) + " lines to skip");
    data = data.subspan(static_cast<std::size_t>(nl - data.data()) + 1);
  }
  return data;
}

template <class T>
void parse_ascii_samples(std::string_view text, std::span<std::byte> out, const std::filesystem::path& file) {
  const std::size_t count = out.size() / sizeof(T);
  std::size_t n = 0, i = 0;
  while (true) {
    while (i < text.size() && (std::isspace(static_cast<unsigned char>(text[i])) || text[i] == ',')) ++i;
    if (i >= text.size()) break;
    if (n == count) throw InputError(file, "encoding", "ascii data hold more than the " + std::to_string(count) + " values the sizes declare");
    const char* b = text.data() + i;
    const char* e = text.data() + text.size();
    T v{};
    std::from_chars_result r;
    if constexpr (std::is_floating_point_v<T>) {
      r = std::from_chars(b, e, v);
    } else {
      if (*b == '+') ++b;
      r = std::from_chars(b, e, v);
    }
    if (r.ec == std::errc::result_out_of_range)
      throw InputError(file, "encoding", "ascii value " + std::to_string(n) + " does not fit the type");
    if (r.ec != std::errc() || (r.ptr < e && !std::isspace(static_cast<unsigned char>(*r.ptr)) && *r.ptr != ','))
      throw InputError(file, "encoding", "ascii value " + std::to_string(n) + " is not a number of the declared type");
    std::memcpy(out.data() + n * sizeof(T), &v, sizeof(T));
    ++n;
    i = static_cast<std::size_t>(r.ptr - text.data());
  }
  if (n != count)
    throw InputError(file, "encoding", "ascii data hold " + std::to_string(n) + " values, the sizes declare " + std::to_string(count));
}

void parse_ascii(std::span<const std::byte> data, ScalarType type, std::span<std::byte> out,
                 const std::filesystem::path& file) {
  const std::string_view text(reinterpret_cast<const char*>(data.data()), data.size());
  switch (type) {
    case ScalarType::U8: return parse_ascii_samples<std::uint8_t>(text, out, file);
    case ScalarType::I8: return parse_ascii_samples<std::int8_t>(text, out, file);
    case ScalarType::U16: return parse_ascii_samples<std::uint16_t>(text, out, file);
    case ScalarType::I16: return parse_ascii_samples<std::int16_t>(text, out, file);
    case ScalarType::U32: return parse_ascii_samples<std::uint32_t>(text, out, file);
    case ScalarType::I32: return parse_ascii_samples<std::int32_t>(text, out, file);
    case ScalarType::F32: return parse_ascii_samples<float>(text, out, file);
    case ScalarType::F64: return parse_ascii_samples<double>(text, out, file);
  }
}

void parse_hex(std::span<const std::byte> data, std::span<std::byte> out, const std::filesystem::path& file) {
  std::size_t n = 0;
  int high = -1;
  for (const std::byte b : data) {
    const char c = static_cast<char>(b);
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    int v;
    if (c >= '0' && c <= '9') v = c - '0';
    else if (c >= 'a' && c <= 'f') v = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') v = c - 'A' + 10;
    else throw InputError(file, "encoding", "hex data hold a character that is not a hex digit");
    if (high < 0) {
      high = v;
      continue;
    }
    if (n == out.size()) throw InputError(file, "encoding", "hex data hold more than the " + std::to_string(out.size()) + " bytes the sizes declare");
    out[n++] = static_cast<std::byte>(high * 16 + v);
    high = -1;
  }
  if (high >= 0 || n != out.size())
    throw InputError(file, "encoding", "hex data hold " + std::to_string(n) + " bytes, the sizes declare " + std::to_string(out.size()));
}

// Decodes one data source (the attached data or one data file) into `out`, filling it exactly.
void decode_part(const NrrdHeader& h, std::span<const std::byte> data, std::span<std::byte> out,
                 const std::filesystem::path& file) {
  data = skip_lines(data, h.line_skip, file);
  const std::uint64_t bytes = out.size();
  if (h.encoding == NrrdEncoding::Gzip || h.encoding == NrrdEncoding::Bzip2) {
    // byte skip counts in the decompressed stream
    decompress_into(data, h.encoding == NrrdEncoding::Gzip ? Compression::Zlib : Compression::Bzip2,
                    static_cast<std::uint64_t>(h.byte_skip), out, {file, "encoding"});
    return;
  }
  if (h.byte_skip == -1) {
    if (data.size() < bytes)
      throw InputError(file, "byte skip", "the file holds " + std::to_string(data.size()) + " data bytes, the header declares " + std::to_string(bytes));
    data = data.subspan(data.size() - bytes);
  } else {
    const auto skip = static_cast<std::uint64_t>(h.byte_skip);
    if (data.size() < skip) throw InputError(file, "byte skip", "the file ends before the bytes to skip");
    data = data.subspan(static_cast<std::size_t>(skip));
  }
  if (h.encoding == NrrdEncoding::Hex) return parse_hex(data, out, file);
  if (h.encoding == NrrdEncoding::Ascii) return parse_ascii(data, h.type, out, file);
  if (data.size() != bytes)
    throw InputError(file, "sizes",
                     "raw data hold " + std::to_string(data.size()) + " bytes, the header declares " +
                         std::to_string(bytes) + (data.size() < bytes ? " (truncated file?)" : ""));
  if (bytes) std::memcpy(out.data(), data.data(), bytes);
}

}  // namespace

ByteOrder read_nrrd_samples(const NrrdHeader& h, std::span<const std::byte> file_bytes, const std::filesystem::path& file,
                            const ReadOptions& options, std::span<std::byte> out) {
  const std::uint64_t total = checked_sample_bytes(h, options, file);
  if (out.size() != total) throw Error("read_nrrd_samples: the output holds " + std::to_string(out.size()) + " bytes, not " + std::to_string(total));
  const ByteOrder order = (h.encoding == NrrdEncoding::Ascii || !h.endian) ? kHostByteOrder : *h.endian;
  if (h.data_files.empty()) {
    if (h.data_offset > file_bytes.size()) throw InputError(file, "header", "the file ends inside the header");
    decode_part(h, file_bytes.subspan(h.data_offset), out, file);
    return order;
  }

  // Detached: each file holds an equal share of the samples.
  const std::uint64_t n = h.data_files.size();
  std::uint64_t per_file = total / n;
  if (h.data_subdimension > 0) {
    per_file = scalar_size(h.type);
    for (int a = 0; a < h.data_subdimension; ++a) per_file *= static_cast<std::uint64_t>(h.sizes[static_cast<std::size_t>(a)]);
  }
  if (per_file * n != total)
    throw InputError(file, "data file",
                     std::to_string(n) + " data files cannot hold " + std::to_string(total) + " bytes in equal parts");
  for (std::size_t i = 0; i < h.data_files.size(); ++i) {
    const auto& data_file = h.data_files[i];
    std::error_code ec;
    if (!std::filesystem::exists(data_file, ec))
      throw InputError(file, "data file", "the data file " + data_file.string() + " does not exist");
    decode_part(h, read_file(data_file), out.subspan(i * per_file, per_file), data_file);
  }
  return order;
}

namespace {

// The fewest encoded bytes that can hold `bytes` bytes of samples: raw 1:1, hex 2:1, ascii one digit and one
// separator a value, gzip at most 1032-fold (deflate's longest match a bit), bzip2 at most about 46 MB a
// block (900 kB after its run-length stage, runs of 255 in 5 bytes) of at least 25 bytes, and 14 bytes of
// stream header and trailer (bzip2 -9 of zeros: 45 MB in 50 bytes, 147 MB in 145, 500 MB in 370).
std::uint64_t fewest_encoded_bytes(NrrdEncoding e, std::uint64_t bytes, std::size_t sample_size) {
  switch (e) {
    case NrrdEncoding::Raw: return bytes;
    case NrrdEncoding::Hex: return 2 * bytes;
    case NrrdEncoding::Ascii: return bytes == 0 ? 0 : 2 * (bytes / sample_size) - 1;
    case NrrdEncoding::Gzip: return bytes / 1032;
    case NrrdEncoding::Bzip2: return bytes == 0 ? 0 : 14 + (bytes + 45'899'999) / 45'900'000 * 25;
  }
  return 0;
}

}  // namespace

void check_nrrd_data_length(const NrrdHeader& h, const std::filesystem::path& path, std::uint64_t total) {
  // Each data source against its share of the samples, from the file sizes alone.
  const std::uint64_t n = h.data_files.empty() ? 1 : h.data_files.size();
  std::uint64_t share = total / n;
  if (h.data_subdimension > 0) {  // each file holds the first data_subdimension axes
    share = scalar_size(h.type);
    for (int a = 0; a < h.data_subdimension && a < static_cast<int>(h.sizes.size()); ++a)
      share *= static_cast<std::uint64_t>(h.sizes[static_cast<std::size_t>(a)]);
  }
  if (share * n != total)
    throw InputError(path, "data file",
                     std::to_string(n) + " data files cannot hold " + std::to_string(total) + " bytes in equal parts");
  const std::uint64_t skip_lines_bytes = h.line_skip > 0 ? static_cast<std::uint64_t>(h.line_skip) : 0;
  auto check = [&](const std::filesystem::path& file, std::uint64_t offset) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec))
      throw InputError(path, "data file", "the data file " + file.string() + " does not exist");
    if (!std::filesystem::is_regular_file(file, ec)) return;  // a pipe or device: the decoder counts
    const std::uint64_t size = std::filesystem::file_size(file, ec);
    if (ec) return;
    const std::uint64_t data = size > offset ? size - offset : 0;
    const bool compressed = h.encoding == NrrdEncoding::Gzip || h.encoding == NrrdEncoding::Bzip2;
    const std::uint64_t byte_skip = h.byte_skip > 0 ? static_cast<std::uint64_t>(h.byte_skip) : 0;
    if (h.encoding == NrrdEncoding::Raw && h.line_skip == 0 && h.byte_skip >= 0) {
      const std::uint64_t need = byte_skip + share;
      if (data != need)
        throw InputError(file, "sizes",
                         "raw data hold " + std::to_string(data) + " bytes, the header declares " + std::to_string(need) +
                             (byte_skip > 0 ? " (with the byte skip)" : "") + (data < need ? " (truncated file?)" : ""));
      return;
    }
    // Compressed streams count the byte skip after decoding; the others before.
    const std::uint64_t fewest = skip_lines_bytes + (compressed ? fewest_encoded_bytes(h.encoding, share + byte_skip, scalar_size(h.type))
                                                                : byte_skip + fewest_encoded_bytes(h.encoding, share, scalar_size(h.type)));
    if (data < fewest)
      throw InputError(file, "sizes",
                       "the data hold " + std::to_string(data) + " bytes, too few for the " + std::to_string(share) +
                           " bytes of samples the header declares in " + std::string(nrrd_encoding_name(h.encoding)) +
                           " encoding" +
                           (h.line_skip > 0 ? " after a line skip of " + std::to_string(h.line_skip) + " lines" : std::string()) +
                           " (at least " + std::to_string(fewest) + " are needed; truncated file?)");
  };
  if (h.data_files.empty()) return check(path, h.data_offset);
  for (const auto& f : h.data_files) check(f, 0);
}

Volume read_nrrd(const std::filesystem::path& path, const ReadOptions& options) {
  // The header first: a huge or endless file is refused for what it declares before its data are read.
  constexpr std::size_t kMaxHeaderBytes = 16u << 20;
  const std::string head = read_header_text(path, kMaxHeaderBytes, "header");
  const NrrdHeader h = parse_nrrd_header(head, path);

  // Which axes are spatial: those with a space direction, or (without directions) all axes of size > 1
  // when there are more than three. Non-spatial axes must have a single sample.
  std::vector<int> spatial;
  for (int a = 0; a < h.dimension; ++a) {
    const bool has_dir = h.space_directions.empty() || h.space_directions[static_cast<std::size_t>(a)].has_value();
    const bool domain = h.kinds.empty() || h.kinds[static_cast<std::size_t>(a)] == "domain" ||
                        h.kinds[static_cast<std::size_t>(a)] == "space";
    if (has_dir && (domain || h.dimension <= 3)) spatial.push_back(a);
    else if (h.sizes[static_cast<std::size_t>(a)] != 1)
      throw InputError(path, "sizes",
                       "axis " + std::to_string(a) + " holds " + std::to_string(h.sizes[static_cast<std::size_t>(a)]) +
                           " samples per voxel" + (h.kinds.empty() ? "" : " (kind " + h.kinds[static_cast<std::size_t>(a)] + ")") +
                           "; SIV reads scalar volumes");
  }
  if (spatial.size() < 2 || spatial.size() > 3)
    throw InputError(path, "dimension",
                     "SIV reads 2D and 3D scalar volumes; this file has " + std::to_string(spatial.size()) + " spatial axes");
  const auto sz = [&](std::size_t i) { return i < spatial.size() ? h.sizes[static_cast<std::size_t>(spatial[i])] : 1; };
  const Size3 size{sz(0), sz(1), sz(2)};
  checked_voxel_bytes(size, h.type, options, path, "sizes");

  // Geometry in LPS: RAS and LAS spaces flip their first axes.
  Eigen::Vector3d to_lps = Eigen::Vector3d::Ones();
  if (h.space.rfind("right-anterior-superior", 0) == 0 || h.space == "ras" || h.space == "rast") to_lps = {-1, -1, 1};
  if (h.space.rfind("left-anterior-superior", 0) == 0 || h.space == "las" || h.space == "last") to_lps = {1, -1, 1};
  auto embed = [&](const Eigen::VectorXd& s) {
    Eigen::Vector3d out = Eigen::Vector3d::Zero();
    for (int c = 0; c < std::min<int>(3, static_cast<int>(s.size())); ++c) out[c] = s[c];
    return Eigen::Vector3d(out.cwiseProduct(to_lps));
  };
  Eigen::Matrix3d axes = Eigen::Matrix3d::Zero();
  const char* geometry_field = "spacings";
  if (!h.space_directions.empty()) {
    geometry_field = "space directions";
    for (std::size_t i = 0; i < spatial.size(); ++i)
      axes.col(static_cast<int>(i)) = embed(*h.space_directions[static_cast<std::size_t>(spatial[i])]);
  } else {
    for (std::size_t i = 0; i < spatial.size(); ++i) {
      double s = h.spacings.empty() ? 1.0 : h.spacings[static_cast<std::size_t>(spatial[i])];
      if (std::isnan(s)) {  // NRRD's "unknown"
        warn(path, "spacings", "the spacing of axis " + std::to_string(spatial[i]) + " is unknown (nan); 1 mm is assumed");
        s = 1.0;
      }
      if (!(s > 0) || !std::isfinite(s))
        throw InputError(path, "spacings",
                         "the spacing of axis " + std::to_string(spatial[i]) + " is " + spacing_text(s) +
                             "; spacings must be positive and finite");
      axes(static_cast<int>(i), static_cast<int>(i)) = s;
    }
  }
  if (spatial.size() == 2) {  // a single slice: the third axis is the unit normal of the first two
    const Eigen::Vector3d n = axes.col(0).cross(axes.col(1));
    axes.col(2) = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
  }
  const Eigen::Vector3d origin = h.space_origin ? embed(*h.space_origin) : Eigen::Vector3d::Zero();
  Volume v;
  set_geometry_from_axes(v, axes, origin, path, geometry_field);  // header errors before reading the data
  check_nrrd_data_length(h, path, checked_sample_bytes(h, options, path));
  const std::vector<std::byte> bytes = h.data_files.empty() ? read_file(path) : std::vector<std::byte>{};
  v.voxels = make_voxel_array(h.type, size);
  const auto out = voxel_bytes(v);
  if (read_nrrd_samples(h, bytes, path, options, out) != kHostByteOrder) swap_bytes_inplace(out, scalar_size(h.type));
  v.unit = h.sample_units;
  v.source_path = path;
  return v;
}

}  // namespace siv
