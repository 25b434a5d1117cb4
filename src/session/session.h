// A session file (JSON): the volume, the segmentation file, the grow and edit operations in the order they
// took effect (so a segmentation can be replayed and reviewed; undone operations are not in the list), and
// the camera and style, kept as JSON here (camera.h and style.h read them) and written back unchanged. Thesis 5.3: the segmentation steps.
#pragma once

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "segment/region.h"
#include "segment/region_grow.h"
#include "segment/segmentation.h"

namespace siv {

enum class GrowMode { Add, Remove, New };  // add to the segment, remove from it, or start it as a new segment

// One seeded region growing (DESIGN.md, thesis 5.3.1) and what to do with the region.
struct GrowOp {
  Index3 seed;                               // voxel index
  std::optional<double> tolerance;           // accept |v - v(seed)| <= tolerance (volume units), or
  std::optional<std::array<double, 2>> range;  // accept lo <= v <= hi; exactly one of the two is set
  int connectivity = 6;                      // 6 (faces) or 26 (faces, edges, corners)
  std::optional<ClipPlane> clip;             // region_grow.h: voxel index space, keeps normal . (x, y, z) <= d
  std::string segment;                       // segment name
  GrowMode mode = GrowMode::Add;
  friend bool operator==(const GrowOp& a, const GrowOp& b);
};
struct CreateSegmentOp {
  std::string name;
  std::optional<Rgba> colour;  // none: default_colour
  int interest_label = kDefaultInterestLabel;
  std::string parent;          // parent segment's name; empty = none
  friend bool operator==(const CreateSegmentOp&, const CreateSegmentOp&) = default;
};
struct SetLabelOp {
  std::string segment;
  int interest_label = kDefaultInterestLabel;
  friend bool operator==(const SetLabelOp&, const SetLabelOp&) = default;
};
struct SetColourOp {
  std::string segment;
  Rgba colour{1, 1, 1, 1};
  friend bool operator==(const SetColourOp&, const SetColourOp&) = default;
};
struct RenameOp {
  std::string segment, name;
  friend bool operator==(const RenameOp&, const RenameOp&) = default;
};
struct SetParentOp {
  std::string segment, parent;  // parent empty = none
  friend bool operator==(const SetParentOp&, const SetParentOp&) = default;
};
struct DeleteSegmentOp {
  std::string segment;
  friend bool operator==(const DeleteSegmentOp&, const DeleteSegmentOp&) = default;
};

using Operation = std::variant<GrowOp, CreateSegmentOp, SetLabelOp, SetColourOp, RenameOp, SetParentOp, DeleteSegmentOp>;

// The JSON name of an operation ("grow", "create_segment", ...).
std::string_view operation_name(const Operation& op);

// The operation as one line of JSON, as the session file holds it: {"op":"set_label","segment":"jaw",...}.
std::string to_string(const Operation& op);

struct Session {
  std::filesystem::path volume;        // the scanned volume (required)
  std::string series;                  // the DICOM series of a volume folder (SeriesNumber or UID); empty = none
  std::filesystem::path segmentation;  // the segmentation file; empty = none yet
  std::vector<Operation> operations;   // in the order they took effect
  nlohmann::json camera;               // null or a camera object (camera_from_json reads it), kept as read
  nlohmann::json style;                // null, a style object (parse_style) or a preset name/path (string)
  friend bool operator==(const Session&, const Session&) = default;
};

// Reads a session file. Relative paths in it are relative to the session file's folder and come back
// joined to that folder. Throws InputError naming the file and the JSON path of the problem
// ("operations[3].tolerance") for a syntax error, a missing, unknown or repeated key, a wrong type, a
// number that is not finite or out of range, or a wrong "format"/"version"; IoError if it cannot be read.
Session read_session(const std::filesystem::path& path);

// The JSON text of a session (pretty, two-space indent, keys in a fixed order, a trailing newline). Paths
// inside `folder` are written relative to it, others absolute; '/' separates folders.
std::string session_json_text(const Session& session, const std::filesystem::path& folder);

// Writes the session atomically; paths relative to the session file's folder when they lie inside it.
// Throws InputError naming `path` if an operation holds a value read_session would refuse.
void write_session(const Session& session, const std::filesystem::path& path);

// Checks one operation as read_session does; `where` names it in errors ("operations[3]").
void check_operation(const Operation& op, const std::filesystem::path& file, const std::string& where);

// siv demo's scripted segmentation of the sample CT (share/sample/cranium.nrrd): the skull (bone, 300..3100 HU)
// and the brain (soft tissue grown from a seed inside the skull).
std::vector<Operation> sample_ct_demo_operations();

}  // namespace siv
