// Multi-level undo and redo of segmentation edits (the thesis had one level, 5.3.2). An edit is recorded as
// the runs of voxels it changed, not a copy of the volume, so a region's record grows with the rows it
// touches; table changes keep the part of the segment table they changed, before and after (one segment for
// a rename, a few hundred bytes; the whole table for a delete).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "segment/segmentation.h"

namespace siv {

// A maximal run of consecutive linear voxel indices (x fastest) that all held old_value and now hold
// new_value.
struct VoxelRun {
  std::int64_t start = 0;     // linear index of the first voxel
  std::uint32_t length = 0;   // voxels, >= 1
  std::uint16_t old_value = 0;
  std::uint16_t new_value = 0;
  friend bool operator==(const VoxelRun&, const VoxelRun&) = default;
};

struct EditRecord {
  std::string description;        // for people: "assign 1234 voxels to \"skull\""
  std::vector<VoxelRun> runs;     // ascending start, disjoint
  bool changes_table = false;     // the table changed: table_before/table_after hold the part that did,
  std::size_t table_at = 0;       // from this position of the table (0 and the whole table for a delete);
  std::vector<Segment> table_before, table_after;  // the segments outside that part are left as they were
  std::int64_t voxels_changed = 0;  // sum of the run lengths
  // Voxels the edit took from other segments (assign_region), as (segment id, count), ascending id.
  std::vector<std::pair<std::uint16_t, std::int64_t>> taken_from;

  bool empty() const { return runs.empty() && !changes_table; }
  std::size_t memory_bytes() const;  // heap and inline bytes this record holds
};

// Appends voxel `index` changing old -> new to `runs`, extending the last run when it continues it.
// Indices must come in ascending order.
void append_voxel_change(std::vector<VoxelRun>& runs, std::int64_t index, std::uint16_t old_value,
                         std::uint16_t new_value);

// Reverts (undo_edit) or re-applies (redo_edit) one record. Checks first that every recorded voxel holds
// the value the record expects (new for undo, old for redo), and the table the segments it expects there,
// and throws Error without changing anything if not, since then the segmentation was edited behind the
// history's back.
void undo_edit(Segmentation& segmentation, const EditRecord& record);
void redo_edit(Segmentation& segmentation, const EditRecord& record);

inline constexpr std::size_t kDefaultHistoryMemoryCap = std::size_t{256} << 20;  // 256 MiB

class EditHistory {
 public:
  explicit EditHistory(std::size_t memory_cap_bytes = kDefaultHistoryMemoryCap) : memory_cap_(memory_cap_bytes) {}

  // Records an edit that has already been applied. Clears the redo stack. Empty records are ignored
  // (returns false). When the records exceed the memory cap, the oldest are dropped; the newest record is
  // always kept, even alone over the cap.
  bool push(EditRecord record);

  // Reverts the newest edit / re-applies the newest undone edit; false if there is none. Throws Error as
  // undo_edit/redo_edit (the history is then unchanged).
  bool undo(Segmentation& segmentation);
  bool redo(Segmentation& segmentation);

  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  std::size_t undo_count() const { return undo_.size(); }
  std::size_t redo_count() const { return redo_.size(); }
  const EditRecord* next_undo() const { return undo_.empty() ? nullptr : &undo_.back(); }
  const EditRecord* next_redo() const { return redo_.empty() ? nullptr : &redo_.back(); }

  std::size_t memory_bytes() const { return memory_bytes_; }  // of all undo and redo records
  std::size_t memory_cap() const { return memory_cap_; }
  void set_memory_cap(std::size_t bytes);  // drops oldest records at once if needed
  std::size_t dropped_count() const { return dropped_; }  // records dropped for the cap so far

  void clear();

 private:
  void enforce_cap();

  std::deque<EditRecord> undo_;   // oldest first
  std::vector<EditRecord> redo_;  // most recently undone last
  std::size_t memory_cap_;
  std::size_t memory_bytes_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace siv
