// Reading a render's inputs from a session and flags; checking and writing outputs.
#include "render_inputs.h"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli_files.h"
#include "core/error.h"
#include "io/file_io.h"
#include "illustrate/illustrate.h"
#include "io/volume_io.h"
#include "render/render.h"
#include "session/session.h"

namespace siv::cli {

void add_input_options(CLI::App& cmd, InputArgs& a) {
  cmd.add_option("--volume", a.volume, "The scanned volume (default: the session's)");
  cmd.add_option("--segmentation", a.segmentation, "Its segmentation, .seg.nrrd or a labelmap (default: the session's)");
  cmd.add_option("--session", a.session, "Take volume, segmentation, camera and style from this session file");
  cmd.add_option("--style", a.style, "Style file, or a preset's name (default, ...); default: the session's, else 'default'");
  cmd.add_option("--camera", a.camera, "Camera file (JSON); default: the session's, else framing the drawn segments");
  cmd.add_option("--view", a.view, "Frame the drawn segments from a named view: anterior, posterior, left, right, superior, inferior");
  cmd.add_flag("--perspective", a.perspective, "Perspective projection (default orthographic)");
  cmd.add_option("--size", a.size_px, "G-buffer size: its longer side in pixels, 16..16384 (default: the style's)")
      ->check(CLI::Range(16, 16384));
  add_volume_input_options(cmd, a.input);
}

Style load_style(const std::string& name_or_path) { return read_style(resolve_style_path(name_or_path, preset_dirs())); }

// The outputs' formats, refusing unknown extensions and (without --force) existing files before any work.
void check_outputs(OutputTransaction& tx, const std::vector<std::string>& outputs) {
  if (outputs.empty()) throw InputError("", "-o", "name at least one output (e.g. -o skull.pdf); .png .pdf .svg .ps .eps");
  for (const std::string& o : outputs) {
    if (!render::format_from_path(o))
      throw InputError(o, "-o", "unknown output format; SIV writes .png, .pdf, .svg, .ps and .eps");
    tx.add_output(o, "-o");
  }
}

void write_outputs(const Drawing& drawing, const Style& style, const std::vector<std::string>& outputs,
                   const std::string& title, const std::string& subject) {
  render::RenderOptions options;
  options.png_dpi = style.page.raster_dpi;
  options.title = title;
  options.subject = subject;
  for (const std::string& o : outputs) {
    render::write_drawing(drawing, o, options);
  }
}


RenderInputs load_render_inputs(const InputArgs& a) {
  if (!a.camera.empty() && !a.view.empty()) throw InputError("", "--view", "give --camera or --view, not both");

  // The session first; flags given beside it override.
  Session session;
  if (!a.session.empty()) session = read_session(a.session);
  const std::filesystem::path volume_path = !a.volume.empty() ? std::filesystem::path(a.volume) : session.volume;
  const std::filesystem::path seg_path = !a.segmentation.empty() ? std::filesystem::path(a.segmentation) : session.segmentation;
  if (volume_path.empty()) throw InputError("", "--volume", "name the volume (or give --session with a session that does)");
  if (seg_path.empty()) throw InputError("", "--segmentation", "name the segmentation (.seg.nrrd or a labelmap), or give --session");

  Style style;
  if (!a.style.empty()) style = load_style(a.style);
  else if (session.style.is_object()) style = parse_style(session.style, a.session);
  else if (session.style.is_string()) style = load_style(session.style.get<std::string>());
  else style = load_style("default");
  if (a.size_px) {
    if (a.size_px < 16 || a.size_px > 16384) throw InputError("", "--size", "must lie in 16..16384");
    style.gbuffer.size_px = a.size_px;
  }

  VolumeReadParams read_params = make_read_params(a.input);
  if (read_params.dicom.series.empty() && a.volume.empty()) read_params.dicom.series = session.series;
  RenderInputs in{seg_path, read_volume(volume_path, read_params), {}, std::move(style), {}};
  in.segmentation = read_segmentation_file(seg_path, in.volume, read_params.options);
  const Volume& volume = in.volume;
  const Segmentation& seg = in.segmentation;

  Camera camera;
  if (!a.camera.empty()) {
    camera = read_camera(a.camera);
  } else if (!a.view.empty()) {
    const auto view = view_from_name(a.view);
    if (!view) throw InputError("", "--view", "unknown view \"" + a.view + "\" (anterior, posterior, left, right, superior, inferior)");
    camera = default_camera(volume, seg, in.style, *view);
  } else if (session.camera.is_object()) {
    camera = camera_from_json(session.camera, a.session, "camera");
  } else {
    camera = default_camera(volume, seg, in.style);
  }
  if (a.size_px && (!a.camera.empty() || session.camera.is_object())) {
    // Keep the given camera's aspect; its longer side becomes --size.
    const double s = static_cast<double>(a.size_px) / std::max(camera.width_px, camera.height_px);
    camera.width_px = std::max(1, static_cast<int>(std::lround(camera.width_px * s)));
    camera.height_px = std::max(1, static_cast<int>(std::lround(camera.height_px * s)));
  }
  if (a.perspective && camera.projection == Projection::Orthographic) {
    // Keep the framing: the look-at plane shows the same extent, seen from far enough back.
    camera.projection = Projection::Perspective;
    camera.distance_mm = 0.5 * camera.extent_mm / std::tan(0.5 * camera.fov_deg * 3.14159265358979323846 / 180);
  }
  // Every stage's memory from the sizes, before any work.
  const std::uint64_t need = illustration_bytes_estimate(camera, volume);
  if (need > read_params.options.max_volume_bytes) {
    const auto gib = [](std::uint64_t b) {
      char text[32];
      std::snprintf(text, sizeof text, "%.1f GiB", static_cast<double>(b) / 1073741824.0);
      return std::string(text);
    };
    throw ResourceError("", a.size_px ? "--size" : "gbuffer.size_px",
                        "a " + std::to_string(camera.width_px) + " x " + std::to_string(camera.height_px) +
                            " px illustration would need about " + gib(need) + ", more than the limit of " +
                            gib(read_params.options.max_volume_bytes) +
                            "; lower the size or raise the limit with --max-memory or SIV_MAX_VOLUME_BYTES");
  }
  in.camera = camera;
  return in;
}

}  // namespace siv::cli
