// Command-line options shared by every subcommand that reads a volume: raw-file description, slice
// selection, spacing, the DICOM series and the memory limit.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "io/volume_io.h"

namespace siv::cli {

struct VolumeInputOptions {
  std::string raw_size, raw_type, raw_endian = "little", spacing, origin, slices, unit;
  std::int64_t raw_header_bytes = 0;
  double max_memory_gib = 0;  // 0 = default limit
  std::string series;         // DICOM: SeriesNumber or SeriesInstanceUID; empty = the only series
  bool resample_uneven = false;  // DICOM: resample uneven slice gaps to the finest
};

void add_volume_input_options(CLI::App& cmd, VolumeInputOptions& o);

// Turns the options into reader parameters. Throws InputError naming the option for bad values.
VolumeReadParams make_read_params(const VolumeInputOptions& o);

}  // namespace siv::cli
