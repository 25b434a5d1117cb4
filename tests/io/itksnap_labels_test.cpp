// Plain labelmaps with ITK-SNAP label descriptions: round trips through NRRD and NIfTI, a file as ITK-SNAP
// writes it, and bad lines named with their line number.
#include <catch2/catch.hpp>
#include <fstream>

#include "core/error.h"
#include "io/file_io.h"
#include "io/itksnap_labels.h"
#include "io/nrrd.h"
#include "io/segmentation_file.h"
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

TEST_CASE("The description file's name beside a labelmap", "[itksnap]") {
  CHECK(labelmap_description_path("out/head.nrrd") == "out/head_labels.txt");
  CHECK(labelmap_description_path("head.nii.gz") == "head_labels.txt");
  CHECK(labelmap_description_path("HEAD.NII") == "HEAD_labels.txt");
  CHECK(labelmap_description_path("head.mha") == "head_labels.txt");
  CHECK(labelmap_description_path("head") == "head_labels.txt");
}

TEST_CASE("read_segmentation_file reads a labelmap's description back from beside it", "[itksnap]") {
  const auto dir = test::scratch_dir("itksnap_beside");
  const Segmentation s = make_example();
  Volume v;
  v.voxels = Array3<std::int16_t>(s.labels.size(), 0);
  v.spacing_mm = s.spacing_mm;
  v.origin_mm = s.origin_mm;
  v.direction = s.direction;
  for (const char* name : {"head.nrrd", "head.nii.gz", "head.nii"}) {
    INFO(name);
    write_labelmap(s, dir / name, labelmap_description_path(dir / name));
    const Segmentation back = read_segmentation_file(dir / name, v);
    CHECK(back.labels == s.labels);
    REQUIRE(back.segments.size() == 3);
    CHECK(back.segments == s.segments);  // names, colours (multiples of 1/255), interest labels, parents
    CHECK(back.segments[0].interest_label == 6);
    CHECK(back.segments[1].parent == back.segments[0].id);
    CHECK(back.label_count == 6);
    std::filesystem::remove(labelmap_description_path(dir / name));
  }

  // Without a description: one segment per value with interest label 3, as before.
  const Segmentation bare = read_segmentation_file(dir / "head.nrrd", v);
  REQUIRE(bare.segments.size() == 2);
  CHECK(bare.segments[0].name == "Segment_1");
  CHECK(bare.segments[0].interest_label == kDefaultInterestLabel);
  CHECK(bare.segments[1].parent == 0);
  CHECK(read_segmentation_file(dir / "head.nii.gz", v).segments.size() == 2);

  // A bad description beside it is an error, not skipped.
  write_text(dir / "head_labels.txt", kItksnapHeader + "    1   255    0    0        1  1  1    \"a\n");
  CHECK_THROWS_WITH(read_segmentation_file(dir / "head.nrrd", v),
                    Catch::StartsWith((dir / "head_labels.txt").string() + ": line 15: "));
}

TEST_CASE("parse_itksnap_description refuses every malformed line, naming the file and the line", "[itksnap]") {
  const std::string good = "    1   255    0    0        1  1  1    \"a\"\n";  // line 15
  const std::vector<std::pair<std::string, int>> cases = {
      {"    2   255    0    0        1  1    \"b\"\n", 16},            // 6 numbers
      {"    2   255    0    0        1  1  1  1    \"b\"\n", 16},      // 8 numbers
      {"\"b\"\n", 16},                                                   // no numbers
      {"  two   255    0    0        1  1  1    \"b\"\n", 16},         // non-numeric index
      {"  2.0   255    0    0        1  1  1    \"b\"\n", 16},         // fractional index
      {"   -2   255    0    0        1  1  1    \"b\"\n", 16},         // negative index
      {"65536   255    0    0        1  1  1    \"b\"\n", 16},         // index out of range
      {"    2   red    0    0        1  1  1    \"b\"\n", 16},         // non-numeric colour
      {"    2   255  256    0        1  1  1    \"b\"\n", 16},         // colour out of range
      {"    2   255    0   -1        1  1  1    \"b\"\n", 16},         // negative colour
      {"    2   255    0  0.5        1  1  1    \"b\"\n", 16},         // fractional colour
      {"    2   255    0    0      1.5  1  1    \"b\"\n", 16},         // opacity above 1
      {"    2   255    0    0     -0.1  1  1    \"b\"\n", 16},         // opacity below 0
      {"    2   255    0    0      nan  1  1    \"b\"\n", 16},         // opacity not a number
      {"    2   255    0    0        1  2  1    \"b\"\n", 16},         // visibility 2
      {"    2   255    0    0        1  1 yes   \"b\"\n", 16},         // mesh visibility not a number
      {"    2   255    0    0        1  1  1    \"b\n", 16},           // unterminated name
      {"    2   255    0    0        1  1  1    b\n", 16},             // name without quotes
      {"    2   255    0    0        1  1  1    b\"\n", 16},           // opening quote missing
      {"    2   255    0    0        1  1  1    \"b\" extra\n", 16},   // text after the name
      {"    2   255    0    0        1  1  1    \"a\"b\"\n", 16},      // a quote inside the name
      {"    2   255    0    0        1  1  1    \"a\tb\"\n", 16},      // a tab inside the name
      {"    1   255    0    0        1  1  1    \"again\"\n", 16},     // index described twice
      {"\n# an ordinary comment\n\n    2   256    0    0        1  1  1    \"b\"\n", 19},  // counted past blanks
      {"    2   255    0    0        1  1  1    \"b\"\r\n    3   255    0    0        1  1  1\r\n", 17},  // CRLF
      {"# SIV: segment=1 colour=red\n", 16},                             // unknown SIV key
      {"# SIV: segment=x\n", 16},                                        // non-numeric segment
      {"# SIV: segment=1 interest_label=\n", 16},                        // empty value
      {"# SIV: segment=1 interest_label=2 interest_label=3\n", 16},     // repeated key
      {"# SIV: segment=1 parent=-1\n", 16},                              // negative parent
      {"# SIV: segment 1\n", 16},                                        // not key=value
      {"# SIV:\n", 16},                                                  // empty SIV line
      {"# SIV: label_count=5 segment=1\n", 16},                          // label_count not alone
      {"# SIV: label_count=300\n", 16},                                  // label count out of range
      {"# SIV: label_count=5\n# SIV: label_count=6\n", 17},              // label_count twice
      {"# SIV: segment=1\n# SIV: segment=1 parent=0\n", 17},             // segment twice
      {"#SIV: segment=1 interest_label=2\n", 16},                        // no space after '#'
      {"# siv: segment=1 interest_label=2\n", 16},                       // lower case
      {"# SIV segment=1 interest_label=2\n", 16},                        // colon missing
  };
  REQUIRE(cases.size() >= 15);
  for (const auto& [line, line_no] : cases) {
    INFO(line);
    try {
      parse_itksnap_description(kItksnapHeader + good + line, "head_labels.txt");
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK(e.file() == "head_labels.txt");
      CHECK(e.field() == "line " + std::to_string(line_no));
      CHECK_THAT(std::string(e.what()), Catch::StartsWith("head_labels.txt: line " + std::to_string(line_no) + ": "));
    }
  }

  // Blank lines, ordinary comments (SIV's own heading among them) and a byte order mark are accepted.
  const ItksnapDescription d = parse_itksnap_description(
      "\xEF\xBB\xBF" + kItksnapHeader + good + "\n   \n\t\n#\n# SIV interest labels and segment parents (ITK-SNAP skips these comment lines):\n"
      "# SIVERT wrote these\n# siv is a tool\n# SIV: label_count=5\n# SIV: segment=1 interest_label=2 parent=0\n",
      "head_labels.txt");
  REQUIRE(d.labels.size() == 1);
  CHECK(d.labels[0].name == "a");
  CHECK(d.label_count == 5);
  REQUIRE(d.extras.size() == 1);
  CHECK(d.extras[0].interest_label == 2);
}
