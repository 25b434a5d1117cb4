#include "npr/shading.h"

#include "core/checks.h"

namespace siv {

void check_shading_params(const ShadingLabelParams& p, const std::filesystem::path& file, const std::string& where) {
  require_below(p.threshold, 0, 1, file, where + ".threshold");
}

void check_shading_params(const ShadingGlobalParams& p, const std::filesystem::path& file, const std::string& where) {
  require_in(p.shade_maximum, 0, 1, file, where + ".shade_maximum");
}

}  // namespace siv
