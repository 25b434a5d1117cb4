// `siv render`: volume + segmentation + style + camera -> PNG, PDF, SVG, PS, EPS in one pass, optionally with
// the intermediate images (--dump-buffers). `siv demo`: segments the sample CT with a scripted session and
// renders the default style, the README's first picture.
#include <cmath>
#include <iostream>

#include "buffer_dump.h"
#include "cli_files.h"
#include "commands.h"
#include "core/error.h"
#include "illustrate/illustrate.h"
#include "io/file_io.h"
#include "io/seg_nrrd.h"
#include "io/volume_io.h"
#include "progress.h"
#include "render/render.h"
#include "session/replay.h"
#include "session/session.h"
#include "volume_options.h"

namespace siv::cli {
namespace {

struct RenderArgs {
  std::string volume, segmentation, session, style, camera, view, dump_dir, save_camera;
  std::vector<std::string> outputs;
  int size_px = 0;
  bool perspective = false, quiet = false, force = false;
  VolumeInputOptions input;
};

Style load_style(const std::string& name_or_path) { return read_style(resolve_style_path(name_or_path, preset_dirs())); }

// The outputs' formats, refusing unknown extensions and (without --force) existing files before any work.
void check_outputs(const std::vector<std::string>& outputs, bool force) {
  if (outputs.empty()) throw InputError("", "-o", "name at least one output (e.g. -o skull.pdf); .png .pdf .svg .ps .eps");
  for (const std::string& o : outputs) {
    if (!render::format_from_path(o))
      throw InputError(o, "-o", "unknown output format; SIV writes .png, .pdf, .svg, .ps and .eps");
    refuse_overwrite(o, force);
  }
}

void write_outputs(const Drawing& drawing, const Style& style, const std::vector<std::string>& outputs) {
  render::RenderOptions options;
  options.png_dpi = style.page.raster_dpi;
  for (const std::string& o : outputs) {
    render::write_drawing(drawing, o, options);
    std::cout << "wrote " << o << "\n";
  }
}

// Renders and reports; shared by render and demo.
Illustration run_pipeline(const Volume& volume, const Segmentation& seg, const Camera& camera, const Style& style, bool quiet) {
  ProgressBar bar(!quiet);
  Illustration ill = illustrate(volume, seg, camera, style, [&](const std::string& stage, double f) { bar.update(stage, f); });
  bar.finish();
  int hits = 0;
  for (std::uint8_t l : ill.gbuffers.label.pixels()) hits += l != 0;
  std::cout << to_string(camera) << "\n"
            << hits << " of " << camera.width_px * camera.height_px << " pixels hit a drawn segment; "
            << to_string(ill.drawing) << "\n";
  return ill;
}

int run_render(const RenderArgs& a) {
  check_outputs(a.outputs, a.force);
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

  const Volume volume = read_volume(volume_path, make_read_params(a.input));
  const Segmentation seg = read_segmentation_file(seg_path, volume);

  Camera camera;
  if (!a.camera.empty()) {
    camera = read_camera(a.camera);
  } else if (!a.view.empty()) {
    const auto view = view_from_name(a.view);
    if (!view) throw InputError("", "--view", "unknown view \"" + a.view + "\" (anterior, posterior, left, right, superior, inferior)");
    camera = default_camera(volume, seg, style, *view);
  } else if (session.camera.is_object()) {
    camera = camera_from_json(session.camera, a.session, "camera");
  } else {
    camera = default_camera(volume, seg, style);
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
  if (!a.save_camera.empty()) refuse_overwrite(a.save_camera, a.force);

  const Illustration ill = run_pipeline(volume, seg, camera, style, a.quiet);
  write_outputs(ill.drawing, style, a.outputs);
  if (!a.dump_dir.empty())
    for (const auto& p : dump_buffers(ill, a.dump_dir, a.force)) std::cout << "wrote " << p.string() << "\n";
  if (!a.save_camera.empty()) {
    write_camera(camera, a.save_camera);
    std::cout << "wrote " << a.save_camera << "\n";
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------------------
// siv demo

struct DemoArgs {
  std::string dir = "siv-demo", volume = SIV_DEFAULT_VOLUME;
  int size_px = 0;
  bool quiet = false, force = false;
};

// The scripted segmentation of the sample CT: the skull (bone, 300..3100 HU) and the brain (soft tissue
// grown from a seed inside the skull).
std::vector<Operation> demo_operations() {
  std::vector<Operation> ops;
  ops.push_back(CreateSegmentOp{"skull", Rgba{0.93f, 0.89f, 0.78f, 1}, 1, ""});
  GrowOp skull;
  skull.seed = {64, 128, 54};
  skull.range = std::array<double, 2>{300, 3100};
  skull.segment = "skull";
  ops.push_back(skull);
  ops.push_back(CreateSegmentOp{"brain", Rgba{0.80f, 0.55f, 0.55f, 1}, 2, ""});
  GrowOp brain;
  brain.seed = {150, 100, 54};
  brain.tolerance = 8;
  brain.segment = "brain";
  ops.push_back(brain);
  return ops;
}

int run_demo(const DemoArgs& a) {
  const std::filesystem::path dir = a.dir;
  const std::filesystem::path seg_path = dir / "cranium.seg.nrrd", session_path = dir / "cranium.session.json";
  const std::vector<std::string> outputs = {(dir / "cranium.png").string(), (dir / "cranium.pdf").string(),
                                            (dir / "cranium.svg").string()};
  check_outputs(outputs, a.force);
  refuse_overwrite(seg_path, a.force);
  refuse_overwrite(session_path, a.force);

  Style style = load_style("default");
  if (a.size_px) {
    if (a.size_px < 16 || a.size_px > 16384) throw InputError("", "--size", "must lie in 16..16384");
    style.gbuffer.size_px = a.size_px;
  }
  std::cout << "reading " << a.volume << "\n";
  const Volume volume = read_volume(a.volume);
  Segmentation seg = make_segmentation(volume);
  Session session;
  session.volume = std::filesystem::absolute(a.volume);
  session.operations = demo_operations();
  ReplayContext context;
  context.report = [](const std::string& line) { std::cout << line << "\n"; };
  apply_operations(session.operations, volume, seg, context, "");

  const Camera camera = default_camera(volume, seg, style);
  const Illustration ill = run_pipeline(volume, seg, camera, style, a.quiet);

  std::filesystem::create_directories(dir);
  write_seg_nrrd(seg, seg_path);
  std::cout << "wrote " << seg_path.string() << "\n";
  write_outputs(ill.drawing, style, outputs);
  session.segmentation = std::filesystem::absolute(seg_path);
  session.camera = camera_to_json(camera);
  session.style = style_to_json(style);
  write_session(session, session_path);
  std::cout << "wrote " << session_path.string() << "\n"
            << "render it again with: siv render --session " << session_path.string() << " -o again.pdf\n";
  return 0;
}

}  // namespace

void add_render_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render an illustration of a segmented volume to PNG, PDF, SVG, PS or EPS");
  cmd->add_option("--volume", a->volume, "The scanned volume (default: the session's)");
  cmd->add_option("--segmentation", a->segmentation, "Its segmentation, .seg.nrrd or a labelmap (default: the session's)");
  cmd->add_option("--session", a->session, "Take volume, segmentation, camera and style from this session file");
  cmd->add_option("--style", a->style, "Style file, or a preset's name (default, ...); default: the session's, else 'default'");
  cmd->add_option("--camera", a->camera, "Camera file (JSON); default: the session's, else framing the drawn segments");
  cmd->add_option("--view", a->view, "Frame the drawn segments from a named view: anterior, posterior, left, right, superior, inferior");
  cmd->add_flag("--perspective", a->perspective, "Perspective projection (default orthographic)");
  cmd->add_option("--size", a->size_px, "G-buffer size: its longer side in pixels (default: the style's)");
  cmd->add_option("-o,--output", a->outputs, "Output file(s): .png .pdf .svg .ps .eps (repeat for several, one pass)");
  cmd->add_option("--dump-buffers", a->dump_dir, "Also write the intermediate images (depth, normals, labels, light, ...) as PNG here");
  cmd->add_option("--save-camera", a->save_camera, "Also write the camera used as JSON");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress bar");
  cmd->add_flag("-f,--force", a->force, "Overwrite existing output files");
  add_volume_input_options(*cmd, a->input);
  cmd->footer(
      "Examples:\n"
      "  siv render --volume share/sample/cranium.nrrd --segmentation head.seg.nrrd -o head.pdf -o head.png\n"
      "  siv render --session head.json --view left --style default -o left.svg --dump-buffers buffers/");
  cmd->callback([a, &action] { action = [a] { return run_render(*a); }; });

  auto d = std::make_shared<DemoArgs>();
  CLI::App* demo = app.add_subcommand("demo", "Segment the sample CT (skull, brain) and render the default illustration");
  demo->add_option("DIR", d->dir, "Output folder (default siv-demo)");
  demo->add_option("--volume", d->volume, "The CT to use (default: the sample CT)");
  demo->add_option("--size", d->size_px, "G-buffer size, longer side in pixels (default: the style's)");
  demo->add_flag("-q,--quiet", d->quiet, "No progress bar");
  demo->add_flag("-f,--force", d->force, "Overwrite existing files in DIR");
  demo->callback([d, &action] { action = [d] { return run_demo(*d); }; });
}

}  // namespace siv::cli
