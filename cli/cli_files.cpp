#include "cli_files.h"

#include <cstdlib>
#include <fstream>

#include "core/error.h"
#include "io/itksnap_labels.h"
#include "io/seg_nrrd.h"
#include "io/text_fields.h"
#include "style/style.h"

namespace siv::cli {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void refuse_overwrite(const std::filesystem::path& p, bool force) {
  std::error_code ec;
  if (!force && std::filesystem::exists(p, ec)) throw InputError(p, "", "already exists; pass --force to overwrite it");
}

std::vector<std::filesystem::path> preset_dirs() { return preset_search_dirs(); }

}  // namespace siv::cli
