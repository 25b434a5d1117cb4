// Replaying a session's operation list on a volume (thesis 5.3: grow, then add the region to a segment).
#include "session/replay.h"

#include <cstdio>

#include "core/error.h"
#include "segment/segment_index.h"

namespace siv {
namespace {

// The segment with this name, looked up in the index when there is one (apply_operations), else found by a
// scan of the table (one operation); nullptr when there is none.
const Segment* find_named(const Segmentation& s, const SegmentIndex* index, const std::string& name) {
  if (!index) return find_segment_by_name(s, name);
  const std::ptrdiff_t at = index->position(name);
  return at < 0 ? nullptr : &s.segments[static_cast<std::size_t>(at)];
}

std::uint16_t segment_named(const Segmentation& s, const SegmentIndex* index, const std::string& name,
                            const std::filesystem::path& file, const std::string& where) {
  const Segment* seg = find_named(s, index, name);
  if (!seg) throw InputError(file, where, "no segment named \"" + name + "\" (create it first)");
  return seg->id;
}

std::string value_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void push(ReplayContext& c, EditRecord record) {
  if (c.history) c.history->push(std::move(record));
}

void say(const ReplayContext& c, const std::string& line) {
  if (c.report) c.report(line);
}

}  // namespace

GrowParams grow_params(const GrowOp& op, const std::string& where) {
  GrowParams p;
  p.seed = op.seed;
  if (op.range) {
    p.range = std::pair<double, double>((*op.range)[0], (*op.range)[1]);
  } else if (op.tolerance) {
    p.tolerance = *op.tolerance;
  } else {
    throw InputError("", where, "a grow needs a tolerance or a range");
  }
  p.connectivity = op.connectivity == 26 ? Connectivity::Full26 : Connectivity::Face6;
  p.clip = op.clip;
  return p;
}

namespace {

// One operation, with the segments looked up in `index` (exact, and kept up to date) or, when it is nullptr,
// by scanning the table.
void apply_one(const Operation& op, const Volume& volume, Segmentation& s, ReplayContext& c, SegmentIndex* index,
               const std::filesystem::path& file, const std::string& where) {
  // The table edits, through the index when there is one.
  const auto add = [&](std::string name, std::optional<Rgba> colour, int label) {
    return index ? add_segment(s, *index, std::move(name), colour, label) : add_segment(s, std::move(name), colour, label);
  };
  const auto parent_of = [&](std::uint16_t id, std::uint16_t parent) {
    return index ? set_parent(s, *index, id, parent) : set_parent(s, id, parent);
  };
  const auto named = [&](const std::string& name) { return segment_named(s, index, name, file, where); };
  std::visit(
      [&](const auto& o) {
        using T = std::decay_t<decltype(o)>;
        if constexpr (std::is_same_v<T, GrowOp>) {
          std::uint16_t id = 0;
          if (o.mode == GrowMode::New) {
            if (find_named(s, index, o.segment))
              throw InputError(file, where, "segment \"" + o.segment + "\" exists already");
            const std::size_t before = s.segments.size();
            id = add(o.segment, std::nullopt, kDefaultInterestLabel);
            push(c, table_append_edit(s, before, "create \"" + o.segment + "\""));
          } else {
            id = named(o.segment);
          }
          grow_region(volume, grow_params(o, where), c.region, c.workspace);
          EditRecord r = o.mode == GrowMode::Remove
                             ? (index ? remove_region(s, *index, c.region, id) : remove_region(s, c.region, id))
                             : (index ? assign_region(s, *index, c.region, id) : assign_region(s, c.region, id));
          say(c, std::string(o.mode == GrowMode::Remove ? "remove " : "grow ") + to_string(o.seed) + " " +
                     (o.mode == GrowMode::Remove ? "from" : "into") + " \"" + o.segment + "\": seed value " +
                     value_text(c.region.seed_value) + (volume.unit.empty() ? "" : " " + volume.unit) + ", " +
                     std::to_string(c.region.voxel_count) + " voxels" +
                     (o.range ? " in " + value_text((*o.range)[0]) + ".." + value_text((*o.range)[1])
                              : " within +-" + value_text(o.tolerance.value_or(0))) +
                     ", " + std::to_string(r.voxels_changed) + " changed");
          push(c, std::move(r));
        } else if constexpr (std::is_same_v<T, CreateSegmentOp>) {
          if (find_named(s, index, o.name)) throw InputError(file, where, "segment \"" + o.name + "\" exists already");
          const std::size_t before = s.segments.size();
          const std::uint16_t id = add(o.name, o.colour, o.interest_label);
          if (!o.parent.empty()) parent_of(id, named(o.parent));
          push(c, table_append_edit(s, before, "create \"" + o.name + "\""));
          say(c, "segment \"" + o.name + "\": interest label " + std::to_string(o.interest_label));
        } else if constexpr (std::is_same_v<T, SetLabelOp>) {
          const std::uint16_t id = named(o.segment);
          push(c, index ? set_interest_label(s, *index, id, o.interest_label) : set_interest_label(s, id, o.interest_label));
        } else if constexpr (std::is_same_v<T, SetColourOp>) {
          const std::uint16_t id = named(o.segment);
          push(c, index ? set_colour(s, *index, id, o.colour) : set_colour(s, id, o.colour));
        } else if constexpr (std::is_same_v<T, RenameOp>) {
          const std::uint16_t id = named(o.segment);
          push(c, index ? set_name(s, *index, id, o.name) : set_name(s, id, o.name));
        } else if constexpr (std::is_same_v<T, SetParentOp>) {
          const std::uint16_t parent = o.parent.empty() ? 0 : named(o.parent);
          push(c, parent_of(named(o.segment), parent));
        } else if constexpr (std::is_same_v<T, DeleteSegmentOp>) {
          const std::uint16_t id = named(o.segment);
          push(c, index ? delete_segment(s, *index, id) : delete_segment(s, id));
          say(c, "deleted segment \"" + o.segment + "\"");
        }
      },
      op);
}

}  // namespace

void apply_operation(const Operation& op, const Volume& volume, Segmentation& s, ReplayContext& c,
                     const std::filesystem::path& file, const std::string& where) {
  apply_one(op, volume, s, c, nullptr, file, where);
}

void apply_operations(const std::vector<Operation>& ops, const Volume& volume, Segmentation& segmentation,
                      ReplayContext& context, const std::filesystem::path& file) {
  // One index for the whole list: each operation finds its segments in O(1), not by a scan of the table.
  SegmentIndex index(segmentation.segments);
  SegmentIndex* const usable = index.is_exact() ? &index : nullptr;
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const std::string where = "operations[" + std::to_string(i) + "]";
    try {
      apply_one(ops[i], volume, segmentation, context, usable, file, where);
    } catch (const InputError& e) {
      if (e.file() == file && e.field().rfind(where, 0) == 0) throw;
      throw InputError(file, where + " (" + std::string(operation_name(ops[i])) + ")", e.what());
    }
  }
}

}  // namespace siv
