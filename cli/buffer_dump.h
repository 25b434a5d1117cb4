// --dump-buffers: the intermediate images of an illustration as PNG files, the thesis's dialogs for a
// terminal: depth, normals, the interest-label map with a legend of label colours, the coverage field,
// the light map and its blurred copy, each technique's own image, and the outline edges.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "illustrate/illustrate.h"

namespace siv::cli {

// Writes the images into `dir` (made if missing) and returns the paths written. Refuses (InputError) to
// overwrite an existing file unless `force`; checks every name before writing any.
std::vector<std::filesystem::path> dump_buffers(const Illustration& illustration, const std::filesystem::path& dir,
                                                bool force);

// The display colour of interest label `label` in the label map (a fixed palette of distinct colours).
std::array<std::uint8_t, 3> label_colour(int label);

}  // namespace siv::cli
