// Plotter SVG (plot_svg.h): centre lines from the Drawing, pens by width class, joined and ordered paths
// (plot_order.h), drawn by Cairo as round-capped strokes, assembled into pen layers with pugixml.
#include "render/plot_svg.h"

#include <cmath>
#include <cstdio>
#include <map>

#include "core/error.h"
#include "io/file_io.h"
#include "render/paint.h"
#include "render/stroke_geometry.h"
#include "render/svg_pieces.h"

namespace siv::render {
namespace {

using Vec2 = Eigen::Vector2d;

bool is_straight(const PenSegment& s) {
  return ((s.p1 - s.p0) - (s.p3 - s.p0) / 3).norm() < 1e-9 &&
         ((s.p2 - s.p0) - 2 * (s.p3 - s.p0) / 3).norm() < 1e-9;
}

// The centre line of a stroke, page pt, its width the length-weighted mean of the full width.
PenPath centre_line(const std::vector<CubicSegment>& chain, std::size_t source) {
  PenPath p;
  p.source = source;
  double length = 0, width_length = 0;
  for (const CubicSegment& c : chain) {
    PenPath one{{{c.p0, c.p1, c.p2, c.p3}}, 0, 0};
    const double l = path_length(one);
    length += l;
    width_length += l * (c.r0 + c.r1);
    p.segments.push_back(one.segments[0]);
  }
  p.width_pt = length > 0 ? width_length / length : chain[0].r0 + chain[0].r1;
  return p;
}

PenPath tap(const Vec2& at, double width_pt, std::size_t source) {
  return {{{at, at, at, at}}, width_pt, source};
}

// Whether the path's control box, grown by half the pen width, overlaps the page (else it has no ink there).
bool touches_page(const PenPath& p, const PageSizePt& page) {
  Vec2 lo = p.start(), hi = p.start();
  for (const PenSegment& s : p.segments)
    for (const Vec2& q : {s.p0, s.p1, s.p2, s.p3}) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const double g = 0.5 * p.width_pt;
  return hi.x() + g > 0 && hi.y() + g > 0 && lo.x() - g < page.width && lo.y() - g < page.height;
}

std::string mm_label(double mm) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", mm);
  return buf;
}

std::string mm_text(double mm) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f mm", mm);
  return buf;
}

void validate_plot(const PlotOptions& p) {
  if (!std::isfinite(p.merge_tolerance_mm) || p.merge_tolerance_mm < 0)
    throw InputError({}, "merge_tolerance_mm", "must be a finite number >= 0");
  if (!std::isfinite(p.width_class_mm) || p.width_class_mm <= 0)
    throw InputError({}, "width_class_mm", "must be a finite number > 0");
  if (p.order.neighbours < 1) throw InputError({}, "order.neighbours", "must be >= 1");
  if (p.order.max_passes < 0) throw InputError({}, "order.max_passes", "must be >= 0");
}

}  // namespace

std::string to_string(const PlotReport& r) {
  std::size_t paths = 0;
  for (const PenReport& p : r.pens) paths += p.paths;
  char ratio[32] = "";
  if (r.pen_up_drawing_order_mm > 0)
    std::snprintf(ratio, sizeof ratio, ", %.1f %%", 100 * r.pen_up_mm / r.pen_up_drawing_order_mm);
  std::string s = "plotter: " + std::to_string(r.pens.size()) + (r.pens.size() == 1 ? " pen, " : " pens, ") +
                  std::to_string(paths) + " paths from " + std::to_string(r.strokes) + " strokes (" +
                  std::to_string(r.joins) + " joined) and " + std::to_string(r.dots) + " dots; pen down " +
                  mm_text(r.pen_down_mm) + ", pen up " + mm_text(r.pen_up_mm) + " (in Drawing order " +
                  mm_text(r.pen_up_drawing_order_mm) + ratio + ")";
  if (r.off_page) s += "; " + std::to_string(r.off_page) + " off the page left out";
  for (const PenReport& p : r.pens)
    s += "\n  " + p.label + ": " + std::to_string(p.paths) + " paths (" + std::to_string(p.taps) +
         " taps), pen down " + mm_text(p.pen_down_mm) + ", pen up " + mm_text(p.pen_up_mm);
  return s;
}

PlotFile render_plotter_svg(const Drawing& d, const RenderOptions& o, const PlotOptions& plot) {
  validate(d);
  validate(o);
  validate_plot(plot);
  PlotFile file;
  PlotReport& report = file.report;
  const PageSizePt page = page_size_pt(d);
  const Affine2 pt_from_image = page_pt_from_image(d);

  // Centre lines and taps in Drawing order, by pen (width class).
  std::map<long, std::vector<PenPath>> pens;
  auto pen_of = [&](double width_pt) {
    return std::max(1L, std::lround(width_pt / kPtPerMm / plot.width_class_mm));
  };
  std::size_t source = 0;
  for (const Layer& layer : d.layers) {
    if (layer.raster) ++report.skipped_raster_layers;
    report.skipped_texts += layer.texts.size();
    for (const Stroke& s : layer.strokes) {
      ++report.strokes;
      const std::vector<CubicSegment> chain = stroke_segments(s, pt_from_image, o.min_width_pt);
      if (chain.empty()) continue;
      PenPath p =
          s.nodes.size() == 1 ? tap(chain[0].p0, 2 * chain[0].r0, source) : centre_line(chain, source);
      ++source;
      if (!touches_page(p, page)) {
        ++report.off_page;
        continue;
      }
      pens[pen_of(p.width_pt)].push_back(std::move(p));
    }
    for (const Dot& dot : layer.dots) {
      ++report.dots;
      PenPath p = tap(pt_from_image.apply(dot.centre), std::max(2 * dot.radius_pt, o.min_width_pt), source++);
      if (!touches_page(p, page)) {
        ++report.off_page;
        continue;
      }
      pens[pen_of(p.width_pt)].push_back(std::move(p));
    }
  }

  pugi::xml_document out;
  pugi::xml_node svg = begin_svg_document(out, d);
  pugi::xml_node defs = svg.append_child("defs");
  const Vec2 home(0, 0);
  const double ink = ink_grey(d.polarity);
  int k = 0;
  for (auto& [pen_class, given] : pens) {
    ++k;
    PenReport pen;
    pen.width_mm = static_cast<double>(pen_class) * plot.width_class_mm;
    pen.label = "pen " + std::to_string(k) + " (" + mm_label(pen.width_mm) + " mm)";
    const double up_given = pen_up_length(given, home);
    std::vector<PenPath> paths = given;
    if (plot.optimise_order) {
      const std::size_t before = paths.size();
      paths = merge_touching(std::move(paths), plot.merge_tolerance_mm * kPtPerMm);
      report.joins += before - paths.size();
      paths = order_paths(std::move(paths), home, plot.order);
    }

    // Cairo draws each path as one round-capped stroke: one <path> each.
    std::vector<bool> drawn(paths.size(), false);
    const CairoSvg drawing = paint_cairo_svg(
        page,
        [&](cairo_t* cr) {
          cairo_set_source_rgb(cr, ink, ink, ink);
          cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
          cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
          for (std::size_t i = 0; i < paths.size(); ++i) {
            const PenPath& p = paths[i];
            cairo_new_path(cr);
            cairo_move_to(cr, p.start().x(), p.start().y());
            for (const PenSegment& s : p.segments) {
              if (is_straight(s))
                cairo_line_to(cr, s.p3.x(), s.p3.y());
              else
                cairo_curve_to(cr, s.p1.x(), s.p1.y(), s.p2.x(), s.p2.y(), s.p3.x(), s.p3.y());
            }
            // The box Cairo's recording surface tests (see paint.cpp): a path it would drop is left out.
            double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
            cairo_path_extents(cr, &x0, &y0, &x1, &y1);
            const double g = 0.5 * p.width_pt;
            if (!(x1 + g > 0 && y1 + g > 0 && x0 - g < page.width && y0 - g < page.height)) continue;
            cairo_set_line_width(cr, p.width_pt);
            cairo_stroke(cr);
            drawn[i] = true;
          }
        },
        "plotter SVG: " + pen.label);
    std::vector<PenPath> kept;
    for (std::size_t i = 0; i < paths.size(); ++i)
      if (drawn[i]) kept.push_back(std::move(paths[i]));
    report.off_page += paths.size() - kept.size();
    if (drawing.body.size() != kept.size())
      throw Error("plotter SVG: " + pen.label + ": Cairo wrote " + std::to_string(drawing.body.size()) +
                  " elements for " + std::to_string(kept.size()) +
                  " strokes; its SVG output is not as expected");
    int next = 1;
    rename_ids(drawing, "p" + std::to_string(k) + "_", next);
    append_defs(defs, drawing);
    pugi::xml_node layer = append_inkscape_layer(svg, "pen" + std::to_string(k), pen.label);
    for (std::size_t i = 0; i < kept.size(); ++i)
      append_object(layer, {&drawing.body[i], 1}, "pen" + std::to_string(k) + "-" + std::to_string(i));

    pen.paths = kept.size();
    for (const PenPath& p : kept)
      pen.taps += p.segments.size() == 1 && p.start() == p.end() && path_length(p) == 0;
    pen.pen_down_mm = pen_down_length(kept) / kPtPerMm;
    pen.pen_up_mm = pen_up_length(kept, home) / kPtPerMm;
    report.pen_down_mm += pen.pen_down_mm;
    report.pen_up_mm += pen.pen_up_mm;
    report.pen_up_drawing_order_mm += up_given / kPtPerMm;
    report.pens.push_back(pen);
  }
  if (!defs.first_child()) svg.remove_child(defs);
  file.svg = save_svg(out);
  return file;
}

PlotReport write_plotter_svg(const Drawing& d, const std::filesystem::path& path, const RenderOptions& o,
                             const PlotOptions& plot) {
  if (format_from_path(path) != Format::Svg)
    throw InputError(path, "--plotter", "plotter mode writes SVG only; name a .svg output");
  PlotFile file = render_plotter_svg(d, o, plot);
  write_file_atomic(path, file.svg);
  return file.report;
}

}  // namespace siv::render
