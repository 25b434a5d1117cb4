// The Drawing model: transforms, invariants (validate), summary and numeric comparison.
#include "drawing/drawing.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace siv {

Affine2 operator*(const Affine2& a, const Affine2& b) {
  return {a.xx * b.xx + a.xy * b.yx,        a.yx * b.xx + a.yy * b.yx,        a.xx * b.xy + a.xy * b.yy,
          a.yx * b.xy + a.yy * b.yy,        a.xx * b.x0 + a.xy * b.y0 + a.x0, a.yx * b.x0 + a.yy * b.y0 + a.y0};
}

Affine2 Affine2::inverse() const {
  const double det = determinant();
  if (!std::isfinite(det) || std::abs(det) < 1e-300) throw Error("Affine2: singular transform " + to_string(*this));
  const double ixx = yy / det, ixy = -xy / det, iyx = -yx / det, iyy = xx / det;
  return {ixx, iyx, ixy, iyy, -(ixx * x0 + ixy * y0), -(iyx * x0 + iyy * y0)};
}

std::string to_string(const Affine2& m) {
  std::ostringstream s;
  s << '[' << m.xx << ' ' << m.yx << ' ' << m.xy << ' ' << m.yy << ' ' << m.x0 << ' ' << m.y0 << ']';
  return s.str();
}

double Raster::at(int x, int y) const {
  const auto i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
  if (const auto* f = std::get_if<std::vector<float>>(&shade)) return (*f)[i];
  return std::get<std::vector<std::uint8_t>>(shade)[i] / 255.0;
}

Affine2 page_pt_from_image(const Drawing& d) { return Affine2::scale(kPtPerMm, kPtPerMm) * d.page_from_image; }

namespace {

// Validation: every check names the path of the value it rejects.
struct Checker {
  const std::filesystem::path& source;

  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    throw InputError(source, field, message);
  }
  void finite(double v, const std::string& field) const {
    if (!std::isfinite(v)) fail(field, "is not a finite number");
  }
  void point(const Eigen::Vector2d& p, const std::string& field) const {
    finite(p.x(), field + ".x");
    finite(p.y(), field + ".y");
  }
  void positive(double v, const std::string& field) const {
    finite(v, field);
    if (v <= 0) fail(field, "must be > 0, is " + std::to_string(v));
  }
  void unit(double v, const std::string& field) const {
    finite(v, field);
    if (v < 0 || v > 1) fail(field, "must lie in [0, 1], is " + std::to_string(v));
  }
  void transform(const Affine2& m, const std::string& field) const {
    for (double v : {m.xx, m.yx, m.xy, m.yy, m.x0, m.y0}) finite(v, field);
    if (std::abs(m.determinant()) < 1e-300) fail(field, "is singular " + to_string(m));
  }
  void clip(const ClipPath& c, const std::string& field) const {
    if (c.subpaths.empty()) fail(field + ".subpaths", "a clip path needs at least one subpath");
    for (std::size_t i = 0; i < c.subpaths.size(); ++i) {
      const auto& sp = c.subpaths[i];
      const std::string f = field + ".subpaths." + std::to_string(i);
      if (sp.kind == CurveKind::Polyline && sp.points.size() < 3) fail(f, "a closed polyline needs 3 points or more");
      if (sp.kind == CurveKind::Bezier && (sp.points.size() < 4 || (sp.points.size() - 1) % 3 != 0))
        fail(f, "a Bezier subpath needs 3n + 1 points (n >= 1), has " + std::to_string(sp.points.size()));
      for (std::size_t k = 0; k < sp.points.size(); ++k) point(sp.points[k], f + ".points." + std::to_string(k));
    }
  }
};

}  // namespace

void validate(const Drawing& d, const std::filesystem::path& source) {
  const Checker c{source};
  c.positive(d.width_mm, "width_mm");
  c.positive(d.height_mm, "height_mm");
  c.transform(d.page_from_image, "page_from_image");
  for (std::size_t li = 0; li < d.layers.size(); ++li) {
    const Layer& layer = d.layers[li];
    const std::string lf = "layers." + std::to_string(li);
    if (layer.name.empty()) c.fail(lf + ".name", "a layer needs a name");
    for (unsigned char ch : layer.name)
      if (ch < 0x20 || ch == 0x7f) c.fail(lf + ".name", "holds a control character");
    if (layer.raster) {
      const Raster& r = *layer.raster;
      const std::string rf = lf + ".raster";
      if (r.width <= 0 || r.height <= 0)
        c.fail(rf, "size must be positive, is " + std::to_string(r.width) + " x " + std::to_string(r.height));
      const auto expected = static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height);
      const std::size_t have = std::visit([](const auto& v) { return v.size(); }, r.shade);
      if (have != expected)
        c.fail(rf + ".shade", "holds " + std::to_string(have) + " values for " + std::to_string(expected) + " pixels");
      if (const auto* f = std::get_if<std::vector<float>>(&r.shade))
        for (std::size_t i = 0; i < f->size(); ++i) c.unit((*f)[i], rf + ".shade." + std::to_string(i));
      c.transform(r.image_from_raster, rf + ".image_from_raster");
      if (r.clip) c.clip(*r.clip, rf + ".clip");
    }
    for (std::size_t si = 0; si < layer.strokes.size(); ++si) {
      const Stroke& s = layer.strokes[si];
      const std::string sf = lf + ".strokes." + std::to_string(si);
      if (s.nodes.empty()) c.fail(sf + ".nodes", "a stroke needs at least one node");
      const std::size_t want = s.kind == CurveKind::Bezier ? 2 * (s.nodes.size() - 1) : 0;
      if (s.controls.size() != want)
        c.fail(sf + ".controls",
               "holds " + std::to_string(s.controls.size()) + " control points, needs " + std::to_string(want));
      for (std::size_t ni = 0; ni < s.nodes.size(); ++ni) {
        const std::string nf = sf + ".nodes." + std::to_string(ni);
        c.point(s.nodes[ni].p, nf + ".p");
        c.positive(s.nodes[ni].width_pt, nf + ".width_pt");
        c.unit(s.nodes[ni].shade, nf + ".shade");
      }
      for (std::size_t k = 0; k < s.controls.size(); ++k) c.point(s.controls[k], sf + ".controls." + std::to_string(k));
    }
    for (std::size_t di = 0; di < layer.dots.size(); ++di) {
      const std::string df = lf + ".dots." + std::to_string(di);
      c.point(layer.dots[di].centre, df + ".centre");
      c.positive(layer.dots[di].radius_pt, df + ".radius_pt");
      c.unit(layer.dots[di].shade, df + ".shade");
    }
    for (std::size_t ti = 0; ti < layer.texts.size(); ++ti) {
      const std::string tf = lf + ".texts." + std::to_string(ti);
      c.point(layer.texts[ti].origin, tf + ".origin");
      c.positive(layer.texts[ti].size_pt, tf + ".size_pt");
      c.unit(layer.texts[ti].shade, tf + ".shade");
      for (unsigned char ch : layer.texts[ti].utf8)
        if (ch < 0x20 || ch == 0x7f) c.fail(tf + ".utf8", "holds a control character (one line per text)");
    }
  }
}

std::string to_string(const Drawing& d) {
  std::size_t strokes = 0, dots = 0, rasters = 0, texts = 0;
  for (const auto& l : d.layers) {
    strokes += l.strokes.size();
    dots += l.dots.size();
    texts += l.texts.size();
    rasters += l.raster ? 1 : 0;
  }
  std::ostringstream s;
  s << "Drawing " << d.width_mm << " x " << d.height_mm << " mm, " << d.layers.size() << " layers, " << strokes
    << " strokes, " << dots << " dots, " << rasters << " raster" << (rasters == 1 ? "" : "s");
  if (texts) s << ", " << texts << " text" << (texts == 1 ? "" : "s");
  return s.str();
}

namespace {

// Numeric comparison: returns at the first difference with a description of where.
struct Comparer {
  double tol;
  std::optional<std::string> diff;

  bool near(double a, double b, const std::string& field) {
    if (diff) return false;
    if (std::abs(a - b) <= tol) return true;
    std::ostringstream s;
    s << field << ": " << a << " against " << b;
    diff = s.str();
    return false;
  }
  bool near(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const std::string& field) {
    return near(a.x(), b.x(), field + ".x") && near(a.y(), b.y(), field + ".y");
  }
  bool near(const Affine2& a, const Affine2& b, const std::string& field) {
    return near(a.xx, b.xx, field + ".xx") && near(a.yx, b.yx, field + ".yx") && near(a.xy, b.xy, field + ".xy") &&
           near(a.yy, b.yy, field + ".yy") && near(a.x0, b.x0, field + ".x0") && near(a.y0, b.y0, field + ".y0");
  }
  bool same(bool equal, const std::string& field, const std::string& what) {
    if (diff) return false;
    if (!equal) diff = field + ": " + what;
    return equal;
  }
  bool sizes(std::size_t a, std::size_t b, const std::string& field) {
    return same(a == b, field, "count " + std::to_string(a) + " against " + std::to_string(b));
  }
};

}  // namespace

std::optional<std::string> first_difference(const Drawing& a, const Drawing& b, double tolerance) {
  Comparer c{tolerance, {}};
  c.near(a.width_mm, b.width_mm, "width_mm");
  c.near(a.height_mm, b.height_mm, "height_mm");
  c.near(a.page_from_image, b.page_from_image, "page_from_image");
  c.same(a.polarity == b.polarity, "polarity", "differs");
  if (!c.sizes(a.layers.size(), b.layers.size(), "layers")) return c.diff;
  for (std::size_t li = 0; li < a.layers.size() && !c.diff; ++li) {
    const Layer &la = a.layers[li], &lb = b.layers[li];
    const std::string lf = "layers." + std::to_string(li);
    c.same(la.name == lb.name, lf + ".name", "'" + la.name + "' against '" + lb.name + "'");
    if (!c.same(la.raster.has_value() == lb.raster.has_value(), lf + ".raster", "present in only one")) break;
    if (la.raster) {
      const Raster &ra = *la.raster, &rb = *lb.raster;
      if (!c.same(ra.width == rb.width && ra.height == rb.height, lf + ".raster", "sizes differ")) break;
      c.same(ra.filter == rb.filter, lf + ".raster.filter", "differs");
      c.near(ra.image_from_raster, rb.image_from_raster, lf + ".raster.image_from_raster");
      for (int y = 0; y < ra.height && !c.diff; ++y)
        for (int x = 0; x < ra.width && !c.diff; ++x)
          c.near(ra.at(x, y), rb.at(x, y), lf + ".raster.pixel(" + std::to_string(x) + "," + std::to_string(y) + ")");
      if (!c.same(ra.clip.has_value() == rb.clip.has_value(), lf + ".raster.clip", "present in only one")) break;
      if (ra.clip) {
        c.same(ra.clip->rule == rb.clip->rule, lf + ".raster.clip.rule", "differs");
        if (!c.sizes(ra.clip->subpaths.size(), rb.clip->subpaths.size(), lf + ".raster.clip.subpaths")) break;
        for (std::size_t i = 0; i < ra.clip->subpaths.size() && !c.diff; ++i) {
          const auto &pa = ra.clip->subpaths[i], &pb = rb.clip->subpaths[i];
          const std::string f = lf + ".raster.clip.subpaths." + std::to_string(i);
          c.same(pa.kind == pb.kind, f + ".kind", "differs");
          if (!c.sizes(pa.points.size(), pb.points.size(), f + ".points")) break;
          for (std::size_t k = 0; k < pa.points.size(); ++k) c.near(pa.points[k], pb.points[k], f + ".points." + std::to_string(k));
        }
      }
    }
    if (!c.sizes(la.strokes.size(), lb.strokes.size(), lf + ".strokes")) break;
    for (std::size_t si = 0; si < la.strokes.size() && !c.diff; ++si) {
      const Stroke &sa = la.strokes[si], &sb = lb.strokes[si];
      const std::string sf = lf + ".strokes." + std::to_string(si);
      c.same(sa.kind == sb.kind, sf + ".kind", "differs");
      if (!c.sizes(sa.nodes.size(), sb.nodes.size(), sf + ".nodes")) break;
      for (std::size_t ni = 0; ni < sa.nodes.size(); ++ni) {
        const std::string nf = sf + ".nodes." + std::to_string(ni);
        c.near(sa.nodes[ni].p, sb.nodes[ni].p, nf + ".p");
        c.near(sa.nodes[ni].width_pt, sb.nodes[ni].width_pt, nf + ".width_pt");
        c.near(sa.nodes[ni].shade, sb.nodes[ni].shade, nf + ".shade");
      }
      if (!c.sizes(sa.controls.size(), sb.controls.size(), sf + ".controls")) break;
      for (std::size_t k = 0; k < sa.controls.size(); ++k)
        c.near(sa.controls[k], sb.controls[k], sf + ".controls." + std::to_string(k));
    }
    if (!c.sizes(la.dots.size(), lb.dots.size(), lf + ".dots")) break;
    for (std::size_t di = 0; di < la.dots.size() && !c.diff; ++di) {
      const std::string df = lf + ".dots." + std::to_string(di);
      c.near(la.dots[di].centre, lb.dots[di].centre, df + ".centre");
      c.near(la.dots[di].radius_pt, lb.dots[di].radius_pt, df + ".radius_pt");
      c.near(la.dots[di].shade, lb.dots[di].shade, df + ".shade");
    }
    if (!c.sizes(la.texts.size(), lb.texts.size(), lf + ".texts")) break;
    for (std::size_t ti = 0; ti < la.texts.size() && !c.diff; ++ti) {
      const std::string tf = lf + ".texts." + std::to_string(ti);
      c.near(la.texts[ti].origin, lb.texts[ti].origin, tf + ".origin");
      c.near(la.texts[ti].size_pt, lb.texts[ti].size_pt, tf + ".size_pt");
      c.near(la.texts[ti].shade, lb.texts[ti].shade, tf + ".shade");
      c.same(la.texts[ti].utf8 == lb.texts[ti].utf8, tf + ".utf8", "differs");
    }
  }
  return c.diff;
}

}  // namespace siv
