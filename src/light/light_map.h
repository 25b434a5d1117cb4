// The light map (thesis 6.3): one white key light at infinity, I = V (k_a + k_d (n . l) + k_s (r . v)^e) per
// G-buffer pixel (equation 6.1; the exponent e is ours, e = 1 is the thesis), and its separable Gaussian blur
// (6.3.2, equation 6.4) that smooths the false high frequencies of sampled volumes. Ours beyond the thesis, as
// illustrators light (issue 19): a wrap term softening the key's terminator, a fill (reflected) light from the
// opposite side that models the shadow side, a blur that stops at occlusions and label boundaries, and
// ambient occlusion from the G-buffers (ambient_occlusion.h) darkening crevices.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>

#include "camera/camera.h"
#include "gbuffer/gbuffers.h"
#include "image/image.h"

namespace siv {

struct LightParams {
  double theta_deg = 90;  // the light's angle from the direction toward the viewer, degrees, 0..180
  double phi_deg = 0;     // its azimuth in the image plane, degrees: 0 = from the image's left, 90 = from the top
  double ambient = 0.15;  // k_a >= 0
  double diffuse = 0.85;  // k_d >= 0
  double specular = 0.0;  // k_s >= 0
  double specular_exponent = 1;  // e >= 1
  double value_weight = 0;       // V = (1 - w) + w * (value normalised over the hits' value range); w in 0..1
  double blur_sigma_px = 1.0;    // Gaussian sigma of the blurred light map, G-buffer px; 0 = no blur, <= 64
  // Wrap w of the key light, 0..1: its diffuse term is max(0, (n.l + w) / (1 + w)), so the terminator moves
  // past 90 degrees and softens; 0 = Lambert (the thesis).
  double wrap = 0;
  // The fill (reflected) light, a second white light at infinity lighting only diffusely: adds
  // k_f max(0, n.l_f) (k_f = fill >= 0; 0 = none, the thesis). Its theta is from the viewer as the key's; its
  // azimuth follows the key's, phi_deg + fill_phi_offset_deg, so by default it lights from the opposite side
  // and a little from behind, and the shadow side brightens toward its far contour (reflected light).
  double fill = 0;
  double fill_theta_deg = 110;       // 0..180
  double fill_phi_offset_deg = 180;  // -360..360
  // The blur stops at edges: a pixel takes light only from pixels it reaches along the blur's row and then
  // column without crossing a label boundary, a no-hit pixel, an occlusion (a depth step its neighbours'
  // normals do not explain) or a crease (normals more than 60 degrees apart), weighted by the likeness of
  // the normals (edge_aware_blur). false = the thesis's blur.
  bool blur_stops_at_edges = false;
  // Ambient occlusion (ambient_occlusion.h): the light is multiplied by 1 - ao_strength * occlusion, so
  // crevices darken; ao_strength 0..1, 0 = none (the thesis). ao_radius_px, 0..512, is the neighbourhood's
  // radius in G-buffer px (the style gives it in page mm, light.ao_radius_mm).
  double ao_strength = 0;
  double ao_radius_px = 8;
  friend bool operator==(const LightParams&, const LightParams&) = default;
};

// The thesis's light is LightParams{} (one key light with ambient, the plain blur). Illustrators light with
// a softened key, a fill from the other side and a blur that keeps to each surface: LightParams{} with wrap
// 0.15, fill 0.2 and blur_stops_at_edges (the style's default; issue 19).
LightParams illustrators_light();

// Throws InputError naming `file` and the field (where + ".theta_deg") for a value out of range or not finite.
void check_light_params(const LightParams& params, const std::filesystem::path& file = {},
                        const std::string& where = "light");

// The unit direction toward the light in world space for this camera ((90, 0) rakes from the image's left).
Eigen::Vector3d light_direction(const Camera& camera, double theta_deg, double phi_deg);

struct LightMap {
  Image<float> raw;      // I clamped to 0..1 at hits, times ao; 0 where there is no hit
  Image<float> blurred;  // raw blurred over the hit pixels only (normalised convolution); 0 where no hit
  Image<float> ao{};     // the ambient-occlusion factor 1 - ao_strength * occlusion at hits (1 = open, 0
                         // where there is no hit); empty when ao_strength is 0
};

// With ao_strength > 0 the raw light is multiplied by the AO factor before the blur.
// Throws Error for G-buffers whose images differ in size, InputError for parameters out of range.
LightMap compute_light_map(const GBuffers& gbuffers, const Camera& camera, const LightParams& params);

// Where light may flow between 4-neighbours for the edge-aware blur: right(x, y) != 0 when pixels (x, y) and
// (x + 1, y) are one surface, down(x, y) when (x, y) and (x, y + 1) are. Two neighbours are one surface when
// both are hits of the same label, their unit normals are less than 60 degrees apart, and their depths differ
// by at most (2 + 2 t) mm_per_px(camera), t = the smaller of the two slopes |n_axis| / max(|n_z|, 0.05) that
// their camera-space normals predict along the step (a plane seen edge-on may step far; the face behind
// an occluding contour does not). Orthographic and perspective alike use mm_per_px at the look-at depth.
struct SurfaceLinks {
  Image<std::uint8_t> right, down;
};
SurfaceLinks surface_links(const GBuffers& gbuffers, const Camera& camera);

// The separable Gaussian blur of `image` (sigma in px, radius ceil(3 sigma)) restricted to connected
// surfaces: the horizontal pass sums only taps reached along the row through right links, the vertical pass
// (on its result) only taps reached along the column through down links; each pass is normalised over the
// taps it took. Each tap is also weighed by its normal's likeness to the pixel's (a joint bilateral filter:
// exp(-(1 - n . n_tap) / s^2), s = 20 degrees in radians), so the light's fast turn at a surface's own rim is
// not smeared, while the few degrees of sampling noise still are. Pixels that are not hits come out 0.
// sigma 0 returns the input at the hits.
Image<float> edge_aware_blur(const Image<float>& image, double sigma_px, const GBuffers& gbuffers,
                             const SurfaceLinks& links);

// Separable Gaussian blur with sigma in px (kernel radius ceil(3 sigma)), horizontal then vertical. With a
// mask, only pixels whose mask is nonzero contribute and are written (normalised convolution: weights
// renormalised over the masked pixels, so values do not bleed toward the background at edges); pixels
// outside the mask come out 0. sigma 0 returns the input (masked).
Image<float> gaussian_blur(const Image<float>& image, double sigma_px, const Image<std::uint8_t>* mask = nullptr);

}  // namespace siv
