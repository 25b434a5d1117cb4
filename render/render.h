// The Cairo backend's public face: a Drawing in, the bytes of a PNG, PDF, SVG, PS or EPS file out
// (DESIGN.md "Output"). Each format is one row of the table in render.cpp and one small file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "drawing/drawing.h"

namespace siv::render {

enum class Format { Png, Pdf, Svg, Ps, Eps };

// Output settings, not properties of the Drawing.
struct RenderOptions {
  double png_dpi = 300;          // PNG resolution, pixels per inch (recorded in the file's pHYs chunk); > 0
  double max_print_dpi = 1200;   // the finest device the vector files are meant for; > 0
  double flatten_px = 0.5;       // varying-width outlines stay within this many device px at max_print_dpi; > 0
  double min_width_pt = 0.15;    // width floor for strokes and dot diameters, so no line becomes a hairline
  int shade_levels = 128;        // quantisation of shade that varies along a stroke; 2..65536
  bool paint_paper = true;       // fill the page with the paper colour first (needed for white-on-black)
  // PNG / render_grey: horizontal bands painted at once, 1..64. A few pixels of sampled rasters may differ
  // by one grey level from one painting (pixman rounds through each band's matrix), so files whose bytes are
  // compared (goldens, exports checked against `siv render`) keep 1; previews use more.
  int raster_threads = 1;
  // Document information (PDF Title and Subject, PostScript %%Title); empty: none.
  std::string title, subject;

  // The flattening tolerance in pt: flatten_px device pixels at max_print_dpi.
  double tolerance_pt() const { return flatten_px * 72.0 / max_print_dpi; }
};

// Throws siv::Error naming the field when an option is out of range.
void validate(const RenderOptions& options);

const char* format_name(Format f);            // "png", "pdf", "svg", "ps", "eps"
std::optional<Format> format_from_name(std::string_view name);     // also accepts upper case
std::optional<Format> format_from_path(const std::filesystem::path& path);  // by extension
const std::vector<Format>& all_formats();

// The file's bytes. Validates the drawing and the options first; throws siv::InputError for a bad drawing and
// siv::Error when Cairo reports an error.
std::vector<std::byte> render_drawing(const Drawing& drawing, Format format, const RenderOptions& options = {});

// Renders and writes atomically (a temporary beside `path`, renamed on success). The format is taken from
// the extension. Throws siv::IoError if writing fails, siv::InputError for an unknown extension.
void write_drawing(const Drawing& drawing, const std::filesystem::path& path, const RenderOptions& options = {});

// The drawing painted as the PNG would be, kept in memory: 8-bit grey, row-major, top row first (for
// comparing pictures: galleries, tests). Throws like render_drawing.
struct GreyImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> grey;
};
GreyImage render_grey(const Drawing& drawing, const RenderOptions& options = {});

// The pixel size of the PNG of a drawing: round(page in inches * dpi), at least 1.
struct PixelSize {
  int width = 0, height = 0;
};
PixelSize png_size(const Drawing& drawing, double dpi);

}  // namespace siv::render
