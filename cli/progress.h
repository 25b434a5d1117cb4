// A progress bar on stderr for long work, drawn only when stderr is a terminal (and not --quiet):
// "ray casting  [##########..........]  50%".
#pragma once

#include <string>

namespace siv::cli {

class ProgressBar {
 public:
  // Enabled only if `wanted` and stderr is a terminal.
  explicit ProgressBar(bool wanted);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Redraws when the stage changes or the percentage moves.
  void update(const std::string& stage, double fraction);
  // Ends the line (called by the destructor too).
  void finish();

 private:
  bool enabled_ = false, drawn_ = false;
  std::string stage_;
  int percent_ = -1;
};

}  // namespace siv::cli
