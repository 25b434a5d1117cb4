// read_segmentation_file: by extension, then onto the volume's grid.
#include "io/segmentation_file.h"

#include <algorithm>
#include <cctype>
#include <optional>
#include <string>

#include "io/itksnap_labels.h"
#include "io/seg_nrrd.h"

namespace siv {

Segmentation read_segmentation_file(const std::filesystem::path& path, const Volume& volume,
                                    const ReadOptions& options) {
  std::string name = path.string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool is_nrrd = name.size() >= 5 && name.compare(name.size() - 5, 5, ".nrrd") == 0;

  // The label description SIV writes beside a labelmap, when there is one.
  const std::filesystem::path description = labelmap_description_path(path);
  std::error_code ec;
  const std::optional<std::filesystem::path> beside =
      std::filesystem::exists(description, ec) ? std::optional(description) : std::nullopt;

  Segmentation seg;
  if (is_nrrd) {
    SegNrrdReadReport report;
    seg = read_seg_nrrd(path, options, &report, &volume);
    if (report.is_plain_labelmap && beside) seg = describe_labelmap(std::move(seg), path, beside);
  } else {
    seg = read_labelmap(path, beside, options);
  }
  return place_on_volume_grid(seg, volume, path);
}

}  // namespace siv
