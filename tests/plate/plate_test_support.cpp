#include "plate_test_support.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/array3.h"

namespace siv::test {

std::pair<Volume, Segmentation> three_segment_phantom() {
  const Size3 n{64, 64, 64};
  Volume v;
  v.origin_mm = Eigen::Vector3d::Constant(-31.5);
  v.unit = "HU";
  v.voxels = Array3<std::int16_t>(n, -1000);
  Segmentation seg = make_segmentation(v);
  const std::uint16_t block = add_segment(seg, "block", std::nullopt, 1);
  const std::uint16_t ball = add_segment(seg, "ball", std::nullopt, 2);
  const std::uint16_t rod = add_segment(seg, "rod", std::nullopt, 3);
  auto& voxels = std::get<Array3<std::int16_t>>(v.voxels);
  for (std::int64_t z = 0; z < n.z; ++z)
    for (std::int64_t y = 0; y < n.y; ++y)
      for (std::int64_t x = 0; x < n.x; ++x) {
        const Eigen::Vector3d p = v.origin_mm + Eigen::Vector3d(double(x), double(y), double(z));
        std::uint16_t id = 0;
        if (p.x() > kBlockLo[0] && p.x() < kBlockHi[0] && p.y() > kBlockLo[1] && p.y() < kBlockHi[1] &&
            p.z() > kBlockLo[2] && p.z() < kBlockHi[2])
          id = block;
        else if ((p - Eigen::Vector3d(14, 14, -18)).norm() < 7)
          id = ball;
        else if (p.x() > 8 && p.x() < 14 && p.y() > -14 && p.y() < -6 && p.z() > 16 && p.z() < 28)
          id = rod;
        seg.labels(x, y, z) = id;
        if (id) voxels(x, y, z) = 1000;
      }
  return {std::move(v), std::move(seg)};
}

Style plate_test_style(int size_px) {
  Style s;
  s.page = {60, 60, 0, 150};
  s.gbuffer.size_px = size_px;
  s.default_label = LabelStyle{};
  s.default_label->shading = ShadingLabelParams{0.05};
  s.shading.shade_maximum = 0.8;
  return s;
}

PlatePanel ellipse_panel(double w, double h, double cx, double cy, double rx, double ry,
                         std::vector<PlateLabel> labels) {
  PlatePanel p;
  p.drawing.width_mm = w;
  p.drawing.height_mm = h;
  Layer layer;
  layer.name = "shape/outline";
  Stroke s;
  for (int i = 0; i <= 48; ++i) {
    const double t = 2 * 3.14159265358979323846 * i / 48;
    s.nodes.push_back({Eigen::Vector2d(cx + rx * std::cos(t), cy + ry * std::sin(t)), 0.8, 1});
  }
  layer.strokes.push_back(std::move(s));
  p.drawing.layers.push_back(std::move(layer));
  p.labels = std::move(labels);
  return p;
}

ClientResult run_client(const std::string& command) {
  ClientResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run: " + command);
  std::array<char, 4096> buffer{};
  std::size_t got = 0;
  while ((got = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.output.append(buffer.data(), got);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::filesystem::path plate_scratch(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(SIV_PLATE_SCRATCH) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace siv::test
