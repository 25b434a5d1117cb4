// The one-way dependencies of DESIGN.md: src/ (the core) includes no Cairo, OpenGL, GLFW, ImGui or
// epoxy; render/ includes no OpenGL, GLFW or viewer code; nothing includes the viewer.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace {

struct Include {
  std::string file, line;
};

// Every #include line in the C++ sources under `folder` (of the source tree) that matches `forbidden`.
std::vector<Include> forbidden_includes(const std::string& folder, const std::regex& forbidden) {
  std::vector<Include> found;
  const std::filesystem::path root = std::filesystem::path(SIV_SOURCE_DIR) / folder;
  if (!std::filesystem::exists(root)) return found;
  const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    const auto ext = entry.path().extension().string();
    if (ext != ".h" && ext != ".hpp" && ext != ".cpp" && ext != ".cc") continue;
    std::ifstream in(entry.path());
    std::string line;
    std::smatch m;
    while (std::getline(in, line))
      if (std::regex_search(line, m, include) && std::regex_search(m[1].str(), forbidden))
        found.push_back({entry.path().string(), line});
  }
  return found;
}

std::string describe(const std::vector<Include>& found) {
  std::string out;
  for (const auto& f : found) out += f.file + ": " + f.line + "\n";
  return out;
}

}  // namespace

TEST_CASE("The core includes no Cairo, OpenGL, GLFW, ImGui or epoxy", "[dependencies]") {
  const std::regex graphics(R"(^(cairo|GL/|GLES|EGL/|GLFW/|epoxy/|imgui|backends/imgui|glad/)|viewer/)");
  const auto found = forbidden_includes("src", graphics);
  INFO(describe(found));
  REQUIRE(found.empty());
}

TEST_CASE("render/ includes no OpenGL, GLFW or viewer code", "[dependencies]") {
  const std::regex gl(R"(^(GL/|GLES|EGL/|GLFW/|epoxy/|imgui|backends/imgui|glad/)|viewer/)");
  const auto found = forbidden_includes("render", gl);
  INFO(describe(found));
  REQUIRE(found.empty());
}

TEST_CASE("Nothing outside viewer/ includes the viewer", "[dependencies]") {
  const std::regex viewer(R"(^viewer/)");
  std::vector<Include> found;
  for (const char* folder : {"src", "render", "cli", "tests", "bench", "fuzz"}) {
    const auto f = forbidden_includes(folder, viewer);
    found.insert(found.end(), f.begin(), f.end());
  }
  INFO(describe(found));
  REQUIRE(found.empty());
}

TEST_CASE("The dependency check sees a forbidden include when there is one", "[dependencies]") {
  // Guards the check itself: this very file names GL headers in its regexes but includes none, so scan
  // tests/ for the include the first test would reject.
  const auto found = forbidden_includes("tests", std::regex(R"(^catch2/catch\.hpp$)"));
  REQUIRE_FALSE(found.empty());
}
