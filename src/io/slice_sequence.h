// A numbered sequence of 2D slices (8- or 16-bit greyscale PNG, or TIFF) read as one volume: the input
// format of the thesis (its section 5.1). Slice k of the selection becomes z = k; image row 0 (the top
// row) is y = 0 and image column is x.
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
// (every .png/.tif/.tiff file in it whose name holds a number; the slice number is the last run of digits,
// and all such files must share one prefix and suffix) or a printf-style path with one integer conversion,
// %d or %0Nd ("ct/slice_%03d.png"; any count of digits matches, padded or not). Gaps in the numbering are
// allowed. Hidden files (name starting with '.') are ignored. Throws InputError (field "slices" or
// "pattern") if nothing matches, a number repeats, the folder holds several series, or the selection is
// invalid (step < 1, first < 0, first > last).
std::vector<std::filesystem::path> list_slice_files(const std::filesystem::path& pattern,
                                                    const SliceSelection& selection);

// Reads the slices into one volume (every slice must match the first in size and type). PNG: greyscale
// 1..16 bit (1, 2, 4 bit are scaled to 8 bit), alpha ignored; palette and RGB images are accepted only if
// every pixel has red = green = blue, else InputError field "color type". TIFF (first directory only): one
// sample per pixel, min-is-black, 8/16/32-bit unsigned or signed integers or 32/64-bit floats, in strips
// or tiles. Geometry: spacing from params (InputError field "spacing" unless finite and > 0), identity
// direction, origin 0, unit empty, source_path = pattern. Throws InputError naming the slice file and
// what differs or is malformed; ResourceError (before decoding) if the volume exceeds the memory limit.
Volume read_slice_sequence(const std::filesystem::path& pattern, const SliceSequenceParams& params,
                           const ReadOptions& options = {});

// Writes a u8 or u16 volume as 8- or 16-bit greyscale PNGs, slice z to the file the pattern names for
// number z (0, 1, ...): `pattern` holds one %d or %0Nd conversion and ends in .png. Each file is encoded in
// memory and written atomically (write_file_atomic); a failure part way leaves the earlier slices.
// Throws InputError (field "type" for other voxel types, "pattern" for a bad pattern) or IoError.
void write_slice_sequence(const Volume& volume, const std::filesystem::path& pattern);

}  // namespace siv
