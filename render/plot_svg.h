// Plotter mode (issue 18): an SVG of centre lines for a pen plotter. Every stroke becomes one open path with
// stroke-width (its mean width) and fill:none, every dot a pen tap (a zero-length round-capped path), grouped
// by width class into pen layers (Inkscape layers "pen 1 (0.35 mm)", which vpype reads as layers); strokes
// whose ends touch are joined and each pen's paths ordered to shorten the pen-up travel (plot_order.h).
// No paper rectangle, no rasters, no texts (the report counts what was left out). Cairo writes the paths,
// pugixml the document (svg_pieces.h).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "drawing/drawing.h"
#include "render/plot_order.h"
#include "render/render.h"

namespace siv::render {

struct PlotOptions {
  double merge_tolerance_mm = 0.05;  // stroke ends closer than this are joined into one path; >= 0
  double width_class_mm = 0.05;      // pens: mean widths rounded to multiples of this (at least one); > 0
  bool optimise_order = true;        // false: each pen's paths in Drawing order, as given (no merging either)
  PlotOrderParams order;
};

// One pen layer of the file.
struct PenReport {
  std::string label;      // "pen 1 (0.35 mm)"
  double width_mm = 0;    // the width class
  std::size_t paths = 0;  // paths drawn (taps included)
  std::size_t taps = 0;   // dots
  double pen_down_mm = 0, pen_up_mm = 0;
};

struct PlotReport {
  std::vector<PenReport> pens;        // thinnest first
  std::size_t strokes = 0, dots = 0;  // what the Drawing held (drawn or not)
  std::size_t joins = 0;     // strokes joined onto others (paths = strokes + dots - joins - off page)
  std::size_t off_page = 0;  // strokes and dots wholly off the page, left out
  std::size_t skipped_raster_layers = 0, skipped_texts = 0;
  // Totals over the pens, mm; each pen starts at the page's top-left corner. `pen_up_drawing_order_mm`: the
  // same strokes and dots in Drawing order, each drawn as given, unjoined (what an ordinary SVG makes a
  // plotter travel).
  double pen_down_mm = 0, pen_up_mm = 0, pen_up_drawing_order_mm = 0;
};

// "plotter: 2 pens, 8126 paths ..." and one line per pen; the lines siv render prints.
std::string to_string(const PlotReport& report);

struct PlotFile {
  std::vector<std::byte> svg;
  PlotReport report;
};

// The plotter SVG of the drawing. Validates the drawing and the options (InputError naming the field);
// throws siv::Error when Cairo fails or its output is not as expected.
PlotFile render_plotter_svg(const Drawing& drawing, const RenderOptions& options = {},
                            const PlotOptions& plot = {});

// Renders and writes atomically (as write_drawing). Throws InputError unless `path` ends in .svg.
PlotReport write_plotter_svg(const Drawing& drawing, const std::filesystem::path& path,
                             const RenderOptions& options = {}, const PlotOptions& plot = {});

}  // namespace siv::render
