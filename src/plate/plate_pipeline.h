// From G-buffers to a plate (issue 23): each view's label anchors and label sides from its buffers, the
// common scale from a layout of the estimated panels, each view drawn at that scale (its style's page made
// exactly the image at that scale, so page-mm parameters mean what they say on the plate), then make_plate.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "camera/camera.h"
#include "gbuffer/gbuffers.h"
#include "plate/label_anchor.h"
#include "plate/plate.h"
#include "segment/segmentation.h"
#include "style/style.h"

namespace siv {

struct PlateView {
  Camera camera;  // all views' cameras share mm_per_px (common_scale_cameras)
  GBuffers gbuffers;
};

struct PlatePipelineParams {
  PlateParams plate;
  bool labels = true;
  std::map<std::uint16_t, std::string> label_texts;  // segment id -> its label (default: the segment's name)
  double min_label_fraction = 0.0005;  // a segment is labelled where it has this share of the hits
  std::int64_t min_label_px = 16;      // and at least this many pixels
};

struct PlateResult {
  Plate plate;
  double world_mm_per_px = 0;                       // the cameras' common mm per px
  std::vector<std::vector<SegmentAnchor>> anchors;  // per view, the labelled segments' anchors
};

// Throws Error when the cameras do not share mm_per_px (within 1e-9 relative) or a view has no hit, and what
// make_plate throws.
PlateResult plate_from_views(std::vector<PlateView> views, const Segmentation& segmentation,
                             const Style& style, const PlatePipelineParams& params,
                             const MeasureText& measure);

}  // namespace siv
