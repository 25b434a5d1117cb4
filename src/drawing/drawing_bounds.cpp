// Ink bounds: a cubic's extent from the roots of its derivative per axis (exact, not the control box), in page
// mm through the drawing's affine map (an affine image of a cubic is the cubic of the mapped controls).
#include "drawing/drawing_bounds.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace siv {
namespace {

using Vec2 = Eigen::Vector2d;

struct Extent {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  void add(const Vec2& p, double grow = 0) {
    x0 = std::min(x0, p.x() - grow), y0 = std::min(y0, p.y() - grow);
    x1 = std::max(x1, p.x() + grow), y1 = std::max(y1, p.y() + grow);
  }
  bool empty() const { return !(x1 >= x0 && y1 >= y0); }
};

// Adds the extent of the cubic a b c d, grown by `grow`.
void add_cubic(Extent& e, const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d, double grow) {
  e.add(a, grow);
  e.add(d, grow);
  for (int axis = 0; axis < 2; ++axis) {
    // B'(t)/3 = (1-t)^2 (b-a) + 2(1-t)t (c-b) + t^2 (d-c) = A t^2 + B t + C
    const double p = b[axis] - a[axis], q = c[axis] - b[axis], r = d[axis] - c[axis];
    const double A = p - 2 * q + r, B = 2 * (q - p), C = p;
    double roots[2];
    int n = 0;
    if (std::abs(A) < 1e-15) {
      if (std::abs(B) > 1e-15) roots[n++] = -C / B;
    } else {
      const double disc = B * B - 4 * A * C;
      if (disc >= 0) {
        const double s = std::sqrt(disc);
        roots[n++] = (-B + s) / (2 * A);
        roots[n++] = (-B - s) / (2 * A);
      }
    }
    for (int i = 0; i < n; ++i) {
      const double t = roots[i];
      if (!(t > 0 && t < 1)) continue;
      const double u = 1 - t;
      e.add(u * u * u * a + 3 * u * u * t * b + 3 * u * t * t * c + t * t * t * d, grow);
    }
  }
}

}  // namespace

std::optional<PageBox> ink_bounds_mm(const Drawing& d, double min_width_pt) {
  const Affine2& m = d.page_from_image;
  const double mm_per_pt = 1 / kPtPerMm;
  Extent e;
  for (const Layer& layer : d.layers) {
    for (const Stroke& s : layer.strokes) {
      for (std::size_t i = 0; i < s.nodes.size(); ++i) {
        const double grow = 0.5 * std::max(s.nodes[i].width_pt, min_width_pt) * mm_per_pt;
        if (i + 1 == s.nodes.size()) {
          e.add(m.apply(s.nodes[i].p), grow);
          continue;
        }
        const double grow_seg = std::max(grow, 0.5 * std::max(s.nodes[i + 1].width_pt, min_width_pt) * mm_per_pt);
        const Vec2 a = m.apply(s.nodes[i].p), dd = m.apply(s.nodes[i + 1].p);
        if (s.kind == CurveKind::Bezier)
          add_cubic(e, a, m.apply(s.controls[2 * i]), m.apply(s.controls[2 * i + 1]), dd, grow_seg);
        else
          e.add(a, grow_seg), e.add(dd, grow_seg);
      }
    }
    for (const Dot& dot : layer.dots)
      e.add(m.apply(dot.centre), std::max(dot.radius_pt, 0.5 * min_width_pt) * mm_per_pt);
    if (layer.raster) {
      const Raster& r = *layer.raster;
      if (r.clip) {
        for (const ClipSubpath& sp : r.clip->subpaths) {
          if (sp.kind == CurveKind::Bezier) {
            for (std::size_t i = 0; i + 3 < sp.points.size(); i += 3)
              add_cubic(e, m.apply(sp.points[i]), m.apply(sp.points[i + 1]), m.apply(sp.points[i + 2]),
                        m.apply(sp.points[i + 3]), 0);
            if (!sp.points.empty()) e.add(m.apply(sp.points.back()));
          } else {
            for (const Vec2& p : sp.points) e.add(m.apply(p));
          }
        }
      } else {
        const Affine2 page_from_raster = m * r.image_from_raster;
        for (const Vec2& corner : {Vec2(0, 0), Vec2(r.width, 0), Vec2(0, r.height), Vec2(r.width, r.height)})
          e.add(page_from_raster.apply(corner));
      }
    }
    for (const Text& t : layer.texts) {
      const Vec2 o = m.apply(t.origin);
      const double size = t.size_pt * mm_per_pt;
      e.add(o + Vec2(0, 0.3 * size));
      e.add(o + Vec2(0.6 * size * static_cast<double>(t.utf8.size()), -size));
    }
  }
  if (e.empty()) return std::nullopt;
  return PageBox{e.x0, e.y0, e.x1, e.y1};
}

void fit_page_to_ink(Drawing& d, double margin_mm, std::optional<double> width_mm) {
  if (!(margin_mm >= 0) || !std::isfinite(margin_mm)) throw InputError({}, "page.margin_mm", "must be a number >= 0");
  if (width_mm && (!std::isfinite(*width_mm) || *width_mm <= 0))
    throw InputError({}, "--width-mm", "must be a finite number > 0");
  const std::optional<PageBox> ink = ink_bounds_mm(d);
  if (!ink) return;
  const double page_w = width_mm ? *width_mm : ink->width() + 2 * margin_mm;
  const double page_h = ink->height() + 2 * margin_mm;
  const double dx = 0.5 * (page_w - ink->width()) - ink->x0, dy = margin_mm - ink->y0;
  d.page_from_image = Affine2::translate(dx, dy) * d.page_from_image;
  d.width_mm = page_w;
  d.height_mm = page_h;
}

}  // namespace siv
