// File helpers the subcommands share: refusing to overwrite, reading a segmentation by its extension, and
// finding the style presets.
#pragma once

#include "io/segmentation_file.h"  // read_segmentation_file, used with these

#include <filesystem>
#include <string>
#include <vector>

#include "segment/segmentation.h"

namespace siv::cli {

bool ends_with(const std::string& s, const std::string& suffix);

// Throws InputError naming `p` if it exists and `force` is false.
void refuse_overwrite(const std::filesystem::path& p, bool force);


// Where presets are looked up, in order: $SIV_PRESETS (if set), the installed share folder beside the
// executable (../share/siv/presets), the source tree's share/presets.
std::vector<std::filesystem::path> preset_dirs();

}  // namespace siv::cli
