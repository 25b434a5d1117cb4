#include "gbuffer/gbuffers.h"

#include <limits>

namespace siv {

GBuffers make_empty_gbuffers(int width, int height) {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  GBuffers g;
  g.depth_mm = Image<float>(width, height, inf);
  g.normal = Image<Eigen::Vector3f>(width, height, Eigen::Vector3f::Zero());
  g.world_mm = Image<Eigen::Vector3f>(width, height, Eigen::Vector3f::Constant(nan));
  g.label = Image<std::uint8_t>(width, height, 0);
  g.segment = Image<std::uint16_t>(width, height, 0);
  g.value = Image<float>(width, height, nan);
  g.coverage = Image<float>(width, height, 0.0f);
  g.cut = Image<std::uint8_t>(width, height, 0);
  return g;
}

}  // namespace siv
