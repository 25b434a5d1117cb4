// The shading layer of an analytic disc magnified 8x through Cairo's PNG and through pdftoppm and
// rsvg-convert: just inside the clip edge the wash is as dark as the interior (the padding keeps bilinear
// resampling from pulling paper in), just outside it is paper.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "npr/shading.h"
#include "render/render.h"
#include "support/clients.h"
#include "support/raster_compare.h"

namespace {

using Vec2 = Eigen::Vector2d;

constexpr int kSize = 64;     // G-buffer px
constexpr int kZoom = 8;      // PNG px per G-buffer px
constexpr double kDpi = 300;  // PNG resolution
const Vec2 kCentre{32.3, 31.7};
constexpr double kRadius = 22.4;  // G-buffer px
constexpr double kInk = 0.6;      // 1 - the light on the disc

siv::GBuffers disc_buffers() {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  siv::GBuffers g;
  g.depth_mm = siv::Image<float>(kSize, kSize, inf);
  g.normal = siv::Image<Eigen::Vector3f>(kSize, kSize, Eigen::Vector3f::Zero());
  g.world_mm = siv::Image<Eigen::Vector3f>(kSize, kSize, Eigen::Vector3f::Constant(nan));
  g.label = siv::Image<std::uint8_t>(kSize, kSize, 0);
  g.segment = siv::Image<std::uint16_t>(kSize, kSize, 0);
  g.value = siv::Image<float>(kSize, kSize, nan);
  g.coverage = siv::Image<float>(kSize, kSize, 0.0f);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const double r = (Vec2{x + 0.5, y + 0.5} - kCentre).norm();
      const double cov = std::clamp(0.5 + (kRadius - r) / 3.0, 0.0, 1.0);
      g.coverage(x, y) = static_cast<float>(cov);
      if (cov >= 0.5) {
        g.label(x, y) = 1;
        g.segment(x, y) = 1;
      }
    }
  return g;
}

siv::Drawing drawing_of(const siv::Layer& layer) {
  siv::Drawing d;
  const double mm_per_px = kZoom * 25.4 / kDpi;
  d.width_mm = d.height_mm = kSize * mm_per_px;
  d.page_from_image = siv::Affine2::scale(mm_per_px, mm_per_px);
  d.layers.push_back(layer);
  return d;
}

// Constant light 1 - kInk on the disc, or (ramp) light rising left to right, I = x / (kSize - 1).
siv::Layer disc_layer(bool ramp = false, double threshold = 0) {
  const siv::GBuffers g = disc_buffers();
  siv::LightMap light{siv::Image<float>(kSize, kSize, 0.0f), siv::Image<float>(kSize, kSize, 0.0f)};
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (g.is_hit(x, y)) light.blurred(x, y) = static_cast<float>(ramp ? x / (kSize - 1.0) : 1 - kInk);
  return siv::shading_layer(g, light, 1, {threshold}, {1.0}, "disc/shading");
}

struct EdgeStats {
  double interior = 0;        // mean grey more than 4 G-buffer px inside the circle
  int inside_worst = 0;       // max |grey - interior| between 1.5 PNG px and 1 G-buffer px inside
  int outside_darkest = 255;  // min grey more than 1.5 PNG px outside
  int inside_count = 0, outside_count = 0;
};

EdgeStats edge_stats(const siv::test::GreyImage& img) {
  EdgeStats s;
  double sum = 0;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const double d = kRadius - (Vec2{(x + 0.5) / kZoom, (y + 0.5) / kZoom} - kCentre).norm();
      if (d > 4) {
        sum += img.at(x, y);
        ++n;
      }
    }
  s.interior = sum / n;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const double d = kRadius - (Vec2{(x + 0.5) / kZoom, (y + 0.5) / kZoom} - kCentre).norm();
      if (d > 1.5 / kZoom && d < 1.0) {
        s.inside_worst =
            std::max(s.inside_worst, static_cast<int>(std::lround(std::abs(img.at(x, y) - s.interior))));
        ++s.inside_count;
      } else if (d < -1.5 / kZoom) {
        s.outside_darkest = std::min(s.outside_darkest, static_cast<int>(img.at(x, y)));
        ++s.outside_count;
      }
    }
  return s;
}

std::string to_string(const EdgeStats& s) {
  return "interior " + std::to_string(s.interior) + ", worst just inside " + std::to_string(s.inside_worst) +
         " off (" + std::to_string(s.inside_count) + " px), darkest just outside " +
         std::to_string(s.outside_darkest) + " (" + std::to_string(s.outside_count) + " px)";
}

}  // namespace

TEST_CASE("A shaded disc magnified 8x has no light rim inside its clip and paper outside",
          "[render][shading]") {
  const siv::Drawing d = drawing_of(disc_layer());
  siv::render::RenderOptions options;
  options.png_dpi = kDpi;
  const int px = kSize * kZoom;

  SECTION("Cairo's PNG") {
    const auto dir = siv::test::render_scratch("shading_disc_png");
    siv::render::write_drawing(d, dir / "disc.png", options);
    const auto img = siv::test::read_png(dir / "disc.png");
    REQUIRE(img.width == px);
    REQUIRE(img.height == px);
    const EdgeStats s = edge_stats(img);
    INFO(to_string(s));
    CHECK(s.interior == Approx(255 * (1 - kInk)).margin(1.0));
    CHECK(s.inside_worst <= 1);
    CHECK(s.outside_darkest >= 254);
  }
  SECTION("pdftoppm of the PDF") {
    const auto dir = siv::test::render_scratch("shading_disc_pdf");
    siv::render::write_drawing(d, dir / "disc.pdf", options);
    const auto img = siv::test::rasterise_pdf(dir / "disc.pdf", kDpi, px, px);
    siv::test::write_png(dir / "disc_pdftoppm_grey.png", img);
    const EdgeStats s = edge_stats(img);
    INFO(to_string(s));
    CHECK(s.interior == Approx(255 * (1 - kInk)).margin(2.0));
    CHECK(s.inside_worst <= 3);
    CHECK(s.outside_darkest >= 252);
  }
  SECTION("rsvg-convert of the SVG") {
    const auto dir = siv::test::render_scratch("shading_disc_svg");
    siv::render::write_drawing(d, dir / "disc.svg", options);
    const auto img = siv::test::rasterise_svg(dir / "disc.svg", px, px);
    siv::test::write_png(dir / "disc_rsvg_grey.png", img);
    const EdgeStats s = edge_stats(img);
    INFO(to_string(s));
    CHECK(s.interior == Approx(255 * (1 - kInk)).margin(2.0));
    CHECK(s.inside_worst <= 3);
    CHECK(s.outside_darkest >= 252);
  }
}

TEST_CASE("Without the padding the same disc shows a light rim: the check above can fail",
          "[render][shading]") {
  const auto dir = siv::test::render_scratch("shading_disc_unpadded");
  siv::Layer layer = disc_layer();
  const siv::GBuffers g = disc_buffers();
  auto& shade = std::get<std::vector<float>>(layer.raster->shade);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (!g.is_hit(x, y)) shade[static_cast<std::size_t>(y) * kSize + static_cast<std::size_t>(x)] = 0;
  siv::render::RenderOptions options;
  options.png_dpi = kDpi;
  siv::render::write_drawing(drawing_of(layer), dir / "disc_unpadded.png", options);
  const EdgeStats s = edge_stats(siv::test::read_png(dir / "disc_unpadded.png"));
  INFO(to_string(s));
  CHECK(s.inside_worst > 30);
  CHECK(s.outside_darkest >= 254);
}

TEST_CASE("A ramp-shaded disc stays continuous up to its clip edge", "[render][shading]") {
  const auto dir = siv::test::render_scratch("shading_disc_ramp");
  const double threshold = 0.2;
  const siv::Drawing d = drawing_of(disc_layer(true, threshold));
  siv::render::RenderOptions options;
  options.png_dpi = kDpi;
  siv::render::write_drawing(d, dir / "ramp.png", options);
  siv::render::write_drawing(d, dir / "ramp.pdf", options);
  siv::render::write_drawing(d, dir / "ramp.svg", options);
  const auto img = siv::test::read_png(dir / "ramp.png");
  // Each pixel just inside the edge against the pixel 1.5 G-buffer px further in along the radius: the ink
  // changes by at most its slope, 255 / ((1 - threshold) (kSize - 1)) grey per px, over that step.
  const double step = 1.5, allowed = step * 255 / ((1 - threshold) * (kSize - 1)) + 2;
  double worst = 0;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Vec2 p{(x + 0.5) / kZoom, (y + 0.5) / kZoom};
      const double d_in = kRadius - (p - kCentre).norm();
      if (d_in <= 1.5 / kZoom || d_in >= 1.0) continue;
      const Vec2 q = p - step * (p - kCentre).normalized();
      const int qx = static_cast<int>(std::floor(q.x() * kZoom)),
                qy = static_cast<int>(std::floor(q.y() * kZoom));
      worst = std::max(worst, std::abs(static_cast<double>(img.at(x, y)) - img.at(qx, qy)));
      ++n;
    }
  INFO("worst jump toward the edge " << worst << " grey over " << n << " px, allowed " << allowed);
  CHECK(n > 5000);
  CHECK(worst <= allowed);
}
