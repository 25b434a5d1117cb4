// `siv render`: volume + segmentation + style + camera -> PNG, PDF, SVG, PS, EPS in one pass, optionally with
// the intermediate images (--dump-buffers). `siv demo`: segments the sample CT with a scripted session and
// renders the default style, the README's first picture.
#include <cmath>
#include <iostream>

#include "buffer_dump.h"
#include "render_inputs.h"
#include "cli_files.h"
#include "commands.h"
#include "core/error.h"
#include "drawing/drawing_bounds.h"
#include "illustrate/illustrate.h"
#include "io/file_io.h"
#include "io/seg_nrrd.h"
#include "io/volume_io.h"
#include "progress.h"
#include "render/plot_svg.h"
#include "render/render.h"
#include "session/replay.h"
#include "session/session.h"
#include "volume_options.h"

namespace siv::cli {
namespace {

struct RenderArgs {
  InputArgs inputs;
  std::string dump_dir, save_camera;
  std::vector<std::string> outputs;
  bool quiet = false, force = false;
  bool plotter = false;  // centre lines for a pen plotter (render/plot_svg.h); SVG outputs only
  double width_mm = 0;   // > 0: the page fitted to the ink, this wide (a journal's column)
};

// The page fitted to the ink (style page.fit, or --width-mm). With a width, the drawing is made again on the
// same G-buffers with a page scaled so that the ink is the width less the margins: every page-mm parameter
// then means what it says at the printed size, and line widths stay in pt.
Drawing fitted_drawing(const Illustration& ill, const Segmentation& seg, const Camera& camera, const Style& style,
                       double width_mm) {
  if (!style.page.fit && width_mm <= 0) return ill.drawing;
  if (width_mm <= 0) {
    Drawing d = ill.drawing;
    fit_page_to_ink(d, style.page.margin_mm);
    return d;
  }
  if (!(width_mm > 2 * style.page.margin_mm))
    throw InputError({}, "--width-mm", "must be more than twice the page margin (" +
                                           std::to_string(2 * style.page.margin_mm) + " mm)");
  const std::optional<PageBox> ink = ink_bounds_mm(ill.drawing);
  if (!ink || !(ink->width() > 0)) return ill.drawing;
  Style scaled = style;
  const double f = (width_mm - 2 * style.page.margin_mm) / ink->width();
  scaled.page.width_mm = 2 * style.page.margin_mm + f * (style.page.width_mm - 2 * style.page.margin_mm);
  scaled.page.height_mm = 2 * style.page.margin_mm + f * (style.page.height_mm - 2 * style.page.margin_mm);
  if (scaled.page.width_mm > 2000 || scaled.page.height_mm > 2000)
    throw InputError({}, "--width-mm", "makes a page over 2000 mm");
  Drawing d = illustrate(GBuffers(ill.gbuffers), seg, camera, scaled, {}).drawing;
  fit_page_to_ink(d, style.page.margin_mm, width_mm);
  return d;
}

// The document's title and subject: the segmentation's name.
std::pair<std::string, std::string> document_info(const std::filesystem::path& seg_path) {
  std::string name = seg_path.filename().string();
  for (const char* ext : {".seg.nrrd", ".nrrd", ".nii.gz", ".nii", ".mha", ".mhd"})
    if (name.size() > std::string(ext).size() && name.ends_with(ext)) {
      name.resize(name.size() - std::string(ext).size());
      break;
    }
  return {name.empty() ? "SIV illustration" : name, "SIV illustration of " + seg_path.filename().string()};
}

// --plotter: each output as a plotter SVG, its pen-down and pen-up lengths on stdout, what it left out on stderr.
void write_plotter_outputs(const Drawing& drawing, const std::vector<std::string>& outputs) {
  for (const std::string& o : outputs) {
    const render::PlotReport report = render::write_plotter_svg(drawing, o);
    std::cout << render::to_string(report) << "\n";
    if (report.skipped_raster_layers)
      std::cerr << "plotter: skipped " << report.skipped_raster_layers << " raster layers (shading)\n";
    if (report.skipped_texts) std::cerr << "plotter: skipped " << report.skipped_texts << " texts\n";
  }
}

// Renders and reports; shared by render and demo.
Illustration run_pipeline(const Volume& volume, const Segmentation& seg, const std::filesystem::path& seg_path,
                          const Camera& camera, const Style& style, bool quiet) {
  ProgressBar bar(!quiet);
  const auto progress = [&](const std::string& stage, double f) { bar.update(stage, f); };
  GBuffers gbuffers = cast_gbuffers(volume, seg, camera, style, progress);
  require_some_hit(gbuffers, seg, seg_path);
  Illustration ill = illustrate(std::move(gbuffers), seg, camera, style, progress);
  bar.finish();
  int hits = 0;
  for (std::uint8_t l : ill.gbuffers.label.pixels()) hits += l != 0;
  std::cout << to_string(camera) << "\n"
            << hits << " of " << camera.width_px * camera.height_px << " pixels hit a drawn segment; "
            << to_string(ill.drawing) << "\n";
  return ill;
}

int run_render(const RenderArgs& a) {
  OutputTransaction tx(a.force);
  check_outputs(tx, a.outputs);
  if (a.plotter)
    for (const std::string& o : a.outputs)
      if (render::format_from_path(o) != render::Format::Svg)
        throw InputError(o, "--plotter", "plotter mode writes SVG only; name .svg outputs");
  if (!a.save_camera.empty()) tx.add_output(a.save_camera, "--save-camera");
  if (!a.dump_dir.empty()) check_dump_folder(a.dump_dir);
  const RenderInputs in = load_render_inputs(a.inputs);
  const Volume& volume = in.volume;
  const Segmentation& seg = in.segmentation;
  const Style& style = in.style;
  const Camera& camera = in.camera;
  const Illustration ill = run_pipeline(volume, seg, in.segmentation_path, camera, style, a.quiet);
  const Drawing drawing = fitted_drawing(ill, seg, camera, style, a.width_mm);
  if (style.page.fit || a.width_mm > 0)
    std::cout << "page fitted to the ink: " << drawing.width_mm << " x " << drawing.height_mm << " mm\n";
  const auto [title, subject] = document_info(in.segmentation_path);
  if (a.plotter) write_plotter_outputs(drawing, a.outputs);
  else write_outputs(drawing, style, a.outputs, title, subject);
  if (!a.dump_dir.empty()) dump_buffers(ill, a.dump_dir);
  if (!a.save_camera.empty()) write_camera(camera, a.save_camera);
  print_written(tx.commit());
  return 0;
}

// ---------------------------------------------------------------------------------------------------------
// siv demo

struct DemoArgs {
  std::string dir = "siv-demo", volume = SIV_DEFAULT_VOLUME;
  int size_px = 0;
  bool quiet = false, force = false;
};


int run_demo(const DemoArgs& a) {
  const std::filesystem::path dir = a.dir;
  const std::filesystem::path seg_path = dir / "cranium.seg.nrrd", session_path = dir / "cranium.session.json";
  const std::vector<std::string> outputs = {(dir / "cranium.png").string(), (dir / "cranium.pdf").string(),
                                            (dir / "cranium.svg").string()};
  OutputTransaction tx(a.force);
  check_outputs(tx, outputs);
  tx.add_output(seg_path, "DIR");
  tx.add_output(session_path, "DIR");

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
  session.operations = sample_ct_demo_operations();
  ReplayContext context;
  context.report = [](const std::string& line) { std::cout << line << "\n"; };
  apply_operations(session.operations, volume, seg, context, "");

  const Camera camera = default_camera(volume, seg, style);
  const Illustration ill = run_pipeline(volume, seg, seg_path, camera, style, a.quiet);

  write_seg_nrrd(seg, seg_path);
  write_outputs(ill.drawing, style, outputs);
  session.segmentation = std::filesystem::absolute(seg_path);
  session.camera = camera_to_json(camera);
  session.style = style_to_json(style);
  write_session(session, session_path);
  print_written(tx.commit());
  std::cout << "render it again with: siv render --session " << session_path.string() << " -o again.pdf\n";
  return 0;
}

}  // namespace

void add_render_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render an illustration of a segmented volume to PNG, PDF, SVG, PS or EPS");
  add_input_options(*cmd, a->inputs);
  cmd->add_option("-o,--output", a->outputs, "Output file(s): .png .pdf .svg .ps .eps (repeat for several, one pass)");
  cmd->add_option("--dump-buffers", a->dump_dir, "Also write the intermediate images (depth, normals, labels, light, ...) as PNG here");
  cmd->add_option("--save-camera", a->save_camera, "Also write the camera used as JSON");
  cmd->add_flag("--plotter", a->plotter,
                "Write centre lines for a pen plotter (SVG only): open paths by pen width, touching strokes joined, "
                "order optimised; no paper, no rasters");
  cmd->add_option("--width-mm", a->width_mm,
                  "Fit the page to the ink and make it this wide, mm (a journal's column: 85, 175); lines keep "
                  "their pt widths")
      ->check(CLI::Range(1.0, 2000.0));
  cmd->add_flag("-q,--quiet", a->quiet, "No progress bar");
  cmd->add_flag("-f,--force", a->force, "Overwrite existing output files");
  cmd->footer(
      "Examples:\n"
      "  siv render --volume share/sample/cranium.nrrd --segmentation head.seg.nrrd -o head.pdf -o head.png\n"
      "  siv render --session head.json --view left --style default -o left.svg --dump-buffers buffers/");
  cmd->callback([a, &action] { action = [a] { return run_render(*a); }; });

  auto d = std::make_shared<DemoArgs>();
  CLI::App* demo = app.add_subcommand("demo", "Segment the sample CT (skull, brain) and render the default illustration");
  demo->add_option("DIR", d->dir, "Output folder (default siv-demo)");
  demo->add_option("--volume", d->volume, "The CT to use (default: the sample CT)");
  demo->add_option("--size", d->size_px, "G-buffer size, longer side in pixels, 16..16384 (default: the style's)")
      ->check(CLI::Range(16, 16384));
  demo->add_flag("-q,--quiet", d->quiet, "No progress bar");
  demo->add_flag("-f,--force", d->force, "Overwrite existing files in DIR");
  demo->callback([d, &action] { action = [d] { return run_demo(*d); }; });
}

}  // namespace siv::cli
