// Plain labelmaps with ITK-SNAP label descriptions: round trips through NRRD and NIfTI, a file as ITK-SNAP
// writes it, and bad lines named with their line number.
#include <catch2/catch.hpp>
#include <fstream>

#include "core/error.h"
#include "io/file_io.h"
#include "io/itksnap_labels.h"
#include "io/nrrd.h"
#include "support/test_paths.h"

using namespace siv;

namespace {

void write_text(const std::filesystem::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

const std::string kItksnapHeader =
    "################################################\n"
    "# ITK-SnAP Label Description File\n"
    "# File format: \n"
    "# IDX   -R-  -G-  -B-  -A--  VIS MSH  LABEL\n"
    "# Fields: \n"
    "#    IDX:   Zero-based index \n"
    "#    -R-:   Red color component (0..255)\n"
    "#    -G-:   Green color component (0..255)\n"
    "#    -B-:   Blue color component (0..255)\n"
    "#    -A-:   Label transparency (0.00 .. 1.00)\n"
    "#    VIS:   Label visibility (0 or 1)\n"
    "#    IDX:   Label mesh visibility (0 or 1)\n"
    "#  LABEL:   Label description \n"
    "################################################\n";  // 14 lines

Segmentation make_example() {
  Segmentation s;
  s.labels = Array3<std::uint16_t>({7, 6, 5}, 0);
  s.spacing_mm = {0.8, 0.8, 2.5};
  s.origin_mm = {-30, 12.5, 100};
  s.direction = Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  set_label_count(s, 6);
  const std::uint16_t skull = add_segment(s, "skull", Rgba{230 / 255.0f, 220 / 255.0f, 180 / 255.0f, 1}, 6);
  const std::uint16_t jaw = add_segment(s, "jaw", Rgba{200 / 255.0f, 40 / 255.0f, 40 / 255.0f, 0.35f}, 1);
  add_segment(s, "teeth (empty)");
  set_parent(s, jaw, skull);
  auto d = s.labels.data();
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = static_cast<std::uint16_t>(i % 11 < 4 ? 1 : i % 11 < 6 ? 2 : 0);
  return s;
}

std::string field_of_error(const std::filesystem::path& labelmap, const std::filesystem::path& description) {
  try {
    read_labelmap(labelmap, description);
  } catch (const InputError& e) {
    return e.field();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("Labelmap and ITK-SNAP description round trip through NRRD and NIfTI", "[itksnap]") {
  const auto dir = test::scratch_dir("itksnap_round_trip");
  const Segmentation s = make_example();
  for (const char* name : {"labels.nrrd", "labels.nii.gz", "labels.nii"}) {
    INFO(name);
    write_labelmap(s, dir / name, dir / "labels.txt");
    LabelmapReadReport report;
    const Segmentation back = read_labelmap(dir / name, dir / "labels.txt", {}, &report);
    CHECK(back.labels == s.labels);
    CHECK(back.segments == s.segments);  // colours are multiples of 1/255, opacity is written exactly
    CHECK(back.label_count == 6);
    CHECK(report.warnings.empty());
    CHECK((back.spacing_mm - s.spacing_mm).norm() < 1e-5);
    CHECK((back.origin_mm - s.origin_mm).norm() < 1e-4);
    CHECK((back.direction - s.direction).norm() < 1e-5);
  }
}

TEST_CASE("The description is written in ITK-SNAP's layout with SIV's extras in comments", "[itksnap]") {
  Segmentation s = make_example();
  const std::string text = itksnap_description_text(s, "labels.txt");
  CHECK(text.rfind(kItksnapHeader, 0) == 0);
  CHECK(text.find("\n    0     0    0    0        0  0  0    \"Clear Label\"\n") != std::string::npos);
  CHECK(text.find("\n    1   230  220  180        1  1  1    \"skull\"\n") != std::string::npos);
  CHECK(text.find("\n    2   200   40   40     0.35  1  1    \"jaw\"\n") != std::string::npos);
  CHECK(text.find("\n# SIV: label_count=6\n") != std::string::npos);
  CHECK(text.find("\n# SIV: segment=2 interest_label=1 parent=1\n") != std::string::npos);
  s.segments[0].name = "the \"skull\"";
  CHECK_THROWS_AS(itksnap_description_text(s, "labels.txt"), InputError);
}

TEST_CASE("A description file as ITK-SNAP writes it is read, with defaults for what it lacks", "[itksnap]") {
  const auto dir = test::scratch_dir("itksnap_hand_written");
  write_text(dir / "label_descriptions.txt",
             kItksnapHeader +
                 "    0     0    0    0        0  0  0    \"Clear Label\"\n"
                 "    1   255    0    0        1  1  1    \"Label 1\"\n"
                 "    2     0  255    0      0.5  1  0    \"Inner ear\"\r\n"
                 "    6   255    0  255        1  0  1    \"Label 6\"\n"
                 "    9     0    0  255        1  1  1    \"\"\n");
  Volume v;
  Array3<std::uint8_t> a({4, 4, 4}, 0);
  a(0, 0, 0) = 1;
  a(1, 0, 0) = 2;
  a(2, 2, 2) = 4;  // not described
  v.voxels = a;
  write_nrrd(v, dir / "seg.nrrd");
  LabelmapReadReport report;
  const Segmentation s = read_labelmap(dir / "seg.nrrd", dir / "label_descriptions.txt", {}, &report);
  REQUIRE(s.segments.size() == 5);
  CHECK(s.segments[0].id == 1);
  CHECK(s.segments[0].name == "Label 1");
  CHECK(s.segments[0].colour_rgba == Rgba{1, 0, 0, 1});
  CHECK(s.segments[0].interest_label == 3);
  CHECK(s.segments[1].name == "Inner ear");
  CHECK(s.segments[1].colour_rgba[3] == 0.5f);
  CHECK(s.segments[2].id == 6);  // described but empty: still a segment
  CHECK(s.segments[3].name == "Label 9");  // an empty name gets ITK-SNAP's default
  CHECK(s.segments[4].id == 4);
  CHECK(s.segments[4].name == "Segment_4");
  REQUIRE(report.warnings.size() == 1);
  CHECK(report.warnings[0].find("no line in the description") != std::string::npos);
  CHECK(s.labels(2, 2, 2) == 4);

  // Without a description every value becomes a segment.
  const Segmentation bare = read_labelmap(dir / "seg.nrrd");
  REQUIRE(bare.segments.size() == 3);
  CHECK(bare.segments[2].name == "Segment_4");
}

TEST_CASE("Bad description lines are named with their line number", "[itksnap]") {
  const auto dir = test::scratch_dir("itksnap_bad");
  Volume v;
  v.voxels = Array3<std::uint8_t>({2, 2, 2}, 0);
  write_nrrd(v, dir / "seg.nrrd");
  const std::string good = "    1   255    0    0        1  1  1    \"a\"\n";  // line 15
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"    2   256    0    0        1  1  1    \"b\"\n", "line 16"},
      {"    2   255    0    0      1.5  1  1    \"b\"\n", "line 16"},
      {"    2   255    0    0        1  2  1    \"b\"\n", "line 16"},
      {"    2   255    0    0        1  1       \"b\"\n", "line 16"},
      {"    2   255    0    0        1  1  1    b\n", "line 16"},
      {"    2   255    0    0        1  1  1    \"b\n", "line 16"},
      {"    2   255    0    0        1  1  1    \"b\" extra\n", "line 16"},
      {"    1   255    0    0        1  1  1    \"again\"\n", "line 16"},
      {"70000   255    0    0        1  1  1    \"b\"\n", "line 16"},
      {"   x2   255    0    0        1  1  1    \"b\"\n", "line 16"},
      {"\n# a comment\n# SIV: segment=1 colour=red\n", "line 18"},
      {"# SIV: segment=5 interest_label=2\n", "line 16"},
      {"# SIV: segment=1 interest_label=6\n", "line 16"},  // above the default count 5
      {"# SIV: segment=1 parent=1\n", "line 16"},
      {"# SIV: segment=1 parent=3\n", "line 16"},
      {"# SIV: label_count=0\n", "line 16"},
      {"# SIV: interest_label=2\n", "line 16"},
      {"# SIV: segment=1\n# SIV: segment=1\n", "line 17"},
  };
  int n = 0;
  for (const auto& [line, field] : cases) {
    INFO(line);
    const auto p = dir / ("bad" + std::to_string(n++) + ".txt");
    write_text(p, kItksnapHeader + good + line);
    CHECK(field_of_error(dir / "seg.nrrd", p) == field);
  }
  CHECK(field_of_error(dir / "seg.nrrd", dir / "bad0.txt") == "line 16");
  try {
    read_labelmap(dir / "seg.nrrd", dir / "bad0.txt");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == (dir / "bad0.txt").string() + ": line 16: -R- must lie in 0..255, found 256");
  }
}

TEST_CASE("A labelmap whose values do not fit uint16 is refused", "[itksnap]") {
  const auto dir = test::scratch_dir("itksnap_values");
  Volume v;
  Array3<std::int32_t> a({2, 2, 2}, 0);
  a(1, 1, 1) = 70000;
  v.voxels = a;
  write_nrrd(v, dir / "big.nrrd");
  CHECK(field_of_error(dir / "big.nrrd", dir / "none.txt") == "data");
  Array3<float> f({2, 2, 2}, 0);
  f(0, 1, 0) = 2.5f;
  v.voxels = f;
  write_nrrd(v, dir / "fraction.nrrd");
  CHECK_THROWS_AS(read_labelmap(dir / "fraction.nrrd"), InputError);
  f(0, 1, 0) = 2;
  v.voxels = f;
  write_nrrd(v, dir / "whole.nrrd");
  CHECK(read_labelmap(dir / "whole.nrrd").segments.size() == 1);
}
