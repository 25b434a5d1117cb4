// View-aligned slice polygons: plane-box intersection, clipping, back-to-front ordering.
#include "slicing.h"

#include <algorithm>
#include <cmath>

namespace siv::viewer {

std::vector<Eigen::Vector3d> plane_box_polygon(const VoxelBox& box, const Eigen::Vector3d& normal, double d) {
  // Intersect the twelve edges, then order the points by angle about their centroid in the plane.
  std::vector<Eigen::Vector3d> pts;
  const auto corner = [&](int i) {
    return Eigen::Vector3d((i & 1) ? box.hi.x() : box.lo.x(), (i & 2) ? box.hi.y() : box.lo.y(), (i & 4) ? box.hi.z() : box.lo.z());
  };
  for (int a = 0; a < 8; ++a)
    for (int bit = 1; bit < 8; bit <<= 1) {
      if (a & bit) continue;
      const Eigen::Vector3d p = corner(a), q = corner(a | bit);
      const double fp = normal.dot(p) - d, fq = normal.dot(q) - d;
      if ((fp < 0) == (fq < 0) || fp == fq) continue;
      pts.push_back(p + (q - p) * (fp / (fp - fq)));
    }
  if (pts.size() < 3) return {};
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : pts) centre += p;
  centre /= static_cast<double>(pts.size());
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  std::sort(pts.begin(), pts.end(), [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2((a - centre).dot(v), (a - centre).dot(u)) < std::atan2((b - centre).dot(v), (b - centre).dot(u));
  });
  return pts;
}

std::vector<Eigen::Vector3d> clip_polygon(const std::vector<Eigen::Vector3d>& polygon, const ClipPlane& keep) {
  std::vector<Eigen::Vector3d> out;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = polygon[i];
    const Eigen::Vector3d& q = polygon[(i + 1) % n];
    const double fp = keep.normal.dot(p) - keep.d, fq = keep.normal.dot(q) - keep.d;
    if (fp <= 0) out.push_back(p);
    if ((fp <= 0) != (fq <= 0)) out.push_back(p + (q - p) * (fp / (fp - fq)));
  }
  return out.size() >= 3 ? out : std::vector<Eigen::Vector3d>{};
}

SliceGeometry view_aligned_slices(const Eigen::Affine3d& world_from_voxel, const VoxelBox& box, const Camera& camera,
                                  double spacing_mm, const std::optional<ClipPlane>& clip) {
  SliceGeometry g;
  if (box.empty() || !(spacing_mm > 0)) return g;
  // World plane f . p = s is, in voxel space, (A^T f) . x = s - f . o.
  const Eigen::Vector3d f = view_direction(camera);
  const Eigen::Matrix3d a = world_from_voxel.linear();
  const Eigen::Vector3d o = world_from_voxel.translation();
  const Eigen::Vector3d n_vox = a.transpose() * f;
  double s_lo = 1e300, s_hi = -1e300;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c((i & 1) ? box.hi.x() : box.lo.x(), (i & 2) ? box.hi.y() : box.lo.y(), (i & 4) ? box.hi.z() : box.lo.z());
    const double s = f.dot(world_from_voxel * c);
    s_lo = std::min(s_lo, s);
    s_hi = std::max(s_hi, s);
  }
  const double s0 = f.dot(camera.centre_mm);
  const auto k_lo = static_cast<long>(std::ceil((s_lo - s0) / spacing_mm));
  const auto k_hi = static_cast<long>(std::floor((s_hi - s0) / spacing_mm));
  for (long k = k_hi; k >= k_lo; --k) {  // farthest (largest depth along f) first
    const double s = s0 + static_cast<double>(k) * spacing_mm;
    auto poly = plane_box_polygon(box, n_vox, s - f.dot(o));
    if (clip && !poly.empty()) poly = clip_polygon(poly, *clip);
    if (poly.size() < 3) continue;
    ++g.slice_count;
    for (std::size_t i = 1; i + 1 < poly.size(); ++i)
      for (const auto* p : {&poly[0], &poly[i], &poly[i + 1]}) g.triangles.push_back(p->cast<float>());
  }
  return g;
}

}  // namespace siv::viewer
