// The segmentation viewer (thesis chapter 5): one GLFW window with an OpenGL 3.3 core context, the volume
// drawn by VolumeRenderer, Dear ImGui panels, mouse and keyboard input, scripted runs and screenshots. The
// document (volume, segmentation, history) lives in Document; everything else here is view state.
// Illustration mode (issue 10) is meant to add its panels beside these, reading the same Document and camera.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera/camera.h"
#include "document.h"
#include "gl_handles.h"
#include "illustration_job.h"
#include "picking.h"
#include "script.h"
#include "style_edit.h"
#include "transfer_function.h"

struct GLFWwindow;

namespace siv::viewer {

class VolumeRenderer;

struct ViewerOptions {
  std::filesystem::path volume;        // opened at start (empty: none)
  std::filesystem::path segmentation;  // opened after the volume
  std::filesystem::path session;       // instead of volume + segmentation
  DicomParams dicom;                   // the series (and --resample-uneven) of a DICOM folder given as volume
  std::filesystem::path script;        // run it, then exit
  std::filesystem::path screenshot;    // after the script (or the first frame), write the view and exit
  int width = 1280, height = 800;      // window, px
  std::filesystem::path autosave_dir;  // empty: no autosave
  bool show_ui = true;                 // scripted runs start without panels
};

// What the speed measures do (volume_renderer.h draws; this chooses how much).
struct SpeedSettings {
  double full_step = 1.0;    // slice distance when still, in reference distances (the smallest voxel spacing)
  double moving_step = 3.0;  // ... while the view changes
  int moving_scale = 4;      // the off-screen target is the view / this while the view changes
  double settle_s = 0.12;    // how long after the last change the full frame is drawn
};

struct ClipSettings {
  bool enabled = false;
  Eigen::Vector3d normal_world = Eigen::Vector3d::UnitY();  // unit; the side it points to is hidden
  double offset_mm = 0;       // the plane passes through the volume's centre + offset * normal
  bool truncates_growth = true;
};

class ViewerApp {
 public:
  explicit ViewerApp(const ViewerOptions& options);  // opens the window; throws siv::Error if it cannot
  ~ViewerApp();
  ViewerApp(const ViewerApp&) = delete;
  ViewerApp& operator=(const ViewerApp&) = delete;

  // Runs the script (if any) or the interactive loop; returns the exit status. Script errors throw.
  int run();

 private:
  // Files and edits (interactive callers catch and show the error).
  void open_volume(const std::filesystem::path& path, const DicomParams& dicom = {});
  void open_session(const std::filesystem::path& path);
  void after_volume_loaded();
  void apply(const std::vector<Operation>& ops);
  void grow(GrowMode mode, const std::string& new_name = {});
  void create_segment(const std::string& name);
  void undo();
  void redo();
  void save_segmentation(const std::filesystem::path& path);
  void save_session(const std::filesystem::path& path);
  void pick_at(double x_px, double y_px);

  // The view.
  std::optional<ClipPlane> clip_voxel() const;
  void reset_clip_to_view();
  void set_view(ViewPreset preset);
  void changed();  // the picture must be drawn again (and while it keeps changing, drawn fast)
  void sync_gpu();
  void draw_frame(bool moving, bool with_ui, bool reuse_slices);
  void write_screenshot(const std::filesystem::path& path, bool with_ui);
  void update_camera_size();
  int view_x() const;  // the view's left edge in the framebuffer (the panel's width when shown)

  // Interactive parts.
  void interactive_loop();
  void handle_input();
  void build_ui();
  void panel_files();
  void panel_view();
  void panel_classification();
  void panel_segmenting();
  void panel_segments();
  void close_prompt();
  void maybe_autosave();
  void remember_recent(const std::filesystem::path& path);
  void report(const std::string& line);
  void show_error(const std::string& message);

  // Illustration mode (illustration_ui.cpp): the technique x label matrix, the parameters, the intermediate
  // images, export, style files and the gallery, over the background worker.
  void set_illustration_mode(bool on);
  void ensure_style();
  void set_style(const Style& style, const std::string& source);
  void style_changed();           // the preview must be made again
  LiveRequest live_request(LiveRequest::Kind kind);  // of the current style, view and segmentation (starts the worker)
  void request_preview();
  void poll_illustration();       // takes finished work and uploads its pictures
  void wait_illustration();       // scripted runs: until the worker is idle, then poll
  void export_illustration(const std::filesystem::path& path, bool force);
  void save_style(const std::filesystem::path& path, bool force);
  void request_gallery(int count);
  void adopt_gallery(std::size_t index);
  void save_illustration_session(const std::filesystem::path& path);
  void stop_worker();             // before the volume changes
  std::shared_ptr<const Segmentation> segmentation_snapshot();
  void panel_illustration();
  void illustration_matrix();
  void illustration_parameters();
  void illustration_light();
  void illustration_output();
  bool json_editor(const std::string& path, const nlohmann::json& value, int depth);
  void plane_trackball(const std::string& path, const nlohmann::json& family);
  void illustration_view_window();
  void draw_illustration_frame();
  bool run_illustration_command(const ScriptCommand& c);
  void benchmark_illustration();

  // Runs a UI action; a failure is shown in the window, never ends the program.
  template <class F>
  void guarded_call(F&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      show_error(e.what());
    }
  }

  // Scripted runs.
  void run_script(const std::vector<ScriptCommand>& commands);
  void run_command(const ScriptCommand& c);
  void benchmark_rotate(int frames);
  Segment& current_segment();

  ViewerOptions options_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<VolumeRenderer> renderer_;
  Document doc_;
  TransferFunction tf_;
  Camera camera_;
  ClipSettings clip_;
  SpeedSettings speed_;
  PickMode pick_mode_ = PickMode::OpacityThreshold;
  float pick_threshold_ = 0.1f;
  double tolerance_ = 200;
  std::optional<std::array<double, 2>> range_;
  int connectivity_ = 6;
  std::optional<Pick> seed_;
  std::uint16_t current_ = 0;  // current segment id; 0 = none
  std::vector<std::uint16_t> hidden_;
  bool show_segments_ = true, show_box_ = true, show_ui_ = true, grow_on_click_ = false;
  GrowMode click_mode_ = GrowMode::Add;
  float segment_opacity_ = 0.15f;
  std::uint64_t uploaded_table_version_ = ~std::uint64_t{0};
  bool tf_dirty_ = true, colours_dirty_ = true, scene_dirty_ = true, last_frame_moving_ = true;
  std::chrono::steady_clock::time_point last_change_, last_autosave_;
  bool autosave_pending_ = false;
  std::string status_, error_;
  std::vector<std::string> recent_;
  std::string volume_field_, segmentation_field_, session_field_, new_segment_name_ = "skull";
  std::string series_field_;  // the DICOM series the Files panel opens (empty: a folder of one series)
  bool close_requested_ = false, quit_now_ = false;
  std::vector<float> histogram_;  // log counts over the value range, 0..1, for the classification graphs
  int drag_channel_ = -1, drag_point_ = -1;
  bool force_moving_ = false;     // script "quality moving"

  // Illustration mode.
  bool illustrate_mode_ = false;
  Style style_;
  bool has_style_ = false;
  std::string style_source_, style_field_ = "engraving", style_save_field_ = "illustration.style.json";
  std::string export_field_ = "illustration.pdf", illus_session_field_ = "illustration.session.json";
  std::unique_ptr<IllustrationWorker> worker_;
  std::shared_ptr<const Segmentation> snapshot_;
  std::uint64_t snapshot_version_ = ~std::uint64_t{0};
  bool preview_wanted_ = false;
  std::uint64_t preview_id_ = 0;  // the newest preview submitted
  std::chrono::steady_clock::time_point preview_submitted_;
  double last_latency_s_ = 0;     // submit to pictures uploaded, of the last preview
  int preview_px_ = 512;
  bool frame_segments_ = true;  // the illustration frames the drawn segments (else it keeps the view's zoom)
  std::optional<LiveResult> shown_;           // the pictures on screen (a preview, or the last export)
  std::vector<GlTexture> panel_textures_;
  std::size_t panel_selected_ = 0;
  int selected_label_ = 1;
  Technique selected_technique_ = Technique::Copperplate;
  std::vector<GalleryPick> gallery_;
  std::vector<GlTexture> gallery_textures_;
  bool show_gallery_ = false;
  std::string illus_status_, illus_error_;
  std::string pending_overwrite_;  // an export path that exists, waiting for the user's yes
  std::map<std::uint64_t, std::filesystem::path> pending_exports_;  // queued or running, by job id
  bool export_pending(const std::filesystem::path& path) const;  // counts as existing: no silent overwrite
  void switch_technique(int label, Technique t, bool on);  // a tick in the matrix (remembers what it switches off)
  std::map<std::pair<int, int>, nlohmann::json> switched_off_;  // (label, technique): its own parameters, while off
  std::vector<std::filesystem::path> last_written_;

  bool lighting_ = true;
};

}  // namespace siv::viewer
