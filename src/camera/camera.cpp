// The camera: rays per pixel, projection of world points, the named patient views, framing a box, and the
// camera's JSON form.
#include "camera/camera.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/checks.h"
#include "core/error.h"
#include "io/file_io.h"
#include "io/json_reader.h"

namespace siv {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

struct Frame {
  Eigen::Vector3d right, down, forward, eye;
};

Frame frame_of(const Camera& c) {
  const Eigen::Matrix3d r = c.world_from_camera.toRotationMatrix();
  Frame f{r.col(0), r.col(1), r.col(2), {}};
  f.eye = c.centre_mm - f.forward * c.distance_mm;
  return f;
}

// Perspective: the focal length in px (image centre to the image plane).
double focal_px(const Camera& c) { return 0.5 * c.height_px / std::tan(0.5 * c.fov_deg * kDegree); }

const char* projection_name(Projection p) { return p == Projection::Orthographic ? "orthographic" : "perspective"; }

}  // namespace

Ray camera_ray(const Camera& camera, double x_px, double y_px) {
  const Frame f = frame_of(camera);
  const double u = x_px - 0.5 * camera.width_px, v = y_px - 0.5 * camera.height_px;
  if (camera.projection == Projection::Orthographic) {
    const double s = camera.extent_mm / camera.height_px;
    return {f.eye + f.right * (u * s) + f.down * (v * s), f.forward};
  }
  const double fp = focal_px(camera);
  return {f.eye, (f.forward + f.right * (u / fp) + f.down * (v / fp)).normalized()};
}

Eigen::Vector3d image_from_world(const Camera& camera, const Eigen::Vector3d& p_mm) {
  const Frame f = frame_of(camera);
  const Eigen::Vector3d q = p_mm - f.eye;
  const double along = q.dot(f.forward);
  if (camera.projection == Projection::Orthographic) {
    const double s = camera.extent_mm / camera.height_px;
    return {q.dot(f.right) / s + 0.5 * camera.width_px, q.dot(f.down) / s + 0.5 * camera.height_px, along};
  }
  const double fp = focal_px(camera);
  const double z = along > 0 ? along : 1e-300;  // behind the eye: the image position is meaningless
  return {fp * q.dot(f.right) / z + 0.5 * camera.width_px, fp * q.dot(f.down) / z + 0.5 * camera.height_px,
          along > 0 ? q.norm() : along};
}

Eigen::Vector3d view_direction(const Camera& camera) { return camera.world_from_camera.toRotationMatrix().col(2); }

double mm_per_px(const Camera& camera) {
  if (camera.projection == Projection::Orthographic) return camera.extent_mm / camera.height_px;
  return camera.distance_mm / focal_px(camera);
}

// ---------------------------------------------------------------------------------------------------------
// Named views

namespace {
struct ViewRow {
  ViewPreset view;
  const char* name;
  Eigen::Vector3d right, down, forward;  // world LPS
};
const std::array<ViewRow, 6>& view_table() {
  static const std::array<ViewRow, 6> rows{{
      {ViewPreset::Anterior, "anterior", {1, 0, 0}, {0, 0, -1}, {0, 1, 0}},
      {ViewPreset::Posterior, "posterior", {-1, 0, 0}, {0, 0, -1}, {0, -1, 0}},
      {ViewPreset::Left, "left", {0, 1, 0}, {0, 0, -1}, {-1, 0, 0}},
      {ViewPreset::Right, "right", {0, -1, 0}, {0, 0, -1}, {1, 0, 0}},
      {ViewPreset::Superior, "superior", {-1, 0, 0}, {0, 1, 0}, {0, 0, -1}},
      {ViewPreset::Inferior, "inferior", {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
  }};
  return rows;
}
}  // namespace

std::string_view view_name(ViewPreset view) {
  for (const ViewRow& r : view_table())
    if (r.view == view) return r.name;
  return "?";
}

std::optional<ViewPreset> view_from_name(std::string_view name) {
  for (const ViewRow& r : view_table())
    if (name == r.name) return r.view;
  return std::nullopt;
}

const std::vector<ViewPreset>& all_views() {
  static const std::vector<ViewPreset> views = [] {
    std::vector<ViewPreset> v;
    for (const ViewRow& r : view_table()) v.push_back(r.view);
    return v;
  }();
  return views;
}

Eigen::Quaterniond view_rotation(ViewPreset view) {
  for (const ViewRow& r : view_table()) {
    if (r.view != view) continue;
    Eigen::Matrix3d m;
    m << r.right, r.down, r.forward;
    return Eigen::Quaterniond(m).normalized();
  }
  return Eigen::Quaterniond::Identity();
}

// ---------------------------------------------------------------------------------------------------------
// Framing

Camera frame_box(const Eigen::Vector3d& lo_mm, const Eigen::Vector3d& hi_mm, const Eigen::Quaterniond& world_from_camera,
                 Projection projection, int width_px, int height_px, double margin, double fov_deg) {
  Camera c;
  c.projection = projection;
  c.world_from_camera = world_from_camera.normalized();
  c.centre_mm = 0.5 * (lo_mm + hi_mm);
  c.width_px = width_px;
  c.height_px = height_px;
  c.fov_deg = fov_deg;
  const Frame f = frame_of(c);
  // The box's half extents across the image (right, down).
  double half_right = 0, half_down = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p((corner & 1) ? hi_mm.x() : lo_mm.x(), (corner & 2) ? hi_mm.y() : lo_mm.y(),
                            (corner & 4) ? hi_mm.z() : lo_mm.z());
    half_right = std::max(half_right, std::abs((p - c.centre_mm).dot(f.right)));
    half_down = std::max(half_down, std::abs((p - c.centre_mm).dot(f.down)));
  }
  const double aspect = static_cast<double>(width_px) / height_px;
  const double half_height = std::max({half_down, half_right / aspect, 1e-3}) * (1 + 2 * margin);
  c.extent_mm = 2 * half_height;
  const double radius = std::max(0.5 * (hi_mm - lo_mm).norm(), 1e-3);
  if (projection == Projection::Orthographic) {
    c.distance_mm = radius + 10;
  } else {
    // Back off until the bounding sphere fits the narrower field of view.
    const double half_fov_v = 0.5 * fov_deg * kDegree;
    const double half_fov_h = std::atan(std::tan(half_fov_v) * aspect);
    c.distance_mm = radius * (1 + 2 * margin) / std::sin(std::min(half_fov_v, half_fov_h));
  }
  return c;
}

// ---------------------------------------------------------------------------------------------------------
// Checks and JSON

void check_camera(const Camera& c, const std::filesystem::path& file, const std::string& where) {
  const auto& q = c.world_from_camera;
  const std::array<double, 4> wxyz{q.w(), q.x(), q.y(), q.z()};
  for (std::size_t i = 0; i < 4; ++i) require_in(wxyz[i], -1 - 1e-6, 1 + 1e-6, file, where + ".rotation_wxyz[" + std::to_string(i) + "]");
  if (std::abs(q.norm() - 1) > 1e-6)
    throw InputError(file, where + ".rotation_wxyz", "must be a unit quaternion, its length is " + std::to_string(q.norm()));
  for (int i = 0; i < 3; ++i) require_in(c.centre_mm[i], -1e7, 1e7, file, where + ".centre_mm[" + std::to_string(i) + "]");
  require_above(c.extent_mm, 0, 1e7, file, where + ".extent_mm");
  require_above(c.fov_deg, 0, 170, file, where + ".fov_deg");
  if (c.fov_deg >= 170) throw InputError(file, where + ".fov_deg", "must be less than 170 degrees");
  require_above(c.distance_mm, 0, 1e7, file, where + ".distance_mm");
  require_int_in(c.width_px, 1, 16384, file, where + ".width_px");
  require_int_in(c.height_px, 1, 16384, file, where + ".height_px");
}

nlohmann::json camera_to_json(const Camera& c) {
  nlohmann::ordered_json j;
  j["projection"] = projection_name(c.projection);
  const auto& q = c.world_from_camera;
  j["rotation_wxyz"] = {q.w(), q.x(), q.y(), q.z()};
  j["centre_mm"] = {c.centre_mm.x(), c.centre_mm.y(), c.centre_mm.z()};
  j["extent_mm"] = c.extent_mm;
  j["fov_deg"] = c.fov_deg;
  j["distance_mm"] = c.distance_mm;
  j["width_px"] = c.width_px;
  j["height_px"] = c.height_px;
  return nlohmann::json(j);
}

Camera camera_from_json(const nlohmann::json& json, const std::filesystem::path& file, const std::string& where) {
  const JsonReader r{file};
  r.expect_object(json, where);
  r.only_keys(json, where,
              {"projection", "rotation_wxyz", "view", "centre_mm", "extent_mm", "fov_deg", "distance_mm", "width_px", "height_px"});
  Camera c;
  const auto key = [&](const char* k) { return JsonReader::join(where, k); };
  if (const auto* v = r.optional(json, "projection")) {
    const std::string p = r.string(*v, key("projection"));
    if (p == "orthographic") c.projection = Projection::Orthographic;
    else if (p == "perspective") c.projection = Projection::Perspective;
    else r.fail(key("projection"), "must be \"orthographic\" or \"perspective\", found \"" + p + "\"");
  }
  const auto* rotation = r.optional(json, "rotation_wxyz");
  const auto* view = r.optional(json, "view");
  if (rotation && view) r.fail(key("view"), "give \"view\" or \"rotation_wxyz\", not both");
  if (rotation) {
    const auto q = r.numbers<4>(*rotation, key("rotation_wxyz"));
    c.world_from_camera = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    const double n = c.world_from_camera.norm();
    if (std::abs(n - 1) > 1e-6)
      r.fail(key("rotation_wxyz"), "must be a unit quaternion (w, x, y, z), its length is " + std::to_string(n));
    c.world_from_camera.normalize();
  }
  if (view) {
    const std::string name = r.string(*view, key("view"));
    const auto preset = view_from_name(name);
    if (!preset)
      r.fail(key("view"), "unknown view \"" + name + "\" (SIV knows anterior, posterior, left, right, superior, inferior)");
    c.world_from_camera = view_rotation(*preset);
  }
  if (const auto* v = r.optional(json, "centre_mm")) {
    const auto p = r.numbers<3>(*v, key("centre_mm"));
    c.centre_mm = {p[0], p[1], p[2]};
  }
  if (const auto* v = r.optional(json, "extent_mm")) c.extent_mm = r.number(*v, key("extent_mm"));
  if (const auto* v = r.optional(json, "fov_deg")) c.fov_deg = r.number(*v, key("fov_deg"));
  if (const auto* v = r.optional(json, "distance_mm")) c.distance_mm = r.number(*v, key("distance_mm"));
  if (const auto* v = r.optional(json, "width_px")) c.width_px = static_cast<int>(r.integer(*v, key("width_px"), 1, 16384));
  if (const auto* v = r.optional(json, "height_px")) c.height_px = static_cast<int>(r.integer(*v, key("height_px"), 1, 16384));
  check_camera(c, file, where);
  return c;
}

Camera read_camera(const std::filesystem::path& path) {
  return camera_from_json(parse_json_strict(read_text_file(path, max_json_bytes(), "JSON"), path), path, "camera");
}

void write_camera(const Camera& camera, const std::filesystem::path& path) {
  check_camera(camera, path);
  const std::string text = nlohmann::ordered_json(camera_to_json(camera)).dump(2) + "\n";
  write_file_atomic(path, std::as_bytes(std::span(text)));
}

std::string to_string(const Camera& c) {
  std::ostringstream out;
  out.precision(6);
  const auto& q = c.world_from_camera;
  out << projection_name(c.projection) << " camera " << c.width_px << " x " << c.height_px << " px, centre ("
      << c.centre_mm.x() << ", " << c.centre_mm.y() << ", " << c.centre_mm.z() << ") mm, ";
  if (c.projection == Projection::Orthographic) out << "extent " << c.extent_mm << " mm";
  else out << "fov " << c.fov_deg << " deg";
  out << ", distance " << c.distance_mm << " mm, rotation wxyz (" << q.w() << ", " << q.x() << ", " << q.y() << ", "
      << q.z() << ")";
  return out.str();
}

}  // namespace siv
