// An index of a segment table by id and by name, with its free ids and each segment's child count, so that
// loops over many segments or operations find a segment in O(1) instead of scanning the table (issue 16:
// replaying 65535 creates scanned and copied the table per create, 4.5 min to over 15 min on 2 cores; through
// the index 21 ms, bench/segment_table_bench). Header-only: each method is a few lines.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "segment/segmentation.h"

namespace siv {

// Describes the table it was built from, as changed since by the functions that take it (the overloads of
// segmentation.h with a SegmentIndex&), and by nothing else: after any other change to `segments`, build it
// again, since it cannot notice one. It indexes only a valid table (is_exact: ids and names unique, no loop
// of parents); the overloads that take an index scan the table, as the plain functions do, when it is not.
class SegmentIndex {
 public:
  SegmentIndex() { position_.assign(kIds, -1); child_count_.assign(kIds, 0); }
  // O(segments).
  explicit SegmentIndex(const std::vector<Segment>& segments) : SegmentIndex() {
    by_name_.reserve(segments.size());
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const Segment& seg = segments[i];
      const bool new_name = by_name_.emplace(seg.name, seg.id).second;
      if (seg.id == 0 || position_[seg.id] >= 0 || !new_name) is_exact_ = false;
      if (position_[seg.id] < 0) position_[seg.id] = static_cast<std::int32_t>(i);
      if (seg.id != 0) mark(seg.id, true);
      ++child_count_[seg.parent];
    }
    for (const bool loops : parent_loops(segments)) is_exact_ = is_exact_ && !loops;
  }

  // False when the table it was built from repeats an id or a name or has a loop of parents.
  bool is_exact() const { return is_exact_; }

  // Position in the table of the segment with this id / name; -1 when there is none.
  std::ptrdiff_t position(std::uint16_t id) const { return position_[id]; }
  std::ptrdiff_t position(const std::string& name) const {
    const auto it = by_name_.find(name);
    return it == by_name_.end() ? -1 : position_[it->second];
  }
  // The lowest id in 1..65535 no segment has; 0 when all are taken. O(1): two levels of 64-bit words.
  std::uint16_t lowest_free_id() const {
    for (std::size_t w = 0; w < full_.size(); ++w) {
      if (full_[w] == ~std::uint64_t{0}) continue;
      const std::size_t word = w * 64 + static_cast<std::size_t>(std::countr_one(full_[w]));
      const std::size_t id = word * 64 + static_cast<std::size_t>(std::countr_one(taken_[word]));
      return static_cast<std::uint16_t>(id);  // id 0 is marked taken, so this is never 0
    }
    return 0;
  }
  // How many segments name this one as their parent.
  std::uint32_t child_count(std::uint16_t id) const { return child_count_[id]; }

  // Keeping up with the table: `segment` was appended at position `position` (the table's end).
  void appended(const Segment& segment, std::size_t position) {
    position_[segment.id] = static_cast<std::int32_t>(position);
    by_name_.emplace(segment.name, segment.id);
    mark(segment.id, true);
    ++child_count_[segment.parent];
  }
  void renamed(const std::string& old_name, const Segment& segment) {
    by_name_.erase(old_name);
    by_name_.emplace(segment.name, segment.id);
  }
  void reparented(std::uint16_t old_parent, std::uint16_t new_parent) {
    --child_count_[old_parent];
    ++child_count_[new_parent];
  }
  // `segment` (with its parent) was erased from `segments`, and its children took its parent.
  void erased(const Segment& segment, const std::vector<Segment>& segments) {
    const auto at = static_cast<std::size_t>(position_[segment.id]);
    by_name_.erase(segment.name);
    position_[segment.id] = -1;
    mark(segment.id, false);
    --child_count_[segment.parent];
    child_count_[segment.parent] += child_count_[segment.id];
    child_count_[segment.id] = 0;
    for (std::size_t i = at; i < segments.size(); ++i) position_[segments[i].id] = static_cast<std::int32_t>(i);
  }

 private:
  static constexpr std::size_t kIds = 65536;

  void mark(std::uint16_t id, bool taken) {
    const std::size_t word = id / 64, bit = id % 64;
    if (taken) taken_[word] |= std::uint64_t{1} << bit;
    else taken_[word] &= ~(std::uint64_t{1} << bit);
    if (taken_[word] == ~std::uint64_t{0}) full_[word / 64] |= std::uint64_t{1} << (word % 64);
    else full_[word / 64] &= ~(std::uint64_t{1} << (word % 64));
  }

  std::vector<std::int32_t> position_;        // by id; -1 = no segment has it
  std::vector<std::uint32_t> child_count_;    // by id: segments whose parent it is (index 0: those without)
  std::unordered_map<std::string, std::uint16_t> by_name_;  // name -> id
  std::array<std::uint64_t, kIds / 64> taken_{1};           // bit per id; id 0 (no segment) counts as taken
  std::array<std::uint64_t, kIds / 64 / 64> full_{};        // bit per word of taken_: all 64 ids taken
  bool is_exact_ = true;
};

}  // namespace siv
