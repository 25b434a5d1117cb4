// What the viewer's end-to-end tests share: a scratch folder per test, running a command with its output
// captured, running siv-viewer on a script, and a phantom volume on disk.
#pragma once

#include <filesystem>
#include <string>

namespace siv::test {

struct Run {
  int status = -1;  // the exit status; -1 if it did not exit normally
  std::string out, err;
};

// An empty folder for one test under the build's scratch folder (removed and made again).
std::filesystem::path scratch(const std::string& name);
std::string quoted(const std::filesystem::path& p);  // for the shell
// Runs the shell command with stdout and stderr captured in `dir`.
Run run(const std::string& command, const std::filesystem::path& dir);
// siv-viewer --script (the script written to dir/script.txt) with extra arguments.
Run viewer(const std::filesystem::path& dir, const std::string& script, const std::string& args = "");
// A ball of radius 20 mm on anisotropic voxels (1 x 1 x 2 mm), centre voxel (32, 32, 16) at world 0, as dir/ball.nrrd.
std::filesystem::path write_ball(const std::filesystem::path& dir);

}  // namespace siv::test
