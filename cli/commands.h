// The subcommands of `siv`: each adds its options to a CLI11 app and runs from the parsed values.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace siv::cli {

// A subcommand's action, run after parsing; returns the process exit status.
using Action = std::function<int()>;

// Each registers a subcommand on `app` and sets `action` to run it when chosen.
void add_info_command(CLI::App& app, Action& action);
void add_convert_command(CLI::App& app, Action& action);
void add_segment_command(CLI::App& app, Action& action);
void add_render_command(CLI::App& app, Action& action);  // render and demo
void add_gallery_command(CLI::App& app, Action& action);
void add_plate_command(CLI::App& app, Action& action);  // figure plates (issue 23)

}  // namespace siv::cli
