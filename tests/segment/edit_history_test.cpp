// Undo and redo: random edit sequences come back bit for bit, the memory cap drops the oldest records, and
// a region's record grows with its rows, not with the volume.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "core/rng.h"
#include "segment/edit_history.h"

using namespace siv;

namespace {

Segmentation empty_segmentation(Size3 size) {
  Segmentation s;
  s.labels = Array3<std::uint16_t>(size, 0);
  return s;
}

Region sphere_region(Size3 size, const Eigen::Vector3d& c, double r) {
  Region region;
  region.mask = Array3<std::uint8_t>(size, 0);
  region.bounds = {{size.x, size.y, size.z}, {0, 0, 0}};
  for (std::int64_t z = 0; z < size.z; ++z)
    for (std::int64_t y = 0; y < size.y; ++y)
      for (std::int64_t x = 0; x < size.x; ++x) {
        const Eigen::Vector3d p(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z));
        if ((p - c).squaredNorm() > r * r) continue;
        region.mask(x, y, z) = 1;
        ++region.voxel_count;
        region.bounds.lo = {std::min(region.bounds.lo.x, x), std::min(region.bounds.lo.y, y), std::min(region.bounds.lo.z, z)};
        region.bounds.hi = {std::max(region.bounds.hi.x, x + 1), std::max(region.bounds.hi.y, y + 1), std::max(region.bounds.hi.z, z + 1)};
      }
  return region;
}

// A random edit of `s`, applied, and its record.
EditRecord random_edit(Segmentation& s, Pcg32& rng, int step) {
  const Size3 n = s.labels.size();
  const auto pick = [&](std::int64_t hi) { return static_cast<std::int64_t>(rng.next_u32() % static_cast<std::uint32_t>(hi)); };
  const std::uint32_t kind = rng.next_u32() % 10;
  if (s.segments.empty() || kind == 0) {
    std::vector<Segment> before = s.segments;
    add_segment(s, "segment " + std::to_string(step), std::nullopt, 1 + static_cast<int>(rng.next_u32() % 5));
    return table_edit(std::move(before), s, "add");
  }
  const Segment& target = s.segments[static_cast<std::size_t>(pick(static_cast<std::int64_t>(s.segments.size())))];
  const std::uint16_t id = target.id;
  if (kind == 1) return delete_segment(s, id);
  if (kind == 2) return set_interest_label(s, id, 1 + static_cast<int>(rng.next_u32() % 5));
  const Region r = sphere_region(n, {static_cast<double>(pick(n.x)), static_cast<double>(pick(n.y)), static_cast<double>(pick(n.z))},
                                 rng.uniform(1.0, 7.0));
  return kind <= 7 ? assign_region(s, r, id) : remove_region(s, r, id);
}

}  // namespace

TEST_CASE("Random edit sequences undo to the original bit for bit and redo to the final", "[history]") {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Pcg32 rng = derive_stream(seed, 0x4ed17);
    Segmentation s = empty_segmentation({23, 19, 17});
    const Segmentation original = s;
    EditHistory history;
    std::vector<Segmentation> states{s};
    for (int step = 0; step < 60; ++step) {
      if (history.push(random_edit(s, rng, step))) states.push_back(s);
    }
    REQUIRE(history.undo_count() == states.size() - 1);
    const Segmentation final = s;

    // Undo all, checking every state on the way.
    for (std::size_t i = states.size() - 1; i > 0; --i) {
      REQUIRE(history.undo(s));
      REQUIRE(s.labels == states[i - 1].labels);
      REQUIRE(s.segments == states[i - 1].segments);
    }
    CHECK_FALSE(history.undo(s));
    CHECK(s.labels == original.labels);
    CHECK(s.segments == original.segments);

    // Redo all.
    while (history.redo(s)) {
    }
    CHECK(s.labels == final.labels);
    CHECK(s.segments == final.segments);
    CHECK_FALSE(history.can_redo());
  }
}

TEST_CASE("Pushing after an undo clears the redo stack", "[history]") {
  Segmentation s = empty_segmentation({10, 10, 10});
  const std::uint16_t a = add_segment(s, "a");
  EditHistory h;
  h.push(assign_region(s, sphere_region(s.labels.size(), {5, 5, 5}, 3), a));
  h.push(assign_region(s, sphere_region(s.labels.size(), {2, 2, 2}, 2), a));
  REQUIRE(h.undo(s));
  CHECK(h.can_redo());
  CHECK(h.next_redo()->voxels_changed > 0);
  h.push(remove_region(s, sphere_region(s.labels.size(), {5, 5, 5}, 1), a));
  CHECK_FALSE(h.can_redo());
  CHECK(h.undo_count() == 2);
  CHECK_FALSE(h.push(EditRecord{}));  // empty records are not kept
  CHECK(h.undo_count() == 2);
}

TEST_CASE("The memory cap drops the oldest records and keeps the newest", "[history]") {
  const Size3 size{32, 32, 32};
  Segmentation s = empty_segmentation(size);
  const std::uint16_t a = add_segment(s, "a"), b = add_segment(s, "b");
  std::vector<Region> regions;
  for (int i = 0; i < 8; ++i) regions.push_back(sphere_region(size, {16, 16, 16}, 4.0 + 1.5 * i));

  // Measure the records first, then replay under a cap that holds about three of them.
  std::vector<std::size_t> sizes;
  {
    Segmentation t = s;
    for (std::size_t i = 0; i < regions.size(); ++i) sizes.push_back(assign_region(t, regions[i], i % 2 ? b : a).memory_bytes());
  }
  const std::size_t cap = sizes[5] + sizes[6] + sizes[7];
  EditHistory h(cap);
  std::vector<Segmentation> states{s};
  for (std::size_t i = 0; i < regions.size(); ++i) {
    h.push(assign_region(s, regions[i], i % 2 ? b : a));
    states.push_back(s);
    CHECK((h.memory_bytes() <= cap || h.undo_count() == 1));
  }
  CHECK(h.undo_count() == 3);
  CHECK(h.dropped_count() == 5);
  CHECK(h.memory_bytes() == cap);
  while (h.undo(s)) {
  }
  CHECK(s.labels == states[5].labels);  // the state before the oldest kept record

  // A record bigger than the cap is still kept (alone): the last edit can always be undone.
  h.set_memory_cap(1);
  CHECK(h.undo_count() == 0);
  CHECK(h.redo_count() == 1);
  h.push(assign_region(s, regions[7], a));
  CHECK(h.undo_count() == 1);
  CHECK(h.redo_count() == 0);
  CHECK(h.undo(s));
}

TEST_CASE("A sphere's record holds a few runs per row, not one entry per voxel", "[history]") {
  const Size3 size{96, 96, 96};
  Segmentation s = empty_segmentation(size);
  const std::uint16_t a = add_segment(s, "a");
  const double r = 30;
  const Region sphere = sphere_region(size, {48, 48, 48}, r);
  const EditRecord e = assign_region(s, sphere, a);
  std::int64_t rows = 0;  // (y, z) rows the sphere crosses
  for (std::int64_t z = 0; z < size.z; ++z)
    for (std::int64_t y = 0; y < size.y; ++y) {
      bool hit = false;
      for (std::int64_t x = 0; x < size.x && !hit; ++x) hit = sphere.mask(x, y, z);
      rows += hit;
    }
  CHECK(e.voxels_changed == sphere.voxel_count);
  CHECK(static_cast<std::int64_t>(e.runs.size()) == rows);  // one run per row: all voxels went 0 -> a
  // ~ pi r^2 rows against 4/3 pi r^3 voxels: the record is a small fraction of a copy of the labels.
  CHECK(e.memory_bytes() < 16 * static_cast<std::size_t>(rows) + 1024);
  CHECK(e.memory_bytes() * 20 < static_cast<std::size_t>(size.count()) * sizeof(std::uint16_t));

  // Overwriting half of it with another segment: runs break only where the old value changes.
  const std::uint16_t b = add_segment(s, "b");
  const EditRecord e2 = assign_region(s, sphere_region(size, {48 + r, 48, 48}, r), b);
  CHECK(static_cast<std::int64_t>(e2.runs.size()) <= 2 * rows);
}

TEST_CASE("Runs merge consecutive voxels, also across rows", "[history]") {
  std::vector<VoxelRun> runs;
  append_voxel_change(runs, 4, 0, 1);
  append_voxel_change(runs, 5, 0, 1);
  append_voxel_change(runs, 6, 2, 1);  // another old value: a new run
  append_voxel_change(runs, 9, 2, 1);  // a gap: a new run
  append_voxel_change(runs, 10, 2, 1);
  REQUIRE(runs.size() == 3);
  CHECK(runs[0] == VoxelRun{4, 2, 0, 1});
  CHECK(runs[1] == VoxelRun{6, 1, 2, 1});
  CHECK(runs[2] == VoxelRun{9, 2, 2, 1});

  // A region spanning whole rows of the grid gives one run for the whole slab.
  Segmentation s = empty_segmentation({8, 5, 4});
  const std::uint16_t a = add_segment(s, "a");
  Region slab;
  slab.mask = Array3<std::uint8_t>(s.labels.size(), 0);
  for (std::int64_t y = 0; y < 5; ++y)
    for (std::int64_t x = 0; x < 8; ++x) slab.mask(x, y, 1) = slab.mask(x, y, 2) = 1;
  slab.bounds = {{0, 0, 1}, {8, 5, 3}};
  slab.voxel_count = 80;
  const EditRecord e = assign_region(s, slab, a);
  REQUIRE(e.runs.size() == 1);
  CHECK(e.runs[0] == VoxelRun{40, 80, 0, a});
}

TEST_CASE("Undo refuses labels that were changed behind the history's back", "[history]") {
  Segmentation s = empty_segmentation({10, 10, 10});
  const std::uint16_t a = add_segment(s, "a");
  EditHistory h;
  h.push(assign_region(s, sphere_region(s.labels.size(), {5, 5, 5}, 3), a));
  s.labels(5, 5, 5) = 0;  // not through the history
  const Segmentation tampered = s;
  CHECK_THROWS_AS(h.undo(s), Error);
  CHECK(s.labels == tampered.labels);  // nothing changed
  CHECK(h.can_undo());
}

TEST_CASE("A table edit records the segments it changed, and undo and redo restore the whole table", "[history]") {
  Segmentation s = empty_segmentation({4, 4, 4});
  for (int i = 0; i < 50; ++i) add_segment(s, "s" + std::to_string(i));
  const std::vector<Segment> start = s.segments;
  EditHistory h;
  const EditRecord label = set_interest_label(s, 20, 5);
  CHECK(label.table_at == 19);
  CHECK(label.table_before.size() == 1);
  CHECK(label.table_after.size() == 1);
  h.push(label);
  h.push(set_name(s, 7, "seven"));
  h.push(set_parent(s, 50, 1));
  const std::size_t size = s.segments.size();
  add_segment(s, "new");
  add_segment(s, "newer");
  set_parent(s, 52, 51);
  const EditRecord appended = table_append_edit(s, size, "create two");
  CHECK(appended.table_at == 50);
  CHECK(appended.table_before.empty());
  CHECK(appended.table_after.size() == 2);
  h.push(appended);
  h.push(delete_segment(s, 3));
  const std::vector<Segment> end = s.segments;
  while (h.undo(s)) {
  }
  CHECK(s.segments == start);
  while (h.redo(s)) {
  }
  CHECK(s.segments == end);
  CHECK_THROWS_AS(table_append_edit(s, s.segments.size() + 1, "x"), Error);
}

TEST_CASE("Undo refuses a segment table that was changed behind the history's back", "[history]") {
  Segmentation s = empty_segmentation({4, 4, 4});
  for (const char* name : {"a", "b", "c"}) add_segment(s, name);
  EditHistory h;
  h.push(set_interest_label(s, 2, 4));
  s.segments[1].name = "renamed";  // not through the history
  const std::vector<Segment> tampered = s.segments;
  CHECK_THROWS_WITH(h.undo(s), Catch::Contains("segment table"));
  CHECK(s.segments == tampered);  // nothing changed
  CHECK(h.can_undo());
  s.segments.resize(1);  // the record's segment is gone
  CHECK_THROWS_AS(h.undo(s), Error);
}
