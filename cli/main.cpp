// `siv`: the command line. The one place besides the viewer that wires the library to the user; the work
// (parsing, running a subcommand, turning errors into messages and exit codes) is run_siv's.
#include "run_siv.h"

int main(int argc, char** argv) {
  return siv::cli::run_siv(argc, argv);
}
