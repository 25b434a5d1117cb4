// Each view's extent is the box's projection; one mm per px for all.
#include "plate/plate_views.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace siv {

std::vector<Camera> common_scale_cameras(const WorldBox& box, const std::vector<ViewPreset>& views,
                                         const PlateViewsParams& p) {
  if (views.empty()) throw InputError({}, "--views", "name at least one view");
  if (!box.lo_mm.allFinite() || !box.hi_mm.allFinite() || !(box.hi_mm.array() > box.lo_mm.array()).all())
    throw Error("plate views: the box to frame is empty or not finite");
  if (p.longest_side_px < 16 || p.longest_side_px > 16384)
    throw Error("plate views: longest_side_px must lie in 16..16384");
  if (!(p.margin >= 0 && p.margin <= 1)) throw Error("plate views: margin must lie in 0..1");
  // The box's extent across each view (right, down), mm.
  std::vector<Eigen::Vector2d> extents;
  double longest_mm = 0;
  for (const ViewPreset v : views) {
    const Eigen::Matrix3d r = view_rotation(v).toRotationMatrix();  // columns: camera x, y, z in world
    Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d p3((c & 1) ? box.hi_mm.x() : box.lo_mm.x(),
                               (c & 2) ? box.hi_mm.y() : box.lo_mm.y(),
                               (c & 4) ? box.hi_mm.z() : box.lo_mm.z());
      const Eigen::Vector2d q(p3.dot(r.col(0)), p3.dot(r.col(1)));
      lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    }
    const Eigen::Vector2d e = (hi - lo) * (1 + 2 * p.margin);
    extents.push_back(e);
    longest_mm = std::max({longest_mm, e.x(), e.y()});
  }
  const double mm_per_px = longest_mm / p.longest_side_px;
  std::vector<Camera> cameras;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const int w = std::clamp(static_cast<int>(std::ceil(extents[i].x() / mm_per_px - 1e-9)), 1, 16384);
    const int h = std::clamp(static_cast<int>(std::ceil(extents[i].y() / mm_per_px - 1e-9)), 1, 16384);
    Camera c =
        frame_box(box.lo_mm, box.hi_mm, view_rotation(views[i]), Projection::Orthographic, w, h, p.margin);
    c.extent_mm = mm_per_px * h;  // so mm_per_px(c) is the common one
    cameras.push_back(c);
  }
  return cameras;
}

}  // namespace siv
