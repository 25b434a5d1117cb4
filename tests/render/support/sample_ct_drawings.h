// The sample CT's illustrations for the backend tests: the demo's segmentation (skull 300..3100 HU and brain,
// grown from the demo's seeds, as `siv demo` scripts it) drawn with one of share/presets at a small G-buffer.
#pragma once

#include <string>
#include <vector>

#include "drawing/drawing.h"

namespace siv::test {

// The presets' names (share/presets/*.json), sorted.
std::vector<std::string> preset_names();

// The sample CT (share/sample/cranium.nrrd; tools/make_sample_ct.py makes it) segmented as the demo does,
// from the default anterior view, in `preset` with the G-buffer's longer side `size_px`. The volume and the
// segmentation are made once per process.
Drawing sample_ct_drawing(const std::string& preset, int size_px);

}  // namespace siv::test
