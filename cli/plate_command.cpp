// `siv plate` (issue 23): several views of a session's specimen at one common orthographic scale on one page
// a journal column wide, with panel letters, a round scale bar and labels on leader lines. The work is
// src/plate's; this file casts each view, draws it at the scale the layout chose, and writes the page.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

#include "cli_files.h"
#include "commands.h"
#include "core/error.h"
#include "illustrate/illustrate.h"
#include "plate/plate_pipeline.h"
#include "plate/plate_views.h"
#include "progress.h"
#include "render/render.h"
#include "render/text_face.h"
#include "render_inputs.h"

namespace siv::cli {
namespace {

struct PlateArgs {
  InputArgs inputs;
  std::string views = "anterior,left,superior";
  std::vector<std::string> outputs, label_texts;
  bool labels = false, scale_bar = false, quiet = false, force = false;
  double width_mm = 175, label_pt = 7;
  int columns = 0;
};

std::vector<ViewPreset> parse_views(const std::string& list) {
  std::vector<ViewPreset> views;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    const auto v = view_from_name(name);
    if (!v)
      throw InputError(
          "", "--views",
          "unknown view \"" + name + "\" (anterior, posterior, left, right, superior, inferior)");
    views.push_back(*v);
  }
  if (views.empty()) throw InputError("", "--views", "name at least one view, e.g. anterior,left,superior");
  if (views.size() > 26) throw InputError("", "--views", "at most 26 views (panel letters A to Z)");
  return views;
}

// --label-text NAME=TEXT: a segment's label other than its name.
std::map<std::string, std::string> parse_label_texts(const std::vector<std::string>& items,
                                                     const Segmentation& seg) {
  std::map<std::string, std::string> out;
  for (const std::string& item : items) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw InputError("", "--label-text", "\"" + item + "\" is not SEGMENT=TEXT");
    const std::string name = item.substr(0, eq), text = item.substr(eq + 1);
    if (!find_segment_by_name(seg, name))
      throw InputError("", "--label-text", "no segment is named \"" + name + "\"");
    for (const unsigned char c : text)
      if (c < 0x20 || c == 0x7f)
        throw InputError("", "--label-text", "the text for \"" + name + "\" holds a control character");
    out[name] = text;
  }
  return out;
}

int run_plate(PlateArgs a) {
  OutputTransaction tx(a.force);
  check_outputs(tx, a.outputs);
  const std::vector<ViewPreset> views = parse_views(a.views);
  const bool perspective = a.inputs.perspective;
  a.inputs.perspective = false;
  const RenderInputs in = load_render_inputs(a.inputs);
  const Segmentation& seg = in.segmentation;
  const std::map<std::string, std::string> label_texts = parse_label_texts(a.label_texts, seg);
  if (a.labels == false && !a.label_texts.empty()) throw InputError("", "--label-text", "give --labels too");

  // Cameras: one mm per px for all views.
  const std::optional<WorldBox> box = drawn_world_box(seg, in.style.drawn_labels(seg.label_count));
  if (!box)
    throw InputError(in.segmentation_path, "",
                     "no voxel belongs to a segment the style draws: nothing to show");
  PlateViewsParams vp;
  vp.longest_side_px = a.inputs.size_px ? a.inputs.size_px : in.style.gbuffer.size_px;
  std::vector<Camera> cameras = common_scale_cameras(*box, views, vp);
  if (perspective)
    for (Camera& c : cameras) {
      // The same framing at the look-at plane, seen from far enough back (as siv render --perspective).
      c.projection = Projection::Perspective;
      c.distance_mm = 0.5 * c.extent_mm / std::tan(0.5 * c.fov_deg * 3.14159265358979323846 / 180);
    }
  PlatePipelineParams pp;
  pp.labels = a.labels;
  for (const auto& [name, text] : label_texts) pp.label_texts[find_segment_by_name(seg, name)->id] = text;
  PlateParams& params = pp.plate;
  params.layout.width_mm = a.width_mm;
  params.layout.columns = a.columns;
  params.label_pt = a.label_pt;
  params.scale_bar = a.scale_bar && !perspective;
  if (a.scale_bar && perspective)
    std::cout << "no scale bar: in a perspective view the scale changes with depth, so no one length is true "
                 "across the picture (leave out --perspective for a plate with a scale bar)\n";

  // Cast every view, then lay out, draw and annotate.
  ProgressBar bar(!a.quiet);
  std::vector<PlateView> plate_views;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    if (illustration_bytes_estimate(cameras[i], in.volume) > 8ull * 1024 * 1024 * 1024)
      throw ResourceError("", "--size",
                          "a view of " + std::to_string(cameras[i].width_px) + " x " +
                              std::to_string(cameras[i].height_px) + " px needs over 8 GiB; lower --size");
    const std::string stage = "ray casting " + std::string(view_name(views[i]));
    GBuffers g = cast_gbuffers(in.volume, seg, cameras[i], in.style,
                               [&](const std::string&, double f) { bar.update(stage, f); });
    require_some_hit(g, seg, in.segmentation_path);
    plate_views.push_back({cameras[i], std::move(g)});
  }
  bar.update("drawing", 0);
  const PlateResult result =
      plate_from_views(std::move(plate_views), seg, in.style, pp, render::measure_text);
  bar.finish();
  const Plate& plate = result.plate;
  const double scale = plate.layout.scale, world_mm_per_px = result.world_mm_per_px;

  // Report.
  char line[256];
  std::snprintf(
      line, sizeof line,
      "plate %s: %zu views, page scale %.4g mm per mm (1:%.4g), %.4g mm of the world per G-buffer px",
      to_string(plate.layout).c_str(), views.size(), scale, 1 / scale, world_mm_per_px);
  std::cout << line << "\n";
  if (plate.bar) {
    std::snprintf(line, sizeof line, "scale bar: %s = %.4f mm on the page", plate.bar->label.c_str(),
                  plate.bar->page_length_mm);
    std::cout << line << "\n";
  }
  for (std::size_t i = 0; i < views.size(); ++i) {
    std::cout << char('A' + i) << ": " << view_name(views[i]);
    for (std::size_t k = 0; k < result.anchors[i].size(); ++k) {
      const Segment* s = find_segment(seg, result.anchors[i][k].segment);
      std::cout << (k ? ", " : ", labelled: ") << (s ? s->name : "?");
    }
    std::cout << "\n";
  }
  write_outputs(plate.drawing, in.style, a.outputs, "SIV plate",
                "SIV figure plate of " + in.segmentation_path.filename().string());
  print_written(tx.commit());
  return 0;
}

}  // namespace

void add_plate_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<PlateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plate",
      "A figure plate: several views at one scale on one page, with panel letters, a scale bar and labels");
  add_input_options(*cmd, a->inputs);
  // The views come from --views: a plate has no single camera.
  cmd->remove_option(cmd->get_option("--view"));
  cmd->remove_option(cmd->get_option("--camera"));
  cmd->add_option("--views", a->views,
                  "The views in order, comma-separated (default anterior,left,superior)");
  cmd->add_flag("--labels", a->labels, "Name each visible segment, on a leader line from deep inside it");
  cmd->add_option("--label-text", a->label_texts,
                  "SEGMENT=TEXT: label a segment TEXT instead of its name (repeat)");
  cmd->add_flag("--scale-bar", a->scale_bar,
                "A scale bar: a round length (1, 2 or 5 x 10^n mm) about a fifth of view A's width");
  cmd->add_option("--width-mm", a->width_mm,
                  "The page's width, mm (a journal column: 85, 175; default 175); the height follows")
      ->check(CLI::Range(20.0, 2000.0));
  cmd->add_option("--columns", a->columns,
                  "Views per row (default: a row, or fewer when views would be under 25 mm wide)")
      ->check(CLI::Range(1, 26));
  cmd->add_option("--label-pt", a->label_pt, "Label text size, pt (default 7)")->check(CLI::Range(3.0, 30.0));
  cmd->add_option("-o,--output", a->outputs, "The plate: .pdf .svg .png .ps .eps (repeat for several)");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress bar");
  cmd->add_flag("-f,--force", a->force, "Overwrite existing files");
  cmd->footer(
      "Example:\n  siv plate --session siv-demo/cranium.session.json --views anterior,left,superior --labels "
      "--scale-bar --width-mm 175 -o plate.pdf -o plate.svg -o plate.png");
  cmd->callback([a, &action] { action = [a] { return run_plate(*a); }; });
}

}  // namespace siv::cli
