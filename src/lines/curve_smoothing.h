// Smoothing a traced curve on the image plane within a stated tolerance (issue 17, item 1): the lumps that an
// iso-surface shows where it crosses thick CT slices obliquely (a wavelength of a few mm, tens of um on the page)
// are removed, real features larger than the tolerance keep all but the tolerance of their size, and corners
// are not rounded. A Gaussian along the arc length, applied twice and combined as 2 G p - G G p ("twicing",
// Tukey 1977) so that a curve's own curvature is kept to second order; each point then moves at most
// `tolerance_px` from where it was traced.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace siv {

struct CurveSmoothingParams {
  double sigma_px = 0;          // Gaussian standard deviation along the curve, px; 0 = no smoothing; >= 0
  double tolerance_px = 0;      // no point moves farther than this from its traced position, px; >= 0
  double corner_angle_deg = 50; // a turn sharper than this over 2 px either side is a corner, kept sharp; 0..180
};

// The smoothed points, one per input point. Corners and the ends of an open curve stay where they are; the
// curve is continued across them by point reflection, so straight lines stay straight up to their ends. A closed
// curve without corners is smoothed around its closing segment. Throws std::invalid_argument for negative or
// non-finite parameters or non-finite points.
std::vector<Eigen::Vector2d> smooth_curve(const std::vector<Eigen::Vector2d>& points, bool closed,
                                          const CurveSmoothingParams& params);

}  // namespace siv
