// The format table (one row per output format, STYLE.md habit 7), option checks and atomic writing.
#include "render/render.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/error.h"
#include "io/file_io.h"
#include "render/formats.h"

namespace siv::render {
namespace {

struct FormatRow {
  Format format;
  const char* name;  // also the file extension
  std::vector<std::byte> (*render)(const Drawing&, const RenderOptions&);
};

const FormatRow kFormats[] = {
    {Format::Png, "png", render_png}, {Format::Pdf, "pdf", render_pdf}, {Format::Svg, "svg", render_svg},
    {Format::Ps, "ps", render_ps},    {Format::Eps, "eps", render_eps},
};

const FormatRow& row(Format f) {
  for (const auto& r : kFormats)
    if (r.format == f) return r;
  throw Error("render: unknown format");
}

}  // namespace

void validate(const RenderOptions& o) {
  auto positive = [](double v, const char* field) {
    if (!std::isfinite(v) || v <= 0) throw InputError({}, field, "must be a finite number > 0");
  };
  positive(o.png_dpi, "png_dpi");
  positive(o.max_print_dpi, "max_print_dpi");
  positive(o.flatten_px, "flatten_px");
  positive(o.min_width_pt, "min_width_pt");
  if (o.shade_levels < 2 || o.shade_levels > 65536) throw InputError({}, "shade_levels", "must lie in [2, 65536]");
  if (o.raster_threads < 1 || o.raster_threads > 64) throw InputError({}, "raster_threads", "must lie in [1, 64]");
}

const char* format_name(Format f) { return row(f).name; }

std::optional<Format> format_from_name(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const auto& r : kFormats)
    if (lower == r.name) return r.format;
  return std::nullopt;
}

std::optional<Format> format_from_path(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext.size() < 2) return std::nullopt;
  return format_from_name(std::string_view(ext).substr(1));
}

const std::vector<Format>& all_formats() {
  static const std::vector<Format> all = {Format::Png, Format::Pdf, Format::Svg, Format::Ps, Format::Eps};
  return all;
}

PixelSize png_size(const Drawing& d, double dpi) {
  auto px = [&](double mm) { return std::max(1, static_cast<int>(std::lround(mm / 25.4 * dpi))); };
  return {px(d.width_mm), px(d.height_mm)};
}

std::vector<std::byte> render_drawing(const Drawing& d, Format format, const RenderOptions& o) {
  validate(d);
  validate(o);
  const PixelSize size = png_size(d, o.png_dpi);
  if (format == Format::Png && static_cast<double>(size.width) * size.height > 1e9)
    throw InputError({}, "png_dpi", "the PNG would have more than 10^9 pixels");
  return row(format).render(d, o);
}

void write_drawing(const Drawing& d, const std::filesystem::path& path, const RenderOptions& o) {
  const auto format = format_from_path(path);
  if (!format) throw InputError(path, "", "unknown output format (use .png, .pdf, .svg, .ps or .eps)");
  const std::vector<std::byte> bytes = render_drawing(d, *format, o);
  write_file_atomic(path, bytes);
}

}  // namespace siv::render
