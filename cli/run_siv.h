// The `siv` command line as a function: parses argv, runs the chosen subcommand and turns errors into
// messages on stderr and an exit status, so that main() and the in-process fuzzer (fuzz/fuzz_cli.cpp) run
// the same code.
#pragma once

namespace siv::cli {

// Runs `siv` with argv[0..argc) (argv[0] is the program name). Returns the process exit status: 0 ok (also
// for --help and --version), 2 bad usage or input (a CLI11 parse error or a siv::Error), 1 internal error
// (any other std::exception). Installs its own warning sink (--strict) for the duration of the call; other
// exceptions than std::exception escape.
int run_siv(int argc, const char* const* argv);

}  // namespace siv::cli
