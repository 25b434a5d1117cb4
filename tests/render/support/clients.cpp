// Running the real clients from the backend tests.
#include "support/clients.h"

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace siv::test {

std::string quote(const std::filesystem::path& p) {
  std::string q = "'";
  for (char c : p.string()) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

CommandResult run_command(const std::string& command) {
  CommandResult r;
  std::FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run: " + command);
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

void require_tool(const std::string& tool) {
  if (run_command("command -v " + tool).exit_code != 0)
    throw std::runtime_error(tool + " is not installed: the backend tests need it (tools/setup.sh installs it)");
}

std::string client_versions() {
  std::string out;
  out += run_command("pdftoppm -v 2>&1 | head -n 1").output;
  out += run_command("rsvg-convert --version").output;
  out += "ghostscript " + run_command("gs --version").output;
  out += run_command("qpdf --version | head -n 1").output;
  return out;
}

std::filesystem::path render_scratch(const std::string& name) {
  std::string clean = name;
  for (char& c : clean)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  const auto dir = std::filesystem::path(SIV_RENDER_SCRATCH) / clean;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::vector<std::string> list_dir_names(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

void run_or_throw(const std::string& tool, const std::string& command) {
  require_tool(tool);
  const CommandResult r = run_command(command);
  if (r.exit_code != 0) throw std::runtime_error(command + " failed (" + std::to_string(r.exit_code) + "): " + r.output);
}

}  // namespace

GreyImage rasterise_pdf(const std::filesystem::path& pdf, double dpi, int width, int height) {
  const auto out = pdf.parent_path() / (pdf.stem().string() + "_pdftoppm");
  run_or_throw("pdftoppm", "pdftoppm -png -singlefile -r " + std::to_string(std::lround(dpi)) + " -scale-to-x " +
                               std::to_string(width) + " -scale-to-y " + std::to_string(height) + " " + quote(pdf) +
                               " " + quote(out));
  return read_png(out.string() + ".png");
}

GreyImage rasterise_svg(const std::filesystem::path& svg, int width, int height) {
  const auto out = svg.parent_path() / (svg.stem().string() + "_rsvg.png");
  run_or_throw("rsvg-convert", "rsvg-convert -w " + std::to_string(width) + " -h " + std::to_string(height) +
                                   " -o " + quote(out) + " " + quote(svg));
  return read_png(out);
}

GreyImage rasterise_ps(const std::filesystem::path& ps, double dpi, bool eps, double page_w_pt, double page_h_pt) {
  // gs's own antialiasing is 4-bit and thickens thin lines (any-part-of-pixel fills); rasterise at 4x without
  // it and average 4 x 4 blocks, so the comparison measures geometry rather than gs's antialiasing.
  const auto out = ps.parent_path() / (ps.stem().string() + (eps ? "_eps_gs.png" : "_ps_gs.png"));
  const auto big = ps.parent_path() / (ps.stem().string() + (eps ? "_eps_gs4x.png" : "_ps_gs4x.png"));
  const bool on_page = eps && page_w_pt > 0 && page_h_pt > 0;
  const std::string media = on_page ? "-dDEVICEWIDTHPOINTS=" + std::to_string(page_w_pt) +
                                          " -dDEVICEHEIGHTPOINTS=" + std::to_string(page_h_pt) + " -dFIXEDMEDIA "
                                    : std::string(eps ? "-dEPSCrop " : "");
  run_or_throw("gs", std::string("gs -q -dSAFER -dBATCH -dNOPAUSE -sDEVICE=pnggray ") + media +
                         "-r" + std::to_string(std::lround(4 * dpi)) + " -sOutputFile=" + quote(big) + " " + quote(ps));
  const GreyImage hi = read_png(big);
  GreyImage lo{hi.width / 4, hi.height / 4, {}};
  lo.v.resize(static_cast<std::size_t>(lo.width) * static_cast<std::size_t>(lo.height));
  for (int y = 0; y < lo.height; ++y)
    for (int x = 0; x < lo.width; ++x) {
      int sum = 0;
      for (int dy = 0; dy < 4; ++dy)
        for (int dx = 0; dx < 4; ++dx) sum += hi.at(4 * x + dx, 4 * y + dy);
      lo.v[static_cast<std::size_t>(y) * static_cast<std::size_t>(lo.width) + static_cast<std::size_t>(x)] =
          static_cast<std::uint8_t>((sum + 8) / 16);
    }
  write_png(out, lo);
  std::filesystem::remove(big);
  return lo;
}

}  // namespace siv::test
