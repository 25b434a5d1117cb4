// Multi-level undo and redo of segmentation edits, recorded as runs of changed voxels.
#include "segment/edit_history.h"

#include <algorithm>
#include <limits>

#include "core/error.h"

namespace siv {
namespace {

std::size_t segment_bytes(const Segment& s) {
  std::size_t n = sizeof(Segment) + s.name.capacity() + s.slicer_id.capacity();
  for (const auto& [k, v] : s.tags) n += sizeof(std::pair<std::string, std::string>) + k.capacity() + v.capacity();
  return n;
}

enum class Direction { Undo, Redo };

void apply(Segmentation& s, const EditRecord& r, Direction d) {
  auto labels = s.labels.data();
  const auto count = static_cast<std::int64_t>(labels.size());
  const char* what = d == Direction::Undo ? "undo" : "redo";
  // Check everything before changing anything, so a failure leaves the segmentation as it was.
  const std::vector<Segment>& expected = d == Direction::Undo ? r.table_after : r.table_before;
  const std::vector<Segment>& wanted = d == Direction::Undo ? r.table_before : r.table_after;
  if (r.changes_table && (r.table_at > s.segments.size() || expected.size() > s.segments.size() - r.table_at ||
                          !std::equal(expected.begin(), expected.end(), s.segments.begin() + static_cast<std::ptrdiff_t>(r.table_at))))
    throw Error(std::string(what) + " of \"" + r.description + "\": the segment table does not hold the " +
                std::to_string(expected.size()) + " segments the record expects from position " + std::to_string(r.table_at) +
                " (was the table changed outside the edit history?)");
  for (const VoxelRun& run : r.runs) {
    if (run.start < 0 || run.length == 0 || run.start + run.length > count)
      throw Error(std::string(what) + ": the record's run at " + std::to_string(run.start) + " does not fit the labels");
    const std::uint16_t expect = d == Direction::Undo ? run.new_value : run.old_value;
    for (std::int64_t i = run.start; i < run.start + run.length; ++i)
      if (labels[static_cast<std::size_t>(i)] != expect)
        throw Error(std::string(what) + " of \"" + r.description + "\": voxel " + std::to_string(i) + " holds " +
                    std::to_string(labels[static_cast<std::size_t>(i)]) + ", the record expects " + std::to_string(expect) +
                    " (were the labels changed outside the edit history?)");
  }
  for (const VoxelRun& run : r.runs) {
    const std::uint16_t value = d == Direction::Undo ? run.old_value : run.new_value;
    std::fill_n(labels.begin() + run.start, run.length, value);
  }
  if (r.changes_table) {
    const auto at = s.segments.begin() + static_cast<std::ptrdiff_t>(r.table_at);
    const auto common = std::min(expected.size(), wanted.size());
    std::copy_n(wanted.begin(), common, at);
    if (wanted.size() > common)
      s.segments.insert(at + static_cast<std::ptrdiff_t>(common), wanted.begin() + static_cast<std::ptrdiff_t>(common), wanted.end());
    else
      s.segments.erase(at + static_cast<std::ptrdiff_t>(common), at + static_cast<std::ptrdiff_t>(expected.size()));
  }
}

}  // namespace

std::size_t EditRecord::memory_bytes() const {
  std::size_t n = sizeof(EditRecord) + description.capacity() + runs.capacity() * sizeof(VoxelRun) +
                  taken_from.capacity() * sizeof(taken_from[0]);
  for (const Segment& s : table_before) n += segment_bytes(s);
  for (const Segment& s : table_after) n += segment_bytes(s);
  return n;
}

void append_voxel_change(std::vector<VoxelRun>& runs, std::int64_t index, std::uint16_t old_value,
                         std::uint16_t new_value) {
  if (!runs.empty()) {
    VoxelRun& last = runs.back();
    if (last.start + last.length == index && last.old_value == old_value && last.new_value == new_value &&
        last.length < std::numeric_limits<std::uint32_t>::max()) {
      ++last.length;
      return;
    }
  }
  runs.push_back({index, 1, old_value, new_value});
}

void undo_edit(Segmentation& s, const EditRecord& r) { apply(s, r, Direction::Undo); }
void redo_edit(Segmentation& s, const EditRecord& r) { apply(s, r, Direction::Redo); }

bool EditHistory::push(EditRecord record) {
  if (record.empty()) return false;
  for (const EditRecord& r : redo_) memory_bytes_ -= r.memory_bytes();
  redo_.clear();
  record.runs.shrink_to_fit();
  memory_bytes_ += record.memory_bytes();
  undo_.push_back(std::move(record));
  enforce_cap();
  return true;
}

bool EditHistory::undo(Segmentation& s) {
  if (undo_.empty()) return false;
  undo_edit(s, undo_.back());
  redo_.push_back(std::move(undo_.back()));
  undo_.pop_back();
  return true;
}

bool EditHistory::redo(Segmentation& s) {
  if (redo_.empty()) return false;
  redo_edit(s, redo_.back());
  undo_.push_back(std::move(redo_.back()));
  redo_.pop_back();
  return true;
}

void EditHistory::set_memory_cap(std::size_t bytes) {
  memory_cap_ = bytes;
  enforce_cap();
}

void EditHistory::clear() {
  undo_.clear();
  redo_.clear();
  memory_bytes_ = 0;
}

void EditHistory::enforce_cap() {
  // Oldest undo records go first; the newest undo record stays even when it alone is over the cap.
  while (memory_bytes_ > memory_cap_ && undo_.size() > 1) {
    memory_bytes_ -= undo_.front().memory_bytes();
    undo_.pop_front();
    ++dropped_;
  }
  // Then redo records, the farthest from the present (the bottom of the stack) first.
  while (memory_bytes_ > memory_cap_ && !redo_.empty() && !(undo_.empty() && redo_.size() == 1)) {
    memory_bytes_ -= redo_.front().memory_bytes();
    redo_.erase(redo_.begin());
    ++dropped_;
  }
}

}  // namespace siv
