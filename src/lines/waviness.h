// A hand-drawn look for fitted curves (Winkenbach and Salesin 1994; thesis chapter 7): the whole curve is
// displaced across itself by a smooth, seeded noise of its arc length. The displacement is applied to the
// Bézier chain after fitting, node by node with each node's two handles moved rigidly with it, so joints that
// were G1 stay G1 and the fitting error is not magnified: every point moves by at most the amplitude.
#pragma once

#include "core/rng.h"
#include "lines/bezier_fit.h"

namespace siv {

struct WaveParams {
  double amplitude_px = 0;    // the largest displacement across the curve, px; >= 0 (0 = unchanged)
  double wavelength_px = 40;  // the distance along the curve between independent noise values, px; > 0
};

// The chain with every segment halved (de Casteljau, exactly the same curve) until no segment's control
// polygon is longer than `max_length_px`. Throws std::invalid_argument unless max_length_px > 0.
BezierChain subdivide(const BezierChain& chain, double max_length_px);

// The chain subdivided to a sixth of the wavelength and displaced along each node's normal by
// amplitude * n(s), n a C1 value noise in [-1, 1] of the arc length s with lattice spacing wavelength, drawn
// from `rng` (periodic along a closed chain, whose first and last node move together). Chains of fewer than two
// nodes, or amplitude 0, come back unchanged and draw nothing from rng. Throws std::invalid_argument for a
// negative or non-finite amplitude or a wavelength that is not positive and finite.
BezierChain make_wavy(const BezierChain& chain, const WaveParams& params, Pcg32& rng);

}  // namespace siv
