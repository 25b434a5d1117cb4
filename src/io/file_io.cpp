// Whole-file reading and atomic writing.
#include "io/file_io.h"

#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "core/error.h"
#include "io/output_transaction.h"

namespace siv {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using UniqueFile = std::unique_ptr<std::FILE, FileCloser>;

std::string errno_text() { return std::strerror(errno); }

UniqueFile open_for_reading(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path, "is a folder, not a file");
  UniqueFile f(std::fopen(path.c_str(), "rb"));
  if (!f) throw IoError(path, "cannot open for reading: " + errno_text());
  note_input_file(path);
  return f;
}

[[noreturn]] void throw_too_large(const std::filesystem::path& path, std::uint64_t max_bytes, const std::string& field) {
  throw ResourceError(path, field,
                      "the file is larger than " + std::to_string(max_bytes) + " bytes, more than SIV reads for it" +
                          (field == "JSON" ? " (raise it with SIV_MAX_JSON_BYTES)" : std::string()));
}

template <class Buffer>
Buffer read_all(const std::filesystem::path& path, std::uint64_t max_bytes = UINT64_MAX, const std::string& field = "") {
  UniqueFile f = open_for_reading(path);
  Buffer out;
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > max_bytes) throw_too_large(path, max_bytes, field);
  if (!ec) out.reserve(static_cast<std::size_t>(size));
  char chunk[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(chunk, 1, sizeof chunk, f.get());
    const auto* p = reinterpret_cast<const typename Buffer::value_type*>(chunk);
    out.insert(out.end(), p, p + n);
    if (out.size() > max_bytes) throw_too_large(path, max_bytes, field);
    if (n < sizeof chunk) break;
  }
  if (std::ferror(f.get())) throw IoError(path, "read failed: " + errno_text());
  return out;
}

}  // namespace

std::vector<std::byte> read_file(const std::filesystem::path& path) { return read_all<std::vector<std::byte>>(path); }

std::string read_text_file(const std::filesystem::path& path) { return read_all<std::string>(path); }

std::vector<std::byte> read_file(const std::filesystem::path& path, std::uint64_t max_bytes, const std::string& field) {
  return read_all<std::vector<std::byte>>(path, max_bytes, field);
}

std::string read_text_file(const std::filesystem::path& path, std::uint64_t max_bytes, const std::string& field) {
  return read_all<std::string>(path, max_bytes, field);
}

std::string read_file_start(const std::filesystem::path& path, std::size_t max_bytes, const std::string& field,
                            const std::function<std::size_t(std::string_view)>& header_end) {
  UniqueFile f = open_for_reading(path);
  std::string out;
  char chunk[1 << 14];
  for (;;) {
    const std::size_t n = std::fread(chunk, 1, sizeof chunk, f.get());
    out.append(chunk, n);
    if (const std::size_t end = header_end(out); end != std::string::npos) {
      out.resize(end);
      return out;
    }
    if (out.size() > max_bytes)
      throw InputError(path, field,
                       "no end of the header (a blank line) in the first " + std::to_string(max_bytes) +
                           " bytes; not a header SIV reads");
    if (n < sizeof chunk) break;
  }
  if (std::ferror(f.get())) throw IoError(path, "read failed: " + errno_text());
  return out;
}

std::string read_header_text(const std::filesystem::path& path, std::size_t max_bytes, const std::string& field) {
  // The text before `from` holds no blank line: each chunk is scanned once (scanning all the text read so far
  // after each 16 KiB was quadratic, 2.5 s for the 20 MB header of 65535 segments).
  std::size_t from = 0;
  return read_file_start(path, max_bytes, field, [&from](std::string_view text) -> std::size_t {
    // The first blank line ends the header.
    for (std::size_t i = text.find('\n', from); i != std::string_view::npos; i = text.find('\n', i + 1)) {
      std::size_t j = i + 1;
      if (j < text.size() && text[j] == '\r') ++j;
      if (j < text.size() && text[j] == '\n') return j + 1;
    }
    from = text.size() < 2 ? 0 : text.size() - 2;  // a "\n\r" at the end may go on with "\n"
    return std::string::npos;
  });
}

std::uint64_t max_json_bytes() {
  constexpr std::uint64_t kDefault = std::uint64_t{64} << 20;
  const char* env = std::getenv("SIV_MAX_JSON_BYTES");
  if (!env || !*env) return kDefault;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(env, &end, 10);
  if (errno != 0 || *end != '\0' || v == 0 || env[0] == '-' || env[0] == '+' || env[0] == ' ')
    throw InputError("", "SIV_MAX_JSON_BYTES",
                     "the environment variable holds \"" + std::string(env) +
                         "\"; set it to a positive whole number of bytes or unset it");
  return v;
}

void write_file_atomic(const std::filesystem::path& path, std::span<const std::byte> bytes) {
  const PendingFile one{path, {bytes.begin(), bytes.end()}};
  write_files_atomic(std::span<const PendingFile>(&one, 1));
}

void write_files_atomic(std::span<const PendingFile> files) {
  // Inside a command's transaction the files wait for its commit; alone, they are published at once
  // (replacing existing files: callers without a transaction have asked the user).
  if (OutputTransaction* t = OutputTransaction::current()) {
    t->stage(files);
    return;
  }
  OutputTransaction alone(true, false);
  alone.stage(files);
  alone.commit();
}

void append_text(std::vector<std::byte>& out, const std::string& text) {
  const auto* p = reinterpret_cast<const std::byte*>(text.data());
  out.insert(out.end(), p, p + text.size());
}

}  // namespace siv
