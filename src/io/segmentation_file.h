// Reading a segmentation whatever its file: a .seg.nrrd (or any .nrrd with segment fields) or a labelmap
// (NIfTI, MetaImage, ... with an ITK-SNAP label file), checked against the volume's grid and moved onto it when
// it is a crop of it, as 3D Slicer writes them. Shared by siv and siv-viewer.
#pragma once

#include <filesystem>

#include "segment/segmentation.h"
#include "io/read_options.h"
#include "volume/volume.h"

namespace siv {

// Reads `path` onto the volume's grid:
// - .nrrd (.seg.nrrd or a plain labelmap): read_seg_nrrd, its grid checked against the volume's before the
//   samples are read; a plain labelmap takes the ITK-SNAP description beside it when there is one
//   (labelmap_description_path: "head.nrrd" -> "head_labels.txt"), as `siv segment -o head.nrrd` writes.
// - any other volume format (.nii, .nii.gz, .mha, ...): read_labelmap, with the description beside it when
//   there is one; without, one segment per value (interest label 3).
// Then place_on_volume_grid. What reading changed is reported through warn(). Throws InputError / IoError
// naming the file for a bad or mismatched file.
// `options` holds the memory limit (--max-memory) the samples are checked against before they are read.
Segmentation read_segmentation_file(const std::filesystem::path& path, const Volume& volume,
                                    const ReadOptions& options = {});

}  // namespace siv
