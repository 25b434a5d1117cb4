// The GDCM edge of the DICOM reader (issue 22): finding the files of a folder or DICOMDIR, reading each
// file's header into a plain record (one entry per frame), and decoding pixel data. Only dicom_files.cpp
// includes GDCM; io/dicom.cpp works on these records.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace siv::dicom {

// Field names for errors: "ImagePositionPatient (0020,0032)".
inline constexpr const char* kPosition = "ImagePositionPatient (0020,0032)";
inline constexpr const char* kOrientation = "ImageOrientationPatient (0020,0037)";
inline constexpr const char* kPixelSpacing = "PixelSpacing (0028,0030)";
inline constexpr const char* kRows = "Rows (0028,0010)";
inline constexpr const char* kColumns = "Columns (0028,0011)";
inline constexpr const char* kBitsAllocated = "BitsAllocated (0028,0100)";
inline constexpr const char* kBitsStored = "BitsStored (0028,0101)";
inline constexpr const char* kPixelRepresentation = "PixelRepresentation (0028,0103)";
inline constexpr const char* kSamplesPerPixel = "SamplesPerPixel (0028,0002)";
inline constexpr const char* kPhotometric = "PhotometricInterpretation (0028,0004)";
inline constexpr const char* kPixelData = "PixelData (7FE0,0010)";
inline constexpr const char* kNumberOfFrames = "NumberOfFrames (0028,0008)";
inline constexpr const char* kRescaleSlope = "RescaleSlope (0028,1053)";
inline constexpr const char* kRescaleIntercept = "RescaleIntercept (0028,1052)";
inline constexpr const char* kGantryTilt = "GantryDetectorTilt (0018,1120)";
inline constexpr const char* kSeriesUid = "SeriesInstanceUID (0020,000E)";
inline constexpr const char* kSeriesNumber = "SeriesNumber (0020,0011)";
inline constexpr const char* kReferencedFile = "ReferencedFileID (0004,1500)";

// One image plane: a single-frame file, or one frame of a multi-frame file. Positions and orientation are
// read as written; their absence is judged later (io/dicom.cpp), so that the message can name the series.
struct Frame {
  std::filesystem::path file;
  int index = 0;                                    // frame within the file, 0-based
  std::optional<Eigen::Vector3d> position_mm;       // ImagePositionPatient, LPS
  std::optional<std::array<double, 6>> orientation;  // ImageOrientationPatient: row then column direction
  std::string position_error, orientation_error;    // why a present value could not be parsed; empty = none
  std::optional<Eigen::Vector2d> pixel_spacing_mm;  // x (between columns), y (between rows)
  std::string pixel_spacing_error;
  double slope = 1, intercept = 0;                  // RescaleSlope, RescaleIntercept
};

// What the header of one image file says.
struct ImageHeader {
  std::filesystem::path file;
  std::string series_uid, series_number, modality, description;
  std::string photometric;                          // PhotometricInterpretation, e.g. MONOCHROME2
  std::string rescale_type, units;                  // RescaleType (0028,1054), Units (0054,1001)
  std::string transfer_syntax;                      // UID
  std::int64_t rows = 0, columns = 0;
  int bits_allocated = 0, bits_stored = 0, high_bit = 0, pixel_representation = 0, samples_per_pixel = 1;
  int frame_count = 1;
  std::optional<double> gantry_tilt_deg;
  std::optional<double> slice_thickness_mm, spacing_between_slices_mm;
  std::vector<Frame> frames;                        // frame_count entries
};

// Whether the file has "DICM" at byte 128 (the DICOM Part 10 preamble), or is named DICOMDIR.
bool has_dicom_magic(const std::filesystem::path& file);

// Whether the file is a DICOMDIR (by its media storage class, read from the header).
bool is_dicomdir(const std::filesystem::path& file);

// The files a DICOMDIR references (ReferencedFileID, relative to its folder), in record order. Throws
// InputError naming the DICOMDIR and the tag if it cannot be parsed or a referenced file is missing.
std::vector<std::filesystem::path> dicomdir_files(const std::filesystem::path& dicomdir);

// Reads the header of one file (not its pixel data) and registers the file as an input. nullopt if the
// file is not DICOM at all (GDCM cannot parse it and it has no DICOM magic) or holds no image (a report,
// a plan, a DICOMDIR). Throws InputError naming the file and tag for a DICOM file that cannot be parsed
// or whose image description (rows, columns, bits, frames) is malformed.
std::optional<ImageHeader> read_image_header(const std::filesystem::path& file);

// Decodes the pixel data of every frame of the file, uncompressed or in any transfer syntax GDCM decodes:
// rows * columns * frame_count samples of bits_allocated bits, host byte order, frames one after another.
// Throws InputError naming the file and PixelData when it cannot be decoded or holds fewer bytes than the
// header declares.
std::vector<std::byte> decode_pixels(const ImageHeader& header);

}  // namespace siv::dicom
