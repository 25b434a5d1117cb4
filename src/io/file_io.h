// Whole-file reading and atomic writing: output goes to a temporary file beside the target and is renamed
// into place only when complete, so a failure never leaves half a file (STYLE.md habit 9).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace siv {

// Reads the whole file. Throws IoError if it cannot be opened or read.
std::vector<std::byte> read_file(const std::filesystem::path& path);

// Reads the whole file as text (bytes unchanged).
std::string read_text_file(const std::filesystem::path& path);

// Reads the whole file, refusing (ResourceError naming `field`) before reading one that is larger than
// max_bytes, or that grows past it while being read (a device or a pipe such as /dev/zero).
std::vector<std::byte> read_file(const std::filesystem::path& path, std::uint64_t max_bytes, const std::string& field);
std::string read_text_file(const std::filesystem::path& path, std::uint64_t max_bytes, const std::string& field);

// The start of a file, read in chunks until `header_end(text so far)` returns the length of a complete
// header (the text is cut there; std::string::npos = not yet), or the file ends (the whole file). Throws
// InputError naming `field` if no header end comes within max_bytes (e.g. /dev/zero).
std::string read_file_start(const std::filesystem::path& path, std::size_t max_bytes, const std::string& field,
                            const std::function<std::size_t(std::string_view)>& header_end);

// The start of a file up to and including its first blank line ("\n\n" or "\n\r\n"), or the whole file if
// it has none: a header read before its data. InputError naming `field` if neither comes within max_bytes.
std::string read_header_text(const std::filesystem::path& path, std::size_t max_bytes, const std::string& field);

// The most bytes a JSON file (style, session, camera) may hold: 64 MiB, or SIV_MAX_JSON_BYTES when set.
// Throws InputError naming the variable if it is set to anything but a positive whole number.
std::uint64_t max_json_bytes();

// Writes `bytes` to `path` through a temporary file in the same folder and a rename.
// Throws IoError on any failure, leaving neither the temporary nor a partial `path` behind.
void write_file_atomic(const std::filesystem::path& path, std::span<const std::byte> bytes);

// Several files that must appear together (a header and its data file): all are written to temporaries,
// then renamed; on failure none of them is left behind.
struct PendingFile {
  std::filesystem::path path;
  std::vector<std::byte> bytes;
};
void write_files_atomic(std::span<const PendingFile> files);

// Appends a string's bytes to a byte buffer.
void append_text(std::vector<std::byte>& out, const std::string& text);

}  // namespace siv
