// Stippling on hand-made buffers: dot density follows a tone ramp and the page, not the G-buffer resolution;
// relaxation makes the dots blue noise (few close pairs) without changing their number; the same seed gives
// the same dots; every dot lies inside its region; radius from tone; bad parameters name the field.
#include "npr/stipple.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "npr/silhouette.h"
#include "support/test_gbuffers.h"

using siv::test::flat_gbuffers;
using siv::test::ramp_light;
using siv::test::constant_light;

namespace {

using siv::GBuffers;
using siv::Image;
using siv::Layer;
using siv::LightMap;
using siv::StippleParams;
using V2 = Eigen::Vector2d;
using V3f = Eigen::Vector3f;

siv::Camera camera_of(int w, int h) {
  siv::Camera c;
  c.width_px = w;
  c.height_px = h;
  return c;
}

void paint_disc(GBuffers& g, V2 c, double r, std::uint8_t label) {
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const double cov = std::clamp(0.5 + (r - (V2{x + 0.5, y + 0.5} - c).norm()) / 3.0, 0.0, 1.0);
      if (cov >= 0.5) siv::test::set_flat_hit(g, x, y, label, static_cast<float>(cov));
      else g.coverage(x, y) = std::max(g.coverage(x, y), static_cast<float>(cov));
    }
}

int count_in(const Layer& l, double x0, double x1, double y0, double y1) {
  int n = 0;
  for (const siv::Dot& d : l.dots)
    if (d.centre.x() >= x0 && d.centre.x() < x1 && d.centre.y() >= y0 && d.centre.y() < y1) ++n;
  return n;
}

bool inside(const siv::ClipPath& clip, const V2& p) {
  bool in = false;
  for (const siv::ClipSubpath& s : clip.subpaths)
    for (std::size_t i = 0, n = s.points.size(); i < n; ++i) {
      const V2 a = s.points[i], b = s.points[(i + 1) % n];
      if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
        in = !in;
    }
  return in;
}

// The fraction of dots in the window whose nearest neighbour is nearer than `distance` (brute force).
double close_fraction(const Layer& l, double distance, double x0, double x1, double y0, double y1) {
  int n = 0, close = 0;
  for (const siv::Dot& a : l.dots) {
    if (a.centre.x() < x0 || a.centre.x() >= x1 || a.centre.y() < y0 || a.centre.y() >= y1) continue;
    ++n;
    for (const siv::Dot& b : l.dots)
      if (&a != &b && (a.centre - b.centre).norm() < distance) {
        ++close;
        break;
      }
  }
  return n ? static_cast<double>(close) / n : 0.0;
}

}  // namespace

TEST_CASE("Stipple dot density follows a linear tone ramp", "[stipple]") {
  const GBuffers g = flat_gbuffers(400, 200);
  const LightMap light = ramp_light(g);
  StippleParams p;
  p.spacing_mm = 0.4;  // 4 px at 0.1 mm per px: 450 cells per 40 px band
  p.tone_low = 0;
  p.tone_high = 1;
  for (int iterations : {0, 6}) {
    p.relaxation_iterations = iterations;
    const Layer l = siv::stipple_layer(g, camera_of(400, 200), light, 1, p, 0.1, "flat/stipple");
    REQUIRE(!l.dots.empty());
    // The density fraction in each 40 px band is 1 - (mean light) within 0.1 of full density.
    for (int band = 0; band < 10; ++band) {
      const double x0 = std::max(band * 40.0, 10.0), x1 = std::min(band * 40.0 + 40, 390.0);
      const double expected = 1 - (0.5 * (band * 80.0 + 40) - 0.5) / 399.0;
      const double f = count_in(l, x0, x1, 10, 190) * 16.0 / ((x1 - x0) * 180);
      INFO(iterations << " iterations, band " << band << ": fraction " << f << ", expected " << expected);
      CHECK(std::abs(f - expected) < 0.1);
    }
  }
}

TEST_CASE("Stipple relaxation gives blue noise and keeps the number of dots", "[stipple]") {
  const GBuffers g = flat_gbuffers(200, 200);
  const LightMap light = constant_light(g, 0.5f);
  StippleParams p;
  p.spacing_mm = 0.4;
  p.tone_low = 0;
  p.tone_high = 1;  // f = 0.5: hexagonal spacing 1.075 * 4 / sqrt(0.5) = 6.1 px
  p.relaxation_iterations = 0;
  const Layer white = siv::stipple_layer(g, camera_of(200, 200), light, 1, p, 0.1, "s");
  p.relaxation_iterations = 6;
  const Layer blue = siv::stipple_layer(g, camera_of(200, 200), light, 1, p, 0.1, "s");
  CHECK(blue.dots.size() == white.dots.size());
  const double half_spacing = 0.5 * 1.0746 * 4 / std::sqrt(0.5);
  const double before = close_fraction(white, half_spacing, 20, 180, 20, 180);
  const double after = close_fraction(blue, half_spacing, 20, 180, 20, 180);
  INFO("dots with a neighbour nearer than half the hexagonal spacing: " << before << " before, " << after << " after");
  CHECK(before > 0.1);
  CHECK(after < 0.01);
}

TEST_CASE("The same seed gives the same stipple layer and another seed another", "[stipple]") {
  const GBuffers g = flat_gbuffers(200, 150);
  const LightMap light = ramp_light(g);
  StippleParams p;
  const Layer a = siv::stipple_layer(g, camera_of(200, 150), light, 1, p, 0.1, "a");
  CHECK(!a.dots.empty());
  CHECK(a == siv::stipple_layer(g, camera_of(200, 150), light, 1, p, 0.1, "a"));
  p.seed = 7;
  CHECK(!(siv::stipple_layer(g, camera_of(200, 150), light, 1, p, 0.1, "a") == a));
}

TEST_CASE("Every stipple dot lies inside its label region", "[stipple]") {
  GBuffers g = siv::make_empty_gbuffers(220, 200);
  paint_disc(g, {90, 100}, 60, 1);
  paint_disc(g, {165, 100}, 40, 2);
  const siv::ClipPath clip = siv::label_region_clip(g, 1);
  StippleParams p;
  p.spacing_mm = 0.3;
  const Layer l = siv::stipple_layer(g, camera_of(220, 200), constant_light(g, 0.2f), 1, p, 0.1, "disc/stipple");
  REQUIRE(l.dots.size() > 500);
  for (const siv::Dot& d : l.dots) {
    CHECK(inside(clip, d.centre));
    CHECK(g.label(static_cast<int>(d.centre.x()), static_cast<int>(d.centre.y())) == 1);
  }
}

TEST_CASE("Stipple density per page area does not depend on the G-buffer resolution", "[stipple]") {
  StippleParams p;
  p.tone_low = 0;
  p.tone_high = 1;
  p.spacing_mm = 0.3;
  double per_mm2[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const int scale = k + 1;
    const GBuffers g = flat_gbuffers(400 * scale, 200 * scale);
    const double mm_per_px = 0.1 / scale;
    const Layer l = siv::stipple_layer(g, camera_of(g.width(), g.height()), ramp_light(g), 1, p, mm_per_px, "s");
    per_mm2[k] = count_in(l, 1 / mm_per_px, 39 / mm_per_px, 1 / mm_per_px, 19 / mm_per_px) / (38.0 * 18.0);
  }
  INFO("dots per mm^2: " << per_mm2[0] << " at 0.1 mm/px, " << per_mm2[1] << " at 0.05 mm/px");
  CHECK(per_mm2[0] == Approx(0.5 / (0.3 * 0.3)).epsilon(0.05));
  CHECK(per_mm2[1] == Approx(per_mm2[0]).epsilon(0.05));
}

TEST_CASE("Stipple radius follows the tone when asked", "[stipple]") {
  const GBuffers g = flat_gbuffers(300, 100);
  StippleParams p;
  p.tone_low = 0;
  p.tone_high = 1;
  p.radius_from_tone = true;
  p.radius_min_pt = 0.2;
  p.radius_max_pt = 0.8;
  const Layer l = siv::stipple_layer(g, camera_of(300, 100), ramp_light(g), 1, p, 0.1, "s");
  REQUIRE(l.dots.size() > 100);
  for (const siv::Dot& d : l.dots) {
    const double f = 1 - std::floor(d.centre.x()) / 299.0;
    CHECK(d.radius_pt == Approx(0.2 + 0.6 * f).margin(1e-6));
  }
  p.radius_from_tone = false;
  for (const siv::Dot& d : siv::stipple_layer(g, camera_of(300, 100), ramp_light(g), 1, p, 0.1, "s").dots)
    CHECK(d.radius_pt == p.radius_pt);
}

TEST_CASE("Bad stipple parameters throw InputError naming the field", "[stipple]") {
  auto field_of = [](const StippleParams& p) {
    try {
      siv::check_stipple_params(p, "style.json", "labels.1.stipple");
    } catch (const siv::InputError& e) {
      CHECK(e.file() == "style.json");
      return e.field();
    }
    return std::string("(none)");
  };
  StippleParams p;
  CHECK(field_of(p) == "(none)");
  p.spacing_mm = std::nan("");
  CHECK(field_of(p) == "labels.1.stipple.spacing_mm");
  p = {};
  p.spacing_mm = -0.5;
  CHECK(field_of(p) == "labels.1.stipple.spacing_mm");
  p = {};
  p.tone_low = 0.9;
  p.tone_high = 0.4;
  CHECK(field_of(p) == "labels.1.stipple.tone_low");
  p = {};
  p.radius_min_pt = 1;
  p.radius_max_pt = 0.5;
  CHECK(field_of(p) == "labels.1.stipple.radius_min_pt");
  p = {};
  p.relaxation_iterations = -1;
  CHECK(field_of(p) == "labels.1.stipple.relaxation_iterations");
  p = {};
  p.shade = 1.5;
  CHECK(field_of(p) == "labels.1.stipple.shade");
  const GBuffers g = flat_gbuffers(20, 20);
  CHECK_THROWS_AS(siv::stipple_layer(g, camera_of(20, 20), constant_light(g, 0), 1, StippleParams{},
                                     -std::numeric_limits<double>::infinity(), "s"),
                  siv::InputError);
}
