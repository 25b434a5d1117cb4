// View-aligned slice polygons: plane-box intersection, clipping, back-to-front ordering.
#include "slicing.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
    if ((fp <= 0) != (fq <= 0)) {
      // The crossing computed from the lexicographically smaller end, so two pieces that share this edge
      // (walked in opposite directions) get the same point to the bit.
      const bool p_first = std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3);
      const Eigen::Vector3d& a = p_first ? p : q;
      const Eigen::Vector3d& b = p_first ? q : p;
      const double fa = p_first ? fp : fq, fb = p_first ? fq : fp;
      out.push_back(a + (b - a) * (fa / (fa - fb)));
    }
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

SliceGeometry view_aligned_slices(const Eigen::Affine3d& world_from_voxel, const std::vector<VoxelBox>& cells, const Camera& camera,
                                  double spacing_mm, const std::optional<ClipPlane>& clip) {
  SliceGeometry g;
  if (cells.empty() || !(spacing_mm > 0)) return g;
  const Eigen::Vector3d f = view_direction(camera);
  const Eigen::Matrix3d a = world_from_voxel.linear();
  const Eigen::Vector3d o = world_from_voxel.translation();
  const Eigen::Vector3d n_vox = a.transpose() * f;
  const double s0 = f.dot(camera.centre_mm);
  // Each cell's slice indices; then the slices farthest first, each cut from the cells it crosses.
  struct Span {
    long k_lo, k_hi;
  };
  std::vector<Span> spans(cells.size());
  long k_min = std::numeric_limits<long>::max(), k_max = std::numeric_limits<long>::min();
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const VoxelBox& box = cells[c];
    double s_lo = 1e300, s_hi = -1e300;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d x((i & 1) ? box.hi.x() : box.lo.x(), (i & 2) ? box.hi.y() : box.lo.y(), (i & 4) ? box.hi.z() : box.lo.z());
      const double s = f.dot(world_from_voxel * x);
      s_lo = std::min(s_lo, s);
      s_hi = std::max(s_hi, s);
    }
    // A plane on a face shared by two cells (the presets' views on an even grid put every 16th slice there)
    // must reach both; a depth rounded the other way would drop it from both. The polygon cut decides by
    // the same corner tests for both cells, so their pieces still partition the plane.
    const double tolerance = 1e-6;
    spans[c] = {static_cast<long>(std::ceil((s_lo - s0) / spacing_mm - tolerance)),
                static_cast<long>(std::floor((s_hi - s0) / spacing_mm + tolerance))};
    k_min = std::min(k_min, spans[c].k_lo);
    k_max = std::max(k_max, spans[c].k_hi);
  }
  if (k_min > k_max) return g;
  // Cells bucketed by their farthest slice, so each slice visits only the cells it can cross.
  std::vector<std::vector<std::size_t>> starting(static_cast<std::size_t>(k_max - k_min + 1));
  for (std::size_t c = 0; c < cells.size(); ++c)
    if (spans[c].k_lo <= spans[c].k_hi) starting[static_cast<std::size_t>(spans[c].k_hi - k_min)].push_back(c);
  std::vector<std::size_t> active;
  for (long k = k_max; k >= k_min; --k) {
    const auto& fresh = starting[static_cast<std::size_t>(k - k_min)];
    active.insert(active.end(), fresh.begin(), fresh.end());
    std::erase_if(active, [&](std::size_t c) { return spans[c].k_lo > k; });
    const double s = s0 + static_cast<double>(k) * spacing_mm;
    bool any = false;
    for (std::size_t c : active) {
      auto poly = plane_box_polygon(cells[c], n_vox, s - f.dot(o));
      if (clip && !poly.empty()) poly = clip_polygon(poly, *clip);
      if (poly.size() < 3) continue;
      any = true;
      for (std::size_t i = 1; i + 1 < poly.size(); ++i)
        for (const auto* p : {&poly[0], &poly[i], &poly[i + 1]}) g.triangles.push_back(p->cast<float>());
    }
    g.slice_count += any ? 1 : 0;
  }
  return g;
}

}  // namespace siv::viewer
