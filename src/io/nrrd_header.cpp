// Parsing of NRRD headers (NRRD0001–NRRD0005, teem's format specification): fields, key/value pairs,
// per-axis vectors, and the location of the data (attached, one detached file, a LIST or a pattern).
#include "io/nrrd_header.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"
#include "io/text_fields.h"

namespace siv {
namespace {

// Field names compared without spaces and case: "space directions" == "spacedirections".
std::string canonical_field(std::string_view name) {
  std::string out;
  for (char c : name)
    if (c != ' ' && c != '\t') out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

const std::set<std::string>& known_fields() {
  static const std::set<std::string> fields = {
      "dimension", "type",       "blocksize",  "encoding",   "endian",          "content",       "min",
      "max",       "oldmin",     "oldmax",     "datafile",   "lineskip",        "byteskip",      "number",
      "sampleunits", "space",    "spacedimension", "spaceunits", "spaceorigin", "spacedirections",
      "measurementframe", "sizes", "spacings", "thicknesses", "axismins", "axismaxs", "centers",
      "centerings", "labels",    "units",      "kinds"};
  return fields;
}

std::optional<ScalarType> parse_nrrd_type(std::string_view text) {
  static const std::pair<const char*, ScalarType> names[] = {
      {"signed char", ScalarType::I8},         {"int8", ScalarType::I8},
      {"int8_t", ScalarType::I8},              {"uchar", ScalarType::U8},
      {"unsigned char", ScalarType::U8},       {"uint8", ScalarType::U8},
      {"uint8_t", ScalarType::U8},             {"short", ScalarType::I16},
      {"short int", ScalarType::I16},          {"signed short", ScalarType::I16},
      {"signed short int", ScalarType::I16},   {"int16", ScalarType::I16},
      {"int16_t", ScalarType::I16},            {"ushort", ScalarType::U16},
      {"unsigned short", ScalarType::U16},     {"unsigned short int", ScalarType::U16},
      {"uint16", ScalarType::U16},             {"uint16_t", ScalarType::U16},
      {"int", ScalarType::I32},                {"signed int", ScalarType::I32},
      {"int32", ScalarType::I32},              {"int32_t", ScalarType::I32},
      {"uint", ScalarType::U32},               {"unsigned int", ScalarType::U32},
      {"uint32", ScalarType::U32},             {"uint32_t", ScalarType::U32},
      {"float", ScalarType::F32},              {"double", ScalarType::F64}};
  const std::string t = to_lower(trim(text));
  for (const auto& [name, type] : names)
    if (t == name) return type;
  return std::nullopt;
}

// Parses "(1,0,0) none (0,0.5,0)" into per-axis vectors of `dim` components (nullopt for "none").
std::vector<std::optional<Eigen::VectorXd>> parse_vectors(std::string_view text, int dim, const FieldRef& where) {
  std::vector<std::optional<Eigen::VectorXd>> out;
  std::size_t i = 0;
  while (true) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i >= text.size()) break;
    if (text.compare(i, 4, "none") == 0) {
      out.emplace_back(std::nullopt);
      i += 4;
      continue;
    }
    if (text[i] != '(') throw InputError(where.file, where.field, "expected a vector like (1,0,0) or \"none\"");
    const std::size_t close = text.find(')', i);
    if (close == std::string_view::npos) throw InputError(where.file, where.field, "vector without closing ')'");
    std::string inner(text.substr(i + 1, close - i - 1));
    std::replace(inner.begin(), inner.end(), ',', ' ');
    const auto words = split_whitespace(inner);
    if (static_cast<int>(words.size()) != dim)
      throw InputError(where.file, where.field,
                       "vector has " + std::to_string(words.size()) + " components, space dimension is " +
                           std::to_string(dim));
    Eigen::VectorXd v(dim);
    bool all_nan = true;
    for (int c = 0; c < dim; ++c) {
      if (to_lower(words[static_cast<std::size_t>(c)]) == "nan") {
        v[c] = std::nan("");
        continue;
      }
      all_nan = false;
      v[c] = parse_double(words[static_cast<std::size_t>(c)], where);
    }
    if (all_nan)
      out.emplace_back(std::nullopt);
    else if (!v.allFinite())
      throw InputError(where.file, where.field, "vector mixes NaN and numbers");
    else
      out.emplace_back(v);
    i = close + 1;
  }
  return out;
}

int space_dimension_of(const std::string& space) {
  static const std::pair<const char*, int> spaces[] = {
      {"right-anterior-superior", 3}, {"ras", 3}, {"left-anterior-superior", 3}, {"las", 3},
      {"left-posterior-superior", 3}, {"lps", 3}, {"scanner-xyz", 3}, {"3d-right-handed", 3},
      {"3d-left-handed", 3}, {"right-anterior-superior-time", 4}, {"rast", 4},
      {"left-anterior-superior-time", 4}, {"last", 4}, {"left-posterior-superior-time", 4}, {"lpst", 4},
      {"scanner-xyz-time", 4}, {"3d-right-handed-time", 4}, {"3d-left-handed-time", 4}};
  for (const auto& [name, dim] : spaces)
    if (space == name) return dim;
  return 0;
}

NrrdEncoding parse_encoding(std::string_view text, const FieldRef& where) {
  const std::string e = to_lower(trim(text));
  if (e == "raw") return NrrdEncoding::Raw;
  if (e == "gz" || e == "gzip") return NrrdEncoding::Gzip;
  if (e == "bz2" || e == "bzip2") return NrrdEncoding::Bzip2;
  if (e == "txt" || e == "text" || e == "ascii") return NrrdEncoding::Ascii;
  if (e == "hex") return NrrdEncoding::Hex;
  throw InputError(where.file, where.field,
                   "unknown encoding \"" + std::string(trim(text)) + "\" (SIV reads raw, gzip, bzip2, ascii, hex)");
}

// Replaces the one integer conversion of a validated pattern ("%d", "%03d", "%%" for '%') by n.
std::string format_file_number(const std::string& fmt, std::int64_t n) {
  std::string out;
  for (std::size_t i = 0; i < fmt.size(); ++i) {
    if (fmt[i] != '%') {
      out += fmt[i];
      continue;
    }
    if (fmt[i + 1] == '%') {
      out += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    const bool zero = fmt[j] == '0';
    std::size_t width = 0;
    while (std::isdigit(static_cast<unsigned char>(fmt[j]))) width = width * 10 + static_cast<std::size_t>(fmt[j++] - '0');
    std::string digits = std::to_string(n < 0 ? -n : n);
    const std::size_t sign = n < 0 ? 1 : 0;
    if (digits.size() + sign < width) digits.insert(0, width - digits.size() - sign, zero ? '0' : ' ');
    if (n < 0) digits.insert(zero ? 0 : digits.find_first_not_of(' '), 1, '-');
    out += digits;
    i = j;
  }
  return out;
}

// Expands "data file: fmt min max step [subdim]" into file names.
std::vector<std::string> expand_pattern(const std::vector<std::string_view>& words, const FieldRef& where,
                                        int& subdim) {
  if (words.size() < 4 || words.size() > 5)
    throw InputError(where.file, where.field, "a file pattern needs: <format> <min> <max> <step> [<subdim>]");
  const std::string fmt(words[0]);
  // Exactly one integer conversion (%d, %03d, %i, %u), no other '%' except "%%".
  int conversions = 0;
  for (std::size_t i = 0; i < fmt.size(); ++i) {
    if (fmt[i] != '%') continue;
    if (i + 1 < fmt.size() && fmt[i + 1] == '%') {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j < fmt.size() && std::isdigit(static_cast<unsigned char>(fmt[j]))) ++j;
    if (j >= fmt.size() || (fmt[j] != 'd' && fmt[j] != 'i' && fmt[j] != 'u') || j - i > 4)
      throw InputError(where.file, where.field, "the file pattern may hold only one integer conversion like %03d");
    ++conversions;
  }
  if (conversions != 1)
    throw InputError(where.file, where.field, "the file pattern must hold exactly one integer conversion like %03d");
  const std::int64_t lo = parse_int(words[1], where), hi = parse_int(words[2], where),
                     step = parse_int(words[3], where);
  if (step == 0 || (step > 0 && lo > hi) || (step < 0 && lo < hi))
    throw InputError(where.file, where.field, "the pattern's min, max and step give no file");
  if (words.size() == 5) subdim = static_cast<int>(parse_int(words[4], where));
  std::vector<std::string> names;
  for (std::int64_t n = lo; step > 0 ? n <= hi : n >= hi; n += step) {
    if (names.size() >= (1u << 20)) throw InputError(where.file, where.field, "the pattern names more than 2^20 files");
    names.push_back(format_file_number(fmt, n));
  }
  return names;
}

}  // namespace

std::string_view nrrd_encoding_name(NrrdEncoding e) {
  switch (e) {
    case NrrdEncoding::Raw: return "raw";
    case NrrdEncoding::Gzip: return "gzip";
    case NrrdEncoding::Bzip2: return "bzip2";
    case NrrdEncoding::Ascii: return "ascii";
    case NrrdEncoding::Hex: return "hex";
  }
  return "raw";
}

std::string_view nrrd_type_name(ScalarType type) {
  switch (type) {
    case ScalarType::U8: return "uchar";
    case ScalarType::I8: return "signed char";
    case ScalarType::U16: return "ushort";
    case ScalarType::I16: return "short";
    case ScalarType::U32: return "uint";
    case ScalarType::I32: return "int";
    case ScalarType::F32: return "float";
    case ScalarType::F64: return "double";
  }
  return "?";
}

NrrdHeader parse_nrrd_header(std::string_view text, const std::filesystem::path& file) {
  NrrdHeader h;
  // Magic: "NRRD000X" on the first line.
  if (text.size() < 8 || text.substr(0, 7) != "NRRD000" || text[7] < '1' || text[7] > '5')
    throw InputError(file, "magic", "not a NRRD file (the first line must be NRRD0001 .. NRRD0005)");
  h.version = text[7] - '0';
  std::size_t pos = text.find('\n');
  if (pos == std::string_view::npos) throw InputError(file, "header", "the header ends after the magic line");
  ++pos;

  // Read "field: value" and "key:=value" lines up to a blank line or the end of the text.
  std::set<std::string> seen;
  std::set<std::string> keys;  // of key_values: a set, not a scan (65535 segments write 590k keys)
  std::vector<std::pair<std::string, std::string>> fields;  // canonical name, value
  std::vector<std::string> list_files;
  bool in_list = false, ended_by_blank = false;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    const bool last_line = eol == std::string_view::npos;
    if (last_line) eol = text.size();
    std::string_view line = text.substr(pos, eol - pos);
    pos = last_line ? text.size() : eol + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) {
      ended_by_blank = true;
      break;
    }
    if (in_list) {  // every remaining line of the header names one data file
      list_files.emplace_back(trim(line));
      continue;
    }
    if (line.front() == '#') continue;
    const std::size_t kv = line.find(":=");
    const std::size_t colon = line.find(": ");
    if (kv != std::string_view::npos && (colon == std::string_view::npos || kv < colon)) {
      std::string key(line.substr(0, kv));
      if (!keys.insert(key).second) throw InputError(file, key, "key/value pair repeated");
      h.key_values.emplace_back(key, std::string(line.substr(kv + 2)));
      continue;
    }
    if (colon == std::string_view::npos)
      throw InputError(file, std::string(line.substr(0, 40)), "header line is neither \"field: value\" nor \"key:=value\"");
    const std::string name = canonical_field(line.substr(0, colon));
    const std::string shown(trim(line.substr(0, colon)));
    if (!known_fields().count(name)) throw InputError(file, shown, "unknown NRRD field");
    if (!seen.insert(name).second) throw InputError(file, shown, "field repeated");
    std::string value(trim(line.substr(colon + 2)));
    if (name == "datafile" && (value == "LIST" || value.rfind("LIST ", 0) == 0)) {
      in_list = true;
      const auto words = split_whitespace(value);
      if (words.size() > 2) throw InputError(file, shown, "LIST takes at most one argument, the subdimension");
      if (words.size() == 2) h.data_subdimension = static_cast<int>(parse_int(words[1], {file, shown}));
    }
    fields.emplace_back(name, std::move(value));
  }
  h.data_offset = pos;

  auto find = [&](const std::string& name) -> const std::string* {
    for (const auto& [n, v] : fields)
      if (n == name) return &v;
    return nullptr;
  };
  auto require = [&](const std::string& name, const std::string& shown) -> const std::string& {
    const std::string* v = find(name);
    if (!v) throw InputError(file, shown, "required field is missing");
    return *v;
  };

  // The basic fields: dimension, type, sizes, encoding, endian.
  h.dimension = static_cast<int>(parse_int(require("dimension", "dimension"), {file, "dimension"}));
  if (h.dimension < 1 || h.dimension > 16)
    throw InputError(file, "dimension", "must lie in 1..16, found " + std::to_string(h.dimension));
  const std::string& type_text = require("type", "type");
  const auto type = parse_nrrd_type(type_text);
  if (!type) {
    const std::string t = to_lower(type_text);
    const bool is_64 = t.find("long") != std::string::npos || t.find("64") != std::string::npos;
    throw InputError(file, "type",
                     "unsupported type \"" + type_text + "\"" +
                         (is_64 ? " (64-bit integers are not supported; convert to int32 or double)" : ""));
  }
  h.type = *type;
  h.sizes = parse_ints(require("sizes", "sizes"), h.dimension, {file, "sizes"});
  for (std::size_t a = 0; a < h.sizes.size(); ++a)
    if (h.sizes[a] < 1)
      throw InputError(file, "sizes", "axis " + std::to_string(a) + " has size " + std::to_string(h.sizes[a]));
  h.encoding = parse_encoding(require("encoding", "encoding"), {file, "encoding"});
  if (const std::string* e = find("endian")) {
    const std::string v = to_lower(*e);
    if (v == "little")
      h.endian = ByteOrder::Little;
    else if (v == "big")
      h.endian = ByteOrder::Big;
    else
      throw InputError(file, "endian", "must be \"little\" or \"big\", found \"" + *e + "\"");
  } else if (scalar_size(h.type) > 1 && h.encoding != NrrdEncoding::Ascii) {
    throw InputError(file, "endian", "required field is missing (type " + type_text + " has more than one byte)");
  }

  // Geometry.
  if (const std::string* s = find("space")) {
    h.space = to_lower(*s);
    h.space_dimension = space_dimension_of(h.space);
    if (h.space_dimension == 0) throw InputError(file, "space", "unknown space \"" + *s + "\"");
    if (find("spacedimension")) throw InputError(file, "space dimension", "must not be given together with \"space\"");
  } else if (const std::string* sd = find("spacedimension")) {
    h.space_dimension = static_cast<int>(parse_int(*sd, {file, "space dimension"}));
    if (h.space_dimension < 1 || h.space_dimension > 8)
      throw InputError(file, "space dimension", "must lie in 1..8");
  }
  if (const std::string* d = find("spacedirections")) {
    if (h.space_dimension == 0) throw InputError(file, "space directions", "needs \"space\" or \"space dimension\"");
    h.space_directions = parse_vectors(*d, h.space_dimension, {file, "space directions"});
    if (static_cast<int>(h.space_directions.size()) != h.dimension)
      throw InputError(file, "space directions",
                       "has " + std::to_string(h.space_directions.size()) + " entries, dimension is " +
                           std::to_string(h.dimension));
  }
  if (const std::string* o = find("spaceorigin")) {
    if (h.space_dimension == 0) throw InputError(file, "space origin", "needs \"space\" or \"space dimension\"");
    auto v = parse_vectors(*o, h.space_dimension, {file, "space origin"});
    if (v.size() != 1) throw InputError(file, "space origin", "expected one vector");
    h.space_origin = v[0];
  }
  if (const std::string* sp = find("spacings")) {
    if (find("spacedirections")) throw InputError(file, "spacings", "must not be given together with \"space directions\"");
    const auto words = split_whitespace(*sp);
    if (static_cast<int>(words.size()) != h.dimension)
      throw InputError(file, "spacings", "expected " + std::to_string(h.dimension) + " values");
    for (const auto w : words)
      h.spacings.push_back(to_lower(w) == "nan" ? std::nan("") : parse_double(w, {file, "spacings"}));
  }
  if (const std::string* k = find("kinds")) {
    for (const auto w : split_whitespace(*k)) h.kinds.push_back(to_lower(w));
    if (static_cast<int>(h.kinds.size()) != h.dimension)
      throw InputError(file, "kinds", "expected " + std::to_string(h.dimension) + " entries");
  }
  if (const std::string* u = find("sampleunits")) {
    h.sample_units = *u;
    if (h.sample_units.size() >= 2 && h.sample_units.front() == '"' && h.sample_units.back() == '"')
      h.sample_units = h.sample_units.substr(1, h.sample_units.size() - 2);
  }

  // Where the data are.
  if (const std::string* ls = find("lineskip")) {
    h.line_skip = parse_int(*ls, {file, "line skip"});
    if (h.line_skip < 0) throw InputError(file, "line skip", "must be >= 0");
  }
  if (const std::string* bs = find("byteskip")) {
    h.byte_skip = parse_int(*bs, {file, "byte skip"});
    if (h.byte_skip < -1) throw InputError(file, "byte skip", "must be >= 0, or -1 for \"the last bytes of the file\"");
    if (h.byte_skip == -1 && h.encoding != NrrdEncoding::Raw)
      throw InputError(file, "byte skip", "-1 is only allowed with raw encoding");
  }
  if (const std::string* df = find("datafile")) {
    const std::filesystem::path folder = file.parent_path();
    std::vector<std::string> names;
    if (in_list) {
      names = list_files;
      if (names.empty()) throw InputError(file, "data file", "LIST names no files");
    } else {
      const auto words = split_whitespace(*df);
      if (words.size() > 1)
        names = expand_pattern(words, {file, "data file"}, h.data_subdimension);
      else
        names.emplace_back(*df);
    }
    for (const auto& n : names) {
      const std::filesystem::path p(n);
      h.data_files.push_back(p.is_absolute() ? p : folder / p);
    }
    if (h.data_subdimension < 0 || h.data_subdimension > h.dimension)
      throw InputError(file, "data file", "subdimension must lie in 1..dimension");
  } else if (!ended_by_blank) {
    throw InputError(file, "header", "the header has no blank line ending it and no \"data file\" field");
  }
  return h;
}

}  // namespace siv
