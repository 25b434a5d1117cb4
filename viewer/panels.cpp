// The interactive side of the viewer: the event loop with its speed rules, mouse and keyboard, and the ImGui
// panels (files, view, clipping, classification graphs, segmenting, segments, status).
#include <epoxy/gl.h>
// GLFW after epoxy.
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "view_camera.h"
#include "viewer_app.h"
#include "volume_renderer.h"

namespace siv::viewer {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Runs an action of the UI; a failure is shown in the window, never ends the program.
template <class F>
void guarded(ViewerApp* app, void (ViewerApp::*show)(const std::string&), F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    (app->*show)(e.what());
  }
}

}  // namespace

void ViewerApp::interactive_loop() {
  while (true) {
    // Frame pacing: wait for events when the full-quality picture is up to date.
    const bool settled = !scene_dirty_ && !last_frame_moving_;
    if (settled) glfwWaitEventsTimeout(worker_ && worker_->busy() ? 0.05 : 0.5);  // 20 Hz while the worker runs
    else glfwPollEvents();
    if (glfwWindowShouldClose(window_)) {
      if (!doc_.is_modified()) break;
      glfwSetWindowShouldClose(window_, GLFW_FALSE);  // ask first (close_prompt)
      close_requested_ = true;
    }
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    handle_input();
    if (show_ui_) build_ui();
    close_prompt();
    ImGui::Render();
    if (quit_now_) break;
    poll_illustration();
    if (illustrate_mode_) {
      // The illustration view is an ImGui window; the volume is not drawn under it.
      draw_illustration_frame();
      glfwSwapBuffers(window_);
      scene_dirty_ = last_frame_moving_ = false;
      maybe_autosave();
      continue;
    }
    sync_gpu();
    const bool dragging = ImGui::IsMouseDown(0) || ImGui::IsMouseDown(1) || ImGui::IsMouseDown(2);
    const bool moving = force_moving_ || (scene_dirty_ && (dragging || seconds_since(last_change_) < speed_.settle_s));
    const bool reuse = !scene_dirty_ && !last_frame_moving_;
    draw_frame(moving, true, reuse);
    if (!moving) scene_dirty_ = false;
    glfwSwapBuffers(window_);
    maybe_autosave();
  }
}

void ViewerApp::handle_input() {
  ImGuiIO& io = ImGui::GetIO();
  const float sx = io.DisplayFramebufferScale.x, sy = io.DisplayFramebufferScale.y;
  // Image px of the view (y down, origin at the view's top-left).
  const Eigen::Vector2d mouse(io.MousePos.x * sx - view_x(), io.MousePos.y * sy);
  const Eigen::Vector2d delta(io.MouseDelta.x * sx, io.MouseDelta.y * sy);
  const bool in_view = mouse.x() >= 0 && !io.WantCaptureMouse;
  if (!io.WantCaptureKeyboard) {
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) guarded(this, &ViewerApp::show_error, [&] { io.KeyShift ? redo() : undo(); });
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Y, false)) guarded(this, &ViewerApp::show_error, [&] { redo(); });
    if (!io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_G, false)) guarded(this, &ViewerApp::show_error, [&] { grow(GrowMode::Add); });
  }
  if (!doc_.has_volume() || !in_view || illustrate_mode_) return;
  const bool moved = delta.x() != 0 || delta.y() != 0;
  // Left drag rotates (Shift: pans), middle drag pans, right drag turns the clipping plane.
  if (ImGui::IsMouseDragging(0, 2) && moved) {
    if (io.KeyShift) pan(camera_, delta.x(), delta.y());
    else rotate_view(camera_, trackball(camera_, mouse - delta, mouse));
    changed();
  }
  if (ImGui::IsMouseDragging(2, 2) && moved) {
    pan(camera_, delta.x(), delta.y());
    changed();
  }
  if (ImGui::IsMouseDragging(1, 2) && moved && clip_.enabled) {
    const Eigen::Quaterniond q = trackball(camera_, mouse - delta, mouse);
    const Eigen::Matrix3d r = camera_.world_from_camera.toRotationMatrix();
    clip_.normal_world = (r * (q * (r.transpose() * clip_.normal_world))).normalized();
    changed();
  }
  if (io.MouseWheel != 0) {
    if (io.KeyCtrl && clip_.enabled) clip_.offset_mm += 2.0 * io.MouseWheel;
    else zoom(camera_, std::pow(1.1, io.MouseWheel));
    changed();
  }
  // A click (press and release without a drag) picks the seed.
  if (ImGui::IsMouseReleased(0) && io.MouseDragMaxDistanceSqr[0] < 4.0f) {
    guarded(this, &ViewerApp::show_error, [&] {
      pick_at(mouse.x(), mouse.y());
      if (seed_ && grow_on_click_) grow(click_mode_, click_mode_ == GrowMode::New ? new_segment_name_ : std::string());
    });
  }
}

void ViewerApp::build_ui() {
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(view_x()), static_cast<float>(fh)));
  ImGui::Begin("SIV viewer", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (!error_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.45f, 0.4f, 1));
    ImGui::TextWrapped("%s", error_.c_str());
    ImGui::PopStyleColor();
    if (ImGui::SmallButton("Dismiss")) error_.clear();
    ImGui::Separator();
  }
  // The two modes (thesis chapters 5 and 6): segmenting the volume, and illustrating the segments.
  int mode = illustrate_mode_ ? 1 : 0;
  if (ImGui::RadioButton("Segment", &mode, 0) && illustrate_mode_) guarded_call([&] { set_illustration_mode(false); });
  ImGui::SameLine();
  if (ImGui::RadioButton("Illustrate", &mode, 1) && !illustrate_mode_) guarded_call([&] { set_illustration_mode(true); });
  ImGui::Separator();
  if (illustrate_mode_) {
    panel_illustration();
  } else {
    panel_files();
    panel_view();
    panel_classification();
    panel_segmenting();
    panel_segments();
  }
  ImGui::Separator();
  ImGui::TextWrapped("%s", status_.c_str());
  ImGui::End();
  if (illustrate_mode_) illustration_view_window();
}

void ViewerApp::panel_files() {
  if (!ImGui::CollapsingHeader("Files", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::PushItemWidth(-70);
  ImGui::InputText("##volume", &volume_field_);
  ImGui::SameLine();
  if (ImGui::Button("Open##volume"))
    guarded(this, &ViewerApp::show_error, [&] {
      DicomParams dicom;
      dicom.series = series_field_;
      open_volume(volume_field_, dicom);
    });
  ImGui::InputTextWithHint("series", "DICOM series: number or UID", &series_field_);
  if (!recent_.empty() && ImGui::BeginCombo("##recent", "Recent volumes")) {
    for (const auto& r : recent_)
      if (ImGui::Selectable(r.c_str())) {
        volume_field_ = r;
        guarded(this, &ViewerApp::show_error, [&] { open_volume(r); });
      }
    ImGui::EndCombo();
  }
  ImGui::InputText("##seg", &segmentation_field_);
  ImGui::SameLine();
  if (ImGui::Button("Open##seg"))
    guarded(this, &ViewerApp::show_error, [&] {
      doc_.open_segmentation(segmentation_field_);
      current_ = doc_.segmentation().segments.empty() ? 0 : doc_.segmentation().segments.front().id;
      colours_dirty_ = true;
      changed();
    });
  if (ImGui::Button("Save segmentation (.seg.nrrd)")) guarded(this, &ViewerApp::show_error, [&] { save_segmentation(segmentation_field_); });
  ImGui::InputText("##session", &session_field_);
  ImGui::SameLine();
  if (ImGui::Button("Open##session")) guarded(this, &ViewerApp::show_error, [&] { open_session(session_field_); });
  if (ImGui::Button("Save session (with this view)")) guarded(this, &ViewerApp::show_error, [&] { save_session(session_field_); });
  ImGui::PopItemWidth();
  if (!options_.autosave_dir.empty()) {
    ImGui::TextDisabled("autosave: %s", options_.autosave_dir.c_str());
    const auto a = options_.autosave_dir / "autosave.session.json";
    std::error_code ec;
    if (std::filesystem::exists(a, ec) && ImGui::SmallButton("Recover autosave")) guarded(this, &ViewerApp::show_error, [&] { open_session(a); });
  }
}

void ViewerApp::panel_view() {
  if (!ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) return;
  int proj = camera_.projection == Projection::Orthographic ? 0 : 1;
  if (ImGui::RadioButton("Orthographic", &proj, 0) || (ImGui::SameLine(), ImGui::RadioButton("Perspective", &proj, 1))) {
    set_projection(camera_, proj == 0 ? Projection::Orthographic : Projection::Perspective);
    changed();
  }
  for (ViewPreset v : all_views()) {
    if (v != ViewPreset::Anterior) ImGui::SameLine();
    const std::string label(view_name(v).substr(0, 4));
    if (ImGui::SmallButton(label.c_str())) set_view(v);
  }
  if (ImGui::Checkbox("Box", &show_box_)) changed();
  ImGui::SameLine();
  if (ImGui::Checkbox("Segment colours", &show_segments_)) changed();
  ImGui::SameLine();
  if (ImGui::Checkbox("Lighting", &lighting_)) changed();
  ImGui::TextDisabled("drag: rotate, shift/middle drag: pan, wheel: zoom");
  // The clipping plane.
  if (ImGui::Checkbox("Clipping plane", &clip_.enabled)) changed();
  if (clip_.enabled) {
    ImGui::SameLine();
    if (ImGui::SmallButton("Face the viewer")) reset_clip_to_view();
    float off = static_cast<float>(clip_.offset_mm);
    if (ImGui::SliderFloat("offset mm", &off, -200, 200)) {
      clip_.offset_mm = off;
      changed();
    }
    ImGui::Checkbox("truncates growing", &clip_.truncates_growth);
    ImGui::TextDisabled("right drag: turn the plane, ctrl+wheel: move it");
  }
  if (ImGui::TreeNode("Speed")) {
    float full = static_cast<float>(speed_.full_step), moving = static_cast<float>(speed_.moving_step);
    bool edited = false;
    if (ImGui::SliderFloat("still: voxel steps", &full, 0.25f, 4)) speed_.full_step = full, edited = true;
    if (ImGui::SliderFloat("moving: voxel steps", &moving, 0.5f, 8)) speed_.moving_step = moving, edited = true;
    edited |= ImGui::SliderInt("moving: 1/scale", &speed_.moving_scale, 1, 8);
    ImGui::TreePop();
    if (edited) changed();
  }
}

void ViewerApp::panel_classification() {
  if (!ImGui::CollapsingHeader("Classification")) return;
  const double lo = doc_.value_range().min, hi = doc_.value_range().max;
  if (ImGui::SmallButton("Bone")) { tf_ = make_preset(TfPreset::Bone, lo, hi); tf_dirty_ = true; changed(); }
  ImGui::SameLine();
  if (ImGui::SmallButton("Soft tissue")) { tf_ = make_preset(TfPreset::SoftTissue, lo, hi); tf_dirty_ = true; changed(); }
  ImGui::SameLine();
  if (ImGui::SmallButton("Ramps")) { tf_ = make_preset(TfPreset::Ramps, lo, hi); tf_dirty_ = true; changed(); }
  static const char* names[4] = {"red", "green", "blue", "opacity"};
  static const ImU32 colours[4] = {IM_COL32(230, 80, 80, 255), IM_COL32(90, 200, 90, 255), IM_COL32(90, 130, 240, 255), IM_COL32(230, 230, 230, 255)};
  const float width = ImGui::GetContentRegionAvail().x, height = 56;
  for (int ch = 0; ch < 4; ++ch) {
    if (ch == 3 && tf_.use_power_alpha) break;
    ImGui::TextDisabled("%s", names[ch]);
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton(names[ch], ImVec2(width, height));
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(p0, ImVec2(p0.x + width, p0.y + height), IM_COL32(30, 30, 34, 255));
    for (std::size_t i = 0; i < histogram_.size(); ++i) {  // the histogram behind the graph
      const float x0 = p0.x + width * static_cast<float>(i) / static_cast<float>(histogram_.size());
      const float x1 = p0.x + width * static_cast<float>(i + 1) / static_cast<float>(histogram_.size());
      dl->AddRectFilled(ImVec2(x0, p0.y + height * (1 - histogram_[i])), ImVec2(x1, p0.y + height), IM_COL32(60, 60, 70, 255));
    }
    auto& pts = tf_.channels[static_cast<std::size_t>(ch)];
    const auto screen = [&](const TfPoint& q) { return ImVec2(p0.x + q.x * width, p0.y + (1 - q.y) * height); };
    for (int i = 0; i + 1 < kTfPoints; ++i) dl->AddLine(screen(pts[static_cast<std::size_t>(i)]), screen(pts[static_cast<std::size_t>(i + 1)]), colours[ch], 1.5f);
    for (const auto& q : pts) dl->AddCircleFilled(screen(q), 3.5f, colours[ch]);
    // Dragging: the point nearest the press moves with the mouse.
    const ImVec2 m = ImGui::GetIO().MousePos;
    if (ImGui::IsItemActivated()) {
      drag_channel_ = ch;
      float best = 1e30f;
      for (int i = 0; i < kTfPoints; ++i) {
        const ImVec2 s = screen(pts[static_cast<std::size_t>(i)]);
        const float d = (s.x - m.x) * (s.x - m.x) + (s.y - m.y) * (s.y - m.y);
        if (d < best) { best = d; drag_point_ = i; }
      }
    }
    if (ImGui::IsItemActive() && drag_channel_ == ch && drag_point_ >= 0) {
      auto& q = pts[static_cast<std::size_t>(drag_point_)];
      q.x = std::clamp((m.x - p0.x) / width, 0.0f, 1.0f);
      q.y = std::clamp(1 - (m.y - p0.y) / height, 0.0f, 1.0f);
      tidy(tf_, static_cast<TfChannel>(ch), drag_point_);
      tf_dirty_ = true;
      changed();
    }
  }
  if (ImGui::Checkbox("opacity = V^e", &tf_.use_power_alpha)) { tf_dirty_ = true; changed(); }
  if (tf_.use_power_alpha) {
    if (ImGui::SliderFloat("e", &tf_.power_exponent, 0.1f, 10, "%.2f", ImGuiSliderFlags_Logarithmic)) { tf_dirty_ = true; changed(); }
    if (ImGui::SliderFloat("max", &tf_.power_scale, 0, 1)) { tf_dirty_ = true; changed(); }
  }
  ImGui::TextDisabled("%.0f .. %.0f %s", lo, hi, doc_.volume().unit.c_str());
}

void ViewerApp::panel_segmenting() {
  if (!ImGui::CollapsingHeader("Segmenting", ImGuiTreeNodeFlags_DefaultOpen)) return;
  int mode = pick_mode_ == PickMode::EntryPoint ? 0 : 1;
  ImGui::TextDisabled("click picks the seed at");
  if (ImGui::RadioButton("entry point", &mode, 0)) pick_mode_ = PickMode::EntryPoint;
  ImGui::SameLine();
  if (ImGui::RadioButton("opacity >=", &mode, 1)) pick_mode_ = PickMode::OpacityThreshold;
  if (pick_mode_ == PickMode::OpacityThreshold) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    ImGui::SliderFloat("##threshold", &pick_threshold_, 0.01f, 1);
  }
  if (seed_) ImGui::Text("seed %s = %g %s", to_string(seed_->voxel).c_str(), seed_->value, doc_.volume().unit.c_str());
  else ImGui::TextDisabled("no seed yet");
  float tol = static_cast<float>(tolerance_);
  if (ImGui::SliderFloat("tolerance", &tol, 0, 2000, "%.0f", ImGuiSliderFlags_Logarithmic)) tolerance_ = tol;
  ImGui::RadioButton("6", &connectivity_, 6);
  ImGui::SameLine();
  ImGui::RadioButton("26 neighbours", &connectivity_, 26);
  ImGui::InputText("new name", &new_segment_name_);
  if (ImGui::Button("Grow new segment")) guarded(this, &ViewerApp::show_error, [&] { grow(GrowMode::New, new_segment_name_); });
  ImGui::SameLine();
  if (ImGui::Button("Add (G)")) guarded(this, &ViewerApp::show_error, [&] { grow(GrowMode::Add); });
  ImGui::SameLine();
  if (ImGui::Button("Remove")) guarded(this, &ViewerApp::show_error, [&] { grow(GrowMode::Remove); });
  ImGui::Checkbox("grow on click:", &grow_on_click_);
  int cm = static_cast<int>(click_mode_);
  ImGui::SameLine();
  if (ImGui::RadioButton("add", &cm, static_cast<int>(GrowMode::Add))) click_mode_ = GrowMode::Add;
  ImGui::SameLine();
  if (ImGui::RadioButton("remove", &cm, static_cast<int>(GrowMode::Remove))) click_mode_ = GrowMode::Remove;
  ImGui::BeginDisabled(!doc_.can_undo());
  if (ImGui::Button("Undo (Ctrl+Z)")) guarded(this, &ViewerApp::show_error, [&] { undo(); });
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!doc_.can_redo());
  if (ImGui::Button("Redo (Ctrl+Shift+Z)")) guarded(this, &ViewerApp::show_error, [&] { redo(); });
  ImGui::EndDisabled();
}

void ViewerApp::panel_segments() {
  if (!ImGui::CollapsingHeader("Segments", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (ImGui::Button("New empty segment")) guarded(this, &ViewerApp::show_error, [&] { create_segment(unique_segment_name(doc_.segmentation(), new_segment_name_)); });
  ImGui::SliderFloat("overlay opacity", &segment_opacity_, 0.05f, 1);
  const auto counts = segment_voxel_counts(doc_.segmentation());
  const std::vector<Segment> segments = doc_.segmentation().segments;  // a copy: edits below change the table
  for (const Segment& s : segments) {
    ImGui::PushID(s.id);
    ImGui::Separator();
    bool visible = std::find(hidden_.begin(), hidden_.end(), s.id) == hidden_.end();
    if (ImGui::Checkbox("##visible", &visible)) {
      hidden_.erase(std::remove(hidden_.begin(), hidden_.end(), s.id), hidden_.end());
      if (!visible) hidden_.push_back(s.id);
      colours_dirty_ = true;
      changed();
    }
    ImGui::SameLine();
    Rgba c = s.colour_rgba;
    ImGui::ColorEdit4("##colour", c.data(), ImGuiColorEditFlags_NoInputs | ImGuiColorEditFlags_AlphaBar);
    if (ImGui::IsItemDeactivatedAfterEdit()) guarded(this, &ViewerApp::show_error, [&] { apply({SetColourOp{s.name, c}}); });
    ImGui::SameLine();
    const auto it = counts.find(s.id);
    const std::string label = s.name + " (" + std::to_string(it == counts.end() ? 0 : it->second) + ")";
    if (ImGui::Selectable(label.c_str(), current_ == s.id)) current_ = s.id;
    std::string name = s.name;
    ImGui::SetNextItemWidth(120);
    if (ImGui::InputText("##name", &name, ImGuiInputTextFlags_EnterReturnsTrue) && name != s.name)
      guarded(this, &ViewerApp::show_error, [&] { apply({RenameOp{s.name, name}}); });
    ImGui::SameLine();
    int label_n = s.interest_label;
    ImGui::SetNextItemWidth(70);
    if (ImGui::InputInt("label", &label_n) && label_n != s.interest_label)
      guarded(this, &ViewerApp::show_error, [&] { apply({SetLabelOp{s.name, std::clamp(label_n, 1, doc_.segmentation().label_count)}}); });
    const Segment* parent = find_segment(doc_.segmentation(), s.parent);
    ImGui::SetNextItemWidth(120);
    if (ImGui::BeginCombo("parent", parent ? parent->name.c_str() : "(none)")) {
      if (ImGui::Selectable("(none)")) guarded(this, &ViewerApp::show_error, [&] { apply({SetParentOp{s.name, ""}}); });
      for (const Segment& o : segments)
        if (o.id != s.id && ImGui::Selectable(o.name.c_str())) guarded(this, &ViewerApp::show_error, [&] { apply({SetParentOp{s.name, o.name}}); });
      ImGui::EndCombo();
    }
    ImGui::SameLine();
    if (ImGui::SmallButton("Delete")) guarded(this, &ViewerApp::show_error, [&] { apply({DeleteSegmentOp{s.name}}); });
    ImGui::PopID();
  }
}

void ViewerApp::close_prompt() {
  if (close_requested_ && !ImGui::IsPopupOpen("Unsaved changes")) ImGui::OpenPopup("Unsaved changes");
  if (!ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  ImGui::Text("The segmentation has changes that are not saved.");
  if (!doc_.segmentation_path().empty()) {
    if (ImGui::Button("Save and quit")) {
      guarded(this, &ViewerApp::show_error, [&] {
        save_segmentation(doc_.segmentation_path());
        quit_now_ = true;
      });
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
  }
  if (ImGui::Button("Quit without saving")) {
    quit_now_ = true;
    ImGui::CloseCurrentPopup();
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) {
    close_requested_ = false;
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
}

}  // namespace siv::viewer
