#include "io/json_reader.h"

#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "core/error.h"

namespace siv {

using json = nlohmann::json;

void JsonReader::fail(const std::string& path, const std::string& message) const { throw InputError(file, path, message); }

std::string JsonReader::join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

const char* JsonReader::type_name(const json& v) {
  switch (v.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: return "an integer";
    case json::value_t::number_float: return "a number";
    default: return "something else";
  }
}

void JsonReader::expect_object(const json& v, const std::string& path) const {
  if (!v.is_object()) fail(path, std::string("must be an object, found ") + type_name(v));
}

void JsonReader::only_keys(const json& obj, const std::string& path, std::initializer_list<const char*> allowed) const {
  for (const auto& [k, v] : obj.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || k == a;
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(join(path, k), "unknown key (allowed here: " + list + ")");
    }
  }
}

const json* JsonReader::optional(const json& obj, const char* key) {
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

const json& JsonReader::required(const json& obj, const std::string& path, const char* key) const {
  const json* v = optional(obj, key);
  if (!v) fail(join(path, key), "required key is missing");
  return *v;
}

std::string JsonReader::string(const json& v, const std::string& path) const {
  if (!v.is_string()) fail(path, std::string("must be a string, found ") + type_name(v));
  return v.get<std::string>();
}

bool JsonReader::boolean(const json& v, const std::string& path) const {
  if (!v.is_boolean()) fail(path, std::string("must be true or false, found ") + type_name(v));
  return v.get<bool>();
}

double JsonReader::number(const json& v, const std::string& path) const {
  if (!v.is_number()) fail(path, std::string("must be a number, found ") + type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(path, "must be a finite number");
  return d;
}

std::int64_t JsonReader::integer(const json& v, const std::string& path, std::int64_t lo, std::int64_t hi) const {
  if (!v.is_number_integer()) fail(path, std::string("must be an integer, found ") + type_name(v));
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    fail(path, "must lie in " + std::to_string(lo) + ".." + std::to_string(hi));
  const auto i = v.get<std::int64_t>();
  if (i < lo || i > hi) fail(path, "must lie in " + std::to_string(lo) + ".." + std::to_string(hi) + ", found " + std::to_string(i));
  return i;
}

const json& JsonReader::array(const json& v, const std::string& path) const {
  if (!v.is_array()) fail(path, std::string("must be an array, found ") + type_name(v));
  return v;
}

namespace {

// The first pass of parse_json_strict: a SAX handler that builds nothing and follows the key path, refusing
// repeated keys. (nlohmann's parse with a callback is quadratic in the length of an array of objects: after
// each object it scans the enclosing array for a discarded element, json_sax_dom_callback_parser::end_object;
// 200k operations took 17 s.)
struct StrictKeys {
  struct Frame {
    bool is_object = false;
    std::set<std::string> keys;
    std::string key;
    long index = -1;
  };
  const std::filesystem::path& file;
  std::vector<Frame> frames;

  std::string path_of() const {
    std::string p;
    for (const Frame& f : frames) {
      if (f.is_object) p += (p.empty() ? "" : ".") + f.key;
      else p += "[" + std::to_string(f.index) + "]";
    }
    return p;
  }
  // A scalar value: counts as an element of an enclosing array once read.
  bool value() {
    if (!frames.empty() && !frames.back().is_object) ++frames.back().index;
    return true;
  }
  bool start(bool is_object) {
    if (!frames.empty() && !frames.back().is_object) ++frames.back().index;
    frames.push_back({is_object, {}, {}, -1});
    return true;
  }
  bool null() { return value(); }
  bool boolean(bool) { return value(); }
  bool number_integer(json::number_integer_t) { return value(); }
  bool number_unsigned(json::number_unsigned_t) { return value(); }
  bool number_float(json::number_float_t, const json::string_t&) { return value(); }
  bool string(json::string_t&) { return value(); }
  bool binary(json::binary_t&) { return value(); }
  bool start_object(std::size_t) { return start(true); }
  bool start_array(std::size_t) { return start(false); }
  bool end_object() {
    frames.pop_back();
    return true;
  }
  bool end_array() {
    frames.pop_back();
    return true;
  }
  bool key(json::string_t& k) {
    Frame& f = frames.back();
    f.key = k;
    if (!f.keys.insert(f.key).second) throw InputError(file, path_of(), "key repeated");
    return true;
  }
  // As nlohmann's own DOM parsers do: throw the error as its type.
  [[noreturn]] bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    switch (e.id / 100) {
      case 1: throw *static_cast<const json::parse_error*>(&e);
      case 4: throw *static_cast<const json::out_of_range*>(&e);
      default: throw *static_cast<const json::other_error*>(&e);
    }
  }
};

}  // namespace

json parse_json_strict(const std::string& text, const std::filesystem::path& file) {
  StrictKeys strict{file, {}};
  // nlohmann's messages read "[json.exception.parse_error.101] parse error at line L, column C: ...".
  const auto message = [](const json::exception& e) {
    std::string what = e.what();
    if (const auto close = what.find("] "); close != std::string::npos) what = what.substr(close + 2);
    return what;
  };
  try {
    json::sax_parse(text, &strict);
    return json::parse(text);  // known good now; the plain parser is linear
  } catch (const json::out_of_range& e) {
    // A number too large for a double (1e999): the parser stops at the value of the key seen last.
    throw InputError(file, strict.path_of(), "must be a finite number (" + message(e) + ")");
  } catch (const json::exception& e) {
    throw InputError(file, "", "not valid JSON: " + message(e));
  }
}

}  // namespace siv
