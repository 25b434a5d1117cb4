// Warnings handed to the current sink.
#include "core/warnings.h"

#include <iostream>

#include "core/error.h"

namespace siv {
namespace {

ScopedWarningSink*& current_sink() {
  thread_local ScopedWarningSink* current = nullptr;
  return current;
}

}  // namespace

std::string to_string(const Warning& w) { return format_error_location(w.file, w.field, w.message); }

void warn(const std::filesystem::path& file, const std::string& field, const std::string& message) {
  const Warning w{file, field, message};
  if (ScopedWarningSink* s = current_sink()) {
    s->report(w);
    return;
  }
  std::cerr << "siv: warning: " << to_string(w) << "\n";
}

ScopedWarningSink::ScopedWarningSink(WarningSink sink) : sink_(std::move(sink)), previous_(current_sink()) {
  current_sink() = this;
}

ScopedWarningSink::~ScopedWarningSink() { current_sink() = previous_; }

void ScopedWarningSink::report(const Warning& w) const { sink_(w); }

}  // namespace siv
