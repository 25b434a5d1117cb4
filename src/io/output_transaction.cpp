// A command's outputs as one transaction: identity checks, staged temporaries, all-or-nothing publishing
// and clean-up on signals.
#include "io/output_transaction.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <vector>

#include "core/error.h"
#include "core/rng.h"

namespace siv {
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------------------
// Paths a signal handler must remove. The handler may run on any thread at any moment, so the table is a
// fixed array of atomic pointers, filled in order and never reallocated; the strings belong to the
// transactions, which clear a slot before freeing its string.
namespace {

enum class Kind : int { File = 1, Folder = 2 };

struct Slot {
  std::atomic<const char*> path{nullptr};
  std::atomic<int> kind{0};
};
constexpr std::size_t kSlots = 1 << 16;
Slot g_slots[kSlots];
std::atomic<std::size_t> g_slots_used{0};  // slots [0, used) have been handed out
std::atomic<std::size_t> g_slots_live{0};  // of those, how many still hold a path
std::atomic<int> g_committing{0};          // > 0 while a commit runs: signals are held
volatile std::sig_atomic_t g_held_signal = 0;

void remove_registered_paths() {
  // Newest first, so files go before the folders that were created for them.
  for (std::size_t i = g_slots_used.load(); i-- > 0;) {
    const char* p = g_slots[i].path.load();
    if (!p) continue;
    if (g_slots[i].kind.load() == static_cast<int>(Kind::Folder))
      ::rmdir(p);
    else
      ::unlink(p);
  }
}

extern "C" void on_fatal_signal(int sig) {
  if (g_committing.load() > 0) {
    g_held_signal = sig;  // commit() finishes, then raises it
    return;
  }
  remove_registered_paths();
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);  // delivered with the default action once the handler returns
}

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

// Checked on every transaction, so a handler reset to the default (a forked child) is installed again.
void install_signal_handlers() {
  for (int sig : kSignals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0) continue;
    // Leave a program's own handler, or an ignored signal, alone.
    if ((old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue;
    struct sigaction sa {};
    sa.sa_handler = on_fatal_signal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

// A registered path: the string lives here, the slot points at it.
class Registered {
 public:
  Registered() = default;
  Registered(fs::path path, Kind kind) : path_(std::make_unique<std::string>(path.string())) {
    index_ = g_slots_used.fetch_add(1);
    if (index_ >= kSlots) {
      g_slots_used.fetch_sub(1);
      path_.reset();
      throw ResourceError(path, "", "more than " + std::to_string(kSlots) + " output files in one command");
    }
    g_slots_live.fetch_add(1);
    g_slots[index_].kind.store(static_cast<int>(kind));
    g_slots[index_].path.store(path_->c_str());
  }
  Registered(Registered&& o) noexcept : path_(std::move(o.path_)), index_(o.index_) {}
  Registered& operator=(Registered&& o) noexcept {
    release();
    path_ = std::move(o.path_);
    index_ = o.index_;
    return *this;
  }
  ~Registered() { release(); }
  // Forgets the path (the file was published or removed).
  void release() {
    if (!path_) return;
    g_slots[index_].path.store(nullptr);
    path_.reset();
    // When nothing is registered any more, the table starts again from the first slot.
    if (g_slots_live.fetch_sub(1) == 1) {
      std::size_t used = g_slots_used.load();
      bool empty = true;
      for (std::size_t i = 0; i < used && empty; ++i) empty = g_slots[i].path.load() == nullptr;
      if (empty) g_slots_used.compare_exchange_strong(used, 0);
    }
  }
  bool empty() const { return !path_; }

 private:
  std::unique_ptr<std::string> path_;
  std::size_t index_ = 0;
};

// Holds signals for the duration of a commit, then delivers one that came meanwhile.
class HoldSignals {
 public:
  HoldSignals() { g_committing.fetch_add(1); }
  ~HoldSignals() {
    if (g_committing.fetch_sub(1) == 1 && g_held_signal != 0) {
      const int sig = g_held_signal;
      g_held_signal = 0;
      on_fatal_signal(sig);
    }
  }
};

// ---------------------------------------------------------------------------------------------------------
// File identity: the device and inode of an existing file (after following links), and the absolute path
// with every existing link resolved, for files that do not exist yet.

struct Identity {
  bool exists = false;  // stat() succeeded
  int stat_errno = 0;   // why it did not
  dev_t dev = 0;
  ino_t ino = 0;
  std::string key;
};

Identity identify(const fs::path& p) {
  Identity id;
  struct stat st {};
  if (::stat(p.c_str(), &st) == 0) {
    id.exists = true;
    id.dev = st.st_dev;
    id.ino = st.st_ino;
  } else {
    id.stat_errno = errno;
  }
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(fs::absolute(p, ec), ec);
  id.key = ec ? fs::absolute(p).lexically_normal().string() : canonical.string();
  return id;
}

bool same_file(const Identity& a, const Identity& b) {
  if (a.exists && b.exists) return a.dev == b.dev && a.ino == b.ino;
  return a.key == b.key;
}

std::string errno_text(int e) { return std::strerror(e); }

// Writes bytes to a new file `tmp` (which must not exist); removes it on failure.
void write_temporary(const fs::path& tmp, const fs::path& target, std::span<const std::byte> bytes) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw IoError(target, "cannot create a file in its folder: " + errno_text(errno));
  std::size_t done = 0;
  int error = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(tmp.c_str());
    throw IoError(target, "write failed: " + errno_text(error));
  }
}

OutputTransaction*& current_slot() {
  thread_local OutputTransaction* current = nullptr;
  return current;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------

fs::path temporary_beside(const fs::path& path) {
  static std::atomic<std::uint64_t> counter = 0;
  const std::uint64_t tag = mix64(static_cast<std::uint64_t>(::getpid()) * 1000003u + ++counter);
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, ".tmp-%08llx", static_cast<unsigned long long>(tag & 0xffffffffu));
  // The name starts with '.' so an interrupted write stays out of sight; a long name is shortened to fit
  // NAME_MAX (255 bytes on Linux file systems) with the suffix.
  constexpr std::size_t kNameMax = 255;
  std::string base = path.filename().string();
  const std::size_t room = kNameMax - 1 - std::strlen(suffix);
  if (base.size() > room) base.resize(room);
  return path.parent_path() / ("." + base + suffix);
}

bool rename_no_replace(const fs::path& from, const fs::path& to) {
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return true;
  if (errno == EEXIST) return false;
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
    throw IoError(to, "cannot put the finished file in place: " + errno_text(errno));
  // A file system without RENAME_NOREPLACE: link() never replaces either.
  if (::link(from.c_str(), to.c_str()) != 0) {
    if (errno == EEXIST) return false;
    throw IoError(to, "cannot put the finished file in place: " + errno_text(errno));
  }
  ::unlink(from.c_str());
  return true;
}

struct OutputTransaction::Impl {
  struct Output {
    fs::path path;
    std::string field;
    Identity id;
    bool existed = false;  // at declaration: may be replaced (with may_replace)
    fs::path temp;         // staged temporary, empty until staged
    Registered temp_entry;
  };
  struct Input {
    fs::path path;
    Identity id;
  };
  bool may_replace = false;
  bool create_folders = true;
  bool committed = false;
  std::deque<Output> outputs;  // a deque: staging keeps pointers to its elements while it grows
  std::vector<Input> inputs;
  std::vector<std::pair<fs::path, Registered>> created_folders;

  Output* find_output(const Identity& id) {
    for (Output& o : outputs)
      if (same_file(o.id, id)) return &o;
    return nullptr;
  }

  void discard() {
    std::error_code ec;
    for (Output& o : outputs) {
      if (!o.temp.empty()) ::unlink(o.temp.c_str());
      o.temp.clear();
      o.temp_entry.release();
    }
    for (auto it = created_folders.rbegin(); it != created_folders.rend(); ++it) {
      ::rmdir(it->first.c_str());
      it->second.release();
    }
    created_folders.clear();
  }
};

OutputTransaction::OutputTransaction(bool may_replace, bool create_folders) : impl_(std::make_unique<Impl>()) {
  impl_->may_replace = may_replace;
  impl_->create_folders = create_folders;
  install_signal_handlers();
  previous_ = current_slot();
  current_slot() = this;
}

OutputTransaction::~OutputTransaction() {
  if (!impl_->committed) impl_->discard();
  current_slot() = previous_;
}

OutputTransaction* OutputTransaction::current() { return current_slot(); }

void OutputTransaction::add_input(const fs::path& path) {
  const Identity id = identify(path);
  if (!id.exists) return;  // the reader says what is wrong with it
  for (const Impl::Input& in : impl_->inputs)
    if (same_file(in.id, id)) return;
  if (const Impl::Output* o = impl_->find_output(id))
    throw InputError(o->path, o->field,
                     "is also an input of this command (" + path.string() +
                         "); write the output to another file (--force never overwrites an input)");
  impl_->inputs.push_back({path, id});
}

void OutputTransaction::add_output(const fs::path& path, const std::string& field) {
  if (path.empty()) throw InputError("", field, "the output name is empty");
  const Identity id = identify(path);
  struct stat lst {};
  const bool present = ::lstat(path.c_str(), &lst) == 0;
  if (present && !id.exists && id.stat_errno == ELOOP)
    throw InputError(path, field, "is a loop of symbolic links");
  for (const Impl::Input& in : impl_->inputs)
    if (same_file(in.id, id))
      throw InputError(path, field,
                       "is also an input of this command" +
                           (in.path.string() != path.string() ? " (" + in.path.string() + ")" : std::string()) +
                           "; write the output to another file (--force never overwrites an input)");
  if (const Impl::Output* o = impl_->find_output(id))
    throw InputError(path, field,
                     o->path.string() == path.string()
                         ? std::string("is named twice as an output")
                         : "is the same file as the output " + o->path.string() + "; name each output once");
  {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw IoError(path, "is a folder; cannot write a file there");
  }
  if (present && !impl_->may_replace) throw InputError(path, field, "already exists; pass --force to overwrite it");

  check_can_create(path, field);

  Impl::Output o;
  o.path = path;
  o.field = field;
  o.id = id;
  o.existed = present;
  impl_->outputs.push_back(std::move(o));
}

void OutputTransaction::stage(std::span<const PendingFile> files) {
  // Several files of one writer (a header and its data) are staged together or not at all.
  std::vector<Impl::Output*> staged;
  try {
    for (const PendingFile& f : files) {
      Impl::Output* o = impl_->find_output(identify(f.path));
      if (!o) {
        add_output(f.path, "");
        o = &impl_->outputs.back();
      }
      if (!o->temp.empty()) {  // written again: the newer bytes win
        ::unlink(o->temp.c_str());
        o->temp.clear();
        o->temp_entry.release();
      }
      // Missing folders, outermost first.
      std::vector<fs::path> missing;
      std::error_code ec;
      if (impl_->create_folders)
        for (fs::path d = fs::absolute(f.path).parent_path(); !d.empty() && !fs::exists(d, ec) && d != d.root_path();
             d = d.parent_path())
          missing.push_back(d);
      for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
        if (::mkdir(it->c_str(), 0777) != 0 && errno != EEXIST)
          throw IoError(f.path, "cannot create the folder " + it->string() + ": " + errno_text(errno));
        impl_->created_folders.emplace_back(*it, Registered(*it, Kind::Folder));
      }
      const fs::path tmp = temporary_beside(f.path);
      Registered entry(tmp, Kind::File);
      write_temporary(tmp, f.path, f.bytes);
      o->temp = tmp;
      o->temp_entry = std::move(entry);
      staged.push_back(o);
    }
  } catch (...) {
    for (Impl::Output* o : staged) {
      ::unlink(o->temp.c_str());
      o->temp.clear();
      o->temp_entry.release();
    }
    throw;
  }
}

std::vector<fs::path> OutputTransaction::commit() {
  HoldSignals hold;
  struct Published {
    Impl::Output* output;
    fs::path backup;  // a hard link to the replaced file, empty if there was none
    Registered backup_entry;
  };
  std::vector<Published> done;
  try {
    for (Impl::Output& o : impl_->outputs) {
      if (o.temp.empty()) continue;  // declared but never written (e.g. an optional output)
      Published p{&o, {}, {}};
      struct stat st {};
      if (o.existed && impl_->may_replace && ::lstat(o.path.c_str(), &st) == 0) {
        // Replace, keeping a link to the old file until every output is in place.
        p.backup = temporary_beside(o.path);
        p.backup_entry = Registered(p.backup, Kind::File);
        if (::link(o.path.c_str(), p.backup.c_str()) != 0) {
          std::error_code ec;
          fs::copy_file(o.path, p.backup, ec);
          if (ec) throw IoError(o.path, "cannot keep a backup while replacing it: " + ec.message());
        }
        if (::rename(o.temp.c_str(), o.path.c_str()) != 0)
          throw IoError(o.path, "cannot put the finished file in place: " + errno_text(errno));
      } else if (!rename_no_replace(o.temp, o.path)) {
        throw IoError(o.path, "was created by another program while SIV worked; it is left untouched and no "
                              "output of this command was written");
      }
      o.temp.clear();
      o.temp_entry.release();
      done.push_back(std::move(p));
    }
  } catch (...) {
    // Undo: the old files back, the new ones away.
    for (auto it = done.rbegin(); it != done.rend(); ++it) {
      if (!it->backup.empty())
        ::rename(it->backup.c_str(), it->output->path.c_str());
      else
        ::unlink(it->output->path.c_str());
      it->backup_entry.release();
    }
    impl_->discard();
    throw;
  }
  std::vector<fs::path> published;
  for (Published& p : done) {
    if (!p.backup.empty()) ::unlink(p.backup.c_str());
    p.backup_entry.release();
    published.push_back(p.output->path);
  }
  for (auto& [folder, entry] : impl_->created_folders) entry.release();
  impl_->created_folders.clear();
  impl_->committed = true;
  return published;
}

void check_can_create(const fs::path& path, const std::string& field) {
  // The nearest existing ancestor must be a writable folder (missing ones are created on staging).
  fs::path folder = fs::absolute(path).parent_path();
  std::error_code ec;
  while (!folder.empty() && !fs::exists(folder, ec) && folder != folder.root_path()) folder = folder.parent_path();
  if (!fs::is_directory(folder, ec))
    throw InputError(path, field, "cannot be written: " + folder.string() + " is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw InputError(path, field, "cannot be written: the folder " + folder.string() + " is not writable (" +
                                      errno_text(errno) + ")");
}

void note_input_file(const fs::path& path) {
  if (OutputTransaction* t = OutputTransaction::current()) t->add_input(path);
}

}  // namespace siv
