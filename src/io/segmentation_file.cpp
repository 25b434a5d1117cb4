// read_segmentation_file: by extension, then onto the volume's grid.
#include "io/segmentation_file.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "io/itksnap_labels.h"
#include "io/seg_nrrd.h"

namespace siv {

Segmentation read_segmentation_file(const std::filesystem::path& path, const Volume& volume) {
  std::string name = path.string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool is_nrrd = name.size() >= 5 && name.compare(name.size() - 5, 5, ".nrrd") == 0;
  const Segmentation seg = is_nrrd ? read_seg_nrrd(path) : read_labelmap(path);
  return place_on_volume_grid(seg, volume, path);
}

}  // namespace siv
