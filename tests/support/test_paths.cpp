// Paths the tests use.
#include "support/test_paths.h"

#include <algorithm>

namespace siv::test {

std::filesystem::path scratch_dir(const std::string& name) {
  std::string clean = name;
  for (char& c : clean)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  const auto dir = std::filesystem::path(SIV_TEST_SCRATCH) / clean;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path sample_ct_path() { return SIV_SAMPLE_CT; }

std::vector<std::string> list_dir(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace siv::test
