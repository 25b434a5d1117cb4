// The camera: named views are the patient views an illustrator expects, rays and projection invert each
// other, framing keeps the box inside the image, and the JSON form is strict and round-trips.
#include "camera/camera.h"

#include <catch2/catch.hpp>
#include <fstream>

#include "core/error.h"
#include "support/test_paths.h"

using namespace siv;

namespace {

Eigen::Matrix3d axes(ViewPreset v) { return view_rotation(v).toRotationMatrix(); }

Camera some_camera(Projection p) {
  Camera c;
  c.projection = p;
  c.world_from_camera = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  c.centre_mm = {10, -20, 30};
  c.extent_mm = 150;
  c.fov_deg = 35;
  c.distance_mm = 400;
  c.width_px = 320;
  c.height_px = 240;
  return c;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("Named views look along the patient's axes with the head up", "[camera]") {
  const Eigen::Vector3d left(1, 0, 0), posterior(0, 1, 0), superior(0, 0, 1);
  // Columns: image right, image down, view direction.
  CHECK(axes(ViewPreset::Anterior).col(2).isApprox(posterior));   // looking from the front toward the back
  CHECK(axes(ViewPreset::Anterior).col(0).isApprox(left));        // the patient's left on the image's right
  CHECK(axes(ViewPreset::Anterior).col(1).isApprox(-superior));   // head up
  CHECK(axes(ViewPreset::Posterior).col(2).isApprox(-posterior));
  CHECK(axes(ViewPreset::Posterior).col(0).isApprox(-left));
  CHECK(axes(ViewPreset::Left).col(2).isApprox(-left));           // from the patient's left
  CHECK(axes(ViewPreset::Left).col(0).isApprox(posterior));       // nose to the image's left
  CHECK(axes(ViewPreset::Right).col(0).isApprox(-posterior));     // nose to the image's right
  CHECK(axes(ViewPreset::Superior).col(2).isApprox(-superior));
  CHECK(axes(ViewPreset::Superior).col(1).isApprox(posterior));   // face at the top
  CHECK(axes(ViewPreset::Inferior).col(2).isApprox(superior));
  CHECK(axes(ViewPreset::Inferior).col(0).isApprox(left));        // radiological: patient's left on the right
  for (ViewPreset v : all_views()) {
    const Eigen::Matrix3d m = axes(v);
    CHECK((m.transpose() * m).isIdentity(1e-12));
    CHECK(m.determinant() == Approx(1.0));
    CHECK(view_from_name(view_name(v)) == v);
  }
  CHECK(!view_from_name("frontal"));
}

TEST_CASE("Rays and image_from_world invert each other", "[camera]") {
  for (Projection p : {Projection::Orthographic, Projection::Perspective}) {
    const Camera c = some_camera(p);
    for (const auto& [x, y, t] : {std::tuple{0.5, 0.5, 100.0}, {160.0, 120.0, 400.0}, {319.5, 17.25, 650.0}}) {
      const Ray r = camera_ray(c, x, y);
      CHECK(r.direction.norm() == Approx(1.0));
      const Eigen::Vector3d back = image_from_world(c, r.origin_mm + t * r.direction);
      CHECK(back.x() == Approx(x).margin(1e-7));
      CHECK(back.y() == Approx(y).margin(1e-7));
      CHECK(back.z() == Approx(t).margin(1e-7));
    }
    // The image centre's ray passes through the look-at centre at the eye distance.
    const Ray centre = camera_ray(c, 160, 120);
    CHECK((centre.origin_mm + c.distance_mm * centre.direction - c.centre_mm).norm() < 1e-9);
  }
}

TEST_CASE("Orthographic rays are parallel and one pixel is extent / height mm apart", "[camera]") {
  const Camera c = some_camera(Projection::Orthographic);
  const Ray a = camera_ray(c, 10.5, 10.5), b = camera_ray(c, 11.5, 10.5), d = camera_ray(c, 10.5, 11.5);
  CHECK(a.direction.isApprox(b.direction));
  CHECK((b.origin_mm - a.origin_mm).norm() == Approx(c.extent_mm / c.height_px));
  CHECK((d.origin_mm - a.origin_mm).norm() == Approx(mm_per_px(c)));
  CHECK((b.origin_mm - a.origin_mm).dot(a.direction) == Approx(0).margin(1e-12));
}

TEST_CASE("frame_box keeps every corner of the box inside the image, with the margin", "[camera]") {
  const Eigen::Vector3d lo(-40, -60, -20), hi(50, 70, 90);
  for (Projection p : {Projection::Orthographic, Projection::Perspective})
    for (ViewPreset v : all_views()) {
      const Camera c = frame_box(lo, hi, view_rotation(v), p, 400, 300, 0.05);
      check_camera(c);
      double min_margin = 1e9;
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d corner((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
        const Eigen::Vector3d q = image_from_world(c, corner);
        CHECK(q.z() > 0);  // in front of the eye
        min_margin = std::min({min_margin, q.x(), q.y(), 400 - q.x(), 300 - q.y()});
      }
      CHECK(min_margin >= 0);
      if (p == Projection::Orthographic) CHECK(min_margin < 0.2 * 300);  // framed, not lost in the middle
    }
}

TEST_CASE("Camera JSON round-trips and accepts a named view", "[camera]") {
  for (Projection p : {Projection::Orthographic, Projection::Perspective}) {
    const Camera c = some_camera(p);
    const Camera back = camera_from_json(camera_to_json(c));
    CHECK(back.projection == c.projection);
    CHECK(back.world_from_camera.coeffs().isApprox(c.world_from_camera.coeffs(), 1e-15));
    CHECK(back.centre_mm == c.centre_mm);
    CHECK(back.extent_mm == c.extent_mm);
    CHECK(back.width_px == c.width_px);
  }
  const Camera named = camera_from_json(nlohmann::json::parse(R"({"view": "left", "width_px": 64})"));
  CHECK(named.world_from_camera.toRotationMatrix().isApprox(axes(ViewPreset::Left)));
  CHECK(named.width_px == 64);
  CHECK(named.height_px == Camera{}.height_px);

  const auto dir = test::scratch_dir("camera_file");
  write_camera(some_camera(Projection::Perspective), dir / "cam.json");
  CHECK(read_camera(dir / "cam.json").fov_deg == 35);
  CHECK(test::list_dir(dir) == std::vector<std::string>{"cam.json"});
}

TEST_CASE("Camera JSON errors name the file and the key", "[camera]") {
  const auto parse = [](const char* text) {
    return [text] { camera_from_json(nlohmann::json::parse(text), "cam.json", "camera"); };
  };
  CHECK_THAT(error_of(parse(R"({"zoom": 2})")), Catch::Contains("cam.json: camera.zoom: unknown key"));
  CHECK_THAT(error_of(parse(R"({"rotation_wxyz": [1, 1, 0, 0]})")), Catch::Contains("camera.rotation_wxyz: must be a unit quaternion"));
  CHECK_THAT(error_of(parse(R"({"rotation_wxyz": [1, 0, 0]})")), Catch::Contains("camera.rotation_wxyz: must hold 4 numbers"));
  CHECK_THAT(error_of(parse(R"({"width_px": 0})")), Catch::Contains("camera.width_px"));
  CHECK_THAT(error_of(parse(R"({"height_px": 1.5})")), Catch::Contains("camera.height_px: must be an integer"));
  CHECK_THAT(error_of(parse(R"({"fov_deg": 175})")), Catch::Contains("camera.fov_deg"));
  CHECK_THAT(error_of(parse(R"({"extent_mm": -1})")), Catch::Contains("camera.extent_mm"));
  CHECK_THAT(error_of(parse(R"({"centre_mm": [0, "a", 0]})")), Catch::Contains("camera.centre_mm[1]: must be a number"));
  CHECK_THAT(error_of(parse(R"({"projection": "fisheye"})")), Catch::Contains("camera.projection"));
  CHECK_THAT(error_of(parse(R"({"view": "frontal"})")), Catch::Contains("camera.view: unknown view"));
  CHECK_THAT(error_of(parse(R"({"view": "left", "rotation_wxyz": [1, 0, 0, 0]})")), Catch::Contains("not both"));
  CHECK_THAT(error_of(parse(R"([1, 2])")), Catch::Contains("camera: must be an object"));

  const auto dir = test::scratch_dir("camera_bad_file");
  std::ofstream(dir / "bad.json") << R"({"width_px": 10, "width_px": 20})";
  CHECK_THAT(error_of([&] { read_camera(dir / "bad.json"); }), Catch::Contains("width_px: key repeated"));
  std::ofstream(dir / "huge.json") << R"({"extent_mm": 1e999})";
  CHECK_THAT(error_of([&] { read_camera(dir / "huge.json"); }), Catch::Contains("huge.json: extent_mm: must be a finite number"));
}
