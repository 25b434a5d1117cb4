// Greyscale shading on hand-made buffers: the threshold and shade maximum against a light ramp, zero far from
// the label, the padding just outside it, and the layer it becomes.
#include "npr/shading.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "npr/silhouette.h"

namespace {

using siv::GBuffers;
using siv::Image;
using siv::LightMap;
using Vec2 = Eigen::Vector2d;

GBuffers empty_buffers(int w, int h) { return siv::make_empty_gbuffers(w, h); }

// A smooth disc of `label` (coverage 0.5 on the circle, linear over 3 px).
void paint_disc(GBuffers& g, Vec2 c, double r, std::uint8_t label) {
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const double cov = std::clamp(0.5 + (r - (Vec2{x + 0.5, y + 0.5} - c).norm()) / 3.0, 0.0, 1.0);
      g.coverage(x, y) = std::max(g.coverage(x, y), static_cast<float>(cov));
      if (cov >= 0.5) g.label(x, y) = label;
    }
}

// Light rising left to right across the hits: blurred I = x / (w - 1); the raw map is a decoy.
LightMap ramp_light(const GBuffers& g) {
  LightMap m{Image<float>(g.width(), g.height(), 0.0f), Image<float>(g.width(), g.height(), 0.0f)};
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g.is_hit(x, y)) {
        m.raw(x, y) = 0.5f;
        m.blurred(x, y) = static_cast<float>(x) / static_cast<float>(g.width() - 1);
      }
  return m;
}

// Chebyshev distance (px) from (x, y) to the nearest pixel of `label`, brute force.
int distance_to_label(const GBuffers& g, int x, int y, std::uint8_t label) {
  int best = std::numeric_limits<int>::max();
  for (int v = 0; v < g.height(); ++v)
    for (int u = 0; u < g.width(); ++u)
      if (g.label(u, v) == label) best = std::min(best, std::max(std::abs(u - x), std::abs(v - y)));
  return best;
}

}  // namespace

TEST_CASE("Shading is the reversed blurred light, thresholded and scaled", "[shading]") {
  GBuffers g = empty_buffers(41, 30);
  paint_disc(g, {20.5, 15.0}, 13.0, 1);
  const LightMap light = ramp_light(g);
  struct Case {
    double threshold, maximum;
  };
  for (const Case k : {Case{0, 1}, Case{0.4, 1}, Case{0, 0.5}, Case{0.7, 0.8}}) {
    INFO("threshold " << k.threshold << ", shade maximum " << k.maximum);
    const Image<float> ink = siv::shading_image(g, light, 1, {k.threshold}, {k.maximum});
    int n = 0;
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x) {
        if (g.label(x, y) != 1) continue;
        ++n;
        const double i = x / 40.0;
        const double expected = k.maximum * std::clamp((1 - i - k.threshold) / (1 - k.threshold), 0.0, 1.0);
        CHECK(ink(x, y) == Approx(expected).margin(1e-6));
        CHECK(ink(x, y) <= k.maximum + 1e-7);
        // Lit beyond 1 - threshold: the paper shows.
        if (i >= 1 - k.threshold) CHECK(ink(x, y) == 0.0f);
      }
    CHECK(n > 400);
  }
  // The darkest pixel of the disc (its left end, I near 0) reaches the shade maximum.
  const Image<float> ink = siv::shading_image(g, light, 1, {0.0}, {0.6});
  CHECK(ink(8, 15) == Approx(0.6 * (1 - 8 / 40.0)).margin(1e-6));
}

TEST_CASE("Shading is carried three pixels out of the label and is zero beyond", "[shading]") {
  GBuffers g = empty_buffers(48, 40);
  paint_disc(g, {16.3, 20.1}, 9.0, 1);
  paint_disc(g, {35.0, 20.0}, 8.0, 2);  // a neighbour of another label: its pixels are outside label 1
  const LightMap light = ramp_light(g);
  const Image<float> ink = siv::shading_image(g, light, 1, {0.0}, {1.0});
  int padded = 0;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      if (g.label(x, y) == 1) continue;
      const int d = distance_to_label(g, x, y, 1);
      INFO("pixel (" << x << ", " << y << "), " << d << " px from the label");
      if (d > 3) {
        CHECK(ink(x, y) == 0.0f);
      } else {
        ++padded;
        // Between the ink of the label pixels within d px: a carried value, not paper and not made up.
        double lo = 1, hi = 0;
        for (int v = y - d; v <= y + d; ++v)
          for (int u = x - d; u <= x + d; ++u)
            if (g.label.contains(u, v) && g.label(u, v) == 1) {
              lo = std::min(lo, 1 - u / 47.0);
              hi = std::max(hi, 1 - u / 47.0);
            }
        CHECK(ink(x, y) >= lo - 1e-6);
        CHECK(ink(x, y) <= hi + 1e-6);
        CHECK(ink(x, y) > 0.3f);  // the disc spans I 0.15..0.54: its ink is >= 0.46
      }
    }
  CHECK(padded > 100);

  // A constant ink is carried exactly.
  LightMap flat{Image<float>(48, 40, 0.0f), Image<float>(48, 40, 0.25f)};
  const Image<float> c = siv::shading_image(g, flat, 1, {0.0}, {1.0});
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const int d = distance_to_label(g, x, y, 1);
      CHECK(c(x, y) == (d <= 3 ? 0.75f : 0.0f));
    }
}

TEST_CASE("The shading layer is a smooth G-buffer-sized raster clipped by the label's outline", "[shading]") {
  GBuffers g = empty_buffers(50, 36);
  paint_disc(g, {24.6, 17.9}, 12.2, 3);
  const LightMap light = ramp_light(g);
  const siv::Layer layer = siv::shading_layer(g, light, 3, {0.2}, {0.9}, "bone/shading");
  CHECK(layer.name == "bone/shading");
  CHECK(layer.strokes.empty());
  CHECK(layer.dots.empty());
  REQUIRE(layer.raster);
  const siv::Raster& r = *layer.raster;
  CHECK(r.width == 50);
  CHECK(r.height == 36);
  CHECK(r.image_from_raster == siv::Affine2{});
  CHECK(r.filter == siv::RasterFilter::Smooth);
  REQUIRE(std::holds_alternative<std::vector<float>>(r.shade));
  const Image<float> ink = siv::shading_image(g, light, 3, {0.2}, {0.9});
  for (int y = 0; y < 36; ++y)
    for (int x = 0; x < 50; ++x) CHECK(r.at(x, y) == Approx(ink(x, y)).margin(0));
  REQUIRE(r.clip);
  CHECK(*r.clip == siv::label_region_clip(g, 3));
  CHECK(r.clip->subpaths.size() == 1);
  siv::Drawing d;
  d.layers.push_back(layer);
  CHECK_NOTHROW(siv::validate(d));

  // No pixel of the label: a layer without a raster.
  const siv::Layer none = siv::shading_layer(g, light, 4, {0.2}, {0.9}, "none/shading");
  CHECK(none.name == "none/shading");
  CHECK_FALSE(none.raster);
  CHECK(siv::shading_image(g, light, 4, {0.2}, {0.9}) == Image<float>(50, 36, 0.0f));
}

TEST_CASE("Shading refuses bad parameters and mismatched light maps", "[shading]") {
  GBuffers g = empty_buffers(10, 10);
  paint_disc(g, {5, 5}, 3, 1);
  const LightMap light = ramp_light(g);
  CHECK_THROWS_AS(siv::shading_image(g, light, 1, {1.0}, {1.0}), siv::InputError);
  CHECK_THROWS_AS(siv::shading_image(g, light, 1, {-0.1}, {1.0}), siv::InputError);
  CHECK_THROWS_AS(siv::shading_image(g, light, 1, {0.0}, {1.5}), siv::InputError);
  CHECK_THROWS_AS(siv::shading_image(g, light, 1, {std::nan("")}, {1.0}), siv::InputError);
  const LightMap small{Image<float>(9, 10, 0.0f), Image<float>(9, 10, 0.0f)};
  CHECK_THROWS_AS(siv::shading_image(g, small, 1, {0.0}, {1.0}), siv::Error);
  CHECK_THROWS_AS(siv::shading_image(g, light, 0, {0.0}, {1.0}), siv::Error);
  try {
    siv::check_shading_params(siv::ShadingLabelParams{2.0}, "style.json", "labels.2.shading");
    FAIL("no throw");
  } catch (const siv::InputError& e) {
    CHECK(e.field() == "labels.2.shading.threshold");
  }
}
