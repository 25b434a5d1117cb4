// Labels along a figure's sides (issue 23; boundary labelling with straight leaders, Bekos et al. 2007): each
// label's text sits in a column beside the figure, in a slot of its own (1D packing that keeps the texts in
// the order of their anchors and moves them as little as possible), and the slots are handed to the anchors
// so that the total leader length is least among the orders reachable by swapping crossing pairs: a crossing
// pair is never shortest (the triangle inequality), so no two leaders of a column cross.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "plate/page_box.h"
#include "plate/text_metrics.h"

namespace siv {

enum class Side { Left, Right };

// A label to place: where its leader starts and how big its text is (page mm).
struct LabelRequest {
  Eigen::Vector2d anchor_mm{0, 0};
  TextMetrics text;
};

// The side a label goes to: left when its anchor lies left of the figure's centre line, else right. Leaders
// of the two sides then never meet: each stays on its own side of that line.
Side label_side(const Eigen::Vector2d& anchor_mm, const Box& figure);

struct LabelColumnParams {
  double leader_gap_mm = 0.8;  // between a leader's end and its text; >= 0
  double line_gap_mm = 0.8;    // between the boxes of two stacked texts; >= 0
};

// One side's column: its texts are right-aligned to (Left) or left-aligned from (Right) `edge_x_mm` less or
// plus the leader gap, where the leaders end; slots lie within [y_min_mm, y_max_mm] if they fit, else the
// stack is centred on that range's middle.
struct LabelColumn {
  Side side = Side::Left;
  double edge_x_mm = 0;
  double y_min_mm = 0, y_max_mm = 0;
};

struct PlacedLabel {
  std::size_t request = 0;               // index into the requests
  Eigen::Vector2d anchor_mm{0, 0};       // the leader's start (a dot is drawn there)
  Eigen::Vector2d leader_end_mm{0, 0};   // on the column's edge, at the text's middle height
  Eigen::Vector2d text_origin_mm{0, 0};  // the text's baseline origin (left end)
  Box text_box;                          // advance width x (ascent + descent)
};

// The height the stacked texts need, mm: one slot per text, each as tall as the tallest text, and the gaps.
double column_stack_height_mm(const std::vector<LabelRequest>& requests, const LabelColumnParams& params);

// Places every request in the column (their anchors should lie on the column's side of its edge). Returns one
// PlacedLabel per request, in request order. Throws Error for bad parameters.
std::vector<PlacedLabel> place_label_column(const std::vector<LabelRequest>& requests,
                                            const LabelColumn& column, const LabelColumnParams& params = {});

// The first rule a set of placed labels breaks, or nothing: two leaders that cross, two texts that overlap
// (or come nearer than `text_clearance_mm`), a text that overlaps an obstacle (the figures, the panel
// letters, the scale bar), a leader that passes through a text.
std::optional<std::string> first_label_conflict(const std::vector<PlacedLabel>& labels,
                                                const std::vector<Box>& obstacles,
                                                double text_clearance_mm = 0);

}  // namespace siv
