// A command's outputs as one transaction: never an input, never twice, never replacing a file another
// program made, all or nothing on failure and on signals, and no temporaries left behind.
#include "io/output_transaction.h"

#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/file_io.h"
#include "support/test_paths.h"

namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::byte>;

Bytes bytes_of(const std::string& s) {
  Bytes out;
  siv::append_text(out, s);
  return out;
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// Read past the transaction (siv::read_file would register the file as an input).
std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The InputError's message, or "" if `f` did not throw one.
template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const siv::InputError& e) {
    return e.what();
  }
  return "";
}

// The test framework's own handlers are replaced by the default action, as in the siv command.
void default_signals() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("an output that is an input is refused, with or without replacing", "[output_transaction]") {
  const fs::path dir = siv::test::scratch_dir("tx_input");
  put(dir / "ct.nrrd", "volume");
  fs::create_symlink("ct.nrrd", dir / "link.nrrd");
  fs::create_hard_link(dir / "ct.nrrd", dir / "hard.nrrd");
  for (const bool replace : {false, true}) {
    SECTION(replace ? "may replace" : "may not replace") {
      SECTION("declared before the input is read") {
        siv::OutputTransaction tx(replace);
        if (replace) tx.add_output(dir / "link.nrrd", "-o");
        else CHECK(has(input_error_of([&] { tx.add_output(dir / "link.nrrd", "-o"); }), "already exists"));
        if (replace) CHECK(has(input_error_of([&] { siv::read_file(dir / "ct.nrrd"); }), "is also an input"));
      }
      SECTION("declared after, by another name") {
        siv::OutputTransaction tx(replace);
        siv::read_file(dir / "./ct.nrrd");
        for (const char* name : {"ct.nrrd", "link.nrrd", "hard.nrrd"}) {
          const std::string why = input_error_of([&] { tx.add_output(dir / name, "-o"); });
          CHECK(has(why, "is also an input"));
          CHECK(has(why, "-o"));
        }
      }
      SECTION("a data file staged by a writer") {
        siv::OutputTransaction tx(replace);
        siv::read_file(dir / "ct.nrrd");
        CHECK(has(input_error_of([&] { siv::write_file_atomic(dir / "hard.nrrd", bytes_of("new")); }),
                  "is also an input"));
      }
      CHECK(text_of(dir / "ct.nrrd") == "volume");
      CHECK(siv::test::list_dir(dir) == std::vector<std::string>{"ct.nrrd", "hard.nrrd", "link.nrrd"});
    }
  }
}

TEST_CASE("an output named twice, by any name, is refused", "[output_transaction]") {
  const fs::path dir = siv::test::scratch_dir("tx_twice");
  fs::create_directories(dir / "sub");
  siv::OutputTransaction tx(true);
  tx.add_output(dir / "a.seg.nrrd", "-o");
  CHECK(has(input_error_of([&] { tx.add_output(dir / "a.seg.nrrd", "--session"); }), "named twice"));
  CHECK(has(input_error_of([&] { tx.add_output(dir / "sub" / ".." / "a.seg.nrrd", "--session"); }), "same file"));
  fs::create_symlink(dir, dir / "sub" / "up");
  CHECK(has(input_error_of([&] { tx.add_output(dir / "sub" / "up" / "a.seg.nrrd", "-o"); }), "same file"));
}

TEST_CASE("a declared output another program creates meanwhile is left alone", "[output_transaction]") {
  const fs::path dir = siv::test::scratch_dir("tx_race");
  const fs::path target = dir / "figure.pdf";
  for (const bool replace : {false, true}) {
    fs::remove(target);
    siv::OutputTransaction tx(replace);
    tx.add_output(target, "-o");
    tx.add_output(dir / "second.png", "-o");
    siv::write_file_atomic(dir / "second.png", bytes_of("png"));
    siv::write_file_atomic(target, bytes_of("ours"));
    put(target, "theirs");  // another render finished first
    CHECK_THROWS_AS(tx.commit(), siv::IoError);
    CHECK(text_of(target) == "theirs");
    CHECK(siv::test::list_dir(dir) == std::vector<std::string>{"figure.pdf"});  // second.png undone
  }
}

TEST_CASE("replacing keeps every old file until all new ones are in place", "[output_transaction]") {
  const fs::path dir = siv::test::scratch_dir("tx_replace");
  put(dir / "a.png", "old a");
  put(dir / "b.pdf", "old b");
  SECTION("success replaces both") {
    siv::OutputTransaction tx(true);
    tx.add_output(dir / "a.png", "-o");
    tx.add_output(dir / "b.pdf", "-o");
    siv::write_file_atomic(dir / "a.png", bytes_of("new a"));
    siv::write_file_atomic(dir / "b.pdf", bytes_of("new b"));
    CHECK(text_of(dir / "a.png") == "old a");  // nothing published before the commit
    CHECK(tx.commit() == std::vector<fs::path>{dir / "a.png", dir / "b.pdf"});
    CHECK(text_of(dir / "a.png") == "new a");
    CHECK(text_of(dir / "b.pdf") == "new b");
  }
  SECTION("a failure in the second restores the first") {
    siv::OutputTransaction tx(true);
    tx.add_output(dir / "a.png", "-o");
    tx.add_output(dir / "b.pdf", "-o");
    siv::write_file_atomic(dir / "a.png", bytes_of("new a"));
    siv::write_file_atomic(dir / "b.pdf", bytes_of("new b"));
    fs::remove(dir / "b.pdf");
    fs::create_directories(dir / "b.pdf" / "in the way");
    CHECK_THROWS_AS(tx.commit(), siv::IoError);
    CHECK(text_of(dir / "a.png") == "old a");
  }
  SECTION("an exception before the commit publishes nothing") {
    {
      siv::OutputTransaction tx(true);
      tx.add_output(dir / "a.png", "-o");
      siv::write_file_atomic(dir / "a.png", bytes_of("new a"));
      siv::write_file_atomic(dir / "c.svg", bytes_of("new c"));
    }
    CHECK(text_of(dir / "a.png") == "old a");
  }
  const auto names = siv::test::list_dir(dir);
  CHECK(names.size() == 2);
  for (const auto& n : names) CHECK_FALSE(has(n, ".tmp-"));
}

TEST_CASE("without replacing, an existing file or companion is refused before anything is written",
          "[output_transaction]") {
  const fs::path dir = siv::test::scratch_dir("tx_existing");
  put(dir / "ct.raw", "someone's data");
  siv::OutputTransaction tx(false);
  tx.add_output(dir / "ct.nhdr", "OUTPUT");
  const std::vector<siv::PendingFile> pair = {{dir / "ct.nhdr", bytes_of("NRRD0004\n")},
                                              {dir / "ct.raw", bytes_of("data")}};
  CHECK(has(input_error_of([&] { siv::write_files_atomic(pair); }), "already exists"));
  CHECK(text_of(dir / "ct.raw") == "someone's data");
  CHECK(siv::test::list_dir(dir) == std::vector<std::string>{"ct.raw"});
}

TEST_CASE("outputs in missing folders: the folders are made on commit's way and removed on failure",
          "[output_transaction]") {
  const fs::path dir = siv::test::scratch_dir("tx_folders");
  {
    siv::OutputTransaction tx(false);
    siv::write_file_atomic(dir / "buffers" / "deep" / "depth.png", bytes_of("png"));
  }
  CHECK(siv::test::list_dir(dir).empty());
  {
    siv::OutputTransaction tx(false);
    siv::write_file_atomic(dir / "buffers" / "depth.png", bytes_of("png"));
    tx.commit();
  }
  CHECK(text_of(dir / "buffers" / "depth.png") == "png");
  put(dir / "file", "x");
  siv::OutputTransaction tx(false);
  CHECK(has(input_error_of([&] { tx.add_output(dir / "file" / "depth.png", "--dump-buffers"); }), "not a folder"));
}

TEST_CASE("a 250-byte file name fits with its temporary", "[output_transaction]") {
  const fs::path dir = siv::test::scratch_dir("tx_long_name");
  const std::string name = std::string(246, 'n') + ".pdf";
  REQUIRE(name.size() == 250);
  siv::write_file_atomic(dir / name, bytes_of("pdf"));
  CHECK(siv::test::list_dir(dir) == std::vector<std::string>{name});
  CHECK(siv::temporary_beside(dir / name).filename().string().size() <= 255);
}

TEST_CASE("a symbolic link loop as output is named as such", "[output_transaction]") {
  const fs::path dir = siv::test::scratch_dir("tx_loop");
  fs::create_symlink("b", dir / "a");
  fs::create_symlink("a", dir / "b");
  siv::OutputTransaction tx(true);
  CHECK(has(input_error_of([&] { tx.add_output(dir / "a", "-o"); }), "loop of symbolic links"));
}

// A full disk, simulated by a file size limit in a child process (writes past it fail with EFBIG): the first
// output is written, the second fails, and neither is published nor left as a temporary.
TEST_CASE("a full disk part-way through the outputs publishes none of them", "[output_transaction]") {
  const fs::path dir = siv::test::scratch_dir("tx_full_disk");
  put(dir / "old.png", "old");
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const struct rlimit limit {4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    int code = 1;
    try {
      siv::OutputTransaction tx(true);
      siv::write_file_atomic(dir / "old.png", bytes_of(std::string(1000, 'p')));
      siv::write_file_atomic(dir / "big.pdf", bytes_of(std::string(100000, 'd')));
      tx.commit();
    } catch (const siv::IoError&) {
      code = 0;  // the expected failure
    }
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(text_of(dir / "old.png") == "old");
  CHECK(siv::test::list_dir(dir) == std::vector<std::string>{"old.png"});
}

// A signal while the work goes on removes the temporaries and publishes nothing; a signal during the
// commit is held until every output is in place. Each case runs in a child process that the signal ends.
TEST_CASE("a signal leaves all old files or all new ones, and no temporaries", "[output_transaction]") {
  const fs::path dir = siv::test::scratch_dir("tx_signal");
  constexpr int kFiles = 400;
  const auto path_of = [&](int i) { return dir / ("slice_" + std::to_string(i) + ".png"); };
  for (int i = 0; i < kFiles; ++i) put(path_of(i), "old");

  SECTION("before the commit") {
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      default_signals();
      siv::OutputTransaction tx(true);
      for (int i = 0; i < kFiles; ++i) siv::write_file_atomic(path_of(i), bytes_of("new"));
      ::raise(SIGTERM);
      ::_exit(0);  // not reached
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == SIGTERM);
    for (int i = 0; i < kFiles; ++i) CHECK(text_of(path_of(i)) == "old");
  }
  SECTION("at any moment of the commit") {
    // The parent signals after a varying delay; whenever it lands, the outputs are all old or all new.
    for (int round = 0; round < 6; ++round) {
      int ready[2];
      REQUIRE(::pipe(ready) == 0);
      const pid_t child = ::fork();
      REQUIRE(child >= 0);
      if (child == 0) {
        ::close(ready[0]);
        default_signals();
        siv::OutputTransaction tx(true);
        for (int i = 0; i < kFiles; ++i) siv::write_file_atomic(path_of(i), bytes_of(std::to_string(round)));
        const char go = 1;
        if (::write(ready[1], &go, 1) != 1) ::_exit(3);
        tx.commit();
        ::pause();  // wait for the signal if it comes after the commit
        ::_exit(0);
      }
      ::close(ready[1]);
      char go = 0;
      CHECK(::read(ready[0], &go, 1) == 1);
      ::close(ready[0]);
      ::usleep(static_cast<useconds_t>(round * 700));
      ::kill(child, SIGINT);
      int status = 0;
      ::waitpid(child, &status, 0);
      CHECK(WIFSIGNALED(status));
      const std::string first = text_of(path_of(0));
      int same = 0;
      for (int i = 0; i < kFiles; ++i) same += text_of(path_of(i)) == first;
      CHECK(same == kFiles);
      const auto names = siv::test::list_dir(dir);
      CHECK(names.size() == static_cast<std::size_t>(kFiles));
    }
  }
}
