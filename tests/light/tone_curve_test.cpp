// Tone curves per technique (issue 19): the curve is monotone in the light and hits its end points, and each
// line or dot technique turns it into marks whose ink model gives the curve's ink back, in theory and on a
// flat phantom surface.
#include "light/tone_curve.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/rng.h"
#include "npr/copperplate.h"
#include "npr/hatching.h"
#include "npr/stipple.h"
#include "style/style.h"
#include "support/test_gbuffers.h"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMmPerPt = 25.4 / 72;

// A valid curve drawn at random inside the ranges check_tone_curve allows.
siv::ToneCurve random_curve(siv::Pcg32& rng) {
  siv::ToneCurve c;
  c.white = rng.uniform(0.3, 1.0);
  c.black = rng.uniform(0.0, c.white - 0.05);
  c.gamma = std::exp(rng.uniform(std::log(0.2), std::log(5.0)));
  c.ink_max = rng.uniform(0.1, 0.95);
  return c;
}

}  // namespace

TEST_CASE("tone curve: monotone in the light, paper-white above white and ink_max below black") {
  siv::Pcg32 rng = siv::derive_stream(19, 4);
  for (int trial = 0; trial < 200; ++trial) {
    const siv::ToneCurve c = random_curve(rng);
    REQUIRE_NOTHROW(siv::check_tone_curve(c));
    INFO("white " << c.white << " black " << c.black << " gamma " << c.gamma << " ink_max " << c.ink_max);
    REQUIRE(siv::tone_ink(c, c.white) == 0.0);
    REQUIRE(siv::tone_ink(c, c.black) == Approx(c.ink_max).margin(1e-12));
    REQUIRE(siv::tone_ink(c, 1.0) == 0.0);
    REQUIRE(siv::tone_ink(c, 0.0) == Approx(c.ink_max).margin(1e-12));
    double previous = siv::tone_ink(c, -0.5);
    for (int i = 0; i <= 1000; ++i) {
      const double l = -0.1 + 1.2 * i / 1000.0;
      const double ink = siv::tone_ink(c, l);
      REQUIRE(ink <= previous + 1e-15);
      REQUIRE(ink >= 0.0);
      REQUIRE(ink <= c.ink_max + 1e-15);
      previous = ink;
    }
    // Strictly falling between the end points.
    const double mid = 0.5 * (c.white + c.black);
    REQUIRE(siv::tone_ink(c, mid) < siv::tone_ink(c, c.black + 0.25 * (c.white - c.black)));
  }
  REQUIRE(siv::tone_ink(siv::ToneCurve{}, std::numeric_limits<double>::quiet_NaN()) == 0.0);
}

TEST_CASE("tone curve: gamma bends the midtones, levels set the end points") {
  siv::ToneCurve c;
  c.white = 0.8;
  c.black = 0.2;
  c.ink_max = 0.8;
  REQUIRE(siv::tone_ink(c, 0.5) == Approx(0.4));
  c.gamma = 0.5;
  REQUIRE(siv::tone_ink(c, 0.5) == Approx(0.8 * std::sqrt(0.5)));
  c.gamma = 2;
  REQUIRE(siv::tone_ink(c, 0.5) == Approx(0.2));
}

TEST_CASE("tone curve: out-of-range fields are refused with their names") {
  const auto field_of = [](const siv::ToneCurve& c) {
    try {
      siv::check_tone_curve(c, "s.json", "labels.1.stipple.tone_curve");
    } catch (const siv::InputError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  siv::ToneCurve c;
  c.black = c.white;
  REQUIRE(field_of(c) == "labels.1.stipple.tone_curve.black");
  c = {};
  c.white = 0;
  REQUIRE(field_of(c) == "labels.1.stipple.tone_curve.white");
  c = {};
  c.gamma = 0;
  REQUIRE(field_of(c) == "labels.1.stipple.tone_curve.gamma");
  c = {};
  c.ink_max = 0.99;
  REQUIRE(field_of(c) == "labels.1.stipple.tone_curve.ink_max");
  c = {};
  c.ink_max = std::numeric_limits<double>::quiet_NaN();
  REQUIRE(field_of(c) == "labels.1.stipple.tone_curve.ink_max");
  REQUIRE(field_of(siv::ToneCurve{}) == "(accepted)");
}

TEST_CASE("tone curve through stippling: dot density then radius give the curve's ink, monotone") {
  siv::StippleParams p;
  p.spacing_mm = 0.42;
  p.radius_pt = 0.4;
  p.tone_curve = siv::ToneCurve{0.9, 0.2, 1.0, 0.8};
  double previous_ink = 1;
  for (int i = 0; i <= 200; ++i) {
    const double l = i / 200.0;
    const siv::StippleTone t = siv::stipple_tone(p, l);
    const double r_mm = t.radius_pt * kMmPerPt;
    const double ink = t.fraction * kPi * r_mm * r_mm / (p.spacing_mm * p.spacing_mm);
    INFO("light " << l);
    REQUIRE(ink == Approx(siv::tone_ink(*p.tone_curve, l)).margin(1e-9));
    REQUIRE(ink <= previous_ink + 1e-12);
    REQUIRE(t.radius_pt >= p.radius_pt);
    previous_ink = ink;
  }
  REQUIRE(siv::stipple_tone(p, 0.95).fraction == 0.0);
  REQUIRE(siv::stipple_tone(p, 0.1).fraction == 1.0);
  // Without a curve: the thesis's rule, unchanged.
  p.tone_curve.reset();
  REQUIRE(siv::stipple_tone(p, 0.5).fraction == Approx(siv::stipple_density_fraction(p, 0.5)));
  REQUIRE(siv::stipple_tone(p, 0.5).radius_pt == p.radius_pt);
}

TEST_CASE("tone curve through stippling: a flat surface at the black level gets ink_max of dot area") {
  const siv::GBuffers g = siv::test::flat_gbuffers(200, 200);
  siv::StippleParams p;
  p.spacing_mm = 0.42;
  p.radius_pt = 0.4;
  p.tone_curve = siv::ToneCurve{0.9, 0.2, 1.0, 0.8};
  const double mm_per_px = 0.05;  // 10 x 10 mm of page
  const auto dot_ink = [&](float light) {
    const siv::Layer layer = siv::stipple_layer(g, siv::Camera{}, siv::test::constant_light(g, light), 1, p,
                                                mm_per_px, "dots");
    double area = 0;
    for (const siv::Dot& d : layer.dots) area += kPi * std::pow(d.radius_pt * kMmPerPt, 2);
    return area / (200 * mm_per_px * 200 * mm_per_px);
  };
  REQUIRE(dot_ink(0.2f) == Approx(0.8).epsilon(0.08));
  REQUIRE(dot_ink(0.55f) == Approx(siv::tone_ink(*p.tone_curve, 0.55)).epsilon(0.12));
  REQUIRE(dot_ink(0.9f) == 0.0);
}

TEST_CASE("tone curve through hatching: kept share then width give the curve's ink for overlapping strokes") {
  siv::HatchingParams p;
  p.spacing_mm = 0.55;
  p.tone_curve = siv::ToneCurve{0.9, 0.2, 1.0, 0.8};
  const double stroke_mm2 = p.length_mm * p.width_pt * kMmPerPt * (1 - p.taper * (1 - p.taper_end_width));
  const double full = stroke_mm2 / (p.spacing_mm * p.spacing_mm);
  double previous = 1;
  for (int i = 0; i <= 200; ++i) {
    const double l = i / 200.0;
    const siv::HatchingTone t = siv::hatching_tone(p, l);
    const double ink = 1 - std::exp(-t.keep * t.width_factor * full);
    INFO("light " << l);
    if (t.width_factor < 3) REQUIRE(ink == Approx(siv::tone_ink(*p.tone_curve, l)).margin(1e-9));
    REQUIRE(ink <= previous + 1e-12);
    REQUIRE(t.keep >= 0.0);
    REQUIRE(t.keep <= 1.0);
    previous = ink;
  }
  REQUIRE(siv::hatching_tone(p, 0.95).keep == 0.0);
  // On a flat surface at the black level the strokes' area is -ln(1 - ink_max) of the page (their overlap
  // then leaves ink_max), within the jitter's and the border's spread.
  const siv::GBuffers g = siv::test::flat_gbuffers(300, 300);
  const double mm_per_px = 0.05;
  const siv::Layer layer = siv::hatching_layer(g, siv::Camera{}, siv::test::constant_light(g, 0.2f), 1, p, mm_per_px, "h");
  double area = 0;
  for (const siv::Stroke& s : layer.strokes)
    for (std::size_t k = 0; k + 1 < s.nodes.size(); ++k)
      area += (s.nodes[k + 1].p - s.nodes[k].p).norm() * mm_per_px * 0.5 * (s.nodes[k].width_pt + s.nodes[k + 1].width_pt) * kMmPerPt;
  REQUIRE(area / (300 * mm_per_px * 300 * mm_per_px) == Approx(-std::log(1 - 0.8)).epsilon(0.12));
  REQUIRE(siv::hatching_layer(g, siv::Camera{}, siv::test::constant_light(g, 0.9f), 1, p, mm_per_px, "h").strokes.empty());
}

TEST_CASE("tone curve through copper plate: the width over the spacing gives the curve's ink, monotone") {
  siv::CopperplateParams p;
  p.line.width_min_pt = 0.01;
  p.line.width_max_pt = 5;
  p.tone_curve = siv::ToneCurve{0.88, 0.2, 1.0, 0.8};
  for (const int families : {1, 2}) {
    double previous = 1e9;
    for (int i = 0; i <= 100; ++i) {
      const double l = 0.21 + 0.6 * i / 100.0;  // where the width is above the floor
      const double w = siv::copperplate_tone_width_pt(p, l, 0.45, families);
      const double per_family = w * kMmPerPt / 0.45;
      const double ink = 1 - std::pow(1 - per_family, families);
      INFO("light " << l << " families " << families);
      REQUIRE(ink == Approx(siv::tone_ink(*p.tone_curve, l)).margin(1e-9));
      REQUIRE(w <= previous + 1e-12);
      previous = w;
    }
  }
  // Clamped to the line style's range.
  p.line.width_min_pt = 0.12;
  p.line.width_max_pt = 0.6;
  REQUIRE(siv::copperplate_tone_width_pt(p, 0.0, 0.45, 1) == 0.6);
  REQUIRE(siv::copperplate_tone_width_pt(p, 0.95, 0.45, 1) == 0.12);
  p.tone_curve.reset();
  REQUIRE_THROWS_AS(siv::copperplate_tone_width_pt(p, 0.5, 0.45, 1), siv::Error);
}

TEST_CASE("tone curve and ambient occlusion keys: read from a style, written back, errors name the key") {
  const nlohmann::json j = nlohmann::json::parse(R"({"format": "siv-style",
    "light": {"ao_strength": 0.6, "ao_radius_mm": 5},
    "labels": {"default": {"stipple": {"tone_curve": {"white": 0.85, "black": 0.25, "gamma": 1.5, "ink_max": 0.7}},
                           "hatching": {"tone_curve": false}},
               "2": {"copperplate": {"tone_curve": {"ink_max": 0.9}}}}})");
  const siv::Style s = siv::parse_style(j, "t.json");
  CHECK(s.light.ao_strength == 0.6);
  CHECK(s.light_ao_radius_mm == 5);
  REQUIRE(s.label_style(1).stipple);
  REQUIRE(s.label_style(1).stipple->tone_curve);
  CHECK(*s.label_style(1).stipple->tone_curve == siv::ToneCurve{0.85, 0.25, 1.5, 0.7});
  REQUIRE(s.label_style(1).hatching);
  CHECK_FALSE(s.label_style(1).hatching->tone_curve);
  REQUIRE(s.label_style(2).copperplate);
  CHECK(s.label_style(2).copperplate->tone_curve == siv::ToneCurve{0.9, 0.2, 1.0, 0.9});
  CHECK(siv::parse_style(siv::style_to_json(s)) == s);

  const auto field_of = [](const char* text) {
    try {
      siv::parse_style(nlohmann::json::parse(text), "t.json");
    } catch (const siv::InputError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  CHECK(field_of(R"({"format": "siv-style", "labels": {"3": {"stipple": {"tone_curve": {"black": 0.95}}}}})") ==
        "labels.3.stipple.tone_curve.black");
  CHECK(field_of(R"({"format": "siv-style", "labels": {"3": {"hatching": {"tone_curve": {"gama": 1}}}}})") ==
        "labels.3.hatching.tone_curve.gama");
  CHECK(field_of(R"({"format": "siv-style", "labels": {"3": {"hatching": {"tone_curve": true}}}})") ==
        "labels.3.hatching.tone_curve");
  CHECK(field_of(R"({"format": "siv-style", "light": {"ao_strength": 2}})") == "light.ao_strength");
  CHECK(field_of(R"({"format": "siv-style", "light": {"ao_radius_mm": -1}})") == "light.ao_radius_mm");
}
