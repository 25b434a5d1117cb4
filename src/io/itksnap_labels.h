// A plain labelmap (NRRD or NIfTI, one uint16 value per voxel) with ITK-SNAP's label description file
// ("label_descriptions.txt": IDX -R- -G- -B- -A-- VIS MSH "LABEL" per line, '#' comments), the pair ITK-SNAP
// and many other tools exchange. ITK-SNAP has no interest labels or parents: SIV keeps them in comment
// lines "# SIV: ..." that ITK-SNAP and other readers skip.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/read_options.h"
#include "segment/segmentation.h"

namespace siv {

// The label description text for `segmentation`: ITK-SNAP's header comment, label 0 "Clear Label", one
// line per segment in id order (colour as 0..255 integers, opacity as a float), then SIV's comment lines
// ("# SIV: label_count=5", "# SIV: segment=2 interest_label=3 parent=1"). Throws InputError naming `file`
// for a name holding '"' (ITK-SNAP's quote).
std::string itksnap_description_text(const Segmentation& segmentation, const std::filesystem::path& file);

// Writes the labels as a uint16 volume (.nrrd, .nhdr, .nii, .nii.gz, .mha: whatever write_volume writes)
// with the segmentation's geometry, and the description file beside it. Each file is written atomically,
// the volume first. Throws InputError when the segmentation breaks an invariant.
void write_labelmap(const Segmentation& segmentation, const std::filesystem::path& volume_path,
                    const std::filesystem::path& description_path);

// The description file SIV writes beside a labelmap: "head.nrrd" -> "head_labels.txt" (also for .nii.gz,
// .nii, .nhdr, .mha, any case); any other name gets "_labels.txt" appended.
std::filesystem::path labelmap_description_path(const std::filesystem::path& labelmap);

struct LabelmapReadReport {
  std::vector<std::string> warnings;  // one line each, for people
};

// Reads a labelmap volume (any integer type, or floats holding integers, values 0..65535) and, when given,
// its description file. Every description line with IDX > 0 becomes a segment (empty ones too); values
// without a description line become "Segment_<v>" with a default colour. Interest labels and parents come
// from SIV's comment lines, else label 3 and no parent. Repeated names get " (2)", ... and a warning.
// Throws InputError naming the file and the line ("line 17") or field for anything malformed.
Segmentation read_labelmap(const std::filesystem::path& volume_path,
                           const std::optional<std::filesystem::path>& description_path = std::nullopt,
                           const ReadOptions& options = {}, LabelmapReadReport* report = nullptr);

// The segment table of read_labelmap for labels already read: `labelmap`'s labels and geometry are kept,
// its segments replaced by those of the description (when given) and "Segment_<v>" for the other values.
// `volume_path` names the labelmap in warnings. Throws as read_labelmap.
Segmentation describe_labelmap(Segmentation labelmap, const std::filesystem::path& volume_path,
                               const std::optional<std::filesystem::path>& description_path,
                               LabelmapReadReport* report = nullptr);

// One line of a description file, as parsed.
struct ItksnapLabel {
  std::uint16_t index = 0;
  std::array<int, 3> rgb{};  // 0..255
  float alpha = 1;           // 0..1
  bool visible = true, mesh_visible = true;
  std::string name;
};
struct ItksnapDescription {
  std::vector<ItksnapLabel> labels;  // in file order, label 0 included when present
  std::optional<int> label_count;    // from "# SIV: label_count=N"
  struct Extra {
    std::uint16_t index = 0;
    std::optional<int> interest_label;
    std::optional<std::uint16_t> parent;
    int line = 0;
  };
  std::vector<Extra> extras;         // from "# SIV: segment=..." lines
};

// Parses description text; `file` names it in errors ("FILE: line 12: ..."). Strict: a label line is exactly
// IDX (0..65535), R G B (0..255), A (0..1), VIS and MSH (0 or 1), whole numbers where ITK-SNAP writes them,
// and a name in double quotes with no control character and nothing after it; an index is described once.
// An SIV line is exactly "# SIV: key=value ..." with known keys; a comment that looks like one written
// otherwise ("#SIV:", "# siv:", "# SIV segment=2") is an error rather than a comment silently skipped.
// Blank lines and other '#' comments are skipped. Throws InputError naming `file` and the line.
ItksnapDescription parse_itksnap_description(std::string_view text, const std::filesystem::path& file);

}  // namespace siv
