// Slices, textures and lines in OpenGL 3.3 core.
#include "volume_renderer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "view_camera.h"

namespace siv::viewer {
namespace {

constexpr int kTfTableSize = 4096;
// Empty-space cells of 2^3 bricks (16^3 voxels). On the sample CT under the bone preset they keep about
// half the fragments of the one visible box (the brain inside the skull, the air beside the face) for a
// few thousand more triangles per frame; 8^3-voxel cells cost more on the CPU than they save.
constexpr int kCellBricks = 2;

const char* kSliceVertex = R"(#version 330 core
layout(location = 0) in vec3 voxel;
uniform mat4 clip_from_voxel;
uniform vec3 inv_size;
out vec3 tc;
void main() {
  tc = (voxel + 0.5) * inv_size;
  gl_Position = clip_from_voxel * vec4(voxel, 1.0);
}
)";

// Premultiplied colour, composited back to front with (ONE, ONE_MINUS_SRC_ALPHA). The volume texel holds the
// gradient (rgb, shading_texels' encoding: length = strength) and the value (a).
// Compiled twice, with LIGHTING 1 and 0: llvmpipe runs both sides of a branch (masked), so a uniform switch
// would make the unlit picture pay for the gradient fetch (measured: the unlit frame cost as much as the lit).
const char* kSliceFragment = R"(
in vec3 tc;
uniform sampler3D volume_tex;
uniform vec3 light_dir;   // world, unit, towards the light
uniform vec3 half_dir;    // world, unit, Blinn's halfway vector between light_dir and the eye
uniform sampler1D tf_tex;
uniform usampler3D label_tex;
uniform sampler2D segment_tex;
uniform vec2 tf_map;
uniform ivec3 size;
uniform bool show_segments;
uniform float segment_step;
uniform float segment_opacity;
out vec4 colour;
void main() {
  vec4 v = texture(volume_tex, tc);
  vec4 c = texture(tf_tex, v.a * tf_map.x + tf_map.y);
  if (show_segments) {
    uint id = texelFetch(label_tex, clamp(ivec3(tc * vec3(size)), ivec3(0), size - 1), 0).r;
    if (id != 0u) {
      vec4 s = texelFetch(segment_tex, ivec2(int(id & 255u), int(id >> 8u)), 0);
      if (s.a > 0.0) {
        // Tint what the classification shows (keeping its light and dark), and make the segment visible
        // where the classification hides it.
        float lum = dot(c.rgb, vec3(0.3, 0.59, 0.11));
        c.rgb = mix(c.rgb, s.rgb * (0.45 + 0.55 * lum), 0.75);
        c.a = max(c.a, 1.0 - pow(1.0 - s.a * segment_opacity, segment_step));
      }
    }
  }
  if (c.a < 0.0005) discard;
#if LIGHTING
  {
    // Two-sided (the gradient points into the denser side, and the clipping plane shows inner faces), and
    // faded out where the gradient is weak: there its direction is noise.
    vec3 g = v.rgb * 2.0 - 1.0;
    float m = length(g);
    vec3 n = g / max(m, 1e-4);
    float diffuse = abs(dot(n, light_dir));
    float h = abs(dot(n, half_dir));
    float h2 = h * h, h4 = h2 * h2, h8 = h4 * h4;
    vec3 lit = c.rgb * (0.3 + 0.8 * diffuse) + 0.25 * h8 * h8;
    c.rgb = min(mix(c.rgb, lit, smoothstep(0.03, 0.25, m)), vec3(1.0));
  }
#endif
  colour = vec4(c.rgb * c.a, c.a);
}
)";

const char* kQuadVertex = R"(#version 330 core
out vec2 uv;
void main() {
  vec2 p = vec2((gl_VertexID & 1) != 0 ? 1.0 : -1.0, (gl_VertexID & 2) != 0 ? 1.0 : -1.0);
  uv = 0.5 * p + 0.5;
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

const char* kCompositeFragment = R"(#version 330 core
in vec2 uv;
uniform sampler2D image;
uniform vec3 background;
out vec4 colour;
void main() {
  vec4 v = texture(image, uv);
  colour = vec4(v.rgb + (1.0 - v.a) * background, 1.0);
}
)";

const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 world;
layout(location = 1) in float along_mm;
uniform mat4 clip_from_world;
out float along;
void main() {
  along = along_mm;
  gl_Position = clip_from_world * vec4(world, 1.0);
}
)";

const char* kLineFragment = R"(#version 330 core
in float along;
uniform vec4 line_colour;
uniform float stipple_px;   // 0 = solid; else dash and gap length, px
uniform float px_per_mm;
out vec4 colour;
void main() {
  if (stipple_px > 0.0 && mod(along * px_per_mm, 2.0 * stipple_px) > stipple_px) discard;
  colour = line_colour;
}
)";

GLint uniform(const GlProgram& p, const char* name) { return glGetUniformLocation(p.get(), name); }

void set_texture_params(GLenum target, GLint filter) {
  glTexParameteri(target, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(target, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(target, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(target, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
}

struct LineVertex {
  float x, y, z, along;
};

void add_line(std::vector<LineVertex>& out, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  out.push_back({static_cast<float>(a.x()), static_cast<float>(a.y()), static_cast<float>(a.z()), 0});
  out.push_back({static_cast<float>(b.x()), static_cast<float>(b.y()), static_cast<float>(b.z()), static_cast<float>((b - a).norm())});
}

}  // namespace

VolumeRenderer::VolumeRenderer() {
  slice_program_ = make_program("slice", kSliceVertex, (std::string("#version 330 core\n#define LIGHTING 0\n") + kSliceFragment).c_str());
  lit_slice_program_ = make_program("lit slice", kSliceVertex, (std::string("#version 330 core\n#define LIGHTING 1\n") + kSliceFragment).c_str());
  composite_program_ = make_program("composite", kQuadVertex, kCompositeFragment);
  line_program_ = make_program("line", kLineVertex, kLineFragment);
  slice_vao_ = make_vertex_array();
  quad_vao_ = make_vertex_array();
  line_vao_ = make_vertex_array();
  slice_vbo_ = make_buffer();
  line_vbo_ = make_buffer();
  glBindVertexArray(slice_vao_.get());
  glBindBuffer(GL_ARRAY_BUFFER, slice_vbo_.get());
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
  glBindVertexArray(line_vao_.get());
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo_.get());
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<const void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  volume_tex_ = make_texture();
  label_tex_ = make_texture();
  tf_tex_ = make_texture();
  segment_tex_ = make_texture();
  // The segment colour table: 256 x 256 RGBA8, id = x + 256 y.
  glBindTexture(GL_TEXTURE_2D, segment_tex_.get());
  std::vector<std::uint8_t> zero(256 * 256 * 4, 0);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 256, 256, 0, GL_RGBA, GL_UNSIGNED_BYTE, zero.data());
  set_texture_params(GL_TEXTURE_2D, GL_NEAREST);
  check_gl("VolumeRenderer setup");
}

void VolumeRenderer::set_volume(const Volume& volume, const ValueRange& range) {
  size_ = volume.size();
  world_from_voxel_ = volume.world_from_voxel();
  range_ = range;
  reference_spacing_mm_ = volume.spacing_mm.minCoeff();
  GLint max3d = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3d);
  if (size_.x > max3d || size_.y > max3d || size_.z > max3d)
    throw InputError(volume.source_path, "size", to_string(size_) + " exceeds the GL's 3D texture limit of " + std::to_string(max3d));
  // Values and gradients in one RGBA8 texel: one fetch per fragment shades it, and llvmpipe samples RGBA8 as
  // fast as R8 (TOOLCHAIN.md 2).
  const std::vector<std::uint8_t> texels = shading_texels(volume, range);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glPixelStorei(GL_UNPACK_IMAGE_HEIGHT, 0);
  glBindTexture(GL_TEXTURE_3D, volume_tex_.get());
  glTexImage3D(GL_TEXTURE_3D, 0, GL_RGBA8, static_cast<GLsizei>(size_.x), static_cast<GLsizei>(size_.y),
               static_cast<GLsizei>(size_.z), 0, GL_RGBA, GL_UNSIGNED_BYTE, texels.data());
  set_texture_params(GL_TEXTURE_3D, GL_LINEAR);
  // Labels start empty.
  std::vector<std::uint16_t> zero(static_cast<std::size_t>(size_.count()), 0);
  glBindTexture(GL_TEXTURE_3D, label_tex_.get());
  glTexImage3D(GL_TEXTURE_3D, 0, GL_R16UI, static_cast<GLsizei>(size_.x), static_cast<GLsizei>(size_.y),
               static_cast<GLsizei>(size_.z), 0, GL_RED_INTEGER, GL_UNSIGNED_SHORT, zero.data());
  set_texture_params(GL_TEXTURE_3D, GL_NEAREST);
  has_labels_texture_ = true;
  label_bounds_ = {};
  cells_dirty_ = true;
  bricks_ = brick_ranges(volume);
  tf_step_ratio_ = -1;
  if (has_tf_) set_classification(tf_);
  check_gl("set_volume");
}

void VolumeRenderer::update_labels(const Array3<std::uint16_t>& labels, const Box3& box_in) {
  if (!has_labels_texture_ || box_in.empty()) return;
  Box3 box = box_in;
  box.lo = {std::max<std::int64_t>(box.lo.x, 0), std::max<std::int64_t>(box.lo.y, 0), std::max<std::int64_t>(box.lo.z, 0)};
  box.hi = {std::min(box.hi.x, size_.x), std::min(box.hi.y, size_.y), std::min(box.hi.z, size_.z)};
  if (box.empty()) return;
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, static_cast<GLint>(size_.x));
  glPixelStorei(GL_UNPACK_IMAGE_HEIGHT, static_cast<GLint>(size_.y));
  glBindTexture(GL_TEXTURE_3D, label_tex_.get());
  const std::uint16_t* first = &labels(box.lo.x, box.lo.y, box.lo.z);
  glTexSubImage3D(GL_TEXTURE_3D, 0, static_cast<GLint>(box.lo.x), static_cast<GLint>(box.lo.y), static_cast<GLint>(box.lo.z),
                  static_cast<GLsizei>(box.hi.x - box.lo.x), static_cast<GLsizei>(box.hi.y - box.lo.y),
                  static_cast<GLsizei>(box.hi.z - box.lo.z), GL_RED_INTEGER, GL_UNSIGNED_SHORT, first);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glPixelStorei(GL_UNPACK_IMAGE_HEIGHT, 0);
  // Where labelled voxels are, so empty-space skipping never drops them.
  for (std::int64_t z = box.lo.z; z < box.hi.z; ++z)
    for (std::int64_t y = box.lo.y; y < box.hi.y; ++y)
      for (std::int64_t x = box.lo.x; x < box.hi.x; ++x)
        if (labels(x, y, z) != 0) {
          if (label_bounds_.empty()) {
            label_bounds_ = {{x, y, z}, {x + 1, y + 1, z + 1}};
          } else {
            label_bounds_.lo = {std::min(label_bounds_.lo.x, x), std::min(label_bounds_.lo.y, y), std::min(label_bounds_.lo.z, z)};
            label_bounds_.hi = {std::max(label_bounds_.hi.x, x + 1), std::max(label_bounds_.hi.y, y + 1), std::max(label_bounds_.hi.z, z + 1)};
          }
          cells_dirty_ = true;
        }
  check_gl("update_labels");
}

void VolumeRenderer::set_segment_colours(const Segmentation& segmentation, const std::vector<std::uint16_t>& hidden_ids) {
  std::vector<std::uint8_t> table(256 * 256 * 4, 0);
  for (const Segment& s : segmentation.segments) {
    if (std::find(hidden_ids.begin(), hidden_ids.end(), s.id) != hidden_ids.end()) continue;
    for (std::size_t c = 0; c < 4; ++c)
      table[4 * std::size_t{s.id} + c] = static_cast<std::uint8_t>(std::lround(std::clamp(s.colour_rgba[c], 0.0f, 1.0f) * 255));
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glBindTexture(GL_TEXTURE_2D, segment_tex_.get());
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 256, 256, GL_RGBA, GL_UNSIGNED_BYTE, table.data());
  check_gl("set_segment_colours");
}

void VolumeRenderer::set_classification(const TransferFunction& tf) {
  tf_ = tf;
  has_tf_ = true;
  tf_step_ratio_ = -1;  // re-upload at the next draw
  if (bricks_.lo.empty()) return;
  const auto table = tf_table(tf, kTfTableSize, 1.0);
  std::vector<float> alpha(table.size());
  for (std::size_t i = 0; i < table.size(); ++i) alpha[i] = table[i][3];
  alpha_table_ = std::move(alpha);
  cells_dirty_ = true;
}

void VolumeRenderer::upload_tf_table(double step_ratio) {
  const auto table = tf_table(tf_, kTfTableSize, step_ratio);
  std::vector<std::uint8_t> bytes(table.size() * 4);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(std::lround(std::clamp(table[i / 4][i % 4], 0.0f, 1.0f) * 255));
  glBindTexture(GL_TEXTURE_1D, tf_tex_.get());
  glTexImage1D(GL_TEXTURE_1D, 0, GL_RGBA8, kTfTableSize, 0, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  tf_step_ratio_ = step_ratio;
}

void VolumeRenderer::ensure_target(Target& t, int width, int height) {
  if (t.fbo && t.width == width && t.height == height) return;
  t.colour = make_texture();
  glBindTexture(GL_TEXTURE_2D, t.colour.get());
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  t.fbo = make_framebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, t.fbo.get());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.colour.get(), 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw Error("the off-screen render target is incomplete");
  t.width = width;
  t.height = height;
}

FrameStats VolumeRenderer::draw(const FrameParams& p, int view_x, int view_y, int window_width, int window_height, bool reuse_slices) {
  FrameStats stats;
  GLint window_fbo = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &window_fbo);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  const auto corners = volume_corners_mm(size_, world_from_voxel_);
  const auto depth = depth_range(p.camera, corners);
  const Eigen::Matrix4d clip_from_world_d = clip_from_world(p.camera, depth[0], depth[1]);

  // Slices into the off-screen target.
  const int tw = p.target_width > 0 ? std::min(p.target_width, window_width) : window_width;
  const int th = p.target_height > 0 ? std::min(p.target_height, window_height) : window_height;
  Target& target = targets_[tw == window_width && th == window_height ? 1 : 0];
  const bool reuse = reuse_slices && target.fbo && target.width == tw && target.height == th;
  ensure_target(target, tw, th);
  glBindFramebuffer(GL_FRAMEBUFFER, target.fbo.get());
  stats.target_width = tw;
  stats.target_height = th;
  if (!reuse) {
  glViewport(0, 0, tw, th);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  if (has_tf_ && size_.count() > 0) {
    const double step_ratio = p.slice_spacing_mm / reference_spacing_mm_;
    if (std::abs(step_ratio - tf_step_ratio_) > 1e-9) upload_tf_table(step_ratio);
    const VoxelBox whole{Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d(size_.x - 0.5, size_.y - 0.5, size_.z - 0.5)};
    const bool keep_labels = p.show_segments && !label_bounds_.empty();
    SliceGeometry g;
    if (p.skip_empty_space) {
      if (cells_dirty_ || keep_labels != cells_keep_labels_) {
        VoxelBox labelled;
        if (keep_labels)
          labelled = {Eigen::Vector3d(label_bounds_.lo.x - 0.5, label_bounds_.lo.y - 0.5, label_bounds_.lo.z - 0.5),
                      Eigen::Vector3d(label_bounds_.hi.x - 0.5, label_bounds_.hi.y - 0.5, label_bounds_.hi.z - 0.5)};
        // One texture step of margin: the 8-bit value the shader classifies may exceed the brick's maximum.
        visible_cells_ = visible_cells(bricks_, size_, alpha_table_, tf_.lo_value, tf_.hi_value, kCellBricks, labelled,
                                       (range_.max - range_.min) / 255);
        cells_dirty_ = false;
        cells_keep_labels_ = keep_labels;
      }
      g = view_aligned_slices(world_from_voxel_, visible_cells_, p.camera, p.slice_spacing_mm, p.clip);
    } else {
      g = view_aligned_slices(world_from_voxel_, whole, p.camera, p.slice_spacing_mm, p.clip);
    }
    stats.slices = g.slice_count;
    stats.triangles = g.triangles.size() / 3;
    if (!g.triangles.empty()) {
      glBindVertexArray(slice_vao_.get());
      glBindBuffer(GL_ARRAY_BUFFER, slice_vbo_.get());
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.triangles.size() * sizeof(Eigen::Vector3f)), g.triangles.data(), GL_STREAM_DRAW);
      const GlProgram& program = p.lighting ? lit_slice_program_ : slice_program_;
      glUseProgram(program.get());
      const Eigen::Matrix4f clip_from_voxel = (clip_from_world_d * world_from_voxel_.matrix()).cast<float>();
      glUniformMatrix4fv(uniform(program, "clip_from_voxel"), 1, GL_FALSE, clip_from_voxel.data());
      glUniform3f(uniform(program, "inv_size"), 1.0f / static_cast<float>(size_.x), 1.0f / static_cast<float>(size_.y),
                  1.0f / static_cast<float>(size_.z));
      glUniform3i(uniform(program, "size"), static_cast<GLint>(size_.x), static_cast<GLint>(size_.y), static_cast<GLint>(size_.z));
      // Texture value t in [0, 1] spans range_; the table spans the classification's [lo, hi]; sample texel centres.
      const double lo = tf_.lo_value, hi = tf_.hi_value, n = kTfTableSize;
      const double a = (range_.max - range_.min) / (hi - lo), b = (range_.min - lo) / (hi - lo);
      const double ta = a * (n - 1) / n, tb = b * (n - 1) / n + 0.5 / n;
      glUniform2f(uniform(program, "tf_map"), static_cast<float>(ta), static_cast<float>(tb));
      glUniform1i(uniform(program, "show_segments"), p.show_segments && !label_bounds_.empty() ? 1 : 0);
      glUniform1f(uniform(program, "segment_step"), static_cast<float>(step_ratio));
      glUniform1f(uniform(program, "segment_opacity"), p.segment_opacity);
      // A light fixed to the camera, above and left of the eye (camera x right, y down, z forward), so the
      // form reads as under a lamp over the viewer's shoulder and silhouettes do not all go dark.
      const Eigen::Matrix3d r = p.camera.world_from_camera.toRotationMatrix();
      const Eigen::Vector3d light = (r * Eigen::Vector3d(-0.35, -0.45, -1)).normalized();
      const Eigen::Vector3d to_eye = -view_direction(p.camera);
      const Eigen::Vector3f l = light.cast<float>(), h = (light + to_eye).normalized().cast<float>();
      glUniform3f(uniform(program, "light_dir"), l.x(), l.y(), l.z());
      glUniform3f(uniform(program, "half_dir"), h.x(), h.y(), h.z());
      glActiveTexture(GL_TEXTURE0);
      glBindTexture(GL_TEXTURE_3D, volume_tex_.get());
      glActiveTexture(GL_TEXTURE1);
      glBindTexture(GL_TEXTURE_1D, tf_tex_.get());
      glActiveTexture(GL_TEXTURE2);
      glBindTexture(GL_TEXTURE_3D, label_tex_.get());
      glActiveTexture(GL_TEXTURE3);
      glBindTexture(GL_TEXTURE_2D, segment_tex_.get());
      glActiveTexture(GL_TEXTURE0);
      glUniform1i(uniform(program, "volume_tex"), 0);
      glUniform1i(uniform(program, "tf_tex"), 1);
      glUniform1i(uniform(program, "label_tex"), 2);
      glUniform1i(uniform(program, "segment_tex"), 3);
      glEnable(GL_BLEND);
      glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(g.triangles.size()));
      glDisable(GL_BLEND);
    }
  }
  }

  // The target over the background, scaled to the window.
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(window_fbo));
  glViewport(view_x, view_y, window_width, window_height);
  glUseProgram(composite_program_.get());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, target.colour.get());
  glUniform1i(uniform(composite_program_, "image"), 0);
  glUniform3f(uniform(composite_program_, "background"), p.background[0], p.background[1], p.background[2]);
  glBindVertexArray(quad_vao_.get());
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);

  draw_lines(p, clip_from_world_d.cast<float>());
  glBindVertexArray(0);
  glUseProgram(0);
  check_gl("draw");
  return stats;
}

void VolumeRenderer::draw_lines(const FrameParams& p, const Eigen::Matrix4f& clip_from_world_f) {
  if (size_.count() == 0) return;
  std::vector<LineVertex> front, back, clip_outline;
  const Eigen::Vector3d lo = Eigen::Vector3d::Constant(-0.5), hi(size_.x - 0.5, size_.y - 0.5, size_.z - 0.5);
  const Eigen::Matrix3d normal_from_voxel = world_from_voxel_.linear().inverse().transpose();
  const Eigen::Vector3d f = view_direction(p.camera);
  const Eigen::Vector3d eye = p.camera.centre_mm - f * p.camera.distance_mm;
  // Face (axis, side) faces the eye when its outward normal points towards it.
  const auto faces_eye = [&](int axis, int side) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[axis] = side ? 1 : -1;
    const Eigen::Vector3d nw = normal_from_voxel * n;
    Eigen::Vector3d on_face = 0.5 * (lo + hi);
    on_face[axis] = side ? hi[axis] : lo[axis];
    const Eigen::Vector3d to_eye = p.camera.projection == Projection::Orthographic ? Eigen::Vector3d(-f) : Eigen::Vector3d(eye - world_from_voxel_ * on_face);
    return nw.dot(to_eye) > 0;
  };
  if (p.show_box) {
    for (int axis = 0; axis < 3; ++axis) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      for (int sa = 0; sa < 2; ++sa)
        for (int sb = 0; sb < 2; ++sb) {
          Eigen::Vector3d p0, p1;
          p0[a] = p1[a] = sa ? hi[a] : lo[a];
          p0[b] = p1[b] = sb ? hi[b] : lo[b];
          p0[axis] = lo[axis];
          p1[axis] = hi[axis];
          const bool is_back = !faces_eye(a, sa) && !faces_eye(b, sb);
          add_line(is_back ? back : front, world_from_voxel_ * p0, world_from_voxel_ * p1);
        }
    }
  }
  if (p.clip && p.show_clip_outline) {
    const auto poly = plane_box_polygon({lo, hi}, p.clip->normal, p.clip->d);
    for (std::size_t i = 0; i < poly.size(); ++i)
      add_line(clip_outline, world_from_voxel_ * poly[i], world_from_voxel_ * poly[(i + 1) % poly.size()]);
  }
  glUseProgram(line_program_.get());
  glUniformMatrix4fv(uniform(line_program_, "clip_from_world"), 1, GL_FALSE, clip_from_world_f.data());
  glUniform1f(uniform(line_program_, "px_per_mm"), static_cast<float>(1 / mm_per_px(p.camera)));
  glBindVertexArray(line_vao_.get());
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo_.get());
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  const auto draw_set = [&](const std::vector<LineVertex>& v, std::array<float, 4> c, float stipple) {
    if (v.empty()) return;
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(LineVertex)), v.data(), GL_STREAM_DRAW);
    glUniform4f(uniform(line_program_, "line_colour"), c[0], c[1], c[2], c[3]);
    glUniform1f(uniform(line_program_, "stipple_px"), stipple);
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(v.size()));
  };
  draw_set(back, {0.55f, 0.6f, 0.7f, 0.45f}, 3);
  draw_set(front, {0.8f, 0.85f, 0.95f, 0.9f}, 0);
  draw_set(clip_outline, {1.0f, 0.8f, 0.2f, 0.9f}, 0);
  glDisable(GL_BLEND);
}

}  // namespace siv::viewer
