// Typed errors of the SIV library.
#include "core/error.h"

namespace siv {

std::string format_error_location(const std::filesystem::path& file, const std::string& field,
                                  const std::string& message) {
  std::string out;
  if (!file.empty()) out += file.string() + ": ";
  if (!field.empty()) out += field + ": ";
  out += message;
  return out;
}

InputError::InputError(std::filesystem::path file, std::string field, const std::string& message)
    : Error(format_error_location(file, field, message)), file_(std::move(file)), field_(std::move(field)), message_(message) {}

IoError::IoError(std::filesystem::path file, const std::string& message)
    : Error(format_error_location(file, "", message)), file_(std::move(file)) {}

}  // namespace siv
