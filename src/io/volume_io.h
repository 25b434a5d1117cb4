// One entry point for reading and writing volumes in any supported format, chosen by the file name
// (and, for unknown extensions, by the file's magic bytes).
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>

#include "io/dicom.h"
#include "io/nrrd.h"
#include "io/raw.h"
#include "io/read_options.h"
#include "io/slice_sequence.h"
#include "volume/volume.h"

namespace siv {

enum class VolumeFormat { Nrrd, Nifti, MetaImage, Raw, SliceSequence, Dicom };

std::string_view to_string(VolumeFormat format);

// The format a path names: a folder holding DICOM files (io/dicom.h), .nrrd/.nhdr, .nii/.nii.gz/.hdr/
// .img(.gz), .mha/.mhd, .raw, .dcm or DICOMDIR, another folder or a pattern with a %d conversion (slices),
// else by magic bytes (DICOM: "DICM" at byte 128). nullopt if none fits.
std::optional<VolumeFormat> detect_volume_format(const std::filesystem::path& path);

struct VolumeReadParams {
  std::optional<RawParams> raw;         // required for raw files
  SliceSequenceParams slices;           // for slice sequences
  DicomParams dicom;                    // for DICOM folders, DICOMDIRs and files (series, uneven gaps)
  ReadOptions options;
};

// Reads any supported volume. Throws InputError (naming the file and field) when the format is unknown or
// the file is bad, ResourceError over the memory limit, IoError when a file cannot be read.
Volume read_volume(const std::filesystem::path& path, const VolumeReadParams& params = {});

struct VolumeWriteParams {
  NrrdWriteOptions nrrd;
  bool compress = true;                 // for MetaImage
};

// Writes a volume in the format its extension names (.nrrd, .nhdr, .nii, .nii.gz, .hdr, .mha, .mhd, or a
// %d pattern of .png slices). Atomic. Throws InputError if the extension names no writable format.
void write_volume(const Volume& volume, const std::filesystem::path& path, const VolumeWriteParams& params = {});

}  // namespace siv
