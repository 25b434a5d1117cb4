// NRRD volumes (teem's "nearly raw raster data", the format of 3D Slicer): attached (.nrrd) and detached
// (.nhdr + data file, a LIST of files or a numbered pattern), encodings raw, gzip, bzip2, ascii and hex,
// either byte order, geometry from "space directions"/"space origin" or "spacings", "byte skip" (also -1)
// and "line skip".
#pragma once

#include <filesystem>

#include "io/read_options.h"
#include "volume/volume.h"

namespace siv {

// Reads a NRRD file into a Volume (world space LPS; RAS and LAS spaces are converted). Throws InputError
// naming the file and the field for anything malformed or unsupported, ResourceError over
// options.max_volume_bytes, IoError when a file cannot be read.
Volume read_nrrd(const std::filesystem::path& path, const ReadOptions& options = {});

enum class NrrdEncoding { Raw, Gzip, Bzip2, Ascii, Hex };

struct NrrdWriteOptions {
  NrrdEncoding encoding = NrrdEncoding::Gzip;
  int gzip_level = 6;  // 1 (fast) .. 9 (small)
};

// Writes `volume` as NRRD0004 in little-endian, space left-posterior-superior. A path ending in ".nhdr"
// gets a detached header and a data file beside it (".raw", ".raw.gz" or ".raw.bz2", or ".txt" for
// ascii/hex); otherwise the data are attached. Atomic: all files appear or none.
void write_nrrd(const Volume& volume, const std::filesystem::path& path, const NrrdWriteOptions& options = {});

}  // namespace siv
