// Segments and interest labels (thesis 4.2, 5.3.2, 5.4): a label volume on the scanned volume's grid that
// says which segment each voxel belongs to (at most one), and the segment table with each segment's name,
// colour, interest label and parent (the thesis's hierarchy, 8.1). The edits return an EditRecord of the
// voxels they changed, so EditHistory (edit_history.h) can undo and redo them cheaply.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/array3.h"
#include "segment/region.h"
#include "volume/volume.h"

namespace siv {

inline constexpr int kDefaultInterestLabel = 3;  // thesis 5.4: "all segments are assigned a default interest label of 3"
inline constexpr int kDefaultLabelCount = 5;     // thesis 5.4: five labels, "a completely arbitrary decision"
inline constexpr int kMaxLabelCount = 255;       // the largest label count SIV accepts

using Rgba = std::array<float, 4>;  // display colour, red green blue opacity, each in [0, 1]

struct Segment {
  std::uint16_t id = 0;              // the value its voxels hold in Segmentation::labels, 1..65535
  std::string name;                  // unique in the segmentation, non-empty, no control characters
  Rgba colour_rgba{1, 1, 1, 1};      // chosen by the user (default_colour(id) when not)
  int interest_label = kDefaultInterestLabel;  // 1..Segmentation::label_count
  std::uint16_t parent = 0;          // id of the parent segment; 0 = none (no cycles)
  std::string slicer_id;             // 3D Slicer's segment ID ("Segment_1") when read from a .seg.nrrd; empty = none
  std::vector<std::pair<std::string, std::string>> tags;  // other tags (Slicer's terminology, status), kept in order
  friend bool operator==(const Segment&, const Segment&) = default;
};

struct Segmentation {
  Array3<std::uint16_t> labels;  // the volume's grid, x fastest; segment id per voxel, 0 = none
  // The geometry the labels live on, copied from the volume (world = LPS mm, as Volume).
  Eigen::Vector3d spacing_mm = Eigen::Vector3d::Ones();
  Eigen::Vector3d origin_mm = Eigen::Vector3d::Zero();
  Eigen::Matrix3d direction = Eigen::Matrix3d::Identity();
  std::vector<Segment> segments;  // the segment table, in the user's order
  int label_count = kDefaultLabelCount;  // interest labels run 1..label_count
};

struct EditRecord;    // edit_history.h (included at the end of this file)
class SegmentIndex;  // segment_index.h: lookups by id and name in O(1), for loops over many segments

// An empty segmentation (all voxels 0, no segments) on the volume's grid and geometry.
Segmentation make_segmentation(const Volume& volume);

// Throws InputError naming `file` and the field that differs ("size", "spacing", "origin", "direction")
// unless the labels have the volume's size and, within 1e-4 (mm, or unitless for the direction cosines),
// its spacing, origin and direction. `file` is the segmentation's file (may be empty).
void check_matches(const Segmentation& segmentation, const Volume& volume, const std::filesystem::path& file);

// Checks every invariant: ids unique in 1..65535, names unique and valid, colours finite in [0, 1], interest
// labels in 1..label_count, parents exist without cycles, every nonzero voxel names a segment, geometry
// finite with positive spacing and a non-singular direction. Throws InputError naming `file` and the
// segment ("segments[2].interest_label"). O(segments + voxels).
void check_segmentation(const Segmentation& segmentation, const std::filesystem::path& file);

// For each segment of the table, in its order: does walking up from it through the parents reach a loop
// (the segment lies on a loop of parents or below one)? A parent that names no segment ends the walk; with
// repeated ids the first segment holding the id is its parent. O(segments).
std::vector<bool> parent_loops(const std::vector<Segment>& segments);

// Lookup; nullptr when absent. Each scans the table: in a loop, look up in a SegmentIndex instead.
const Segment* find_segment(const Segmentation& segmentation, std::uint16_t id);
Segment* find_segment(Segmentation& segmentation, std::uint16_t id);
const Segment* find_segment_by_name(const Segmentation& segmentation, const std::string& name);
Segment* find_segment_by_name(Segmentation& segmentation, const std::string& name);

// The colour a segment gets when the user gives none: a fixed palette of twelve muted, distinguishable
// colours (Paul Tol's "muted" and "light" schemes), cycled by id; opacity 1.
Rgba default_colour(std::uint16_t id);

// `wanted` if no segment has that name, else `wanted (2)`, `wanted (3)`, ... (for files with repeated names).
std::string unique_segment_name(const Segmentation& segmentation, const std::string& wanted);
std::string unique_segment_name(const SegmentIndex& index, const std::string& wanted);  // the table's index

// Throws InputError (field "name") unless `name` is non-empty and holds no control characters.
void check_segment_name(const std::string& name, const std::filesystem::path& file, const std::string& field);

// Adds a segment with the lowest free id and returns that id. Throws InputError (no file; field "name",
// "colour" or "interest_label") for an empty, invalid or taken name, a colour component outside [0, 1]
// or not finite, or a label outside 1..label_count, and (field "id") when all 65535 ids are taken (the labels
// are 16-bit). To undo it, push table_append_edit(segmentation, the table's size before).
std::uint16_t add_segment(Segmentation& segmentation, std::string name, std::optional<Rgba> colour = std::nullopt,
                          int interest_label = kDefaultInterestLabel);

// Table edits; each validates like add_segment (InputError; Error for an unknown id) and returns the record,
// which holds the changed segment only (EditRecord::table_at).
EditRecord set_interest_label(Segmentation& segmentation, std::uint16_t id, int interest_label);
EditRecord set_colour(Segmentation& segmentation, std::uint16_t id, const Rgba& colour);
EditRecord set_name(Segmentation& segmentation, std::uint16_t id, std::string name);
// parent 0 = none; the parent must exist and must not be the segment or one of its descendants.
EditRecord set_parent(Segmentation& segmentation, std::uint16_t id, std::uint16_t parent);

// Changes the number of interest labels (1..kMaxLabelCount); throws InputError (field "label_count") if a
// segment's label would fall outside the new range.
void set_label_count(Segmentation& segmentation, int label_count);

// The region's voxels become `segment_id`, whatever they held: voxels move from other segments, and the
// record counts them (taken_from). Only the region's bounds are visited. Throws Error if the region's
// mask is not on the labels' grid or the segment does not exist.
EditRecord assign_region(Segmentation& segmentation, const Region& region, std::uint16_t segment_id);

// The region's voxels that belong to `segment_id` become 0. Only the region's bounds are visited.
EditRecord remove_region(Segmentation& segmentation, const Region& region, std::uint16_t segment_id);

// Removes the segment: its voxels become 0 and its children take its parent. Visits every voxel; the record
// holds the whole table before and after.
EditRecord delete_segment(Segmentation& segmentation, std::uint16_t segment_id);

// The same edits looking segments up in `index` (which must describe segmentation.segments, and is kept up to
// date) instead of scanning the table: O(1) per edit but for delete_segment's voxels and table, and
// set_parent's walk up from the new parent when the segment has children. Same checks, errors and records.
std::uint16_t add_segment(Segmentation& segmentation, SegmentIndex& index, std::string name,
                          std::optional<Rgba> colour = std::nullopt, int interest_label = kDefaultInterestLabel);
EditRecord set_interest_label(Segmentation& segmentation, SegmentIndex& index, std::uint16_t id, int interest_label);
EditRecord set_colour(Segmentation& segmentation, SegmentIndex& index, std::uint16_t id, const Rgba& colour);
EditRecord set_name(Segmentation& segmentation, SegmentIndex& index, std::uint16_t id, std::string name);
EditRecord set_parent(Segmentation& segmentation, SegmentIndex& index, std::uint16_t id, std::uint16_t parent);
EditRecord assign_region(Segmentation& segmentation, const SegmentIndex& index, const Region& region, std::uint16_t segment_id);
EditRecord remove_region(Segmentation& segmentation, const SegmentIndex& index, const Region& region, std::uint16_t segment_id);
EditRecord delete_segment(Segmentation& segmentation, SegmentIndex& index, std::uint16_t segment_id);

// A record of a table change (add_segment, or several changes at once): the table before and now.
EditRecord table_edit(std::vector<Segment> before, const Segmentation& after, std::string description);
// A record of segments appended at positions `first`.. of the table (add_segment, then edits of the new
// segments only): O(appended segments), where table_edit copies the whole table twice.
EditRecord table_append_edit(const Segmentation& after, std::size_t first, std::string description);

// Voxels per segment id: every segment in the table (0 if empty) and any id found in the labels.
std::map<std::uint16_t, std::int64_t> segment_voxel_counts(const Segmentation& segmentation);

// world_mm = world_from_voxel * (i, j, k), as Volume::world_from_voxel.
Eigen::Affine3d world_from_voxel(const Segmentation& segmentation);

// A segmentation whose grid is an integer-offset part of the volume's grid (same spacing and direction,
// origin on a voxel of the volume's grid; 3D Slicer writes such files when it crops to the segments'
// extent) moved onto the volume's full grid. Returns it unchanged if it already matches. Throws InputError
// naming `file` if the grids differ otherwise, or if labelled voxels fall outside the volume.
Segmentation place_on_volume_grid(const Segmentation& segmentation, const Volume& volume,
                                  const std::filesystem::path& file);

// "3 \"skull\" label 2 colour (0.8, 0.7, 0.5, 1) parent 0".
std::string to_string(const Segment& segment);

}  // namespace siv

#include "segment/edit_history.h"  // IWYU pragma: export (EditRecord, which the edits return)
