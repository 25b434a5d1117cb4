#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace siv::cli {

ProgressBar::ProgressBar(bool wanted) : enabled_(wanted && isatty(STDERR_FILENO) != 0) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(const std::string& stage, double fraction) {
  if (!enabled_) return;
  const int percent = static_cast<int>(std::lround(100 * std::clamp(fraction, 0.0, 1.0)));
  if (stage == stage_ && percent == percent_) return;
  if (stage != stage_ && drawn_) std::fputc('\n', stderr);
  stage_ = stage;
  percent_ = percent;
  constexpr int kWidth = 30;
  const int filled = percent * kWidth / 100;
  std::fprintf(stderr, "\r%-14s [%.*s%.*s] %3d%%", stage.c_str(), filled, "##############################", kWidth - filled,
               "..............................", percent);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (enabled_ && drawn_) std::fputc('\n', stderr);
  drawn_ = false;
  stage_.clear();
  percent_ = -1;
}

}  // namespace siv::cli
