// Strict parsing of the text fields of volume headers.
#include "io/text_fields.h"

#include <cctype>
#include <charconv>
#include <cmath>

#include "core/error.h"

namespace siv {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::string to_lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::vector<std::string_view> split_whitespace(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    const std::size_t b = i;
    while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

std::int64_t parse_int(std::string_view text, const FieldRef& where) {
  const std::string_view t = trim(text);
  std::string_view digits = t;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  std::int64_t v = 0;
  const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (ec == std::errc::result_out_of_range)
    throw InputError(where.file, where.field, "integer \"" + std::string(t) + "\" is out of range");
  if (ec != std::errc() || p != digits.data() + digits.size() || digits.empty())
    throw InputError(where.file, where.field, "expected an integer, found \"" + std::string(t) + "\"");
  return v;
}

double parse_double(std::string_view text, const FieldRef& where) {
  const std::string_view t = trim(text);
  std::string_view digits = t;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double v = 0;
  const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (ec != std::errc() || p != digits.data() + digits.size() || digits.empty())
    throw InputError(where.file, where.field, "expected a number, found \"" + std::string(t) + "\"");
  if (!std::isfinite(v)) throw InputError(where.file, where.field, "value \"" + std::string(t) + "\" is not finite");
  return v;
}

namespace {
template <class T, class Parse>
std::vector<T> parse_list(std::string_view text, int count, const FieldRef& where, Parse parse) {
  const auto words = split_whitespace(text);
  if (count >= 0 && words.size() != static_cast<std::size_t>(count))
    throw InputError(where.file, where.field,
                     "expected " + std::to_string(count) + " values, found " + std::to_string(words.size()));
  if (count < 0 && words.empty()) throw InputError(where.file, where.field, "expected at least one value");
  std::vector<T> out;
  out.reserve(words.size());
  for (const auto w : words) out.push_back(parse(w, where));
  return out;
}
}  // namespace

std::vector<std::int64_t> parse_ints(std::string_view text, int count, const FieldRef& where) {
  return parse_list<std::int64_t>(text, count, where, parse_int);
}

std::vector<double> parse_doubles(std::string_view text, int count, const FieldRef& where) {
  return parse_list<double>(text, count, where, parse_double);
}

}  // namespace siv
