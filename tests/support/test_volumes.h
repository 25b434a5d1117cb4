// Small volumes with distinctive values and non-trivial geometry for I/O round-trip tests.
#pragma once

#include <string>
#include <utility>

#include "phantom/phantoms.h"
#include "segment/segmentation.h"
#include "volume/volume.h"

namespace siv::test {

// A volume of `type` and `size` whose samples differ voxel to voxel and reach both ends of the type's
// range (and, for floats, hold a NaN, an infinity and a denormal), with anisotropic spacing, a rotated
// direction and a non-zero origin.
Volume make_test_volume(ScalarType type, Size3 size = {5, 4, 3});

// A segmentation of `volume` with two segments: `name_a` (interest label `label_a`) holds the voxels whose
// centres lie inside ball a of `shape`, `name_b` (`label_b`) those inside ball b.
Segmentation segment_touching_spheres(const Volume& volume, const TouchingSpheres& shape, const std::string& name_a,
                                      int label_a, const std::string& name_b, int label_b);

// Two touching balls on a 64 x 40 x 40 (or `size`) grid with a one-voxel edge: ball a is segment "left ball"
// (label 1), ball b "right ball" (label 2).
std::pair<Volume, Segmentation> two_touching_balls(Size3 size = {64, 40, 40});

}  // namespace siv::test
