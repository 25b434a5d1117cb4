// Tests of the MetaImage reader and writer (src/io/metaimage.cpp): round trips of every sample type in every
// layout, hand-written ITK-style headers (byte order, geometry convention, HeaderSize, LIST and numbered
// slice files), and bad input that must fail naming the file and the header key.
#include "io/metaimage.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/compression.h"
#include "io/file_io.h"
#include "support/test_paths.h"

namespace {

namespace fs = std::filesystem;
using Catch::Contains;

void write_raw(const fs::path& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  REQUIRE(f.good());
}

std::string as_string(const std::vector<std::byte>& bytes) {
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

std::string read_raw(const fs::path& path) { return as_string(siv::read_file(path)); }

// A 5 x 4 x 3 volume of `type` whose bytes run through every value (so floats hold NaNs, infinities and
// subnormals too), anisotropic spacing, a rotated direction and an origin off zero.
siv::Volume make_test_volume(siv::ScalarType type) {
  siv::Volume v;
  v.voxels = siv::make_voxel_array(type, {5, 4, 3});
  auto bytes = siv::voxel_bytes(v);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::byte>((i * 151 + 7) & 0xff);
  v.spacing_mm = {0.7, 1.3, 2.5};
  v.direction = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  v.origin_mm = {-12.5, 30.25, 7.125};
  v.unit = "HU";
  return v;
}

void check_same_geometry(const siv::Volume& a, const siv::Volume& b) {
  CHECK((a.spacing_mm - b.spacing_mm).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((a.direction - b.direction).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((a.origin_mm - b.origin_mm).cwiseAbs().maxCoeff() < 1e-9);
}

// A minimal valid LOCAL header for 2 x 2 x 2 unsigned bytes; `extra` lines go before ElementDataFile.
std::string small_header(const std::string& extra = "", const std::string& dims = "DimSize = 2 2 2\n",
                         const std::string& type = "ElementType = MET_UCHAR\n") {
  return "ObjectType = Image\nNDims = 3\n" + dims + type + extra + "ElementDataFile = LOCAL\n";
}
const std::string kEightBytes = std::string("\x01\x02\x03\x04\x05\x06\x07\x08", 8);

// The reading fails with an InputError whose message names the file and the key.
void require_input_error(const fs::path& path, const std::string& key, const std::string& also = "") {
  REQUIRE_THROWS_AS(siv::read_metaimage(path), siv::InputError);
  REQUIRE_THROWS_WITH(siv::read_metaimage(path), Contains(path.string()) && Contains(key) && Contains(also));
}

}  // namespace

TEST_CASE("MetaImage round trip: every type, .mha and .mhd, raw and compressed", "[metaimage]") {
  const fs::path dir = siv::test::scratch_dir("metaimage_round_trip");
  for (const siv::ScalarType type : siv::kAllScalarTypes)
    for (const char* ext : {".mha", ".mhd"})
      for (const bool compress : {false, true}) {
        const std::string stem = std::string(to_string(type)) + (compress ? "_z" : "_r");
        const fs::path path = dir / (stem + ext);
        INFO(path.string());
        const siv::Volume v = make_test_volume(type);
        siv::write_metaimage(v, path, compress);
        const siv::Volume r = siv::read_metaimage(path);
        CHECK(r.type() == type);
        CHECK(r.size() == v.size());
        CHECK(siv::same_voxels(r, v));
        check_same_geometry(r, v);
        CHECK(r.unit == "HU");
        CHECK(r.source_path == path);
        if (std::string(ext) == ".mhd") CHECK(fs::exists(dir / (stem + (compress ? ".zraw" : ".raw"))));
      }
  // Nothing but the finished files: 8 types x (mha + mhd + data) x 2
  CHECK(siv::test::list_dir(dir).size() == 8 * 3 * 2);
}

TEST_CASE("MetaImage writer: ITK's key order, shortest numbers, little endian", "[metaimage]") {
  const fs::path dir = siv::test::scratch_dir("metaimage_writer_keys");
  siv::Volume v;
  v.voxels = siv::Array3<std::int16_t>({3, 2, 1}, -2);
  v.spacing_mm = {0.1, 0.25, 3};
  v.origin_mm = {1.5, -2, 0.3};
  siv::write_metaimage(v, dir / "a.mhd", false);
  const std::string text = read_raw(dir / "a.mhd");
  const char* keys[] = {"ObjectType = Image\n", "NDims = 3\n", "BinaryData = True\n",
                        "BinaryDataByteOrderMSB = False\n", "CompressedData = False\n",
                        "TransformMatrix = 1 0 0 0 1 0 0 0 1\n", "Offset = 1.5 -2 0.3\n",
                        "CenterOfRotation = 0 0 0\n", "AnatomicalOrientation = RAI\n",
                        "ElementSpacing = 0.1 0.25 3\n", "DimSize = 3 2 1\n", "ElementType = MET_SHORT\n",
                        "ElementDataFile = a.raw\n"};
  std::size_t at = 0;
  for (const char* k : keys) {
    INFO(k);
    const std::size_t found = text.find(k, at);
    REQUIRE(found != std::string::npos);
    at = found;
  }
  CHECK(text.find("SIVUnit") == std::string::npos);  // no unit set
  CHECK(text.find("CompressedDataSize") == std::string::npos);
  CHECK(read_raw(dir / "a.raw") == std::string("\xfe\xff\xfe\xff\xfe\xff\xfe\xff\xfe\xff\xfe\xff", 12));

  siv::write_metaimage(v, dir / "b.mha", true);
  const std::string mha = read_raw(dir / "b.mha");
  CHECK(mha.find("CompressedData = True\nCompressedDataSize = ") != std::string::npos);
  CHECK(mha.find("ElementDataFile = LOCAL\n") != std::string::npos);
}

TEST_CASE("MetaImage: a hand-written big-endian header with ITK's direction convention", "[metaimage]") {
  const fs::path dir = siv::test::scratch_dir("metaimage_big_endian");
  // TransformMatrix lists the direction COLUMNS: axis i points along +y, axis j along -x, axis k along +z.
  const std::string header =
      "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = True\n"
      "CompressedData = False\nTransformMatrix = 0 1 0 -1 0 0 0 0 1\nOffset = 10 20 30\n"
      "CenterOfRotation = 0 0 0\nAnatomicalOrientation = ASI\nElementSpacing = 2 3 4\n"
      "DimSize = 3 2 2\nElementType = MET_SHORT\nElementDataFile = LOCAL\n";
  std::string data;
  for (int i = 0; i < 12; ++i) {
    const auto s = static_cast<std::uint16_t>(static_cast<std::int16_t>(i * 1000 - 4000));
    data.push_back(static_cast<char>(s >> 8));
    data.push_back(static_cast<char>(s & 0xff));
  }
  write_raw(dir / "be.mha", header + data);
  const siv::Volume v = siv::read_metaimage(dir / "be.mha");
  REQUIRE(v.type() == siv::ScalarType::I16);
  REQUIRE(v.size() == siv::Size3{3, 2, 2});
  for (int i = 0; i < 12; ++i) CHECK(v.value(i % 3, (i / 3) % 2, i / 6) == i * 1000 - 4000);
  const Eigen::Affine3d m = v.world_from_voxel();
  CHECK((m * Eigen::Vector3d(0, 0, 0) - Eigen::Vector3d(10, 20, 30)).norm() < 1e-12);
  CHECK((m * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(10, 22, 30)).norm() < 1e-12);  // +2 mm along y
  CHECK((m * Eigen::Vector3d(0, 1, 0) - Eigen::Vector3d(7, 20, 30)).norm() < 1e-12);   // -3 mm along x
  CHECK((m * Eigen::Vector3d(0, 0, 1) - Eigen::Vector3d(10, 20, 34)).norm() < 1e-12);  // +4 mm along z

  // Written back, the matrix comes out as the same columns
  siv::write_metaimage(v, dir / "back.mhd", false);
  CHECK(read_raw(dir / "back.mhd").find("TransformMatrix = 0 1 0 -1 0 0 0 0 1\n") != std::string::npos);
  CHECK(read_raw(dir / "back.mhd").find("AnatomicalOrientation = ALI\n") != std::string::npos);
}

TEST_CASE("MetaImage: 2D and one-time-point 4D images, synonyms, any key case, unknown keys", "[metaimage]") {
  const fs::path dir = siv::test::scratch_dir("metaimage_dims");
  SECTION("2D: one slice, spacing and origin from ElementSize and Position, Orientation as the matrix") {
    write_raw(dir / "flat.mha",
              "objecttype = Image\nNDims = 2\nDimSize = 4 2\nModality = MET_MOD_CT\nElementSize = 0.5 0.25\n"
              "Position = 3 4\nOrientation = 0 1 1 0\nelementtype = met_uchar\nElementDataFile = LOCAL\n" + kEightBytes);
    const siv::Volume v = siv::read_metaimage(dir / "flat.mha");
    CHECK(v.size() == siv::Size3{4, 2, 1});
    CHECK(v.value(3, 1, 0) == 8);
    CHECK(v.spacing_mm.isApprox(Eigen::Vector3d(0.5, 0.25, 1)));
    CHECK(v.origin_mm.isApprox(Eigen::Vector3d(3, 4, 0)));
    CHECK(v.direction.col(0).isApprox(Eigen::Vector3d(0, 1, 0)));
    CHECK(v.direction.col(1).isApprox(Eigen::Vector3d(1, 0, 0)));
  }
  SECTION("ElementSpacing wins over ElementSize") {
    write_raw(dir / "s.mha", small_header("ElementSize = 9 9 9\nElementSpacing = 1 2 3\n") + kEightBytes);
    CHECK(siv::read_metaimage(dir / "s.mha").spacing_mm.isApprox(Eigen::Vector3d(1, 2, 3)));
  }
  SECTION("4D with DimSize[3] = 1") {
    write_raw(dir / "t.mha",
              "NDims = 4\nDimSize = 2 2 2 1\nElementSpacing = 1 2 3 9\nOffset = 1 1 1 5\n"
              "TransformMatrix = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\nElementType = MET_CHAR\n"
              "ElementDataFile = LOCAL\n" + kEightBytes);
    const siv::Volume v = siv::read_metaimage(dir / "t.mha");
    CHECK(v.size() == siv::Size3{2, 2, 2});
    CHECK(v.type() == siv::ScalarType::I8);
    CHECK(v.spacing_mm.isApprox(Eigen::Vector3d(1, 2, 3)));
  }
  SECTION("MET_LONG and MET_ULONG are MetaIO's 4-byte integers") {
    write_raw(dir / "l.mha", small_header("", "DimSize = 2 1 1\n", "ElementType = MET_LONG\n") +
                                 std::string("\xff\xff\xff\xff\x02\x00\x00\x00", 8));
    const siv::Volume v = siv::read_metaimage(dir / "l.mha");
    CHECK(v.type() == siv::ScalarType::I32);
    CHECK(v.value(0, 0, 0) == -1);
    CHECK(v.value(1, 0, 0) == 2);
  }
  SECTION("SIVUnit is the sample unit") {
    write_raw(dir / "u.mha", small_header("SIVUnit = HU\n") + kEightBytes);
    CHECK(siv::read_metaimage(dir / "u.mha").unit == "HU");
  }
}

TEST_CASE("MetaImage: HeaderSize skips bytes, -1 takes the last bytes", "[metaimage]") {
  const fs::path dir = siv::test::scratch_dir("metaimage_header_size");
  const std::string junk(17, 'j');
  SECTION("positive, separate file") {
    write_raw(dir / "d.raw", junk + kEightBytes);
    write_raw(dir / "a.mhd", "NDims = 3\nDimSize = 2 2 2\nHeaderSize = 17\nElementType = MET_UCHAR\nElementDataFile = d.raw\n");
    const siv::Volume v = siv::read_metaimage(dir / "a.mhd");
    CHECK(v.value(0, 0, 0) == 1);
    CHECK(v.value(1, 1, 1) == 8);
  }
  SECTION("-1, separate file") {
    write_raw(dir / "d.raw", junk + kEightBytes);
    write_raw(dir / "a.mhd", "NDims = 3\nDimSize = 2 2 2\nHeaderSize = -1\nElementType = MET_UCHAR\nElementDataFile = d.raw\n");
    CHECK(siv::read_metaimage(dir / "a.mhd").value(1, 1, 1) == 8);
  }
  SECTION("-1, LOCAL") {
    write_raw(dir / "a.mha", small_header("HeaderSize = -1\n") + junk + kEightBytes);
    CHECK(siv::read_metaimage(dir / "a.mha").value(0, 0, 0) == 1);
  }
  SECTION("-1, LOCAL and compressed with CompressedDataSize") {
    const auto z = siv::deflate_bytes(std::as_bytes(std::span(kEightBytes.data(), 8)), siv::DeflateFormat::Zlib);
    write_raw(dir / "a.mha", small_header("HeaderSize = -1\nCompressedData = True\nCompressedDataSize = " +
                                          std::to_string(z.size()) + "\n") +
                                 junk + as_string(z));
    CHECK(siv::read_metaimage(dir / "a.mha").value(1, 0, 0) == 2);
  }
  SECTION("more than HeaderSize + data is an error") {
    write_raw(dir / "d.raw", junk + kEightBytes + "x");
    write_raw(dir / "a.mhd", "NDims = 3\nDimSize = 2 2 2\nHeaderSize = 17\nElementType = MET_UCHAR\nElementDataFile = d.raw\n");
    REQUIRE_THROWS_WITH(siv::read_metaimage(dir / "a.mhd"),
                        Contains("d.raw") && Contains("ElementDataFile") && Contains("26") && Contains("17"));
  }
  SECTION("a positive HeaderSize with LOCAL is refused") {
    write_raw(dir / "a.mha", small_header("HeaderSize = 3\n") + "xyz" + kEightBytes);
    require_input_error(dir / "a.mha", "HeaderSize");
  }
}

TEST_CASE("MetaImage: LIST of slab files and numbered slice files", "[metaimage]") {
  const fs::path dir = siv::test::scratch_dir("metaimage_lists");
  for (int z = 0; z < 3; ++z) {
    std::string slice;
    for (int i = 0; i < 4; ++i) slice.push_back(static_cast<char>(z * 10 + i));
    write_raw(dir / ("s" + std::to_string(z) + ".raw"), slice);
    char name[32];
    std::snprintf(name, sizeof name, "sl%03d.raw", z + 1);
    write_raw(dir / name, slice);
  }
  const std::string top = "ObjectType = Image\nNDims = 3\nDimSize = 2 2 3\nElementType = MET_UCHAR\n";
  auto check = [](const siv::Volume& v) {
    REQUIRE(v.size() == siv::Size3{2, 2, 3});
    for (int z = 0; z < 3; ++z) CHECK(v.value(1, 1, z) == z * 10 + 3);
  };
  SECTION("LIST 2D") {
    write_raw(dir / "l.mhd", top + "ElementDataFile = LIST 2D\ns0.raw\ns1.raw\r\n\ns2.raw\n");
    check(siv::read_metaimage(dir / "l.mhd"));
  }
  SECTION("LIST without a dimension") {
    write_raw(dir / "l.mhd", top + "ElementDataFile = LIST\ns0.raw\ns1.raw\ns2.raw");
    check(siv::read_metaimage(dir / "l.mhd"));
  }
  SECTION("LIST with one file too few") {
    write_raw(dir / "l.mhd", top + "ElementDataFile = LIST 2D\ns0.raw\ns1.raw\n");
    require_input_error(dir / "l.mhd", "ElementDataFile", "LIST names 2 files");
  }
  SECTION("pattern with min max step") {
    write_raw(dir / "p.mhd", top + "ElementDataFile = sl%03d.raw 1 3 1\n");
    check(siv::read_metaimage(dir / "p.mhd"));
  }
  SECTION("pattern with MetaIO's defaults (from 1, step 1)") {
    write_raw(dir / "p.mhd", top + "ElementDataFile = sl%03d.raw\n");
    check(siv::read_metaimage(dir / "p.mhd"));
  }
  SECTION("pattern counting down") {
    write_raw(dir / "p.mhd", top + "ElementDataFile = sl%03d.raw 3 1 -1\n");
    const siv::Volume v = siv::read_metaimage(dir / "p.mhd");
    CHECK(v.value(0, 0, 0) == 20);
    CHECK(v.value(0, 0, 2) == 0);
  }
  SECTION("compressed slices") {
    for (int z = 0; z < 3; ++z) {
      const auto bytes = siv::read_file(dir / ("s" + std::to_string(z) + ".raw"));
      siv::write_file_atomic(dir / ("c" + std::to_string(z) + ".zraw"),
                             siv::deflate_bytes(bytes, siv::DeflateFormat::Zlib));
    }
    write_raw(dir / "c.mhd", "NDims = 3\nDimSize = 2 2 3\nCompressedData = True\nElementType = MET_UCHAR\n"
                             "ElementDataFile = c%d.zraw 0 2 1\n");
    check(siv::read_metaimage(dir / "c.mhd"));
  }
  SECTION("bad patterns") {
    write_raw(dir / "p.mhd", top + "ElementDataFile = sl%03d.raw 1 4 1\n");
    require_input_error(dir / "p.mhd", "ElementDataFile", "4 files");
    write_raw(dir / "p.mhd", top + "ElementDataFile = sl%s.raw 1 3 1\n");
    require_input_error(dir / "p.mhd", "ElementDataFile", "%d");
    write_raw(dir / "p.mhd", top + "ElementDataFile = sl%d%d.raw 1 3 1\n");
    require_input_error(dir / "p.mhd", "ElementDataFile", "more than one");
    write_raw(dir / "p.mhd", top + "ElementDataFile = sl%03d.raw 1 3 0\n");
    require_input_error(dir / "p.mhd", "ElementDataFile", "zero");
    write_raw(dir / "p.mhd", top + "ElementDataFile = sl%03d.raw -9223372036854775808 9223372036854775807 1\n");
    require_input_error(dir / "p.mhd", "ElementDataFile", "overflow");
  }
}

TEST_CASE("MetaImage: bad input names the file and the key", "[metaimage]") {
  const fs::path dir = siv::test::scratch_dir("metaimage_bad_input");
  const fs::path p = dir / "bad.mha";
  SECTION("truncated LOCAL data") {
    write_raw(p, small_header() + kEightBytes.substr(0, 5));
    require_input_error(p, "ElementDataFile", "5");
    REQUIRE_THROWS_WITH(siv::read_metaimage(p), Contains("8"));
  }
  SECTION("too many LOCAL data") {
    write_raw(p, small_header() + kEightBytes + "!");
    require_input_error(p, "ElementDataFile", "9");
  }
  SECTION("truncated separate data file") {
    write_raw(dir / "d.raw", "abc");
    write_raw(dir / "bad.mhd", "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = d.raw\n");
    REQUIRE_THROWS_WITH(siv::read_metaimage(dir / "bad.mhd"),
                        Contains("d.raw") && Contains("ElementDataFile") && Contains("truncated") && Contains("3") &&
                            Contains("8"));
  }
  SECTION("truncated compressed data") {
    siv::Volume v = make_test_volume(siv::ScalarType::U16);
    siv::write_metaimage(v, p, true);
    std::string bytes = read_raw(p);
    write_raw(p, bytes.substr(0, bytes.size() - 20));
    require_input_error(p, "CompressedDataSize");
  }
  SECTION("missing ElementDataFile") {
    write_raw(p, "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n");
    require_input_error(p, "ElementDataFile", "missing");
  }
  SECTION("missing required keys") {
    write_raw(p, "DimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" + kEightBytes);
    require_input_error(p, "NDims", "missing");
    write_raw(p, "NDims = 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" + kEightBytes);
    require_input_error(p, "DimSize", "missing");
    write_raw(p, "NDims = 3\nDimSize = 2 2 2\nElementDataFile = LOCAL\n" + kEightBytes);
    require_input_error(p, "ElementType", "missing");
  }
  SECTION("repeated DimSize, and a key repeated through a synonym") {
    write_raw(p, small_header("DimSize = 2 2 2\n") + kEightBytes);
    require_input_error(p, "DimSize", "twice");
    write_raw(p, small_header("Offset = 0 0 0\nOrigin = 1 1 1\n") + kEightBytes);
    require_input_error(p, "Origin", "twice");
  }
  SECTION("negative, zero, too large and overflowing DimSize") {
    for (const char* dims : {"-4 2 2", "2 0 2", "2 2 3000000000", "99999999999999999999999 2 2", "2 2", "2 2 x"}) {
      INFO(dims);
      write_raw(p, small_header("", std::string("DimSize = ") + dims + "\n") + kEightBytes);
      require_input_error(p, "DimSize");
    }
  }
  SECTION("over the memory limit: ResourceError before the data are looked at") {
    write_raw(p, small_header("", "DimSize = 1000 1000 1000\n"));  // and no data at all
    const siv::ReadOptions small{.max_volume_bytes = 1 << 20};
    REQUIRE_THROWS_AS(siv::read_metaimage(p, small), siv::ResourceError);
    REQUIRE_THROWS_WITH(siv::read_metaimage(p, small), Contains(p.string()) && Contains("DimSize"));
    write_raw(dir / "huge.mhd", "NDims = 3\nDimSize = 2000000000 2000000000 2000000000\nElementType = MET_DOUBLE\n"
                                "ElementDataFile = absent.raw\n");
    REQUIRE_THROWS_AS(siv::read_metaimage(dir / "huge.mhd"), siv::ResourceError);
  }
  SECTION("unknown and unsupported ElementType") {
    write_raw(p, small_header("", "DimSize = 2 2 2\n", "ElementType = MET_QUATERNION\n") + kEightBytes);
    require_input_error(p, "ElementType", "MET_QUATERNION");
    write_raw(p, small_header("", "DimSize = 2 2 2\n", "ElementType = MET_LONG_LONG\n") + kEightBytes);
    require_input_error(p, "ElementType", "64-bit");
  }
  SECTION("corrupt zlib data") {
    write_raw(p, small_header("CompressedData = True\n") + "this is not a zlib stream");
    require_input_error(p, "ElementDataFile");
    siv::write_metaimage(make_test_volume(siv::ScalarType::F32), p, true);
    std::string bytes = read_raw(p);
    for (std::size_t i = bytes.size() - 40; i < bytes.size() - 10; ++i) bytes[i] = static_cast<char>(bytes[i] ^ 0x5a);
    write_raw(p, bytes);
    require_input_error(p, "ElementDataFile");
  }
  SECTION("CompressedDataSize that does not match the stream") {
    const auto z = siv::deflate_bytes(std::as_bytes(std::span(kEightBytes.data(), 8)), siv::DeflateFormat::Zlib);
    write_raw(p, small_header("CompressedData = True\nCompressedDataSize = " + std::to_string(z.size() + 1) + "\n") +
                     as_string(z));
    require_input_error(p, "CompressedDataSize", std::to_string(z.size() + 1));
  }
  SECTION("missing data file") {
    write_raw(dir / "bad.mhd", "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = gone.raw\n");
    require_input_error(dir / "bad.mhd", "ElementDataFile", "gone.raw");
  }
  SECTION("three channels") {
    write_raw(p, small_header("ElementNumberOfChannels = 3\n") + kEightBytes + kEightBytes + kEightBytes);
    require_input_error(p, "ElementNumberOfChannels", "3");
  }
  SECTION("other malformed headers") {
    write_raw(p, "ObjectType = Mesh\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
                     kEightBytes);
    require_input_error(p, "ObjectType", "Mesh");
    write_raw(p, small_header("this line has no equals sign\n") + kEightBytes);
    require_input_error(p, "line 5", "'='");
    write_raw(p, small_header("ElementSpacing = 1 nan 1\n") + kEightBytes);
    require_input_error(p, "ElementSpacing");
    write_raw(p, small_header("ElementSpacing = 1 0 1\n") + kEightBytes);
    require_input_error(p, "ElementSpacing", "zero");
    write_raw(p, small_header("ElementSpacing = 1 1\n") + kEightBytes);
    require_input_error(p, "ElementSpacing", "expected 3 values");
    write_raw(p, small_header("TransformMatrix = 1 0 0 0 1 0 0 0\n") + kEightBytes);
    require_input_error(p, "TransformMatrix", "expected 9 values");
    write_raw(p, small_header("TransformMatrix = 1 0 0 1 0 0 0 0 1\n") + kEightBytes);
    require_input_error(p, "TransformMatrix", "linearly dependent");
    write_raw(p, small_header("BinaryData = False\n") + kEightBytes);
    require_input_error(p, "BinaryData", "ASCII");
    write_raw(p, small_header("BinaryData = maybe\n") + kEightBytes);
    require_input_error(p, "BinaryData", "True or False");
    write_raw(p, small_header("BinaryDataByteOrderMSB = True\nElementByteOrderMSB = False\n") + kEightBytes);
    require_input_error(p, "ElementByteOrderMSB", "contradicts");
    write_raw(p, "NDims = 5\nDimSize = 2 2 2 1 1\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" + kEightBytes);
    require_input_error(p, "NDims", "5D");
    write_raw(dir / "x.mhd", "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = d.raw\ntrailing\n");
    require_input_error(dir / "x.mhd", "ElementDataFile", "text follows");
  }
}

TEST_CASE("MetaImage writer: a missing folder throws IoError and leaves nothing", "[metaimage]") {
  const fs::path dir = siv::test::scratch_dir("metaimage_missing_folder");
  const siv::Volume v = make_test_volume(siv::ScalarType::I16);
  for (const char* name : {"a.mha", "a.mhd"}) {
    INFO(name);
    REQUIRE_THROWS_AS(siv::write_metaimage(v, dir / "absent" / name, true), siv::IoError);
  }
  CHECK(siv::test::list_dir(dir).empty());
  REQUIRE_THROWS_AS(siv::write_metaimage(v, dir / "a.nrrd"), siv::InputError);
  REQUIRE_THROWS_AS(siv::write_metaimage(v, dir / "50%.mhd"), siv::InputError);
  CHECK(siv::test::list_dir(dir).empty());
}
