// The sample CT (share/sample/cranium.nrrd, made by tools/make_sample_ct.py from Debian's
// invesalius-examples): its size, type, geometry and values are those of Cranium.inv3's matrix.dat.
#include <catch2/catch.hpp>

#include "io/file_io.h"
#include "io/volume_io.h"
#include "support/test_paths.h"

#include <zlib.h>

using namespace siv;

TEST_CASE("The sample CT reads with the size, type, spacing and values of matrix.dat", "[sample-ct]") {
  const Volume v = read_volume(test::sample_ct_path());
  REQUIRE(v.size() == Size3{256, 256, 108});
  REQUIRE(v.type() == ScalarType::I16);
  REQUIRE(v.spacing_mm.isApprox(Eigen::Vector3d(0.9570312, 0.9570312, 1.5), 1e-9));
  // Rows run posterior to anterior (share/sample/README.md): the y axis points anterior.
  REQUIRE(v.direction.isApprox(Eigen::Vector3d(1, -1, 1).asDiagonal().toDenseMatrix(), 0));
  REQUIRE(v.origin_mm.isApprox(Eigen::Vector3d(0, 255 * 0.9570312, 0), 1e-9));
  REQUIRE(v.unit == "HU");

  // Values in Hounsfield units, voxel order as in matrix.dat (x fastest, no flips): figures read from
  // matrix.dat with numpy (a[z, y, x]).
  const ValueRange r = value_range(v);
  REQUIRE(r.min == -1024);
  REQUIRE(r.max == 2986);
  REQUIRE(v.value(0, 0, 0) == -998);
  REQUIRE(v.value(128, 128, 54) == 3);
  REQUIRE(v.value(64, 128, 54) == 675);   // a[54, 128, 64]: the skull, left of the image centre
  REQUIRE(v.value(192, 128, 54) == 1330); // a[54, 128, 192]
  const auto bytes = voxel_bytes(v);
  REQUIRE(crc32(0, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())) == 0xab70a884u);
}

TEST_CASE("The sample CT survives a round trip through every writer", "[sample-ct]") {
  const auto dir = test::scratch_dir("sample_ct_round_trip");
  const Volume v = read_volume(test::sample_ct_path());
  for (const char* name : {"ct.nrrd", "ct.nhdr", "ct.nii", "ct.nii.gz", "ct.hdr", "ct.mha", "ct.mhd"}) {
    INFO(name);
    write_volume(v, dir / name);
    const Volume r = read_volume(dir / name);
    REQUIRE(same_voxels(r, v));
    REQUIRE(r.spacing_mm.isApprox(v.spacing_mm, 1e-6));
    // NIfTI-1 stores the origin as float32: 244.04 mm comes back within about 1e-5 mm.
    REQUIRE((r.origin_mm - v.origin_mm).norm() < 2e-5);
    REQUIRE((r.direction - v.direction).norm() < 1e-6);
  }
}
