// DICOM input (issue 22): a folder of slice files, a DICOMDIR or a single (multi-frame) file, read through
// GDCM into one Volume in LPS with the rescale applied. Geometry follows DICOM PS3.3 C.7.6.2
// (ImagePositionPatient, ImageOrientationPatient); the series are told apart by SeriesInstanceUID.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/read_options.h"
#include "volume/volume.h"

namespace siv {

struct DicomParams {
  std::string series;            // SeriesNumber or SeriesInstanceUID; empty = the input must hold one series
  bool resample_uneven = false;  // resample uneven slice gaps to the finest gap instead of refusing them
};

// One series as the folder holds it, for listing (siv info) and for choosing.
struct DicomSeriesInfo {
  std::string uid;             // SeriesInstanceUID (0020,000E)
  std::string number;          // SeriesNumber (0020,0011), as written; empty if missing
  std::string modality;        // (0008,0060)
  std::string description;     // SeriesDescription (0008,103E)
  std::int64_t slice_count = 0;  // images (frames) in the series
  std::int64_t columns = 0, rows = 0;  // of the first image
  Eigen::Vector2d pixel_spacing_mm{0, 0};  // x (between columns), y (between rows); 0 = unknown
  double slice_gap_mm = 0;     // median gap between sorted positions; 0 = unknown (one slice, no positions,
                               // several orientations)
  std::vector<std::filesystem::path> files;  // sorted by name
};

// Whether `path` is DICOM input: a file with "DICM" at byte 128 (or named DICOMDIR), or a folder holding
// a DICOMDIR or such a file (its own files first, then one level of sub-folders at a time).
bool is_dicom_input(const std::filesystem::path& path);

// The series of a folder (searched recursively, hidden entries skipped), a DICOMDIR (the files its records
// reference) or a single file, ordered by series number then UID. Files that are not DICOM are skipped with
// one warning. Throws InputError naming the file and tag for a file whose header cannot be parsed, or
// when no DICOM image is found; IoError when a folder cannot be listed.
std::vector<DicomSeriesInfo> list_dicom_series(const std::filesystem::path& path);

// The listing as a table, one series a line, for siv info and the multi-series refusal.
std::string describe_dicom_series(const std::vector<DicomSeriesInfo>& series);

// Reads one series into a volume: slices ordered by ImagePositionPatient projected on the slice normal
// (never by file name or InstanceNumber), direction columns = row direction, column direction, normal (LPS),
// origin = position of the first slice, spacing (PixelSpacing x, y; gap between positions). Values =
// stored * RescaleSlope + RescaleIntercept, kept in the narrowest of u8 i8 u16 i16 u32 i32 that holds
// them (f32 for a non-integer rescale); unit "HU" for CT (or RescaleType when given). Every file read is
// registered as an input (note_input_file). Throws InputError naming the file and the tag: several series
// without params.series (the message lists them), an unknown series, missing or malformed
// ImagePositionPatient/ImageOrientationPatient/PixelSpacing, mixed sizes or orientations, duplicate
// positions, uneven gaps (naming both files and the gap) unless resample_uneven, gantry tilt, colour
// photometric interpretations, truncated or undecodable pixel data; ResourceError over the memory limit.
Volume read_dicom(const std::filesystem::path& path, const DicomParams& params = {},
                  const ReadOptions& options = {});

}  // namespace siv
