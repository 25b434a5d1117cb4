// MetaImage volumes (ITK/MetaIO .mha and .mhd): the "Key = Value" header up to ElementDataFile, data inside
// the file (LOCAL), in one separate file, in a LIST of slab files or in a printf-numbered series of slices,
// raw or zlib-compressed, either byte order. Follows MetaIO's metaImage.cxx and ITK's itkMetaImageIO.cxx.
//
// Geometry convention (checked against itkMetaImageIO.cxx, ReadImageInformation): ITK reads TransformMatrix
// value number ii * N + jj as component jj of the direction of axis ii (SetDirection(ii, axis)), so the k-th
// group of N numbers is the k-th COLUMN of the direction cosine matrix, i.e. the world direction of index
// axis k. World space is LPS, as in ITK; AnatomicalOrientation is informational and never changes geometry.
#include "io/metaimage.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <string_view>
#include <vector>

#include "core/byte_order.h"
#include "core/error.h"
#include "io/compression.h"
#include "io/file_io.h"
#include "io/text_fields.h"

namespace siv {
namespace {

namespace fs = std::filesystem;

// Header text: lines up to and including ElementDataFile

struct Entry {
  std::string key;    // as spelled in the file (error messages name it so)
  std::string value;  // trimmed
  int line = 0;       // 1-based
};

struct Header {
  std::map<std::string, Entry, std::less<>> fields;  // by canonical key; unknown keys are dropped
  std::size_t data_offset = 0;                        // first byte after the ElementDataFile line
};

// The keys SIV interprets, by lower-case spelling, mapped to their canonical name (synonyms share one).
std::optional<std::string_view> canonical_key(std::string_view key) {
  static const std::pair<std::string_view, std::string_view> kKeys[] = {
      {"objecttype", "ObjectType"},
      {"ndims", "NDims"},
      {"dimsize", "DimSize"},
      {"elementtype", "ElementType"},
      {"elementnumberofchannels", "ElementNumberOfChannels"},
      {"binarydata", "BinaryData"},
      {"binarydatabyteordermsb", "BinaryDataByteOrderMSB"},
      {"elementbyteordermsb", "ElementByteOrderMSB"},
      {"compresseddata", "CompressedData"},
      {"compresseddatasize", "CompressedDataSize"},
      {"elementspacing", "ElementSpacing"},
      {"elementsize", "ElementSize"},
      {"offset", "Offset"},
      {"position", "Offset"},
      {"origin", "Offset"},
      {"transformmatrix", "TransformMatrix"},
      {"rotation", "TransformMatrix"},
      {"orientation", "TransformMatrix"},
      {"centerofrotation", "CenterOfRotation"},
      {"anatomicalorientation", "AnatomicalOrientation"},
      {"headersize", "HeaderSize"},
      {"elementmin", "ElementMin"},
      {"elementmax", "ElementMax"},
      {"comment", "Comment"},
      {"transformtype", "TransformType"},
      {"name", "Name"},
      {"sivunit", "SIVUnit"},
      {"elementdatafile", "ElementDataFile"},
  };
  const std::string lower = to_lower(key);
  for (const auto& [spelling, canonical] : kKeys)
    if (lower == spelling) return canonical;
  return std::nullopt;
}

// Splits the header into fields. Stops after the ElementDataFile line: what follows is data (LOCAL) or the
// list of slab files (LIST).
Header parse_header(std::span<const std::byte> bytes, const fs::path& file) {
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  Header h;
  std::size_t pos = 0;
  int line_number = 0;
  while (pos < text.size()) {
    const std::size_t eol = text.find('\n', pos);
    const std::size_t end = eol == std::string_view::npos ? text.size() : eol;
    const std::size_t next = eol == std::string_view::npos ? text.size() : eol + 1;
    const std::string_view line = trim(text.substr(pos, end - pos));
    ++line_number;
    pos = next;
    if (line.empty()) continue;
    const std::string where = "line " + std::to_string(line_number);
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos)
      throw InputError(file, where, "expected \"Key = Value\", found a line without '=' (not a MetaImage header?)");
    const std::string_view key = trim(line.substr(0, eq));
    if (key.empty()) throw InputError(file, where, "a line starts with '=' and names no key");
    const auto canonical = canonical_key(key);
    if (!canonical) continue;  // MetaIO and ITK ignore keys they do not know; so does SIV
    Entry entry{std::string(key), std::string(trim(line.substr(eq + 1))), line_number};
    const auto [it, inserted] = h.fields.try_emplace(std::string(*canonical), entry);
    if (!inserted) {
      const Entry& first = it->second;
      const std::string as = first.key == entry.key ? "" : " (as " + first.key + " and " + entry.key + ")";
      throw InputError(file, entry.key,
                       "given twice" + as + ", on lines " + std::to_string(first.line) + " and " +
                           std::to_string(entry.line));
    }
    if (*canonical == "ElementDataFile") {
      h.data_offset = next;
      return h;
    }
  }
  throw InputError(file, "ElementDataFile",
                   "required key is missing (it must be the last key of the header; not a MetaImage file?)");
}

const Entry* find(const Header& h, std::string_view canonical) {
  const auto it = h.fields.find(canonical);
  return it == h.fields.end() ? nullptr : &it->second;
}

const Entry& require(const Header& h, std::string_view canonical, const fs::path& file) {
  const Entry* e = find(h, canonical);
  if (!e) throw InputError(file, std::string(canonical), "required key is missing");
  return *e;
}

bool parse_bool(const Entry& e, const fs::path& file) {
  const std::string v = to_lower(e.value);
  if (v == "true" || v == "1") return true;
  if (v == "false" || v == "0") return false;
  throw InputError(file, e.key, "expected True or False, found \"" + e.value + "\"");
}

ScalarType parse_element_type(const Entry& e, const fs::path& file) {
  // MetaIO's MET_ValueTypeSize gives MET_LONG and MET_ULONG 4 bytes on every platform (ITK writes a 64-bit
  // C++ long as MET_LONG_LONG), so they are 32-bit here too.
  static const std::pair<std::string_view, ScalarType> kTypes[] = {
      {"met_uchar", ScalarType::U8},  {"met_char", ScalarType::I8},    {"met_ushort", ScalarType::U16},
      {"met_short", ScalarType::I16}, {"met_uint", ScalarType::U32},   {"met_int", ScalarType::I32},
      {"met_ulong", ScalarType::U32}, {"met_long", ScalarType::I32},   {"met_float", ScalarType::F32},
      {"met_double", ScalarType::F64},
  };
  const std::string v = to_lower(e.value);
  for (const auto& [name, type] : kTypes)
    if (v == name) return type;
  if (v == "met_long_long" || v == "met_ulong_long")
    throw InputError(file, e.key, "64-bit integer samples (" + e.value + ") are not supported; convert to MET_INT or MET_DOUBLE");
  if (v.size() > 6 && v.ends_with("_array"))
    throw InputError(file, e.key, "vector samples (" + e.value + ") are not supported; only single-channel images");
  throw InputError(file, e.key,
                   "unknown element type \"" + e.value +
                       "\"; expected MET_UCHAR, MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, MET_INT, MET_ULONG, "
                       "MET_LONG, MET_FLOAT or MET_DOUBLE");
}

// The header, interpreted

struct Layout {
  int ndims = 3;
  std::vector<std::int64_t> dims;  // ndims extents, fastest first
  Size3 size;
  ScalarType type = ScalarType::U8;
  ByteOrder order = ByteOrder::Little;
  bool compressed = false;
  std::optional<std::uint64_t> compressed_size;  // CompressedDataSize
  std::int64_t header_size = 0;                  // HeaderSize: bytes to skip, -1 = data are the last bytes
  Eigen::Matrix3d axes_mm = Eigen::Matrix3d::Identity();  // columns: mm per step along i, j, k
  Eigen::Vector3d origin_mm = Eigen::Vector3d::Zero();
  std::string unit;
};

// Reads a list of N numbers and keeps the first three (2D: a third component `fill`).
Eigen::Vector3d vector3(const std::vector<double>& v, double fill) {
  Eigen::Vector3d out(fill, fill, fill);
  for (std::size_t i = 0; i < std::min<std::size_t>(3, v.size()); ++i) out[static_cast<int>(i)] = v[i];
  return out;
}

Layout interpret(const Header& h, const fs::path& file) {
  Layout L;

  // What kind of object
  if (const Entry* e = find(h, "ObjectType"); e && to_lower(e->value) != "image")
    throw InputError(file, e->key, "object type is \"" + e->value + "\"; SIV reads only Image");
  if (const Entry* e = find(h, "BinaryData"); e && !parse_bool(*e, file))
    throw InputError(file, e->key, "ASCII sample data (BinaryData = False) are not supported");
  if (const Entry* e = find(h, "ElementNumberOfChannels")) {
    const std::int64_t channels = parse_int(e->value, {file, e->key});
    if (channels != 1)
      throw InputError(file, e->key,
                       "only single-channel images are supported; this one has " + std::to_string(channels) + " channels");
  }

  // Dimensions and sample type
  const Entry& ndims = require(h, "NDims", file);
  const std::int64_t n = parse_int(ndims.value, {file, ndims.key});
  if (n < 2 || n > 4)
    throw InputError(file, ndims.key, "SIV reads 2D, 3D or 4D (one time point) images, not " + std::to_string(n) + "D");
  L.ndims = static_cast<int>(n);
  const Entry& dim_size = require(h, "DimSize", file);
  L.dims = parse_ints(dim_size.value, L.ndims, {file, dim_size.key});
  if (L.ndims == 4 && L.dims[3] != 1)
    throw InputError(file, dim_size.key,
                     "4D image with " + std::to_string(L.dims[3]) + " time points; SIV reads only one (DimSize[3] = 1)");
  L.size = {L.dims[0], L.dims[1], L.ndims >= 3 ? L.dims[2] : 1};
  const Entry& element_type = require(h, "ElementType", file);
  L.type = parse_element_type(element_type, file);

  // Encoding
  std::optional<bool> msb;
  for (const char* key : {"BinaryDataByteOrderMSB", "ElementByteOrderMSB"}) {
    const Entry* e = find(h, key);
    if (!e) continue;
    const bool v = parse_bool(*e, file);
    if (msb && *msb != v)
      throw InputError(file, e->key, "contradicts BinaryDataByteOrderMSB (" + std::string(*msb ? "True" : "False") + ")");
    msb = v;
  }
  L.order = msb.value_or(false) ? ByteOrder::Big : ByteOrder::Little;  // absent: MetaIO assumes the machine's, little
  if (const Entry* e = find(h, "CompressedData")) L.compressed = parse_bool(*e, file);
  if (const Entry* e = find(h, "CompressedDataSize")) {
    const std::int64_t v = parse_int(e->value, {file, e->key});
    if (v < 0) throw InputError(file, e->key, "negative size " + std::to_string(v));
    if (v > 0) L.compressed_size = static_cast<std::uint64_t>(v);  // MetaIO: 0 = not given
  }
  if (const Entry* e = find(h, "HeaderSize")) {
    L.header_size = parse_int(e->value, {file, e->key});
    if (L.header_size < -1)
      throw InputError(file, e->key, "expected a byte count or -1 (data at the end of the file), found " + e->value);
  }

  // Geometry
  const Entry* spacing_entry = find(h, "ElementSpacing");
  if (!spacing_entry) spacing_entry = find(h, "ElementSize");  // ElementSize only stands in when spacing is absent
  std::vector<double> spacing(static_cast<std::size_t>(L.ndims), 1.0);
  if (spacing_entry) {
    spacing = parse_doubles(spacing_entry->value, L.ndims, {file, spacing_entry->key});
    for (int a = 0; a < std::min(L.ndims, 3); ++a)
      if (spacing[static_cast<std::size_t>(a)] == 0)
        throw InputError(file, spacing_entry->key, "spacing of axis " + std::to_string(a) + " is zero");
  }
  Eigen::Matrix3d direction = Eigen::Matrix3d::Identity();
  if (const Entry* e = find(h, "TransformMatrix")) {
    const auto m = parse_doubles(e->value, L.ndims * L.ndims, {file, e->key});
    for (int col = 0; col < std::min(L.ndims, 3); ++col)  // group `col` of ndims numbers = column `col`
      for (int row = 0; row < std::min(L.ndims, 3); ++row)
        direction(row, col) = m[static_cast<std::size_t>(col * L.ndims + row)];
  }
  if (const Entry* e = find(h, "Offset")) L.origin_mm = vector3(parse_doubles(e->value, L.ndims, {file, e->key}), 0.0);
  if (const Entry* e = find(h, "CenterOfRotation")) parse_doubles(e->value, L.ndims, {file, e->key});
  for (const char* key : {"ElementMin", "ElementMax"})
    if (const Entry* e = find(h, key)) parse_double(e->value, {file, e->key});
  const Eigen::Vector3d s = vector3(spacing, 1.0);
  L.axes_mm = direction * s.asDiagonal();

  if (const Entry* e = find(h, "SIVUnit")) L.unit = e->value;
  return L;
}

// Where the samples are

struct DataFiles {
  bool is_local = false;
  std::uint64_t count = 0;           // separate files (0 when local)
  std::uint64_t bytes_per_file = 0;  // sample bytes in each
  std::vector<fs::path> files;       // one file or a LIST; empty for a pattern
  std::string pattern;               // printf-style name, numbered first, first + step, ...
  std::int64_t first = 0, step = 1;
};

// Formats a MetaIO file-name pattern ("slice%03d.raw") with `index`. Only %d/%i/%u with an optional '0' flag
// and a width are accepted (and "%%"), exactly one conversion: the pattern comes from the file, so it never
// reaches printf.
std::string format_pattern(std::string_view pattern, std::int64_t index, const fs::path& file, const std::string& key) {
  std::string out;
  int conversions = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      out.push_back(pattern[i]);
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      out.push_back('%');
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    const bool zero = j < pattern.size() && pattern[j] == '0';
    if (zero) ++j;
    int width = 0;
    while (j < pattern.size() && pattern[j] >= '0' && pattern[j] <= '9') {
      width = width * 10 + (pattern[j] - '0');
      if (width > 64) throw InputError(file, key, "file-name pattern has a field width over 64");
      ++j;
    }
    if (j >= pattern.size() || (pattern[j] != 'd' && pattern[j] != 'i' && pattern[j] != 'u'))
      throw InputError(file, key, "file-name pattern \"" + std::string(pattern) +
                                      "\" may only use %d, %i or %u (with an optional 0 flag and width)");
    if (++conversions > 1)
      throw InputError(file, key, "file-name pattern \"" + std::string(pattern) + "\" has more than one number");
    const unsigned long long magnitude = index < 0 ? static_cast<unsigned long long>(-(index + 1)) + 1ULL
                                                   : static_cast<unsigned long long>(index);
    const std::string digits = std::to_string(magnitude);
    const std::string sign = index < 0 ? "-" : "";
    const std::size_t used = sign.size() + digits.size();
    const std::size_t pad = static_cast<std::size_t>(width) > used ? static_cast<std::size_t>(width) - used : 0;
    out += zero ? sign + std::string(pad, '0') + digits : std::string(pad, ' ') + sign + digits;
    i = j;
  }
  if (conversions != 1)
    throw InputError(file, key, "file-name pattern \"" + std::string(pattern) + "\" has no %d for the slice number");
  return out;
}

fs::path data_path(const fs::path& header, std::string_view name, const std::string& key) {
  if (name.find('\0') != std::string_view::npos) throw InputError(header, key, "data file name contains a NUL byte");
  return header.parent_path() / fs::path(std::string(name));
}

// Product of dims[from..to), already known to fit (checked_voxel_bytes bounded the whole product).
std::uint64_t product(const std::vector<std::int64_t>& dims, int from, int to) {
  std::uint64_t p = 1;
  for (int a = from; a < to; ++a) p *= static_cast<std::uint64_t>(dims[static_cast<std::size_t>(a)]);
  return p;
}

DataFiles locate_data(const Header& h, std::span<const std::byte> header_bytes, const Layout& L,
                      std::uint64_t total_bytes, const fs::path& file) {
  const Entry& e = *find(h, "ElementDataFile");
  const std::string& key = e.key;
  const auto words = split_whitespace(e.value);
  if (words.empty()) throw InputError(file, key, "empty; expected LOCAL, a file name, LIST or a file-name pattern");
  const std::size_t sample = scalar_size(L.type);
  DataFiles d;
  const std::string_view rest(reinterpret_cast<const char*>(header_bytes.data()) + h.data_offset,
                              header_bytes.size() - h.data_offset);

  // LOCAL: the samples follow the header line
  if (to_lower(e.value) == "local") {
    d.is_local = true;
    return d;
  }

  // Everything else reads separate files, so the header must end here
  auto no_trailing_text = [&] {
    if (!trim(rest).empty())
      throw InputError(file, key, "text follows the ElementDataFile line, which must end the header");
  };

  // LIST [subdim]: one file name per line after the header, each file a slab of `subdim` dimensions
  if (to_lower(words[0]) == "list") {
    if (words.size() > 2) throw InputError(file, key, "expected \"LIST\" or \"LIST <dimensions per file>\"");
    int subdim = L.ndims - 1;
    if (words.size() == 2) {
      std::string_view w = words[1];
      if (!w.empty() && (w.back() == 'D' || w.back() == 'd')) w.remove_suffix(1);
      const std::int64_t v = parse_int(w, {file, key});
      if (v < 0) throw InputError(file, key, "negative dimensions per file: " + std::string(words[1]));
      if (v > 0 && v <= L.ndims) subdim = static_cast<int>(v);  // MetaIO: 0 or too large means ndims - 1
    }
    const std::uint64_t file_count = product(L.dims, subdim, L.ndims);
    d.bytes_per_file = product(L.dims, 0, subdim) * sample;
    std::size_t pos = 0;
    while (pos < rest.size()) {
      const std::size_t eol = rest.find('\n', pos);
      const std::size_t end = eol == std::string_view::npos ? rest.size() : eol;
      const std::string_view name = trim(rest.substr(pos, end - pos));
      pos = eol == std::string_view::npos ? rest.size() : eol + 1;
      if (name.empty()) continue;
      if (d.files.size() == file_count)
        throw InputError(file, key, "LIST names more than the " + std::to_string(file_count) + " files DimSize asks for");
      d.files.push_back(data_path(file, name, key));
    }
    if (d.files.size() != file_count)
      throw InputError(file, key,
                       "LIST names " + std::to_string(d.files.size()) + " files, DimSize asks for " +
                           std::to_string(file_count));
    d.count = file_count;
    return d;
  }
  no_trailing_text();

  // Pattern "name%03d.raw [min [max [step]]]": one file per slice (MetaIO's defaults: from 1, step 1)
  if (words[0].find('%') != std::string_view::npos) {
    if (words.size() > 4)
      throw InputError(file, key, "expected \"pattern min max step\"; file-name patterns with spaces are not supported");
    const std::int64_t slices = L.dims[static_cast<std::size_t>(L.ndims - 1)];
    const std::int64_t first = words.size() >= 2 ? parse_int(words[1], {file, key}) : 1;
    const std::int64_t step = words.size() >= 4 ? parse_int(words[3], {file, key}) : 1;
    if (step == 0) throw InputError(file, key, "the step of the file numbers is zero");
    std::int64_t last = 0;
    if (words.size() >= 3) {
      last = parse_int(words[2], {file, key});
    } else if (__builtin_add_overflow(first, slices - 1, &last)) {
      throw InputError(file, key, "file numbers overflow");
    }
    std::int64_t span = 0;
    if (__builtin_sub_overflow(last, first, &span)) throw InputError(file, key, "file numbers overflow");
    // Files named: floor(span / step) + 1 when span and step share their sign; magnitudes avoid overflow
    auto magnitude = [](std::int64_t v) {
      return v < 0 ? static_cast<std::uint64_t>(-(v + 1)) + 1u : static_cast<std::uint64_t>(v);
    };
    const bool backwards = span != 0 && (span < 0) != (step < 0);
    const std::uint64_t steps = backwards ? 0 : magnitude(span) / magnitude(step);
    const std::uint64_t count = backwards ? 0 : steps + 1;  // steps <= 2^63: no overflow
    if (count != static_cast<std::uint64_t>(slices))
      throw InputError(file, key,
                       "numbers " + std::to_string(first) + " to " + std::to_string(last) + " in steps of " +
                           std::to_string(step) + " name " + std::to_string(count) + " files, DimSize asks for " +
                           std::to_string(slices) + " slices");
    d.bytes_per_file = product(L.dims, 0, L.ndims - 1) * sample;
    d.count = count;
    d.pattern = std::string(words[0]);
    d.first = first;
    d.step = step;
    format_pattern(d.pattern, first, file, key);  // a bad pattern fails before any file is read
    return d;
  }

  // One separate file (the whole value: names may hold spaces)
  d.files.push_back(data_path(file, e.value, key));
  d.count = 1;
  d.bytes_per_file = total_bytes;
  return d;
}

// The path of separate data file number `i` (0-based).
fs::path data_file_at(const DataFiles& d, std::uint64_t i, const fs::path& header, const std::string& key) {
  if (d.pattern.empty()) return d.files[static_cast<std::size_t>(i)];
  const std::int64_t number = d.first + static_cast<std::int64_t>(i) * d.step;  // within [first, last]
  return data_path(header, format_pattern(d.pattern, number, header, key), key);
}

// Raw samples must fill the data exactly: fewer bytes is a truncated file, more is an error too.
void check_raw_size(std::uint64_t actual, std::uint64_t expected, ScalarType type, const DataSource& source) {
  if (actual != expected)
    throw InputError(source.file, source.field,
                     std::string(actual < expected ? "data are truncated: " : "too many data: ") +
                         std::to_string(actual) + " bytes of samples, expected " + std::to_string(expected) +
                         " (DimSize x " + std::string(long_name(type)) + ")");
}

// Takes exactly `expected` sample bytes out of one data stream (a data file's content, or what follows the
// header of a LOCAL file): skips HeaderSize bytes or keeps the last bytes (-1), inflates when compressed, and
// appends them to `out`. Errors name `source`; CompressedDataSize is checked only when `check_compressed_size`.
void append_samples(std::span<const std::byte> content, std::uint64_t expected, const Layout& L,
                    bool check_compressed_size, const DataSource& source, const fs::path& header,
                    std::vector<std::byte>& out) {
  std::span<const std::byte> stream;
  const std::uint64_t declared = check_compressed_size ? L.compressed_size.value_or(0) : 0;  // 0 = not declared
  if (L.header_size == -1) {
    const std::uint64_t tail = L.compressed ? declared : expected;
    if (L.compressed && declared == 0)
      throw InputError(header, "HeaderSize", "-1 (data at the end) needs CompressedDataSize for compressed data");
    if (content.size() < tail)
      throw InputError(source.file, source.field,
                       "data are truncated: " + std::to_string(content.size()) + " bytes, expected at least " +
                           std::to_string(tail));
    stream = content.last(static_cast<std::size_t>(tail));
  } else {
    const auto skip = static_cast<std::uint64_t>(L.header_size);
    if (content.size() < skip)
      throw InputError(source.file, source.field,
                       "data file holds " + std::to_string(content.size()) + " bytes, fewer than HeaderSize (" +
                           std::to_string(skip) + ")");
    stream = content.subspan(static_cast<std::size_t>(skip));
  }

  if (!L.compressed) {
    check_raw_size(stream.size(), expected, L.type, source);
    out.insert(out.end(), stream.begin(), stream.end());
    return;
  }
  if (declared != 0 && stream.size() != declared)
    throw InputError(header, "CompressedDataSize",
                     "declares " + std::to_string(declared) + " compressed bytes, the data hold " +
                         std::to_string(stream.size()));
  const std::vector<std::byte> inflated = inflate_exact(stream, expected, source);
  out.insert(out.end(), inflated.begin(), inflated.end());
}

// Reads one separate data file, refusing what is not a plain file and, for raw samples, a wrong size before
// reading anything.
std::vector<std::byte> read_data_file(const fs::path& path, std::uint64_t expected, const Layout& L,
                                      const fs::path& header, const std::string& key, const DataSource& source) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status))
    throw InputError(header, key, "data file \"" + path.string() + "\" does not exist");
  if (!fs::is_regular_file(status))
    throw InputError(header, key, "data file \"" + path.string() + "\" is not a regular file");
  const std::uint64_t size = fs::file_size(path, ec);
  if (!ec && !L.compressed) {
    const std::uint64_t skip = L.header_size > 0 ? static_cast<std::uint64_t>(L.header_size) : 0;
    std::uint64_t needed = 0;
    const bool overflow = __builtin_add_overflow(skip, expected, &needed);
    const bool too_small = overflow || size < needed;
    const bool too_big = L.header_size >= 0 && size > needed;
    if (too_small || too_big)
      throw InputError(source.file, source.field,
                       std::string(too_small ? "data are truncated: " : "too many data: ") + "the file holds " +
                           std::to_string(size) + " bytes, expected " +
                           (skip > 0 ? std::to_string(skip) + " (HeaderSize) + " : std::string()) +
                           std::to_string(expected) + (L.header_size == -1 ? " or more" : ""));
  }
  return read_file(path);
}

// Writing

std::string format_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string format_numbers(std::initializer_list<double> values) {
  std::string out;
  for (const double v : values) {
    if (!out.empty()) out += ' ';
    out += format_number(v);
  }
  return out;
}

std::string_view met_type_name(ScalarType type) {
  switch (type) {
    case ScalarType::U8: return "MET_UCHAR";
    case ScalarType::I8: return "MET_CHAR";
    case ScalarType::U16: return "MET_USHORT";
    case ScalarType::I16: return "MET_SHORT";
    case ScalarType::U32: return "MET_UINT";
    case ScalarType::I32: return "MET_INT";
    case ScalarType::F32: return "MET_FLOAT";
    case ScalarType::F64: return "MET_DOUBLE";
  }
  throw Error("MetaImage: bad scalar type");
}

// ITK's AnatomicalOrientation acronym: for each index axis, the side it comes FROM (identity LPS = "RAI").
// The best-matching permutation of world axes is taken, so an oblique matrix still gives three distinct letters.
std::string orientation_acronym(const Eigen::Matrix3d& direction) {
  static constexpr char kFrom[3][2] = {{'R', 'L'}, {'A', 'P'}, {'I', 'S'}};  // [world axis][negative]
  std::array<int, 3> perm{0, 1, 2}, best = perm;
  double best_score = -1;
  do {
    const double score = std::abs(direction(perm[0], 0)) + std::abs(direction(perm[1], 1)) + std::abs(direction(perm[2], 2));
    if (score > best_score) best_score = score, best = perm;
  } while (std::next_permutation(perm.begin(), perm.end()));
  std::string out;
  for (int c = 0; c < 3; ++c) out.push_back(kFrom[best[c]][direction(best[c], c) < 0 ? 1 : 0]);
  return out;
}

}  // namespace

Volume read_metaimage(const std::filesystem::path& path, const ReadOptions& options) {
  // The header first (up to the ElementDataFile line), so a huge or endless file is refused for what it
  // declares before its data are read.
  {
    constexpr std::size_t kMaxHeaderBytes = 16u << 20;
    const std::string head = read_file_start(path, kMaxHeaderBytes, "ElementDataFile", [](std::string_view t) {
      for (std::size_t pos = 0; pos < t.size();) {
        const std::size_t eol = t.find('\n', pos);
        if (eol == std::string_view::npos) break;
        const std::string_view line = t.substr(pos, eol - pos);
        const std::size_t eq = line.find('=');
        if (eq != std::string_view::npos && canonical_key(trim(line.substr(0, eq))) == std::string_view("ElementDataFile"))
          return eol + 1;
        pos = eol + 1;
      }
      return std::string::npos;
    });
    const Header early = parse_header(std::as_bytes(std::span(head.data(), head.size())), path);
    const Layout L = interpret(early, path);
    const std::uint64_t total = checked_voxel_bytes(L.size, L.type, options, path, "DimSize");
    std::error_code ec;
    const bool local = to_lower(require(early, "ElementDataFile", path).value) == "local";
    const auto size = std::filesystem::file_size(path, ec);
    if (local && !ec && !L.compressed && L.header_size == 0) check_raw_size(size - head.size(), total, L.type, {path, "ElementDataFile"});
  }
  const std::vector<std::byte> bytes = read_file(path);
  const Header header = parse_header(bytes, path);
  const Layout L = interpret(header, path);
  if (L.header_size > 0 && to_lower(require(header, "ElementDataFile", path).value) == "local")
    throw InputError(path, find(header, "HeaderSize")->key,
                     "a positive HeaderSize with LOCAL data is ambiguous (MetaIO versions count it from different "
                     "places); only -1 is accepted");

  // Size, before anything is allocated
  const std::uint64_t total = checked_voxel_bytes(L.size, L.type, options, path, "DimSize");
  Volume volume;
  set_geometry_from_axes(volume, L.axes_mm, L.origin_mm, path, "TransformMatrix");
  const DataFiles data = locate_data(header, bytes, L, total, path);
  const std::string& key = find(header, "ElementDataFile")->key;

  // The samples
  if (data.is_local) {
    const auto rest = std::span<const std::byte>(bytes).subspan(header.data_offset);
    const DataSource source{path, key};
    if (!L.compressed && L.header_size == 0) {
      check_raw_size(rest.size(), total, L.type, source);
      volume.voxels = decode_voxels(rest, L.type, L.size, L.order, source);  // no copy
    } else {
      std::vector<std::byte> samples;
      append_samples(rest, total, L, true, source, path, samples);
      volume.voxels = decode_voxels(samples, L.type, L.size, L.order, source);
    }
  } else {
    std::vector<std::byte> samples;
    samples.reserve(static_cast<std::size_t>(total));
    const bool single = data.count == 1 && data.pattern.empty();
    for (std::uint64_t i = 0; i < data.count; ++i) {
      const fs::path file = data_file_at(data, i, path, key);
      const DataSource source{path, key + " \"" + file.string() + "\""};  // header, key and the data file
      const std::vector<std::byte> content = read_data_file(file, data.bytes_per_file, L, path, key, source);
      append_samples(content, data.bytes_per_file, L, single, source, path, samples);
    }
    volume.voxels = decode_voxels(samples, L.type, L.size, L.order, DataSource{path, key});
  }
  volume.unit = L.unit;
  volume.source_path = path;
  return volume;
}

void write_metaimage(const Volume& volume, const std::filesystem::path& path, bool compress) {
  const std::string ext = to_lower(path.extension().string());
  if (ext != ".mha" && ext != ".mhd")
    throw InputError(path, "", "a MetaImage file name ends in .mha (data inside) or .mhd (data beside it)");
  const bool local = ext == ".mha";
  if (!volume.spacing_mm.allFinite() || !volume.direction.allFinite() || !volume.origin_mm.allFinite())
    throw InputError(path, "TransformMatrix", "the volume's spacing, direction or origin is not finite");
  if (volume.unit.find_first_of("\r\n") != std::string::npos || trim(volume.unit) != volume.unit)
    throw InputError(path, "SIVUnit", "the unit \"" + volume.unit + "\" has a line break or surrounding spaces");
  const std::string data_name = path.stem().string() + (compress ? ".zraw" : ".raw");
  if (!local && (data_name.find_first_of("%\r\n") != std::string::npos || trim(data_name) != data_name ||
                 data_name.starts_with("LIST")))
    throw InputError(path, "ElementDataFile",
                     "the data file name \"" + data_name + "\" would be misread (a %, a line break, surrounding "
                     "spaces or a leading LIST, as MetaIO reads it); choose another name or write .mha");

  // Samples: little-endian, optionally deflated
  const auto host = voxel_bytes(volume);
  std::vector<std::byte> payload(host.begin(), host.end());
  if (kHostByteOrder != ByteOrder::Little) swap_bytes_inplace(payload, scalar_size(volume.type()));
  if (compress) payload = deflate_bytes(payload, DeflateFormat::Zlib);

  // Header, keys in the order ITK writes them
  const Eigen::Matrix3d& d = volume.direction;
  const Eigen::Vector3d& s = volume.spacing_mm;
  const Eigen::Vector3d& o = volume.origin_mm;
  const Size3 n = volume.size();
  std::string h;
  h += "ObjectType = Image\n";
  h += "NDims = 3\n";
  h += "BinaryData = True\n";
  h += "BinaryDataByteOrderMSB = False\n";
  h += std::string("CompressedData = ") + (compress ? "True" : "False") + "\n";
  if (compress) h += "CompressedDataSize = " + std::to_string(payload.size()) + "\n";
  h += "TransformMatrix = " +
       format_numbers({d(0, 0), d(1, 0), d(2, 0), d(0, 1), d(1, 1), d(2, 1), d(0, 2), d(1, 2), d(2, 2)}) + "\n";
  h += "Offset = " + format_numbers({o.x(), o.y(), o.z()}) + "\n";
  h += "CenterOfRotation = 0 0 0\n";
  h += "AnatomicalOrientation = " + orientation_acronym(d) + "\n";
  h += "ElementSpacing = " + format_numbers({s.x(), s.y(), s.z()}) + "\n";
  h += "DimSize = " + std::to_string(n.x) + " " + std::to_string(n.y) + " " + std::to_string(n.z) + "\n";
  h += "ElementType = " + std::string(met_type_name(volume.type())) + "\n";
  if (!volume.unit.empty()) h += "SIVUnit = " + volume.unit + "\n";
  h += "ElementDataFile = " + (local ? std::string("LOCAL") : data_name) + "\n";

  if (local) {
    std::vector<std::byte> file;
    file.reserve(h.size() + payload.size());
    append_text(file, h);
    file.insert(file.end(), payload.begin(), payload.end());
    write_file_atomic(path, file);
    return;
  }
  std::vector<PendingFile> files(2);
  files[0].path = path.parent_path() / data_name;
  files[0].bytes = std::move(payload);
  files[1].path = path;
  append_text(files[1].bytes, h);
  write_files_atomic(files);
}

}  // namespace siv
