// A plate's page (issue 23): panels in a row or a grid that fits a journal's column width, every figure at
// one common scale, each panel a letter strip above its figure with label columns on the figure's sides, and
// a strip for the scale bar under the grid. Pure geometry in page mm: the sizes in, the boxes out.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "plate/label_layout.h"
#include "plate/page_box.h"

namespace siv {

// What one panel needs. Its figure is figure_fixed_mm + scale * figure_world_mm on the page (world mm times
// the plate's scale, plus what does not scale: the ink of lines past the silhouette).
struct PanelSize {
  Eigen::Vector2d figure_world_mm{0, 0};         // >= 0
  Eigen::Vector2d figure_fixed_mm{0, 0};         // >= 0
  double left_text_mm = 0, right_text_mm = 0;    // the widest label text on each side; 0 = no label there
  double left_stack_mm = 0, right_stack_mm = 0;  // the height the side's stacked texts need
};

struct PlateLayoutParams {
  double width_mm = 175;       // the page's width (a journal column: 85, 175); > 0
  double margin_mm = 2;        // blank border; >= 0
  double gap_mm = 4;           // between panels, and above the scale-bar strip; >= 0
  double leader_run_mm = 3;    // from a figure's side to the end of its leaders; >= 0
  double leader_gap_mm = 0.8;  // from a leader's end to its text; >= 0
  double header_mm = 5;        // the letter strip above each figure; >= 0
  double footer_mm = 0;        // the scale-bar strip's height; 0 = none
  int columns = 0;             // panels per row; 0 = the most whose figures stay min_figure_mm wide
  double min_figure_mm = 25;   // see columns; > 0
};

struct PanelPlacement {
  Box panel;                              // the panel's box: letter strip, figure and label columns
  Box figure;                             // where the figure goes (its size from PanelSize at the scale)
  LabelColumn left, right;                // the label columns (y range: the panel below its letter strip)
  Eigen::Vector2d letter_top_left{0, 0};  // the letter strip's top-left corner
};

struct PlateLayout {
  double scale = 0;  // page mm per world mm, the same for every figure
  int columns = 0, rows = 0;
  double width_mm = 0, height_mm = 0;  // the page
  std::vector<PanelPlacement> panels;  // in the order given, row by row
  Box footer;                          // the scale bar's strip (empty when footer_mm is 0), left-aligned with
                                       // the first panel's figure
};

// The largest scale at which `columns` panels per row fit the width. Throws Error when even at scale 0 the
// panels' fixed parts (label texts, gaps) are wider than the page.
double plate_scale(const std::vector<PanelSize>& panels, int columns, const PlateLayoutParams& params);

// The layout: at `scale` when given (Error if the panels then do not fit the width), else at plate_scale of
// params.columns (or the column count chosen as params.columns says). Throws Error for bad parameters and for
// no panels.
PlateLayout layout_plate(const std::vector<PanelSize>& panels, const PlateLayoutParams& params,
                         std::optional<double> scale = std::nullopt);

std::string to_string(const PlateLayout& layout);  // "175 x 62.3 mm, 3 x 1 panels, scale 0.2871"

}  // namespace siv
