#include "support/test_gbuffers.h"

namespace siv::test {

void set_flat_hit(GBuffers& g, int x, int y, std::uint8_t label, float coverage) {
  g.label(x, y) = label;
  g.segment(x, y) = label;
  g.coverage(x, y) = coverage;
  g.depth_mm(x, y) = 100;
  g.value(x, y) = 0;
  g.normal(x, y) = Eigen::Vector3f(0, 0, -1);
  g.world_mm(x, y) = Eigen::Vector3f(static_cast<float>(x + 0.5), static_cast<float>(y + 0.5), 0);
}

GBuffers flat_gbuffers(int w, int h) {
  GBuffers g = make_empty_gbuffers(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) set_flat_hit(g, x, y, 1);
  return g;
}

LightMap ramp_light(const GBuffers& g) {
  LightMap m{Image<float>(g.width(), g.height(), 0.5f), Image<float>(g.width(), g.height(), 0.0f)};
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g.is_hit(x, y)) m.blurred(x, y) = static_cast<float>(x) / static_cast<float>(g.width() - 1);
  return m;
}

LightMap constant_light(const GBuffers& g, float value) {
  return {Image<float>(g.width(), g.height(), value), Image<float>(g.width(), g.height(), value)};
}

}  // namespace siv::test
