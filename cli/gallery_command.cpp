// `siv gallery`: a contact sheet of the most different variations of a style (thesis chapter 7, Design
// Galleries), each with what was changed printed under it; --save-styles writes each shown style so one can be
// adopted with --style.
#include <algorithm>
#include <iostream>
#include <memory>

#include "cli_files.h"
#include "commands.h"
#include "core/error.h"
#include "illustrate/gallery.h"
#include "illustrate/illustrate.h"
#include "io/file_io.h"
#include "progress.h"
#include "render/render.h"
#include "render_inputs.h"

namespace siv::cli {
namespace {

struct GalleryArgs {
  InputArgs inputs;
  std::vector<std::string> outputs;
  int count = 9;
  std::string styles_dir;
  bool quiet = false, force = false;
};

int run_gallery(GalleryArgs a) {
  OutputTransaction tx(a.force);
  check_outputs(tx, a.outputs);
  if (a.count < 2 || a.count > 64) throw InputError("", "--count", "must lie in 2..64");
  const auto style_path = [&](std::size_t k) {
    return std::filesystem::path(a.styles_dir) / ("gallery-" + std::to_string(k + 1) + ".json");
  };
  if (!a.styles_dir.empty())
    for (int k = 0; k < a.count; ++k) tx.add_output(style_path(static_cast<std::size_t>(k)), "--save-styles");
  if (a.inputs.size_px == 0) a.inputs.size_px = 512;  // previews: a quarter of the default's pixels
  const RenderInputs in = load_render_inputs(a.inputs);

  // One ray cast for all: the variations change only the techniques and the light.
  ProgressBar bar(!a.quiet);
  const GBuffers gbuffers = cast_gbuffers(in.volume, in.segmentation, in.camera, in.style,
                                          [&](const std::string& stage, double f) { bar.update(stage, f); });
  require_some_hit(gbuffers, in.segmentation, in.segmentation_path);
  const std::vector<StyleVariant> variants = style_variants(in.style, in.segmentation.label_count);
  std::vector<Drawing> drawings;
  std::vector<std::vector<std::uint8_t>> previews;
  render::RenderOptions preview;
  preview.png_dpi = 30;  // enough to tell pictures apart, cheap to compare
  for (std::size_t i = 0; i < variants.size(); ++i) {
    bar.update("variations", static_cast<double>(i) / static_cast<double>(variants.size()));
    Illustration ill = illustrate(gbuffers, in.segmentation, in.camera, variants[i].style);
    previews.push_back(render::render_grey(ill.drawing, preview).grey);
    drawings.push_back(std::move(ill.drawing));
  }
  bar.update("variations", 1);
  bar.finish();

  const std::vector<std::size_t> picks = pick_most_different(previews, static_cast<std::size_t>(a.count));
  std::vector<Drawing> cells;
  std::vector<std::vector<std::string>> captions;
  for (std::size_t k = 0; k < picks.size(); ++k) {
    cells.push_back(drawings[picks[k]]);
    captions.push_back({std::to_string(k + 1) + ". " + variants[picks[k]].caption});
    std::cout << k + 1 << ": " << variants[picks[k]].caption << "\n";
  }
  const Drawing sheet = contact_sheet(cells, captions);
  std::cout << variants.size() << " variations, the " << picks.size() << " most different shown\n";
  write_outputs(sheet, in.style, a.outputs);
  if (!a.styles_dir.empty()) {
    for (std::size_t k = 0; k < picks.size(); ++k) {
      const std::string text = style_to_json(variants[picks[k]].style).dump(2) + "\n";
      write_file_atomic(style_path(k), std::as_bytes(std::span(text.data(), text.size())));
    }
  }
  print_written(tx.commit());
  if (!a.styles_dir.empty()) {
    std::cout << "adopt one with: siv render ... --style " << style_path(0).string() << "\n";
  }
  return 0;
}

}  // namespace

void add_gallery_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<GalleryArgs>();
  CLI::App* cmd = app.add_subcommand(
      "gallery", "A contact sheet of the most different variations of a style, the changed parameters under each");
  add_input_options(*cmd, a->inputs);
  cmd->add_option("-o,--output", a->outputs, "The sheet: .pdf .png .svg .ps .eps (repeat for several)");
  cmd->add_option("--count", a->count, "How many pictures (default 9, the style as given first)");
  cmd->add_option("--save-styles", a->styles_dir, "Also write each shown style here as gallery-N.json, to adopt with --style");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress bar");
  cmd->add_flag("-f,--force", a->force, "Overwrite existing files");
  cmd->footer("Example:\n  siv gallery --session siv-demo/cranium.session.json --style engraving -o sheet.pdf --save-styles picks/");
  cmd->callback([a, &action] { action = [a] { return run_gallery(*a); }; });
}

}  // namespace siv::cli
