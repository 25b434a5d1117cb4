// Whole-file reading and atomic writing: the bytes arrive, and a failure leaves nothing behind.
#include "io/file_io.h"

#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "support/test_paths.h"

namespace {

using Bytes = std::vector<std::byte>;
namespace fs = std::filesystem;

Bytes bytes_of(const std::string& s) {
  Bytes out;
  siv::append_text(out, s);
  return out;
}

// Runs f and checks that it throws an IoError naming `path`; returns the message.
template <class F>
std::string io_error_of(F&& f, const fs::path& path) {
  try {
    f();
  } catch (const siv::IoError& e) {
    CHECK(e.file() == path);
    const std::string what = e.what();
    CHECK(what.find(path.string()) != std::string::npos);
    return what;
  } catch (const std::exception& e) {
    FAIL("threw something other than IoError: " << e.what());
    return {};
  }
  FAIL("did not throw");
  return {};
}

}  // namespace

TEST_CASE("write_file_atomic writes the bytes and leaves no temporary", "[file_io]") {
  const fs::path dir = siv::test::scratch_dir("file_io_write");
  const fs::path path = dir / "out.bin";
  Bytes data = bytes_of("header\n");
  data.push_back(std::byte{0});
  data.push_back(std::byte{0xff});
  siv::write_file_atomic(path, data);
  CHECK(siv::read_file(path) == data);
  CHECK(siv::test::list_dir(dir) == std::vector<std::string>{"out.bin"});
  CHECK(fs::file_size(path) == data.size());
  // An empty file is a file too.
  siv::write_file_atomic(dir / "empty", {});
  CHECK(siv::read_file(dir / "empty").empty());
  CHECK(siv::test::list_dir(dir) == std::vector<std::string>{"empty", "out.bin"});
}

TEST_CASE("write_file_atomic replaces an existing file completely", "[file_io]") {
  const fs::path dir = siv::test::scratch_dir("file_io_overwrite");
  const fs::path path = dir / "out.txt";
  siv::write_file_atomic(path, bytes_of(std::string(10000, 'x')));
  siv::write_file_atomic(path, bytes_of("short"));
  CHECK(siv::read_text_file(path) == "short");
  CHECK(fs::file_size(path) == 5);
  CHECK(siv::test::list_dir(dir) == std::vector<std::string>{"out.txt"});
}

TEST_CASE("write_file_atomic into a missing folder throws IoError and leaves nothing", "[file_io]") {
  const fs::path dir = siv::test::scratch_dir("file_io_missing_folder");
  const fs::path path = dir / "no" / "such" / "out.bin";
  io_error_of([&] { siv::write_file_atomic(path, bytes_of("data")); }, path);
  CHECK(siv::test::list_dir(dir).empty());
  CHECK_FALSE(fs::exists(dir / "no"));
}

TEST_CASE("write_file_atomic onto a folder throws IoError and leaves the folder alone", "[file_io]") {
  const fs::path dir = siv::test::scratch_dir("file_io_onto_folder");
  const fs::path target = dir / "taken";
  fs::create_directories(target / "inside");
  io_error_of([&] { siv::write_file_atomic(target, bytes_of("data")); }, target);
  CHECK(siv::test::list_dir(dir) == std::vector<std::string>{"taken"});
  CHECK(fs::is_directory(target / "inside"));
}

TEST_CASE("write_files_atomic writes all the files", "[file_io]") {
  const fs::path dir = siv::test::scratch_dir("file_io_write_all");
  const std::vector<siv::PendingFile> files = {
      {dir / "head.nhdr", bytes_of("NRRD0004\n")}, {dir / "head.raw", Bytes(4096, std::byte{7})}, {dir / "c", {}}};
  siv::write_files_atomic(files);
  CHECK(siv::test::list_dir(dir) == std::vector<std::string>{"c", "head.nhdr", "head.raw"});
  for (const auto& f : files) CHECK(siv::read_file(f.path) == f.bytes);
}

TEST_CASE("write_files_atomic with one unwritable file leaves none of them", "[file_io]") {
  const fs::path dir = siv::test::scratch_dir("file_io_write_all_fail");
  SECTION("the second file's folder is missing") {
    const std::vector<siv::PendingFile> files = {{dir / "head.nhdr", bytes_of("NRRD0004\n")},
                                                 {dir / "missing" / "head.raw", bytes_of("data")}};
    io_error_of([&] { siv::write_files_atomic(files); }, files[1].path);
    CHECK(siv::test::list_dir(dir).empty());
  }
  SECTION("the second file cannot be renamed into place (a folder is in the way)") {
    // Both temporaries can be written; only the second rename fails. The header promises that then none
    // of the files is left behind.
    fs::create_directories(dir / "head.raw" / "occupied");
    const std::vector<siv::PendingFile> files = {{dir / "head.nhdr", bytes_of("NRRD0004\n")},
                                                 {dir / "head.raw", bytes_of("data")}};
    io_error_of([&] { siv::write_files_atomic(files); }, files[1].path);
    CHECK(siv::test::list_dir(dir) == std::vector<std::string>{"head.raw"});
    CHECK_FALSE(fs::exists(dir / "head.nhdr"));
  }
}

TEST_CASE("read_file returns the bytes, read_text_file keeps them unchanged", "[file_io]") {
  const fs::path dir = siv::test::scratch_dir("file_io_read");
  const fs::path path = dir / "data.bin";
  Bytes data(200000);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::byte>((i * 7919u) >> 3);
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  }
  CHECK(siv::read_file(path) == data);
  const std::string text = siv::read_text_file(path);
  REQUIRE(text.size() == data.size());
  CHECK(std::memcmp(text.data(), data.data(), data.size()) == 0);
}

TEST_CASE("read_file of a missing file or a folder throws IoError naming the path", "[file_io]") {
  const fs::path dir = siv::test::scratch_dir("file_io_read_fail");
  const fs::path missing = dir / "nothing.nrrd";
  io_error_of([&] { siv::read_file(missing); }, missing);
  io_error_of([&] { siv::read_text_file(missing); }, missing);
  io_error_of([&] { siv::read_file(dir); }, dir);
}

TEST_CASE("append_text appends the bytes of a string", "[file_io]") {
  Bytes out = {std::byte{1}};
  siv::append_text(out, "ab");
  CHECK(out == Bytes{std::byte{1}, std::byte{'a'}, std::byte{'b'}});
}
