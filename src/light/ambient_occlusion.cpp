// Screen-space ambient obscurance over the G-buffers' world positions and normals (after McGuire et al. 2011,
// Alchemy AO), smoothed over each connected surface.
#include "light/ambient_occlusion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/checks.h"
#include "core/error.h"
#include "light/light_map.h"
#include "light/row_tiles.h"

namespace siv {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kDirections = 12, kDistances = 4;
constexpr double kRangeFactor = 2.0;  // samples count within this many times the disc's radius in the world
constexpr double kCosBias = 0.1;  // n . v / |v| below this counts as open (curved and noisy surfaces)
constexpr double kScale = 3.0;    // the sum's scale: a point at the bottom of a narrow pit reaches 1
constexpr double kMaxSmoothPx = 6;  // the smoothing's sigma, radius_px / 4 up to this (its cost grows with it)

// A fixed per-pixel turn 0..1 of the sample pattern (interleaved gradient noise, Jimenez 2014): the pattern
// differs between neighbours, which the smoothing averages, and is the same on every run.
double pixel_turn(int x, int y) {
  const double t = 52.9829189 * std::fmod(0.06711056 * x + 0.00583715 * y, 1.0);
  return t - std::floor(t);
}

}  // namespace

Image<float> ambient_occlusion(const GBuffers& g, const Camera& camera, double radius_px) {
  require_in(radius_px, 0, 512, {}, "ao_radius_px");
  const int width = g.width(), height = g.height();
  if (g.normal.width() != width || g.normal.height() != height || g.world_mm.width() != width ||
      g.world_mm.height() != height || g.depth_mm.width() != width || g.depth_mm.height() != height)
    throw Error("ambient_occlusion: the normal, position or depth buffer does not have the label buffer's size");
  Image<float> occlusion(width, height, 0.0f);
  if (radius_px == 0) return occlusion;
  const double range_mm = kRangeFactor * radius_px * mm_per_px(camera);
  const double inv_r2 = 1 / (range_mm * range_mm);

  // The pattern: direction j, distance m at radius ((m + 0.5 +- 0.25) / kDistances)^2 of the disc, the
  // squares putting more samples near the point (a suture's scale) and fewer far (an orbit's).
  light_detail::for_row_tiles(width, height, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < width; ++x) {
        if (!g.is_hit(x, y)) continue;
        const Eigen::Vector3f n_raw = g.normal(x, y);
        const Eigen::Vector3f p_raw = g.world_mm(x, y);
        const float n_len = n_raw.norm();
        if (!(n_len > 0) || !std::isfinite(n_len) || !p_raw.allFinite()) continue;
        const Eigen::Vector3d n = (n_raw / n_len).cast<double>(), p = p_raw.cast<double>();
        const double turn = pixel_turn(x, y);
        double sum = 0;
        for (int j = 0; j < kDirections; ++j) {
          const double a = 2 * kPi * (j + turn) / kDirections;
          const double cx = std::cos(a), cy = std::sin(a);
          for (int m = 0; m < kDistances; ++m) {
            const double u = (m + 0.5 + 0.5 * ((j % 2) - 0.5)) / kDistances;
            const double r = radius_px * u * u;
            const int qx = x + static_cast<int>(std::lround(r * cx)), qy = y + static_cast<int>(std::lround(r * cy));
            if (qx < 0 || qy < 0 || qx >= width || qy >= height || (qx == x && qy == y) || !g.is_hit(qx, qy)) continue;
            const Eigen::Vector3f q_raw = g.world_mm(qx, qy);
            if (!q_raw.allFinite()) continue;
            const Eigen::Vector3d v = q_raw.cast<double>() - p;
            const double d2 = v.squaredNorm();
            if (d2 <= 0 || d2 * inv_r2 >= 1) continue;
            sum += std::max(0.0, n.dot(v) / std::sqrt(d2) - kCosBias) * (1 - d2 * inv_r2);
          }
        }
        occlusion(x, y) = static_cast<float>(std::min(1.0, kScale * sum / (kDirections * kDistances)));
      }
  });

  // Smoothing over each surface: the pattern's noise goes, no occlusion crosses an occluding contour.
  return edge_aware_blur(occlusion, std::min(0.25 * radius_px, kMaxSmoothPx), g, surface_links(g, camera));
}

}  // namespace siv
