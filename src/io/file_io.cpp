// Whole-file reading and atomic writing.
#include "io/file_io.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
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

template <class Buffer>
Buffer read_all(const std::filesystem::path& path) {
  UniqueFile f = open_for_reading(path);
  Buffer out;
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) out.reserve(static_cast<std::size_t>(size));
  char chunk[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(chunk, 1, sizeof chunk, f.get());
    const auto* p = reinterpret_cast<const typename Buffer::value_type*>(chunk);
    out.insert(out.end(), p, p + n);
    if (n < sizeof chunk) break;
  }
  if (std::ferror(f.get())) throw IoError(path, "read failed: " + errno_text());
  return out;
}

}  // namespace

std::vector<std::byte> read_file(const std::filesystem::path& path) { return read_all<std::vector<std::byte>>(path); }

std::string read_text_file(const std::filesystem::path& path) { return read_all<std::string>(path); }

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
