// Stippling (the thesis's future work, 8.1; its figure 7.10 only simulated it with short strokes): dots whose
// density follows the tone, placed as blue noise: a jittered grid thinned by the tone rule of 6.7.1 (which
// fixes the density), then a few iterations of density-adaptive repulsion on a spatial grid (a Lloyd-like
// relaxation that spreads dots to even spacing without changing their number), all inside the label's region.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "camera/camera.h"
#include "drawing/drawing.h"
#include "gbuffer/gbuffers.h"
#include "light/light_map.h"
#include "light/tone_curve.h"

namespace siv {

// The stage constant of the stippling stream: derive_stream(seed, kStippleStage, label).
inline constexpr std::uint64_t kStippleStage = 0x73746970706c6501ULL;  // "stipple" + 1

struct StippleParams {  // per interest label
  double spacing_mm = 0.45;  // dot spacing at full darkness, page mm: density there is 1 / spacing^2 per mm^2; > 0
  double tone_high = 0.9;    // density fraction f = clamp((tone_high - light) / (tone_high - tone_low), 0, 1)
  double tone_low = 0.1;     // of the blurred light (with 1, 0: f = darkness = 1 - light); 0 <= low <= high <= 1
  double radius_pt = 0.45;   // dot radius, pt; > 0
  bool radius_from_tone = false;  // radius = radius_min_pt + f (radius_max_pt - radius_min_pt) instead
  double radius_min_pt = 0.25, radius_max_pt = 0.6;
  double shade = 1.0;        // ink 0..1
  int relaxation_iterations = 6;  // repulsion steps after placement; 0 = the thinned jittered grid; 0..100
  std::uint64_t seed = 1;
  // The tone curve (issue 19): when set, it replaces tone_high / tone_low and radius_from_tone. The target
  // ink t = tone_ink(curve, light) is reached first by density at radius_pt (f = t / c1, c1 = pi r^2 /
  // spacing^2 the ink of every grid point kept), then, above c1, by every point kept and the radius growing
  // to spacing sqrt(t / pi) (at most 0.6 spacing), as a stippler's dots grow and merge in the core shadow.
  std::optional<ToneCurve> tone_curve;
  friend bool operator==(const StippleParams&, const StippleParams&) = default;
};

// Throws InputError naming `file` and the field (where + ".spacing_mm") for a value out of range or not
// finite, tone_low > tone_high (where + ".tone_low"), radius_min_pt > radius_max_pt (where + ".radius_min_pt").
void check_stipple_params(const StippleParams& p, const std::filesystem::path& file = {},
                          const std::string& where = "stipple");

// The density fraction 0..1 of the tone mapping above for a blurred light value (NaN reads as 1), without
// the tone curve.
double stipple_density_fraction(const StippleParams& p, double light);

// What the tone asks of the dots at a blurred light value: the fraction 0..1 of grid points kept and the dot
// radius, pt (with the tone curve, or the thesis's rule and radius_from_tone without it).
struct StippleTone {
  double fraction = 0;
  double radius_pt = 0;
};
StippleTone stipple_tone(const StippleParams& p, double light);

// The dots of one label as a layer named `name` (image px centres): a grid at spacing_mm / page_mm_per_px px,
// each point jittered uniformly within its cell and kept with probability f (the light at its pixel) where
// it lies in the label's region (LabelRegion::contains); then relaxation_iterations Jacobi steps in which
// each dot is pushed away from neighbours nearer than 1.075 s / sqrt(f) (the hexagonal spacing of the target
// density; f floored at 0.02) by half the overlap, a move that would leave the region being refused. Dots
// keep their number, so the expected density per page area is f / spacing_mm^2 whatever page_mm_per_px.
// Dots are in grid row-major order of their first placement; randomness is one Pcg32 stream from
// (seed, "stipple", label). Time and memory linear in the grid points (each relaxation step rebuilds a
// bucket grid). Throws InputError for bad params or page_mm_per_px, Error for label 0 or mismatched sizes.
Layer stipple_layer(const GBuffers& g, const Camera& camera, const LightMap& light, std::uint8_t label,
                    const StippleParams& p, double page_mm_per_px, std::string name);

}  // namespace siv
