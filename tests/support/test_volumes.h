// Small volumes with distinctive values and non-trivial geometry for I/O round-trip tests.
#pragma once

#include "volume/volume.h"

namespace siv::test {

// A volume of `type` and `size` whose samples differ voxel to voxel and reach both ends of the type's
// range (and, for floats, hold a NaN, an infinity and a denormal), with anisotropic spacing, a rotated
// direction and a non-zero origin.
Volume make_test_volume(ScalarType type, Size3 size = {5, 4, 3});

}  // namespace siv::test
