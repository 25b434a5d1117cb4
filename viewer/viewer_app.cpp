// The viewer: window and context, files and edits, drawing, screenshots, scripted runs and the benchmark.
#include "viewer_app.h"

#include <epoxy/gl.h>
// GLFW after epoxy, which must come before any other GL header.
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>

#include "core/error.h"
#include "io/file_io.h"
#include "png_encode.h"
#include "view_camera.h"
#include "volume_renderer.h"

namespace siv::viewer {
namespace {

void glfw_error(int code, const char* message) { std::fprintf(stderr, "siv-viewer: GLFW error %d: %s\n", code, message); }

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::filesystem::path recent_file() {
  const char* home = std::getenv("HOME");
  const char* config = std::getenv("XDG_CONFIG_HOME");
  if (config && *config) return std::filesystem::path(config) / "siv-viewer" / "recent.txt";
  if (home && *home) return std::filesystem::path(home) / ".config" / "siv-viewer" / "recent.txt";
  return {};
}

}  // namespace

ViewerApp::ViewerApp(const ViewerOptions& options) : options_(options), show_ui_(options.show_ui) {
  glfwSetErrorCallback(glfw_error);
  if (!glfwInit()) throw Error("cannot open a window: GLFW failed to start (is DISPLAY set? tests run under xvfb-run)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window_ = glfwCreateWindow(options.width, options.height, "SIV viewer", nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw Error("cannot open a window with an OpenGL 3.3 core context");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(0);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  renderer_ = std::make_unique<VolumeRenderer>();
  last_change_ = last_autosave_ = std::chrono::steady_clock::now();
  if (const auto f = recent_file(); !f.empty()) {
    std::ifstream in(f);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) recent_.push_back(line);
  }
}

ViewerApp::~ViewerApp() {
  stop_worker();  // joins the worker and frees its textures while the context is current
  renderer_.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

int ViewerApp::run() {
  const bool scripted = !options_.script.empty() || !options_.screenshot.empty();
  // Parse the script first, so a bad line fails before anything loads.
  std::vector<ScriptCommand> commands;
  if (!options_.script.empty()) commands = parse_script(read_text_file(options_.script), options_.script);
  const auto open_start = [&] {
    if (!options_.session.empty()) open_session(options_.session);
    else if (!options_.volume.empty()) open_volume(options_.volume, options_.dicom);
    if (!options_.segmentation.empty()) {
      doc_.open_segmentation(options_.segmentation);
      segmentation_field_ = options_.segmentation.string();
      colours_dirty_ = true;
    }
  };
  if (scripted) {
    open_start();  // errors end the run
    update_camera_size();
    run_script(commands);
    if (!options_.screenshot.empty()) {
      if (!doc_.has_volume()) throw InputError(options_.screenshot, "", "no volume to draw: give VOLUME or load one in the script");
      write_screenshot(options_.screenshot, false);
    }
    return 0;
  }
  try {
    open_start();
  } catch (const Error& e) {
    show_error(e.what());
  }
  interactive_loop();
  return 0;
}

// -------------------------------------------------------------------------------------------------------
// Files and edits

void ViewerApp::open_volume(const std::filesystem::path& path, const DicomParams& dicom) {
  stop_worker();  // it reads the volume about to be replaced
  doc_.open_volume(path, dicom);
  volume_field_ = path.string();
  series_field_ = dicom.series;
  remember_recent(path);
  after_volume_loaded();
  report("opened " + path.string() + ": " + to_string(doc_.volume().size()) + " voxels, values " +
         std::to_string(static_cast<int>(doc_.value_range().min)) + ".." + std::to_string(static_cast<int>(doc_.value_range().max)) +
         (doc_.volume().unit.empty() ? "" : " " + doc_.volume().unit));
}

void ViewerApp::open_session(const std::filesystem::path& path) {
  stop_worker();
  const nlohmann::json cam = doc_.open_session(path);
  has_style_ = false;  // the session's style (if any) is taken on entering illustration mode
  session_field_ = path.string();
  volume_field_ = doc_.volume_path().string();
  series_field_ = doc_.volume_series();
  segmentation_field_ = doc_.segmentation_path().string();
  after_volume_loaded();
  if (cam.is_object()) {
    const Camera c = camera_from_json(cam, path, "camera");
    const int w = camera_.width_px, h = camera_.height_px;
    camera_ = c;
    camera_.width_px = w;
    camera_.height_px = h;
  }
  if (illustrate_mode_) ensure_style();
  report("opened session " + path.string());
}

void ViewerApp::after_volume_loaded() {
  const ValueRange r = doc_.value_range();
  tf_ = make_preset(TfPreset::Bone, r.min, r.max);
  renderer_->set_volume(doc_.volume(), r);
  tf_dirty_ = colours_dirty_ = true;
  seed_.reset();
  current_ = doc_.segmentation().segments.empty() ? 0 : doc_.segmentation().segments.front().id;
  hidden_.clear();
  update_camera_size();
  camera_ = default_view(doc_.volume(), camera_.width_px, camera_.height_px);
  clip_ = ClipSettings{};
  reset_clip_to_view();
  // The classification graphs show the log histogram behind them.
  const auto h = histogram(doc_.volume(), r, 128);
  histogram_.assign(h.size(), 0);
  double top = 1;
  for (auto c : h) top = std::max(top, std::log1p(static_cast<double>(c)));
  for (std::size_t i = 0; i < h.size(); ++i) histogram_[i] = static_cast<float>(std::log1p(static_cast<double>(h[i])) / top);
  preview_wanted_ = true;
  changed();
}

void ViewerApp::apply(const std::vector<Operation>& ops) {
  for (const std::string& line : doc_.apply(ops)) report(line);
  autosave_pending_ = true;
  changed();
}

void ViewerApp::grow(GrowMode mode, const std::string& new_name) {
  if (!seed_) throw InputError("", "seed", "pick a seed first: click on the volume");
  GrowOp g;
  g.seed = seed_->voxel;
  if (range_) g.range = *range_;
  else g.tolerance = tolerance_;
  g.connectivity = connectivity_;
  if (clip_.enabled && clip_.truncates_growth) g.clip = clip_voxel();
  g.mode = mode;
  if (mode == GrowMode::New) {
    g.segment = new_name.empty() ? unique_segment_name(doc_.segmentation(), "Segment_1") : new_name;
  } else {
    g.segment = current_segment().name;
  }
  apply({g});
  if (mode == GrowMode::New)
    if (const Segment* s = find_segment_by_name(doc_.segmentation(), g.segment)) current_ = s->id;
}

void ViewerApp::create_segment(const std::string& name) {
  apply({CreateSegmentOp{name, std::nullopt, kDefaultInterestLabel, ""}});
  if (const Segment* s = find_segment_by_name(doc_.segmentation(), name)) current_ = s->id;
}

Segment& ViewerApp::current_segment() {
  const Segment* s = find_segment(doc_.segmentation(), current_);
  if (!s) throw InputError("", "segment", "no current segment: create one first (New segment)");
  return const_cast<Segment&>(*s);
}

void ViewerApp::undo() {
  if (doc_.undo()) report("undid " + doc_.redo_description());
  changed();
}

void ViewerApp::redo() {
  if (doc_.redo()) report("redid " + doc_.undo_description());
  changed();
}

void ViewerApp::save_segmentation(const std::filesystem::path& path) {
  doc_.save_segmentation(path);
  segmentation_field_ = path.string();
  report("wrote " + path.string());
}

void ViewerApp::save_session(const std::filesystem::path& path) {
  if (illustrate_mode_) {
    save_illustration_session(path);
    return;
  }
  update_camera_size();
  doc_.save_session(path, camera_, has_style_ ? style_to_json(style_) : nlohmann::json());
  session_field_ = path.string();
  segmentation_field_ = doc_.segmentation_path().string();
  report("wrote " + path.string() + " and " + doc_.segmentation_path().string());
}

void ViewerApp::pick_at(double x_px, double y_px) {
  if (!doc_.has_volume()) return;
  PickParams p;
  p.mode = pick_mode_;
  p.threshold = pick_threshold_;
  if (clip_.enabled) p.clip = clip_voxel();
  const TransferFunction tf = tf_;
  p.opacity = [tf](double v) { return static_cast<double>(opacity(tf, v)); };
  seed_ = pick_voxel(doc_.volume(), camera_, x_px, y_px, p);
  if (!seed_) {
    report("click at (" + std::to_string(static_cast<int>(x_px)) + ", " + std::to_string(static_cast<int>(y_px)) + "): nothing there");
    return;
  }
  char value[32];
  std::snprintf(value, sizeof value, "%g", seed_->value);
  report("seed " + to_string(seed_->voxel) + " value " + value + (doc_.volume().unit.empty() ? "" : " " + doc_.volume().unit));
}

// -------------------------------------------------------------------------------------------------------
// The view

std::optional<ClipPlane> ViewerApp::clip_voxel() const {
  if (!clip_.enabled || !doc_.has_volume()) return std::nullopt;
  // Keep n . (p - p0) <= 0 with p = A x + o: (A^T n) . x <= n . (p0 - o).
  const Eigen::Affine3d w = doc_.volume().world_from_voxel();
  const auto c = volume_corners_mm(doc_.volume());
  const Eigen::Vector3d centre = 0.5 * (c[0] + c[7]);
  const Eigen::Vector3d n = clip_.normal_world.normalized();
  const Eigen::Vector3d p0 = centre + n * clip_.offset_mm;
  return ClipPlane{w.linear().transpose() * n, n.dot(p0 - w.translation())};
}

void ViewerApp::reset_clip_to_view() {
  clip_.normal_world = -view_direction(camera_);  // hides the half nearer the eye
  clip_.offset_mm = 0;
  changed();
}

void ViewerApp::set_view(ViewPreset preset) {
  if (!doc_.has_volume()) return;
  const Projection p = camera_.projection;
  camera_ = default_view(doc_.volume(), camera_.width_px, camera_.height_px);
  camera_.world_from_camera = view_rotation(preset);
  keep_eye_outside(camera_, doc_.volume());
  set_projection(camera_, p);
  changed();
}

void ViewerApp::changed() {
  scene_dirty_ = true;
  last_change_ = std::chrono::steady_clock::now();
}

int ViewerApp::view_x() const { return show_ui_ ? 340 : 0; }

void ViewerApp::update_camera_size() {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  // A resize (or the panels appearing) keeps the picture framed rather than cropping the narrower side.
  resize_view(camera_, w - view_x(), h);
}

void ViewerApp::sync_gpu() {
  if (!doc_.has_volume()) return;
  const Box3 box = doc_.take_changed_labels();
  if (!box.empty()) {
    renderer_->update_labels(doc_.segmentation().labels, box);
    scene_dirty_ = true;
  }
  if (colours_dirty_ || uploaded_table_version_ != doc_.table_version()) {
    renderer_->set_segment_colours(doc_.segmentation(), hidden_);
    uploaded_table_version_ = doc_.table_version();
    colours_dirty_ = false;
    scene_dirty_ = true;
  }
  if (tf_dirty_) {
    renderer_->set_classification(tf_);
    tf_dirty_ = false;
    scene_dirty_ = true;
  }
}

void ViewerApp::draw_frame(bool moving, bool with_ui, bool reuse_slices) {
  update_camera_size();
  if (doc_.has_volume()) keep_eye_outside(camera_, doc_.volume());
  sync_gpu();
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  glViewport(0, 0, fw, fh);
  glClearColor(0.08f, 0.08f, 0.09f, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  if (doc_.has_volume()) {
    FrameParams p;
    p.camera = camera_;
    p.clip = clip_voxel();
    const double step = moving ? speed_.moving_step : speed_.full_step;
    p.slice_spacing_mm = renderer_->reference_spacing_mm() * step;
    if (moving) {
      p.target_width = std::max(1, camera_.width_px / speed_.moving_scale);
      p.target_height = std::max(1, camera_.height_px / speed_.moving_scale);
    }
    p.show_segments = show_segments_;
    p.segment_opacity = segment_opacity_;
    p.show_box = show_box_;
    p.lighting = lighting_;
    renderer_->draw(p, view_x(), 0, camera_.width_px, camera_.height_px, reuse_slices);
  }
  if (with_ui) {
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }
  last_frame_moving_ = moving;
}

void ViewerApp::write_screenshot(const std::filesystem::path& path, bool with_ui) {
  // ImGui fits tables and new windows to their contents over a frame, so a screenshot with panels lays them
  // out once before the frame it keeps.
  for (int pass = 0; with_ui && pass < 2; ++pass) {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    build_ui();
    ImGui::Render();
  }
  draw_frame(force_moving_, with_ui, false);
  glFinish();
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  const int x0 = with_ui ? 0 : view_x(), w = with_ui ? fw : camera_.width_px, h = fh;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(x0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  // GL rows run bottom up; PNG rows top down.
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(w) * 3;
  std::vector<std::uint8_t> top_down(rgb.size());
  for (int y = 0; y < h; ++y)
    std::copy_n(rgb.data() + (h - 1 - y) * stride, stride, top_down.data() + y * stride);
  const auto png = render::encode_rgb_png(top_down, w, h, stride, 96);
  write_file_atomic(path, png);
  glfwSwapBuffers(window_);
  report("wrote " + path.string() + " (" + std::to_string(w) + " x " + std::to_string(h) + ")");
}

// -------------------------------------------------------------------------------------------------------
// Messages

void ViewerApp::report(const std::string& line) {
  status_ = line;
  std::cout << line << std::endl;
}

void ViewerApp::show_error(const std::string& message) {
  error_ = message;
  std::cerr << "siv-viewer: " << message << std::endl;
}

void ViewerApp::remember_recent(const std::filesystem::path& path) {
  const std::string p = std::filesystem::absolute(path).string();
  recent_.erase(std::remove(recent_.begin(), recent_.end(), p), recent_.end());
  recent_.insert(recent_.begin(), p);
  if (recent_.size() > 8) recent_.resize(8);
  if (!options_.script.empty() || !options_.screenshot.empty()) return;  // scripted runs leave the list alone
  const auto f = recent_file();
  if (f.empty()) return;
  std::string text;
  for (const auto& r : recent_) text += r + "\n";
  try {
    std::filesystem::create_directories(f.parent_path());
    write_file_atomic(f, std::as_bytes(std::span(text.data(), text.size())));
  } catch (const std::exception&) {
    // The list is a convenience; a read-only home folder is no error.
  }
}

void ViewerApp::maybe_autosave() {
  if (options_.autosave_dir.empty() || !autosave_pending_ || seconds_since(last_autosave_) < 30) return;
  try {
    doc_.write_autosave(options_.autosave_dir, camera_);
    status_ = "autosaved to " + options_.autosave_dir.string();
  } catch (const std::exception& e) {
    show_error(std::string("autosave failed: ") + e.what());
  }
  autosave_pending_ = false;
  last_autosave_ = std::chrono::steady_clock::now();
}

// -------------------------------------------------------------------------------------------------------
// Scripts

void ViewerApp::run_script(const std::vector<ScriptCommand>& commands) {
  for (const ScriptCommand& c : commands) {
    try {
      run_command(c);
    } catch (const InputError& e) {
      throw InputError(options_.script, "line " + std::to_string(c.line) + " (" + c.name + ")", e.what());
    } catch (const Error& e) {
      throw InputError(options_.script, "line " + std::to_string(c.line) + " (" + c.name + ")", e.what());
    }
  }
}

void ViewerApp::run_command(const ScriptCommand& c) {
  if (run_illustration_command(c)) {
    changed();
    return;
  }
  const std::string& n = c.name;
  const auto arg = [&](std::size_t i) { return c.args.at(i); };
  const auto num = [&](std::size_t i) { return script_number(c, i); };
  const auto need_volume = [&] {
    if (!doc_.has_volume()) throw InputError("", "", "no volume is open (load PATH first)");
  };
  const auto axis = [&](std::size_t i) { return arg(i) == "x" ? 0 : arg(i) == "y" ? 1 : 2; };
  if (n == "load") open_volume(arg(0));
  else if (n == "open-seg") {
    need_volume();
    doc_.open_segmentation(arg(0));
    current_ = doc_.segmentation().segments.empty() ? 0 : doc_.segmentation().segments.front().id;
    colours_dirty_ = true;
    changed();
  } else if (n == "open-session") open_session(arg(0));
  else if (n == "size") {
    glfwSetWindowSize(window_, static_cast<int>(num(0)), static_cast<int>(num(1)) );
    for (int i = 0; i < 20; ++i) {  // the X server answers asynchronously
      glfwPollEvents();
      int w = 0, h = 0;
      glfwGetFramebufferSize(window_, &w, &h);
      if (w == static_cast<int>(num(0)) && h == static_cast<int>(num(1))) break;
      glfwWaitEventsTimeout(0.05);
    }
    // Mesa resizes the drawable's buffers at a swap: without one the next frame still draws into the old size.
    glfwSwapBuffers(window_);
    update_camera_size();
  } else if (n == "view") {
    need_volume();
    set_view(*view_from_name(arg(0)));
  } else if (n == "rotate") rotate_view(camera_, camera_axis_rotation(axis(0), num(1)));
  else if (n == "zoom") zoom(camera_, num(0));
  else if (n == "pan") pan(camera_, num(0), num(1));
  else if (n == "projection") set_projection(camera_, arg(0) == "perspective" ? Projection::Perspective : Projection::Orthographic);
  else if (n == "preset") {
    need_volume();
    tf_ = make_preset(*preset_from_name(arg(0)), doc_.value_range().min, doc_.value_range().max);
    tf_dirty_ = true;
  } else if (n == "alpha-power") {
    tf_.use_power_alpha = arg(0) != "off";
    if (tf_.use_power_alpha) tf_.power_exponent = static_cast<float>(num(0));
    tf_dirty_ = true;
  } else if (n == "pick") {
    pick_mode_ = arg(0) == "entry" ? PickMode::EntryPoint : PickMode::OpacityThreshold;
    if (c.args.size() > 1) pick_threshold_ = static_cast<float>(num(1));
  } else if (n == "click") {
    need_volume();
    update_camera_size();
    pick_at(num(0) + 0.5, num(1) + 0.5);
    if (!seed_) throw InputError("", "", "the click at (" + arg(0) + ", " + arg(1) + ") found no voxel");
  } else if (n == "seed") {
    need_volume();
    const Index3 v{static_cast<std::int64_t>(num(0)), static_cast<std::int64_t>(num(1)), static_cast<std::int64_t>(num(2))};
    const Size3 s = doc_.volume().size();
    if (v.x < 0 || v.y < 0 || v.z < 0 || v.x >= s.x || v.y >= s.y || v.z >= s.z)
      throw InputError("", "", "seed " + to_string(v) + " lies outside the volume (" + to_string(s) + ")");
    seed_ = Pick{v, doc_.volume().world_from_voxel() * Eigen::Vector3d(static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)),
                 doc_.volume().value(v.x, v.y, v.z)};
  } else if (n == "tolerance") {
    tolerance_ = num(0);
    range_.reset();
  } else if (n == "range") range_ = std::array<double, 2>{num(0), num(1)};
  else if (n == "connectivity") connectivity_ = static_cast<int>(num(0));
  else if (n == "new-segment") create_segment(arg(0));
  else if (n == "select") {
    const Segment* s = find_segment_by_name(doc_.segmentation(), arg(0));
    if (!s) throw InputError("", "", "no segment named \"" + arg(0) + "\"");
    current_ = s->id;
  } else if (n == "grow") grow(GrowMode::Add);
  else if (n == "grow-new") grow(GrowMode::New, arg(0));
  else if (n == "remove") grow(GrowMode::Remove);
  else if (n == "label") apply({SetLabelOp{current_segment().name, static_cast<int>(num(0))}});
  else if (n == "colour") {
    Rgba rgba{static_cast<float>(num(0)), static_cast<float>(num(1)), static_cast<float>(num(2)), c.args.size() > 3 ? static_cast<float>(num(3)) : 1.0f};
    apply({SetColourOp{current_segment().name, rgba}});
  } else if (n == "parent") apply({SetParentOp{current_segment().name, arg(0) == "none" ? "" : arg(0)}});
  else if (n == "hide" || n == "show") {
    const Segment* s = find_segment_by_name(doc_.segmentation(), arg(0));
    if (!s) throw InputError("", "", "no segment named \"" + arg(0) + "\"");
    hidden_.erase(std::remove(hidden_.begin(), hidden_.end(), s->id), hidden_.end());
    if (n == "hide") hidden_.push_back(s->id);
    colours_dirty_ = true;
  } else if (n == "clip") {
    clip_.enabled = script_on(c, 0);
  } else if (n == "clip-normal") {
    const Eigen::Vector3d v(num(0), num(1), num(2));
    if (!(v.norm() > 0)) throw InputError("", "", "the clip normal must not be zero");
    clip_.normal_world = v.normalized();
  } else if (n == "clip-offset") clip_.offset_mm = num(0);
  else if (n == "clip-rotate") {
    const Eigen::Matrix3d r = camera_.world_from_camera.toRotationMatrix();
    clip_.normal_world = (r * (camera_axis_rotation(axis(0), num(1)) * (r.transpose() * clip_.normal_world))).normalized();
  } else if (n == "clip-grow") clip_.truncates_growth = script_on(c, 0);
  else if (n == "segments") show_segments_ = script_on(c, 0);
  else if (n == "box") show_box_ = script_on(c, 0);
  else if (n == "lighting") lighting_ = script_on(c, 0);
  else if (n == "ui") {
    show_ui_ = script_on(c, 0);
    update_camera_size();
  } else if (n == "quality") force_moving_ = arg(0) == "moving";
  else if (n == "speed") {
    if (num(0) < 1 || num(0) > 16 || num(1) <= 0 || num(2) <= 0) throw InputError("", "", "speed: SCALE 1..16, steps > 0");
    speed_.moving_scale = static_cast<int>(num(0));
    speed_.moving_step = num(1);
    speed_.full_step = num(2);
  } else if (n == "undo") undo();
  else if (n == "redo") redo();
  else if (n == "save-seg") save_segmentation(arg(0));
  else if (n == "save-session") save_session(arg(0));
  else if (n == "screenshot" || n == "screenshot-window") {
    need_volume();
    write_screenshot(arg(0), n == "screenshot-window");
  } else if (n == "benchmark-rotate") {
    need_volume();
    benchmark_rotate(static_cast<int>(num(0)));
  } else if (n == "echo") report(arg(0));
  changed();
}

void ViewerApp::benchmark_rotate(int frames) {
  using clock = std::chrono::steady_clock;
  const auto frame = [&](bool moving) {
    if (show_ui_) {
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      build_ui();
      ImGui::Render();
    }
    draw_frame(moving, show_ui_, false);
    glfwSwapBuffers(window_);
    glfwPollEvents();
  };
  // Process CPU time (every thread, llvmpipe's included) beside the wall time: other jobs on the cores
  // stretch the wall time by 2-3x, the CPU time far less, so it compares settings on a busy machine.
  const auto cpu_s = [] { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; };
  frame(true);  // warm up: shader compilation, target allocation
  glFinish();
  const double c0 = cpu_s();
  const auto t0 = clock::now();
  for (int i = 0; i < frames; ++i) {
    rotate_view(camera_, camera_axis_rotation(1, 360.0 / std::max(frames, 1)));
    frame(true);
  }
  glFinish();
  const double moving_s = std::chrono::duration<double>(clock::now() - t0).count();
  const double moving_cpu_s = cpu_s() - c0;
  // The full frame as it follows a stop: the settle delay plus the frame.
  const double c1 = cpu_s();
  const auto t1 = clock::now();
  frame(false);
  glFinish();
  const double full_s = std::chrono::duration<double>(clock::now() - t1).count();
  const double full_cpu_s = cpu_s() - c1;
  // A change of the classification: the table, the visible box and a full frame.
  const auto t2 = clock::now();
  tf_.channels[3][2].y *= 0.9f;
  tf_dirty_ = true;
  sync_gpu();
  glFinish();
  const double tf_s = std::chrono::duration<double>(clock::now() - t2).count();
  char line[480];
  std::snprintf(line, sizeof line,
                "benchmark: view %d x %d, panels %s, lighting %s, moving target %d x %d at %.1f voxel steps: %.1f frames/s (%.1f ms/frame, %.1f CPU-ms/frame, %d frames); "
                "full quality (%.1f voxel steps): %.0f ms per frame (%.0f CPU-ms), %.0f ms after the mouse stops (settle %.0f ms); "
                "classification change: %.1f ms before the next frame",
                camera_.width_px, camera_.height_px, show_ui_ ? "on" : "off", lighting_ ? "on" : "off", camera_.width_px / speed_.moving_scale, camera_.height_px / speed_.moving_scale,
                speed_.moving_step, frames / moving_s, 1000 * moving_s / frames, 1000 * moving_cpu_s / frames, frames, speed_.full_step, 1000 * full_s, 1000 * full_cpu_s,
                1000 * (full_s + speed_.settle_s), 1000 * speed_.settle_s, 1000 * tf_s);
  report(line);
}

}  // namespace siv::viewer
