// The camera that casts the G-buffers (thesis 6.1; perspective is its future work, 8.1): a view rotation, a
// look-at centre in world mm, an extent (orthographic) or field of view (perspective), and the G-buffer size.
// Saved in and read from the session JSON so the viewer and the command line share it.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace siv {

enum class Projection { Orthographic, Perspective };

// Camera space: x to the image's right, y down the image, z forward (the view direction); right-handed.
// Image px: x right, y down, pixel (i, j) covers [i, i + 1) x [j, j + 1), the image centre at (width/2, height/2).
struct Camera {
  Projection projection = Projection::Orthographic;
  Eigen::Quaterniond world_from_camera = Eigen::Quaterniond::Identity();  // unit; rotates camera axes to world
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();  // look-at point, world LPS mm (the image centre's ray)
  double extent_mm = 200;    // orthographic: the view's height in mm (its width follows the pixel aspect); > 0
  double fov_deg = 30;       // perspective: the full vertical field of view, degrees; in (0, 170)
  double distance_mm = 500;  // the eye's distance in front of the centre, mm; > 0. Perspective: where the
                             // rays start; orthographic: the plane depth is measured from
  int width_px = 512, height_px = 512;  // G-buffer size; 1..16384 each
  friend bool operator==(const Camera&, const Camera&) = default;
};

// One ray per pixel: origin on the eye (perspective) or the eye plane (orthographic), unit direction.
struct Ray {
  Eigen::Vector3d origin_mm, direction;
};

// The ray through image point (x, y) in image px (a pixel's centre is at +0.5). Depth along it is mm from
// its origin, so depth_mm = distance from the eye (plane).
Ray camera_ray(const Camera& camera, double x_px, double y_px);

// Where a world point lands in the image (px) and its depth (mm from the eye, or eye plane for orthographic,
// measured along the ray through it). For perspective, points behind the eye give depth <= 0.
Eigen::Vector3d image_from_world(const Camera& camera, const Eigen::Vector3d& p_mm);  // (x_px, y_px, depth_mm)

// The unit view direction in world space (camera z). Orthographic: every ray's direction.
Eigen::Vector3d view_direction(const Camera& camera);

// mm in the world per image px at the look-at centre's depth (orthographic: everywhere).
double mm_per_px(const Camera& camera);

// Named views of a patient in LPS world (x to the patient's left, y posterior, z superior), as an
// illustrator draws them: anterior (face on, patient's left on the image's right, head up), posterior,
// left and right lateral (nose to the image's left / right), superior (from above, face at the top),
// inferior (from below, face at the top, patient's left on the right as in radiology).
enum class ViewPreset { Anterior, Posterior, Left, Right, Superior, Inferior };
std::string_view view_name(ViewPreset view);
std::optional<ViewPreset> view_from_name(std::string_view name);  // "anterior", ... (lower case)
const std::vector<ViewPreset>& all_views();
Eigen::Quaterniond view_rotation(ViewPreset view);  // world_from_camera of the view

// A camera looking along `world_from_camera` that frames the world-space box [lo, hi] (mm) with `margin`
// (fraction of the extent added on each side, >= 0): centre at the box centre, extent so the projected box
// fits width_px x height_px, distance well outside the box. Perspective uses fov_deg and backs off to fit.
Camera frame_box(const Eigen::Vector3d& lo_mm, const Eigen::Vector3d& hi_mm, const Eigen::Quaterniond& world_from_camera,
                 Projection projection, int width_px, int height_px, double margin = 0.05, double fov_deg = 30);

// Throws InputError naming `file` and `where` + the field ("camera.extent_mm") for a value out of range or
// not finite, or a rotation that is not a unit quaternion (within 1e-6).
void check_camera(const Camera& camera, const std::filesystem::path& file = {}, const std::string& where = "camera");

// JSON: {"projection": "orthographic"|"perspective", "rotation_wxyz": [w, x, y, z], "centre_mm": [x, y, z],
// "extent_mm": e, "fov_deg": f, "distance_mm": d, "width_px": w, "height_px": h}. Reading also accepts
// "view": "anterior" in place of "rotation_wxyz". Unknown keys, wrong types and bad values are InputErrors
// naming `file` and the key path (where + ".extent_mm"). Missing keys take the defaults above; a rotation
// within 1e-6 of unit length is renormalised.
nlohmann::json camera_to_json(const Camera& camera);
Camera camera_from_json(const nlohmann::json& json, const std::filesystem::path& file = {},
                        const std::string& where = "camera");
Camera read_camera(const std::filesystem::path& path);  // a file holding one camera object
void write_camera(const Camera& camera, const std::filesystem::path& path);  // atomic

std::string to_string(const Camera& camera);  // one line

}  // namespace siv
