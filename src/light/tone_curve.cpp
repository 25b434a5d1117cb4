// Tone curves: levels and gamma from light to target ink (issue 19), and the ink of overlapping marks.
#include "light/tone_curve.h"

#include <algorithm>
#include <cmath>

#include "core/checks.h"
#include "core/error.h"

namespace siv {

void check_tone_curve(const ToneCurve& c, const std::filesystem::path& file, const std::string& where) {
  require_above(c.white, 0, 1, file, where + ".white");
  require_in(c.black, 0, 1, file, where + ".black");
  if (!(c.black < c.white)) throw InputError(file, where + ".black", "must be below white");
  require_in(c.gamma, 0.1, 10, file, where + ".gamma");
  require_above(c.ink_max, 0, 0.95, file, where + ".ink_max");
}

double tone_ink(const ToneCurve& c, double light) {
  if (std::isnan(light)) return 0;
  const double l = std::clamp(light, 0.0, 1.0);
  if (l >= c.white) return 0;
  if (l <= c.black) return c.ink_max;
  const double u = (c.white - l) / (c.white - c.black);
  return c.ink_max * std::pow(u, c.gamma);
}

double overlapping_area_for_ink(double ink) { return -std::log1p(-std::clamp(ink, 0.0, 0.99)); }

}  // namespace siv
