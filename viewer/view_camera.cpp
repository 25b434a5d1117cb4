// Trackball, zoom and pan on a siv::Camera, and its OpenGL matrices.
#include "view_camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace siv::viewer {

std::array<Eigen::Vector3d, 8> volume_corners_mm(const Volume& volume) {
  return volume_corners_mm(volume.size(), volume.world_from_voxel());
}

std::array<Eigen::Vector3d, 8> volume_corners_mm(const Size3& n, const Eigen::Affine3d& w) {
  std::array<Eigen::Vector3d, 8> c;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d v((i & 1) ? n.x - 0.5 : -0.5, (i & 2) ? n.y - 0.5 : -0.5, (i & 4) ? n.z - 0.5 : -0.5);
    c[static_cast<std::size_t>(i)] = w * v;
  }
  return c;
}

Camera default_view(const Volume& volume, int width_px, int height_px, Projection projection) {
  const auto c = volume_corners_mm(volume);
  Eigen::Vector3d lo = c[0], hi = c[0];
  for (const auto& p : c) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Camera cam = frame_box(lo, hi, view_rotation(ViewPreset::Anterior), projection, width_px, height_px, 0.05);
  keep_eye_outside(cam, volume);
  return cam;
}

void keep_eye_outside(Camera& camera, const Volume& volume) {
  if (camera.projection != Projection::Orthographic) return;
  const auto c = volume_corners_mm(volume);
  const Eigen::Vector3d f = view_direction(camera);
  double nearest = 0;
  for (const auto& p : c) nearest = std::min(nearest, (p - camera.centre_mm).dot(f));
  camera.distance_mm = -nearest + 10;
}

Eigen::Quaterniond trackball(const Camera& camera, const Eigen::Vector2d& from_px, const Eigen::Vector2d& to_px) {
  const double r = 0.45 * std::min(camera.width_px, camera.height_px);
  const auto on_sphere = [&](const Eigen::Vector2d& px) {
    Eigen::Vector3d p((px.x() - 0.5 * camera.width_px) / r, (px.y() - 0.5 * camera.height_px) / r, 0);
    const double d2 = p.x() * p.x() + p.y() * p.y();
    if (d2 <= 1) p.z() = -std::sqrt(1 - d2);  // the sphere's front faces the eye: camera z points away
    else p.head<2>() /= std::sqrt(d2);
    return p;
  };
  return Eigen::Quaterniond::FromTwoVectors(on_sphere(from_px), on_sphere(to_px));
}

void rotate_view(Camera& camera, const Eigen::Quaterniond& rotation_camera) {
  // Camera coordinates of a fixed world point become rotation * c: world_from_camera' = world_from_camera * rotation^-1.
  camera.world_from_camera = (camera.world_from_camera * rotation_camera.conjugate()).normalized();
}

void zoom(Camera& camera, double factor) {
  factor = std::clamp(factor, 0.01, 100.0);
  if (camera.projection == Projection::Orthographic) camera.extent_mm = std::clamp(camera.extent_mm / factor, 1e-3, 1e7);
  else camera.distance_mm = std::clamp(camera.distance_mm / factor, 1e-2, 1e7);
}

void pan(Camera& camera, double dx_px, double dy_px) {
  const Eigen::Matrix3d r = camera.world_from_camera.toRotationMatrix();
  const double s = mm_per_px(camera);
  camera.centre_mm -= r.col(0) * (dx_px * s) + r.col(1) * (dy_px * s);
}

void resize_view(Camera& camera, int width_px, int height_px) {
  width_px = std::max(1, width_px);
  height_px = std::max(1, height_px);
  if (camera.width_px == width_px && camera.height_px == height_px) return;
  // extent_mm and fov_deg measure the height; the shorter side spans (shorter / height) of that.
  const double before = static_cast<double>(std::min(camera.width_px, camera.height_px)) / camera.height_px;
  const double after = static_cast<double>(std::min(width_px, height_px)) / height_px;
  const double height_per_shorter = before / after;
  if (height_per_shorter == 1) {
    // The height is (and was) the shorter side: nothing to rescale.
  } else if (camera.projection == Projection::Orthographic) {
    camera.extent_mm = std::clamp(camera.extent_mm * height_per_shorter, 1e-3, 1e7);
  } else {
    const double t = std::tan(0.5 * camera.fov_deg * std::numbers::pi / 180) * height_per_shorter;
    camera.fov_deg = std::clamp(2 * std::atan(t) * 180 / std::numbers::pi, 1e-3, 169.0);
  }
  camera.width_px = width_px;
  camera.height_px = height_px;
}

void set_projection(Camera& camera, Projection projection) {
  if (camera.projection == projection) return;
  const double t = std::tan(0.5 * camera.fov_deg * std::numbers::pi / 180);
  if (projection == Projection::Perspective) camera.distance_mm = 0.5 * camera.extent_mm / t;
  else camera.extent_mm = 2 * camera.distance_mm * t;
  camera.projection = projection;
}

Eigen::Quaterniond camera_axis_rotation(int axis, double degrees) {
  const Eigen::Vector3d a = axis == 0 ? Eigen::Vector3d::UnitX() : axis == 1 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * std::numbers::pi / 180, a));
}

Eigen::Matrix4d clip_from_world(const Camera& camera, double near_mm, double far_mm) {
  // GL eye coordinates: x right, y up, z towards the viewer = camera (x, -y, -z), origin at the eye.
  const Eigen::Matrix3d r = camera.world_from_camera.toRotationMatrix();
  const Eigen::Vector3d eye = camera.centre_mm - r.col(2) * camera.distance_mm;
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  const Eigen::Matrix3d gl_from_camera = Eigen::Vector3d(1, -1, -1).asDiagonal();
  view.topLeftCorner<3, 3>() = gl_from_camera * r.transpose();
  view.topRightCorner<3, 1>() = -(gl_from_camera * r.transpose() * eye);
  const double aspect = static_cast<double>(camera.width_px) / camera.height_px;
  Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
  const double n = near_mm, f = far_mm;
  if (camera.projection == Projection::Orthographic) {
    const double top = 0.5 * camera.extent_mm, right = top * aspect;
    proj(0, 0) = 1 / right;
    proj(1, 1) = 1 / top;
    proj(2, 2) = -2 / (f - n);
    proj(2, 3) = -(f + n) / (f - n);
    proj(3, 3) = 1;
  } else {
    const double t = 1 / std::tan(0.5 * camera.fov_deg * std::numbers::pi / 180);
    proj(0, 0) = t / aspect;
    proj(1, 1) = t;
    proj(2, 2) = -(f + n) / (f - n);
    proj(2, 3) = -2 * f * n / (f - n);
    proj(3, 2) = -1;
  }
  return proj * view;
}

std::array<double, 2> depth_range(const Camera& camera, const std::array<Eigen::Vector3d, 8>& corners_mm) {
  const Eigen::Vector3d f = view_direction(camera);
  const Eigen::Vector3d eye = camera.centre_mm - f * camera.distance_mm;
  double lo = 1e300, hi = -1e300;
  for (const auto& p : corners_mm) {
    const double d = (p - eye).dot(f);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  const double pad = 0.01 * (hi - lo) + 1;
  lo -= pad;
  hi += pad;
  if (camera.projection == Projection::Perspective) {
    hi = std::max(hi, 1.0);
    lo = std::max(lo, hi * 1e-4);
  }
  return {lo, hi};
}

}  // namespace siv::viewer
