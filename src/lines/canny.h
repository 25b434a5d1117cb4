// Sub-pixel Canny edges (Canny 1986; thesis 6.5.1) on a scalar image (the depth buffer: C0 discontinuities)
// or a three-channel one (the normal buffer: C1 discontinuities, combined by the largest eigenvalue of the
// multichannel structure tensor, Di Zenzo 1986, not a channel sum). Each edge point is localised across the
// edge by Devernay's parabola fit (Devernay 1995) and points are linked into ordered chains during
// hysteresis, so no separate pixel-to-vector step is needed. Y-junctions (three edges meeting) have their
// gaps closed so the lines meet.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "image/image.h"
#include "lines/edge_chain.h"

namespace siv {

struct CannyParams {
  double sigma_px = 1.0;   // Gaussian smoothing before the gradient, px; 0 = none; <= 10
  double high = 0.2;       // hysteresis: chains must reach this gradient magnitude (image units per px); > low
  double low = 0.08;       // and continue while above this; >= 0
  double min_length_px = 3;  // chains shorter than this are dropped; >= 0
  double junction_gap_px = 2.5;  // an end this close to another chain is joined to it (Y-junctions); 0 = off
};

// Throws InputError naming `file` and the field (where + ".high") for bad values (high <= low, NaN, ...).
void check_canny_params(const CannyParams& params, const std::filesystem::path& file = {}, const std::string& where = "canny");

// Edges of a scalar image (values must be finite: the caller fills background pixels with a value that makes
// silhouettes edges). Chains come out in a fixed order (same image, same chains).
std::vector<EdgeChain> canny_chains(const Image<float>& image, const CannyParams& params);

// Edges of a three-channel image (largest-eigenvalue gradient; the direction is the eigenvector).
std::vector<EdgeChain> canny_chains(const Image<Eigen::Vector3f>& image, const CannyParams& params);

// The gradient magnitude image the detector thresholds (after smoothing), for --dump-buffers and tests.
Image<float> canny_gradient_magnitude(const Image<float>& image, double sigma_px);
Image<float> canny_gradient_magnitude(const Image<Eigen::Vector3f>& image, double sigma_px);

}  // namespace siv
