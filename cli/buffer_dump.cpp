#include "buffer_dump.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>

#include "cli_files.h"
#include "core/error.h"
#include "io/file_io.h"
#include "io/output_transaction.h"
#include "render/png_encode.h"

namespace siv::cli {
namespace {

constexpr double kDumpDpi = 96;

// A 3 x 5 pixel font for the legend's digits, one row per string, '#' = ink.
constexpr std::array<std::array<const char*, 5>, 10> kDigits{{
    {"###", "#.#", "#.#", "#.#", "###"}, {".#.", "##.", ".#.", ".#.", "###"}, {"###", "..#", "###", "#..", "###"},
    {"###", "..#", "###", "..#", "###"}, {"#.#", "#.#", "###", "..#", "..#"}, {"###", "#..", "###", "..#", "###"},
    {"###", "#..", "###", "#.#", "###"}, {"###", "..#", ".#.", ".#.", ".#."}, {"###", "#.#", "###", "#.#", "###"},
    {"###", "#.#", "###", "..#", "###"},
}};

struct Rgb {
  int width = 0, height = 0;
  std::vector<std::uint8_t> bytes;  // 3 per pixel
  Rgb(int w, int h) : width(w), height(h), bytes(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, 0) {}
  void set(int x, int y, std::array<std::uint8_t, 3> c) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
    bytes[i] = c[0], bytes[i + 1] = c[1], bytes[i + 2] = c[2];
  }
};

std::uint8_t byte_of(double v01) { return static_cast<std::uint8_t>(std::lround(255 * std::clamp(v01, 0.0, 1.0))); }

std::string file_name_of(const std::string& layer) {
  std::string s;
  for (char c : layer) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.') ? c : '_';
  return s + ".png";
}

std::vector<std::byte> grey_png(const Image<float>& image, bool invert) {
  std::vector<std::uint8_t> g(image.pixels().size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double v = image.pixels()[i];
    g[i] = byte_of(invert ? 1 - v : v);
  }
  return render::encode_grey_png(g, image.width(), image.height(), image.width(), kDumpDpi);
}

// Depth: near white, far dark grey (between the 1st and 99th percentiles of the hits, so a few far hits
// through an opening do not flatten the rest), no hit black.
std::vector<std::byte> depth_png(const GBuffers& g) {
  std::vector<float> depths;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g.is_hit(x, y)) depths.push_back(g.depth_mm(x, y));
  double lo = 0, hi = 1;
  if (!depths.empty()) {
    const auto at = [&](double q) {
      auto it = depths.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(depths.size() - 1));
      std::nth_element(depths.begin(), it, depths.end());
      return static_cast<double>(*it);
    };
    lo = at(0.01);
    hi = at(0.99);
  }
  Image<float> img(g.width(), g.height(), 0.0f);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g.is_hit(x, y))
        img(x, y) = static_cast<float>(1 - 0.85 * std::clamp((g.depth_mm(x, y) - lo) / std::max(hi - lo, 1e-9), 0.0, 1.0));
  return grey_png(img, false);
}

// Normals in camera space as colours: red = right, green = up, blue = toward the viewer.
std::vector<std::byte> normal_png(const GBuffers& g, const Camera& camera) {
  const Eigen::Matrix3d camera_from_world = camera.world_from_camera.toRotationMatrix().transpose();
  Rgb img(g.width(), g.height());
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      if (!g.is_hit(x, y)) continue;
      const Eigen::Vector3d n = camera_from_world * g.normal(x, y).cast<double>();
      img.set(x, y, {byte_of(0.5 + 0.5 * n.x()), byte_of(0.5 - 0.5 * n.y()), byte_of(0.5 - 0.5 * n.z())});
    }
  return render::encode_rgb_png(img.bytes, img.width, img.height, img.width * 3, kDumpDpi);
}

// The label map with a legend strip below: a swatch and the number of every label present.
std::vector<std::byte> label_png(const GBuffers& g) {
  std::set<int> present;
  for (std::uint8_t l : g.label.pixels())
    if (l) present.insert(l);
  const int scale = std::max(2, g.width() / 256);
  const int strip = 9 * scale;
  Rgb img(g.width(), g.height() + strip);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g.is_hit(x, y)) img.set(x, y, label_colour(g.label(x, y)));
  int pen = 2 * scale;
  for (int label : present) {
    const int top = g.height() + 2 * scale;
    for (int dy = 0; dy < 5 * scale; ++dy)
      for (int dx = 0; dx < 5 * scale; ++dx) img.set(pen + dx, top + dy, label_colour(label));
    pen += 7 * scale;
    for (char c : std::to_string(label)) {
      const auto& glyph = kDigits[static_cast<std::size_t>(c - '0')];
      for (int row = 0; row < 5; ++row)
        for (int col = 0; col < 3; ++col)
          if (glyph[static_cast<std::size_t>(row)][col] == '#')
            for (int dy = 0; dy < scale; ++dy)
              for (int dx = 0; dx < scale; ++dx) img.set(pen + col * scale + dx, top + row * scale + dy, {255, 255, 255});
      pen += 4 * scale;
    }
    pen += 4 * scale;
  }
  return render::encode_rgb_png(img.bytes, img.width, img.height, img.width * 3, kDumpDpi);
}

}  // namespace

std::array<std::uint8_t, 3> label_colour(int label) {
  // Paul Tol's "bright" scheme, cycled.
  static constexpr std::array<std::array<std::uint8_t, 3>, 7> kPalette{{
      {68, 119, 170}, {238, 102, 119}, {34, 136, 51}, {204, 187, 68}, {102, 204, 238}, {170, 51, 119}, {187, 187, 187}}};
  return kPalette[static_cast<std::size_t>(std::max(label - 1, 0) % 7)];
}

void check_dump_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw InputError(dir, "--dump-buffers", "is a file; name a folder for the intermediate images");
  // The folder's files are declared when they are staged; here only whether they could be created.
  check_can_create(dir / "depth.png", "--dump-buffers");
}

void dump_buffers(const Illustration& ill, const std::filesystem::path& dir) {
  std::vector<std::pair<std::string, std::vector<std::byte>>> files;
  files.emplace_back("depth.png", depth_png(ill.gbuffers));
  files.emplace_back("normal.png", normal_png(ill.gbuffers, ill.camera));
  files.emplace_back("labels.png", label_png(ill.gbuffers));
  files.emplace_back("coverage.png", grey_png(ill.gbuffers.coverage, false));
  files.emplace_back("light.png", grey_png(ill.light.raw, false));
  files.emplace_back("light_blurred.png", grey_png(ill.light.blurred, false));
  if (!ill.light.ao.pixels().empty()) files.emplace_back("ao.png", grey_png(ill.light.ao, false));
  if (!ill.gbuffers.cut.empty()) {  // where the volume's border cuts a drawn segment: grey near it, white on its face
    Image<float> cut(ill.gbuffers.width(), ill.gbuffers.height(), 0.0f);
    for (int y = 0; y < cut.height(); ++y)
      for (int x = 0; x < cut.width(); ++x)
        cut(x, y) = ill.gbuffers.cut(x, y) == kCutFace ? 1.0f : ill.gbuffers.cut(x, y) == kCutNear ? 0.5f : 0.0f;
    files.emplace_back("cut.png", grey_png(cut, false));
  }
  for (const TechniqueImage& t : ill.techniques) files.emplace_back(file_name_of(t.name), grey_png(t.ink, true));
  const int w = ill.gbuffers.width(), h = ill.gbuffers.height();
  const OutlineEdges& e = ill.edges;
  if (!e.depth_gradient.empty() || !e.normal_gradient.empty() || !e.silhouettes.empty()) {
    // The edges as the thesis's outline dialog shows them: black lines on white.
    std::vector<EdgeChain> combined = e.silhouettes;
    combined.insert(combined.end(), e.depth.begin(), e.depth.end());
    combined.insert(combined.end(), e.normal.begin(), e.normal.end());
    files.emplace_back("edges_silhouette.png", grey_png(draw_chains(e.silhouettes, w, h), true));
    files.emplace_back("edges_depth.png", grey_png(draw_chains(e.depth_raw, w, h), true));
    files.emplace_back("edges_normal.png", grey_png(draw_chains(e.normal_raw, w, h), true));
    files.emplace_back("edges_combined.png", grey_png(draw_chains(combined, w, h), true));
  }

  for (const auto& [name, bytes] : files) write_file_atomic(dir / name, bytes);
}

}  // namespace siv::cli
