// The viewer's parts without GL: the camera's GL matrices agree with the core camera (so the saved session
// is the view on screen), the trackball, slicing, picking, classification, scripts and undo steps.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "document.h"
#include "empty_space.h"
#include "phantom/phantoms.h"
#include "picking.h"
#include "script.h"
#include "segment/region_grow.h"
#include "slicing.h"
#include "transfer_function.h"
#include "view_camera.h"

using namespace siv;
using namespace siv::viewer;

namespace {

Volume ball_volume() {
  PhantomParams p;
  p.size = {33, 33, 17};
  p.spacing_mm = Eigen::Vector3d(1, 1, 2);
  return make_phantom(Sphere{Eigen::Vector3d::Zero(), 10}, p);
}

}  // namespace

TEST_CASE("The GL matrix puts world points where the core camera does", "[viewer][model]") {
  const Volume v = ball_volume();
  for (Projection proj : {Projection::Orthographic, Projection::Perspective}) {
    Camera c = default_view(v, 320, 200, proj);
    rotate_view(c, camera_axis_rotation(1, 35) * camera_axis_rotation(0, -20));
    pan(c, 12, -7);
    const auto depth = depth_range(c, volume_corners_mm(v));
    const Eigen::Matrix4d m = clip_from_world(c, depth[0], depth[1]);
    for (const auto& p : volume_corners_mm(v)) {
      const Eigen::Vector4d q = m * p.homogeneous();
      const Eigen::Vector3d ndc = q.head<3>() / q.w();
      // GL window px (y up) to image px (y down).
      const double x = (ndc.x() + 1) * 0.5 * c.width_px, y = (1 - ndc.y()) * 0.5 * c.height_px;
      const Eigen::Vector3d want = image_from_world(c, p);
      INFO(to_string(c));
      CHECK(x == Approx(want.x()).margin(1e-6));
      CHECK(y == Approx(want.y()).margin(1e-6));
      CHECK(std::abs(ndc.z()) <= 1.0);
    }
  }
}

TEST_CASE("The trackball carries the point under the mouse along", "[viewer][model]") {
  const Volume v = ball_volume();
  Camera c = default_view(v, 400, 400);
  const Eigen::Vector3d world = c.centre_mm + c.world_from_camera * Eigen::Vector3d(0, 0, -8);  // in front of the centre
  const Eigen::Vector3d before = image_from_world(c, world);
  rotate_view(c, trackball(c, {200, 200}, {230, 200}));
  const Eigen::Vector3d after = image_from_world(c, world);
  CHECK(after.x() > before.x());        // dragging right turns the front to the right
  CHECK(after.y() == Approx(before.y()).margin(1e-9));
  CHECK(c.world_from_camera.norm() == Approx(1));
}

TEST_CASE("View-aligned slices lie in the clipped box, farthest first, a spacing apart", "[viewer][model]") {
  const Volume v = ball_volume();
  Camera c = default_view(v, 200, 200);
  rotate_view(c, camera_axis_rotation(1, 25) * camera_axis_rotation(0, 40));
  const VoxelBox box{Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d(32.5, 32.5, 16.5)};
  const ClipPlane clip{Eigen::Vector3d(1, 0.5, 0), 20};
  const auto g = view_aligned_slices(v.world_from_voxel(), box, c, 1.0, clip);
  REQUIRE(g.slice_count > 20);
  const Eigen::Vector3d f = view_direction(c);
  double last = 1e300;
  for (std::size_t i = 0; i < g.triangles.size(); ++i) {
    const Eigen::Vector3d x = g.triangles[i].cast<double>();
    CHECK((x.array() >= box.lo.array() - 1e-4).all());
    CHECK((x.array() <= box.hi.array() + 1e-4).all());
    CHECK(clip.normal.dot(x) <= clip.d + 1e-4);
    const double s = f.dot(v.world_from_voxel() * x);
    CHECK(s <= last + 1e-3);
    if (i % 3 == 0 && s < last - 1e-3) {
      if (last < 1e299) CHECK(std::abs((last - s) - std::round(last - s)) < 1e-3);  // whole spacings apart
      last = s;
    }
  }
}

TEST_CASE("A pick takes the entry point or the first opaque voxel, on the kept side of the clip plane", "[viewer][model]") {
  const Volume v = ball_volume();
  const Camera c = default_view(v, 400, 400);  // anterior: the ray runs along +y
  PickParams p;
  p.mode = PickMode::EntryPoint;
  const auto entry = pick_voxel(v, c, 200.5, 200.5, p);
  REQUIRE(entry);
  CHECK(entry->voxel == Index3{16, 0, 8});
  p.mode = PickMode::OpacityThreshold;
  p.opacity = [](double value) { return value > 0 ? 1.0 : 0.0; };
  const auto hit = pick_voxel(v, c, 200.5, 200.5, p);
  REQUIRE(hit);
  CHECK(hit->voxel == Index3{16, 6, 8});  // the ball's front: world y = -10 mm
  p.clip = ClipPlane{Eigen::Vector3d(0, -1, 0), -16};  // keeps y >= 16: beyond the ball's centre
  const auto clipped = pick_voxel(v, c, 200.5, 200.5, p);
  REQUIRE(clipped);
  CHECK(clipped->voxel == Index3{16, 16, 8});
  CHECK_FALSE(pick_voxel(v, c, 2, 2, p));  // a corner of the view misses the ball
}

TEST_CASE("Classification presets, tidy points and the opacity correction", "[viewer][model]") {
  TransferFunction tf = make_preset(TfPreset::Bone, -1024, 3071);
  CHECK(opacity(tf, 0) == 0);
  CHECK(opacity(tf, 1500) > 0.2f);
  tf.channels[3][2].x = 2;  // dragged past the end
  tidy(tf, TfChannel::Alpha, 2);
  for (std::size_t i = 1; i < kTfPoints; ++i) CHECK(tf.channels[3][i].x >= tf.channels[3][i - 1].x);
  CHECK(tf.channels[3].back().x == 1);
  const auto one = tf_table(tf, 64, 1), half = tf_table(tf, 64, 0.5);
  for (std::size_t i = 0; i < one.size(); ++i)
    CHECK(1 - one[i][3] == Approx((1 - half[i][3]) * (1 - half[i][3])).margin(1e-5));
  tf.use_power_alpha = true;
  tf.power_exponent = 2;
  CHECK(opacity(tf, tf.lo_value + 0.5 * (tf.hi_value - tf.lo_value)) == Approx(0.25));
}

TEST_CASE("Bad script lines are refused with their line number", "[viewer][model]") {
  CHECK(parse_script("# a comment\nview left\nclick 10 20\n", "s.txt").size() == 2);
  const auto refuses = [](const std::string& text, const std::string& needle) {
    try {
      parse_script(text, "s.txt");
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(needle) != std::string::npos);
      return true;
    }
    return false;
  };
  CHECK(refuses("view left\nfly away\n", "line 2"));
  CHECK(refuses("click 10\n", "takes 2 arguments"));
  CHECK(refuses("click ten 20\n", "expected a number"));
  CHECK(refuses("view sideways\n", "expected a view"));
  CHECK(refuses("clip maybe\n", "on or off"));
  CHECK(refuses("tolerance -3\n", ">= 0"));
  CHECK(refuses("load\n", "missing argument"));
}

TEST_CASE("A grow is one undo step through the core and matches its voxel count", "[viewer][model]") {
  Document doc;
  doc.set_volume(ball_volume());
  GrowOp g;
  g.seed = {16, 16, 8};
  g.tolerance = 100;
  g.segment = "ball";
  g.mode = GrowMode::New;
  doc.apply({g});
  const Region core = grow_region(doc.volume(), grow_params(g, "grow"));
  REQUIRE(doc.segmentation().segments.size() == 1);
  CHECK(segment_voxel_counts(doc.segmentation()).at(doc.segmentation().segments[0].id) == core.voxel_count);
  CHECK(doc.is_modified());
  CHECK(doc.operations().size() == 1);
  REQUIRE(doc.undo());  // the segment and its voxels go together
  CHECK(doc.segmentation().segments.empty());
  CHECK(doc.operations().empty());
  REQUIRE(doc.redo());
  CHECK(segment_voxel_counts(doc.segmentation()).at(doc.segmentation().segments[0].id) == core.voxel_count);
  // A failing step leaves nothing behind.
  GrowOp bad = g;
  bad.segment = "outside";
  bad.seed = {99, 0, 0};
  CHECK_THROWS_AS(doc.apply({bad}), InputError);
  CHECK(doc.segmentation().segments.size() == 1);
  CHECK(doc.operations().size() == 1);
}

TEST_CASE("A resize keeps the picture centred and its scale across the shorter side", "[viewer][model]") {
  const Volume v = ball_volume();
  for (Projection proj : {Projection::Orthographic, Projection::Perspective}) {
    Camera c = default_view(v, 400, 300, proj);
    rotate_view(c, camera_axis_rotation(1, 30));
    pan(c, 20, -10);
    const Camera start = c;
    // The volume's horizontal spread in px, as a share of the view's shorter side, and where the look-at
    // centre lands.
    const auto spread = [&](const Camera& cam) {
      double lo = 1e300, hi = -1e300;
      for (const auto& p : volume_corners_mm(v)) {
        const double x = image_from_world(cam, p).x();
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
      return (hi - lo) / std::min(cam.width_px, cam.height_px);
    };
    const double share = spread(c);
    INFO((proj == Projection::Orthographic ? "orthographic" : "perspective"));
    // Narrower than tall: the width is now the shorter side and the volume keeps its share of it, so a
    // volume that fitted across the height still fits across the width.
    resize_view(c, 200, 300);
    CHECK(c.width_px == 200);
    CHECK(c.height_px == 300);
    CHECK(spread(c) == Approx(share).epsilon(1e-9));
    const Eigen::Vector3d centre = image_from_world(c, c.centre_mm);
    CHECK(centre.x() == Approx(100).margin(1e-9));
    CHECK(centre.y() == Approx(150).margin(1e-9));
    // Wider only: the height stays the shorter side, so px per mm do not change.
    Camera wide = start;
    resize_view(wide, 800, 300);
    CHECK(spread(wide) * 300 == Approx(share * 300).epsilon(1e-9));
    CHECK(wide.extent_mm == start.extent_mm);
    CHECK(wide.fov_deg == start.fov_deg);
    // Back to the start size restores the camera.
    resize_view(c, 400, 300);
    CHECK(c.extent_mm == Approx(start.extent_mm).epsilon(1e-12));
    CHECK(c.fov_deg == Approx(start.fov_deg).epsilon(1e-12));
    CHECK(spread(c) == Approx(share).epsilon(1e-9));
    // A degenerate size is clamped, not stored.
    resize_view(c, 0, -5);
    CHECK(c.width_px == 1);
    CHECK(c.height_px == 1);
  }
}

TEST_CASE("Slices cut from cells cover the one box's slices exactly, also where slices lie on cell faces", "[viewer][model]") {
  // 32 x 32 x 16 voxels: the centre lies on a voxel face, so the anterior view's slices, 1 mm apart from it,
  // all lie on voxel faces and every 8th on a face between cells.
  PhantomParams pp;
  pp.size = {32, 32, 16};
  pp.spacing_mm = Eigen::Vector3d(0.9570312, 0.9570312, 1.5);  // the sample CT's
  Volume v = make_phantom(Sphere{Eigen::Vector3d::Zero(), 10}, pp);
  // Rows stored back to front, as the sample CT's: the depths of faces then round differently from the
  // slices' (the bug this guards against dropped such slices from both cells beside the face).
  v.direction = Eigen::Vector3d(1, -1, 1).asDiagonal();
  v.origin_mm = Eigen::Vector3d(0, 31 * 0.9570312, 0);
  const BrickRanges bricks = brick_ranges(v);
  const std::vector<float> everything(64, 1.0f);
  const auto cells = visible_cells(bricks, v.size(), everything, -2000, 2000, 1);
  REQUIRE(cells.size() == 4 * 4 * 2);
  const VoxelBox whole{Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d(31.5, 31.5, 15.5)};
  for (int view = 0; view < 2; ++view) {
    Camera c = default_view(v, 200, 200);
    if (view == 1) rotate_view(c, camera_axis_rotation(1, 33) * camera_axis_rotation(0, -21));
    const std::optional<ClipPlane> clip = view == 1 ? std::optional<ClipPlane>(ClipPlane{Eigen::Vector3d(1, 0.3, 0.2), 18}) : std::nullopt;
    const Eigen::Vector3d f = view_direction(c);
    // The area of each slice (world mm^2), keyed by its depth in spacings from the look-at centre.
    const auto areas = [&, spacing = v.spacing_mm.minCoeff()](const SliceGeometry& g) {
      std::map<long, double> a;
      for (std::size_t i = 0; i < g.triangles.size(); i += 3) {
        const Eigen::Vector3d p0 = v.world_from_voxel() * g.triangles[i].cast<double>();
        const Eigen::Vector3d p1 = v.world_from_voxel() * g.triangles[i + 1].cast<double>();
        const Eigen::Vector3d p2 = v.world_from_voxel() * g.triangles[i + 2].cast<double>();
        a[std::lround((f.dot(p0) - f.dot(c.centre_mm)) / spacing)] += 0.5 * (p1 - p0).cross(p2 - p0).norm();
      }
      return a;
    };
    const double spacing = v.spacing_mm.minCoeff();
    const auto from_box = areas(view_aligned_slices(v.world_from_voxel(), whole, c, spacing, clip));
    const auto from_cells = areas(view_aligned_slices(v.world_from_voxel(), cells, c, spacing, clip));
    INFO("view " << view);
    REQUIRE(from_box.size() > 20);
    CHECK(from_cells.size() >= from_box.size() - 2);
    // A slice on the volume's own outer face has no thickness and samples the texture's clamped edge: which
    // pieces of it are drawn is a matter of rounding, for the one box as for the cells.
    double s_lo = 1e300, s_hi = -1e300;
    for (const auto& p : volume_corners_mm(v)) {
      s_lo = std::min(s_lo, f.dot(p - c.centre_mm) / spacing);
      s_hi = std::max(s_hi, f.dot(p - c.centre_mm) / spacing);
    }
    for (const auto& [k, area] : from_box) {
      if (std::abs(static_cast<double>(k) - s_lo) < 1e-6 || std::abs(static_cast<double>(k) - s_hi) < 1e-6) continue;
      INFO("slice " << k << " spacings deep");
      CHECK(from_cells.count(k) == 1);
      if (from_cells.count(k)) CHECK(from_cells.at(k) == Approx(area).epsilon(1e-4));
    }
  }
}

TEST_CASE("Visible cells keep every cell that can sample a visible voxel and drop the air", "[viewer][model]") {
  const Volume v = ball_volume();  // 33 x 33 x 17, a 10 mm ball of 1000 in -1000
  const BrickRanges bricks = brick_ranges(v);
  std::vector<float> above_zero(256, 0.0f);  // over -1000..1000: visible from 0 up
  for (std::size_t i = 128; i < above_zero.size(); ++i) above_zero[i] = 1.0f;
  const auto cells = visible_cells(bricks, v.size(), above_zero, -1000, 1000, 1);
  CHECK(cells.size() < 5 * 5 * 3);  // the corner cells hold only air
  CHECK(!cells.empty());
  const Size3 n = v.size();
  for (std::int64_t z = 0; z < n.z; ++z)
    for (std::int64_t y = 0; y < n.y; ++y)
      for (std::int64_t x = 0; x < n.x; ++x) {
        if (v.value(x, y, z) <= 0) continue;
        // Trilinear samples up to one voxel away read this voxel: every cell within reach must be kept.
        for (const Eigen::Vector3d& d : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(-1, -1, -1)}) {
          const Eigen::Vector3d p = Eigen::Vector3d(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)) + 0.99 * d;
          const bool kept = std::any_of(cells.begin(), cells.end(),
                                        [&](const VoxelBox& b) { return (p.array() >= b.lo.array()).all() && (p.array() <= b.hi.array()).all(); });
          if (!kept) FAIL_CHECK("voxel (" << x << ", " << y << ", " << z << ") + " << d.transpose() << " lies in a dropped cell");
        }
      }
  // Labelled voxels' bounds keep their cells too.
  const VoxelBox corner{Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d::Constant(1.5)};
  const auto with_labels = visible_cells(bricks, v.size(), above_zero, -1000, 1000, 1, corner);
  CHECK(with_labels.size() == cells.size() + 1);
}

TEST_CASE("Shading texels hold the value and the world-space gradient of anisotropic voxels", "[viewer][model]") {
  // A soft-edged ball on 1 x 1 x 2 mm voxels: on its surface the gradient points to the centre (the
  // inside is denser). A voxel-space gradient would tilt it towards z by up to 18 degrees.
  PhantomParams pp;
  pp.size = {41, 41, 21};
  pp.spacing_mm = Eigen::Vector3d(1, 1, 2);
  pp.edge_width_voxels = 3;
  const Volume v = make_phantom(Sphere{Eigen::Vector3d::Zero(), 14}, pp);
  const ValueRange range = value_range(v);
  const auto texels = shading_texels(v, range);
  REQUIRE(texels.size() == 4 * static_cast<std::size_t>(v.size().count()));
  const Size3 n = v.size();
  double worst = 1, sum = 0;
  int count = 0;
  for (std::int64_t z = 1; z + 1 < n.z; ++z)
    for (std::int64_t y = 1; y + 1 < n.y; ++y)
      for (std::int64_t x = 1; x + 1 < n.x; ++x) {
        const std::size_t k = 4 * static_cast<std::size_t>(x + n.x * (y + n.y * z));
        const double value = v.value(x, y, z);
        CHECK(std::abs(texels[k + 3] - (value - range.min) / (range.max - range.min) * 255) <= 0.51);
        const Eigen::Vector3d p = v.world_from_voxel() * Eigen::Vector3d(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z));
        if (std::abs(p.norm() - 14) > 1) continue;  // on the surface
        const Eigen::Vector3d g(texels[k] / 127.5 - 1, texels[k + 1] / 127.5 - 1, texels[k + 2] / 127.5 - 1);
        CHECK(g.norm() > 0.9);  // a strong edge is a unit vector
        const double d = g.normalized().dot(-p.normalized());
        worst = std::min(worst, d);
        sum += d;
        ++count;
      }
  REQUIRE(count > 500);
  INFO("mean cos " << sum / count << ", worst " << worst);
  CHECK(sum / count > 0.995);
  CHECK(worst > 0.97);
  // Deep inside and far outside the values are flat: a short vector (no direction to shade by).
  const std::size_t centre = 4 * static_cast<std::size_t>(20 + n.x * (20 + n.y * 10));
  CHECK(std::abs(texels[centre] - 127.5) <= 1);
  CHECK(std::abs(texels[centre + 1] - 127.5) <= 1);
  CHECK(std::abs(texels[centre + 2] - 127.5) <= 1);
}
