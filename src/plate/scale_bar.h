// The plate's scale bar (issue 23): a round length, 1, 2 or 5 x 10^n mm, drawn as one vector stroke whose ink
// is exactly that length times the page scale, with its text beside it.
#pragma once

#include <Eigen/Core>
#include <string>

#include "drawing/drawing.h"
#include "plate/page_box.h"
#include "plate/text_metrics.h"

namespace siv {

// The 1, 2 or 5 x 10^n mm nearest to `target_mm` in ratio (ties to the longer). Throws Error unless
// target_mm is finite and in [1e-6, 1e9].
double round_scale_length_mm(double target_mm);

// "10 mm", "0.5 mm", "200 mm": the length in the shortest form.
std::string scale_length_text(double length_mm);

struct ScaleBarParams {
  double width_pt = 1.6;     // the bar's thickness; > 0
  double text_pt = 7;        // its text's size; > 0
  double text_gap_mm = 1.5;  // between the bar's right end and its text; >= 0
};

struct ScaleBarPlacement {
  double length_mm = 0;       // world mm the bar stands for
  double page_length_mm = 0;  // its ink on the page: length_mm * page scale
  Box bar;                    // the bar's ink, page mm
  Box text;                   // its text's box, page mm
  std::string label;          // "10 mm"
};

// A bar `length_mm` long at `scale` (page mm per world mm, > 0) whose ink starts at `left_mm` (x) and whose
// centre line is at `centre_y_mm`: appended to `layer` as one round-capped polyline stroke inset by half its
// width at both ends (so the ink is exactly page_length_mm long) and one text, all in the layer's image px,
// which must be page mm (a plate's page_from_image is the identity). Throws Error for a bad length or scale.
ScaleBarPlacement add_scale_bar(Layer& layer, double length_mm, double scale,
                                const Eigen::Vector2d& left_centre_mm, const ScaleBarParams& params,
                                const MeasureText& measure);

// The box add_scale_bar will fill, without drawing: for the layout.
Box scale_bar_box(double page_length_mm, const ScaleBarParams& params, const MeasureText& measure,
                  const std::string& label);

}  // namespace siv
