// Segments and interest labels (thesis 4.2, 5.3.2, 5.4): the segment table, its validation, and the edits
// that move voxels between segments while recording what changed.
#include "segment/segmentation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "core/error.h"
#include "segment/segment_index.h"

namespace siv {
namespace {

std::string in_quotes(const std::string& s) { return "\"" + s + "\""; }

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string vector_text(const Eigen::Vector3d& v) {
  return "(" + number_text(v.x()) + ", " + number_text(v.y()) + ", " + number_text(v.z()) + ")";
}

bool colour_ok(const Rgba& c) {
  return std::all_of(c.begin(), c.end(), [](float v) { return std::isfinite(v) && v >= 0.0f && v <= 1.0f; });
}

void check_colour(const Rgba& c, const std::filesystem::path& file, const std::string& field) {
  if (!colour_ok(c))
    throw InputError(file, field,
                     "colour components must be finite and lie in [0, 1], found (" + number_text(c[0]) + ", " +
                         number_text(c[1]) + ", " + number_text(c[2]) + ", " + number_text(c[3]) + ")");
}

void check_label(int label, int label_count, const std::filesystem::path& file, const std::string& field) {
  if (label < 1 || label > label_count)
    throw InputError(file, field,
                     "interest label must lie in 1.." + std::to_string(label_count) + ", found " + std::to_string(label));
}

// The index when it can answer (SegmentIndex::is_exact), else nullptr: then the table is scanned.
SegmentIndex* usable(SegmentIndex& index) { return index.is_exact() ? &index : nullptr; }
const SegmentIndex* usable(const SegmentIndex& index) { return index.is_exact() ? &index : nullptr; }

// Position of the first segment with this id / name, from the index or by a scan; -1 when there is none.
std::ptrdiff_t position_of(const Segmentation& s, const SegmentIndex* index, std::uint16_t id) {
  if (index) return index->position(id);
  const auto it = std::find_if(s.segments.begin(), s.segments.end(), [&](const Segment& x) { return x.id == id; });
  return it == s.segments.end() ? -1 : it - s.segments.begin();
}
std::ptrdiff_t position_of(const Segmentation& s, const SegmentIndex* index, const std::string& name) {
  if (index) return index->position(name);
  const auto it = std::find_if(s.segments.begin(), s.segments.end(), [&](const Segment& x) { return x.name == name; });
  return it == s.segments.end() ? -1 : it - s.segments.begin();
}
template <class Key>
const Segment* lookup(const Segmentation& s, const SegmentIndex* index, const Key& key) {
  const std::ptrdiff_t at = position_of(s, index, key);
  return at < 0 ? nullptr : &s.segments[static_cast<std::size_t>(at)];
}

Segment& existing(Segmentation& s, const SegmentIndex* index, std::uint16_t id, const char* what) {
  const std::ptrdiff_t at = position_of(s, index, id);
  if (at < 0) throw Error(std::string(what) + ": no segment has id " + std::to_string(id));
  return s.segments[static_cast<std::size_t>(at)];
}

void check_region_grid(const Segmentation& s, const Region& region, const char* what) {
  if (region.mask.size() != s.labels.size())
    throw Error(std::string(what) + ": the region's mask is " + to_string(region.mask.size()) +
                ", the labels are " + to_string(s.labels.size()));
}

// The region's bounds clipped to the grid.
Box3 clipped_bounds(const Region& region, Size3 size) {
  Box3 b = region.bounds;
  b.lo = {std::max<std::int64_t>(b.lo.x, 0), std::max<std::int64_t>(b.lo.y, 0), std::max<std::int64_t>(b.lo.z, 0)};
  b.hi = {std::min(b.hi.x, size.x), std::min(b.hi.y, size.y), std::min(b.hi.z, size.z)};
  return b;
}

// Would making `parent` the parent of `id` close a loop? (walks up from parent: O(its depth))
bool would_cycle(const Segmentation& s, const SegmentIndex* index, std::uint16_t id, std::uint16_t parent) {
  // A segment without children cannot become its own ancestor but through itself (the index's table has
  // no loops: is_exact).
  if (index && index->child_count(id) == 0) return parent == id;
  std::size_t steps = 0;
  for (std::uint16_t p = parent; p != 0; ++steps) {
    if (p == id) return true;
    if (steps > s.segments.size()) return true;  // an existing loop (check_segmentation reports it)
    const Segment* ps = lookup(s, index, p);
    if (!ps) return false;
    p = ps->parent;
  }
  return false;
}

// The record of a change to one segment, `segment` (in the table), which was `before`.
EditRecord segment_change(const Segmentation& s, const Segment& segment, Segment before, std::string description) {
  EditRecord r;
  r.description = std::move(description);
  r.changes_table = true;
  r.table_at = static_cast<std::size_t>(&segment - s.segments.data());
  r.table_before.push_back(std::move(before));
  r.table_after.push_back(segment);
  return r;
}

// `wanted`, or the first of `wanted (2)`, `wanted (3)`, ... that is not `taken`.
template <class Taken>
std::string first_free_name(const std::string& wanted, Taken&& taken) {
  if (!taken(wanted)) return wanted;
  for (std::size_t n = 2;; ++n) {
    std::string candidate = wanted + " (" + std::to_string(n) + ")";
    if (!taken(candidate)) return candidate;
  }
}

constexpr double kTolerance = 1e-4;  // mm for spacing and origin, unitless for direction cosines

std::string source_name(const Volume& volume) {
  return volume.source_path.empty() ? "the volume" : volume.source_path.string();
}

// Spacing and direction within the tolerance; throws InputError naming the one that differs.
void check_axes_match(const Segmentation& s, const Volume& volume, const std::filesystem::path& file) {
  const std::string source = source_name(volume);
  if ((s.spacing_mm - volume.spacing_mm).cwiseAbs().maxCoeff() > kTolerance)
    throw InputError(file, "spacing",
                     "the label volume's spacing " + vector_text(s.spacing_mm) + " mm differs from " + source + "'s " +
                         vector_text(volume.spacing_mm) + " mm");
  if ((s.direction - volume.direction).cwiseAbs().maxCoeff() > kTolerance) {
    std::string m = "the label volume's axis directions differ from " + source + "'s:";
    for (int c = 0; c < 3; ++c)
      m += " " + vector_text(s.direction.col(c)) + " vs " + vector_text(volume.direction.col(c));
    throw InputError(file, "direction", m);
  }
}

}  // namespace

Segmentation make_segmentation(const Volume& volume) {
  Segmentation s;
  s.labels = Array3<std::uint16_t>(volume.size(), 0);
  s.spacing_mm = volume.spacing_mm;
  s.origin_mm = volume.origin_mm;
  s.direction = volume.direction;
  return s;
}

void check_matches(const Segmentation& s, const Volume& volume, const std::filesystem::path& file) {
  const std::string source = source_name(volume);
  if (s.labels.size() != volume.size())
    throw InputError(file, "size",
                     "the label volume is " + to_string(s.labels.size()) + " voxels, " + source + " is " +
                         to_string(volume.size()));
  check_axes_match(s, volume, file);
  if ((s.origin_mm - volume.origin_mm).cwiseAbs().maxCoeff() > kTolerance) {
    // Say so when the labels are a shifted part of the volume's grid (place_on_volume_grid can fix that).
    const Eigen::Vector3d offset =
        (volume.direction.transpose() * (s.origin_mm - volume.origin_mm)).cwiseQuotient(volume.spacing_mm);
    const bool on_grid = (offset - offset.array().round().matrix()).cwiseAbs().maxCoeff() < 1e-3;
    throw InputError(file, "origin",
                     "the label volume's origin " + vector_text(s.origin_mm) + " mm differs from " + source + "'s " +
                         vector_text(volume.origin_mm) + " mm" +
                         (on_grid ? " (it is shifted by " + vector_text(offset.array().round().matrix()) +
                                        " voxels: a cropped segmentation, which place_on_volume_grid can extend)"
                                  : ""));
  }
}

void check_segment_name(const std::string& name, const std::filesystem::path& file, const std::string& field) {
  if (name.empty()) throw InputError(file, field, "a segment name must not be empty");
  for (const char c : name)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw InputError(file, field, "the segment name " + in_quotes(name) + " holds a control character (line break, tab, ...)");
}

void check_segmentation(const Segmentation& s, const std::filesystem::path& file) {
  // Geometry
  if (!s.spacing_mm.allFinite() || (s.spacing_mm.array() <= 0).any())
    throw InputError(file, "spacing", "must be finite and positive, found " + vector_text(s.spacing_mm));
  if (!s.origin_mm.allFinite()) throw InputError(file, "origin", "must be finite");
  if (!s.direction.allFinite() || std::abs(s.direction.determinant()) < 1e-6)
    throw InputError(file, "direction", "must be finite and non-singular");
  if (s.label_count < 1 || s.label_count > kMaxLabelCount)
    throw InputError(file, "label_count",
                     "must lie in 1.." + std::to_string(kMaxLabelCount) + ", found " + std::to_string(s.label_count));

  // The table
  std::set<std::uint16_t> ids;
  std::set<std::string> names;
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    const Segment& seg = s.segments[i];
    const std::string where = "segments[" + std::to_string(i) + "]";
    if (seg.id == 0) throw InputError(file, where + ".id", "segment id 0 is reserved for \"no segment\"");
    if (!ids.insert(seg.id).second) throw InputError(file, where + ".id", "id " + std::to_string(seg.id) + " is used twice");
    check_segment_name(seg.name, file, where + ".name");
    if (!names.insert(seg.name).second) throw InputError(file, where + ".name", "the name " + in_quotes(seg.name) + " is used twice");
    check_colour(seg.colour_rgba, file, where + ".colour");
    check_label(seg.interest_label, s.label_count, file, where + ".interest_label");
  }
  const std::vector<bool> loops = parent_loops(s.segments);
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    const Segment& seg = s.segments[i];
    if (seg.parent == 0) continue;
    const std::string where = "segments[" + std::to_string(i) + "].parent";
    if (!ids.count(seg.parent)) throw InputError(file, where, "no segment has id " + std::to_string(seg.parent));
    if (loops[i]) throw InputError(file, where, "segment " + in_quotes(seg.name) + " is its own ancestor");
  }

  // The voxels
  std::vector<bool> known(65536, false);
  for (const std::uint16_t id : ids) known[id] = true;
  known[0] = true;
  const auto data = s.labels.data();
  for (std::size_t i = 0; i < data.size(); ++i)
    if (!known[data[i]]) {
      const Size3 n = s.labels.size();
      const auto idx = static_cast<std::int64_t>(i);
      const Index3 v{idx % n.x, (idx / n.x) % n.y, idx / (n.x * n.y)};
      throw InputError(file, "labels",
                       "voxel " + to_string(v) + " holds " + std::to_string(data[i]) + ", which no segment has as its id");
    }
}

std::vector<bool> parent_loops(const std::vector<Segment>& segments) {
  std::vector<std::int32_t> first(65536, -1);  // by id: position of the first segment holding it
  for (std::size_t i = 0; i < segments.size(); ++i)
    if (first[segments[i].id] < 0) first[segments[i].id] = static_cast<std::int32_t>(i);
  // Walk up from each segment not yet decided until a decided one, the end of the parents, or a segment of
  // this walk (a loop); everything walked shares that fate. Every segment is walked once.
  enum Fate : std::uint8_t { Unknown, Walking, NoLoop, Loop };
  std::vector<std::uint8_t> fate(segments.size(), Unknown);
  std::vector<std::size_t> walked;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    std::uint8_t found = NoLoop;
    for (std::size_t j = i;;) {
      if (fate[j] != Unknown) {
        found = fate[j] == Walking ? std::uint8_t{Loop} : fate[j];
        break;
      }
      fate[j] = Walking;
      walked.push_back(j);
      const std::uint16_t p = segments[j].parent;
      if (p == 0 || first[p] < 0) break;
      j = static_cast<std::size_t>(first[p]);
    }
    for (const std::size_t j : walked) fate[j] = found;
    walked.clear();
  }
  std::vector<bool> out(segments.size());
  for (std::size_t i = 0; i < segments.size(); ++i) out[i] = fate[i] == Loop;
  return out;
}

const Segment* find_segment(const Segmentation& s, std::uint16_t id) { return lookup(s, nullptr, id); }
Segment* find_segment(Segmentation& s, std::uint16_t id) { return const_cast<Segment*>(lookup(s, nullptr, id)); }
const Segment* find_segment_by_name(const Segmentation& s, const std::string& name) { return lookup(s, nullptr, name); }
Segment* find_segment_by_name(Segmentation& s, const std::string& name) { return const_cast<Segment*>(lookup(s, nullptr, name)); }

Rgba default_colour(std::uint16_t id) {
  // Paul Tol's "muted" scheme (9 colours) followed by three of his "light" scheme.
  static constexpr std::array<std::array<int, 3>, 12> palette = {{{204, 102, 119},
                                                                  {51, 34, 136},
                                                                  {221, 204, 119},
                                                                  {17, 119, 51},
                                                                  {136, 204, 238},
                                                                  {136, 34, 85},
                                                                  {68, 170, 153},
                                                                  {153, 153, 51},
                                                                  {170, 68, 153},
                                                                  {119, 170, 221},
                                                                  {238, 136, 102},
                                                                  {255, 170, 187}}};
  const auto& c = palette[static_cast<std::size_t>((id + palette.size() - 1) % palette.size())];
  return {static_cast<float>(c[0]) / 255.0f, static_cast<float>(c[1]) / 255.0f, static_cast<float>(c[2]) / 255.0f, 1.0f};
}

std::string unique_segment_name(const Segmentation& s, const std::string& wanted) {
  return first_free_name(wanted, [&](const std::string& name) { return find_segment_by_name(s, name) != nullptr; });
}

std::string unique_segment_name(const SegmentIndex& index, const std::string& wanted) {
  return first_free_name(wanted, [&](const std::string& name) { return index.position(name) >= 0; });
}

namespace {

std::uint16_t add_segment_to(Segmentation& s, SegmentIndex* index, std::string name, std::optional<Rgba> colour,
                             int interest_label) {
  check_segment_name(name, {}, "name");
  if (lookup(s, index, name)) throw InputError({}, "name", "a segment named " + in_quotes(name) + " exists already");
  if (colour) check_colour(*colour, {}, "colour");
  check_label(interest_label, s.label_count, {}, "interest_label");
  std::uint32_t id = 1;
  if (index) {
    id = index->lowest_free_id();
    if (id == 0) id = 65536;
  } else {
    std::vector<bool> taken(65536, false);
    for (const Segment& seg : s.segments) taken[seg.id] = true;
    while (id < 65536 && taken[id]) ++id;
  }
  if (id == 65536)
    throw InputError({}, "id",
                     "all 65535 segment ids are in use: a segmentation holds at most 65535 segments (its labels are "
                     "16-bit), so " + in_quotes(name) + " cannot be added");
  Segment seg;
  seg.id = static_cast<std::uint16_t>(id);
  seg.name = std::move(name);
  seg.colour_rgba = colour ? *colour : default_colour(seg.id);
  seg.interest_label = interest_label;
  s.segments.push_back(std::move(seg));
  if (index) index->appended(s.segments.back(), s.segments.size() - 1);
  return static_cast<std::uint16_t>(id);
}

EditRecord set_interest_label_of(Segmentation& s, const SegmentIndex* index, std::uint16_t id, int interest_label) {
  Segment& seg = existing(s, index, id, "set_interest_label");
  check_label(interest_label, s.label_count, {}, "interest_label");
  Segment before = seg;
  seg.interest_label = interest_label;
  return segment_change(s, seg, std::move(before),
                        "set the interest label of " + in_quotes(seg.name) + " to " + std::to_string(interest_label));
}

EditRecord set_colour_of(Segmentation& s, const SegmentIndex* index, std::uint16_t id, const Rgba& colour) {
  Segment& seg = existing(s, index, id, "set_colour");
  check_colour(colour, {}, "colour");
  Segment before = seg;
  seg.colour_rgba = colour;
  return segment_change(s, seg, std::move(before), "set the colour of " + in_quotes(seg.name));
}

EditRecord set_name_of(Segmentation& s, SegmentIndex* index, std::uint16_t id, std::string name) {
  Segment& seg = existing(s, index, id, "set_name");
  check_segment_name(name, {}, "name");
  if (const Segment* other = lookup(s, index, name); other && other->id != id)
    throw InputError({}, "name", "a segment named " + in_quotes(name) + " exists already");
  Segment before = seg;
  seg.name = std::move(name);
  if (index) index->renamed(before.name, seg);
  return segment_change(s, seg, before, "rename " + in_quotes(before.name) + " to " + in_quotes(seg.name));
}

EditRecord set_parent_of(Segmentation& s, SegmentIndex* index, std::uint16_t id, std::uint16_t parent) {
  Segment& seg = existing(s, index, id, "set_parent");
  if (parent != 0) {
    const Segment* p = lookup(s, index, parent);
    if (!p) throw InputError({}, "parent", "no segment has id " + std::to_string(parent));
    if (would_cycle(s, index, id, parent))
      throw InputError({}, "parent", in_quotes(p->name) + " cannot be the parent of " + in_quotes(seg.name) + ": that would make a loop");
  }
  Segment before = seg;
  seg.parent = parent;
  if (index) index->reparented(before.parent, parent);
  return segment_change(s, seg, std::move(before), "set the parent of " + in_quotes(seg.name));
}

EditRecord assign_region_to(Segmentation& s, const SegmentIndex* index, const Region& region, std::uint16_t segment_id) {
  check_region_grid(s, region, "assign_region");
  const Segment& seg = existing(s, index, segment_id, "assign_region");
  EditRecord r;
  std::map<std::uint16_t, std::int64_t> taken;
  const Box3 b = clipped_bounds(region, s.labels.size());
  if (!b.empty()) {
    const auto mask = region.mask.data();
    auto labels = s.labels.data();
    for (std::int64_t z = b.lo.z; z < b.hi.z; ++z)
      for (std::int64_t y = b.lo.y; y < b.hi.y; ++y) {
        const std::int64_t row = s.labels.index(0, y, z);
        for (std::int64_t x = b.lo.x; x < b.hi.x; ++x) {
          const auto i = static_cast<std::size_t>(row + x);
          if (!mask[i]) continue;
          const std::uint16_t old = labels[i];
          if (old == segment_id) continue;
          if (old != 0) ++taken[old];
          append_voxel_change(r.runs, row + x, old, segment_id);
          labels[i] = segment_id;
          ++r.voxels_changed;
        }
      }
  }
  r.taken_from.assign(taken.begin(), taken.end());
  r.runs.shrink_to_fit();
  std::int64_t moved = 0;
  for (const auto& [id, n] : r.taken_from) moved += n;
  r.description = "assign " + std::to_string(r.voxels_changed) + " voxels to " + in_quotes(seg.name) +
                  (moved ? " (" + std::to_string(moved) + " taken from other segments)" : "");
  return r;
}

EditRecord remove_region_from(Segmentation& s, const SegmentIndex* index, const Region& region, std::uint16_t segment_id) {
  check_region_grid(s, region, "remove_region");
  const Segment& seg = existing(s, index, segment_id, "remove_region");
  EditRecord r;
  const Box3 b = clipped_bounds(region, s.labels.size());
  if (!b.empty()) {
    const auto mask = region.mask.data();
    auto labels = s.labels.data();
    for (std::int64_t z = b.lo.z; z < b.hi.z; ++z)
      for (std::int64_t y = b.lo.y; y < b.hi.y; ++y) {
        const std::int64_t row = s.labels.index(0, y, z);
        for (std::int64_t x = b.lo.x; x < b.hi.x; ++x) {
          const auto i = static_cast<std::size_t>(row + x);
          if (!mask[i] || labels[i] != segment_id) continue;
          append_voxel_change(r.runs, row + x, segment_id, 0);
          labels[i] = 0;
          ++r.voxels_changed;
        }
      }
  }
  r.runs.shrink_to_fit();
  r.description = "remove " + std::to_string(r.voxels_changed) + " voxels from " + in_quotes(seg.name);
  return r;
}

EditRecord delete_segment_of(Segmentation& s, SegmentIndex* index, std::uint16_t segment_id) {
  const Segment gone = existing(s, index, segment_id, "delete_segment");
  EditRecord r;
  r.description = "delete segment " + in_quotes(gone.name);
  r.changes_table = true;
  r.table_before = s.segments;

  auto labels = s.labels.data();
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == segment_id) {
      append_voxel_change(r.runs, static_cast<std::int64_t>(i), segment_id, 0);
      labels[i] = 0;
      ++r.voxels_changed;
    }
  r.runs.shrink_to_fit();

  std::erase_if(s.segments, [&](const Segment& x) { return x.id == segment_id; });
  for (Segment& x : s.segments)
    if (x.parent == segment_id) x.parent = gone.parent;
  if (index) index->erased(gone, s.segments);
  r.table_after = s.segments;
  r.description += " (" + std::to_string(r.voxels_changed) + " voxels)";
  return r;
}

}  // namespace

std::uint16_t add_segment(Segmentation& s, std::string name, std::optional<Rgba> colour, int interest_label) {
  return add_segment_to(s, nullptr, std::move(name), colour, interest_label);
}
EditRecord set_interest_label(Segmentation& s, std::uint16_t id, int interest_label) {
  return set_interest_label_of(s, nullptr, id, interest_label);
}
EditRecord set_colour(Segmentation& s, std::uint16_t id, const Rgba& colour) { return set_colour_of(s, nullptr, id, colour); }
EditRecord set_name(Segmentation& s, std::uint16_t id, std::string name) { return set_name_of(s, nullptr, id, std::move(name)); }
EditRecord set_parent(Segmentation& s, std::uint16_t id, std::uint16_t parent) { return set_parent_of(s, nullptr, id, parent); }
EditRecord assign_region(Segmentation& s, const Region& region, std::uint16_t segment_id) {
  return assign_region_to(s, nullptr, region, segment_id);
}
EditRecord remove_region(Segmentation& s, const Region& region, std::uint16_t segment_id) {
  return remove_region_from(s, nullptr, region, segment_id);
}
EditRecord delete_segment(Segmentation& s, std::uint16_t segment_id) { return delete_segment_of(s, nullptr, segment_id); }

std::uint16_t add_segment(Segmentation& s, SegmentIndex& index, std::string name, std::optional<Rgba> colour, int interest_label) {
  return add_segment_to(s, usable(index), std::move(name), colour, interest_label);
}
EditRecord set_interest_label(Segmentation& s, SegmentIndex& index, std::uint16_t id, int interest_label) {
  return set_interest_label_of(s, usable(index), id, interest_label);
}
EditRecord set_colour(Segmentation& s, SegmentIndex& index, std::uint16_t id, const Rgba& colour) {
  return set_colour_of(s, usable(index), id, colour);
}
EditRecord set_name(Segmentation& s, SegmentIndex& index, std::uint16_t id, std::string name) {
  return set_name_of(s, usable(index), id, std::move(name));
}
EditRecord set_parent(Segmentation& s, SegmentIndex& index, std::uint16_t id, std::uint16_t parent) {
  return set_parent_of(s, usable(index), id, parent);
}
EditRecord assign_region(Segmentation& s, const SegmentIndex& index, const Region& region, std::uint16_t segment_id) {
  return assign_region_to(s, usable(index), region, segment_id);
}
EditRecord remove_region(Segmentation& s, const SegmentIndex& index, const Region& region, std::uint16_t segment_id) {
  return remove_region_from(s, usable(index), region, segment_id);
}
EditRecord delete_segment(Segmentation& s, SegmentIndex& index, std::uint16_t segment_id) {
  return delete_segment_of(s, usable(index), segment_id);
}

void set_label_count(Segmentation& s, int label_count) {
  if (label_count < 1 || label_count > kMaxLabelCount)
    throw InputError({}, "label_count", "must lie in 1.." + std::to_string(kMaxLabelCount) + ", found " + std::to_string(label_count));
  for (const Segment& seg : s.segments)
    if (seg.interest_label > label_count)
      throw InputError({}, "label_count",
                       "segment " + in_quotes(seg.name) + " has interest label " + std::to_string(seg.interest_label) +
                           ", above the new count " + std::to_string(label_count));
  s.label_count = label_count;
}

EditRecord table_edit(std::vector<Segment> before, const Segmentation& after, std::string description) {
  EditRecord r;
  r.description = std::move(description);
  r.changes_table = true;
  r.table_before = std::move(before);
  r.table_after = after.segments;
  return r;
}

EditRecord table_append_edit(const Segmentation& after, std::size_t first, std::string description) {
  if (first > after.segments.size())
    throw Error("table_append_edit: the table holds " + std::to_string(after.segments.size()) + " segments, not " +
                std::to_string(first) + " or more");
  EditRecord r;
  r.description = std::move(description);
  r.changes_table = true;
  r.table_at = first;
  r.table_after.assign(after.segments.begin() + static_cast<std::ptrdiff_t>(first), after.segments.end());
  return r;
}

std::map<std::uint16_t, std::int64_t> segment_voxel_counts(const Segmentation& s) {
  std::vector<std::int64_t> counts(65536, 0);
  for (const std::uint16_t v : s.labels.data()) ++counts[v];
  std::map<std::uint16_t, std::int64_t> out;
  for (const Segment& seg : s.segments) out[seg.id] = counts[seg.id];
  for (std::size_t v = 1; v < counts.size(); ++v)
    if (counts[v]) out[static_cast<std::uint16_t>(v)] = counts[v];
  return out;
}

Eigen::Affine3d world_from_voxel(const Segmentation& s) {
  return affine_from_geometry(s.spacing_mm, s.direction, s.origin_mm);
}

Segmentation place_on_volume_grid(const Segmentation& s, const Volume& volume, const std::filesystem::path& file) {
  if (s.labels.size() == volume.size() && (s.origin_mm - volume.origin_mm).cwiseAbs().maxCoeff() <= kTolerance) {
    check_matches(s, volume, file);
    return s;
  }
  check_axes_match(s, volume, file);
  const Eigen::Vector3d offset =
      (volume.direction.transpose() * (s.origin_mm - volume.origin_mm)).cwiseQuotient(volume.spacing_mm);
  const Eigen::Vector3d rounded = offset.array().round().matrix();
  if ((offset - rounded).cwiseAbs().maxCoeff() * volume.spacing_mm.maxCoeff() > kTolerance)
    throw InputError(file, "origin",
                     "the label volume's origin " + vector_text(s.origin_mm) + " mm lies between the voxels of " +
                         source_name(volume) + " (offset " +
                         vector_text(offset) + " voxels)");
  const Index3 o{static_cast<std::int64_t>(rounded.x()), static_cast<std::int64_t>(rounded.y()),
                 static_cast<std::int64_t>(rounded.z())};
  Segmentation out = make_segmentation(volume);
  out.segments = s.segments;
  out.label_count = s.label_count;
  const Size3 n = s.labels.size();
  std::int64_t outside = 0;
  for (std::int64_t z = 0; z < n.z; ++z)
    for (std::int64_t y = 0; y < n.y; ++y)
      for (std::int64_t x = 0; x < n.x; ++x) {
        const std::uint16_t v = s.labels(x, y, z);
        if (!v) continue;
        if (!out.labels.contains(x + o.x, y + o.y, z + o.z)) {
          ++outside;
          continue;
        }
        out.labels(x + o.x, y + o.y, z + o.z) = v;
      }
  if (outside)
    throw InputError(file, "origin",
                     std::to_string(outside) + " labelled voxels lie outside the volume's grid (the labels are shifted by " +
                         to_string(o) + " voxels)");
  return out;
}

std::string to_string(const Segment& seg) {
  const auto& c = seg.colour_rgba;
  return std::to_string(seg.id) + " " + in_quotes(seg.name) + " label " + std::to_string(seg.interest_label) + " colour (" +
         number_text(c[0]) + ", " + number_text(c[1]) + ", " + number_text(c[2]) + ", " + number_text(c[3]) +
         ") parent " + std::to_string(seg.parent);
}

}  // namespace siv
