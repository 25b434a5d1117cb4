// Copper-plate lines (thesis 6.6): a family of parallel planes intersected with the visible surface of a label.
// Beyond the thesis (which intersected one plane at a time, O(planes x pixels), 6.6.5): the lines are the
// iso-contours at the integer levels of one field f over the world-position buffer, all found in one
// marching-squares pass, O(pixels + line vertices) for any number of planes; a page spacing mode that keeps
// the projected spacing constant (its figure 6.10), and densification in shadow by half levels and a second,
// crossing family (what its chapter 7 says the original illustrations did and SIV could not).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "camera/camera.h"
#include "drawing/drawing.h"
#include "gbuffer/gbuffers.h"
#include "image/image.h"
#include "light/light_map.h"
#include "light/tone_curve.h"
#include "lines/edge_chain.h"
#include "npr/outline.h"

namespace siv {

// The axis a plane family's normal starts from (thesis figure 6.11): a world LPS axis or the view direction.
enum class PlaneAxis { X, Y, Z, View };

// The orientation of a family of parallel planes. With a = the initial axis and (u, v) the two axes after it
// (X: u = Y, v = Z; Y: u = Z, v = X; Z: u = X, v = Y; View: u = camera x (image right), v = camera y (image
// down)), the unit normal is
//   n = rotation * (cos(tilt) a + sin(tilt) (cos(azimuth) u + sin(azimuth) v)),
// so tilt 0 keeps the axis, tilt 90 with azimuth 0 gives u. `rotation` is the trackball's (or the style
// file's quaternion), applied last in world space.
struct PlaneFamily {
  // The default: axial planes (Z) tilted 40 degrees toward posterior (+Y in LPS), so in an anterior view they
  // cut the face obliquely and the lines bend with its relief (planes containing the view direction would
  // project to straight lines whatever the shape).
  PlaneAxis axis = PlaneAxis::Z;
  double tilt_deg = 40;           // the normal's angle away from the axis, degrees; -180..180
  double azimuth_deg = 90;         // the direction of that tilt about the axis, degrees from u toward v; -360..360
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // world rotation applied last; unit (1e-6)
  friend bool operator==(const PlaneFamily& a, const PlaneFamily& b);
};

// How the plane spacing is measured.
enum class SpacingMode {
  World,  // planes spacing_mm apart in the world: the lines are tied to the object
  Page,   // the lines about spacing_mm apart on the page however steeply the surface is seen (see copperplate_field)
};

struct CopperplateParams {  // per interest label
  PlaneFamily family;
  SpacingMode spacing_mode = SpacingMode::Page;
  double spacing_mm = 0.9;  // World: world mm between planes; Page: page mm between lines; > 0
  double phase = 0;         // shifts the planes by this fraction of the spacing; 0..1
  // Lines stop where neighbouring pixels are not one continuous surface: where the depth step between them
  // exceeds this many px (depth mm / mm per px) and 2.5 times the steps on either side (a steep smooth slope
  // has similar steps in a row; an occlusion has one). So occlusion splits a plane's line (thesis 6.6.3); 1..1000.
  double depth_jump_px = 2;
  // Thesis 6.6.4 on the blurred light map: p > 0: no line where the light exceeds p; p < 0: no line where it is
  // below |p|; 0 = no cutoff. -1..1.
  double highlight_cutoff = 0.82;
  // Atmospheric perspective (thesis figure 7.1), t = depth fraction across the label's depth range (0 nearest,
  // 1 farthest): no line where t > depth_cutoff (1 = none); widths times 1 - depth_fade * t (floored at 0.1).
  double depth_cutoff = 1;  // 0..1
  double depth_fade = 0;    // 0..1
  // Densification in shadow: the half levels f = k + 1/2 where the light is below half_level_below, and a second
  // family (cross-hatching) where it is below cross_below; 0 = never. Both 0..1.
  double half_level_below = 0.4;
  // The cutoffs and thresholds read the blurred light map blurred again over the label by this sigma in page mm,
  // so a line does not break into dashes at every ripple of the light; widths read it unblurred. 0..10.
  double tone_blur_mm = 0.6;
  double cross_below = 0.2;
  // Where lines crowd closer than this on the page (planes seen edge-on, a plane's steep parts in page mode) they
  // are thinned like an engraver's: level k is drawn only where its local gap 1 / |grad f| times 2^(trailing
  // zero bits of k, at most 8) reaches min_gap_mm, so every other line ends first, then every fourth...; half
  // levels count half the gap. Page mm; 0 = never; 0..100.
  double min_gap_mm = 0.4;
  std::optional<PlaneFamily> cross_family;  // empty: the main normal turned cross_turn_deg about the view
                                            // direction (about camera x when the main normal is the view)
  double cross_turn_deg = 90;               // -180..180
  bool fit_bezier = true;       // cubic Bézier chains (fit_bezier_chain), else the dense polylines as traced
  double fit_tolerance_px = 0.3;  // Bézier fit tolerance, G-buffer px; (0, 20]
  double min_length_px = 6;       // shorter pieces (after the tone cuts) are dropped, G-buffer px; 0..1000
  // Width and shade as for outlines (thesis 6.6.4: "rendered in exactly the same way"), waviness included.
  OutlineLabelParams line{0.3, true, false, 0.12, 0.45, 1.0, false, 0.35, 1.0, 0, 8};
  std::uint64_t seed = 1;  // waviness noise: derive_stream(seed, kCopperplateWaveStage, label)
  // The tone curve (issue 19): when set, a line's width follows the target ink t = tone_ink(curve, light)
  // instead of line.width_from_light: over the local spacing s of its family's drawn lines (page mm, halved
  // where the half levels are drawn, at least min_gap_mm) with n families crossing there (2 below
  // cross_below), the width is s (1 - (1 - t)^(1/n)), clamped to line.width_min_pt .. line.width_max_pt
  // (copperplate_tone_width_pt), as an engraver swells the line into the shadow.
  std::optional<ToneCurve> tone_curve;
  friend bool operator==(const CopperplateParams&, const CopperplateParams&) = default;
};

inline constexpr std::uint64_t kCopperplateWaveStage = 0x636f707065727761ULL;  // "copperwa"

// Throws InputError naming `file` and the field (where + ".spacing_mm", where + ".family.rotation") for a value
// out of range or not finite, or a rotation that is not a unit quaternion.
void check_copperplate_params(const CopperplateParams& p, const std::filesystem::path& file = {},
                              const std::string& where = "copperplate");

// The unit normal of a family, world LPS (see PlaneFamily). Throws InputError for a bad orientation.
Eigen::Vector3d plane_normal(const PlaneFamily& family, const Camera& camera);
// The main family's normal, and the crossing family's (see CopperplateParams::cross_family).
Eigen::Vector3d plane_normal(const CopperplateParams& p, const Camera& camera);
Eigen::Vector3d cross_plane_normal(const CopperplateParams& p, const Camera& camera);

// The level field of one plane family over one label: its lines are the contours f = k (integers k).
inline constexpr std::uint8_t kJoinRight = 1, kJoinDown = 2;
struct LevelField {
  Image<double> f;             // per pixel centre, plane index units (dimensionless); NaN off the label
  Image<std::uint8_t> joins;   // kJoinRight / kJoinDown: the pixel and its right / lower neighbour are both the
                               // label's and one continuous surface (no depth jump, see depth_jump_px)
};

// f at each of the label's pixels from h = n . p (p = world_mm, n = `normal`, unit):
//  World: f = h / spacing_mm - phase.
//  Page: f = phi(h) - phase with phi increasing, so the lines are still exactly the planes' intersections but the
//   planes are spaced unevenly, each as far from the next as makes its line spacing_mm apart on the page on
//   average. Derivation: near a pixel the plane offsets h change by g = |grad h| world mm per image px, so
//   lines phi = k, k + 1 lie 1 / (phi'(h) g) px apart; wanted D = spacing_mm / page_mm_per_px px. Averaged
//   along the line at offset h (length element dl, the pixels of a thin slab [h, h + dh] number
//   dh * integral dl / g), the mean spacing is (1 / phi') integral (1/g) dl / L = D exactly when
//   phi'(h) = N(h) / (D sum g(h)), with N the slab's pixel count and sum g their gradient sum: a histogram over h,
//   one pass. Both sums are Gaussian-smoothed over h (sigma = a quarter of D times the median g: a quarter
//   of a typical line spacing) so the plane spacing varies smoothly, and g is floored at 0.1 mm per px (at most ten times the head-on
//   density where a surface lies along the planes). phi is piecewise linear and increasing in h, so lines
//   never cross or merge, and on a sphere with planes across the view (each circle seen at one slope) the
//   spacing is constant exactly. Phase shifts relative to the label's nearest plane, not the world origin.
// g is by central differences over joined neighbours. Throws InputError for bad params or page_mm_per_px,
// Error for label 0 or a non-unit normal.
LevelField copperplate_field(const GBuffers& g, const Camera& camera, std::uint8_t label,
                             const Eigen::Vector3d& normal, const CopperplateParams& p, double page_mm_per_px);

// Every contour f = k + level_offset (all integers k) of the field, in one marching-squares pass: in each cell
// whose four edges are joined, one segment per level the cell crosses (a cell may cross several), vertices
// linearly interpolated on the cell edges (image px, pixel centres at +0.5), saddles resolved by the cell mean.
// Segments are linked through their shared edge crossings, stored per edge in a CSR table (an edge crossing
// levels (min, max] keeps them consecutively), so linking is a lookup, not a search. Chains run with the side
// f >= k where label_region_clip keeps its region (on the left as seen on the page); open chains start where the field's joined
// cells begin; closed ones (closed = true, last point not repeated) at their crossing of least edge id. Every
// point's `strength` is the chain's level k + level_offset. Sorted by (level, first edge id): the same field
// gives the same chains. O(pixels + crossings) time and memory, independent of the number of planes as long as
// the lines are at least a pixel apart.
std::vector<EdgeChain> copperplate_chains(const LevelField& field, double level_offset = 0);

// The same chains the thesis's way, one plane at a time: a full marching-squares pass over all cells for each
// level between the field's minimum and maximum, O(planes x pixels). The reference for tests and the benchmark.
std::vector<EdgeChain> copperplate_chains_one_plane_at_a_time(const LevelField& field, double level_offset = 0);

// The line width, pt, that gives the tone curve's ink at `light` for lines `spacing_mm` apart on the page in
// `families` crossing families (see CopperplateParams::tone_curve); requires p.tone_curve.
double copperplate_tone_width_pt(const CopperplateParams& p, double light, double spacing_mm, int families);

// The label's copper-plate strokes as a layer named `name`: the main family's integer contours; where the light
// is below half_level_below also its half levels; where below cross_below the crossing family's contours. Open
// ends are extended along their tangent (at most 2 px) to the label's region polygon (label_region_clip), so they
// stop on the outline, sub-pixel. Then each line is cut where the tone rule (highlight_cutoff on the blurred
// light, masked-bilinear at the point; the densification thresholds) or depth_cutoff says, at the interpolated
// threshold crossing, and thinned where they crowd (min_gap_mm); pieces shorter than min_length_px are dropped; the rest fitted (or kept as polylines),
// made wavy and styled per node like outlines (darkness = 1 - light at the node; width times the depth fade).
// Strokes in order: main, half levels, crossing family, each as copperplate_chains orders them.
// Image px coordinates; page_mm_per_px is the page mm of one image px (page_from_image's x scale). Throws
// InputError for bad params or page_mm_per_px, Error for label 0 or a light map of another size.
Layer copperplate_layer(const GBuffers& g, const Camera& camera, const LightMap& light, std::uint8_t label,
                        const CopperplateParams& p, double page_mm_per_px, std::string name);

}  // namespace siv
