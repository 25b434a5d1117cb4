// Stamping strokes and dots into an image: distance to each flattened segment, clamped to a pixel's ramp.
#include "drawing/layer_image.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace siv {
namespace {

// Ink `shade` inside the capsule of radius r around segment ab, fading linearly over the pixel at its edge.
void stamp_capsule(Image<float>& img, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double r, double shade) {
  const double reach = r + 1;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x(), b.x()) - reach)));
  const int x1 = std::min(img.width() - 1, static_cast<int>(std::ceil(std::max(a.x(), b.x()) + reach)));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y(), b.y()) - reach)));
  const int y1 = std::min(img.height() - 1, static_cast<int>(std::ceil(std::max(a.y(), b.y()) + reach)));
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d p(x + 0.5, y + 0.5);
      const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double d = (p - (a + t * ab)).norm();
      // A line thinner than a pixel keeps its ink amount: coverage of the pixel, not a full-ink hairline.
      const double coverage = std::clamp(r + 0.5 - d, 0.0, 1.0) * std::min(1.0, 2 * r);
      const auto ink = static_cast<float>(shade * coverage);
      img(x, y) = std::max(img(x, y), ink);
    }
}

Eigen::Vector2d cubic(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                      const Eigen::Vector2d& p3, double t) {
  const double u = 1 - t;
  return u * u * u * p0 + 3 * u * u * t * p1 + 3 * u * t * t * p2 + t * t * t * p3;
}

}  // namespace

Image<float> layer_ink_image(const Layer& layer, int width, int height, double px_per_pt) {
  if (!(px_per_pt > 0) || !std::isfinite(px_per_pt)) throw InputError({}, "px_per_pt", "must be positive and finite");
  Image<float> img(width, height, 0.0f);
  for (const Stroke& s : layer.strokes) {
    const std::size_t n = s.nodes.size();
    if (n == 1) {
      stamp_capsule(img, s.nodes[0].p, s.nodes[0].p, 0.5 * s.nodes[0].width_pt * px_per_pt, s.nodes[0].shade);
      continue;
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const StrokeNode &a = s.nodes[i], &b = s.nodes[i + 1];
      const bool bezier = s.kind == CurveKind::Bezier && s.controls.size() >= 2 * (i + 1);
      // Flatten: pieces of at most 2 px along the control polygon.
      const double polygon = bezier ? (s.controls[2 * i] - a.p).norm() + (s.controls[2 * i + 1] - s.controls[2 * i]).norm() +
                                          (b.p - s.controls[2 * i + 1]).norm()
                                    : (b.p - a.p).norm();
      const int pieces = std::clamp(static_cast<int>(std::ceil(polygon / 2)), 1, 4096);
      Eigen::Vector2d prev = a.p;
      for (int k = 1; k <= pieces; ++k) {
        const double t = static_cast<double>(k) / pieces, tm = (k - 0.5) / pieces;
        const Eigen::Vector2d next = bezier ? cubic(a.p, s.controls[2 * i], s.controls[2 * i + 1], b.p, t) : a.p + t * (b.p - a.p);
        const double w = a.width_pt + tm * (b.width_pt - a.width_pt), shade = a.shade + tm * (b.shade - a.shade);
        stamp_capsule(img, prev, next, 0.5 * w * px_per_pt, shade);
        prev = next;
      }
    }
  }
  for (const Dot& d : layer.dots) stamp_capsule(img, d.centre, d.centre, d.radius_pt * px_per_pt, d.shade);
  return img;
}

}  // namespace siv
