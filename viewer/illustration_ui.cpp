// The illustration mode (thesis 6.2, issue 10): the command centre (technique x interest-label matrix, global
// parameters apart from the label's own), the intermediate images, the light on a sphere, the copper-plate
// planes on a trackball, export through render/, style files, sessions and the gallery. The pipeline runs on
// the worker thread (illustration_job.h); this side submits, polls and shows.
#include <epoxy/gl.h>
// GLFW after epoxy.
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/error.h"
#include "io/file_io.h"
#include "png_encode.h"
#include "render/render.h"
#include "view_camera.h"
#include "viewer_app.h"

namespace siv::viewer {
namespace {

using json = nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

GlTexture upload(const RgbaImage& img) {
  GlTexture t = make_texture();
  glBindTexture(GL_TEXTURE_2D, t.get());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, img.width, img.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
  glBindTexture(GL_TEXTURE_2D, 0);
  return t;
}

ImTextureID texture_id(const GlTexture& t) { return reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(t.get())); }

// The image scaled to fit (w, h), aspect kept.
ImVec2 fit(const RgbaImage& img, float w, float h) {
  const float s = std::min(w / std::max(1, img.width), h / std::max(1, img.height));
  return ImVec2(img.width * s, img.height * s);
}

const char* kind_name(LiveRequest::Kind k) {
  switch (k) {
    case LiveRequest::Kind::Preview: return "preview";
    case LiveRequest::Kind::Export: return "export";
    case LiveRequest::Kind::Gallery: return "gallery";
  }
  return "";
}

// The thesis's colours for its command centre: global parameters grey, the label's own pink.
const ImVec4 kGlobalTint(0.30f, 0.30f, 0.32f, 1), kLabelTint(0.55f, 0.25f, 0.40f, 1);

void push_tint(const ImVec4& c) {
  ImGui::PushStyleColor(ImGuiCol_FrameBg, c);
  ImGui::PushStyleColor(ImGuiCol_FrameBgHovered, ImVec4(c.x + 0.1f, c.y + 0.1f, c.z + 0.1f, 1));
  ImGui::PushStyleColor(ImGuiCol_FrameBgActive, ImVec4(c.x + 0.2f, c.y + 0.2f, c.z + 0.2f, 1));
}

}  // namespace

// -------------------------------------------------------------------------------------------------------
// State

void ViewerApp::stop_worker() {
  worker_.reset();
  pending_exports_.clear();  // the worker is gone, and its queue with it
  snapshot_.reset();
  snapshot_version_ = ~std::uint64_t{0};
  shown_.reset();
  panel_textures_.clear();
  gallery_.clear();
  gallery_textures_.clear();
  show_gallery_ = false;
}

std::shared_ptr<const Segmentation> ViewerApp::segmentation_snapshot() {
  if (!snapshot_ || snapshot_version_ != doc_.table_version()) {
    snapshot_ = std::make_shared<const Segmentation>(doc_.segmentation());
    snapshot_version_ = doc_.table_version();
  }
  return snapshot_;
}

void ViewerApp::set_style(const Style& style, const std::string& source) {
  if (source != style_source_) switched_off_.clear();  // another style: what it remembered belonged to the last
  style_ = style;
  has_style_ = true;
  style_source_ = source;
  const auto rows = label_rows(style_, doc_.segmentation());
  if (!rows.empty() && std::none_of(rows.begin(), rows.end(), [&](const LabelRow& r) { return r.label == selected_label_; }))
    selected_label_ = rows.front().label;
  style_changed();
}

void ViewerApp::ensure_style() {
  if (has_style_) return;
  const json& s = doc_.session_style();
  try {
    if (s.is_object()) set_style(parse_style(s, doc_.session_path()), "the session");
    else if (s.is_string()) set_style(read_style(resolve_style_path(s.get<std::string>(), preset_search_dirs())), s.get<std::string>());
    else set_style(read_style(resolve_style_path("default", preset_search_dirs())), "default");
  } catch (const Error& e) {
    show_error(e.what());
    set_style(Style{}, "built-in defaults");
  }
}

void ViewerApp::style_changed() {
  preview_wanted_ = true;
  illus_error_.clear();
}

void ViewerApp::set_illustration_mode(bool on) {
  if (on && !doc_.has_volume()) throw InputError("", "", "open a volume and segment it first");
  illustrate_mode_ = on;
  if (on) {
    ensure_style();
    preview_wanted_ = true;
  }
  changed();
}

LiveRequest ViewerApp::live_request(LiveRequest::Kind kind) {
  if (!worker_) worker_ = std::make_unique<IllustrationWorker>(doc_.volume());
  LiveRequest r;
  r.kind = kind;
  r.style = style_;
  r.view = camera_;
  r.segmentation = segmentation_snapshot();
  r.segmentation_version = doc_.table_version();
  r.preview_px = preview_px_;
  r.frame_segments = frame_segments_;
  return r;
}

void ViewerApp::request_preview() {
  if (!doc_.has_volume()) return;
  LiveRequest r = live_request(LiveRequest::Kind::Preview);  // first: it starts the worker
  preview_id_ = worker_->submit(std::move(r));
  preview_submitted_ = std::chrono::steady_clock::now();
  preview_wanted_ = false;
}

void ViewerApp::poll_illustration() {
  if (illustrate_mode_ && snapshot_ && snapshot_version_ != doc_.table_version()) preview_wanted_ = true;  // an undo, say
  if (illustrate_mode_ && preview_wanted_) request_preview();
  if (!worker_) return;
  for (LiveResult& r : worker_->take_results()) {
    if (r.kind == LiveRequest::Kind::Export) pending_exports_.erase(r.id);
    // A preview superseded by a newer one says nothing, not even its error (the style has moved on).
    if (r.kind == LiveRequest::Kind::Preview && r.id != preview_id_) continue;
    if (r.cancelled) {
      illus_status_ = std::string(kind_name(r.kind)) + " cancelled";
      continue;
    }
    if (!r.error.empty()) {
      illus_error_ = r.error;
      show_error(r.error);
      continue;
    }
    if (r.kind == LiveRequest::Kind::Gallery) {
      gallery_ = std::move(r.gallery);
      gallery_textures_.clear();
      for (const GalleryPick& g : gallery_) gallery_textures_.push_back(upload(g.image));
      show_gallery_ = true;
      illus_status_ = "gallery ready: click a picture to adopt it";
      report("gallery: " + std::to_string(gallery_.size()) + " variations in " + std::to_string(static_cast<int>(r.seconds * 1000)) + " ms; click one to adopt it");
      continue;
    }
    illus_error_.clear();  // the newest picture came out
    panel_textures_.clear();
    for (const PanelImage& p : r.panels) panel_textures_.push_back(upload(p.image));
    if (panel_selected_ >= r.panels.size()) panel_selected_ = 0;
    char line[300];
    if (r.kind == LiveRequest::Kind::Preview) {
      last_latency_s_ = seconds_since(preview_submitted_);
      std::snprintf(line, sizeof line, "preview %d x %d: %.0f ms (%s%s%s%d layers made, %d reused; pipeline %.0f ms, pictures %.0f ms)",
                    r.camera.width_px, r.camera.height_px, 1000 * last_latency_s_, r.stats.cast ? "ray cast, " : "",
                    r.stats.lit ? "light, " : "", r.stats.edges ? "edges, " : "", r.stats.layers_made, r.stats.layers_reused,
                    1000 * r.pipeline_seconds, 1000 * (r.seconds - r.pipeline_seconds));
    } else {
      last_written_ = r.written;
      std::string files;
      for (const auto& w : r.written) files += (files.empty() ? "" : ", ") + w.string();
      std::snprintf(line, sizeof line, "exported %d x %d in %.1f s: %s", r.camera.width_px, r.camera.height_px, r.seconds, files.c_str());
    }
    illus_status_ = line;
    report(line);
    shown_ = std::move(r);
  }
}

void ViewerApp::wait_illustration() {
  if (illustrate_mode_ && preview_wanted_) request_preview();
  if (!worker_) return;
  worker_->wait_idle();
  poll_illustration();
  if (!illus_error_.empty()) throw InputError("", "", illus_error_);
}

// -------------------------------------------------------------------------------------------------------
// Files

void ViewerApp::export_illustration(const std::filesystem::path& path, bool force) {
  if (!doc_.has_volume()) throw InputError(path, "", "nothing to export: no volume is open");
  ensure_style();
  if (!render::format_from_path(path)) throw InputError(path, "", "unknown output format (use .png, .pdf, .svg, .ps or .eps)");
  std::error_code ec;
  if (!force && (std::filesystem::exists(path, ec) || export_pending(path)))
    throw InputError(path, "", "already exists or is being exported (the viewer asks before overwriting; scripts say \"export PATH force\")");
  LiveRequest r = live_request(LiveRequest::Kind::Export);
  r.outputs = {path};
  const std::uint64_t id = worker_->submit(std::move(r));
  pending_exports_[id] = path;
  preview_wanted_ = false;  // the view shows the exported drawing until the next change
  illus_status_ = "exporting " + path.string() + " at " + std::to_string(style_.gbuffer.size_px) + " px ...";
}

void ViewerApp::switch_technique(int label, Technique t, bool on) {
  // A label's own parameters are kept while the technique is off, so switching it on again gives them back.
  const std::pair<int, int> key{label, static_cast<int>(t)};
  if (!on && technique_on(style_, label, t) && !technique_inherited(style_, label, t)) switched_off_[key] = technique_json(style_, label, t);
  const auto it = switched_off_.find(key);
  const Style s = set_technique(style_, label, t, on, on && it != switched_off_.end() ? &it->second : nullptr);
  if (on) switched_off_.erase(key);
  set_style(s, style_source_);
}

bool ViewerApp::export_pending(const std::filesystem::path& path) const {
  return std::any_of(pending_exports_.begin(), pending_exports_.end(), [&](const auto& e) { return e.second == path; });
}

void ViewerApp::save_style(const std::filesystem::path& path, bool force) {
  ensure_style();
  std::error_code ec;
  if (!force && std::filesystem::exists(path, ec)) throw InputError(path, "", "already exists (scripts say \"save-style PATH force\")");
  const std::string text = style_to_json(style_).dump(2) + "\n";
  write_file_atomic(path, std::as_bytes(std::span(text.data(), text.size())));
  report("wrote " + path.string());
}

void ViewerApp::save_illustration_session(const std::filesystem::path& path) {
  ensure_style();
  // The camera the export uses, so `siv render --session` draws exactly the exported picture.
  const Camera camera = illustration_camera(camera_, style_, style_.gbuffer.size_px, frame_segments_ ? &doc_.segmentation() : nullptr);
  doc_.save_session(path, camera, style_to_json(style_));
  session_field_ = path.string();
  segmentation_field_ = doc_.segmentation_path().string();
  report("wrote " + path.string() + " (camera and style of the illustration) and " + doc_.segmentation_path().string());
}

void ViewerApp::request_gallery(int count) {
  if (!doc_.has_volume()) throw InputError("", "", "no volume is open");
  ensure_style();
  LiveRequest r = live_request(LiveRequest::Kind::Gallery);
  r.gallery_count = count;
  worker_->submit(std::move(r));
  illus_status_ = "making a gallery ...";
}

void ViewerApp::adopt_gallery(std::size_t index) {
  if (index >= gallery_.size()) throw InputError("", "", "the gallery has " + std::to_string(gallery_.size()) + " pictures, no number " + std::to_string(index + 1));
  Style s = gallery_[index].style;
  s.gbuffer.size_px = style_.gbuffer.size_px;  // the gallery drew at the preview's size
  set_style(s, "gallery: " + gallery_[index].caption);
  show_gallery_ = false;
  report("adopted " + gallery_[index].caption);
}

// -------------------------------------------------------------------------------------------------------
// Panels

void ViewerApp::panel_illustration() {
  ensure_style();
  // Background work: what runs, how far, and a way to stop it.
  const JobProgress p = worker_ ? worker_->progress() : JobProgress{};
  if (p.busy) {
    char overlay[160];
    std::snprintf(overlay, sizeof overlay, "%s: %s", kind_name(p.kind), p.stage.c_str());
    ImGui::ProgressBar(static_cast<float>(p.fraction), ImVec2(-70, 0), overlay);
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) worker_->cancel();
  } else {
    ImGui::TextDisabled("%s", illus_status_.empty() ? "idle" : illus_status_.c_str());
  }
  if (!illus_error_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.45f, 0.4f, 1));
    ImGui::TextWrapped("%s", illus_error_.c_str());
    ImGui::PopStyleColor();
  }
  if (ImGui::CollapsingHeader("Style", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::TextDisabled("from %s", style_source_.c_str());
    ImGui::PushItemWidth(-70);
    if (ImGui::BeginCombo("##preset", "Presets")) {
      for (const std::string& name : preset_names(preset_search_dirs()))
        if (ImGui::Selectable(name.c_str()))
          guarded_call([&] { set_style(read_style(resolve_style_path(name, preset_search_dirs())), name); });
      ImGui::EndCombo();
    }
    ImGui::InputText("##stylefile", &style_field_);
    ImGui::SameLine();
    if (ImGui::Button("Load##style"))
      guarded_call([&] { set_style(read_style(resolve_style_path(style_field_, preset_search_dirs())), style_field_); });
    ImGui::InputText("##stylesave", &style_save_field_);
    ImGui::SameLine();
    if (ImGui::Button("Save##style")) guarded_call([&] { save_style(style_save_field_, false); });
    ImGui::PopItemWidth();
    if (ImGui::SliderInt("preview px", &preview_px_, 128, 1024)) style_changed();
    if (ImGui::Checkbox("frame the segments", &frame_segments_)) style_changed();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("on: the view's direction, framed on what is drawn; off: the view's zoom and pan as they are");
  }
  illustration_matrix();
  illustration_parameters();
  illustration_light();
  illustration_output();
}

void ViewerApp::illustration_matrix() {
  if (!ImGui::CollapsingHeader("Techniques x labels", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const auto rows = label_rows(style_, doc_.segmentation());
  if (rows.empty()) {
    ImGui::TextWrapped("No segments yet: grow some in Segment mode (each segment's interest label is a row here).");
    return;
  }
  ImGui::TextDisabled("tick a technique for a label; click a name to edit it");
  if (ImGui::BeginTable("matrix", 6, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("label", ImGuiTableColumnFlags_WidthStretch);
    for (const char* head : {"Shade", "Line", "Copper", "Hatch", "Stipple"}) ImGui::TableSetupColumn(head);
    ImGui::TableHeadersRow();
    for (const LabelRow& row : rows) {
      ImGui::PushID(row.label);
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      const auto c = label_colour(row.label);
      ImGui::ColorButton("##c", ImVec4(c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, 1), ImGuiColorEditFlags_NoTooltip, ImVec2(10, 10));
      ImGui::SameLine();
      const std::string label = std::to_string(row.label) + " " + row.name;
      if (ImGui::Selectable(label.c_str(), selected_label_ == row.label)) selected_label_ = row.label;
      for (std::size_t i = 0; i < kTechniques.size(); ++i) {
        ImGui::TableSetColumnIndex(static_cast<int>(i + 1));
        const Technique t = kTechniques[i];
        bool on = technique_on(style_, row.label, t);
        ImGui::PushID(static_cast<int>(i));
        if (ImGui::Checkbox("##on", &on)) guarded_call([&] { switch_technique(row.label, t, on); });
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s for label %d%s", technique_title(t), row.label,
                                                      technique_inherited(style_, row.label, t) ? " (from labels.default)" : "");
        if (on && ImGui::IsItemClicked(1)) {
          selected_label_ = row.label;
          selected_technique_ = t;
        }
        ImGui::PopID();
      }
      ImGui::PopID();
    }
    ImGui::EndTable();
  }
  // Which technique of the selected label the parameters below show.
  ImGui::TextDisabled("edit label %d:", selected_label_);
  for (Technique t : kTechniques) {
    ImGui::SameLine();
    if (ImGui::RadioButton(technique_title(t), selected_technique_ == t)) selected_technique_ = t;
  }
}

bool ViewerApp::json_editor(const std::string& path, const json& value, int depth) {
  // One widget per key, by its type; an edit is applied through set_style_value (strict reading).
  bool edited = false;
  const auto apply = [&](const json& v) {
    guarded_call([&] { set_style(set_style_value(style_, path, v), style_source_); });
    edited = true;
  };
  const std::string key = path.substr(path.rfind('.') + 1);
  if (value.is_object()) {
    if (key == "family") ImGui::SetNextItemOpen(true, ImGuiCond_FirstUseEver);  // shows the planes' trackball
    if (depth > 0 && !ImGui::TreeNode(key.c_str())) return false;
    if (key == "family" || key == "cross_family") plane_trackball(path, value);
    for (const auto& [k, v] : value.items()) edited |= json_editor(path + "." + k, v, depth + 1);
    if (depth > 0) ImGui::TreePop();
    return edited;
  }
  ImGui::PushID(path.c_str());
  if (value.is_boolean()) {
    bool b = value.get<bool>();
    if (ImGui::Checkbox(key.c_str(), &b)) apply(b);
  } else if (value.is_number_integer() || value.is_number_unsigned()) {
    // 64-bit: seeds go up to 2^53 - 1, and an int would wrap them (and write the wrapped value back).
    std::int64_t i = value.is_number_unsigned() ? static_cast<std::int64_t>(std::min<std::uint64_t>(value.get<std::uint64_t>(), INT64_MAX))
                                                : value.get<std::int64_t>();
    const float speed = std::max(1.0f, std::abs(static_cast<float>(i)) * 0.01f);
    if (ImGui::DragScalar(key.c_str(), ImGuiDataType_S64, &i, speed)) apply(i);
  } else if (value.is_number()) {
    double d = value.get<double>();
    const float speed = static_cast<float>(std::max(std::abs(d) * 0.005, 0.001));
    if (ImGui::DragScalar(key.c_str(), ImGuiDataType_Double, &d, speed, nullptr, nullptr, "%.4g")) apply(d);
  } else if (value.is_string()) {
    const auto& choices = enum_choices(key);
    const std::string s = value.get<std::string>();
    if (!choices.empty()) {
      if (ImGui::BeginCombo(key.c_str(), s.c_str())) {
        for (const std::string& c : choices)
          if (ImGui::Selectable(c.c_str(), c == s)) apply(c);
        ImGui::EndCombo();
      }
    } else {
      std::string t = s;
      if (ImGui::InputText(key.c_str(), &t, ImGuiInputTextFlags_EnterReturnsTrue)) apply(t);
    }
  } else if (value.is_array() && value.size() <= 4 && std::all_of(value.begin(), value.end(), [](const json& v) { return v.is_number(); })) {
    double v[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < value.size(); ++i) v[i] = value[i].get<double>();
    if (ImGui::DragScalarN(key.c_str(), ImGuiDataType_Double, v, static_cast<int>(value.size()), 0.005f, nullptr, nullptr, "%.3f"))
      apply(json(std::vector<double>(v, v + value.size())));
  } else if (value.is_null()) {
    ImGui::TextDisabled("%s: none", key.c_str());
  } else {
    ImGui::TextDisabled("%s: %s", key.c_str(), value.dump().c_str());
  }
  ImGui::PopID();
  return edited;
}

void ViewerApp::plane_trackball(const std::string& path, const json& family) {
  // A small virtual trackball (thesis 6.6.1): dragging turns the plane family's world rotation about the
  // camera's axes, so the lines turn the way the hand moves.
  const float size = 96;
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("trackball", ImVec2(size, size));
  const bool active = ImGui::IsItemActive();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 c(p0.x + size / 2, p0.y + size / 2);
  const double r = size / 2 - 3;
  dl->AddCircleFilled(c, static_cast<float>(r), IM_COL32(45, 45, 52, 255), 40);
  dl->AddCircle(c, static_cast<float>(r), IM_COL32(150, 150, 160, 255), 40);
  // The planes' normal in camera axes (x right, y down, z away from the viewer), and the circles they cut
  // from a unit sphere, projected as the view sees them: front halves bright, back halves dim.
  const CopperplateParams cp = *style_.label_style(selected_label_).copperplate;
  const PlaneFamily& fam = path.ends_with("cross_family") && cp.cross_family ? *cp.cross_family : cp.family;
  const Eigen::Vector3d n = camera_.world_from_camera.conjugate() * plane_normal(fam, camera_);
  const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  for (int k = -3; k <= 3; ++k) {
    const double off = k * 0.25, half = std::sqrt(1 - off * off);
    Eigen::Vector3d prev = n * off + half * e1;
    for (int s = 1; s <= 48; ++s) {
      const double t = 2 * kPi * s / 48;
      const Eigen::Vector3d q = n * off + half * (std::cos(t) * e1 + std::sin(t) * e2);
      const bool front = q.z() + prev.z() < 0;
      dl->AddLine(ImVec2(c.x + static_cast<float>(prev.x() * r), c.y + static_cast<float>(prev.y() * r)),
                  ImVec2(c.x + static_cast<float>(q.x() * r), c.y + static_cast<float>(q.y() * r)),
                  front ? IM_COL32(230, 200, 120, 255) : IM_COL32(110, 100, 80, 255), front ? 1.4f : 1.0f);
      prev = q;
    }
  }
  ImGui::SameLine();
  ImGui::TextDisabled("drag to turn\nthe planes");
  const ImGuiIO& io = ImGui::GetIO();
  if (active && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
    // A drag turns about the camera axis perpendicular to it, by its length over the radius.
    const Eigen::Vector3d axis_cam(io.MouseDelta.y, -io.MouseDelta.x, 0);
    const Eigen::Quaterniond q_cam(Eigen::AngleAxisd(-axis_cam.norm() / r, axis_cam.normalized()));
    const Eigen::Quaterniond q_world = camera_.world_from_camera * q_cam * camera_.world_from_camera.conjugate();
    const json& w = family["rotation_wxyz"];
    const Eigen::Quaterniond old(w[0].get<double>(), w[1].get<double>(), w[2].get<double>(), w[3].get<double>());
    const Eigen::Quaterniond now = (q_world * old).normalized();
    guarded_call([&] { set_style(set_style_value(style_, path + ".rotation_wxyz", json{now.w(), now.x(), now.y(), now.z()}), style_source_); });
  }
}

void ViewerApp::illustration_parameters() {
  // The global parameters (grey) are set apart from the selected label's technique (pink), as in the thesis.
  if (ImGui::CollapsingHeader("Label parameters", ImGuiTreeNodeFlags_DefaultOpen)) {
    push_tint(kLabelTint);
    const json params = technique_json(style_, selected_label_, selected_technique_);
    ImGui::Text("label %d, %s", selected_label_, technique_title(selected_technique_));
    if (params.is_null()) {
      ImGui::TextDisabled("off for this label: tick it in the matrix");
    } else {
      if (technique_inherited(style_, selected_label_, selected_technique_))
        ImGui::TextDisabled("from labels.default; an edit copies it to this label");
      ImGui::PushItemWidth(-150);
      json_editor("labels." + std::to_string(selected_label_) + "." + technique_key(selected_technique_), params, 0);
      ImGui::PopItemWidth();
    }
    ImGui::PopStyleColor(3);
  }
  if (ImGui::CollapsingHeader("Global parameters")) {
    push_tint(kGlobalTint);
    const json j = style_to_json(style_);
    ImGui::PushItemWidth(-150);
    for (const char* section : {"page", "background", "seed", "gbuffer", "shading", "outline"})
      if (j.contains(section)) {
        if (j[section].is_object()) {
          if (ImGui::TreeNode(section)) {
            for (const auto& [k, v] : j[section].items()) json_editor(std::string(section) + "." + k, v, 1);
            ImGui::TreePop();
          }
        } else {
          json_editor(section, j[section], 1);
        }
      }
    ImGui::PopItemWidth();
    ImGui::PopStyleColor(3);
  }
}

void ViewerApp::illustration_light() {
  if (!ImGui::CollapsingHeader("Light", ImGuiTreeNodeFlags_DefaultOpen)) return;
  push_tint(kGlobalTint);
  // A shaded sphere: drag on it to place the light (the centre is the viewer's direction, the rim 90 degrees,
  // beyond the rim up to 180 degrees: light from behind). theta and phi as style.h defines them.
  const float size = 110;
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("light sphere", ImVec2(size, size));
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 c(p0.x + size / 2, p0.y + size / 2);
  const float R = size / 2 - 2;
  const LightParams& L = style_.light;
  const double th = L.theta_deg * kPi / 180, ph = L.phi_deg * kPi / 180;
  // Toward the light in camera axes (x right, y down, z toward the viewer here): phi 0 = from the left.
  const Eigen::Vector3d l(-std::sin(th) * std::cos(ph), -std::sin(th) * std::sin(ph), std::cos(th));
  const int cells = 22;
  const float cell = 2 * R / cells;
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const double x = (i + 0.5) / cells * 2 - 1, y = (j + 0.5) / cells * 2 - 1;
      if (x * x + y * y > 1) continue;
      const Eigen::Vector3d n(x, y, std::sqrt(1 - x * x - y * y));
      const double v = std::clamp(L.ambient + L.diffuse * std::max(0.0, n.dot(l)), 0.0, 1.0);
      const auto b = static_cast<int>(40 + 200 * v);
      const ImVec2 a(c.x - R + i * cell, c.y - R + j * cell);
      dl->AddRectFilled(a, ImVec2(a.x + cell + 0.5f, a.y + cell + 0.5f), IM_COL32(b, b, b, 255));
    }
  dl->AddCircle(c, R, IM_COL32(150, 150, 160, 255), 48);
  const float rr = static_cast<float>(L.theta_deg / 180.0) * R * 2;  // linear in theta: the rim is 90 degrees
  const ImVec2 dot(c.x - rr * static_cast<float>(std::cos(ph)), c.y - rr * static_cast<float>(std::sin(ph)));
  dl->AddCircleFilled(dot, 5, IM_COL32(255, 210, 60, 255));
  if (ImGui::IsItemActive() && ImGui::IsMouseDown(0)) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    const double dx = m.x - c.x, dy = m.y - c.y;
    const double theta = std::clamp(std::hypot(dx, dy) / (2 * R) * 180, 0.0, 180.0);
    double phi = std::atan2(-dy, -dx) * 180 / kPi;
    if (phi < 0) phi += 360;
    if (std::abs(theta - L.theta_deg) > 0.5 || std::abs(phi - L.phi_deg) > 0.5) {
      Style s = style_;
      s.light.theta_deg = std::round(theta);
      s.light.phi_deg = std::round(phi) >= 360 ? 0 : std::round(phi);
      guarded_call([&] { set_style(parse_style(style_to_json(s)), style_source_); });
    }
  }
  ImGui::SameLine();
  ImGui::BeginGroup();
  ImGui::TextDisabled("drag on the sphere");
  ImGui::PushItemWidth(90);
  const json light = style_to_json(style_)["light"];
  for (const char* k : {"theta_deg", "phi_deg", "ambient", "diffuse", "specular"}) json_editor(std::string("light.") + k, light[k], 1);
  ImGui::PopItemWidth();
  ImGui::EndGroup();
  ImGui::PushItemWidth(-150);
  for (const char* k : {"specular_exponent", "value_weight", "blur_sigma_mm"}) json_editor(std::string("light.") + k, light[k], 1);
  ImGui::PopItemWidth();
  ImGui::PopStyleColor(3);
}

void ViewerApp::illustration_output() {
  if (!ImGui::CollapsingHeader("Output", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::PushItemWidth(-70);
  ImGui::InputText("##export", &export_field_);
  ImGui::SameLine();
  if (ImGui::Button("Export")) {
    std::error_code ec;
    if (std::filesystem::exists(export_field_, ec) || export_pending(export_field_)) pending_overwrite_ = export_field_;
    else guarded_call([&] { export_illustration(export_field_, false); });
  }
  ImGui::TextDisabled(".pdf .svg .ps .eps .png, at the style's %d px", style_.gbuffer.size_px);
  ImGui::InputText("##isession", &illus_session_field_);
  ImGui::SameLine();
  if (ImGui::Button("Save##isession")) guarded_call([&] { save_illustration_session(illus_session_field_); });
  ImGui::TextDisabled("session: segmentation, camera and this style");
  ImGui::PopItemWidth();
  if (ImGui::Button("Gallery: 9 variations")) guarded_call([&] { request_gallery(9); });
  if (!gallery_.empty()) {
    ImGui::SameLine();
    ImGui::Checkbox("show", &show_gallery_);
  }
  if (!pending_overwrite_.empty()) ImGui::OpenPopup("Overwrite?");
  if (ImGui::BeginPopupModal("Overwrite?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s exists. Overwrite it?", pending_overwrite_.c_str());
    if (ImGui::Button("Overwrite")) {
      guarded_call([&] { export_illustration(pending_overwrite_, true); });
      pending_overwrite_.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel##overwrite")) {
      pending_overwrite_.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

void ViewerApp::illustration_view_window() {
  // The view area: the selected intermediate image large, the others as a row of buttons (or the gallery).
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  const float x0 = static_cast<float>(view_x());
  ImGui::SetNextWindowPos(ImVec2(x0, 0));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(fw) - x0, static_cast<float>(fh)));
  ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(0.08f, 0.08f, 0.09f, 1));
  ImGui::Begin("Illustration", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                             ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoBringToFrontOnFocus);
  if (show_gallery_ && !gallery_.empty()) {
    ImGui::Text("Gallery: the most different variations of this style. Click one to adopt it.");
    ImGui::SameLine();
    if (ImGui::SmallButton("Close")) show_gallery_ = false;
    const int cols = 3;
    const float avail = ImGui::GetContentRegionAvail().x;
    const float cell = avail / cols - 8;
    for (std::size_t i = 0; i < gallery_.size(); ++i) {
      if (i % cols) ImGui::SameLine();
      ImGui::BeginGroup();
      ImGui::PushID(static_cast<int>(i));
      const ImVec2 sz = fit(gallery_[i].image, cell, cell * 0.8f);
      if (ImGui::ImageButton(texture_id(gallery_textures_[i]), sz)) guarded_call([&] { adopt_gallery(i); });
      ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + cell);
      ImGui::TextWrapped("%zu. %s", i + 1, gallery_[i].caption.c_str());
      ImGui::PopTextWrapPos();
      ImGui::PopID();
      ImGui::EndGroup();
    }
  } else if (shown_ && !panel_textures_.empty()) {
    for (std::size_t i = 0; i < shown_->panels.size(); ++i) {
      if (i) ImGui::SameLine();
      if (ImGui::GetContentRegionAvail().x < 90) ImGui::NewLine();
      if (ImGui::RadioButton(shown_->panels[i].title.c_str(), panel_selected_ == i)) panel_selected_ = i;
    }
    if (panel_selected_ == 1 && !shown_->legend.empty()) {  // the label map's legend
      for (const LegendEntry& e : shown_->legend) {
        ImGui::ColorButton(("##l" + std::to_string(e.label)).c_str(), ImVec4(e.colour[0] / 255.f, e.colour[1] / 255.f, e.colour[2] / 255.f, 1),
                           ImGuiColorEditFlags_NoTooltip, ImVec2(12, 12));
        ImGui::SameLine();
        ImGui::Text("%d %s", e.label, e.name.c_str());
        ImGui::SameLine();
      }
      ImGui::NewLine();
    }
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const RgbaImage& img = shown_->panels[panel_selected_].image;
    ImGui::Image(texture_id(panel_textures_[panel_selected_]), fit(img, avail.x, avail.y - 4));
  } else {
    ImGui::TextDisabled("%s", doc_.segmentation().segments.empty() ? "No segments yet: grow some in Segment mode."
                                                                   : "rendering the preview ...");
  }
  ImGui::End();
  ImGui::PopStyleColor();
}

void ViewerApp::draw_illustration_frame() {
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  glViewport(0, 0, fw, fh);
  glClearColor(0.08f, 0.08f, 0.09f, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

// -------------------------------------------------------------------------------------------------------
// Scripts and the latency measure

bool ViewerApp::run_illustration_command(const ScriptCommand& c) {
  const std::string& n = c.name;
  const auto arg = [&](std::size_t i) { return c.args.at(i); };
  // "export PATH [force]" and the others take a path that may hold spaces: the last word decides.
  const auto path_and_force = [&]() -> std::pair<std::string, bool> {
    std::string p = arg(0);
    if (p.size() > 6 && p.ends_with(" force")) return {p.substr(0, p.size() - 6), true};
    return {p, false};
  };
  if (n == "mode") set_illustration_mode(arg(0) == "illustrate");
  else if (n == "style") set_style(read_style(resolve_style_path(arg(0), preset_search_dirs())), arg(0));
  else if (n == "technique") {
    const auto t = technique_from_key(arg(1));
    if (!t) throw InputError("", "", "unknown technique \"" + arg(1) + "\" (shading, outline, copperplate, hatching, stipple)");
    ensure_style();
    switch_technique(static_cast<int>(script_number(c, 0)), *t, script_on(c, 2));
  } else if (n == "set") {
    ensure_style();
    set_style(set_style_value(style_, arg(0), parse_value_word(arg(1))), style_source_);
  } else if (n == "light") {
    ensure_style();
    Style s = set_style_value(style_, "light.theta_deg", script_number(c, 0));
    set_style(set_style_value(s, "light.phi_deg", script_number(c, 1)), style_source_);
  } else if (n == "frame") {
    frame_segments_ = script_on(c, 0);
    style_changed();
  } else if (n == "preview-size") {
    preview_px_ = static_cast<int>(script_number(c, 0));
    style_changed();
  } else if (n == "wait") wait_illustration();
  else if (n == "panel") {
    wait_illustration();
    if (!shown_) throw InputError("", "", "no illustration yet (mode illustrate first)");
    for (std::size_t i = 0; i < shown_->panels.size(); ++i)
      if (shown_->panels[i].title == arg(0)) {
        panel_selected_ = i;
        return true;
      }
    std::string names;
    for (const auto& p : shown_->panels) names += (names.empty() ? "" : ", ") + p.title;
    throw InputError("", "", "no panel \"" + arg(0) + "\" (there are: " + names + ")");
  } else if (n == "export") {
    const auto [path, force] = path_and_force();
    export_illustration(path, force);
    wait_illustration();
    if (last_written_.empty() || last_written_.back() != std::filesystem::path(path)) throw InputError(path, "", "the export did not finish");
  } else if (n == "save-style") {
    const auto [path, force] = path_and_force();
    save_style(path, force);
  } else if (n == "gallery") {
    request_gallery(c.args.empty() ? 9 : static_cast<int>(script_number(c, 0)));
    wait_illustration();
    for (std::size_t i = 0; i < gallery_.size(); ++i) report("gallery " + std::to_string(i + 1) + ": " + gallery_[i].caption);
  } else if (n == "adopt") {
    adopt_gallery(static_cast<std::size_t>(script_number(c, 0)) - 1);
  } else if (n == "benchmark-illustration") benchmark_illustration();
  else if (n == "screenshot" && illustrate_mode_) {
    // Without panels the picture is the selected image itself, as the worker made it.
    wait_illustration();
    if (!shown_) throw InputError("", "", "no illustration to write");
    const RgbaImage& img = shown_->panels[std::min(panel_selected_, shown_->panels.size() - 1)].image;
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 3);
    for (std::size_t i = 0, n3 = rgb.size() / 3; i < n3; ++i)
      for (int k = 0; k < 3; ++k) rgb[3 * i + static_cast<std::size_t>(k)] = img.rgba[4 * i + static_cast<std::size_t>(k)];
    write_file_atomic(arg(0), render::encode_rgb_png(rgb, img.width, img.height, img.width * 3, 96));
    report("wrote " + arg(0) + " (" + std::to_string(img.width) + " x " + std::to_string(img.height) + ")");
  } else {
    return false;
  }
  return true;
}

void ViewerApp::benchmark_illustration() {
  // The time from a parameter change to the updated final image (worker, panels and upload included) at the
  // preview size, per technique the style draws: the technique's density parameter on its first label is
  // moved by 10 % and back, three times, and the best is kept (the machine is shared).
  ensure_style();
  if (!illustrate_mode_) set_illustration_mode(true);
  wait_illustration();  // the first preview: ray cast and everything
  const double first = last_latency_s_;
  report("benchmark-illustration: first preview (ray cast included): " + std::to_string(static_cast<int>(1000 * first)) + " ms at " +
         std::to_string(preview_px_) + " px");
  const std::pair<Technique, const char*> knobs[] = {{Technique::Shading, "threshold"},
                                                     {Technique::Outline, "width_pt"},
                                                     {Technique::Copperplate, "spacing_mm"},
                                                     {Technique::Hatching, "spacing_mm"},
                                                     {Technique::Stipple, "spacing_mm"}};
  for (const auto& [t, key] : knobs) {
    int label = 0;
    for (const LabelRow& r : label_rows(style_, doc_.segmentation()))
      if (technique_on(style_, r.label, t)) {
        label = r.label;
        break;
      }
    if (!label) continue;
    const std::string path = "labels." + std::to_string(label) + "." + technique_key(t) + "." + key;
    const double base = technique_json(style_, label, t)[key].get<double>();
    double best = 1e30;
    for (int k = 0; k < 6; ++k) {
      set_style(set_style_value(style_, path, k % 2 ? base : base != 0 ? base * 1.1 : 0.1), style_source_);
      wait_illustration();
      best = std::min(best, last_latency_s_);
    }
    char line[200];
    std::snprintf(line, sizeof line, "benchmark-illustration: %s (%s): %.0f ms from the change to the new final image", technique_title(t),
                  path.c_str(), 1000 * best);
    report(line);
  }
  Style s = set_style_value(style_, "light.theta_deg", style_.light.theta_deg > 60 ? style_.light.theta_deg - 20 : style_.light.theta_deg + 20);
  set_style(s, style_source_);
  wait_illustration();
  char line[200];
  std::snprintf(line, sizeof line, "benchmark-illustration: light direction (every layer): %.0f ms", 1000 * last_latency_s_);
  report(line);
}

}  // namespace siv::viewer
