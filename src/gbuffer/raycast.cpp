#include "gbuffer/raycast.h"

#include "core/checks.h"

namespace siv {

void check_raycast_params(const RaycastParams& p, const std::filesystem::path& file, const std::string& where) {
  for (std::size_t i = 0; i < p.drawn_labels.size(); ++i)
    require_int_in(p.drawn_labels[i], 1, 255, file, where + ".drawn_labels[" + std::to_string(i) + "]");
  require_in(p.mask_sigma_voxels, 0, 3, file, where + ".mask_sigma_voxels");
  require_above(p.step_voxels, 0, 1, file, where + ".step_voxels");
  require_int_in(p.threads, 0, 1024, file, where + ".threads");
}

}  // namespace siv

namespace siv {

std::string_view surface_mode_name(SurfaceMode m) { return m == SurfaceMode::Subvoxel ? "subvoxel" : "nearest"; }
std::optional<SurfaceMode> surface_mode_from_name(std::string_view name) {
  if (name == "subvoxel") return SurfaceMode::Subvoxel;
  if (name == "nearest") return SurfaceMode::Nearest;
  return std::nullopt;
}

std::string_view normal_source_name(NormalSource s) { return s == NormalSource::Mask ? "mask" : "volume"; }
std::optional<NormalSource> normal_source_from_name(std::string_view name) {
  if (name == "mask") return NormalSource::Mask;
  if (name == "volume") return NormalSource::Volume;
  return std::nullopt;
}

}  // namespace siv
