// Strict reading of JSON values for SIV's files (sessions, cameras, styles): every failure is an InputError
// naming the file and the JSON key path ("labels.3.shading.threshold"), unknown keys are refused, numbers
// must be finite.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

namespace siv {

// Parses JSON text, refusing repeated keys (which JSON parsers silently collapse) with their path. Throws
// InputError naming `file` for a syntax error or a repeated key.
nlohmann::json parse_json_strict(const std::string& text, const std::filesystem::path& file);

struct JsonReader {
  const std::filesystem::path& file;

  [[noreturn]] void fail(const std::string& path, const std::string& message) const;
  // "a.b" from "a" and "b"; "b" when the path is empty.
  static std::string join(const std::string& path, const std::string& key);
  static const char* type_name(const nlohmann::json& v);  // "an object", "a string", ...

  void expect_object(const nlohmann::json& v, const std::string& path) const;
  // Refuses keys outside `allowed`, listing the allowed ones.
  void only_keys(const nlohmann::json& obj, const std::string& path, std::initializer_list<const char*> allowed) const;
  static const nlohmann::json* optional(const nlohmann::json& obj, const char* key);  // nullptr when absent
  const nlohmann::json& required(const nlohmann::json& obj, const std::string& path, const char* key) const;

  std::string string(const nlohmann::json& v, const std::string& path) const;
  bool boolean(const nlohmann::json& v, const std::string& path) const;
  double number(const nlohmann::json& v, const std::string& path) const;  // finite
  std::int64_t integer(const nlohmann::json& v, const std::string& path, std::int64_t lo, std::int64_t hi) const;
  const nlohmann::json& array(const nlohmann::json& v, const std::string& path) const;
  // An array of exactly N finite numbers.
  template <std::size_t N>
  std::array<double, N> numbers(const nlohmann::json& v, const std::string& path) const {
    array(v, path);
    if (v.size() != N) fail(path, "must hold " + std::to_string(N) + " numbers, found " + std::to_string(v.size()));
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = number(v[i], path + "[" + std::to_string(i) + "]");
    return out;
  }
};

}  // namespace siv
