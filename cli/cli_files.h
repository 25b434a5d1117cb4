// File helpers the subcommands share: refusing to overwrite, reading a segmentation by its extension, and
// finding the style presets.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "segment/segmentation.h"

namespace siv::cli {

bool ends_with(const std::string& s, const std::string& suffix);

// Throws InputError naming `p` if it exists and `force` is false.
void refuse_overwrite(const std::filesystem::path& p, bool force);

// A .seg.nrrd (or any .nrrd with segment fields) or a labelmap (NIfTI, MetaImage, ...), checked against
// the volume's grid (and moved onto it when it is a crop of it, as 3D Slicer writes).
Segmentation read_segmentation_file(const std::filesystem::path& path, const Volume& volume);

// Where presets are looked up, in order: $SIV_PRESETS (if set), the installed share folder beside the
// executable (../share/siv/presets), the source tree's share/presets.
std::vector<std::filesystem::path> preset_dirs();

}  // namespace siv::cli
