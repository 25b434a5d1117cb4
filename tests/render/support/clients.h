// The real clients that judge our files: pdftoppm (poppler), rsvg-convert (librsvg), Ghostscript and qpdf.
// A missing client is a test failure, never a skip.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "support/raster_compare.h"

namespace siv::test {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs a shell command line, capturing its output.
CommandResult run_command(const std::string& command);

// Throws std::runtime_error naming the tool when it is not on PATH.
void require_tool(const std::string& tool);

// The clients' version lines, for the golden README.
std::string client_versions();

// A fresh scratch folder of the backend tests (under the build folder).
std::filesystem::path render_scratch(const std::string& name);

// Rasterises a vector file into an 8-bit grey picture of exactly width x height px at `dpi`
// (PDF: pdftoppm; SVG: rsvg-convert; PS/EPS: gs at 4x without antialiasing, averaged over 4 x 4 blocks). Throws if the client fails.
GreyImage rasterise_pdf(const std::filesystem::path& pdf, double dpi, int width, int height);
GreyImage rasterise_svg(const std::filesystem::path& svg, int width, int height);
// An EPS is cropped to its %%BoundingBox, unless a page (pt) is given: then it is drawn on that page, where
// its coordinates put it (SIV's EPS of black on white is cropped to the ink).
GreyImage rasterise_ps(const std::filesystem::path& ps, double dpi, bool eps, double page_w_pt = 0,
                       double page_h_pt = 0);

// The names of the files in `dir`, sorted.
std::vector<std::string> list_dir_names(const std::filesystem::path& dir);

// Shell-quoted path.
std::string quote(const std::filesystem::path& p);

}  // namespace siv::test
