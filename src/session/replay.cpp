// Replaying a session's operation list on a volume (thesis 5.3: grow, then add the region to a segment).
#include "session/replay.h"

#include <cstdio>

#include "core/error.h"

namespace siv {
namespace {

Segment& segment_named(Segmentation& s, const std::string& name, const std::filesystem::path& file,
                       const std::string& where) {
  Segment* seg = find_segment_by_name(s, name);
  if (!seg) throw InputError(file, where, "no segment named \"" + name + "\" (create it first)");
  return *seg;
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

void apply_operation(const Operation& op, const Volume& volume, Segmentation& s, ReplayContext& c,
                     const std::filesystem::path& file, const std::string& where) {
  std::visit(
      [&](const auto& o) {
        using T = std::decay_t<decltype(o)>;
        if constexpr (std::is_same_v<T, GrowOp>) {
          std::uint16_t id = 0;
          if (o.mode == GrowMode::New) {
            if (find_segment_by_name(s, o.segment))
              throw InputError(file, where, "segment \"" + o.segment + "\" exists already");
            const auto before = s.segments;
            id = add_segment(s, o.segment);
            push(c, table_edit(before, s, "create \"" + o.segment + "\""));
          } else {
            id = segment_named(s, o.segment, file, where).id;
          }
          grow_region(volume, grow_params(o, where), c.region, c.workspace);
          EditRecord r = o.mode == GrowMode::Remove ? remove_region(s, c.region, id) : assign_region(s, c.region, id);
          say(c, std::string(o.mode == GrowMode::Remove ? "remove " : "grow ") + to_string(o.seed) + " " +
                     (o.mode == GrowMode::Remove ? "from" : "into") + " \"" + o.segment + "\": seed value " +
                     value_text(c.region.seed_value) + (volume.unit.empty() ? "" : " " + volume.unit) + ", " +
                     std::to_string(c.region.voxel_count) + " voxels" +
                     (o.range ? " in " + value_text((*o.range)[0]) + ".." + value_text((*o.range)[1])
                              : " within +-" + value_text(o.tolerance.value_or(0))) +
                     ", " + std::to_string(r.voxels_changed) + " changed");
          push(c, std::move(r));
        } else if constexpr (std::is_same_v<T, CreateSegmentOp>) {
          if (find_segment_by_name(s, o.name)) throw InputError(file, where, "segment \"" + o.name + "\" exists already");
          const auto before = s.segments;
          const std::uint16_t id = add_segment(s, o.name, o.colour, o.interest_label);
          if (!o.parent.empty()) set_parent(s, id, segment_named(s, o.parent, file, where).id);
          push(c, table_edit(before, s, "create \"" + o.name + "\""));
          say(c, "segment \"" + o.name + "\": interest label " + std::to_string(o.interest_label));
        } else if constexpr (std::is_same_v<T, SetLabelOp>) {
          push(c, set_interest_label(s, segment_named(s, o.segment, file, where).id, o.interest_label));
        } else if constexpr (std::is_same_v<T, SetColourOp>) {
          push(c, set_colour(s, segment_named(s, o.segment, file, where).id, o.colour));
        } else if constexpr (std::is_same_v<T, RenameOp>) {
          push(c, set_name(s, segment_named(s, o.segment, file, where).id, o.name));
        } else if constexpr (std::is_same_v<T, SetParentOp>) {
          const std::uint16_t parent = o.parent.empty() ? 0 : segment_named(s, o.parent, file, where).id;
          push(c, set_parent(s, segment_named(s, o.segment, file, where).id, parent));
        } else if constexpr (std::is_same_v<T, DeleteSegmentOp>) {
          push(c, delete_segment(s, segment_named(s, o.segment, file, where).id));
          say(c, "deleted segment \"" + o.segment + "\"");
        }
      },
      op);
}

void apply_operations(const std::vector<Operation>& ops, const Volume& volume, Segmentation& segmentation,
                      ReplayContext& context, const std::filesystem::path& file) {
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const std::string where = "operations[" + std::to_string(i) + "]";
    try {
      apply_operation(ops[i], volume, segmentation, context, file, where);
    } catch (const InputError& e) {
      if (e.file() == file && e.field().rfind(where, 0) == 0) throw;
      throw InputError(file, where + " (" + std::string(operation_name(ops[i])) + ")", e.what());
    }
  }
}

}  // namespace siv
