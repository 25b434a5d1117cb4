// Paints a Drawing through Cairo, one fill or stroke per stroke piece and dot: rasters under their clip paths,
// constant-width strokes as real round-capped strokes (Béziers stay Béziers), varying-width strokes as filled
// outlines (stroke_geometry.h), and shade that varies along a stroke as overlapping pieces of quantised grey,
// so no seam shows at any zoom.
#include "render/paint.h"

#include <algorithm>
#include <cmath>

#include "render/cairo_handles.h"
#include "render/stroke_geometry.h"
#include "render/text_face.h"

namespace siv::render {
namespace {

double grey_of(const Drawing& d, double shade) {
  return paper_grey(d.polarity) + shade * (ink_grey(d.polarity) - paper_grey(d.polarity));
}

// Paints the current path as one opaque fill (nonzero) or one round-capped, round-joined stroke, each its
// own Cairo call: every stroke piece and every dot is one object in the vector files, in drawing order.
// A path whose box lies wholly off the page is dropped instead (it has no ink there). The box is the one Cairo
// itself tests (cairo_path_extents returns the box Cairo keeps of the path; a stroke grows it by half its
// width), so a path painted here overlaps the page and Cairo's recording surfaces keep it: the SVG writer relies
// on one element per call. Returns the number of calls made, 0 or 1.
enum class Ink { Fill, Stroke };
int paint_path(cairo_t* cr, const Drawing& d, const PageSizePt& page, Ink ink, int level, int levels, double width_pt) {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  cairo_path_extents(cr, &x0, &y0, &x1, &y1);
  const double grow = ink == Ink::Stroke ? 0.5 * width_pt : 0;
  x0 -= grow, y0 -= grow, x1 += grow, y1 += grow;
  const bool on_page = x1 > x0 && y1 > y0 && x1 > 0 && y1 > 0 && x0 < page.width && y0 < page.height;
  if (!on_page) {
    cairo_new_path(cr);
    return 0;
  }
  const double g = grey_of(d, level_shade(level, levels));
  cairo_set_source_rgb(cr, g, g, g);
  if (ink == Ink::Fill) {
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
    cairo_fill(cr);
  } else {
    cairo_set_line_width(cr, width_pt);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
  }
  return 1;
}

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

// One Cairo call per shade piece (a one-node stroke is one disc); returns the number of calls made.
int paint_stroke(const Stroke& stroke, const Affine2& pt_from_image, const RenderOptions& o, const Drawing& d,
                 const PageSizePt& page, cairo_t* cr) {
  const std::vector<CubicSegment> chain = stroke_segments(stroke, pt_from_image, o.min_width_pt);
  if (chain.empty()) return 0;
  cairo_new_path(cr);
  if (stroke.nodes.size() == 1) {  // a dot of the stroke's width
    OutlinePath disc;
    append_disc(chain[0].p0, chain[0].r0, disc);
    add_outline(cr, disc);
    return paint_path(cr, d, page, Ink::Fill, shade_level(chain[0].s0, o.shade_levels), o.shade_levels, 0);
  }
  const bool constant_width = std::all_of(chain.begin(), chain.end(), [&](const CubicSegment& c) {
    return c.r0 == chain[0].r0 && c.r1 == chain[0].r0;
  });
  const std::vector<ShadePiece> pieces = shade_pieces(chain, o.shade_levels);
  const double tol = o.tolerance_pt();
  int calls = 0;
  for (std::size_t j = 0; j < pieces.size(); ++j) {
    // Every shade boundary must lie on a piece that runs past it, so nothing shows through the seam. A stroked
    // piece reaches to the end of piece j + 1; a filled varying-width piece is the exact brush of its stretch
    // with round caps (append_stroke_outline), so its end cap already backs the start of piece j + 1.
    const double u1 = constant_width && j + 1 < pieces.size() ? pieces[j + 1].u1 : pieces[j].u1;
    const std::vector<CubicSegment> sub = sub_chain(chain, pieces[j].u0, u1);
    if (constant_width) {
      add_chain(cr, sub);
      calls += paint_path(cr, d, page, Ink::Stroke, pieces[j].level, o.shade_levels, 2 * chain[0].r0);
    } else {
      OutlinePath outline;
      append_stroke_outline(sub, tol, outline);
      add_outline(cr, outline);
      calls += paint_path(cr, d, page, Ink::Fill, pieces[j].level, o.shade_levels, 0);
    }
  }
  return calls;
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

void paint_layer_raster(cairo_t* cr, const Drawing& d, std::size_t index) {
  const Layer& layer = d.layers.at(index);
  if (layer.raster) paint_raster(cr, d, *layer.raster, page_pt_from_image(d));
  check_context(cr, "layer '" + layer.name + "'");
}

MarkCalls paint_layer_marks(cairo_t* cr, const Drawing& d, std::size_t index, const RenderOptions& o) {
  const Layer& layer = d.layers.at(index);
  const Affine2 pt_from_image = page_pt_from_image(d);
  const PageSizePt page = page_size_pt(d);
  MarkCalls calls;
  calls.strokes.reserve(layer.strokes.size());
  calls.dots.reserve(layer.dots.size());
  for (const Stroke& s : layer.strokes) calls.strokes.push_back(paint_stroke(s, pt_from_image, o, d, page, cr));
  for (const Dot& dot : layer.dots) {
    cairo_new_path(cr);
    OutlinePath disc;
    append_disc(pt_from_image.apply(dot.centre), 0.5 * std::max(2 * dot.radius_pt, o.min_width_pt), disc);
    add_outline(cr, disc);
    calls.dots.push_back(paint_path(cr, d, page, Ink::Fill, shade_level(dot.shade, o.shade_levels), o.shade_levels, 0));
  }
  check_context(cr, "layer '" + layer.name + "'");
  return calls;
}

void paint_layer_texts(cairo_t* cr, const Drawing& d, std::size_t index) {
  const Layer& layer = d.layers.at(index);
  const Affine2 pt_from_image = page_pt_from_image(d);
  // Texts in the one face of text_face.h (Cairo embeds the font in PDF, PS and EPS).
  for (const Text& t : layer.texts) {
    const double g = grey_of(d, t.shade);
    cairo_set_source_rgb(cr, g, g, g);
    set_text_face(cr, t.size_pt);
    const Eigen::Vector2d at = pt_from_image.apply(t.origin);
    cairo_move_to(cr, at.x(), at.y());
    cairo_show_text(cr, t.utf8.c_str());
    cairo_new_path(cr);
  }
  check_context(cr, "layer '" + layer.name + "'");
}

void paint_layer(cairo_t* cr, const Drawing& d, std::size_t index, const RenderOptions& o) {
  paint_layer_raster(cr, d, index);
  paint_layer_marks(cr, d, index, o);
  paint_layer_texts(cr, d, index);
}

void paint_drawing(cairo_t* cr, const Drawing& d, const RenderOptions& o) {
  if (o.paint_paper) paint_paper(cr, d);
  for (std::size_t i = 0; i < d.layers.size(); ++i) paint_layer(cr, d, i, o);
}

}  // namespace siv::render
