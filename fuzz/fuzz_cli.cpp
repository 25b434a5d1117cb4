// libFuzzer target for the `siv` command line itself (issue 16): each input is a command line, run
// in-process through siv::cli::run_siv in a scratch folder that holds a tiny volume, its segmentation and a
// session naming both. A finding is an exit status other than 0 or 2 (1 = an exception that is not a
// siv::Error), a crash, a fixture that an output replaced (README "What every command promises": never an
// input, never an existing file without -f), a refusal that left files behind, a hidden temporary left after
// success, or a transaction left open.
// Input: arguments separated by NUL or newline bytes, at most kMaxArgs; "siv" is put in front. In every
// argument @V, @S, @J, @D become the absolute paths of the volume, the segmentation, the session and the
// scratch folder. To bound time and disk an input is skipped (not run) if it names `demo`, any --size, a
// --max-memory above kMaxMemoryGib, "..", an absolute path outside the scratch folder, or runs `info`
// without a volume (the sample CT); render, gallery and plate always get --size 32; volumes are limited to
// 256 MiB (SIV_MAX_VOLUME_BYTES); every file a run creates is removed after it, every fixture restored.
// The command's stdout and stderr go to /dev/null (SIV_FUZZ_VERBOSE=1 keeps them, for reproducing);
// sanitizer reports still reach the real stderr.
// Seeds: fuzz/corpus/cli (one argument a line).
#include <fcntl.h>
#include <sanitizer/common_interface_defs.h>
#include <sys/inotify.h>
#include <sys/stat.h>

#include <array>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <set>
#include <vector>

#include "fuzz_input.h"
#include "io/output_transaction.h"
#include "io/volume_io.h"
#include "phantom/phantoms.h"
#include "run_siv.h"

namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxArgs = 24;
constexpr double kMaxMemoryGib = 0.25;                // = the SIV_MAX_VOLUME_BYTES set below
constexpr const char* kMaxVolumeBytes = "268435456";  // 256 MiB
constexpr const char* kRenderSize = "32";             // px, the longer side of every render's G-buffer

// A file of the scratch folder that every command line may read and none may replace.
struct Fixture {
  fs::path path;
  std::string bytes;  // its content as made
  ino_t inode = 0;    // the file that holds it now
  int watch = -1;     // inotify watch descriptor (IN_OPEN) of that file
};

ino_t inode_of(const fs::path& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 ? st.st_ino : 0;
}

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// True if `f` is still the file it was, with the content it had.
bool unchanged(const Fixture& f) {
  std::error_code ec;
  if (inode_of(f.path) != f.inode) return false;
  if (!fs::is_regular_file(fs::symlink_status(f.path, ec))) return false;
  if (fs::file_size(f.path, ec) != f.bytes.size() || ec) return false;
  return read_all(f.path) == f.bytes;
}

void restore(Fixture& f) {
  std::error_code ec;
  fs::remove_all(f.path, ec);
  std::ofstream(f.path, std::ios::binary).write(f.bytes.data(), static_cast<std::streamsize>(f.bytes.size()));
  f.inode = inode_of(f.path);
}

// Sends the command's stdout and stderr to /dev/null while it lives (unless SIV_FUZZ_VERBOSE is set).
class Silence {
 public:
  Silence() {
    if (saved_err() < 0) return;
    flush();
    ::dup2(null_fd(), STDOUT_FILENO);
    ::dup2(null_fd(), STDERR_FILENO);
  }
  ~Silence() {
    if (saved_err() < 0) return;
    flush();
    ::dup2(saved_out(), STDOUT_FILENO);
    ::dup2(saved_err(), STDERR_FILENO);
  }
  Silence(const Silence&) = delete;
  Silence& operator=(const Silence&) = delete;

  // The real stderr (-1 when output is not silenced); sanitizer reports go there.
  static int saved_err() {
    static const int fd = std::getenv("SIV_FUZZ_VERBOSE") ? -1 : ::fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 10);
    return fd;
  }

 private:
  static int saved_out() {
    static const int fd = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 10);
    return fd;
  }
  static int null_fd() {
    static const int fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    return fd;
  }
  static void flush() {
    std::cout.flush();
    std::cerr.flush();
    std::fflush(stdout);
    std::fflush(stderr);
  }
};

// Runs `siv ARGS...`; returns its exit status.
int run(const std::vector<std::string>& args) {
  std::vector<const char*> argv{"siv"};
  for (const auto& a : args) argv.push_back(a.c_str());
  argv.push_back(nullptr);
  const Silence silence;
  return siv::cli::run_siv(static_cast<int>(argv.size() - 1), argv.data());
}

struct Scratch {
  fs::path dir;
  std::array<Fixture, 3> fixtures;  // volume, segmentation, session
  int inotify = -1;
};

// The scratch folder with a 12^3 ball (r = 4 mm, 1000 inside, -1000 outside), its one-segment
// segmentation and the session that made it, all written by siv itself; the working folder becomes it.
Scratch& scratch() {
  static Scratch s = [] {
    ::setenv("SIV_MAX_VOLUME_BYTES", kMaxVolumeBytes, 1);
    if (Silence::saved_err() >= 0)
      __sanitizer_set_report_fd(reinterpret_cast<void*>(static_cast<std::intptr_t>(Silence::saved_err())));
    Scratch sc;
    sc.dir = siv::fuzz::scratch_folder();
    fs::current_path(sc.dir);
    const fs::path volume = sc.dir / "ball.nrrd", seg = sc.dir / "ball.seg.nrrd",
                   session = sc.dir / "ball.json";
    siv::PhantomParams p;
    p.size = {12, 12, 12};
    p.edge_width_voxels = 1;
    siv::write_volume(siv::make_phantom(siv::Sphere{Eigen::Vector3d::Zero(), 4}, p), volume);
    if (run({"segment", volume.string(), "--segment", "ball", "--label", "4", "--range", "0,2000", "--grow",
             "6,6,6", "-o", seg.string(), "--session", session.string()}) != 0) {
      std::fprintf(stderr, "fuzz_cli: could not make the fixtures in %s\n", sc.dir.c_str());
      std::abort();
    }
    sc.fixtures = {Fixture{volume, read_all(volume), inode_of(volume)},
                   Fixture{seg, read_all(seg), inode_of(seg)},
                   Fixture{session, read_all(session), inode_of(session)}};
    sc.inotify = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    if (sc.inotify < 0) std::abort();
    std::atexit([] {  // after a crash the folder stays, for a look at what the command left
      std::error_code ec;
      fs::current_path("/", ec);
      fs::remove_all(siv::fuzz::scratch_folder(), ec);
    });
    return sc;
  }();
  return s;
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// A --max-memory value small enough to keep the run bounded (plain decimal, at most kMaxMemoryGib).
bool small_memory(const std::string& v) {
  if (v.empty() || v.find_first_not_of("0123456789.eE+-") != std::string::npos) return false;
  char* end = nullptr;
  const double g = std::strtod(v.c_str(), &end);
  return end == v.c_str() + v.size() && g <= kMaxMemoryGib;
}

// `info` without a VOLUME reads the sample CT (about a second): true if an argument after `info` is
// positional.
bool info_names_volume(const std::vector<std::string>& args) {
  static const std::set<std::string> kTakesValue = {
      "--bins",   "--raw-size", "--raw-type", "--raw-endian", "--raw-header-bytes",
      "--origin", "--unit",     "--spacing",  "--slices",     "--max-memory"};
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--" || !starts_with(args[i], "-")) return true;
    if (kTakesValue.count(args[i])) ++i;
  }
  return false;
}

// The command line of the input, or nothing if it is to be skipped (see the top of the file).
std::optional<std::vector<std::string>> command_line(const std::uint8_t* data, std::size_t size,
                                                     const Scratch& sc) {
  std::vector<std::string> args(1);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0 || data[i] == '\n') {
      if (i + 1 < size) args.emplace_back();
    } else {
      args.back() += static_cast<char>(data[i]);
    }
  }
  if (size == 0) args.clear();
  if (args.size() > kMaxArgs) return std::nullopt;
  const std::string dir = sc.dir.string();
  for (auto& a : args) {
    replace_all(a, "@V", sc.fixtures[0].path.string());
    replace_all(a, "@S", sc.fixtures[1].path.string());
    replace_all(a, "@J", sc.fixtures[2].path.string());
    replace_all(a, "@D", dir);
  }
  if (!args.empty() && args[0] == "info" && !info_names_volume(args)) return std::nullopt;
  bool render = false;
  std::size_t insert_at = 0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "demo" || starts_with(a, "--size") || a.find("..") != std::string::npos) return std::nullopt;
    if (a == "--max-memory" && (i + 1 >= args.size() || !small_memory(args[i + 1]))) return std::nullopt;
    if (starts_with(a, "--max-memory=") && !small_memory(a.substr(13))) return std::nullopt;
    // Paths: relative ones stay in the scratch folder; absolute ones must lie in it.
    // Options: only --long=PATH may hold one (-o/x, -o/x=y and --volume/x are skipped).
    std::string path = a;
    if (starts_with(a, "-")) {
      const auto eq = a.find('=');
      const std::string name = a.substr(0, eq);
      if (name.find('/') != std::string::npos || (!starts_with(a, "--") && a.find('/') != std::string::npos))
        return std::nullopt;
      path = eq == std::string::npos ? "" : a.substr(eq + 1);
    }
    if (!path.empty() && path[0] == '/' && path != dir && !starts_with(path, dir + "/")) return std::nullopt;
    if (!render && (a == "render" || a == "gallery" || a == "plate")) {
      render = true;
      insert_at = i + 1;
    }
  }
  if (render) args.insert(args.begin() + static_cast<std::ptrdiff_t>(insert_at), {"--size", kRenderSize});
  return args;
}

// -f, --force, or short flags that might hold f (-qf): replacing a file that is not an input is allowed then.
bool may_replace(const std::vector<std::string>& args) {
  for (const auto& a : args)
    if (starts_with(a, "--force") ||
        (a.size() > 1 && a[0] == '-' && a[1] != '-' && a.find('f') != std::string::npos))
      return true;
  return false;
}

// Everything under the scratch folder but the fixtures (after a run: what it created).
std::vector<fs::path> created_files(const Scratch& sc) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(sc.dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    bool fixture = false;
    for (const auto& f : sc.fixtures) fixture |= it->path() == f.path;
    if (!fixture) out.push_back(it->path());
  }
  return out;
}

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_cli: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Scratch& sc = scratch();
  const auto args = command_line(data, size, sc);
  if (!args) return 0;

  // Which fixtures the command opens: IN_OPEN on each, the queue drained first.
  for (auto& f : sc.fixtures) f.watch = ::inotify_add_watch(sc.inotify, f.path.c_str(), IN_OPEN);
  alignas(inotify_event) char events[4096];
  while (::read(sc.inotify, events, sizeof events) > 0) {
  }
  const int status = run(*args);
  std::array<bool, 3> opened{};
  for (ssize_t n; (n = ::read(sc.inotify, events, sizeof events)) > 0;) {
    for (char* p = events; p < events + n;) {
      const auto* e = reinterpret_cast<const inotify_event*>(p);
      for (std::size_t i = 0; i < sc.fixtures.size(); ++i)
        opened[i] = opened[i] || (e->wd == sc.fixtures[i].watch && (e->mask & IN_OPEN));
      p += sizeof(inotify_event) + e->len;
    }
  }

  // The properties.
  if (status != 0 && status != 2) finding("exit status " + std::to_string(status) + " (internal error)");
  if (siv::OutputTransaction::current() != nullptr)
    finding("an output transaction is still open after the command");
  const bool forced = may_replace(*args);
  for (std::size_t i = 0; i < sc.fixtures.size(); ++i) {
    Fixture& f = sc.fixtures[i];
    if (unchanged(f)) continue;
    if (!forced) finding(f.path.string() + " was replaced without -f");
    if (opened[i]) finding(f.path.string() + " was read and then replaced by an output");
    restore(f);
  }
  const auto created = created_files(sc);
  for (const auto& p : created) {
    std::error_code ec;
    if (status == 2 && !fs::is_directory(fs::symlink_status(p, ec)))
      finding("the command was refused (exit 2) but left " + p.string());
    if (starts_with(p.filename().string(), ".") && p.filename().string().find(".tmp-") != std::string::npos)
      finding("a temporary was left behind: " + p.string());
  }

  // Clean up for the next input.
  for (const auto& p : created) {
    std::error_code ec;
    fs::remove_all(p, ec);
  }
  return 0;
}
