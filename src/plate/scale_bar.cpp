// Round scale lengths and the bar as a stroke.
#include "plate/scale_bar.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace siv {

double round_scale_length_mm(double target_mm) {
  if (!std::isfinite(target_mm) || target_mm < 1e-6 || target_mm > 1e9)
    throw Error("scale bar: the target length " + std::to_string(target_mm) + " mm is not in [1e-6, 1e9]");
  const double decade = std::pow(10.0, std::floor(std::log10(target_mm)));
  double best = decade, best_ratio = INFINITY;
  for (const double base : {1.0, 2.0, 5.0, 10.0}) {
    const double l = base * decade;
    const double ratio = std::abs(std::log(l / target_mm));
    if (ratio <= best_ratio + 1e-12) best = l, best_ratio = std::min(best_ratio, ratio);
  }
  return best;
}

std::string scale_length_text(double length_mm) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6g mm", length_mm);
  return text;
}

Box scale_bar_box(double page_length_mm, const ScaleBarParams& p, const MeasureText& measure,
                  const std::string& label) {
  const TextMetrics m = measure(label, p.text_pt);
  const double bar_h = p.width_pt / kPtPerMm;
  const double h = std::max(bar_h, m.ascent_mm + m.descent_mm);
  return {0, -0.5 * h, page_length_mm + p.text_gap_mm + m.width_mm, 0.5 * h};
}

ScaleBarPlacement add_scale_bar(Layer& layer, double length_mm, double scale, const Eigen::Vector2d& at,
                                const ScaleBarParams& p, const MeasureText& measure) {
  if (!std::isfinite(length_mm) || !(length_mm > 0)) throw Error("scale bar: length must be > 0 mm");
  if (!std::isfinite(scale) || !(scale > 0)) throw Error("scale bar: the page scale must be > 0");
  if (!(p.width_pt > 0) || !(p.text_pt > 0) || !(p.text_gap_mm >= 0))
    throw Error("scale bar: bad parameters");
  ScaleBarPlacement out;
  out.length_mm = length_mm;
  out.page_length_mm = length_mm * scale;
  out.label = scale_length_text(length_mm);
  const double half_w = 0.5 * p.width_pt / kPtPerMm;
  if (!(out.page_length_mm > 2 * half_w))
    throw Error("scale bar: " + out.label + " is " + std::to_string(out.page_length_mm) +
                " mm on the page, shorter than the bar is thick");
  // The bar: round caps reach half the width past each end node, so the nodes sit half a width inside.
  Stroke bar;
  bar.kind = CurveKind::Polyline;
  bar.nodes = {{Eigen::Vector2d(at.x() + half_w, at.y()), p.width_pt, 1},
               {Eigen::Vector2d(at.x() + out.page_length_mm - half_w, at.y()), p.width_pt, 1}};
  layer.strokes.push_back(std::move(bar));
  out.bar = {at.x(), at.y() - half_w, at.x() + out.page_length_mm, at.y() + half_w};
  // The text: its box centred on the bar's centre line.
  const TextMetrics m = measure(out.label, p.text_pt);
  Text t;
  t.size_pt = p.text_pt;
  t.utf8 = out.label;
  t.origin = {out.bar.x1 + p.text_gap_mm, at.y() + 0.5 * (m.ascent_mm - m.descent_mm)};
  out.text = {t.origin.x(), t.origin.y() - m.ascent_mm, t.origin.x() + m.width_mm,
              t.origin.y() + m.descent_mm};
  layer.texts.push_back(std::move(t));
  return out;
}

}  // namespace siv
