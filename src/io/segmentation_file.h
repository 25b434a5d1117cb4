// Reading a segmentation whatever its file: a .seg.nrrd (or any .nrrd with segment fields) or a labelmap
// (NIfTI, MetaImage, ... with an ITK-SNAP label file), checked against the volume's grid and moved onto it when
// it is a crop of it, as 3D Slicer writes them. Shared by siv and siv-viewer.
#pragma once

#include <filesystem>

#include "segment/segmentation.h"
#include "volume/volume.h"

namespace siv {

// Throws InputError / IoError naming the file for a bad or mismatched file.
Segmentation read_segmentation_file(const std::filesystem::path& path, const Volume& volume);

}  // namespace siv
