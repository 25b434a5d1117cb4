// Tests of src/io/dicom: real DICOM made by others (pydicom's test files) read to the same values and
// positions pydicom gives; the sample CT written as a DICOM series by tools/make_dicom_series.py (shuffled
// names, unsigned storage with an intercept, reverse order, a localizer beside it) read back voxel for voxel;
// every bad input refused naming the file and the tag.
#include "io/dicom.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/warnings.h"
#include "io/output_transaction.h"
#include "io/volume_io.h"
#include "support/test_paths.h"

namespace {

namespace fs = std::filesystem;
using Catch::Contains;
using siv::DicomParams;
using siv::InputError;
using siv::read_dicom;
using siv::Volume;

const fs::path kPydicomFiles = "/usr/lib/python3/dist-packages/pydicom/data/test_files";

// Runs tools/make_dicom_series.py with Debian's python (pydicom, numpy); returns its stdout.
std::string run_fixture(const std::string& args, const fs::path& scratch) {
  const fs::path out = scratch / "fixture.out";
  const std::string command = "/usr/bin/python3 " + std::string(SIV_SOURCE_DIR) + "/tools/make_dicom_series.py " +
                              args + " > '" + out.string() + "' 2> '" + (scratch / "fixture.err").string() + "'";
  const int rc = std::system(command.c_str());
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  INFO(command);
  REQUIRE(rc == 0);
  return text.str();
}

// pydicom's view of each file (one JSON object a line): rescaled values, positions, orientation, spacing.
std::vector<nlohmann::json> pydicom_view(const std::vector<fs::path>& files, const fs::path& scratch) {
  std::string args = "pixels";
  for (const fs::path& f : files) args += " '" + f.string() + "'";
  std::vector<nlohmann::json> out;
  std::istringstream lines(run_fixture(args, scratch));
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  REQUIRE(out.size() == files.size());
  return out;
}

// One plane as pydicom sees it.
struct PydicomPlane {
  Eigen::Vector3d position;
  std::vector<double> values;  // rows x columns, row-major
};

// Requires that SIV's volume holds pydicom's planes, sorted along the normal, at pydicom's positions, with
// pydicom's orientation and spacing, value for value.
void require_same_as_pydicom(const Volume& v, const std::vector<nlohmann::json>& view) {
  const auto& o = view.front()["orientation"];
  // DS values carry a few digits: SIV normalises the directions it is given.
  const Eigen::Vector3d r = Eigen::Vector3d(o[0], o[1], o[2]).normalized();
  const Eigen::Vector3d c = Eigen::Vector3d(o[3], o[4], o[5]).normalized();
  const Eigen::Vector3d n = r.cross(c).normalized();
  const std::int64_t rows = view.front()["rows"], columns = view.front()["columns"];
  std::vector<PydicomPlane> planes;
  for (const auto& e : view) {
    const std::int64_t frames = e["frames"];
    REQUIRE(e["positions"].size() == static_cast<std::size_t>(frames));
    for (std::int64_t f = 0; f < frames; ++f) {
      PydicomPlane p;
      const auto& pos = e["positions"][static_cast<std::size_t>(f)];
      p.position = Eigen::Vector3d(pos[0], pos[1], pos[2]);
      const auto& values = e["values"];
      for (std::int64_t i = 0; i < rows * columns; ++i)
        p.values.push_back(values[static_cast<std::size_t>(f * rows * columns + i)]);
      planes.push_back(std::move(p));
    }
  }
  std::sort(planes.begin(), planes.end(),
            [&](const PydicomPlane& a, const PydicomPlane& b) { return n.dot(a.position) < n.dot(b.position); });
  REQUIRE(v.size() == siv::Size3{columns, rows, static_cast<std::int64_t>(planes.size())});
  REQUIRE((v.direction.col(0) - r).norm() < 1e-6);
  REQUIRE((v.direction.col(1) - c).norm() < 1e-6);
  REQUIRE((v.direction.col(2) - n).norm() < 1e-6);
  const auto& spacing = view.front()["spacing"];
  REQUIRE(v.spacing_mm.x() == Approx(static_cast<double>(spacing[1])));
  REQUIRE(v.spacing_mm.y() == Approx(static_cast<double>(spacing[0])));
  const Eigen::Affine3d world_from_voxel = v.world_from_voxel();
  std::int64_t differ = 0;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    const Eigen::Vector3d corner = world_from_voxel * Eigen::Vector3d(0, 0, static_cast<double>(k));
    INFO("slice " << k);
    REQUIRE((corner - planes[k].position).norm() < 1e-3);
    for (std::int64_t y = 0; y < rows; ++y)
      for (std::int64_t x = 0; x < columns; ++x)
        if (std::abs(v.value(x, y, static_cast<std::int64_t>(k)) - planes[k].values[static_cast<std::size_t>(y * columns + x)]) > 1e-3)
          ++differ;
  }
  REQUIRE(differ == 0);
}

std::vector<fs::path> files_of(const fs::path& folder) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(folder)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("DICOM: pydicom's CT5N series reads as pydicom reads it", "[dicom]") {
  const fs::path scratch = siv::test::scratch_dir("dicom_pydicom_series");
  const fs::path folder = kPydicomFiles / "dicomdirtests" / "98892001" / "CT5N";
  REQUIRE(siv::detect_volume_format(folder) == siv::VolumeFormat::Dicom);
  const Volume v = siv::read_volume(folder);
  require_same_as_pydicom(v, pydicom_view(files_of(folder), scratch));
  REQUIRE(v.unit == "HU");
  REQUIRE(v.spacing_mm.z() == Approx(2.5));
}

TEST_CASE("DICOM: pydicom's MR700 is radial: refused as a series, each slice read as pydicom reads it", "[dicom]") {
  // The seven MR700 images turn about the z axis (row directions 0.65,0.76,0 / 0.96,0.28,0 / ...): one
  // series, but no volume, which is the "mixed orientations" refusal on real data.
  const fs::path scratch = siv::test::scratch_dir("dicom_pydicom_mr700");
  const fs::path folder = kPydicomFiles / "dicomdirtests" / "98892003" / "MR700";
  REQUIRE_THROWS_WITH(siv::read_volume(folder), Contains("MR700/4528") && Contains("MR700/4467") &&
                                                    Contains("ImageOrientationPatient (0020,0037): differs"));
  for (const fs::path& file : files_of(folder)) {
    INFO(file);
    const Volume v = siv::read_volume(file);
    require_same_as_pydicom(v, pydicom_view({file}, scratch));
    REQUIRE(v.unit.empty());
  }
}

TEST_CASE("DICOM: pydicom's 77654033/CT2 has uneven gaps: refused, or resampled to the finest gap", "[dicom]") {
  // Slices at z = -99.48, 103.02, 104.27, 105.52 mm: a 202.5 mm gap, then 1.25 mm ones.
  const fs::path folder = kPydicomFiles / "dicomdirtests" / "77654033" / "CT2";
  REQUIRE_THROWS_WITH(read_dicom(folder), Contains("CT2/17106") && Contains("CT2/17136") && Contains("202.5 mm") &&
                                              Contains("--resample-uneven"));
  DicomParams p;
  p.resample_uneven = true;
  const Volume v = read_dicom(folder, p);
  REQUIRE(v.size().z == 165);
  REQUIRE(v.spacing_mm.z() == Approx(1.25));
  REQUIRE(v.origin_mm.z() == Approx(-99.48));
  // The last three slices are the files' own (their gaps are the finest).
  const Volume last = read_dicom(folder / "17196");
  for (std::int64_t y = 0; y < 16; ++y)
    for (std::int64_t x = 0; x < 16; ++x) REQUIRE(v.value(x, y, 164) == last.value(x, y, 0));
}

TEST_CASE("DICOM: single files, compressed and multi-frame, equal pydicom's pixel arrays", "[dicom]") {
  const fs::path scratch = siv::test::scratch_dir("dicom_pydicom_files");
  // file SIV reads, file pydicom decodes (the same image; pydicom here has no JPEG-LS decoder)
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"CT_small.dcm", "CT_small.dcm"},
      {"MR_small.dcm", "MR_small.dcm"},
      {"MR_small_RLE.dcm", "MR_small_RLE.dcm"},
      {"MR_small_jp2klossless.dcm", "MR_small_jp2klossless.dcm"},
      {"MR_small_jpeg_ls_lossless.dcm", "MR_small.dcm"},
      {"MR_small_bigendian.dcm", "MR_small_bigendian.dcm"},
      {"MR_small_implicit.dcm", "MR_small_implicit.dcm"},
      {"rtdose.dcm", "rtdose.dcm"},          // legacy multi-frame, 32-bit, GridFrameOffsetVector
      {"rtdose_rle.dcm", "rtdose.dcm"},
      {"rtdose_expb.dcm", "rtdose_expb.dcm"},      // 32-bit samples, explicit VR big endian
      {"MR_small_expb.dcm", "MR_small_expb.dcm"},
      {"rtdose_1frame.dcm", "rtdose_1frame.dcm"},  // FrameIncrementPointer, no NumberOfFrames (GDCM's
                                                   // ImageHelper asserted on it)
  };
  for (const auto& [siv_file, pydicom_file] : cases) {
    INFO(siv_file);
    const Volume v = siv::read_volume(kPydicomFiles / siv_file);
    require_same_as_pydicom(v, pydicom_view({kPydicomFiles / pydicom_file}, scratch));
  }
  const Volume ct = read_dicom(kPydicomFiles / "CT_small.dcm");
  REQUIRE(ct.unit == "HU");
  REQUIRE(ct.type() == siv::ScalarType::I16);
}

TEST_CASE("DICOM: an enhanced multi-frame file is ordered by its per-frame positions", "[dicom]") {
  const fs::path scratch = siv::test::scratch_dir("dicom_enhanced");
  run_fixture("enhanced '" + (scratch / "enhanced.dcm").string() + "'", scratch);
  const Volume v = read_dicom(scratch / "enhanced.dcm");
  require_same_as_pydicom(v, pydicom_view({scratch / "enhanced.dcm"}, scratch));
  REQUIRE(v.spacing_mm.z() == Approx(1.25));
  // Sagittal frames: the normal (row x column) is -x, so the first slice is the one at x = -5.
  REQUIRE(v.origin_mm.x() == Approx(-5.0));
  REQUIRE(v.unit == "HU");
  // HU = 100 k + 10 y + x with k the frame's place along x: the intercept undid the +1024 storage.
  REQUIRE(v.value(3, 2, 4) == 100 * 4 + 10 * 2 + 3);
}

TEST_CASE("DICOM: a DICOMDIR reads the series its records name, like the folder", "[dicom]") {
  const fs::path dicomdir = kPydicomFiles / "dicomdirtests" / "DICOMDIR";
  REQUIRE(siv::detect_volume_format(dicomdir) == siv::VolumeFormat::Dicom);
  const auto series = siv::list_dicom_series(dicomdir);
  REQUIRE(series.size() >= 8);
  REQUIRE_THROWS_WITH(read_dicom(dicomdir), Contains("DICOMDIR") && Contains("--series") && Contains("700"));
  DicomParams p;
  p.series = "5";
  const Volume a = read_dicom(dicomdir, p);
  const Volume b = read_dicom(kPydicomFiles / "dicomdirtests" / "98892001" / "CT5N");
  REQUIRE(siv::same_voxels(a, b));
  REQUIRE(a.world_from_voxel().matrix().isApprox(b.world_from_voxel().matrix()));
}

TEST_CASE("DICOM: the sample CT written as a series reads back voxel for voxel in HU", "[dicom]") {
  const fs::path scratch = siv::test::scratch_dir("dicom_sample_ct");
  const fs::path folder = scratch / "ct";
  run_fixture("sample '" + siv::test::sample_ct_path().string() + "' '" + folder.string() + "'", scratch);
  const Volume nrrd = siv::read_volume(siv::test::sample_ct_path());

  // Two series: the localizer (1) and the CT (2); reading needs a choice.
  const auto series = siv::list_dicom_series(folder);
  REQUIRE(series.size() == 2);
  REQUIRE(series[0].number == "1");
  REQUIRE(series[0].slice_count == 3);
  REQUIRE(series[1].number == "2");
  REQUIRE(series[1].slice_count == 108);
  REQUIRE(series[1].slice_gap_mm == Approx(1.5));
  const std::string listing = siv::describe_dicom_series(series);
  REQUIRE_THAT(listing, Contains("Localizer") && Contains("Cranium 1.5 mm") && Contains("256 x 256 x 108"));
  REQUIRE_THROWS_WITH(read_dicom(folder), Contains(folder.string()) && Contains("--series") &&
                                              Contains("2 series") && Contains("Localizer"));
  DicomParams localizer;
  localizer.series = "1";
  REQUIRE_THROWS_WITH(read_dicom(folder, localizer), Contains("ImageOrientationPatient (0020,0037)") && Contains("LOC0"));
  DicomParams unknown;
  unknown.series = "7";
  REQUIRE_THROWS_WITH(read_dicom(folder, unknown), Contains("--series") && Contains("\"7\""));

  siv::VolumeReadParams params;
  params.dicom.series = "2";
  const Volume v = siv::read_volume(folder, params);
  REQUIRE(v.unit == "HU");
  REQUIRE(v.type() == siv::ScalarType::I16);  // u16 storage + intercept -1024: int16 holds the result
  REQUIRE(v.size() == nrrd.size());
  REQUIRE(v.spacing_mm.isApprox(nrrd.spacing_mm, 1e-6));
  // The file's IOP (1,0,0 / 0,-1,0) makes the normal -z: SIV's slice 0 is the NRRD's top slice, and every
  // voxel sits at the same world position with the same HU.
  const Eigen::Affine3d nrrd_from_dicom = nrrd.world_from_voxel().inverse() * v.world_from_voxel();
  REQUIRE(nrrd_from_dicom.matrix().isApprox(
      (Eigen::Matrix4d() << 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 107, 0, 0, 0, 1).finished(), 1e-6));
  std::int64_t differ = 0;
  const siv::Size3 s = v.size();
  for (std::int64_t z = 0; z < s.z; ++z)
    for (std::int64_t y = 0; y < s.y; ++y)
      for (std::int64_t x = 0; x < s.x; ++x)
        if (v.value(x, y, z) != nrrd.value(x, y, s.z - 1 - z)) ++differ;
  REQUIRE(differ == 0);

  // By UID too, and every file read is an input of the command's transaction.
  DicomParams by_uid;
  by_uid.series = series[1].uid;
  siv::OutputTransaction tx(true);
  REQUIRE(siv::same_voxels(read_dicom(folder, by_uid), v));
  REQUIRE_THROWS_WITH(tx.add_output(folder / "IM0007"), Contains("IM0007") && Contains("input"));
}

TEST_CASE("DICOM: uneven gaps are refused naming both files, or resampled to the finest gap", "[dicom]") {
  const fs::path scratch = siv::test::scratch_dir("dicom_uneven");
  run_fixture("bad uneven '" + (scratch / "s").string() + "'", scratch);
  REQUIRE_THROWS_WITH(read_dicom(scratch / "s"), Contains("s2.dcm") && Contains("s3.dcm") && Contains("4 mm") &&
                                                     Contains("ImagePositionPatient (0020,0032)") &&
                                                     Contains("--resample-uneven"));
  DicomParams p;
  p.resample_uneven = true;
  const Volume v = read_dicom(scratch / "s", p);
  // Positions 30, 32, 34, 38 mm: five slices 2 mm apart, the fourth halfway between the last two files.
  REQUIRE(v.size() == siv::Size3{6, 5, 5});
  REQUIRE(v.spacing_mm.z() == Approx(2.0));
  for (std::int64_t k = 0; k < 5; ++k) {
    const double file_z = k <= 2 ? 100.0 * static_cast<double>(k) : (k == 3 ? 250.0 : 300.0);
    REQUIRE(v.value(4, 3, k) == file_z + 10 * 3 + 4 - 1000);
  }
}

TEST_CASE("DICOM: each bad input names the file and the tag", "[dicom]") {
  const fs::path scratch = siv::test::scratch_dir("dicom_bad");
  run_fixture("small '" + (scratch / "good").string() + "'", scratch);
  const Volume good = read_dicom(scratch / "good");
  REQUIRE(good.size() == siv::Size3{6, 5, 4});
  REQUIRE(good.value(5, 4, 3) == 300 + 40 + 5 - 1000);
  REQUIRE(good.spacing_mm.isApprox(Eigen::Vector3d(0.5, 0.8, 2.0)));
  REQUIRE(good.origin_mm.isApprox(Eigen::Vector3d(10, 20, 30)));

  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"missing-position", "s1.dcm", "ImagePositionPatient (0020,0032): is missing"},
      {"malformed-position", "s1.dcm", "ImagePositionPatient (0020,0032): holds \"10\\20\""},
      {"malformed-orientation", "s1.dcm", "ImageOrientationPatient (0020,0037)"},
      {"mixed-orientations", "s1.dcm", "ImageOrientationPatient (0020,0037): differs"},
      {"mixed-sizes", "s2.dcm", "Rows (0028,0010)"},
      {"duplicate-position", "s2.dcm", "ImagePositionPatient (0020,0032): the same position as"},
      {"colour", "s1.dcm", "PhotometricInterpretation (0028,0004)"},
      {"truncated", "s1.dcm", "PixelData (7FE0,0010)"},
      {"tilt", "s1.dcm", "GantryDetectorTilt (0018,1120)"},
      {"missing-spacing", "s1.dcm", "PixelSpacing (0028,0030)"},
  };
  for (const auto& [kind, file, tag] : cases) {
    INFO(kind);
    const fs::path folder = scratch / kind;
    run_fixture("bad " + kind + " '" + folder.string() + "'", scratch);
    REQUIRE_THROWS_AS(read_dicom(folder), InputError);
    REQUIRE_THROWS_WITH(read_dicom(folder), Contains((folder / file).string()) && Contains(tag));
  }
  // pydicom's own truncated file and a real colour image.
  REQUIRE_THROWS_WITH(read_dicom(kPydicomFiles / "MR_truncated.dcm"),
                      Contains("MR_truncated.dcm") && Contains("PixelData (7FE0,0010)"));
  REQUIRE_THROWS_WITH(read_dicom(kPydicomFiles / "SC_rgb_rle.dcm"),
                      Contains("SC_rgb_rle.dcm") && Contains("PhotometricInterpretation (0028,0004)") && Contains("RGB"));
}

TEST_CASE("DICOM: a folder with no DICOM image is refused, and stray files are left out with a warning", "[dicom]") {
  const fs::path scratch = siv::test::scratch_dir("dicom_folder");
  run_fixture("small '" + (scratch / "s").string() + "'", scratch);
  std::ofstream(scratch / "s" / "notes.txt") << "not DICOM\n";
  std::vector<siv::Warning> warnings;
  {
    siv::ScopedWarningSink sink([&](const siv::Warning& w) { warnings.push_back(w); });
    REQUIRE(read_dicom(scratch / "s").size().z == 4);
  }
  REQUIRE(warnings.size() == 1);
  REQUIRE_THAT(warnings[0].message, Contains("notes.txt"));
  fs::create_directories(scratch / "empty");
  std::ofstream(scratch / "empty" / "a.dcm") << "not DICOM either\n";
  REQUIRE_THROWS_WITH(read_dicom(scratch / "empty"), Contains("empty") && Contains("holds no DICOM image"));
}

TEST_CASE("DICOM: declared element lengths are checked before GDCM allocates them", "[dicom]") {
  const fs::path scratch = siv::test::scratch_dir("dicom_lengths");
  // A file the fuzzer found: 800 bytes whose element claims about 3 GB; GDCM allocated it before reading.
  // The seed's first byte picks the fuzzer's file name; the rest is the file.
  std::ifstream seed(fs::path(SIV_SOURCE_DIR) / "fuzz/corpus/dicom/oom_fixed", std::ios::binary);
  REQUIRE(seed);
  std::string bytes((std::istreambuf_iterator<char>(seed)), std::istreambuf_iterator<char>());
  REQUIRE(bytes.size() > 132);
  const fs::path file = scratch / "huge_length.dcm";
  std::ofstream(file, std::ios::binary) << bytes.substr(1);
  CHECK_THROWS_WITH(siv::read_dicom(file), Catch::Contains(file.string()) && Catch::Contains("(") &&
                                               Catch::Contains(","));
  // A header cut short (GDCM asserted on it): a clear error too.
  std::ofstream(scratch / "short.dcm", std::ios::binary) << bytes.substr(1, 300) << std::string(3, '\x10');
  CHECK_THROWS_AS(siv::read_dicom(scratch / "short.dcm"), siv::InputError);
}
