// Tone curves per technique (issue 19, item 4): the ink a line or dot technique aims at for a light value,
// by levels and gamma as in an image editor, so that each technique reaches a chosen darkest ink in core
// shadows, leaves highlights paper-white and stays monotone in the light. The techniques turn the target ink
// into their own quantities (dot density and radius, stroke count and width, line width over the local gap).
#pragma once

#include <filesystem>
#include <string>

namespace siv {

// ink(light) = ink_max * u^gamma with u = clamp((white - light) / (white - black), 0, 1): no ink at and above
// `white` (the highlights stay paper), ink_max at and below `black` (the core shadow), and between them a
// curve that never rises with the light. gamma < 1 darkens the midtones, > 1 lightens them.
struct ToneCurve {
  double white = 0.9;    // light at or above which the ink is 0; 0 < white <= 1
  double black = 0.2;    // light at or below which the ink is ink_max; 0 <= black < white
  double gamma = 1.0;    // 0.1 .. 10
  double ink_max = 0.8;  // the darkest ink, the fraction of the paper covered; 0 < ink_max <= 0.95
  friend bool operator==(const ToneCurve&, const ToneCurve&) = default;
};

// Throws InputError naming `file` and the field (where + ".white") for a value out of range or not finite,
// and black >= white (where + ".black").
void check_tone_curve(const ToneCurve& curve, const std::filesystem::path& file = {},
                      const std::string& where = "tone_curve");

// The target ink 0..ink_max for a light value (NaN reads as fully lit: no ink; light outside 0..1 is clamped).
double tone_ink(const ToneCurve& curve, double light);

// The area fraction a of randomly overlapping marks (strokes, dots placed without regard to each other) that
// covers `ink` of the paper: ink = 1 - exp(-a), so a = -ln(1 - ink); ink in 0..0.99 (clamped).
double overlapping_area_for_ink(double ink);

}  // namespace siv
