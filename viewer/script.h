// The viewer's small line-based command language for scripted runs and tests (`siv-viewer --script FILE`):
// one command per line, words separated by spaces, `#` starts a comment. The whole file is checked before
// anything runs, so a bad line fails at once with its line number. Commands are listed in script_help().
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace siv::viewer {

struct ScriptCommand {
  int line = 0;                    // 1-based line in the file
  std::string name;                // "click"
  std::vector<std::string> args;   // the words after it ("120", "200")
};

// Parses the text; throws InputError naming `file` and "line N" for an unknown command, a wrong argument
// count, or an argument that is not what the command takes (a number, on/off, a view or preset name).
std::vector<ScriptCommand> parse_script(const std::string& text, const std::filesystem::path& file);

// One line per command with its arguments, for --help and the README.
std::string script_help();

// Argument helpers for the runner (the parser has already checked them).
double script_number(const ScriptCommand& c, std::size_t i);
bool script_on(const ScriptCommand& c, std::size_t i);  // "on" / "off"

}  // namespace siv::viewer
