#include "light/light_map.h"

#include "core/checks.h"

namespace siv {

void check_light_params(const LightParams& p, const std::filesystem::path& file, const std::string& where) {
  require_in(p.theta_deg, 0, 180, file, where + ".theta_deg");
  require_in(p.phi_deg, -360, 360, file, where + ".phi_deg");
  require_in(p.ambient, 0, 10, file, where + ".ambient");
  require_in(p.diffuse, 0, 10, file, where + ".diffuse");
  require_in(p.specular, 0, 10, file, where + ".specular");
  require_in(p.specular_exponent, 1, 1000, file, where + ".specular_exponent");
  require_in(p.value_weight, 0, 1, file, where + ".value_weight");
  require_in(p.blur_sigma_px, 0, 64, file, where + ".blur_sigma_px");
}

}  // namespace siv
