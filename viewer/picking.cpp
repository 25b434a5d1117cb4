// The pick ray against the clipped box, then the entry voxel or a march to the first opaque voxel.
#include "picking.h"

#include <algorithm>
#include <cmath>

namespace siv::viewer {
namespace {

Index3 nearest_voxel(const Eigen::Vector3d& x, const Size3& n) {
  const auto r = [](double v, std::int64_t size) { return std::clamp<std::int64_t>(std::llround(v), 0, size - 1); };
  return {r(x.x(), n.x), r(x.y(), n.y), r(x.z(), n.z)};
}

bool kept(const std::optional<ClipPlane>& clip, const Index3& v) {
  if (!clip) return true;
  return (clip->normal.x() * static_cast<double>(v.x) + clip->normal.y() * static_cast<double>(v.y)) +
             clip->normal.z() * static_cast<double>(v.z) <= clip->d;
}

}  // namespace

std::optional<Pick> pick_voxel(const Volume& volume, const Camera& camera, double x_px, double y_px, const PickParams& params) {
  const Ray ray = camera_ray(camera, x_px, y_px);
  const Eigen::Affine3d voxel_from_world = volume.world_from_voxel().inverse();
  const Eigen::Vector3d o = voxel_from_world * ray.origin_mm;
  const Eigen::Vector3d d = voxel_from_world.linear() * ray.direction;  // per mm along the ray
  const Size3 n = volume.size();
  // Slabs of the box [-0.5, n - 0.5], then the clip plane's half space.
  double t0 = 0, t1 = 1e300;
  const double size[3] = {static_cast<double>(n.x), static_cast<double>(n.y), static_cast<double>(n.z)};
  for (int a = 0; a < 3; ++a) {
    const double lo = -0.5, hi = size[a] - 0.5;
    if (std::abs(d[a]) < 1e-300) {
      if (o[a] < lo || o[a] > hi) return std::nullopt;
      continue;
    }
    double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (params.clip) {
    const double nd = params.clip->normal.dot(d), no = params.clip->normal.dot(o) - params.clip->d;
    if (std::abs(nd) < 1e-300) {
      if (no > 0) return std::nullopt;
    } else if (nd > 0) {
      t1 = std::min(t1, -no / nd);
    } else {
      t0 = std::max(t0, -no / nd);
    }
  }
  if (!(t0 <= t1)) return std::nullopt;
  // March in steps of a quarter of the smallest voxel (mm), from the entry point.
  const double step = 0.25 * volume.spacing_mm.minCoeff();
  for (double t = t0; t <= t1 + 1e-9; t += step) {
    const Index3 v = nearest_voxel(o + d * t, n);
    if (!kept(params.clip, v)) continue;  // the rounded voxel centre may lie just beyond the plane
    const double value = volume.value(v.x, v.y, v.z);
    if (params.mode == PickMode::EntryPoint || (params.opacity && params.opacity(value) >= params.threshold))
      return Pick{v, ray.origin_mm + ray.direction * t, value};
  }
  return std::nullopt;
}

}  // namespace siv::viewer
