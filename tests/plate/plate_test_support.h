// Fixtures of the plate tests: a phantom with three separate box- and ball-shaped segments, synthetic panel
// drawings, and running a client.
#pragma once

#include <filesystem>
#include <string>
#include <utility>

#include "drawing/drawing.h"
#include "plate/plate.h"
#include "segment/segmentation.h"
#include "style/style.h"
#include "volume/volume.h"

namespace siv::test {

// A 64^3 volume, 1 mm voxels, voxel centres from -31.5 to 31.5 mm on each axis (LPS), with three segments
// whose projections never overlap in the six named views: "block" (label 1, the box [-20, 4] x [-20, -4] x
// [-10, 14] mm), "ball" (label 2, centre (14, 14, -18), radius 7 mm) and "rod" (label 3, [8, 14] x [-14, -6]
// x [16, 28]). A voxel belongs to a shape when its centre lies inside.
std::pair<Volume, Segmentation> three_segment_phantom();
inline constexpr double kBlockLo[3] = {-20, -20, -10}, kBlockHi[3] = {4, -4, 14};

// Shading only (every label), page mm parameters small enough for small views.
Style plate_test_style(int size_px);

// A panel drawing: an ellipse outline of radii (rx, ry) mm centred at (cx, cy) on a w x h mm page
// (page_from_image the identity), with `labels` anchored at given points.
PlatePanel ellipse_panel(double w, double h, double cx, double cy, double rx, double ry,
                         std::vector<PlateLabel> labels);

struct ClientResult {
  int exit_code = -1;
  std::string output;
};
ClientResult run_client(const std::string& command);

std::filesystem::path plate_scratch(const std::string& name);  // a fresh folder under the build folder

}  // namespace siv::test
