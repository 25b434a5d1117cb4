// The light map (thesis 6.3): one white light at infinity, I = V (k_a + k_d (n . l) + k_s (r . v)^e) per
// G-buffer pixel (equation 6.1; the exponent e is ours, e = 1 is the thesis), and its separable Gaussian blur
// (6.3.2, equation 6.4) that smooths the false high frequencies of sampled volumes.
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
  friend bool operator==(const LightParams&, const LightParams&) = default;
};

// Throws InputError naming `file` and the field (where + ".theta_deg") for a value out of range or not finite.
void check_light_params(const LightParams& params, const std::filesystem::path& file = {},
                        const std::string& where = "light");

// The unit direction toward the light in world space for this camera ((90, 0) rakes from the image's left).
Eigen::Vector3d light_direction(const Camera& camera, double theta_deg, double phi_deg);

struct LightMap {
  Image<float> raw;      // I clamped to 0..1 at hits; 0 where there is no hit
  Image<float> blurred;  // raw blurred over the hit pixels only (normalised convolution); 0 where no hit
};

LightMap compute_light_map(const GBuffers& gbuffers, const Camera& camera, const LightParams& params);

// Separable Gaussian blur with sigma in px (kernel radius ceil(3 sigma)), horizontal then vertical. With a
// mask, only pixels whose mask is nonzero contribute and are written (normalised convolution: weights
// renormalised over the masked pixels, so values do not bleed toward the background at edges); pixels
// outside the mask come out 0. sigma 0 returns the input (masked).
Image<float> gaussian_blur(const Image<float>& image, double sigma_px, const Image<std::uint8_t>* mask = nullptr);

}  // namespace siv
