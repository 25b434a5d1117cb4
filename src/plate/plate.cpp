// Assembling a plate: frames from each panel's ink, the layout at the given scale, each panel's drawing moved
// into its frame (place_drawing), then the annotation layer.
#include "plate/plate.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "drawing/compose.h"
#include "drawing/drawing_bounds.h"

namespace siv {
namespace {

using Vec2 = Eigen::Vector2d;

std::string panel_letter(std::size_t i) {
  std::string s;
  for (std::size_t k = i + 1; k > 0; k = (k - 1) / 26)
    s.insert(s.begin(), static_cast<char>('A' + (k - 1) % 26));
  return s;
}

std::vector<LabelRequest> requests_of(const std::vector<PlateLabel>& labels, Side side,
                                      const Affine2& plate_from_panel, const PlateParams& p,
                                      const MeasureText& measure, std::vector<std::size_t>& which) {
  std::vector<LabelRequest> out;
  which.clear();
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i].side == side) {
      out.push_back({plate_from_panel.apply(labels[i].anchor_mm), measure(labels[i].text, p.label_pt)});
      which.push_back(i);
    }
  return out;
}

}  // namespace

PanelSize panel_size(const Vec2& world, const Vec2& fixed, const std::vector<PlateLabel>& labels,
                     const PlateParams& p, const MeasureText& measure) {
  PanelSize s;
  s.figure_world_mm = world;
  s.figure_fixed_mm = fixed;
  for (const Side side : {Side::Left, Side::Right}) {
    std::vector<std::size_t> which;
    const std::vector<LabelRequest> r = requests_of(labels, side, Affine2{}, p, measure, which);
    double widest = 0;
    for (const LabelRequest& q : r) widest = std::max(widest, q.text.width_mm);
    // Slots are as tall as the tallest text (place_label_column).
    double slot = 0;
    for (const LabelRequest& q : r) slot = std::max(slot, q.text.ascent_mm + q.text.descent_mm);
    const double stack = r.empty() ? 0
                                   : static_cast<double>(r.size()) * (slot + p.label_columns.line_gap_mm) -
                                         p.label_columns.line_gap_mm;
    (side == Side::Left ? s.left_text_mm : s.right_text_mm) = widest;
    (side == Side::Left ? s.left_stack_mm : s.right_stack_mm) = stack;
  }
  return s;
}

PlateLayoutParams layout_params(const PlateParams& p, const MeasureText& measure) {
  PlateLayoutParams l = p.layout;
  const TextMetrics letter = measure("A", p.letter_pt);
  l.header_mm = letter.ascent_mm + letter.descent_mm + 0.5;
  if (p.scale_bar) {
    const Box b = scale_bar_box(1, p.bar, measure, scale_length_text(1));
    l.footer_mm = b.height();
  } else {
    l.footer_mm = 0;
  }
  l.leader_gap_mm = p.label_columns.leader_gap_mm;
  return l;
}

Plate make_plate(const std::vector<PlatePanel>& panels, double scale, const PlateParams& p,
                 const MeasureText& measure) {
  if (panels.empty()) throw Error("plate: no panels");
  if (!std::isfinite(scale) || !(scale > 0)) throw Error("plate: the scale must be > 0");
  if (!(p.label_pt > 0) || !(p.letter_pt > 0) || !(p.leader_width_pt > 0) || !(p.anchor_radius_pt > 0) ||
      !(p.leader_casing_pt >= 0) || !(p.anchor_halo_pt >= 0) || !(p.ink_pad_mm >= 0) ||
      !(p.scale_bar_fraction > 0 && p.scale_bar_fraction <= 1))
    throw Error("plate: a text size, line width, pad or the scale-bar fraction is out of range");

  // Frames: each panel's ink (world mm at `scale`) plus the pad.
  std::vector<PageBox> inks;
  std::vector<PanelSize> sizes;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    if (panels[i].drawing.polarity != panels[0].drawing.polarity)
      throw Error("plate: panel " + panel_letter(i) + " has another background than panel A");
    const std::optional<PageBox> ink = ink_bounds_mm(panels[i].drawing);
    if (!ink || !(ink->width() > 0) || !(ink->height() > 0))
      throw Error("plate: panel " + panel_letter(i) + " has no ink");
    inks.push_back(*ink);
    sizes.push_back(panel_size(Vec2(ink->width(), ink->height()) / scale, Vec2::Constant(2 * p.ink_pad_mm),
                               panels[i].labels, p, measure));
  }
  // The panels at `scale`, or shrunk by the factor that makes them fit when their ink came out wider than
  // their drawer expected: a uniform shrink of every panel keeps one exact scale (lines thin by the same
  // factor).
  PlateLayoutParams lp = layout_params(p, measure);
  const PlateLayout fit = layout_plate(sizes, lp);
  if (!lp.columns) lp.columns = fit.columns;
  const double plate_scale_k = std::min(scale, fit.scale), shrink = plate_scale_k / scale;
  Plate plate;
  plate.layout = layout_plate(sizes, lp, plate_scale_k);
  Drawing& d = plate.drawing;
  d.width_mm = plate.layout.width_mm;
  d.height_mm = plate.layout.height_mm;
  d.page_from_image = Affine2{};
  d.polarity = panels[0].drawing.polarity;

  Layer annotation;
  annotation.name = p.annotation_layer;
  std::vector<Stroke> casings, leaders;
  std::vector<Dot> halos, dots;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const PanelPlacement& pl = plate.layout.panels[i];
    // plate mm from the panel's page mm: shrink, then the ink's corner to the frame's, inside the pad.
    const Affine2 plate_from_panel = Affine2::translate(pl.figure.x0 + p.ink_pad_mm - shrink * inks[i].x0,
                                                        pl.figure.y0 + p.ink_pad_mm - shrink * inks[i].y0) *
                                     Affine2::scale(shrink, shrink);
    place_drawing(d, panels[i].drawing, plate_from_panel, panel_letter(i) + "/");
    plate.figures.push_back(pl.figure);

    // The letter.
    const TextMetrics lm = measure(panel_letter(i), p.letter_pt);
    Text letter;
    letter.size_pt = p.letter_pt;
    letter.utf8 = panel_letter(i);
    letter.origin = pl.letter_top_left + Vec2(0, lm.ascent_mm);
    annotation.texts.push_back(letter);
    plate.letters.push_back({pl.letter_top_left.x(), pl.letter_top_left.y(),
                             pl.letter_top_left.x() + lm.width_mm,
                             pl.letter_top_left.y() + lm.ascent_mm + lm.descent_mm});

    // The labels, column by column.
    for (const Side side : {Side::Left, Side::Right}) {
      std::vector<std::size_t> which;
      const std::vector<LabelRequest> r =
          requests_of(panels[i].labels, side, plate_from_panel, p, measure, which);
      const std::vector<PlacedLabel> placed =
          place_label_column(r, side == Side::Left ? pl.left : pl.right, p.label_columns);
      for (std::size_t k = 0; k < placed.size(); ++k) {
        const PlacedLabel& l = placed[k];
        const std::string& text = panels[i].labels[which[k]].text;
        if (p.leader_casing_pt > 0)
          casings.push_back({CurveKind::Polyline,
                             {{l.anchor_mm, p.leader_width_pt + p.leader_casing_pt, 0},
                              {l.leader_end_mm, p.leader_width_pt + p.leader_casing_pt, 0}},
                             {}});
        leaders.push_back({CurveKind::Polyline,
                           {{l.anchor_mm, p.leader_width_pt, 1}, {l.leader_end_mm, p.leader_width_pt, 1}},
                           {}});
        if (p.anchor_halo_pt > 0) halos.push_back({l.anchor_mm, p.anchor_radius_pt + p.anchor_halo_pt, 0});
        dots.push_back({l.anchor_mm, p.anchor_radius_pt, 1});
        Text t;
        t.size_pt = p.label_pt;
        t.utf8 = text;
        t.origin = l.text_origin_mm;
        annotation.texts.push_back(std::move(t));
        plate.labels.push_back(l);
      }
    }
  }
  annotation.strokes = casings;
  annotation.strokes.insert(annotation.strokes.end(), leaders.begin(), leaders.end());
  annotation.dots = halos;
  annotation.dots.insert(annotation.dots.end(), dots.begin(), dots.end());

  // The scale bar: the round length nearest a fraction of panel A's figure, under the grid.
  if (p.scale_bar) {
    const double length = round_scale_length_mm(p.scale_bar_fraction * inks[0].width() / scale);
    const Box& f = plate.layout.footer;
    plate.bar =
        add_scale_bar(annotation, length, plate_scale_k, Vec2(f.x0, 0.5 * (f.y0 + f.y1)), p.bar, measure);
  }
  d.layers.push_back(std::move(annotation));
  validate(d);
  if (const auto conflict = first_plate_conflict(plate)) throw Error("plate: " + *conflict);
  return plate;
}

std::optional<std::string> first_plate_conflict(const Plate& plate) {
  std::vector<Box> obstacles = plate.figures;
  obstacles.insert(obstacles.end(), plate.letters.begin(), plate.letters.end());
  if (plate.bar) obstacles.push_back(plate.bar->bar), obstacles.push_back(plate.bar->text);
  if (auto c = first_label_conflict(plate.labels, obstacles)) return c;
  // The fixed parts among themselves: figures, letters and the bar never overlap one another.
  for (std::size_t a = 0; a < obstacles.size(); ++a)
    for (std::size_t b = a + 1; b < obstacles.size(); ++b)
      if (boxes_overlap(obstacles[a], obstacles[b]))
        return "boxes " + to_string(obstacles[a]) + " and " + to_string(obstacles[b]) + " overlap";
  // Everything on the page.
  const Box page{0, 0, plate.drawing.width_mm, plate.drawing.height_mm};
  for (const Box& b : obstacles)
    if (b.x0 < page.x0 - 1e-9 || b.y0 < page.y0 - 1e-9 || b.x1 > page.x1 + 1e-9 || b.y1 > page.y1 + 1e-9)
      return "box " + to_string(b) + " is not on the page";
  for (const PlacedLabel& l : plate.labels) {
    const Box& b = l.text_box;
    if (b.x0 < page.x0 - 1e-9 || b.y0 < page.y0 - 1e-9 || b.x1 > page.x1 + 1e-9 || b.y1 > page.y1 + 1e-9)
      return "label text " + to_string(b) + " is not on the page";
  }
  return std::nullopt;
}

}  // namespace siv
