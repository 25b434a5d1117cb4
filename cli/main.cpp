// `siv`: the command line. The one place besides the viewer that wires the library to the user; it
// parses, runs a subcommand, and turns errors into messages and exit codes (0 ok, 2 bad usage or input,
// 1 internal error).
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.h"
#include "core/error.h"

int main(int argc, char** argv) {
  CLI::App app{"siv " SIV_VERSION " — Scientific Illustrator for Volumes.\n"
               "Turns CT and MRI volumes into pen-and-ink scientific illustrations.",
               "siv"};
  app.set_version_flag("--version", "siv " SIV_VERSION);
  app.require_subcommand(1);
  app.footer("Run 'siv COMMAND --help' for a command's options.");
  siv::cli::Action action;
  siv::cli::add_info_command(app, action);
  siv::cli::add_convert_command(app, action);
  siv::cli::add_segment_command(app, action);
  siv::cli::add_render_command(app, action);
  siv::cli::add_gallery_command(app, action);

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
  try {
    return action ? action() : 2;
  } catch (const siv::Error& e) {
    std::cerr << "siv: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "siv: internal error: " << e.what() << "\n";
    return 1;
  }
}
