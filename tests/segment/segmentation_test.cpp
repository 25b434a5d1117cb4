// Segments and interest labels: the segment table's rules and the edits, on hand-built regions (spheres
// and boxes whose voxel sets are known exactly).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.h"
#include "core/rng.h"
#include "segment/segment_index.h"
#include "segment/segmentation.h"
#include "support/test_volumes.h"

using namespace siv;

namespace {

Volume make_volume(Size3 size) {
  Volume v;
  v.voxels = Array3<std::int16_t>(size, 0);
  v.spacing_mm = {0.5, 0.75, 2.0};
  v.origin_mm = {-10, 20, 5};
  v.direction = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  return v;
}

bool in_sphere(std::int64_t x, std::int64_t y, std::int64_t z, const Eigen::Vector3d& c, double r) {
  return (Eigen::Vector3d(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)) - c).squaredNorm() <= r * r;
}

// A region holding the voxels whose centres lie within r of c (voxel units), with tight bounds.
Region sphere_region(Size3 size, const Eigen::Vector3d& c, double r) {
  Region region;
  region.mask = Array3<std::uint8_t>(size, 0);
  region.bounds = {{size.x, size.y, size.z}, {0, 0, 0}};
  for (std::int64_t z = 0; z < size.z; ++z)
    for (std::int64_t y = 0; y < size.y; ++y)
      for (std::int64_t x = 0; x < size.x; ++x)
        if (in_sphere(x, y, z, c, r)) {
          region.mask(x, y, z) = 1;
          ++region.voxel_count;
          region.bounds.lo = {std::min(region.bounds.lo.x, x), std::min(region.bounds.lo.y, y), std::min(region.bounds.lo.z, z)};
          region.bounds.hi = {std::max(region.bounds.hi.x, x + 1), std::max(region.bounds.hi.y, y + 1),
                              std::max(region.bounds.hi.z, z + 1)};
        }
  return region;
}

std::int64_t count_value(const Segmentation& s, std::uint16_t v) {
  std::int64_t n = 0;
  for (const auto x : s.labels.data()) n += x == v;
  return n;
}

}  // namespace

TEST_CASE("make_segmentation copies the volume's grid and geometry and starts empty", "[segmentation]") {
  const Volume v = make_volume({7, 5, 3});
  const Segmentation s = make_segmentation(v);
  CHECK(s.labels.size() == v.size());
  CHECK(s.spacing_mm == v.spacing_mm);
  CHECK(s.origin_mm == v.origin_mm);
  CHECK(s.direction == v.direction);
  CHECK(s.segments.empty());
  CHECK(s.label_count == 5);
  CHECK(count_value(s, 0) == v.voxel_count());
  CHECK(world_from_voxel(s).isApprox(v.world_from_voxel()));
  CHECK_NOTHROW(check_matches(s, v, "x.seg.nrrd"));
  CHECK_NOTHROW(check_segmentation(s, "x.seg.nrrd"));
}

TEST_CASE("add_segment takes the lowest free id, label 3 and a palette colour by default", "[segmentation]") {
  Segmentation s = make_segmentation(make_volume({4, 4, 4}));
  CHECK(add_segment(s, "skull") == 1);
  CHECK(add_segment(s, "jaw", Rgba{0.1f, 0.2f, 0.3f, 0.5f}, 2) == 2);
  CHECK(add_segment(s, "soft tissue") == 3);
  REQUIRE(s.segments.size() == 3);
  CHECK(s.segments[0].interest_label == kDefaultInterestLabel);
  CHECK(s.segments[0].colour_rgba == default_colour(1));
  CHECK(s.segments[1].colour_rgba == Rgba{0.1f, 0.2f, 0.3f, 0.5f});
  CHECK(s.segments[1].interest_label == 2);
  CHECK(default_colour(1) != default_colour(2));
  CHECK(default_colour(1) == default_colour(13));  // twelve colours, cycled
  for (std::uint16_t id = 1; id <= 12; ++id)
    for (const float c : default_colour(id)) CHECK((c >= 0 && c <= 1));

  delete_segment(s, 1);
  CHECK(add_segment(s, "again") == 1);  // the freed id is reused
  CHECK(find_segment_by_name(s, "again")->id == 1);
  CHECK(find_segment(s, 2)->name == "jaw");
  CHECK(find_segment(s, 99) == nullptr);
  CHECK(find_segment_by_name(s, "nobody") == nullptr);
}

TEST_CASE("add_segment refuses bad names, colours and labels, naming the field", "[segmentation]") {
  Segmentation s = make_segmentation(make_volume({4, 4, 4}));
  add_segment(s, "skull");
  auto field_of = [&](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(no error)");
  };
  CHECK(field_of([&] { add_segment(s, ""); }) == "name");
  CHECK(field_of([&] { add_segment(s, "skull"); }) == "name");
  CHECK(field_of([&] { add_segment(s, "two\nlines"); }) == "name");
  CHECK(field_of([&] { add_segment(s, "red", Rgba{1.5f, 0, 0, 1}); }) == "colour");
  CHECK(field_of([&] { add_segment(s, "red", Rgba{std::nanf(""), 0, 0, 1}); }) == "colour");
  CHECK(field_of([&] { add_segment(s, "red", Rgba{0, 0, 0, -0.1f}); }) == "colour");
  CHECK(field_of([&] { add_segment(s, "red", std::nullopt, 0); }) == "interest_label");
  CHECK(field_of([&] { add_segment(s, "red", std::nullopt, 6); }) == "interest_label");
  CHECK(s.segments.size() == 1);  // nothing was added
  set_label_count(s, 7);
  CHECK(add_segment(s, "red", std::nullopt, 6) == 2);
  CHECK_THROWS_AS(set_label_count(s, 5), InputError);  // "red" has label 6
  CHECK_THROWS_AS(set_label_count(s, 0), InputError);
  CHECK(s.label_count == 7);
}

TEST_CASE("assign_region moves voxels from other segments and counts them", "[segmentation]") {
  const Size3 size{24, 20, 16};
  Segmentation s = make_segmentation(make_volume(size));
  const std::uint16_t a = add_segment(s, "a"), b = add_segment(s, "b");
  const Eigen::Vector3d ca(9, 10, 8), cb(14, 10, 8);
  const double r = 5.5;
  const Region ra = sphere_region(size, ca, r), rb = sphere_region(size, cb, r);

  const EditRecord ea = assign_region(s, ra, a);
  CHECK(ea.voxels_changed == ra.voxel_count);
  CHECK(ea.taken_from.empty());
  const EditRecord eb = assign_region(s, rb, b);
  std::int64_t both = 0;
  for (std::int64_t z = 0; z < size.z; ++z)
    for (std::int64_t y = 0; y < size.y; ++y)
      for (std::int64_t x = 0; x < size.x; ++x) both += in_sphere(x, y, z, ca, r) && in_sphere(x, y, z, cb, r);
  REQUIRE(both > 0);
  CHECK(eb.voxels_changed == rb.voxel_count);
  REQUIRE(eb.taken_from.size() == 1);
  CHECK(eb.taken_from[0] == std::pair<std::uint16_t, std::int64_t>{a, both});
  CHECK(eb.description.find("taken from other segments") != std::string::npos);

  // Every voxel is in at most one segment, and the last assignment won.
  const auto counts = segment_voxel_counts(s);
  CHECK(counts.at(a) == ra.voxel_count - both);
  CHECK(counts.at(b) == rb.voxel_count);
  for (std::int64_t z = 0; z < size.z; ++z)
    for (std::int64_t y = 0; y < size.y; ++y)
      for (std::int64_t x = 0; x < size.x; ++x) {
        const std::uint16_t want = in_sphere(x, y, z, cb, r) ? b : in_sphere(x, y, z, ca, r) ? a : 0;
        REQUIRE(s.labels(x, y, z) == want);
      }

  // Assigning again changes nothing.
  CHECK(assign_region(s, rb, b).empty());
}

TEST_CASE("The edits visit only the region's bounds", "[segmentation]") {
  const Size3 size{16, 16, 16};
  Segmentation s = make_segmentation(make_volume(size));
  const std::uint16_t a = add_segment(s, "a");
  Region r = sphere_region(size, {8, 8, 8}, 3);
  r.mask(0, 0, 0) = 1;  // outside the bounds: an edit that stays inside them never sees it
  r.mask(15, 15, 15) = 1;
  const EditRecord e = assign_region(s, r, a);
  CHECK(e.voxels_changed == r.voxel_count);
  CHECK(s.labels(0, 0, 0) == 0);
  CHECK(s.labels(15, 15, 15) == 0);
  s.labels(15, 15, 15) = a;  // a voxel of a, outside the bounds
  CHECK(remove_region(s, r, a).voxels_changed == r.voxel_count);
  CHECK(s.labels(15, 15, 15) == a);
}

TEST_CASE("remove_region clears only the named segment's voxels", "[segmentation]") {
  const Size3 size{20, 20, 20};
  Segmentation s = make_segmentation(make_volume(size));
  const std::uint16_t a = add_segment(s, "a"), b = add_segment(s, "b");
  assign_region(s, sphere_region(size, {10, 10, 10}, 6), a);
  assign_region(s, sphere_region(size, {10, 10, 4}, 3), b);
  const std::int64_t before_b = count_value(s, b);
  const Region cut = sphere_region(size, {10, 10, 6}, 4);
  const EditRecord e = remove_region(s, cut, a);
  CHECK(count_value(s, b) == before_b);
  for (std::int64_t z = 0; z < size.z; ++z)
    for (std::int64_t y = 0; y < size.y; ++y)
      for (std::int64_t x = 0; x < size.x; ++x)
        if (cut.mask(x, y, z)) REQUIRE(s.labels(x, y, z) != a);
  CHECK(e.voxels_changed > 0);
  for (const VoxelRun& run : e.runs) {
    CHECK(run.old_value == a);
    CHECK(run.new_value == 0);
  }
}

TEST_CASE("delete_segment clears its voxels and gives its children its parent", "[segmentation]") {
  const Size3 size{12, 12, 12};
  Segmentation s = make_segmentation(make_volume(size));
  const std::uint16_t head = add_segment(s, "head"), skull = add_segment(s, "skull"), jaw = add_segment(s, "jaw"),
                      tooth = add_segment(s, "tooth");
  set_parent(s, skull, head);
  set_parent(s, jaw, skull);
  set_parent(s, tooth, jaw);
  assign_region(s, sphere_region(size, {6, 6, 6}, 4), jaw);
  const std::int64_t n = count_value(s, jaw);
  const EditRecord e = delete_segment(s, jaw);
  CHECK(e.voxels_changed == n);
  CHECK(count_value(s, jaw) == 0);
  CHECK(find_segment(s, jaw) == nullptr);
  CHECK(find_segment(s, tooth)->parent == skull);
  CHECK(e.changes_table);
  CHECK(e.table_before.size() == 4);
  CHECK(e.table_after.size() == 3);
  CHECK_THROWS_AS(delete_segment(s, jaw), Error);
}

TEST_CASE("set_parent refuses unknown parents and loops", "[segmentation]") {
  Segmentation s = make_segmentation(make_volume({3, 3, 3}));
  const std::uint16_t a = add_segment(s, "a"), b = add_segment(s, "b"), c = add_segment(s, "c");
  set_parent(s, b, a);
  set_parent(s, c, b);
  CHECK_THROWS_AS(set_parent(s, a, c), InputError);  // a -> c -> b -> a
  CHECK_THROWS_AS(set_parent(s, a, a), InputError);
  CHECK_THROWS_AS(set_parent(s, a, 77), InputError);
  CHECK_THROWS_AS(set_parent(s, 77, a), Error);
  CHECK(set_parent(s, c, 0).changes_table);
  CHECK(find_segment(s, c)->parent == 0);
  CHECK_NOTHROW(set_parent(s, a, c));  // no loop any more
}

TEST_CASE("Table edits validate and record the table before and after", "[segmentation]") {
  Segmentation s = make_segmentation(make_volume({3, 3, 3}));
  const std::uint16_t a = add_segment(s, "a");
  add_segment(s, "b");
  const EditRecord e1 = set_interest_label(s, a, 5);
  CHECK(e1.table_before[0].interest_label == 3);
  CHECK(e1.table_after[0].interest_label == 5);
  CHECK_THROWS_AS(set_interest_label(s, a, 6), InputError);
  CHECK_THROWS_AS(set_name(s, a, "b"), InputError);
  CHECK_NOTHROW(set_name(s, a, "a"));  // its own name
  CHECK(set_name(s, a, "skull").table_after[0].name == "skull");
  CHECK_THROWS_AS(set_colour(s, a, Rgba{0, 0, 2, 1}), InputError);
  CHECK(set_colour(s, a, Rgba{0, 0, 1, 1}).table_after[0].colour_rgba[2] == 1.0f);
  CHECK(to_string(*find_segment(s, a)) == "1 \"skull\" label 5 colour (0, 0, 1, 1) parent 0");
}

TEST_CASE("check_matches names the field that differs", "[segmentation]") {
  const Volume v = make_volume({8, 6, 4});
  const Segmentation good = make_segmentation(v);
  auto field_of = [&](const Segmentation& s) {
    try {
      check_matches(s, v, "labels.seg.nrrd");
    } catch (const InputError& e) {
      CHECK(e.file() == "labels.seg.nrrd");
      return e.field();
    }
    return std::string("(matches)");
  };
  CHECK(field_of(good) == "(matches)");
  Segmentation s = good;
  s.spacing_mm.x() += 5e-5;  // within the tolerance
  s.origin_mm.z() -= 5e-5;
  CHECK(field_of(s) == "(matches)");
  s = make_segmentation(make_volume({8, 6, 5}));
  CHECK(field_of(s) == "size");
  s = good;
  s.spacing_mm.y() *= 1.01;
  CHECK(field_of(s) == "spacing");
  s = good;
  s.origin_mm += Eigen::Vector3d(0, 0.01, 0);
  CHECK(field_of(s) == "origin");
  s = good;
  s.direction = Eigen::Matrix3d::Identity();
  CHECK(field_of(s) == "direction");

  // A shift by whole voxels is named as such.
  s = good;
  s.origin_mm += v.direction * Eigen::Vector3d(2 * v.spacing_mm.x(), 0, 0);
  try {
    check_matches(s, v, "labels.seg.nrrd");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("cropped") != std::string::npos);
  }
}

TEST_CASE("place_on_volume_grid moves a cropped segmentation onto the volume's grid", "[segmentation]") {
  const Volume v = make_volume({10, 8, 6});
  Segmentation crop;
  crop.labels = Array3<std::uint16_t>({3, 2, 2}, 0);
  crop.labels(0, 0, 0) = 1;
  crop.labels(2, 1, 1) = 1;
  crop.spacing_mm = v.spacing_mm;
  crop.direction = v.direction;
  crop.origin_mm = v.world_from_voxel() * Eigen::Vector3d(4, 3, 2);
  crop.segments.push_back({1, "a", default_colour(1), 3, 0, "", {}});
  const Segmentation full = place_on_volume_grid(crop, v, "crop.seg.nrrd");
  CHECK_NOTHROW(check_matches(full, v, ""));
  CHECK(full.labels(4, 3, 2) == 1);
  CHECK(full.labels(6, 4, 3) == 1);
  CHECK(count_value(full, 1) == 2);
  CHECK(full.segments == crop.segments);

  crop.origin_mm = v.world_from_voxel() * Eigen::Vector3d(8, 3, 2);  // (2,1,1) lands outside x < 10
  CHECK_THROWS_AS(place_on_volume_grid(crop, v, "crop.seg.nrrd"), InputError);
  crop.origin_mm = v.world_from_voxel() * Eigen::Vector3d(4.5, 3, 2);  // between voxels
  CHECK_THROWS_AS(place_on_volume_grid(crop, v, "crop.seg.nrrd"), InputError);
  crop.origin_mm = v.world_from_voxel() * Eigen::Vector3d(4, 3, 2);
  crop.spacing_mm *= 2;
  CHECK_THROWS_WITH(place_on_volume_grid(crop, v, "crop.seg.nrrd"), Catch::StartsWith("crop.seg.nrrd: spacing: "));
}

TEST_CASE("check_segmentation catches every broken invariant", "[segmentation]") {
  Segmentation good = make_segmentation(make_volume({4, 4, 4}));
  const std::uint16_t a = add_segment(good, "a");
  add_segment(good, "b");
  good.labels(1, 1, 1) = a;
  CHECK_NOTHROW(check_segmentation(good, "f"));
  auto field_of = [](const Segmentation& s) {
    try {
      check_segmentation(s, "f");
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(valid)");
  };
  Segmentation s = good;
  s.labels(2, 2, 2) = 9;
  CHECK(field_of(s) == "labels");
  s = good;
  s.segments[1].name = "a";
  CHECK(field_of(s) == "segments[1].name");
  s = good;
  s.segments[1].id = a;
  CHECK(field_of(s) == "segments[1].id");
  s = good;
  s.segments[0].interest_label = 6;
  CHECK(field_of(s) == "segments[0].interest_label");
  s = good;
  s.segments[0].parent = 44;
  CHECK(field_of(s) == "segments[0].parent");
  s = good;
  s.segments[0].parent = 2;
  s.segments[1].parent = 1;
  CHECK(field_of(s) == "segments[0].parent");
  s = good;
  s.segments[1].colour_rgba[0] = INFINITY;
  CHECK(field_of(s) == "segments[1].colour");
  s = good;
  s.spacing_mm.x() = 0;
  CHECK(field_of(s) == "spacing");
}

TEST_CASE("unique_segment_name appends a number to taken names", "[segmentation]") {
  Segmentation s = make_segmentation(make_volume({2, 2, 2}));
  add_segment(s, "bone");
  CHECK(unique_segment_name(s, "skin") == "skin");
  CHECK(unique_segment_name(s, "bone") == "bone (2)");
  add_segment(s, "bone (2)");
  CHECK(unique_segment_name(s, "bone") == "bone (3)");
}

TEST_CASE("unique_segment_name through an index gives the names the scan gives", "[segmentation]") {
  Segmentation s = make_segmentation(make_volume({2, 2, 2}));
  SegmentIndex index(s.segments);
  for (const char* name : {"bone", "bone (2)", "skin", "bone (4)"}) add_segment(s, index, name);
  for (const char* wanted : {"bone", "skin", "fat", "bone (2)", "bone (4)"})
    CHECK(unique_segment_name(index, wanted) == unique_segment_name(s, wanted));
  CHECK(unique_segment_name(index, "bone") == "bone (3)");
}

namespace {

// Runs `edit`; returns its record, or "error: " and the message as the record's description.
template <class F>
EditRecord outcome(F&& edit) {
  try {
    return edit();
  } catch (const InputError& e) {
    EditRecord r;
    r.description = std::string("input error: ") + e.what();
    return r;
  } catch (const Error& e) {
    EditRecord r;
    r.description = std::string("error: ") + e.what();
    return r;
  }
}

void check_same_record(const EditRecord& a, const EditRecord& b) {
  CHECK(a.description == b.description);
  CHECK(a.changes_table == b.changes_table);
  CHECK(a.table_at == b.table_at);
  CHECK(a.table_before == b.table_before);
  CHECK(a.table_after == b.table_after);
  CHECK(a.runs == b.runs);
  CHECK(a.voxels_changed == b.voxels_changed);
  CHECK(a.taken_from == b.taken_from);
}

}  // namespace

TEST_CASE("The edits through a SegmentIndex do what the scanning edits do, and the index stays true", "[segmentation]") {
  // Random edits from a pool of names and ids small enough that taken names, unknown ids, loops of parents
  // and reused ids all happen; the scanning edits are the reference.
  const Size3 size{6, 5, 4};
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Pcg32 rng = derive_stream(seed, 0x5e9);
    const auto pick = [&](std::uint32_t n) { return rng.next_u32() % n; };
    Segmentation plain = make_segmentation(make_volume(size));
    Segmentation indexed = plain;
    SegmentIndex index(indexed.segments);
    for (int step = 0; step < 1500; ++step) {
      const std::string name = "s" + std::to_string(pick(24));
      const auto id = static_cast<std::uint16_t>(pick(30));
      const auto other = static_cast<std::uint16_t>(pick(30));
      const std::uint32_t kind = pick(8);
      EditRecord a, b;
      if (kind <= 2) {
        const auto add = [&](Segmentation& s, SegmentIndex* ix) {
          return outcome([&] {
            EditRecord r;
            r.description = std::to_string(ix ? add_segment(s, *ix, name) : add_segment(s, name));
            return r;
          });
        };
        a = add(plain, nullptr);
        b = add(indexed, &index);
      } else if (kind == 3 && pick(2)) {
        a = outcome([&] { return set_name(plain, id, name); });
        b = outcome([&] { return set_name(indexed, index, id, name); });
      } else if (kind == 3) {
        const int label = static_cast<int>(pick(7));
        a = outcome([&] { return set_interest_label(plain, id, label); });
        b = outcome([&] { return set_interest_label(indexed, index, id, label); });
      } else if (kind == 4) {
        const Rgba c{0.5f, 0.25f, static_cast<float>(pick(3)) * 0.75f, 1};
        a = outcome([&] { return set_colour(plain, id, c); });
        b = outcome([&] { return set_colour(indexed, index, id, c); });
      } else if (kind == 5) {
        const std::uint16_t parent = pick(4) == 0 ? 0 : other;
        a = outcome([&] { return set_parent(plain, id, parent); });
        b = outcome([&] { return set_parent(indexed, index, id, parent); });
      } else if (kind == 6) {
        const Region region = sphere_region(size, {pick(6) * 1.0, pick(5) * 1.0, pick(4) * 1.0}, 2.5);
        a = outcome([&] { return assign_region(plain, region, id); });
        b = outcome([&] { return assign_region(indexed, index, region, id); });
      } else {
        a = outcome([&] { return delete_segment(plain, id); });
        b = outcome([&] { return delete_segment(indexed, index, id); });
      }
      INFO("seed " << seed << " step " << step << " kind " << kind << ": " << a.description);
      check_same_record(a, b);
      REQUIRE(plain.segments == indexed.segments);
      REQUIRE(plain.labels.data().size() == indexed.labels.data().size());
      CHECK(std::equal(plain.labels.data().begin(), plain.labels.data().end(), indexed.labels.data().begin()));
      // The index answers as the scans do.
      REQUIRE(index.is_exact());
      for (std::uint16_t i = 0; i < 32; ++i) {
        const Segment* seg = find_segment(plain, i);
        CHECK(index.position(i) == (seg ? seg - plain.segments.data() : -1));
        std::uint32_t children = 0;
        for (const Segment& x : plain.segments) children += x.parent == i;
        if (i != 0) CHECK(index.child_count(i) == children);
      }
      for (int n = 0; n < 24; ++n) {
        const Segment* seg = find_segment_by_name(plain, "s" + std::to_string(n));
        CHECK(index.position("s" + std::to_string(n)) == (seg ? seg - plain.segments.data() : -1));
      }
      std::uint16_t free_id = 1;
      while (find_segment(plain, free_id)) ++free_id;
      CHECK(index.lowest_free_id() == free_id);
    }
  }
}

TEST_CASE("Region edits through a SegmentIndex change the voxels as the scanning edits do", "[segmentation]") {
  const Size3 size{9, 7, 5};
  Segmentation plain = make_segmentation(make_volume(size));
  for (const char* name : {"a", "b", "c"}) add_segment(plain, name);
  Segmentation indexed = plain;
  const SegmentIndex index(indexed.segments);
  Pcg32 rng = derive_stream(7, 0x4e6);
  for (int step = 0; step < 60; ++step) {
    const Region region = sphere_region(size, {rng.uniform(0, 9), rng.uniform(0, 7), rng.uniform(0, 5)}, rng.uniform(1, 4));
    const auto id = static_cast<std::uint16_t>(rng.next_u32() % 5);  // 0 and 4 are no segment's
    const bool add = rng.next_u32() % 2 == 0;
    const EditRecord a = outcome([&] { return add ? assign_region(plain, region, id) : remove_region(plain, region, id); });
    const EditRecord b =
        outcome([&] { return add ? assign_region(indexed, index, region, id) : remove_region(indexed, index, region, id); });
    check_same_record(a, b);
    CHECK(std::equal(plain.labels.data().begin(), plain.labels.data().end(), indexed.labels.data().begin()));
  }
}

TEST_CASE("A SegmentIndex of a table with repeated names or ids or a loop is not used", "[segmentation]") {
  Segmentation s = make_segmentation(make_volume({2, 2, 2}));
  const std::uint16_t a = add_segment(s, "a");
  add_segment(s, "b");
  CHECK(SegmentIndex(s.segments).is_exact());
  Segmentation twice = s;
  twice.segments[1].name = "a";
  CHECK_FALSE(SegmentIndex(twice.segments).is_exact());
  twice = s;
  twice.segments[1].id = a;
  CHECK_FALSE(SegmentIndex(twice.segments).is_exact());
  twice = s;
  twice.segments[0].parent = 2;
  twice.segments[1].parent = 1;
  SegmentIndex loop(twice.segments);
  CHECK_FALSE(loop.is_exact());
  // The edits then scan the table, as the plain ones do (here: the existing loop is refused as one).
  Segmentation plain = twice;
  CHECK_THROWS_AS(set_parent(plain, 1, 2), InputError);
  CHECK_THROWS_AS(set_parent(twice, loop, 1, 2), InputError);
}

TEST_CASE("parent_loops marks the segments on a loop of parents and those below one", "[segmentation]") {
  // Against the walk check_segmentation used to make per segment (at most one step per segment).
  Pcg32 rng = derive_stream(3, 0x100b);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Segment> segs(1 + rng.next_u32() % 12);
    for (std::size_t i = 0; i < segs.size(); ++i) {
      segs[i].id = static_cast<std::uint16_t>(i + 1);
      segs[i].parent = static_cast<std::uint16_t>(rng.next_u32() % (segs.size() + 3));  // some name no segment
    }
    const std::vector<bool> loops = parent_loops(segs);
    REQUIRE(loops.size() == segs.size());
    for (std::size_t i = 0; i < segs.size(); ++i) {
      bool expect = false;
      std::uint16_t p = segs[i].parent;
      for (std::size_t steps = 0; p != 0; ++steps) {
        if (p == segs[i].id || steps > segs.size()) {
          expect = true;
          break;
        }
        if (p > segs.size()) break;
        p = segs[p - 1].parent;
      }
      CHECK(loops[i] == expect);
    }
  }
  // A chain of 65535 is walked in linear time (the walk per segment took 65535^2 / 2 steps).
  std::vector<Segment> chain(65535);
  for (std::size_t i = 0; i < chain.size(); ++i) {
    chain[i].id = static_cast<std::uint16_t>(i + 1);
    chain[i].parent = static_cast<std::uint16_t>(i);  // 0 for the first
  }
  const std::vector<bool> none = parent_loops(chain);
  CHECK(std::find(none.begin(), none.end(), true) == none.end());
  chain[0].parent = 65535;
  const std::vector<bool> all = parent_loops(chain);
  CHECK(std::find(all.begin(), all.end(), false) == all.end());
}

TEST_CASE("A segmentation holds 65535 segments, and one more is an InputError naming the field", "[segmentation]") {
  Segmentation s = make_segmentation(make_volume({2, 2, 2}));
  SegmentIndex index(s.segments);
  for (std::uint32_t i = 1; i <= 65535; ++i) REQUIRE(add_segment(s, index, "s" + std::to_string(i)) == i);
  CHECK(index.lowest_free_id() == 0);
  const auto field_of = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(no error)");
  };
  CHECK(field_of([&] { add_segment(s, index, "one more"); }) == "id");
  CHECK(field_of([&] { add_segment(s, "one more"); }) == "id");
  CHECK_THROWS_WITH(add_segment(s, "one more"), Catch::Contains("at most 65535 segments"));
  // A freed id is the lowest free one and is taken next.
  delete_segment(s, index, 300);
  CHECK(index.lowest_free_id() == 300);
  CHECK(index.position("s301") == 299);
  CHECK(add_segment(s, index, "again") == 300);
  CHECK(index.position("again") == 65534);
  CHECK_NOTHROW(check_segmentation(s, "f"));
}
