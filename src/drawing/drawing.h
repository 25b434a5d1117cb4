// The Drawing: the one contract between the illustration techniques and the output backends (DESIGN.md
// "Output"). Ordered named layers of analytic strokes, dots and greyscale raster images with vector clip paths.
// Core only: no Cairo here; render/ turns a Drawing into PNG, PDF, SVG, PS and EPS.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace siv {

// A 2D affine map: x' = xx x + xy y + x0, y' = yx x + yy y + y0 (Cairo's cairo_matrix_t layout).
// Named target_from_source; (a * b) applies b first, then a.
struct Affine2 {
  double xx = 1, yx = 0, xy = 0, yy = 1, x0 = 0, y0 = 0;

  static Affine2 scale(double sx, double sy) { return {sx, 0, 0, sy, 0, 0}; }
  static Affine2 translate(double tx, double ty) { return {1, 0, 0, 1, tx, ty}; }
  Eigen::Vector2d apply(const Eigen::Vector2d& p) const {
    return {xx * p.x() + xy * p.y() + x0, yx * p.x() + yy * p.y() + y0};
  }
  // The linear part only (for directions).
  Eigen::Vector2d apply_linear(const Eigen::Vector2d& v) const {
    return {xx * v.x() + xy * v.y(), yx * v.x() + yy * v.y()};
  }
  double determinant() const { return xx * yy - xy * yx; }
  // Throws siv::Error when the map is singular (|determinant| below 1e-300) or not finite.
  Affine2 inverse() const;
  friend Affine2 operator*(const Affine2& a, const Affine2& b);
  friend bool operator==(const Affine2&, const Affine2&) = default;
};

std::string to_string(const Affine2& m);  // "[xx yx xy yy x0 y0]"

// How the points of a stroke or a clip subpath are joined.
enum class CurveKind {
  Polyline,  // straight segments between consecutive points
  Bezier,    // a chain of cubic Bézier segments
};

// An on-curve vertex of a stroke. Width and shade vary linearly between vertices (in the Bézier
// parameter t for a Bézier segment, along the segment for a polyline).
struct StrokeNode {
  Eigen::Vector2d p{0, 0};  // image px (G-buffer pixel space: x right, y down, pixel centres at +0.5)
  double width_pt = 1;      // full line width on the page, pt (1/72 in); > 0
  double shade = 1;         // ink amount 0..1: 0 = paper, 1 = full ink
  friend bool operator==(const StrokeNode&, const StrokeNode&) = default;
};

// A polyline or a cubic Bézier chain. A Bezier stroke with n nodes has 2 (n - 1) controls: the two inner
// control points of segment i are controls[2i] and controls[2i + 1] (image px). A Polyline has none.
// A stroke with one node is a dot of its width.
struct Stroke {
  CurveKind kind = CurveKind::Polyline;
  std::vector<StrokeNode> nodes;
  std::vector<Eigen::Vector2d> controls;
  friend bool operator==(const Stroke&, const Stroke&) = default;
};

// A filled circle (stippling).
struct Dot {
  Eigen::Vector2d centre{0, 0};  // image px
  double radius_pt = 0.5;        // pt on the page; > 0
  double shade = 1;              // ink 0..1
  friend bool operator==(const Dot&, const Dot&) = default;
};

enum class FillRule { NonZero, EvenOdd };

// One closed subpath of a clip path. Polyline: the vertices (closed back to the first). Bezier: 3n + 1 points
// on, c1, c2, on, ..., whose last point is joined back to the first by a straight line if it differs.
struct ClipSubpath {
  CurveKind kind = CurveKind::Polyline;
  std::vector<Eigen::Vector2d> points;  // image px
  friend bool operator==(const ClipSubpath&, const ClipSubpath&) = default;
};

struct ClipPath {
  FillRule rule = FillRule::NonZero;
  std::vector<ClipSubpath> subpaths;
  friend bool operator==(const ClipPath&, const ClipPath&) = default;
};

// How a raster is resampled onto the page.
enum class RasterFilter {
  Smooth,   // bilinear where the format allows (PDF/PS /Interpolate true; SVG always smooths)
  Nearest,  // square pixels (SVG cannot keep this: rsvg smooths)
};

// A greyscale raster (shading): row-major, top row first, width x height pixels of ink 0..1 as float, or
// 0..255 as 8-bit. It keeps its own resolution; image_from_raster places it: raster coordinates have (0, 0)
// at the top-left corner of the first pixel and (width, height) at the bottom-right corner of the last.
struct Raster {
  int width = 0, height = 0;
  std::variant<std::vector<float>, std::vector<std::uint8_t>> shade;
  Affine2 image_from_raster;
  RasterFilter filter = RasterFilter::Smooth;
  std::optional<ClipPath> clip;  // image px; the raster shows only inside
  // Ink 0..1 of pixel (x, y) whichever the storage.
  double at(int x, int y) const;
  friend bool operator==(const Raster&, const Raster&) = default;
};

// One line of text (a contact sheet's captions), in the backend's plain sans-serif face, starting at its
// baseline origin. Not for illustrations: fonts differ between machines, so no golden file holds text.
struct Text {
  Eigen::Vector2d origin{0, 0};  // image px, the left end of the baseline
  double size_pt = 8;            // font size on the page, pt; > 0
  double shade = 1;              // ink 0..1
  std::string utf8;              // one line: any UTF-8 but no control characters
  friend bool operator==(const Text&, const Text&) = default;
};

// A named layer ("skull/outline"). Painted in this order: raster, strokes (first to last), dots, texts.
struct Layer {
  std::string name;  // non-empty; any UTF-8 but no control characters
  std::optional<Raster> raster;
  std::vector<Stroke> strokes;
  std::vector<Dot> dots;
  std::vector<Text> texts;
  friend bool operator==(const Layer&, const Layer&) = default;
};

// Which colour the ink is: the output paints paper + shade * (ink - paper) as an opaque grey.
enum class Polarity { BlackOnWhite, WhiteOnBlack };

struct Drawing {
  double width_mm = 210, height_mm = 297;  // page size; > 0
  Affine2 page_from_image;  // image px -> page mm (origin at the top-left corner of the page, y down)
  Polarity polarity = Polarity::BlackOnWhite;
  std::vector<Layer> layers;  // painted first to last
  friend bool operator==(const Drawing&, const Drawing&) = default;
};

constexpr double kPtPerMm = 72.0 / 25.4;

// Page points from image pixels: pt_from_mm * page_from_image.
Affine2 page_pt_from_image(const Drawing& d);

// Checks every invariant: finite numbers, positive sizes and widths, shades in [0, 1], control and pixel
// counts, invertible transforms, layer names. Throws InputError whose field is the path of the offending
// value ("layers.2.strokes.5.nodes.3.width_pt"), with `source` as the file.
void validate(const Drawing& d, const std::filesystem::path& source = {});

// A one-line summary: "Drawing 50.8 x 38.1 mm, 3 layers, 120 strokes, 40 dots, 1 raster".
std::string to_string(const Drawing& d);

// The canonical text dump (format "siv-drawing 1", described in drawing_dump.cpp): one item per line, numbers
// in the shortest form that reads back to the same double, so dump(parse(dump(d))) == dump(d) byte for byte.
std::string dump_drawing(const Drawing& d);

// Reads a dump. Throws InputError naming `source` and the line ("line 12") on any malformed input, and
// validates the result.
Drawing parse_drawing_dump(std::string_view text, const std::filesystem::path& source = {});

// Compares two drawings numerically: coordinates and widths within `tolerance` (absolute, in their own units),
// shades and raster values within `tolerance` too. Returns a description of the first difference, or nothing.
std::optional<std::string> first_difference(const Drawing& a, const Drawing& b, double tolerance);

}  // namespace siv
