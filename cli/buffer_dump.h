// --dump-buffers: the intermediate images of an illustration as PNG files, the thesis's dialogs for a
// terminal: depth, normals, the interest-label map with a legend of label colours, the coverage field,
// the light map and its blurred copy, each technique's own image, and the outline edges.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "illustrate/illustrate.h"

namespace siv::cli {

// Before any work: throws InputError naming --dump-buffers if `dir` is a file or could not be created.
void check_dump_folder(const std::filesystem::path& dir);

// Writes the images into `dir` (made if missing) through the current output transaction, which refuses
// existing files unless it may replace them.
void dump_buffers(const Illustration& illustration, const std::filesystem::path& dir);

// The display colour of interest label `label` in the label map (a fixed palette of distinct colours).
std::array<std::uint8_t, 3> label_colour(int label);

}  // namespace siv::cli
