// Format detection and the read_volume / write_volume dispatch.
#include <catch2/catch.hpp>
#include <fstream>

#include "core/error.h"
#include "io/volume_io.h"
#include "support/test_paths.h"
#include "support/test_volumes.h"

using namespace siv;
using Catch::Matchers::Contains;

TEST_CASE("Formats are told by extension, then by magic bytes", "[volume-io]") {
  const auto dir = test::scratch_dir("volume_io_detect");
  REQUIRE(detect_volume_format("a.nrrd") == VolumeFormat::Nrrd);
  REQUIRE(detect_volume_format("a.NHDR") == VolumeFormat::Nrrd);
  REQUIRE(detect_volume_format("a.nii.gz") == VolumeFormat::Nifti);
  REQUIRE(detect_volume_format("a.hdr") == VolumeFormat::Nifti);
  REQUIRE(detect_volume_format("a.mhd") == VolumeFormat::MetaImage);
  REQUIRE(detect_volume_format("a.raw") == VolumeFormat::Raw);
  REQUIRE(detect_volume_format("ct/slice_%03d.png") == VolumeFormat::SliceSequence);
  REQUIRE(detect_volume_format(dir) == VolumeFormat::SliceSequence);

  const Volume v = test::make_test_volume(ScalarType::U16);
  write_volume(v, dir / "x.nrrd");
  std::filesystem::copy_file(dir / "x.nrrd", dir / "x.vol");
  REQUIRE(detect_volume_format(dir / "x.vol") == VolumeFormat::Nrrd);
  REQUIRE(same_voxels(read_volume(dir / "x.vol"), v));
  write_volume(v, dir / "y.nii");
  std::filesystem::copy_file(dir / "y.nii", dir / "y.dat");
  REQUIRE(detect_volume_format(dir / "y.dat") == VolumeFormat::Nifti);
  std::ofstream(dir / "z.dat") << "hello";
  REQUIRE_FALSE(detect_volume_format(dir / "z.dat").has_value());
  REQUIRE_THROWS_WITH(read_volume(dir / "z.dat"), Contains("z.dat") && Contains("format"));
  REQUIRE_THROWS_AS(read_volume(dir / "missing.dat"), IoError);
  REQUIRE_THROWS_WITH(write_volume(v, dir / "out.xyz"), Contains("out.xyz") && Contains("format"));
}

TEST_CASE("Raw volumes read with the caller's description", "[volume-io][raw]") {
  const auto dir = test::scratch_dir("volume_io_raw");
  const Volume v = test::make_test_volume(ScalarType::I16, {4, 3, 2});
  const auto bytes = voxel_bytes(v);
  {
    std::ofstream f(dir / "a.raw", std::ios::binary);
    f << "HEADER";
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  VolumeReadParams p;
  p.raw = RawParams{{4, 3, 2}, ScalarType::I16, ByteOrder::Little, {0.5, 0.5, 2}, {1, 2, 3}, 6, "HU"};
  const Volume r = read_volume(dir / "a.raw", p);
  REQUIRE(same_voxels(r, v));
  REQUIRE(r.spacing_mm.isApprox(Eigen::Vector3d(0.5, 0.5, 2)));
  REQUIRE(r.origin_mm.isApprox(Eigen::Vector3d(1, 2, 3)));
  p.raw->header_bytes = -1;
  REQUIRE(same_voxels(read_volume(dir / "a.raw", p), v));

  // Big-endian: the same bytes give byte-swapped values.
  p.raw->byte_order = ByteOrder::Big;
  const Volume swapped = read_volume(dir / "a.raw", p);
  const auto a = static_cast<std::uint16_t>(static_cast<std::int16_t>(v.value(2, 1, 1)));
  REQUIRE(static_cast<std::uint16_t>(static_cast<std::int16_t>(swapped.value(2, 1, 1))) ==
          static_cast<std::uint16_t>((a >> 8) | (a << 8)));

  p.raw->byte_order = ByteOrder::Little;
  p.raw->header_bytes = 0;
  REQUIRE_THROWS_WITH(read_volume(dir / "a.raw", p), Contains("a.raw") && Contains("size") && Contains("54"));
  p.raw->header_bytes = 6;
  p.raw->size = {4, 3, 3};
  REQUIRE_THROWS_WITH(read_volume(dir / "a.raw", p), Contains("truncated") || Contains("declares"));
  p.raw->size = {4, 0, 2};
  REQUIRE_THROWS_AS(read_volume(dir / "a.raw", p), InputError);
  p.raw->size = {4, 3, 2};
  p.raw->spacing_mm = {0.5, std::nan(""), 1};
  REQUIRE_THROWS_WITH(read_volume(dir / "a.raw", p), Contains("spacing"));
  p.raw->spacing_mm = {1, 1, 1};
  p.raw->size = {1 << 20, 1 << 20, 1 << 10};
  REQUIRE_THROWS_AS(read_volume(dir / "a.raw", p), ResourceError);
}
