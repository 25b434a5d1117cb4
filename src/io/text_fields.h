// Strict parsing of the text fields of volume headers (NRRD, MetaImage, raw parameters): a value that is
// not exactly a number of the right kind is an InputError naming the file and the field.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace siv {

std::string_view trim(std::string_view s);
std::string to_lower(std::string_view s);
std::vector<std::string_view> split_whitespace(std::string_view s);

// Where a header field came from, for error messages.
struct FieldRef {
  const std::filesystem::path& file;
  std::string field;
};

std::int64_t parse_int(std::string_view text, const FieldRef& where);
double parse_double(std::string_view text, const FieldRef& where);  // rejects NaN and infinity
// Exactly `count` whitespace-separated values (count < 0: any number, at least one).
std::vector<std::int64_t> parse_ints(std::string_view text, int count, const FieldRef& where);
std::vector<double> parse_doubles(std::string_view text, int count, const FieldRef& where);

}  // namespace siv
