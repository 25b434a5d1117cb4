// The sample CT's illustrations in each preset (sample_ct_drawings.h).
#include "support/sample_ct_drawings.h"

#include "illustrate/illustrate.h"
#include "io/volume_io.h"
#include "segment/segmentation.h"
#include "session/replay.h"
#include "session/session.h"
#include "style/style.h"

namespace siv::test {
namespace {

const std::filesystem::path kShare = SIV_SHARE_DIR;

struct SampleCt {
  Volume volume;
  Segmentation segmentation;
};

// siv demo's operations (sample_ct_demo_operations): the skull by range, the brain by tolerance.
const SampleCt& sample_ct() {
  static const SampleCt ct = [] {
    SampleCt s{read_volume(kShare / "sample" / "cranium.nrrd"), {}};
    s.segmentation = make_segmentation(s.volume);
    ReplayContext context;
    apply_operations(sample_ct_demo_operations(), s.volume, s.segmentation, context, "");
    return s;
  }();
  return ct;
}

}  // namespace

std::vector<std::string> preset_names() {
  return siv::preset_names({kShare / "presets"});
}

Drawing sample_ct_drawing(const std::string& preset, int size_px) {
  const SampleCt& ct = sample_ct();
  Style style = read_style(kShare / "presets" / (preset + ".json"));
  style.gbuffer.size_px = size_px;
  const Camera camera = default_camera(ct.volume, ct.segmentation, style);
  return illustrate(ct.volume, ct.segmentation, camera, style).drawing;
}

}  // namespace siv::test
