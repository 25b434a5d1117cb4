// NRRD reading and writing: round trips for every type and encoding, and the header variants real files use.
#include <catch2/catch.hpp>
#include <fstream>

#include "io/compression.h"
#include "io/file_io.h"
#include "io/nrrd.h"
#include "support/test_paths.h"
#include "support/test_volumes.h"

using namespace siv;

namespace {

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

void write_bytes(const std::filesystem::path& p, const std::string& header, std::span<const std::byte> data) {
  std::ofstream f(p, std::ios::binary);
  f << header;
  f.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
}

std::vector<std::byte> int16_bytes(std::initializer_list<int> values, bool big_endian) {
  std::vector<std::byte> out;
  for (int v : values) {
    const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(v));
    const std::byte lo{static_cast<unsigned char>(u & 0xff)}, hi{static_cast<unsigned char>(u >> 8)};
    if (big_endian) {
      out.push_back(hi);
      out.push_back(lo);
    } else {
      out.push_back(lo);
      out.push_back(hi);
    }
  }
  return out;
}

void require_same_geometry(const Volume& a, const Volume& b) {
  REQUIRE(a.spacing_mm.isApprox(b.spacing_mm, 1e-12));
  REQUIRE((a.origin_mm - b.origin_mm).norm() < 1e-12);
  REQUIRE((a.direction - b.direction).norm() < 1e-12);
}

std::string header8(const std::string& endian) {
  return "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: " + endian +
         "\nencoding: raw\nspace: left-posterior-superior\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n\n";
}

}  // namespace

TEST_CASE("NRRD round trip preserves every type, voxel and the geometry", "[nrrd]") {
  const auto dir = test::scratch_dir("nrrd_round_trip");
  const NrrdEncoding encodings[] = {NrrdEncoding::Raw, NrrdEncoding::Gzip, NrrdEncoding::Bzip2, NrrdEncoding::Ascii,
                                    NrrdEncoding::Hex};
  for (ScalarType type : kAllScalarTypes) {
    for (NrrdEncoding enc : encodings) {
      for (const char* ext : {".nrrd", ".nhdr"}) {
        const Volume v = test::make_test_volume(type);
        const auto path = dir / (std::string(to_string(type)) + "_" + std::to_string(static_cast<int>(enc)) + ext);
        write_nrrd(v, path, {enc, 6});
        const Volume r = read_nrrd(path);
        INFO(path.string());
        REQUIRE(r.type() == type);
        REQUIRE(r.size() == v.size());
        REQUIRE(same_voxels(r, v));
        require_same_geometry(r, v);
        REQUIRE(r.unit == "HU");
        REQUIRE(r.source_path == path);
      }
    }
  }
  // Nothing but the outputs: no temporaries left behind.
  for (const auto& name : test::list_dir(dir)) REQUIRE(name.find(".tmp") == std::string::npos);
}

TEST_CASE("NRRD writing is deterministic", "[nrrd]") {
  const auto dir = test::scratch_dir("nrrd_deterministic");
  const Volume v = test::make_test_volume(ScalarType::I16, {9, 8, 7});
  write_nrrd(v, dir / "a.nrrd");
  write_nrrd(v, dir / "b.nrrd");
  REQUIRE(read_file(dir / "a.nrrd") == read_file(dir / "b.nrrd"));
}

TEST_CASE("NRRD reads both byte orders", "[nrrd]") {
  const auto dir = test::scratch_dir("nrrd_endian");
  const std::initializer_list<int> values = {-1024, 3033, 0, 1, -1, 32767, -32768, 258};
  for (bool big : {false, true}) {
    const std::string header = header8(big ? "big" : "little");
    const auto path = dir / (big ? "big.nrrd" : "little.nrrd");
    write_bytes(path, header, int16_bytes(values, big));
    const Volume v = read_nrrd(path);
    std::vector<int> got;
    for (std::int64_t z = 0; z < 2; ++z)
      for (std::int64_t y = 0; y < 2; ++y)
        for (std::int64_t x = 0; x < 2; ++x) got.push_back(static_cast<int>(v.value(x, y, z)));
    REQUIRE(got == std::vector<int>(values));
  }
}

TEST_CASE("NRRD byte skip, byte skip -1 and line skip locate the data", "[nrrd]") {
  const auto dir = test::scratch_dir("nrrd_skip");
  const auto data = int16_bytes({1, 2, 3, 4, 5, 6, 7, 8}, false);
  const std::string base =
      "NRRD0004\ntype: int16\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\nspacings: 1 1 1\n";

  std::vector<std::byte> padded(5, std::byte{0x55});
  padded.insert(padded.end(), data.begin(), data.end());
  write_bytes(dir / "skip.nrrd", base + "byte skip: 5\n\n", padded);
  REQUIRE(read_nrrd(dir / "skip.nrrd").value(1, 1, 1) == 8);

  std::vector<std::byte> junk(37, std::byte{0x11});
  junk.insert(junk.end(), data.begin(), data.end());
  write_bytes(dir / "data.bin", "", junk);
  write_text(dir / "last.nhdr", base + "byte skip: -1\ndata file: data.bin\n");
  const Volume last = read_nrrd(dir / "last.nhdr");
  REQUIRE(last.value(0, 0, 0) == 1);
  REQUIRE(last.value(1, 1, 1) == 8);

  write_bytes(dir / "lines.bin", "a text line\nanother one\n", data);
  write_text(dir / "lines.nhdr", base + "line skip: 2\ndata file: ./lines.bin\n");
  REQUIRE(read_nrrd(dir / "lines.nhdr").value(0, 1, 0) == 3);

  // Line skip, then byte skip counted in the decompressed stream.
  std::vector<std::byte> decompressed(3, std::byte{0});
  decompressed.insert(decompressed.end(), data.begin(), data.end());
  write_bytes(dir / "both.gz", "header line\n", deflate_bytes(decompressed, DeflateFormat::Gzip));
  write_text(dir / "both.nhdr",
             "NRRD0005\ntype: int16\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: gzip\n"
             "line skip: 1\nbyte skip: 3\ndata file: both.gz\n");
  REQUIRE(read_nrrd(dir / "both.nhdr").value(1, 0, 1) == 6);
}

TEST_CASE("NRRD detached LIST and numbered-pattern data files", "[nrrd]") {
  const auto dir = test::scratch_dir("nrrd_multi");
  write_bytes(dir / "s0.raw", "", int16_bytes({1, 2, 3, 4}, false));
  write_bytes(dir / "s1.raw", "", int16_bytes({5, 6, 7, 8}, false));
  const std::string base = "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n";
  write_text(dir / "list.nhdr", base + "data file: LIST\ns0.raw\ns1.raw\n");
  const Volume list = read_nrrd(dir / "list.nhdr");
  REQUIRE(list.value(0, 0, 1) == 5);
  REQUIRE(list.value(1, 1, 1) == 8);
  write_text(dir / "pattern.nhdr", base + "data file: s%d.raw 0 1 1 2\n");
  const Volume pattern = read_nrrd(dir / "pattern.nhdr");
  REQUIRE(same_voxels(pattern, list));
}

TEST_CASE("NRRD geometry: RAS converts to LPS, spacings alone, 2D images", "[nrrd]") {
  const auto dir = test::scratch_dir("nrrd_geometry");
  const auto data = int16_bytes({1, 2, 3, 4, 5, 6, 7, 8}, false);
  const std::string base = "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n";

  write_bytes(dir / "ras.nrrd",
              base + "space: right-anterior-superior\nspace directions: (0.5,0,0) (0,0.7,0) (0,0,2)\n"
                     "space origin: (10,20,30)\n\n",
              data);
  const Volume ras = read_nrrd(dir / "ras.nrrd");
  const Eigen::Vector3d p = ras.world_from_voxel() * Eigen::Vector3d(1, 1, 1);
  REQUIRE(p.isApprox(Eigen::Vector3d(-10.5, -20.7, 32), 1e-12));  // RAS (10.5, 20.7, 32) in LPS
  REQUIRE(ras.spacing_mm.isApprox(Eigen::Vector3d(0.5, 0.7, 2), 1e-12));

  write_bytes(dir / "spacings.nrrd", base + "spacings: 0.25 0.5 NaN\n\n", data);
  const Volume sp = read_nrrd(dir / "spacings.nrrd");
  REQUIRE(sp.spacing_mm.isApprox(Eigen::Vector3d(0.25, 0.5, 1.0), 1e-12));
  REQUIRE(sp.direction.isIdentity(1e-12));

  write_bytes(dir / "image.nrrd",
              "NRRD0004\ntype: short\ndimension: 2\nsizes: 4 2\nendian: little\nencoding: raw\n"
              "space dimension: 2\nspace directions: (0.5,0) (0,0.5)\n\n",
              data);
  const Volume image = read_nrrd(dir / "image.nrrd");
  REQUIRE(image.size() == Size3{4, 2, 1});
  REQUIRE(image.value(3, 1, 0) == 8);

  // A 4D file whose first axis is a single-component "list" is a scalar volume.
  write_bytes(dir / "seg.nrrd",
              "NRRD0004\ntype: short\ndimension: 4\nsizes: 1 2 2 2\nendian: little\nencoding: raw\n"
              "space: left-posterior-superior\nspace directions: none (1,0,0) (0,1,0) (0,0,1)\n"
              "kinds: list domain domain domain\n\n",
              data);
  REQUIRE(read_nrrd(dir / "seg.nrrd").size() == Size3{2, 2, 2});
}

TEST_CASE("NRRD ascii data and sample units", "[nrrd]") {
  const auto dir = test::scratch_dir("nrrd_ascii");
  write_text(dir / "a.nrrd",
             "NRRD0001\n# a comment\ntype: float\ndimension: 3\nsizes: 2 1 2\nencoding: text\n"
             "sample units: mm/s\nkey with spaces:=value: with colon\n\n1.5 -2\n3e2,\n  4\n");
  const Volume v = read_nrrd(dir / "a.nrrd");
  REQUIRE(v.value(1, 0, 0) == -2.0);
  REQUIRE(v.value(0, 0, 1) == 300.0);
  REQUIRE(v.value(1, 0, 1) == 4.0);
  REQUIRE(v.unit == "mm/s");
}
