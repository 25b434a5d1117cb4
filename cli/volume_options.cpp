// Command-line options shared by every subcommand that reads a volume.
#include "volume_options.h"

#include <cmath>

#include "core/error.h"
#include "io/text_fields.h"

namespace siv::cli {
namespace {

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',' || c == 'x' || c == 'X') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

Eigen::Vector3d parse_vector3(const std::string& text, const std::string& option) {
  const auto parts = split_commas(text);
  if (parts.size() != 3) throw InputError("", option, "expected three numbers like 0.5,0.5,1.5, found \"" + text + "\"");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = parse_double(parts[static_cast<std::size_t>(i)], {"", option});
  return v;
}

}  // namespace

void add_volume_input_options(CLI::App& cmd, VolumeInputOptions& o) {
  const std::string raw = "Raw input";
  cmd.add_option("--raw-size", o.raw_size, "Read VOLUME as raw samples of this size, e.g. 256,256,108")->group(raw);
  cmd.add_option("--raw-type", o.raw_type, "Sample type of a raw file: u8 i8 u16 i16 u32 i32 f32 f64")->group(raw);
  cmd.add_option("--raw-endian", o.raw_endian, "Byte order of a raw file: little (default) or big")->group(raw);
  cmd.add_option("--raw-header-bytes", o.raw_header_bytes,
                 "Bytes to skip at the start of a raw file; -1 = the samples are the file's last bytes")
      ->group(raw);
  cmd.add_option("--origin", o.origin, "World (LPS) position of voxel 0,0,0 in mm, for raw files")->group(raw);
  cmd.add_option("--unit", o.unit, "Unit of the samples, for raw files (e.g. HU)")->group(raw);
  const std::string slices = "Slice sequences and raw files";
  cmd.add_option("--spacing", o.spacing, "Voxel spacing in mm, x,y,z (raw files and slice sequences)")->group(slices);
  cmd.add_option("--slices", o.slices, "Use slices FIRST:LAST[:STEP] of a numbered sequence (inclusive)")->group(slices);
  const std::string dicom = "DICOM";
  cmd.add_option("--series", o.series, "The series of a DICOM folder to read: its SeriesNumber or SeriesInstanceUID")
      ->group(dicom);
  cmd.add_flag("--resample-uneven", o.resample_uneven,
               "Resample a DICOM series with uneven slice gaps to its finest gap (linearly) instead of refusing it")
      ->group(dicom);
  cmd.add_option("--max-memory", o.max_memory_gib, "Refuse volumes larger than this many GiB (default 8)")
      ->group("Limits");
}

VolumeReadParams make_read_params(const VolumeInputOptions& o) {
  VolumeReadParams p;
  if (o.max_memory_gib != 0) {
    // 2^34 GiB = 2^64 bytes: above it the byte count does not fit (and every volume fits anyway).
    if (!(std::isfinite(o.max_memory_gib) && o.max_memory_gib > 0 && o.max_memory_gib < 17179869184.0))
      throw InputError("", "--max-memory", "must be a positive number of GiB below 2^34");
    p.options.max_volume_bytes = static_cast<std::uint64_t>(o.max_memory_gib * 1073741824.0);
    if (p.options.max_volume_bytes == 0) throw InputError("", "--max-memory", "is less than one byte");
  }
  Eigen::Vector3d spacing = Eigen::Vector3d::Ones();
  if (!o.spacing.empty()) {
    spacing = parse_vector3(o.spacing, "--spacing");
    for (int i = 0; i < 3; ++i)
      if (!(spacing[i] > 0)) throw InputError("", "--spacing", "every spacing must be positive");
  }
  p.slices.spacing_mm = spacing;
  p.dicom.series = o.series;
  p.dicom.resample_uneven = o.resample_uneven;
  if (!o.slices.empty()) {
    std::vector<std::string> parts;
    std::string cur;
    for (char c : o.slices) {
      if (c == ':') {
        parts.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    parts.push_back(cur);
    if (parts.size() < 2 || parts.size() > 3)
      throw InputError("", "--slices", "expected FIRST:LAST or FIRST:LAST:STEP, found \"" + o.slices + "\"");
    p.slices.selection.first = parse_int(parts[0], {"", "--slices"});
    p.slices.selection.last = parts[1].empty() ? -1 : parse_int(parts[1], {"", "--slices"});
    if (parts.size() == 3) p.slices.selection.step = parse_int(parts[2], {"", "--slices"});
  }
  const bool any_raw = !o.raw_size.empty() || !o.raw_type.empty();
  if (any_raw) {
    if (o.raw_size.empty() || o.raw_type.empty())
      throw InputError("", o.raw_size.empty() ? "--raw-size" : "--raw-type", "a raw file needs both --raw-size and --raw-type");
    RawParams raw;
    const auto parts = split_commas(o.raw_size);
    if (parts.size() != 3) throw InputError("", "--raw-size", "expected three sizes like 256,256,108");
    raw.size = {parse_int(parts[0], {"", "--raw-size"}), parse_int(parts[1], {"", "--raw-size"}),
                parse_int(parts[2], {"", "--raw-size"})};
    const auto type = parse_scalar_type(o.raw_type);
    if (!type) throw InputError("", "--raw-type", "unknown type \"" + o.raw_type + "\" (u8 i8 u16 i16 u32 i32 f32 f64)");
    raw.type = *type;
    const std::string endian = to_lower(o.raw_endian);
    if (endian != "little" && endian != "big") throw InputError("", "--raw-endian", "must be little or big");
    raw.byte_order = endian == "big" ? ByteOrder::Big : ByteOrder::Little;
    raw.spacing_mm = spacing;
    if (!o.origin.empty()) raw.origin_mm = parse_vector3(o.origin, "--origin");
    raw.header_bytes = o.raw_header_bytes;
    raw.unit = o.unit;
    p.raw = raw;
  }
  return p;
}

}  // namespace siv::cli
