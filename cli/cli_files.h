// File helpers the subcommands share: reporting written files, reading a segmentation by its extension, and
// finding the style presets. Outputs are declared and published through io/output_transaction.h.
#pragma once

#include "io/output_transaction.h"  // OutputTransaction, used with these
#include "io/segmentation_file.h"  // read_segmentation_file, used with these

#include <filesystem>
#include <string>
#include <vector>

#include "segment/segmentation.h"

namespace siv::cli {

bool ends_with(const std::string& s, const std::string& suffix);

// Prints "wrote P" for each path a transaction published.
void print_written(const std::vector<std::filesystem::path>& paths);


// Where presets are looked up, in order: $SIV_PRESETS (if set), the installed share folder beside the
// executable (../share/siv/presets), the source tree's share/presets.
std::vector<std::filesystem::path> preset_dirs();

}  // namespace siv::cli
