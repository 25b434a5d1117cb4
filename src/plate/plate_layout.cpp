// Grid widths are sums of column maxima of panel widths, each linear in the scale: monotone, so the scale
// that fills the width is found by bisection.
#include "plate/plate_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace siv {
namespace {

double side_width(double text_mm, const PlateLayoutParams& p) {
  return text_mm > 0 ? text_mm + p.leader_gap_mm + p.leader_run_mm : 0;
}

Eigen::Vector2d figure_size(const PanelSize& s, double scale) {
  return s.figure_fixed_mm + scale * s.figure_world_mm;
}

double panel_width(const PanelSize& s, double scale, const PlateLayoutParams& p) {
  return side_width(s.left_text_mm, p) + figure_size(s, scale).x() + side_width(s.right_text_mm, p);
}

double panel_height(const PanelSize& s, double scale, const PlateLayoutParams& p) {
  return p.header_mm + std::max({figure_size(s, scale).y(), s.left_stack_mm, s.right_stack_mm});
}

std::vector<double> column_widths(const std::vector<PanelSize>& panels, int columns, double scale,
                                  const PlateLayoutParams& p) {
  std::vector<double> w(static_cast<std::size_t>(columns), 0);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    double& c = w[i % static_cast<std::size_t>(columns)];
    c = std::max(c, panel_width(panels[i], scale, p));
  }
  return w;
}

double grid_width(const std::vector<PanelSize>& panels, int columns, double scale,
                  const PlateLayoutParams& p) {
  const std::vector<double> w = column_widths(panels, columns, scale, p);
  double total = p.gap_mm * (columns - 1);
  for (double c : w) total += c;
  return total;
}

void check_params(const std::vector<PanelSize>& panels, const PlateLayoutParams& p) {
  if (panels.empty()) throw Error("plate layout: no panels");
  const auto bad = [](double v) { return !std::isfinite(v) || v < 0; };
  if (!std::isfinite(p.width_mm) || !(p.width_mm > 0)) throw Error("plate layout: width_mm must be > 0");
  if (bad(p.margin_mm) || bad(p.gap_mm) || bad(p.leader_run_mm) || bad(p.leader_gap_mm) || bad(p.header_mm) ||
      bad(p.footer_mm) || !(p.min_figure_mm > 0) || !std::isfinite(p.min_figure_mm))
    throw Error("plate layout: a margin, gap or strip is negative or not finite");
  if (p.columns < 0) throw Error("plate layout: columns must be >= 0");
  for (const PanelSize& s : panels)
    if (bad(s.figure_world_mm.x()) || bad(s.figure_world_mm.y()) || bad(s.figure_fixed_mm.x()) ||
        bad(s.figure_fixed_mm.y()) || bad(s.left_text_mm) || bad(s.right_text_mm) || bad(s.left_stack_mm) ||
        bad(s.right_stack_mm))
      throw Error("plate layout: a panel size is negative or not finite");
}

}  // namespace

double plate_scale(const std::vector<PanelSize>& panels, int columns, const PlateLayoutParams& p) {
  check_params(panels, p);
  columns = std::clamp(columns, 1, static_cast<int>(panels.size()));
  const double room = p.width_mm - 2 * p.margin_mm;
  const double fixed = grid_width(panels, columns, 0, p);
  if (fixed > room)
    throw Error("plate layout: the labels and gaps of " + std::to_string(columns) + " panels a row take " +
                std::to_string(fixed) + " mm, more than the " + std::to_string(room) + " mm the page has");
  double lo = 0, hi = 1;
  for (int i = 0; i < 200 && grid_width(panels, columns, hi, p) <= room; ++i) lo = hi, hi *= 2;
  if (grid_width(panels, columns, hi, p) <= room) throw Error("plate layout: the figures have no width");
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (grid_width(panels, columns, mid, p) <= room ? lo : hi) = mid;
  }
  return lo;
}

PlateLayout layout_plate(const std::vector<PanelSize>& panels, const PlateLayoutParams& p,
                         std::optional<double> scale) {
  check_params(panels, p);
  const int n = static_cast<int>(panels.size());
  int columns = p.columns > 0 ? std::min(p.columns, n) : 0;
  if (!columns) {
    // The most panels a row whose every figure stays min_figure_mm wide.
    columns = 1;
    for (int c = n; c >= 1; --c) {
      double k = 0;
      try {
        k = plate_scale(panels, c, p);
      } catch (const Error&) {
        continue;
      }
      double narrowest = INFINITY;
      for (const PanelSize& s : panels) narrowest = std::min(narrowest, figure_size(s, k).x());
      if (narrowest >= p.min_figure_mm) {
        columns = c;
        break;
      }
    }
  }
  PlateLayout out;
  out.columns = columns;
  out.rows = (n + columns - 1) / columns;
  if (scale) {
    if (!std::isfinite(*scale) || !(*scale > 0)) throw Error("plate layout: the scale must be > 0");
    out.scale = *scale;
    const double w = grid_width(panels, columns, out.scale, p);
    if (w > p.width_mm - 2 * p.margin_mm + 1e-9)
      throw Error("plate layout: at scale " + std::to_string(out.scale) + " the panels take " +
                  std::to_string(w) + " mm, more than the page's " +
                  std::to_string(p.width_mm - 2 * p.margin_mm) + " mm");
  } else {
    out.scale = plate_scale(panels, columns, p);
  }

  // Cells: column widths and row heights; the grid centred across the page.
  const std::vector<double> col_w = column_widths(panels, columns, out.scale, p);
  std::vector<double> row_h(static_cast<std::size_t>(out.rows), 0);
  for (int i = 0; i < n; ++i) {
    double& h = row_h[static_cast<std::size_t>(i / columns)];
    h = std::max(h, panel_height(panels[i], out.scale, p));
  }
  const double grid_w = grid_width(panels, columns, out.scale, p);
  const double x_start = 0.5 * (p.width_mm - grid_w);
  double y = p.margin_mm;
  for (int r = 0; r < out.rows; ++r) {
    double x = x_start;
    for (int c = 0; c < columns && r * columns + c < n; ++c) {
      const PanelSize& s = panels[static_cast<std::size_t>(r * columns + c)];
      const double w = panel_width(s, out.scale, p), h = panel_height(s, out.scale, p);
      const Eigen::Vector2d fig = figure_size(s, out.scale);
      PanelPlacement pl;
      const double px = x + 0.5 * (col_w[static_cast<std::size_t>(c)] - w);
      pl.panel = {px, y, px + w, y + h};
      pl.letter_top_left = {px, y};
      const double body_y0 = y + p.header_mm, body_h = h - p.header_mm;
      const double fx = px + side_width(s.left_text_mm, p), fy = body_y0 + 0.5 * (body_h - fig.y());
      pl.figure = {fx, fy, fx + fig.x(), fy + fig.y()};
      pl.left = {Side::Left, fx - p.leader_run_mm, body_y0, body_y0 + body_h};
      pl.right = {Side::Right, fx + fig.x() + p.leader_run_mm, body_y0, body_y0 + body_h};
      out.panels.push_back(pl);
      x += col_w[static_cast<std::size_t>(c)] + p.gap_mm;
    }
    y += row_h[static_cast<std::size_t>(r)] + (r + 1 < out.rows ? p.gap_mm : 0);
  }
  if (p.footer_mm > 0) {
    y += p.gap_mm;
    out.footer = {out.panels[0].figure.x0, y, p.width_mm - p.margin_mm, y + p.footer_mm};
    y += p.footer_mm;
  }
  out.width_mm = p.width_mm;
  out.height_mm = y + p.margin_mm;
  return out;
}

std::string to_string(const PlateLayout& l) {
  char text[160];
  std::snprintf(text, sizeof text, "%.6g x %.6g mm, %d x %d panels, scale %.6g", l.width_mm, l.height_mm,
                l.columns, l.rows, l.scale);
  return text;
}

}  // namespace siv
