// A figure plate (issue 23): several views of one specimen drawn at one scale, placed on one page in a row or
// a grid, with panel letters, a scale bar and labels whose leaders start deep inside each segment's visible
// region. All annotation goes into one layer of its own (an SVG layer, a PDF optional content group).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "drawing/drawing.h"
#include "plate/label_layout.h"
#include "plate/plate_layout.h"
#include "plate/scale_bar.h"
#include "plate/text_metrics.h"

namespace siv {

struct PlateLabel {
  std::string text;                 // one line, no control characters
  Eigen::Vector2d anchor_mm{0, 0};  // the leader's start in the panel drawing's page mm
  Side side = Side::Left;           // which column it goes to (label_side of the figure it labels)
};

// One view, already drawn at the plate's scale (page mm per world mm), on a page of its own.
struct PlatePanel {
  Drawing drawing;
  std::vector<PlateLabel> labels;
};

struct PlateParams {
  PlateLayoutParams layout;  // width_mm, columns, gaps (header_mm and footer_mm are set from the fonts)
  LabelColumnParams label_columns;
  double label_pt = 7;           // label text size
  double letter_pt = 10;         // panel letter size
  double leader_width_pt = 0.4;  // leader line width
  double leader_casing_pt =
      1.2;  // the paper-coloured casing under each leader (so it shows on dark ink); 0 = none
  double anchor_radius_pt = 1.1;  // the dot at the anchor
  double anchor_halo_pt = 0.7;    // its paper-coloured ring; 0 = none
  double ink_pad_mm = 0.4;        // room kept around each figure's ink
  bool scale_bar = true;
  double scale_bar_fraction =
      0.2;  // the bar's length: the round length nearest this fraction of panel A's width
  ScaleBarParams bar;
  std::string annotation_layer = "annotation";
};

struct Plate {
  Drawing drawing;  // page_from_image is the identity: image px are page mm
  PlateLayout layout;
  std::optional<ScaleBarPlacement> bar;
  std::vector<PlacedLabel> labels;  // every panel's, page mm
  std::vector<Box> figures;         // each panel's figure frame (its ink plus the pad)
  std::vector<Box> letters;         // each panel letter's box
};

// The size a panel needs for the layout: its figure (world mm x scale + fixed mm) and its label columns.
PanelSize panel_size(const Eigen::Vector2d& figure_world_mm, const Eigen::Vector2d& figure_fixed_mm,
                     const std::vector<PlateLabel>& labels, const PlateParams& params,
                     const MeasureText& measure);

// The strips' heights from the fonts: header_mm holds a letter, footer_mm the scale bar (0 without one).
PlateLayoutParams layout_params(const PlateParams& params, const MeasureText& measure);

// Places the panels at `scale` (page mm per world mm; each panel's figure is framed on its drawing's ink; if
// the panels do not fit the width at that scale, every one is shrunk by the one factor that makes them fit,
// and the plate's scale, layout.scale, is scale times that factor), letters them A, B, C, ..., places the
// labels and the scale bar, and checks the result: no two leaders cross, no text overlaps another text, a
// figure, a letter or the scale bar (Error naming the rule broken, never a partial plate). Panels must share
// a polarity and have ink (Error otherwise).
Plate make_plate(const std::vector<PlatePanel>& panels, double scale, const PlateParams& params,
                 const MeasureText& measure);

// Every rule of make_plate's check, on a finished plate; the first one broken, or nothing.
std::optional<std::string> first_plate_conflict(const Plate& plate);

}  // namespace siv
