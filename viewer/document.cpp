// The viewer's document: loading, saving, edits as undo steps of session operations.
#include "document.h"

#include <algorithm>

#include "core/error.h"
#include "io/itksnap_labels.h"
#include "io/seg_nrrd.h"
#include "io/segmentation_file.h"
#include "io/volume_io.h"

namespace siv::viewer {
namespace {

bool ends_with_lower(std::string s, const std::string& suffix) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

Box3 unite(const Box3& a, const Box3& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {{std::min(a.lo.x, b.lo.x), std::min(a.lo.y, b.lo.y), std::min(a.lo.z, b.lo.z)},
          {std::max(a.hi.x, b.hi.x), std::max(a.hi.y, b.hi.y), std::max(a.hi.z, b.hi.z)}};
}

}  // namespace

Segmentation read_segmentation_for(const std::filesystem::path& path, const Volume& volume) {
  return read_segmentation_file(path, volume);
}

Box3 record_box(const EditRecord& record, const Size3& n) {
  Box3 box;
  for (const VoxelRun& r : record.runs) {
    const std::int64_t a = r.start, b = r.start + r.length - 1;
    const std::int64_t za = a / (n.x * n.y), zb = b / (n.x * n.y);
    const std::int64_t ya = (a / n.x) % n.y, yb = (b / n.x) % n.y;
    const std::int64_t xa = a % n.x, xb = b % n.x;
    Box3 run{{xa, ya, za}, {xb + 1, yb + 1, zb + 1}};
    if (za != zb) run = {{0, 0, za}, {n.x, n.y, zb + 1}};
    else if (ya != yb) run = {{0, ya, za}, {n.x, yb + 1, za + 1}};
    box = unite(box, run);
  }
  return box;
}

void Document::set_volume(Volume volume) {
  ValueRange range = siv::value_range(volume);
  Segmentation seg = make_segmentation(volume);
  volume_ = std::move(volume);
  range_ = range;
  segmentation_ = std::move(seg);
  has_volume_ = true;
  volume_path_ = volume_.source_path;
  series_.clear();
  segmentation_path_.clear();
  session_path_.clear();
  session_style_ = nullptr;
  base_ops_.clear();
  reset_edits();
  modified_ = false;
}

void Document::open_volume(const std::filesystem::path& path, const DicomParams& dicom) {
  VolumeReadParams params;
  params.dicom = dicom;
  Volume v = read_volume(path, params);
  v.source_path = std::filesystem::absolute(path);
  set_volume(std::move(v));
  series_ = detect_volume_format(path) == VolumeFormat::Dicom ? dicom.series : "";  // sessions name it for DICOM only
}

void Document::open_segmentation(const std::filesystem::path& path) {
  if (!has_volume_) throw InputError(path, "", "open a volume first");
  Segmentation seg = read_segmentation_for(path, volume_);
  segmentation_ = std::move(seg);
  segmentation_path_ = std::filesystem::absolute(path);
  base_ops_.clear();
  reset_edits();
  modified_ = false;
}

nlohmann::json Document::open_session(const std::filesystem::path& path) {
  const Session s = read_session(path);
  VolumeReadParams params;
  params.dicom.series = s.series;  // a DICOM folder's series travels with the session
  Volume v = read_volume(s.volume, params);
  v.source_path = s.volume;
  Segmentation seg = make_segmentation(v);
  std::error_code ec;
  if (!s.segmentation.empty() && std::filesystem::exists(s.segmentation, ec)) {
    seg = read_segmentation_for(s.segmentation, v);
  } else {
    ReplayContext c;
    apply_operations(s.operations, v, seg, c, path);
  }
  if (s.camera.is_object()) (void)camera_from_json(s.camera, path, "camera");  // refuse a bad camera now
  set_volume(std::move(v));
  series_ = s.series;
  segmentation_ = std::move(seg);
  base_ops_ = s.operations;
  segmentation_path_ = s.segmentation;
  session_path_ = std::filesystem::absolute(path);
  session_style_ = s.style;
  return s.camera;
}

void Document::save_segmentation(const std::filesystem::path& path) {
  if (!has_volume_) throw InputError(path, "", "nothing to save: no volume is open");
  write_seg_nrrd(segmentation_, path);
  segmentation_path_ = std::filesystem::absolute(path);
  modified_ = false;
}

void Document::save_session(const std::filesystem::path& path, const Camera& camera, const nlohmann::json& style,
                            const std::filesystem::path& segmentation_path) {
  if (!has_volume_) throw InputError(path, "", "nothing to save: no volume is open");
  check_camera(camera, path);
  std::filesystem::path seg_path = segmentation_path;
  if (seg_path.empty()) {
    std::string stem = path.filename().string();
    for (const char* ext : {".session.json", ".json"})
      if (ends_with_lower(stem, ext)) {
        stem.resize(stem.size() - std::string(ext).size());
        break;
      }
    seg_path = path.parent_path() / (stem + ".seg.nrrd");
  }
  save_segmentation(seg_path);
  Session s;
  s.volume = std::filesystem::absolute(volume_path_);
  s.series = series_;
  s.segmentation = std::filesystem::absolute(seg_path);
  s.operations = operations();
  s.camera = camera_to_json(camera);
  s.style = style;
  write_session(s, path);
  session_style_ = style;
  session_path_ = std::filesystem::absolute(path);
}

void Document::write_autosave(const std::filesystem::path& folder, const Camera& camera) {
  if (!has_volume_) return;
  std::filesystem::create_directories(folder);
  SegNrrdWriteOptions fast;
  fast.gzip_level = 1;
  write_seg_nrrd(segmentation_, folder / "autosave.seg.nrrd", fast);
  Session s;
  s.volume = std::filesystem::absolute(volume_path_);
  s.series = series_;
  s.segmentation = folder / "autosave.seg.nrrd";
  s.operations = operations();
  s.camera = camera_to_json(camera);
  write_session(s, folder / "autosave.session.json");
}

std::vector<std::string> Document::apply(const std::vector<Operation>& ops) {
  if (!has_volume_) throw InputError("", "", "open a volume first");
  std::vector<std::string> lines;
  context_.history = &history_;
  context_.report = [&](const std::string& line) { lines.push_back(line); };
  const std::size_t before = record_total();
  Box3 touched;
  try {
    for (const Operation& op : ops) {
      apply_operation(op, volume_, segmentation_, context_, "", std::string(operation_name(op)));
      if (std::holds_alternative<GrowOp>(op)) touched = unite(touched, context_.region.bounds);
      if (std::holds_alternative<DeleteSegmentOp>(op)) touched = {{0, 0, 0}, {volume_.size().x, volume_.size().y, volume_.size().z}};
    }
  } catch (...) {
    // Take back what the step did before it failed.
    for (std::size_t i = record_total(); i > before; --i) history_.undo(segmentation_);
    context_.report = nullptr;
    mark_all_changed();
    throw;
  }
  context_.report = nullptr;
  const std::size_t records = record_total() - before;
  if (records > 0) {
    steps_.push_back({ops, records});
    redo_steps_.clear();
    modified_ = true;
  }
  mark_changed(touched);
  ++table_version_;
  return lines;
}

bool Document::undo() {
  if (steps_.empty()) return false;
  Step step = std::move(steps_.back());
  steps_.pop_back();
  for (std::size_t i = 0; i < step.records; ++i) {
    const EditRecord* r = history_.next_undo();
    if (!r) break;  // dropped for the memory cap
    mark_changed(record_box(*r, volume_.size()));
    history_.undo(segmentation_);
  }
  redo_steps_.push_back(std::move(step));
  ++table_version_;
  modified_ = true;
  return true;
}

bool Document::redo() {
  if (redo_steps_.empty()) return false;
  Step step = std::move(redo_steps_.back());
  redo_steps_.pop_back();
  for (std::size_t i = 0; i < step.records; ++i) {
    const EditRecord* r = history_.next_redo();
    if (!r) break;
    mark_changed(record_box(*r, volume_.size()));
    history_.redo(segmentation_);
  }
  steps_.push_back(std::move(step));
  ++table_version_;
  modified_ = true;
  return true;
}

std::string Document::undo_description() const {
  return steps_.empty() ? "" : std::string(operation_name(steps_.back().ops.back()));
}
std::string Document::redo_description() const {
  return redo_steps_.empty() ? "" : std::string(operation_name(redo_steps_.back().ops.back()));
}

std::vector<Operation> Document::operations() const {
  std::vector<Operation> ops = base_ops_;
  for (const Step& s : steps_) ops.insert(ops.end(), s.ops.begin(), s.ops.end());
  return ops;
}

Box3 Document::take_changed_labels() {
  Box3 b = changed_;
  changed_ = {};
  return b;
}

void Document::mark_changed(const Box3& box) { changed_ = unite(changed_, box); }

void Document::mark_all_changed() {
  const Size3 n = volume_.size();
  changed_ = {{0, 0, 0}, {n.x, n.y, n.z}};
}

void Document::reset_edits() {
  history_.clear();
  steps_.clear();
  redo_steps_.clear();
  context_ = ReplayContext{};
  mark_all_changed();
  ++table_version_;
}

}  // namespace siv::viewer
