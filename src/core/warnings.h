// Warnings (issue 16): the input was used, but something it asked for was changed (voxels dropped, layers
// overlapping, a default taken). The library never prints; it hands each warning to the sink current on
// this thread. The command line prints them on stderr, or with --strict turns each into a refusal.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace siv {

struct Warning {
  std::filesystem::path file;  // empty if none
  std::string field;           // the key or header field, empty if none
  std::string message;         // what was changed, and how much
};

// "FILE: FIELD: MESSAGE" with empty parts left out.
std::string to_string(const Warning& w);

using WarningSink = std::function<void(const Warning&)>;

// Reports a warning to the current sink; with none, prints "siv: warning: ..." on stderr. A sink may
// throw (--strict) to refuse the input instead.
void warn(const std::filesystem::path& file, const std::string& field, const std::string& message);

// Makes `sink` current on this thread for the scope's lifetime.
class ScopedWarningSink {
 public:
  explicit ScopedWarningSink(WarningSink sink);
  ~ScopedWarningSink();
  ScopedWarningSink(const ScopedWarningSink&) = delete;
  ScopedWarningSink& operator=(const ScopedWarningSink&) = delete;
  void report(const Warning& w) const;

 private:
  WarningSink sink_;
  ScopedWarningSink* previous_;
};

}  // namespace siv
