// The font-free text estimate.
#include "plate/text_metrics.h"

namespace siv {

TextMetrics estimate_text_metrics(const std::string& utf8, double size_pt) {
  const double em_mm = size_pt * 25.4 / 72.0;
  return {0.62 * em_mm * static_cast<double>(utf8.size()), 0.93 * em_mm, 0.24 * em_mm};
}

}  // namespace siv
