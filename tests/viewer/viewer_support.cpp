#include "viewer_support.h"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>

#include "io/file_io.h"
#include "io/volume_io.h"
#include "phantom/phantoms.h"

namespace siv::test {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::path(SIV_VIEWER_SCRATCH) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

Run run(const std::string& command, const std::filesystem::path& dir) {
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  const int rc = std::system((command + " >" + quoted(out) + " 2>" + quoted(err)).c_str());
  Run r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = read_text_file(out);
  r.err = read_text_file(err);
  return r;
}

Run viewer(const std::filesystem::path& dir, const std::string& script, const std::string& args) {
  const auto file = dir / "script.txt";
  std::ofstream(file) << script;
  return run(std::string(SIV_VIEWER_BINARY) + " --script " + quoted(file) + " " + args, dir);
}

std::filesystem::path write_ball(const std::filesystem::path& dir) {
  PhantomParams p;
  p.size = {65, 65, 33};
  p.spacing_mm = Eigen::Vector3d(1, 1, 2);
  const auto path = dir / "ball.nrrd";
  write_volume(make_phantom(Sphere{Eigen::Vector3d::Zero(), 20}, p), path);
  return path;
}

}  // namespace siv::test
