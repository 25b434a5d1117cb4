// Paints a Drawing through Cairo: rasters under their clip paths, constant-width strokes as real round-capped
// strokes (Béziers stay Béziers), varying-width strokes as filled outlines (stroke_geometry.h), and shade
// that varies along a stroke as overlapping pieces of quantised grey, so no seam shows at any zoom.
#include "render/paint.h"

#include <algorithm>
#include <cmath>

#include "render/cairo_handles.h"
#include "render/stroke_geometry.h"

namespace siv::render {
namespace {

double grey_of(const Drawing& d, double shade) {
  return paper_grey(d.polarity) + shade * (ink_grey(d.polarity) - paper_grey(d.polarity));
}

// Collects consecutive pieces of one kind, grey and width into one Cairo path, painted with one fill or
// stroke: fewer operators in the files, and one path per colour has no conflation seams.
class Batcher {
 public:
  enum class Mode { None, Fill, Stroke };
  Batcher(cairo_t* cr, const Drawing& d, int levels) : cr_(cr), d_(d), levels_(levels) { cairo_new_path(cr_); }
  ~Batcher() = default;
  Batcher(const Batcher&) = delete;
  Batcher& operator=(const Batcher&) = delete;

  void begin(Mode mode, int level, double width) {
    if (mode != mode_ || level != level_ || (mode == Mode::Stroke && width != width_)) flush();
    mode_ = mode;
    level_ = level;
    width_ = width;
  }
  void flush() {
    if (mode_ == Mode::None) return;
    const double g = grey_of(d_, level_shade(level_, levels_));
    cairo_set_source_rgb(cr_, g, g, g);
    if (mode_ == Mode::Fill) {
      cairo_set_fill_rule(cr_, CAIRO_FILL_RULE_WINDING);
      cairo_fill(cr_);
    } else {
      cairo_set_line_width(cr_, width_);
      cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
      cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
      cairo_stroke(cr_);
    }
    mode_ = Mode::None;
  }

 private:
  cairo_t* cr_;
  const Drawing& d_;
  int levels_;
  Mode mode_ = Mode::None;
  int level_ = -1;
  double width_ = 0;
};

void add_outline(cairo_t* cr, const OutlinePath& path) {
  for (const PathOp& op : path.ops) {
    switch (op.kind) {
      case PathOp::Kind::MoveTo: cairo_move_to(cr, op.p.x(), op.p.y()); break;
      case PathOp::Kind::LineTo: cairo_line_to(cr, op.p.x(), op.p.y()); break;
      case PathOp::Kind::CurveTo:
        cairo_curve_to(cr, op.c1.x(), op.c1.y(), op.c2.x(), op.c2.y(), op.p.x(), op.p.y());
        break;
      case PathOp::Kind::Arc: cairo_arc(cr, op.p.x(), op.p.y(), op.radius, op.a0, op.a1); break;
      case PathOp::Kind::Close: cairo_close_path(cr); break;
    }
  }
}

void add_chain(cairo_t* cr, const std::vector<CubicSegment>& chain) {
  cairo_move_to(cr, chain.front().p0.x(), chain.front().p0.y());
  for (const CubicSegment& c : chain) {
    if (c.is_line)
      cairo_line_to(cr, c.p3.x(), c.p3.y());
    else
      cairo_curve_to(cr, c.p1.x(), c.p1.y(), c.p2.x(), c.p2.y(), c.p3.x(), c.p3.y());
  }
}

void paint_stroke(const Stroke& stroke, const Affine2& pt_from_image, const RenderOptions& o, Batcher& batch,
                  cairo_t* cr) {
  const std::vector<CubicSegment> chain = stroke_segments(stroke, pt_from_image, o.min_width_pt);
  if (chain.empty()) return;
  if (stroke.nodes.size() == 1) {  // a dot of the stroke's width
    batch.begin(Batcher::Mode::Fill, shade_level(chain[0].s0, o.shade_levels), 0);
    OutlinePath disc;
    append_disc(chain[0].p0, chain[0].r0, disc);
    add_outline(cr, disc);
    return;
  }
  const bool constant_width = std::all_of(chain.begin(), chain.end(), [&](const CubicSegment& c) {
    return c.r0 == chain[0].r0 && c.r1 == chain[0].r0;
  });
  const std::vector<ShadePiece> pieces = shade_pieces(chain, o.shade_levels);
  const double tol = o.tolerance_pt();
  for (std::size_t j = 0; j < pieces.size(); ++j) {
    // Every shade boundary must lie on a piece that runs past it, so nothing shows through the seam. A stroked
    // piece reaches to the end of piece j + 1; a filled varying-width piece is the exact brush of its stretch
    // with round caps (append_stroke_outline), so its end cap already backs the start of piece j + 1.
    const double u1 = constant_width && j + 1 < pieces.size() ? pieces[j + 1].u1 : pieces[j].u1;
    const std::vector<CubicSegment> sub = sub_chain(chain, pieces[j].u0, u1);
    if (constant_width) {
      batch.begin(Batcher::Mode::Stroke, pieces[j].level, 2 * chain[0].r0);
      add_chain(cr, sub);
    } else {
      batch.begin(Batcher::Mode::Fill, pieces[j].level, 0);
      OutlinePath outline;
      append_stroke_outline(sub, tol, outline);
      add_outline(cr, outline);
    }
  }
}

void add_clip_path(cairo_t* cr, const ClipPath& clip, const Affine2& pt_from_image) {
  cairo_new_path(cr);
  for (const ClipSubpath& sp : clip.subpaths) {
    const Vec2 first = pt_from_image.apply(sp.points[0]);
    cairo_move_to(cr, first.x(), first.y());
    if (sp.kind == CurveKind::Bezier) {
      for (std::size_t i = 1; i + 2 < sp.points.size(); i += 3) {
        const Vec2 a = pt_from_image.apply(sp.points[i]), b = pt_from_image.apply(sp.points[i + 1]),
                   c = pt_from_image.apply(sp.points[i + 2]);
        cairo_curve_to(cr, a.x(), a.y(), b.x(), b.y(), c.x(), c.y());
      }
    } else {
      for (std::size_t i = 1; i < sp.points.size(); ++i) {
        const Vec2 p = pt_from_image.apply(sp.points[i]);
        cairo_line_to(cr, p.x(), p.y());
      }
    }
    cairo_close_path(cr);
  }
  cairo_set_fill_rule(cr, clip.rule == FillRule::EvenOdd ? CAIRO_FILL_RULE_EVEN_ODD : CAIRO_FILL_RULE_WINDING);
}

// The raster as an opaque grey image, drawn once (qpdf flags repeated draws of one image), at its own
// resolution, bilinear unless asked for nearest.
void paint_raster(cairo_t* cr, const Drawing& d, const Raster& r, const Affine2& pt_from_image) {
  SurfacePtr image(cairo_image_surface_create(CAIRO_FORMAT_RGB24, r.width, r.height));
  check_surface(image.get(), "raster layer");
  cairo_surface_flush(image.get());
  unsigned char* data = cairo_image_surface_get_data(image.get());
  const int stride = cairo_image_surface_get_stride(image.get());
  for (int y = 0; y < r.height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < r.width; ++x) {
      const auto g = static_cast<std::uint32_t>(std::lround(255 * std::clamp(grey_of(d, r.at(x, y)), 0.0, 1.0)));
      row[x] = (g << 16) | (g << 8) | g;
    }
  }
  cairo_surface_mark_dirty(image.get());

  cairo_save(cr);
  if (r.clip) {
    add_clip_path(cr, *r.clip, pt_from_image);
    cairo_clip(cr);
  }
  const Affine2 pt_from_raster = pt_from_image * r.image_from_raster;
  const Affine2 raster_from_pt = pt_from_raster.inverse();
  cairo_pattern_t* pattern = cairo_pattern_create_for_surface(image.get());
  cairo_matrix_t m{raster_from_pt.xx, raster_from_pt.yx, raster_from_pt.xy,
                   raster_from_pt.yy, raster_from_pt.x0, raster_from_pt.y0};
  cairo_pattern_set_matrix(pattern, &m);
  cairo_pattern_set_filter(pattern, r.filter == RasterFilter::Nearest ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_GOOD);
  cairo_set_source(cr, pattern);
  cairo_pattern_destroy(pattern);
  // Paint (the EXTEND_NONE image bounds itself): an image XObject in PDF, <image> + <use> in SVG.
  cairo_paint(cr);
  cairo_restore(cr);
}

}  // namespace

double paper_grey(Polarity p) { return p == Polarity::WhiteOnBlack ? 0.0 : 1.0; }
double ink_grey(Polarity p) { return p == Polarity::WhiteOnBlack ? 1.0 : 0.0; }

PageSizePt page_size_pt(const Drawing& d) {
  auto round6 = [](double v) { return std::round(v * 1e6) / 1e6; };
  return {round6(d.width_mm * kPtPerMm), round6(d.height_mm * kPtPerMm)};
}

void paint_paper(cairo_t* cr, const Drawing& d) {
  const double g = paper_grey(d.polarity);
  cairo_set_source_rgb(cr, g, g, g);
  cairo_new_path(cr);
  const PageSizePt page = page_size_pt(d);
  cairo_rectangle(cr, 0, 0, page.width, page.height);
  cairo_fill(cr);
}

void paint_layer(cairo_t* cr, const Drawing& d, std::size_t index, const RenderOptions& o) {
  const Layer& layer = d.layers.at(index);
  const Affine2 pt_from_image = page_pt_from_image(d);
  if (layer.raster) paint_raster(cr, d, *layer.raster, pt_from_image);
  Batcher batch(cr, d, o.shade_levels);
  for (const Stroke& s : layer.strokes) paint_stroke(s, pt_from_image, o, batch, cr);
  for (const Dot& dot : layer.dots) {
    batch.begin(Batcher::Mode::Fill, shade_level(dot.shade, o.shade_levels), 0);
    OutlinePath disc;
    append_disc(pt_from_image.apply(dot.centre), 0.5 * std::max(2 * dot.radius_pt, o.min_width_pt), disc);
    add_outline(cr, disc);
  }
  batch.flush();
  // Texts in the toy API's sans-serif face (captions only; Cairo embeds the font in vector files).
  for (const Text& t : layer.texts) {
    const double g = grey_of(d, t.shade);
    cairo_set_source_rgb(cr, g, g, g);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, t.size_pt);
    const Eigen::Vector2d at = pt_from_image.apply(t.origin);
    cairo_move_to(cr, at.x(), at.y());
    cairo_show_text(cr, t.utf8.c_str());
    cairo_new_path(cr);
  }
  check_context(cr, "layer '" + layer.name + "'");
}

void paint_drawing(cairo_t* cr, const Drawing& d, const RenderOptions& o) {
  if (o.paint_paper) paint_paper(cr, d);
  for (std::size_t i = 0; i < d.layers.size(); ++i) paint_layer(cr, d, i, o);
}

}  // namespace siv::render
