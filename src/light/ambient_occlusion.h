// Ambient occlusion from the G-buffers (issue 19, item 2): a screen-space obscurance estimate in the manner
// of McGuire et al., "The Alchemy Screen-Space Ambient Obscurance Algorithm" (HPG 2011): how much of the
// hemisphere above each visible point the visible surfaces around it hide, so crevices (orbits, foramina,
// sutures) come out darker than open surface facing the same way.
#pragma once

#include "camera/camera.h"
#include "gbuffer/gbuffers.h"
#include "image/image.h"

namespace siv {

// The occlusion 0..1 at every hit (0 = open, 1 = fully enclosed; 0 where there is no hit). For a hit with
// world position P and unit world normal n, the samples are the hits q at fixed offsets inside a disc of
// radius_px around it (12 directions at 4 distances, the distances at the squares of (m + 0.5) / 4 of the
// radius so that near samples (a suture's scale) outnumber far ones (an orbit's); the pattern turned per pixel
// by a fixed hash, so the result is deterministic), each with v = P_q - P:
//   occlusion = min(1, 3 / N sum_q max(0, n . v / |v| - 0.1) (1 - |v|^2 / R^2)) over |v| < R,
// R = 2 radius_px times the camera's mm per px at the look-at depth (world mm). So a plane or a convex surface
// is open (n . v <= 0), a sample far in front or behind (an occluder across a depth step) does not count, and
// the result means the same at every G-buffer size when radius_px scales with it. The estimate is then
// smoothed over each connected surface (edge_aware_blur, sigma radius_px / 4, at most 6 px) to remove the
// pattern's noise. radius_px 0 gives 0 everywhere. Cost: 48 samples a hit, then the smoothing: the default
// preset on the sample CT at 2048 px took 19.3 CPU-s with it against 13.1 without (siv render's user time,
// 2-core build machine under load). Throws Error for buffers of different sizes, InputError for radius_px
// not in 0..512.
Image<float> ambient_occlusion(const GBuffers& gbuffers, const Camera& camera, double radius_px);

}  // namespace siv
