#include "cli_files.h"

#include <cstdlib>
#include <fstream>
#include <iostream>

#include "core/error.h"
#include "io/itksnap_labels.h"
#include "io/seg_nrrd.h"
#include "io/text_fields.h"
#include "style/style.h"

namespace siv::cli {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void print_written(const std::vector<std::filesystem::path>& paths) {
  for (const auto& p : paths) std::cout << "wrote " << p.string() << "\n";
}

std::vector<std::filesystem::path> preset_dirs() { return preset_search_dirs(); }

}  // namespace siv::cli
