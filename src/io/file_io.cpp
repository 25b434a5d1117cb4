// Whole-file reading and atomic writing.
#include "io/file_io.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <atomic>
#include <memory>

#include "core/error.h"
#include "core/rng.h"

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

std::filesystem::path temporary_beside(const std::filesystem::path& path) {
  // Unique per process and call; the name starts with '.' so an interrupted write stays out of sight.
  static std::atomic<std::uint64_t> counter = 0;
  const std::uint64_t tag = mix64(static_cast<std::uint64_t>(::getpid()) * 1000003u + ++counter);
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, ".tmp-%08llx", static_cast<unsigned long long>(tag & 0xffffffffu));
  std::string name = ".";
  name.append(path.filename().string()).append(suffix);
  return path.parent_path() / name;
}

void write_temporary(const std::filesystem::path& tmp, const std::filesystem::path& target,
                     std::span<const std::byte> bytes) {
  UniqueFile f(std::fopen(tmp.c_str(), "wb"));
  if (!f) throw IoError(target, "cannot create: " + errno_text());
  const bool ok = (bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), f.get()) == bytes.size()) &&
                  std::fflush(f.get()) == 0;
  const std::string why = ok ? "" : errno_text();
  const bool closed = std::fclose(f.release()) == 0;
  if (!ok || !closed) {
    std::filesystem::remove(tmp);
    throw IoError(target, "write failed: " + (ok ? errno_text() : why));
  }
}

}  // namespace

std::vector<std::byte> read_file(const std::filesystem::path& path) { return read_all<std::vector<std::byte>>(path); }

std::string read_text_file(const std::filesystem::path& path) { return read_all<std::string>(path); }

void write_file_atomic(const std::filesystem::path& path, std::span<const std::byte> bytes) {
  const PendingFile one{path, {bytes.begin(), bytes.end()}};
  write_files_atomic(std::span<const PendingFile>(&one, 1));
}

void write_files_atomic(std::span<const PendingFile> files) {
  namespace fs = std::filesystem;
  std::vector<fs::path> temps, backups(files.size());
  std::size_t renamed = 0;
  auto discard = [&] {
    std::error_code ec;
    // Undo the renames already done: restore what was there before, or remove what was new.
    for (std::size_t i = 0; i < renamed; ++i) {
      if (!backups[i].empty())
        fs::rename(backups[i], files[i].path, ec);
      else
        fs::remove(files[i].path, ec);
    }
    for (std::size_t i = renamed; i < backups.size(); ++i)
      if (!backups[i].empty()) fs::remove(backups[i], ec);
    for (const auto& t : temps) fs::remove(t, ec);
  };
  try {
    for (const PendingFile& f : files) {
      std::error_code ec;
      if (fs::is_directory(f.path, ec)) throw IoError(f.path, "is a folder; cannot write a file there");
      temps.push_back(temporary_beside(f.path));
      write_temporary(temps.back(), f.path, f.bytes);
    }
    // Keep a hard link to every file about to be replaced, so a failure part-way can restore it.
    for (std::size_t i = 0; i < files.size(); ++i) {
      std::error_code ec;
      if (!fs::exists(files[i].path, ec)) continue;
      backups[i] = temporary_beside(files[i].path);
      fs::create_hard_link(files[i].path, backups[i], ec);
      if (ec) fs::copy_file(files[i].path, backups[i], ec);
      if (ec) throw IoError(files[i].path, "cannot keep a backup while replacing it: " + ec.message());
    }
    for (; renamed < files.size(); ++renamed) {
      std::error_code ec;
      fs::rename(temps[renamed], files[renamed].path, ec);
      if (ec) throw IoError(files[renamed].path, "cannot rename the finished file into place: " + ec.message());
    }
  } catch (...) {
    discard();
    throw;
  }
  std::error_code ec;
  for (const auto& b : backups)
    if (!b.empty()) fs::remove(b, ec);
}

void append_text(std::vector<std::byte>& out, const std::string& text) {
  const auto* p = reinterpret_cast<const std::byte*>(text.data());
  out.insert(out.end(), p, p + text.size());
}

}  // namespace siv
