// Shared input checks of hatching and stippling.
#include "npr/placement_checks.h"

#include <cmath>
#include <limits>

#include "core/checks.h"
#include "core/error.h"

namespace siv {

void check_placement_inputs(const GBuffers& g, const LightMap& light, std::uint8_t label, double page_mm_per_px,
                            const std::string& who, const std::string& noun) {
  require_above(page_mm_per_px, 0, std::numeric_limits<double>::max(), {}, "page_mm_per_px");
  if (label == 0) throw Error(who + ": label 0 means no hit and has no " + noun);
  if (light.blurred.width() != g.width() || light.blurred.height() != g.height())
    throw Error(who + ": the blurred light map is " + std::to_string(light.blurred.width()) + " x " +
                std::to_string(light.blurred.height()) + ", the G-buffers are " + std::to_string(g.width()) + " x " +
                std::to_string(g.height()));
}

void check_grid_size(int w, int h, double spacing_mm, double spacing_px, const std::string& field) {
  constexpr double kMaxGridPoints = 2e7;  // refuse a spacing that would make more candidate points than this
  if (std::ceil(w / spacing_px) * std::ceil(h / spacing_px) > kMaxGridPoints)
    throw InputError({}, field, "spacing " + std::to_string(spacing_mm) + " mm is " + std::to_string(spacing_px) +
                                    " G-buffer px: more than 2e7 grid points on this page (the grid covers the whole G-buffer)");
}

}  // namespace siv
