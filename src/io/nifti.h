// NIfTI-1 volumes: .nii, .nii.gz, and the .hdr/.img pair (also .img.gz), either byte order.
// Reading applies scl_slope/scl_inter and takes the geometry from the sform or qform (NIfTI's RAS is
// converted to SIV's LPS world); writing produces a single-file NIfTI-1 with both qform and sform.
#pragma once

#include <filesystem>

#include "io/read_options.h"
#include "volume/volume.h"

namespace siv {

// Reads a NIfTI-1 file. Throws InputError naming the file and the header field for anything malformed
// or unsupported, ResourceError when the voxels would exceed options.max_volume_bytes, IoError when a
// file cannot be read.
Volume read_nifti(const std::filesystem::path& path, const ReadOptions& options = {});

// Writes `volume` as NIfTI-1: ".nii" (raw), ".nii.gz" (gzip) or ".hdr" (+ ".img" beside it), chosen by
// the extension of `path`. Atomic: all or nothing.
void write_nifti(const Volume& volume, const std::filesystem::path& path);

}  // namespace siv
