// Small holes of the drawn figure: found by a flood over pixels of one label, filled by peeling from the rim.
#include "gbuffer/fill_holes.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace siv {

int fill_small_holes(GBuffers& g, double max_across_px) {
  const int w = g.width(), h = g.height();
  if (!(max_across_px > 0) || w == 0 || h == 0) return 0;
  std::vector<std::int32_t> region(static_cast<std::size_t>(w) * h, -1);
  const auto at = [w](int x, int y) { return static_cast<std::size_t>(y) * w + x; };
  int filled = 0;
  std::vector<int> stack, pixels;
  for (int y0 = 0; y0 < h; ++y0)
    for (int x0 = 0; x0 < w; ++x0) {
      if (region[at(x0, y0)] >= 0) continue;
      // One region of equal label: its pixels, its bounding box, whether it reaches the border, and the one
      // label around it (enclosing = -1 while none is seen, -2 once two are).
      const std::uint8_t own = g.label(x0, y0);
      const int id = static_cast<int>(at(x0, y0));
      pixels.clear();
      stack.assign(1, id);
      region[at(x0, y0)] = id;
      bool border = false;
      int enclosing = -1;
      int lx = x0, hx = x0, ly = y0, hy = y0;
      while (!stack.empty()) {
        const int p = stack.back();
        stack.pop_back();
        pixels.push_back(p);
        const int x = p % w, y = p / w;
        border = border || x == 0 || y == 0 || x == w - 1 || y == h - 1;
        lx = std::min(lx, x), hx = std::max(hx, x), ly = std::min(ly, y), hy = std::max(hy, y);
        const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
        for (int k = 0; k < 4; ++k) {
          if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
          const std::uint8_t l = g.label(nx[k], ny[k]);
          if (l != own) {
            enclosing = enclosing == -1 || enclosing == l ? l : -2;
            continue;
          }
          const std::size_t q = at(nx[k], ny[k]);
          if (region[q] >= 0) continue;
          region[q] = id;
          stack.push_back(static_cast<int>(q));
        }
      }
      if (border || enclosing <= 0 || !(std::hypot(hx - lx + 1, hy - ly + 1) < max_across_px)) continue;
      const auto surface = static_cast<std::uint8_t>(enclosing);
      // Peel: each round fills the pixels that have an 8-neighbour of the surrounding surface, from the values
      // before the round.
      std::vector<int> left = pixels, next;
      while (!left.empty()) {
        std::vector<int> now;
        next.clear();
        for (const int p : left) {
          const int x = p % w, y = p / w;
          bool rim = false;
          for (int dy = -1; dy <= 1 && !rim; ++dy)
            for (int dx = -1; dx <= 1 && !rim; ++dx)
              rim = (dx || dy) && g.label.contains(x + dx, y + dy) && g.label(x + dx, y + dy) == surface;
          (rim ? now : next).push_back(p);
        }
        if (now.empty()) break;  // cannot happen for a region enclosed by the surface; guards the loop
        struct Fill {
          int x, y;
          float depth, value;
          Eigen::Vector3f normal, world;
          std::uint16_t segment;
        };
        std::vector<Fill> fills;
        for (const int p : now) {
          const int x = p % w, y = p / w;
          Fill f{x, y, 0, 0, Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero(), 0};
          int n = 0, n_value = 0;
          float nearest = std::numeric_limits<float>::infinity();
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int qx = x + dx, qy = y + dy;
              if (!(dx || dy) || !g.label.contains(qx, qy) || g.label(qx, qy) != surface) continue;
              ++n;
              f.depth += g.depth_mm(qx, qy);
              f.normal += g.normal(qx, qy);
              f.world += g.world_mm(qx, qy);
              if (std::isfinite(g.value(qx, qy))) f.value += g.value(qx, qy), ++n_value;
              if (g.depth_mm(qx, qy) < nearest) nearest = g.depth_mm(qx, qy), f.segment = g.segment(qx, qy);
            }
          f.depth /= static_cast<float>(n);
          f.world /= static_cast<float>(n);
          f.normal = f.normal.squaredNorm() > 1e-12f ? f.normal.normalized() : Eigen::Vector3f(0, 0, 1);
          f.value = n_value ? f.value / static_cast<float>(n_value) : std::numeric_limits<float>::quiet_NaN();
          fills.push_back(f);
        }
        for (const Fill& f : fills) {
          g.depth_mm(f.x, f.y) = f.depth;
          g.normal(f.x, f.y) = f.normal;
          g.world_mm(f.x, f.y) = f.world;
          g.value(f.x, f.y) = f.value;
          g.label(f.x, f.y) = surface;
          g.segment(f.x, f.y) = f.segment;
          g.coverage(f.x, f.y) = 1.0f;
          if (!g.cut.empty()) g.cut(f.x, f.y) = 0;
        }
        left.swap(next);
      }
      ++filled;
    }
  return filled;
}

}  // namespace siv
