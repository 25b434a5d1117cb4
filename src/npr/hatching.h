// Short hatching and its cross-hatching simulation (thesis 6.7): a jittered grid of stroke centres thinned by
// the tone rule (6.7.1), strokes oriented statically (two alternating angles), by the projected normal, or
// along the principal curvature direction (Interrante 1997, the thesis's future work 8.1), optionally
// foreshortened (its figure 7.7 remark) and tapered, and clipped exactly to the label's region polygon (6.7.2).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "camera/camera.h"
#include "drawing/drawing.h"
#include "gbuffer/gbuffers.h"
#include "light/light_map.h"
#include "light/tone_curve.h"
#include "npr/label_region.h"

namespace siv {

// The stage constant of the hatching stream: derive_stream(seed, kHatchingStage, label).
inline constexpr std::uint64_t kHatchingStage = 0x6861746368696e67ULL;  // "hatching"

enum class HatchOrientation {
  Static,     // angle_a_deg and angle_b_deg, alternating stroke by stroke (cross-hatching simulation)
  Normal,     // the surface normal projected into the image plane, bilinear at the point (thesis "varying")
  Curvature,  // the direction of largest principal curvature (fitted over about a fifth of the stroke length
              // around the point, 2..5 px), projected; Normal where umbilic or undefined
};

struct HatchingParams {  // per interest label
  double spacing_mm = 0.7;  // grid spacing on the page, mm; > 0
  double jitter = 0.5;      // Gaussian std-dev of each point's x and y offset, as a fraction of spacing; 0..2
  double tone_high = 0.8;   // s1: a point is dropped where the blurred light exceeds s ~ U[tone_low, tone_high];
  double tone_low = 0.15;   // s2: so light <= s2 keeps every point and light >= s1 none. 0 <= s2 <= s1 <= 1
  double length_mm = 2.0;   // stroke length on the page before clipping and foreshortening, mm; > 0
  double width_pt = 0.35;   // full stroke width, pt; > 0
  double shade = 1.0;       // ink 0..1
  HatchOrientation orientation = HatchOrientation::Static;
  double angle_a_deg = 45;   // static directions, degrees anticlockwise on the page from the image's +x;
  double angle_b_deg = 135;  // the first one is also the fallback where a normal faces the viewer
  double cross_below = 1.0;  // static mode: strokes alternate a and b only where the blurred light is below
                             // this, elsewhere all run along a (single hatching in the midtones, crossed in
                             // the shadows, as engravers do); 1 = alternate everywhere (the thesis); 0..1
  bool foreshorten = false;  // shorten each stroke as if drawn on the surface: by 1 / sqrt(1 + t_z^2) for the
                             // tangent (d, t_z) over image direction d (so by |n_z| along the projected normal)
  double foreshorten_min = 0.2;  // the shortest a stroke gets from foreshortening, fraction of length; 0..1
  double taper = 0.3;            // fraction of the (clipped) stroke at each end over which the width falls to
                                 // taper_end_width; 0 = constant width (2 nodes), else 4 nodes; 0..0.5
  double taper_end_width = 0.25;  // width at the ends as a fraction of width_pt; (0, 1]
  std::uint64_t seed = 1;
  // The tone curve (issue 19): when set, it replaces tone_high / tone_low. The target ink t =
  // tone_ink(curve, light) is reached first by the share of grid points kept, then, above what every point
  // at width_pt gives, by the strokes widening (at most 3 times): strokes overlap at random, so the area they
  // need is a = -ln(1 - t) of the page (hatching_tone).
  std::optional<ToneCurve> tone_curve;
  friend bool operator==(const HatchingParams&, const HatchingParams&) = default;
};

// Throws InputError naming `file` and the field (where + ".spacing_mm") for a value out of range or not
// finite, and tone_low > tone_high (field where + ".tone_low").
void check_hatching_params(const HatchingParams& p, const std::filesystem::path& file = {},
                           const std::string& where = "hatching");

// What the tone asks of the strokes at a blurred light value (with the tone curve): the probability 0..1 a
// grid point is kept and the factor >= 1 on width_pt. The area of one stroke is length_mm times its width
// times 1 - taper (1 - taper_end_width) (the tapered ends), over a grid cell of spacing_mm^2.
struct HatchingTone {
  double keep = 0;
  double width_factor = 1;
};
HatchingTone hatching_tone(const HatchingParams& p, double light);

// The strokes of one label as a layer named `name`: a grid over the image at spacing_mm / page_mm_per_px px,
// each point jittered (Gaussian, jitter * spacing), kept where its pixel has `label`, lies inside the label's
// region polygon (label_region_clip) and passes the tone rule on the blurred light at its pixel; each point
// becomes a Polyline stroke centred on it, clipped to the part of the segment inside the region polygon that
// holds the point (sub-pixel exact: the cut ends lie on the polygon). Strokes are in grid row-major order;
// randomness is one Pcg32 stream from (seed, "hatching", label), so the same inputs give the same layer.
// Image px coordinates; page_mm_per_px is the page mm of one image px (page_from_image's x scale).
// Throws InputError for bad params or page_mm_per_px not positive and finite, Error for label 0 or buffers
// (light map) of different sizes.
Layer hatching_layer(const GBuffers& g, const Camera& camera, const LightMap& light, std::uint8_t label,
                     const HatchingParams& p, double page_mm_per_px, std::string name);

// The principal direction of largest |curvature| at pixel (x, y), in camera space (unit, tangent to the
// surface), from a least-squares shape operator fitted to the normal and world-position buffers over the
// label's pixels within `radius_px`; empty where fewer than 3 neighbours exist, the fit is singular, or the
// point is umbilic (|k1 - k2| below 5 % of |k1| + |k2|, or both below 1e-6 per mm).
struct CurvatureDirection {
  bool is_defined = false;
  Eigen::Vector3d direction_camera{0, 0, 0};
  double k_max_per_mm = 0, k_min_per_mm = 0;  // the larger and the smaller |principal curvature|, signed
};
CurvatureDirection principal_direction(const GBuffers& g, const Camera& camera, std::uint8_t label, int x, int y,
                                       int radius_px = 2);

}  // namespace siv
