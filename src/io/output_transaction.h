// A command's outputs as one transaction (issue 16): every output is checked against the files the command
// reads and against its other outputs by file identity (after resolving links, not by name), written to a
// hidden temporary beside its target, and published only when all are complete. A failure, a full disk or a
// signal (SIGINT, SIGTERM, SIGHUP, SIGQUIT) therefore leaves either every old file or every new one, and no
// temporaries; without `may_replace` publishing never replaces a file, not even one that another program
// created after the check (renameat2 RENAME_NOREPLACE, or link + unlink where the file system lacks it).
#pragma once

#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "io/file_io.h"

namespace siv {

class OutputTransaction {
 public:
  // Opens the transaction and makes it the current one of this thread: write_file_atomic and
  // write_files_atomic then stage into it, and every file read through file_io registers as an input.
  // may_replace: existing outputs may be replaced (--force). create_folders: staging creates missing
  // folders (and a failure removes them again); otherwise a missing folder is an IoError.
  explicit OutputTransaction(bool may_replace, bool create_folders = true);
  // Unless committed: removes every temporary and every folder it created (if still empty).
  ~OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;

  // A file the command reads. Throws InputError if it is one of the declared outputs.
  void add_input(const std::filesystem::path& path);

  // Declares an output before any work. Throws InputError (naming `path` and `field`, e.g. "-o") if it is
  // one of the inputs (with or without may_replace), the same file as another output, an existing file
  // without may_replace, or lies in a folder that is not a folder or not writable; IoError if it is a folder.
  void add_output(const std::filesystem::path& path, const std::string& field = "");

  // Writes the files to temporaries beside their targets, creating missing folders; undeclared targets are
  // declared first (so a header's data file is checked like its header). Throws InputError or IoError,
  // leaving nothing of these files behind.
  void stage(std::span<const PendingFile> files);

  // Publishes every staged file. Signals that arrive meanwhile are held until it is done. Throws IoError
  // (after restoring the old files and removing the new ones) if a file cannot be put in place, e.g.
  // because another program created it since the check. Returns the published paths in the order declared.
  std::vector<std::filesystem::path> commit();

  // The open transaction of this thread, or nullptr.
  static OutputTransaction* current();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  OutputTransaction* previous_ = nullptr;
};

// Throws InputError naming `path` and `field` unless a file could be created there: the nearest existing
// folder above it must be a folder and writable.
void check_can_create(const std::filesystem::path& path, const std::string& field);

// Called by the readers for every file they open as input; registers it with the current transaction.
void note_input_file(const std::filesystem::path& path);

// A hidden temporary name beside `path`, unique per process and call, that fits the file system's name
// limit even when `path`'s own name is close to it.
std::filesystem::path temporary_beside(const std::filesystem::path& path);

// Puts `from` in place as `to` without ever replacing an existing `to`. False (errno EEXIST) if `to` exists.
bool rename_no_replace(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace siv
