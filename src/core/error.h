// Typed errors of the SIV library (STYLE.md habit 8): the library throws, only main() prints and exits.
// Every error about a file names the file and the field, so the user knows where to look.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace siv {

// Base of every error SIV throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The input is wrong: a malformed or unsupported file, a bad parameter value.
// what() reads "FILE: FIELD: MESSAGE" (the parts that are empty are left out).
class InputError : public Error {
 public:
  InputError(std::filesystem::path file, std::string field, const std::string& message);
  const std::filesystem::path& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }  // what() without the file and field

 private:
  std::filesystem::path file_;
  std::string field_;
  std::string message_;
};

// Work stopped because the caller asked it to (a cancel flag it passed was set); not a failure.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

// The operating system refused: a file that cannot be opened, read, written or renamed.
class IoError : public Error {
 public:
  IoError(std::filesystem::path file, const std::string& message);
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
};

// A request that would need more memory than the configured limit allows.
class ResourceError : public InputError {
 public:
  using InputError::InputError;
};

// Formats "FILE: FIELD: MESSAGE" with empty parts left out.
std::string format_error_location(const std::filesystem::path& file, const std::string& field,
                                  const std::string& message);

}  // namespace siv
