// The viewer's view IS a siv::Camera (camera/camera.h: camera x right, y down, z forward, world LPS mm), so a
// saved session holds exactly what is on screen and `siv render --session` draws that view. This file turns
// mouse motion into camera changes (Chen et al.'s virtual-sphere trackball, thesis 5.2.3; zoom; pan) and the
// camera into OpenGL matrices.
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "camera/camera.h"
#include "volume/volume.h"

namespace siv::viewer {

// The eight corners of the volume's box in world mm: the voxel cells' outer faces, voxel index -0.5 and
// n - 0.5 on every axis.
std::array<Eigen::Vector3d, 8> volume_corners_mm(const Volume& volume);
std::array<Eigen::Vector3d, 8> volume_corners_mm(const Size3& size, const Eigen::Affine3d& world_from_voxel);

// The anterior view framing the volume with a 5 % margin, width_px x height_px.
Camera default_view(const Volume& volume, int width_px, int height_px, Projection projection = Projection::Orthographic);

// Orthographic cameras measure depth from the eye plane `distance_mm` before the centre; keep that plane
// outside the volume (after a pan) so the ray caster starts in front of it. Perspective cameras are unchanged.
void keep_eye_outside(Camera& camera, const Volume& volume);

// Virtual sphere (Chen, Mountford and Sellen 1988): the rotation, in camera coordinates, that carries the
// sphere point under `from_px` to the one under `to_px` (image px, y down). The sphere fills 90 % of the
// shorter side of the view.
Eigen::Quaterniond trackball(const Camera& camera, const Eigen::Vector2d& from_px, const Eigen::Vector2d& to_px);

// Rotates what the camera sees by `rotation_camera` (camera coordinates) about the look-at centre.
void rotate_view(Camera& camera, const Eigen::Quaterniond& rotation_camera);

// Zoom by `factor` (> 1 brings the volume closer): orthographic extent / perspective distance.
void zoom(Camera& camera, double factor);

// Moves the view so the content follows the mouse by (dx, dy) image px.
void pan(Camera& camera, double dx_px, double dy_px);

// Gives the camera a view of width_px x height_px (a window resize, the panels shown or hidden) so the picture
// stays framed: the look-at centre stays the image centre and the scale across the view's shorter side is
// kept (orthographic: the mm it spans; perspective: its field of view), so what filled the shorter side
// still does, whichever side that is now. Resizing back restores the camera. Sizes below 1 count as 1.
void resize_view(Camera& camera, int width_px, int height_px);

// Switches projection keeping the apparent size of the look-at plane: distance = extent / (2 tan(fov/2)).
void set_projection(Camera& camera, Projection projection);

// Rotation about a camera axis (0 = x right, 1 = y down, 2 = z forward), degrees, as rotate_view takes it.
Eigen::Quaterniond camera_axis_rotation(int axis, double degrees);

// OpenGL clip coordinates from world mm for the camera (its width_px x height_px), with depth clipped to
// [near_mm, far_mm] along the view (from the eye, or the eye plane). GL's window y runs up; image y down.
Eigen::Matrix4d clip_from_world(const Camera& camera, double near_mm, double far_mm);

// The near and far depths (mm along the view) that enclose the corners, padded; near > 0 for perspective.
std::array<double, 2> depth_range(const Camera& camera, const std::array<Eigen::Vector3d, 8>& corners_mm);

}  // namespace siv::viewer
