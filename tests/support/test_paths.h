// Paths the tests use: a fresh scratch folder per test case, and the sample CT.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace siv::test {

// A new empty folder under the build tree named after `name` (removed and recreated on each call).
std::filesystem::path scratch_dir(const std::string& name);

// The sample CT (share/sample/cranium.nrrd); the set-up script makes it.
std::filesystem::path sample_ct_path();

// Lists the files in `dir` (names only, sorted): tests check that failures leave nothing behind.
std::vector<std::string> list_dir(const std::filesystem::path& dir);

}  // namespace siv::test
