// Small volumes with distinctive values and non-trivial geometry for I/O round-trip tests.
#include "support/test_volumes.h"

#include <limits>

namespace siv::test {

Volume make_test_volume(ScalarType type, Size3 size) {
  Volume v;
  v.voxels = make_voxel_array(type, size);
  std::visit(
      [](auto& a) {
        using T = typename std::decay_t<decltype(a.data())>::value_type;
        auto d = a.data();
        for (std::size_t i = 0; i < d.size(); ++i) {
          if constexpr (std::is_floating_point_v<T>)
            d[i] = static_cast<T>((static_cast<double>(i) - 7.25) * 1.3e2 / 3.0);
          else
            d[i] = static_cast<T>(static_cast<std::uint64_t>(i) * 2654435761u);  // spread over the range
        }
        if (d.size() >= 4) {
          d[0] = std::numeric_limits<T>::lowest();
          d[1] = std::numeric_limits<T>::max();
          if constexpr (std::is_floating_point_v<T>) {
            d[2] = std::numeric_limits<T>::quiet_NaN();
            d[3] = std::numeric_limits<T>::denorm_min();
            if (d.size() > 4) d[4] = -std::numeric_limits<T>::infinity();
          }
        }
      },
      v.voxels);
  v.spacing_mm = {0.5, 0.75, 2.5};
  v.direction = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  v.origin_mm = {-12.5, 3.25, 100.0};
  v.unit = "HU";
  return v;
}

Segmentation segment_touching_spheres(const Volume& volume, const TouchingSpheres& shape, const std::string& name_a,
                                      int label_a, const std::string& name_b, int label_b) {
  Segmentation seg = make_segmentation(volume);
  const std::uint16_t a = add_segment(seg, name_a, std::nullopt, label_a), b = add_segment(seg, name_b, std::nullopt, label_b);
  const Eigen::Affine3d world_from_voxel = volume.world_from_voxel();
  const Size3 n = volume.size();
  for (std::int64_t z = 0; z < n.z; ++z)
    for (std::int64_t y = 0; y < n.y; ++y)
      for (std::int64_t x = 0; x < n.x; ++x) {
        const Eigen::Vector3d p = world_from_voxel * Eigen::Vector3d(double(x), double(y), double(z));
        if (is_inside(sphere_a(shape), p)) seg.labels(x, y, z) = a;
        else if (is_inside(sphere_b(shape), p)) seg.labels(x, y, z) = b;
      }
  return seg;
}

std::pair<Volume, Segmentation> two_touching_balls(Size3 size) {
  const TouchingSpheres shape;
  PhantomParams params;
  params.size = size;
  params.edge_width_voxels = 1;
  Volume volume = make_phantom(shape, params);
  Segmentation seg = segment_touching_spheres(volume, shape, "left ball", 1, "right ball", 2);
  return {std::move(volume), std::move(seg)};
}

}  // namespace siv::test
