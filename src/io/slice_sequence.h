// A numbered sequence of 2D slices (8- or 16-bit greyscale PNG, or TIFF) read as one volume: the input
// format of the thesis (its section 5.1). Slice k of the selection becomes z = k.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/read_options.h"
#include "volume/volume.h"

namespace siv {

// Which of the numbered slices to use: numbers first..last (inclusive; last < 0 = up to the highest),
// every `step`-th.
struct SliceSelection {
  std::int64_t first = 0;
  std::int64_t last = -1;
  std::int64_t step = 1;
};

struct SliceSequenceParams {
  Eigen::Vector3d spacing_mm = Eigen::Vector3d::Ones();  // in-plane x, y and slice distance z
  SliceSelection selection;
};

// The files a pattern names, sorted by slice number, after the selection. `pattern` is either a folder
// (every .png/.tif/.tiff file in it whose name holds a number) or a printf-style path with one integer
// conversion ("ct/slice_%03d.png"). Throws InputError if nothing matches or a number repeats.
std::vector<std::filesystem::path> list_slice_files(const std::filesystem::path& pattern,
                                                    const SliceSelection& selection);

// Reads the slices into one volume (type u8 or u16 from the images; every slice must match the first in
// size and type). Throws InputError naming the slice file and what differs.
Volume read_slice_sequence(const std::filesystem::path& pattern, const SliceSequenceParams& params,
                           const ReadOptions& options = {});

}  // namespace siv
