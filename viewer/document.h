// What the viewer edits, without any GL: the volume, its segmentation, the undo history and the list of
// operations that made it (the session's), and the files they came from. Every edit is a session Operation
// applied by the core's apply_operation (session/replay.h), the same code `siv segment` runs; one user
// action is one undo step (a "grow into a new segment" is two core records, undone together).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "camera/camera.h"
#include "io/dicom.h"
#include "segment/edit_history.h"
#include "session/replay.h"
#include "session/session.h"
#include "volume/volume.h"

namespace siv::viewer {

class Document {
 public:
  // Loading. Each throws the core's errors (InputError, IoError, ResourceError) and leaves the document
  // as it was when it does.
  // Empty segmentation, empty history. `dicom` picks the series of a DICOM folder (empty: the folder must
  // hold one, else the error lists them); the series goes into the sessions the document saves.
  void open_volume(const std::filesystem::path& path, const DicomParams& dicom = {});
  void set_volume(Volume volume);                        // the same for a volume made in code
  void open_segmentation(const std::filesystem::path& path);  // .seg.nrrd or labelmap on the volume's grid
  // Reads the session: its volume (the session's DICOM series of a folder), its segmentation file if it
  // exists (else it replays the operations).
  // Returns the session's camera (null JSON if none); its style is kept in session_style().
  nlohmann::json open_session(const std::filesystem::path& path);

  // Saving (atomic; throws as the core writers do).
  void save_segmentation(const std::filesystem::path& path);
  // The session with `camera` and `style` (null: none, `siv render` then takes its default; else a style
  // object or a preset name); the segmentation is saved first, beside the session as NAME.seg.nrrd when it
  // has no file yet (or `segmentation_path` if given).
  void save_session(const std::filesystem::path& path, const Camera& camera, const nlohmann::json& style = nullptr,
                    const std::filesystem::path& segmentation_path = {});
  // Crash protection: the segmentation and a session naming it, into `folder` (not marking them saved).
  void write_autosave(const std::filesystem::path& folder, const Camera& camera);

  // Edits. apply() runs the operations as one undo step and returns the report lines; on an error it
  // undoes what the step had done and rethrows.
  std::vector<std::string> apply(const std::vector<Operation>& ops);
  bool undo();
  bool redo();
  bool can_undo() const { return !steps_.empty(); }
  bool can_redo() const { return !redo_steps_.empty(); }
  std::string undo_description() const;
  std::string redo_description() const;

  bool has_volume() const { return has_volume_; }
  const Volume& volume() const { return volume_; }
  const ValueRange& value_range() const { return range_; }
  const Segmentation& segmentation() const { return segmentation_; }
  const std::filesystem::path& volume_path() const { return volume_path_; }
  const std::string& volume_series() const { return series_; }  // the DICOM series read; empty = none given
  const std::filesystem::path& segmentation_path() const { return segmentation_path_; }
  const std::filesystem::path& session_path() const { return session_path_; }
  const nlohmann::json& session_style() const { return session_style_; }  // the opened session's (null if none)
  bool is_modified() const { return modified_; }
  // The session's operation list: the loaded session's, then the steps not undone.
  std::vector<Operation> operations() const;
  const Region& last_region() const { return context_.region; }

  // Changes since the GL side last looked: a box of voxels whose labels may differ (union; empty = none),
  // and a counter that moves whenever the segment table may have changed.
  Box3 take_changed_labels();
  // It moves on every edit, undo, redo and load, so it also versions the segmentation (the illustration's cache).
  std::uint64_t table_version() const { return table_version_; }

 private:
  struct Step {
    std::vector<Operation> ops;
    std::size_t records = 0;  // core EditRecords the step pushed
  };
  std::size_t record_total() const { return history_.undo_count() + history_.dropped_count(); }
  void mark_changed(const Box3& box);
  void mark_all_changed();
  void reset_edits();

  Volume volume_;
  ValueRange range_;
  bool has_volume_ = false;
  Segmentation segmentation_;
  EditHistory history_;
  ReplayContext context_;
  std::vector<Operation> base_ops_;  // from the opened session
  std::vector<Step> steps_, redo_steps_;
  std::filesystem::path volume_path_, segmentation_path_, session_path_;
  std::string series_;  // the DICOM series of volume_path_ (session "series")
  nlohmann::json session_style_;
  bool modified_ = false;
  Box3 changed_;
  std::uint64_t table_version_ = 0;
};

// The voxels an edit record touched, as a box (empty if none).
Box3 record_box(const EditRecord& record, const Size3& size);

// A .seg.nrrd (or a .nrrd labelmap) or another labelmap, moved onto the volume's grid (as `siv segment
// --segmentation` reads it).
Segmentation read_segmentation_for(const std::filesystem::path& path, const Volume& volume);

}  // namespace siv::viewer
