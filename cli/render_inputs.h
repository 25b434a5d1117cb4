// What `siv render` and `siv gallery` read before drawing: the volume, its segmentation, the style and the
// camera, from a session and/or flags (flags beside a session override it), and how outputs are checked and
// written.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "camera/camera.h"
#include "drawing/drawing.h"
#include "io/output_transaction.h"
#include "segment/segmentation.h"
#include "style/style.h"
#include "volume/volume.h"
#include "volume_options.h"

namespace siv::cli {

struct InputArgs {
  std::string volume, segmentation, session, style, camera, view;
  int size_px = 0;  // 0 = the style's (or the camera's)
  bool perspective = false;
  VolumeInputOptions input;
};

// --volume, --segmentation, --session, --style, --camera, --view, --perspective, --size and the raw-volume flags.
void add_input_options(CLI::App& cmd, InputArgs& args);

struct RenderInputs {
  std::filesystem::path segmentation_path;  // for messages
  Volume volume;
  Segmentation segmentation;
  Style style;
  Camera camera;
};

// Reads everything; InputError / IoError naming the file and field for anything wrong.
RenderInputs load_render_inputs(const InputArgs& args);

Style load_style(const std::string& name_or_path);  // a file, or a preset's name

// Declares the -o outputs in `tx` before any work, refusing unknown extensions, inputs, duplicates and
// (without --force) existing files.
void check_outputs(OutputTransaction& tx, const std::vector<std::string>& outputs);
// Each output in its format (PNG at the style's raster dpi), staged in the current transaction.
// `title` and `subject` go into the PDF's document information and the PostScript %%Title.
void write_outputs(const Drawing& drawing, const Style& style, const std::vector<std::string>& outputs,
                   const std::string& title = {}, const std::string& subject = {});

}  // namespace siv::cli
