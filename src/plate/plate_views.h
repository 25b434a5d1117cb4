// The cameras of a plate (issue 23): one per named view, all orthographic with the same mm per pixel, so that
// every view drawn at one page scale shows the specimen at one scale; each frames the drawn segments' box as
// that view sees it.
#pragma once

#include <vector>

#include "camera/camera.h"
#include "gbuffer/raycast.h"

namespace siv {

struct PlateViewsParams {
  int longest_side_px = 1024;  // the largest view's longer side, px; the others keep its mm per px; 16..16384
  double margin = 0.03;        // fraction of each view's extent added on every side; 0..1
};

// Orthographic cameras looking along view_rotation(view), centred on the box's centre, each just large enough
// for the box projected in its view plus the margin, all with mm_per_px equal to the largest view's. Throws
// InputError (field "--views") for no views, Error for an empty or non-finite box or bad parameters.
std::vector<Camera> common_scale_cameras(const WorldBox& box, const std::vector<ViewPreset>& views,
                                         const PlateViewsParams& params = {});

}  // namespace siv
