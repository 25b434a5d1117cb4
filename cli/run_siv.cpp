// `siv`'s top level: the CLI11 app with every subcommand, the --strict warning sink, and the mapping of
// errors to messages and exit codes (0 ok, 2 bad usage or input, 1 internal error).
#include "run_siv.h"

#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.h"
#include "core/error.h"
#include "core/warnings.h"

namespace siv::cli {

int run_siv(int argc, const char* const* argv) {
  CLI::App app{"siv " SIV_VERSION " — Scientific Illustrator for Volumes.\n"
               "Turns CT and MRI volumes into pen-and-ink scientific illustrations.",
               "siv"};
  app.set_version_flag("--version", "siv " SIV_VERSION);
  app.require_subcommand(1);
  app.footer("Run 'siv COMMAND --help' for a command's options.");
  Action action;
  add_info_command(app, action);
  add_convert_command(app, action);
  add_segment_command(app, action);
  add_render_command(app, action);
  add_gallery_command(app, action);
  add_plate_command(app, action);
  bool strict = false;
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    sub->add_flag("--strict", strict, "Refuse the input where SIV would otherwise warn and go on (voxels dropped, overlaps, defaults)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "siv: " << e.what() << "\nRun 'siv --help' for usage.\n";
    return 2;
  }
  // Warnings go to stderr; with --strict each one is a refusal (exit 2, nothing written).
  ScopedWarningSink warnings([&](const Warning& w) {
    if (strict) throw InputError(w.file, w.field, w.message + " (refused: --strict)");
    std::cerr << "siv: warning: " << to_string(w) << "\n";
  });
  try {
    return action ? action() : 2;
  } catch (const Error& e) {
    std::cerr << "siv: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "siv: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace siv::cli
