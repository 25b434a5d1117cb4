// The header of a NRRD file, parsed but not yet interpreted: shared by the volume reader and the
// segmentation (.seg.nrrd) reader. Field names follow the NRRD0005 specification.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/byte_order.h"
#include "core/scalar_type.h"
#include "io/nrrd.h"

namespace siv {

struct NrrdHeader {
  int version = 0;                          // the digit of "NRRD000X"
  ScalarType type = ScalarType::U8;         // from "type"
  int dimension = 0;                        // number of axes
  std::vector<std::int64_t> sizes;          // samples per axis, fastest first
  NrrdEncoding encoding = NrrdEncoding::Raw;
  std::optional<ByteOrder> endian;          // required for multi-byte types in raw/gzip/bzip2
  std::string space;                        // lower case, e.g. "left-posterior-superior"; empty if none
  int space_dimension = 0;                  // from "space" or "space dimension"; 0 if neither
  // Per axis: the axis vector in space coordinates (mm per sample step), or nullopt for "none".
  std::vector<std::optional<Eigen::VectorXd>> space_directions;
  std::optional<Eigen::VectorXd> space_origin;  // nullopt if absent or "(nan, ...)"
  std::vector<double> spacings;             // per axis, NaN = unknown; empty if absent
  std::vector<std::string> kinds;           // per axis, lower case; empty if absent
  std::string sample_units;
  std::int64_t line_skip = 0;
  std::int64_t byte_skip = 0;               // -1: the data are the last bytes of the file
  std::vector<std::filesystem::path> data_files;  // resolved paths; empty = data follow the header
  int data_subdimension = 0;                // for LIST/pattern data files: axes per file (0 = dimension - 1)
  std::vector<std::pair<std::string, std::string>> key_values;  // "key:=value" lines, in order
  std::size_t data_offset = 0;              // attached data: offset of the first data byte in the file
};

// Parses the header at the start of `text` (the whole file, or at least its header). Detached data file
// names are resolved against the folder of `file`. Throws InputError naming `file` and the field.
NrrdHeader parse_nrrd_header(std::string_view text, const std::filesystem::path& file);

// NRRD's name of a scalar type ("uchar", "short", "float", ...).
std::string_view nrrd_type_name(ScalarType type);
std::string_view nrrd_encoding_name(NrrdEncoding encoding);  // as the header writes it: "raw", "gzip", ...

// Before the samples are allocated: throws InputError naming the data file and "sizes" when the data (the
// attached part of `file`, or each detached data file) are too short to hold `total_bytes` of samples in the
// header's encoding (raw exactly; hex, ascii, gzip and bzip2 by their densest possible coding), so a short
// file declaring gigabytes costs nothing. Pipes and devices are left to the decoder.
void check_nrrd_data_length(const NrrdHeader& header, const std::filesystem::path& file, std::uint64_t total_bytes);

// Decodes the samples the header describes into `out` (exactly the bytes of all samples), from
// `file_bytes` (the content of the header's file) or the detached data files. Returns the byte order the
// samples are in (host order for ascii). Checks every byte count exactly; throws InputError naming the
// file and field, ResourceError over options.max_volume_bytes.
ByteOrder read_nrrd_samples(const NrrdHeader& header, std::span<const std::byte> file_bytes,
                            const std::filesystem::path& file, const ReadOptions& options, std::span<std::byte> out);

}  // namespace siv
