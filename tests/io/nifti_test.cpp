// Tests of NIfTI-1 reading and writing: round trips of every type and layout, hand-built headers (big-endian,
// scaling, sform/qform/pixdim placement), and every kind of malformed file refused naming file and field.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/byte_order.h"
#include "core/error.h"
#include "core/rng.h"
#include "io/compression.h"
#include "io/file_io.h"
#include "io/nifti.h"
#include "support/test_paths.h"

namespace {

using siv::ByteOrder;
using siv::ScalarType;
using siv::Volume;
namespace fs = std::filesystem;

// A header built by hand, field by field (nifti1.h layout), in either byte order
struct HandHeader {
  ByteOrder order = ByteOrder::Little;
  std::int32_t sizeof_hdr = 348;
  std::array<std::int16_t, 8> dim{3, 3, 4, 5, 1, 1, 1, 1};
  std::int16_t datatype = 4, bitpix = 16;  // int16
  std::array<float, 8> pixdim{1, 1, 1, 1, 0, 0, 0, 0};
  float vox_offset = 352;
  float scl_slope = 0, scl_inter = 0;
  std::int16_t qform_code = 0, sform_code = 0;
  std::array<float, 3> quatern{}, qoffset{};
  std::array<std::array<float, 4>, 3> srow{};
  std::string descrip;
  std::string magic{"n+1\0", 4};
  std::uint8_t xyzt_units = 0;
};

template <class T>
void put(std::vector<std::byte>& out, std::size_t at, T v, ByteOrder order) {
  std::array<std::byte, sizeof(T)> b;
  std::memcpy(b.data(), &v, sizeof(T));
  if (order != siv::kHostByteOrder) std::reverse(b.begin(), b.end());
  std::memcpy(out.data() + at, b.data(), sizeof(T));
}

// The 348 header bytes, plus the 4-byte extension flag when `with_extension_flag`
std::vector<std::byte> header_bytes(const HandHeader& h, bool with_extension_flag = true) {
  std::vector<std::byte> out(with_extension_flag ? 352 : 348, std::byte{0});
  const ByteOrder o = h.order;
  put(out, 0, h.sizeof_hdr, o);
  for (std::size_t i = 0; i < 8; ++i) put(out, 40 + 2 * i, h.dim[i], o);
  put(out, 70, h.datatype, o);
  put(out, 72, h.bitpix, o);
  for (std::size_t i = 0; i < 8; ++i) put(out, 76 + 4 * i, h.pixdim[i], o);
  put(out, 108, h.vox_offset, o);
  put(out, 112, h.scl_slope, o);
  put(out, 116, h.scl_inter, o);
  out[123] = static_cast<std::byte>(h.xyzt_units);
  std::memcpy(out.data() + 148, h.descrip.data(), std::min<std::size_t>(h.descrip.size(), 80));
  put(out, 252, h.qform_code, o);
  put(out, 254, h.sform_code, o);
  for (std::size_t i = 0; i < 3; ++i) {
    put(out, 256 + 4 * i, h.quatern[i], o);
    put(out, 268 + 4 * i, h.qoffset[i], o);
    for (std::size_t j = 0; j < 4; ++j) put(out, 280 + 16 * i + 4 * j, h.srow[i][j], o);
  }
  std::memcpy(out.data() + 344, h.magic.data(), 4);
  return out;
}

template <class T>
void append_samples(std::vector<std::byte>& out, const std::vector<T>& samples, ByteOrder order) {
  for (const T s : samples) {
    out.resize(out.size() + sizeof(T));
    put(out, out.size() - sizeof(T), s, order);
  }
}

// A single-file .nii: header, extension flag, then the samples
template <class T>
std::vector<std::byte> nii_bytes(const HandHeader& h, const std::vector<T>& samples) {
  std::vector<std::byte> out = header_bytes(h);
  out.resize(static_cast<std::size_t>(h.vox_offset), std::byte{0});
  append_samples(out, samples, h.order);
  return out;
}

std::vector<std::int16_t> ramp_i16(std::size_t n) {
  std::vector<std::int16_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::int16_t>(static_cast<int>(i) * 311 - 1000);
  return v;
}

// A volume of random bit patterns (NaN payloads included for floats) with a non-trivial geometry
Volume make_test_volume(ScalarType type, siv::Size3 size = {5, 4, 3}) {
  Volume v;
  v.voxels = siv::make_voxel_array(type, size);
  siv::Pcg32 rng(static_cast<std::uint64_t>(type) + 17);
  for (std::byte& b : siv::voxel_bytes(v)) b = static_cast<std::byte>(rng.next_u32() & 0xff);
  v.spacing_mm = Eigen::Vector3d(0.5, 0.75, 2.5);
  v.direction = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  v.origin_mm = Eigen::Vector3d(-98.765, 43.21, 7.5);
  v.unit = "HU";
  return v;
}

// Geometry is stored as float32: compare to 1e-6 relative to the size of the value (at least 1)
template <class A, class B>
bool close(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double tol = 1e-6) {
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!(std::abs(a(i) - b(i)) <= tol * std::max(1.0, std::abs(b(i))))) return false;
  return true;
}

void require_same_geometry(const Volume& got, const Volume& want) {
  INFO("got:\n" << siv::describe(got) << "want:\n" << siv::describe(want));
  REQUIRE(close(got.spacing_mm, want.spacing_mm));
  REQUIRE(close(got.origin_mm, want.origin_mm));
  REQUIRE(close(got.direction, want.direction));
}

fs::path write_bytes(const fs::path& dir, const std::string& name, const std::vector<std::byte>& bytes) {
  const fs::path p = dir / name;
  siv::write_file_atomic(p, bytes);
  return p;
}

}  // namespace

TEST_CASE("NIfTI round trip keeps voxels and geometry for every type and layout", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_round_trip");
  for (const std::string ext : {".nii", ".nii.gz", ".hdr"}) {
    for (const ScalarType type : siv::kAllScalarTypes) {
      CAPTURE(ext, siv::to_string(type));
      const Volume v = make_test_volume(type);
      const fs::path p = dir / (std::string("v_") + std::string(siv::to_string(type)) + ext);
      siv::write_nifti(v, p);
      const Volume r = siv::read_nifti(p);
      REQUIRE(r.type() == type);
      REQUIRE(r.size() == v.size());
      REQUIRE(siv::same_voxels(r, v));
      require_same_geometry(r, v);
      REQUIRE(r.unit == "HU");
      REQUIRE(r.source_path == p);

      // File sizes: a .nii holds 352 header bytes then the voxels; a .hdr 348, its .img the voxels alone
      const auto data_bytes = static_cast<std::uintmax_t>(v.voxel_count()) * siv::scalar_size(type);
      if (ext == ".nii") REQUIRE(fs::file_size(p) == 352 + data_bytes);
      if (ext == ".hdr") {
        REQUIRE(fs::file_size(p) == 348);
        fs::path img = p;
        img.replace_extension(".img");
        REQUIRE(fs::file_size(img) == data_bytes);
      }
    }
  }
  // Nothing but the finished files (no temporaries)
  const auto names = siv::test::list_dir(dir);
  REQUIRE(names.size() == 8 * 4);
  for (const auto& n : names) REQUIRE(n.front() != '.');
}

TEST_CASE("NIfTI round trip of a volume without unit, mirrored axes and a single slice", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_round_trip_mirrored");
  Volume v = make_test_volume(ScalarType::I16, {7, 6, 1});
  v.unit.clear();
  v.direction.col(2) = -v.direction.col(2);  // left-handed
  v.origin_mm = Eigen::Vector3d(0, 0, 0);
  siv::write_nifti(v, dir / "m.nii.gz");
  const Volume r = siv::read_nifti(dir / "m.nii.gz");
  REQUIRE(siv::same_voxels(r, v));
  require_same_geometry(r, v);
  REQUIRE(r.unit.empty());
}

TEST_CASE("NIfTI written qform places the voxels like the sform", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_qform");
  const Eigen::Matrix3d rotated =
      Eigen::AngleAxisd(2.5, Eigen::Vector3d(-1, 0.5, 2).normalized()).toRotationMatrix();
  Eigen::Matrix3d mirrored = rotated;
  mirrored.col(0) = -mirrored.col(0);
  const Eigen::Matrix3d half_turn =
      Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d(0, 1, 0)).toRotationMatrix();
  int n = 0;
  for (const Eigen::Matrix3d& dir_matrix :
       {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), rotated, mirrored, half_turn}) {
    CAPTURE(n);
    Volume v = make_test_volume(ScalarType::U8);
    v.direction = dir_matrix;
    const fs::path p = dir / ("q" + std::to_string(n++) + ".nii");
    siv::write_nifti(v, p);
    // Clear sform_code (bytes 254..255): the reader must fall back to the qform
    std::vector<std::byte> bytes = siv::read_file(p);
    bytes[254] = bytes[255] = std::byte{0};
    siv::write_file_atomic(p, bytes);
    const Volume r = siv::read_nifti(p);
    require_same_geometry(r, v);
  }
}

TEST_CASE("NIfTI sheared directions: sform exact, qform the nearest rotation", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_shear");
  Volume v = make_test_volume(ScalarType::F32);
  v.direction.col(1) = Eigen::Vector3d(0.2, 1, 0).normalized();  // not orthogonal to x
  v.direction.col(0) = Eigen::Vector3d(1, 0, 0);
  v.direction.col(2) = Eigen::Vector3d(0, 0, 1);
  siv::write_nifti(v, dir / "s.nii");
  require_same_geometry(siv::read_nifti(dir / "s.nii"), v);

  std::vector<std::byte> bytes = siv::read_file(dir / "s.nii");
  bytes[254] = bytes[255] = std::byte{0};
  siv::write_file_atomic(dir / "s.nii", bytes);
  const Volume q = siv::read_nifti(dir / "s.nii");
  REQUIRE(close(Eigen::Matrix3d(q.direction.transpose() * q.direction),
                Eigen::Matrix3d(Eigen::Matrix3d::Identity())));
  REQUIRE(close(q.spacing_mm, v.spacing_mm));
  REQUIRE(close(q.origin_mm, v.origin_mm));
}

TEST_CASE("NIfTI reads a hand-built big-endian file", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_big_endian");
  HandHeader h;
  h.order = ByteOrder::Big;
  h.sform_code = 2;
  h.srow = {{{0, -2, 0, 10}, {1.5, 0, 0, -20}, {0, 0, 3, 30}}};  // RAS: i -> +y, j -> -x
  h.descrip = "made by hand unit=HU";
  const std::vector<std::int16_t> samples = ramp_i16(3 * 4 * 5);
  const fs::path p = write_bytes(dir, "be.nii", nii_bytes(h, samples));
  const Volume r = siv::read_nifti(p);
  REQUIRE(r.type() == ScalarType::I16);
  REQUIRE(r.size() == siv::Size3{3, 4, 5});
  const auto& a = std::get<siv::Array3<std::int16_t>>(r.voxels);
  REQUIRE(std::equal(samples.begin(), samples.end(), a.data().begin(), a.data().end()));
  REQUIRE(r.unit == "HU");
  // LPS = diag(-1, -1, 1) * RAS
  REQUIRE(close(r.spacing_mm, Eigen::Vector3d(1.5, 2, 3)));
  Eigen::Matrix3d want;
  want << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  REQUIRE(close(r.direction, want));
  REQUIRE(close(r.origin_mm, Eigen::Vector3d(-10, 20, 30)));

  // float64 too, with a big-endian .hdr/.img pair
  HandHeader d = h;
  d.datatype = 64;
  d.bitpix = 64;
  d.magic = std::string("ni1\0", 4);
  d.vox_offset = 0;
  const std::vector<double> values = {1.5, -2.25, 1e300, -0.0, std::numeric_limits<double>::denorm_min()};
  d.dim = {3, 5, 1, 1, 1, 1, 1, 1};
  write_bytes(dir, "be.hdr", header_bytes(d, false));
  std::vector<std::byte> img;
  append_samples(img, values, ByteOrder::Big);
  write_bytes(dir, "be.img", img);
  const Volume f = siv::read_nifti(dir / "be.hdr");
  const auto& fa = std::get<siv::Array3<double>>(f.voxels);
  REQUIRE(std::memcmp(fa.data().data(), values.data(), values.size() * sizeof(double)) == 0);
}

TEST_CASE("NIfTI applies scl_slope and scl_inter", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_scaling");
  HandHeader h;
  h.dim = {3, 2, 2, 1, 1, 1, 1, 1};

  SECTION("uint8 scaled to float32") {
    h.datatype = 2;
    h.bitpix = 8;
    h.scl_slope = 2;
    h.scl_inter = -1;
    const Volume r =
        siv::read_nifti(write_bytes(dir, "u8.nii", nii_bytes<std::uint8_t>(h, {0, 1, 100, 255})));
    REQUIRE(r.type() == ScalarType::F32);
    const auto& a = std::get<siv::Array3<float>>(r.voxels);
    REQUIRE(std::vector<float>(a.data().begin(), a.data().end()) == std::vector<float>{-1, 1, 199, 509});
  }
  SECTION("int32 scaled to float64") {
    h.datatype = 8;
    h.bitpix = 32;
    h.scl_slope = 0.5f;
    h.scl_inter = 10;
    const Volume r = siv::read_nifti(
        write_bytes(dir, "i32.nii", nii_bytes<std::int32_t>(h, {0, -2, 2000000001, -2147483647 - 1})));
    REQUIRE(r.type() == ScalarType::F64);
    const auto& a = std::get<siv::Array3<double>>(r.voxels);
    REQUIRE(std::vector<double>(a.data().begin(), a.data().end()) ==
            std::vector<double>{10, 9, 1000000010.5, -1073741814});
  }
  SECTION("float32 with an intercept alone") {
    h.datatype = 16;
    h.bitpix = 32;
    h.scl_slope = 1;
    h.scl_inter = 5;
    const Volume r = siv::read_nifti(write_bytes(dir, "f32.nii", nii_bytes<float>(h, {0, 1.5f, -5, 2})));
    REQUIRE(r.type() == ScalarType::F32);
    const auto& a = std::get<siv::Array3<float>>(r.voxels);
    REQUIRE(std::vector<float>(a.data().begin(), a.data().end()) == std::vector<float>{5, 6.5f, 0, 7});
  }
  SECTION("slope 0, NaN, infinity or the identity leave the samples as stored") {
    h.datatype = 4;
    h.bitpix = 16;
    const std::vector<std::int16_t> samples{-7, 0, 7, 32767};
    const std::vector<std::pair<float, float>> no_scaling{
        {0.0f, 3.0f}, {std::nanf(""), 3.0f}, {std::numeric_limits<float>::infinity(), 0.0f}, {1.0f, 0.0f}};
    for (const auto& slope_inter : no_scaling) {
      CAPTURE(slope_inter.first, slope_inter.second);
      h.scl_slope = slope_inter.first;
      h.scl_inter = slope_inter.second;
      const Volume r = siv::read_nifti(write_bytes(dir, "i16.nii", nii_bytes(h, samples)));
      REQUIRE(r.type() == ScalarType::I16);
      const auto& a = std::get<siv::Array3<std::int16_t>>(r.voxels);
      REQUIRE(std::vector<std::int16_t>(a.data().begin(), a.data().end()) == samples);
    }
  }
}

TEST_CASE("NIfTI prefers the sform over the qform", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_sform_first");
  HandHeader h;
  h.sform_code = 4;  // MNI
  h.srow = {{{2, 0, 0, 1}, {0, 2, 0, 2}, {0, 0, 2, 3}}};
  h.qform_code = 1;
  h.quatern = {0, 0, 1};  // 180° about z
  h.pixdim = {1, 5, 5, 5, 0, 0, 0, 0};
  h.qoffset = {100, 100, 100};
  const Volume r = siv::read_nifti(write_bytes(dir, "both.nii", nii_bytes(h, ramp_i16(60))));
  REQUIRE(close(r.spacing_mm, Eigen::Vector3d(2, 2, 2)));
  REQUIRE(close(r.direction, Eigen::Matrix3d(Eigen::Vector3d(-1, -1, 1).asDiagonal())));
  REQUIRE(close(r.origin_mm, Eigen::Vector3d(-1, -2, 3)));
}

TEST_CASE("NIfTI qform-only file with a known rotation", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_qform_only");
  HandHeader h;
  h.qform_code = 1;
  // 90° about +z: a = cos 45°, d = sin 45°; qfac = -1 mirrors k
  h.quatern = {0, 0, static_cast<float>(std::sqrt(0.5))};
  h.pixdim = {-1, 0.5f, 0.8f, 1.25f, 0, 0, 0, 0};
  h.qoffset = {10, 20, 30};
  const Volume r = siv::read_nifti(write_bytes(dir, "q.nii", nii_bytes(h, ramp_i16(60))));
  REQUIRE(close(r.spacing_mm, Eigen::Vector3d(0.5, 0.8, 1.25)));
  // RAS columns: i -> +y, j -> -x, k -> -z; in LPS: i -> -y, j -> +x, k -> -z
  Eigen::Matrix3d want;
  want << 0, 1, 0, -1, 0, 0, 0, 0, -1;
  REQUIRE(close(r.direction, want));
  REQUIRE(close(r.origin_mm, Eigen::Vector3d(-10, -20, 30)));
}

TEST_CASE("NIfTI method-1 file takes spacing from pixdim alone", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_method1");
  HandHeader h;
  h.pixdim = {0, 1.5f, 2, 3, 0, 0, 0, 0};
  h.qoffset = {7, 8, 9};  // ignored without qform_code
  const Volume r = siv::read_nifti(write_bytes(dir, "m1.nii", nii_bytes(h, ramp_i16(60))));
  REQUIRE(close(r.spacing_mm, Eigen::Vector3d(1.5, 2, 3)));
  REQUIRE(close(r.direction, Eigen::Matrix3d(Eigen::Matrix3d::Identity())));
  REQUIRE(close(r.origin_mm, Eigen::Vector3d(0, 0, 0)));
}

TEST_CASE("NIfTI converts metres and micrometres (xyzt_units) to mm", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_units");
  HandHeader h;
  h.pixdim = {1, 500, 250, 1000, 0, 0, 0, 0};
  h.xyzt_units = 3 | 8;  // micrometres, seconds
  const Volume micro = siv::read_nifti(write_bytes(dir, "um.nii", nii_bytes(h, ramp_i16(60))));
  REQUIRE(close(micro.spacing_mm, Eigen::Vector3d(0.5, 0.25, 1)));
  h.xyzt_units = 1;  // metres, with a qform
  h.qform_code = 1;
  h.pixdim = {1, 0.001f, 0.002f, 0.003f, 0, 0, 0, 0};
  h.qoffset = {0.1f, 0.2f, 0.3f};
  const Volume metre = siv::read_nifti(write_bytes(dir, "m.nii", nii_bytes(h, ramp_i16(60))));
  REQUIRE(close(metre.spacing_mm, Eigen::Vector3d(1, 2, 3)));
  REQUIRE(close(metre.origin_mm, Eigen::Vector3d(-100, -200, 300)));
}

TEST_CASE("NIfTI pair read through the .img, and with .img.gz data", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_pair");
  const Volume v = make_test_volume(ScalarType::U16);
  siv::write_nifti(v, dir / "p.hdr");
  const Volume through_img = siv::read_nifti(dir / "p.img");
  REQUIRE(siv::same_voxels(through_img, v));
  require_same_geometry(through_img, v);
  REQUIRE(through_img.source_path == dir / "p.img");

  // Compress the data file: .hdr + .img.gz
  const auto img = siv::read_file(dir / "p.img");
  siv::write_file_atomic(dir / "p.img.gz", siv::deflate_bytes(img, siv::DeflateFormat::Gzip));
  fs::remove(dir / "p.img");
  REQUIRE(siv::same_voxels(siv::read_nifti(dir / "p.hdr"), v));
  REQUIRE(siv::same_voxels(siv::read_nifti(dir / "p.img.gz"), v));

  // Writing to an .img name writes the pair too
  siv::write_nifti(v, dir / "w.img");
  REQUIRE(fs::exists(dir / "w.hdr"));
  REQUIRE(siv::same_voxels(siv::read_nifti(dir / "w.hdr"), v));
}

TEST_CASE("NIfTI accepts 2-D images and extra dimensions of extent 1, and bytes after the voxels",
          "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_dims");
  HandHeader h;
  h.dim = {2, 3, 4, 0, 0, 0, 0, 0};
  h.pixdim = {0, 1, 1, 0, 0, 0, 0, 0};
  REQUIRE(siv::read_nifti(write_bytes(dir, "2d.nii", nii_bytes(h, ramp_i16(12)))).size() ==
          siv::Size3{3, 4, 1});
  h.dim = {5, 3, 4, 5, 1, 1, 7, 7};
  h.pixdim = {0, 1, 1, 1, 0, 0, 0, 0};
  h.vox_offset = 368;  // a multiple of 16 beyond 352: room for extensions
  std::vector<std::byte> bytes = nii_bytes(h, ramp_i16(60));
  bytes.resize(bytes.size() + 10, std::byte{0x55});
  const Volume r = siv::read_nifti(write_bytes(dir, "5d.nii", bytes));
  REQUIRE(r.size() == siv::Size3{3, 4, 5});
  const auto& a = std::get<siv::Array3<std::int16_t>>(r.voxels);
  REQUIRE(a(2, 3, 4) == ramp_i16(60).back());
}

namespace {

// Expects reading `file` to throw an InputError whose message names the file, `field` and `fragment`,
// leaving `dir` as it was.
void require_refused(const fs::path& file, const std::string& field, const std::string& fragment,
                     const siv::ReadOptions& options = {}) {
  const fs::path dir = file.parent_path();
  const auto before = siv::test::list_dir(dir);
  REQUIRE_THROWS_AS(siv::read_nifti(file, options), siv::InputError);
  REQUIRE_THROWS_WITH(siv::read_nifti(file, options), Catch::Contains(file.string()) &&
                                                          Catch::Contains(field + ": ") &&
                                                          Catch::Contains(fragment));
  REQUIRE(siv::test::list_dir(dir) == before);
}

}  // namespace

TEST_CASE("NIfTI refuses malformed headers naming the file and the field", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_bad_header");
  const std::vector<std::int16_t> samples = ramp_i16(60);
  auto refused = [&](const std::string& name, const HandHeader& h, const std::string& field,
                     const std::string& fragment) {
    CAPTURE(name);
    require_refused(write_bytes(dir, name + ".nii", nii_bytes(h, samples)), field, fragment);
  };
  HandHeader h;

  SECTION("truncated header") {
    std::vector<std::byte> bytes = nii_bytes(h, samples);
    bytes.resize(200);
    require_refused(write_bytes(dir, "short.nii", bytes), "sizeof_hdr", "348");
    require_refused(write_bytes(dir, "empty.nii", {}), "sizeof_hdr", "after 0 bytes");
  }
  SECTION("sizeof_hdr") {
    h.sizeof_hdr = 540;
    refused("nifti2", h, "sizeof_hdr", "NIfTI-2");
    h.sizeof_hdr = 1234;
    refused("size", h, "sizeof_hdr", "1234");
  }
  SECTION("magic") {
    h.magic = std::string("abc\0", 4);
    refused("magic", h, "magic", "abc");
    h.magic = std::string(4, '\0');
    refused("analyze", h, "magic", "Analyze");
  }
  SECTION("dim") {
    h.dim[0] = 7;
    refused("dim0_7", h, "dim", "dim[0] is 7");
    h.dim[0] = 1;
    refused("dim0_1", h, "dim", "dim[0] is 1");
    h.dim = {3, 3, 0, 5, 1, 1, 1, 1};
    refused("dim_zero", h, "dim", "dim[2] is 0");
    h.dim = {3, -3, 4, 5, 1, 1, 1, 1};
    refused("dim_negative", h, "dim", "dim[1] is -3");
    h.dim = {4, 3, 4, 5, 2, 1, 1, 1};
    refused("dim_time", h, "dim", "dim[4] is 2");
  }
  SECTION("datatype") {
    for (const std::int16_t code : {128, 1024, 1280, 32, 1536, 2304, 1, 0, 999}) {
      h.datatype = code;
      refused("datatype_" + std::to_string(code), h, "datatype", "datatype " + std::to_string(code));
    }
  }
  SECTION("bitpix") {
    h.bitpix = 8;
    refused("bitpix", h, "bitpix", "bitpix is 8");
  }
  SECTION("vox_offset") {
    for (const float off : {0.0f, 348.0f, -16.0f, 352.5f, std::nanf(""), 3e38f}) {
      h.vox_offset = off;
      HandHeader written = h;
      written.vox_offset = 352;  // where the samples really go
      std::vector<std::byte> bytes = nii_bytes(written, samples);
      put(bytes, 108, off, ByteOrder::Little);
      require_refused(write_bytes(dir, "off.nii", bytes), "vox_offset", "vox_offset is");
    }
  }
  SECTION("pixdim") {
    h.pixdim = {1, 1, 0, 1, 0, 0, 0, 0};
    refused("pixdim_zero", h, "pixdim", "pixdim[2] is 0");
    h.qform_code = 1;
    h.pixdim = {1, 1, 1, std::nanf(""), 0, 0, 0, 0};
    refused("pixdim_nan", h, "pixdim", "pixdim[3]");
  }
  SECTION("sform and qform") {
    h.sform_code = 1;  // all-zero srow: no axes
    refused("sform_zero", h, "srow_x", "zero length");
    h.sform_code = 0;
    h.qform_code = 1;
    h.qoffset = {0, std::numeric_limits<float>::infinity(), 0};
    refused("qoffset_inf", h, "qform", "qoffset_y");
  }
}

TEST_CASE("NIfTI refuses truncated, corrupt and incomplete data naming the file and the field", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_bad_data");
  HandHeader h;

  SECTION("truncated voxels in a .nii, .nii.gz and .img") {
    std::vector<std::byte> bytes = nii_bytes(h, ramp_i16(60));
    bytes.resize(bytes.size() - 1);
    require_refused(write_bytes(dir, "t.nii", bytes), "dim", "truncated");
    require_refused(write_bytes(dir, "t.nii.gz", siv::deflate_bytes(bytes, siv::DeflateFormat::Gzip)), "dim",
                    "truncated");
    bytes.resize(352 + 10);
    require_refused(write_bytes(dir, "t2.nii", bytes), "dim", "truncated");
    // A few bytes of gzip cannot hold a megabyte: refused before allocating
    HandHeader big = h;
    big.dim = {3, 100, 100, 100, 1, 1, 1, 1};
    require_refused(
        write_bytes(dir, "t3.nii.gz", siv::deflate_bytes(header_bytes(big), siv::DeflateFormat::Gzip)), "dim",
        "truncated");
    HandHeader pair = h;
    pair.magic = std::string("ni1\0", 4);
    pair.vox_offset = 0;
    write_bytes(dir, "t.hdr", header_bytes(pair, false));
    std::vector<std::byte> img;
    append_samples(img, ramp_i16(59), ByteOrder::Little);
    const fs::path img_path = write_bytes(dir, "t.img", img);
    const auto before = siv::test::list_dir(dir);
    REQUIRE_THROWS_WITH(siv::read_nifti(dir / "t.hdr"), Catch::Contains(img_path.string()) &&
                                                            Catch::Contains("dim: ") &&
                                                            Catch::Contains("truncated"));
    REQUIRE(siv::test::list_dir(dir) == before);
  }
  SECTION("corrupt gzip") {
    const Volume v = make_test_volume(ScalarType::I16, {32, 32, 16});
    siv::write_nifti(v, dir / "c.nii.gz");
    std::vector<std::byte> bytes = siv::read_file(dir / "c.nii.gz");
    for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 8; ++i) bytes[i] ^= std::byte{0x5a};
    require_refused(write_bytes(dir, "c.nii.gz", bytes), "gzip", "gzip");
    // Cut short: the gzip trailer (CRC and length) is missing
    siv::write_nifti(v, dir / "c.nii.gz");
    bytes = siv::read_file(dir / "c.nii.gz");
    bytes.resize(bytes.size() - 6);
    require_refused(write_bytes(dir, "cut.nii.gz", bytes), "gzip", "truncated");
  }
  SECTION("missing .img, missing .hdr") {
    HandHeader pair = h;
    pair.magic = std::string("ni1\0", 4);
    pair.vox_offset = 0;
    const fs::path hdr = write_bytes(dir, "alone.hdr", header_bytes(pair, false));
    require_refused(hdr, "magic", (dir / "alone").string() + ".img");
    std::vector<std::byte> img;
    append_samples(img, ramp_i16(60), ByteOrder::Little);
    require_refused(write_bytes(dir, "orphan.img", img), "header", (dir / "orphan").string() + ".hdr");
  }
  SECTION("a file that does not exist is an IoError") {
    REQUIRE_THROWS_AS(siv::read_nifti(dir / "none.nii"), siv::IoError);
    REQUIRE_THROWS_WITH(siv::read_nifti(dir / "none.nii"), Catch::Contains((dir / "none.nii").string()));
    REQUIRE_THROWS_AS(siv::read_nifti(dir), siv::IoError);
  }
}

TEST_CASE("NIfTI refuses volumes over the memory limit before allocating", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_limit");
  HandHeader h;
  h.datatype = 2;
  h.bitpix = 8;
  h.dim = {3, 100, 100, 100, 1, 1, 1, 1};
  const siv::ReadOptions small{.max_volume_bytes = 1000};
  const std::vector<std::byte> header = header_bytes(h);  // no voxels at all: the limit comes first
  for (const fs::path& p :
       {write_bytes(dir, "big.nii", header),
        write_bytes(dir, "big.nii.gz", siv::deflate_bytes(header, siv::DeflateFormat::Gzip))}) {
    CAPTURE(p);
    REQUIRE_THROWS_AS(siv::read_nifti(p, small), siv::ResourceError);
    require_refused(p, "dim", "1000", small);
  }

  // The largest NIfTI-1 extents (the product cannot overflow 64 bits, but no machine holds it)
  h.datatype = 64;
  h.bitpix = 64;
  h.dim = {3, 32767, 32767, 32767, 1, 1, 1, 1};
  const fs::path huge = write_bytes(dir, "huge.nii", header_bytes(h));
  REQUIRE_THROWS_AS(siv::read_nifti(huge), siv::ResourceError);

  // Scaling to float32 makes uint8 four times larger: the limit applies to the result
  h.datatype = 2;
  h.bitpix = 8;
  h.dim = {3, 10, 10, 10, 1, 1, 1, 1};
  h.scl_slope = 2;
  std::vector<std::byte> bytes = header_bytes(h);
  bytes.resize(352 + 1000, std::byte{1});
  const fs::path scaled = write_bytes(dir, "scaled.nii", bytes);
  REQUIRE(siv::read_nifti(scaled, siv::ReadOptions{.max_volume_bytes = 4000}).type() == ScalarType::F32);
  REQUIRE_THROWS_AS(siv::read_nifti(scaled, siv::ReadOptions{.max_volume_bytes = 3999}), siv::ResourceError);
  require_refused(scaled, "scl_slope", "3999", siv::ReadOptions{.max_volume_bytes = 3999});
}

TEST_CASE("NIfTI writing fails cleanly", "[nifti]") {
  const fs::path dir = siv::test::scratch_dir("nifti_write_fail");
  const Volume v = make_test_volume(ScalarType::I16);
  for (const std::string name : {"v.nii", "v.nii.gz", "v.hdr"}) {
    CAPTURE(name);
    const fs::path p = dir / "no_such_folder" / name;
    REQUIRE_THROWS_AS(siv::write_nifti(v, p), siv::IoError);
    REQUIRE_FALSE(fs::exists(dir / "no_such_folder"));
    REQUIRE(siv::test::list_dir(dir).empty());
  }
  REQUIRE_THROWS_AS(siv::write_nifti(v, dir / "v.nrrd"), siv::InputError);
  Volume wide;
  wide.voxels = siv::make_voxel_array(ScalarType::U8, {32768, 1, 1});
  REQUIRE_THROWS_WITH(siv::write_nifti(wide, dir / "wide.nii"),
                      Catch::Contains("dim: ") && Catch::Contains("32767"));
  Volume flat = make_test_volume(ScalarType::U8);
  flat.spacing_mm[2] = 0;
  REQUIRE_THROWS_WITH(siv::write_nifti(flat, dir / "flat.nii"), Catch::Contains("pixdim: "));
  REQUIRE(siv::test::list_dir(dir).empty());
}
