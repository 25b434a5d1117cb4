// LabelRegion: the outline polygon's edges in a CSR grid; containment by crossing parity, clipping by the
// nearest crossings.
#include "npr/label_region.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "npr/silhouette.h"

namespace siv {

using V2 = Eigen::Vector2d;

// LabelRegion: the polygon's edges bucketed on a grid that starts one pixel before the image.

LabelRegion::LabelRegion(const GBuffers& g, std::uint8_t label, double cell_px)
    : g_(&g), label_(label), cell_px_(cell_px), origin_(-1.0, -1.0) {
  if (!(cell_px > 0) || !std::isfinite(cell_px)) throw Error("LabelRegion: cell size must be positive and finite");
  const ClipPath clip = label_region_clip(g, label);
  for (const ClipSubpath& s : clip.subpaths) {
    const std::size_t n = s.points.size();
    for (std::size_t i = 0; i < n; ++i) edges_.emplace_back(s.points[i], s.points[(i + 1) % n]);
  }
  cells_x_ = std::max(1, static_cast<int>(std::ceil((g.width() + 2) / cell_px)));
  cells_y_ = std::max(1, static_cast<int>(std::ceil((g.height() + 2) / cell_px)));
  // Counting sort of edges into the cells their boxes overlap.
  const std::size_t cells = static_cast<std::size_t>(cells_x_) * static_cast<std::size_t>(cells_y_);
  cell_start_.assign(cells + 1, 0);
  auto each_cell = [&](const std::pair<V2, V2>& e, auto&& f) {
    const int cx0 = cell_x(std::min(e.first.x(), e.second.x())), cx1 = cell_x(std::max(e.first.x(), e.second.x()));
    const int cy0 = cell_y(std::min(e.first.y(), e.second.y())), cy1 = cell_y(std::max(e.first.y(), e.second.y()));
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx) f(static_cast<std::size_t>(cy) * static_cast<std::size_t>(cells_x_) + static_cast<std::size_t>(cx));
  };
  for (const auto& e : edges_) each_cell(e, [&](std::size_t c) { ++cell_start_[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_edges_.resize(cell_start_[cells]);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < edges_.size(); ++i)
    each_cell(edges_[i], [&](std::size_t c) { cell_edges_[fill[c]++] = static_cast<std::uint32_t>(i); });
}

int LabelRegion::cell_x(double x) const {
  const double c = std::floor((x - origin_.x()) / cell_px_);
  return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(cells_x_ - 1)));
}
int LabelRegion::cell_y(double y) const {
  const double c = std::floor((y - origin_.y()) / cell_px_);
  return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(cells_y_ - 1)));
}

template <class F>
void LabelRegion::for_crossings(const V2& a, const V2& b, F&& f) const {
  const V2 d = b - a;
  const int cx0 = cell_x(std::min(a.x(), b.x())), cx1 = cell_x(std::max(a.x(), b.x()));
  const int cy0 = cell_y(std::min(a.y(), b.y())), cy1 = cell_y(std::max(a.y(), b.y()));
  for (int cy = cy0; cy <= cy1; ++cy)
    for (int cx = cx0; cx <= cx1; ++cx) {
      const std::size_t c = static_cast<std::size_t>(cy) * static_cast<std::size_t>(cells_x_) + static_cast<std::size_t>(cx);
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const auto& [q0, q1] = edges_[cell_edges_[k]];
        const V2 e = q1 - q0;
        const double den = d.x() * e.y() - d.y() * e.x();
        if (den == 0) continue;  // parallel: touching along a line is no crossing
        const V2 w = q0 - a;
        const double t = (w.x() * e.y() - w.y() * e.x()) / den;
        const double u = (w.x() * d.y() - w.y() * d.x()) / den;
        if (t < 0 || t > 1 || u < 0 || u >= 1) continue;  // half-open on the edge: a vertex counts once
        const V2 x = q0 + u * e;
        if (cell_x(x.x()) != cx || cell_y(x.y()) != cy) continue;  // reported by the cell that holds it
        f(t);
      }
    }
}

bool LabelRegion::contains(const V2& p) const {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return false;
  const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
  if (!g_->label.contains(x, y) || g_->label(x, y) != label_) return false;
  int crossings = 0;
  for_crossings(p, V2(x + 0.5, y + 0.5), [&](double) { ++crossings; });
  return crossings % 2 == 0;
}

std::pair<double, double> LabelRegion::clip(const V2& p, const V2& h) const {
  double lo = -1, hi = 1;
  // Segment from p - h (t' = 0) to p + h (t' = 1): t = 2 t' - 1.
  for_crossings(p - h, p + h, [&](double t01) {
    const double t = 2 * t01 - 1;
    if (t >= 0) hi = std::min(hi, t);
    else lo = std::max(lo, t);
  });
  return {lo, hi};
}

// Principal curvature direction: a least-squares shape operator over the pixel neighbourhood.

}  // namespace siv
