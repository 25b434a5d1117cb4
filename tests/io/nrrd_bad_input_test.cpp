// NRRD bad input: every malformed file gives an InputError that names the file and the field.
#include <catch2/catch.hpp>
#include <fstream>

#include "core/error.h"
#include "io/compression.h"
#include "io/nrrd.h"
#include "support/test_paths.h"

using namespace siv;
using Catch::Matchers::Contains;

namespace {

const std::string kGood =
    "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n"
    "space: left-posterior-superior\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n";

std::filesystem::path write_file(const std::filesystem::path& dir, const std::string& name, const std::string& bytes) {
  const auto p = dir / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// Reading must throw InputError whose message names the file and the field (and `detail` if given).
void require_rejected(const std::filesystem::path& p, const std::string& field, const std::string& detail = "") {
  INFO(p.string());
  try {
    read_nrrd(p);
    FAIL("no error for " << p);
  } catch (const InputError& e) {
    const std::string what = e.what();
    REQUIRE_THAT(what, Contains(p.string()));
    REQUIRE_THAT(what, Contains(field));
    if (!detail.empty()) REQUIRE_THAT(what, Contains(detail));
  }
}

}  // namespace

TEST_CASE("NRRD rejects malformed headers naming file and field", "[nrrd][bad-input]") {
  const auto dir = test::scratch_dir("nrrd_bad_header");
  const std::string data(16, '\0');
  require_rejected(write_file(dir, "magic.nrrd", "NRRX0004\n" + kGood.substr(9) + "\n" + data), "magic");
  require_rejected(write_file(dir, "empty.nrrd", ""), "magic");
  require_rejected(write_file(dir, "missing_type.nrrd",
                              "NRRD0004\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n\n" + data),
                   "type", "missing");
  require_rejected(write_file(dir, "missing_sizes.nrrd",
                              "NRRD0004\ntype: short\ndimension: 3\nendian: little\nencoding: raw\n\n" + data),
                   "sizes", "missing");
  require_rejected(write_file(dir, "missing_endian.nrrd",
                              "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n" + data),
                   "endian");
  require_rejected(write_file(dir, "repeated.nrrd", kGood + "sizes: 2 2 2\n\n" + data), "sizes", "repeated");
  require_rejected(write_file(dir, "repeated_kv.nrrd", kGood + "a:=1\na:=2\n\n" + data), "a", "repeated");
  require_rejected(write_file(dir, "unknown_field.nrrd", kGood + "colour: red\n\n" + data), "colour", "unknown");
  require_rejected(write_file(dir, "bad_line.nrrd", kGood + "this is not a field\n\n" + data), "this is not");
  require_rejected(write_file(dir, "type.nrrd", "NRRD0004\ntype: quaternion\ndimension: 3\nsizes: 2 2 2\n"
                                                "encoding: raw\n\n" + data),
                   "type", "quaternion");
  require_rejected(write_file(dir, "int64.nrrd", "NRRD0004\ntype: int64\ndimension: 3\nsizes: 1 1 1\n"
                                                 "endian: little\nencoding: raw\n\n" + data),
                   "type", "64-bit");
  require_rejected(write_file(dir, "encoding.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n"
                                                    "encoding: zstd\n\n" + data),
                   "encoding", "zstd");
  require_rejected(write_file(dir, "no_blank.nrrd", kGood), "header", "blank line");
  require_rejected(write_file(dir, "dimension.nrrd", "NRRD0004\ntype: uchar\ndimension: 0\n\n"), "dimension");
  require_rejected(write_file(dir, "dim5.nrrd", "NRRD0004\ntype: uchar\ndimension: 5\nsizes: 2 2 2 2 2\n"
                                                "encoding: raw\n\n" + std::string(32, '\0')),
                   "dimension", "5 spatial axes");
  require_rejected(write_file(dir, "directions.nrrd",
                              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspace: LPS\n"
                              "space directions: (1,0) (0,1,0) (0,0,1)\n\n" + data),
                   "space directions", "components");
  require_rejected(write_file(dir, "zero_axis.nrrd",
                              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspace: LPS\n"
                              "space directions: (0,0,0) (0,1,0) (0,0,1)\n\n" + data),
                   "space directions", "zero length");
  require_rejected(write_file(dir, "nan_spacing.nrrd",
                              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspace: LPS\n"
                              "space directions: (nan,0,1) (0,1,0) (0,0,1)\n\n" + data),
                   "space directions", "NaN");
  require_rejected(write_file(dir, "space.nrrd",
                              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspace: moon\n\n" + data),
                   "space", "moon");
  require_rejected(write_file(dir, "skip_gz.nrrd", kGood + "byte skip: -1\nencoding2: gz\n\n"), "encoding2");
  require_rejected(write_file(dir, "skip_minus.nrrd",
                              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\nbyte skip: -1\n\n"),
                   "byte skip", "-1");
}

TEST_CASE("NRRD rejects bad sizes before allocating", "[nrrd][bad-input]") {
  const auto dir = test::scratch_dir("nrrd_bad_sizes");
  const auto header = [](const std::string& sizes) {
    return "NRRD0004\ntype: float\ndimension: 3\nsizes: " + sizes + "\nendian: little\nencoding: raw\n\n";
  };
  require_rejected(write_file(dir, "negative.nrrd", header("2 -2 2")), "sizes", "-2");
  require_rejected(write_file(dir, "zero.nrrd", header("2 0 2")), "sizes");
  require_rejected(write_file(dir, "count.nrrd", header("2 2")), "sizes", "expected 3");
  require_rejected(write_file(dir, "text.nrrd", header("2 two 2")), "sizes", "two");
  require_rejected(write_file(dir, "overflow.nrrd", header("99999999999999999999 2 2")), "sizes", "out of range");
  // The product overflows 64 bits: ResourceError, no allocation.
  REQUIRE_THROWS_AS(read_nrrd(write_file(dir, "product.nrrd", header("2000000000 2000000000 2000000000"))), ResourceError);
  // Within 64 bits but above the limit: refused, naming the limit option.
  const auto big = write_file(dir, "big.nrrd", header("1024 1024 1024"));
  ReadOptions small;
  small.max_volume_bytes = 1 << 20;
  REQUIRE_THROWS_AS(read_nrrd(big, small), ResourceError);
  REQUIRE_THROWS_WITH(read_nrrd(big, small), Contains("sizes") && Contains("--max-memory"));
}

TEST_CASE("NRRD rejects data that do not match the header", "[nrrd][bad-input]") {
  const auto dir = test::scratch_dir("nrrd_bad_data");
  require_rejected(write_file(dir, "truncated.nrrd", kGood + "\n" + std::string(15, '\0')), "sizes", "truncated");
  require_rejected(write_file(dir, "long.nrrd", kGood + "\n" + std::string(17, '\0')), "sizes", "17");
  require_rejected(write_file(dir, "ascii_short.nrrd",
                              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n\n1 2 3\n"),
                   "sizes", "too few");  // refused from the file size, before the samples are allocated
  require_rejected(write_file(dir, "ascii_short_spaced.nrrd",
                              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n\n1   2   3   4   \n"),
                   "encoding", "4 values");  // long enough to be decoded, still short of values
  require_rejected(write_file(dir, "ascii_range.nrrd",
                              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n\n1 2 3 4 5 6 7 300\n"),
                   "encoding", "fit");
  require_rejected(write_file(dir, "ascii_word.nrrd",
                              "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n\n1 2 3 4 5 6 7 x\n"),
                   "encoding", "number");
  require_rejected(write_file(dir, "hex.nrrd",
                              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: hex\n\n0102030405060708g0\n"),
                   "encoding", "hex");

  // gzip: truncated, corrupt, and inflating to the wrong size.
  const std::string raw(16, 'a');
  const auto gz = deflate_bytes(std::as_bytes(std::span(raw)), DeflateFormat::Gzip);
  const std::string gz_text(reinterpret_cast<const char*>(gz.data()), gz.size());
  const std::string gz_header =
      "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: gzip\n\n";
  require_rejected(write_file(dir, "gz_truncated.nrrd", gz_header + gz_text.substr(0, gz_text.size() / 2)), "encoding");
  std::string corrupt = gz_text;
  for (std::size_t i = 10; i < corrupt.size() - 8; ++i) corrupt[i] = static_cast<char>(corrupt[i] ^ 0x5a);
  require_rejected(write_file(dir, "gz_corrupt.nrrd", gz_header + corrupt), "encoding");
  require_rejected(write_file(dir, "gz_small.nrrd",
                              "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 4\nendian: little\nencoding: gzip\n\n" + gz_text),
                   "encoding", "declares");
  require_rejected(write_file(dir, "bz2.nrrd",
                              "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: bzip2\n\n"
                              "BZh9 this is not bzip2"),
                   "encoding");

  // Detached: a missing data file, and line skip beyond the end.
  require_rejected(write_file(dir, "missing.nhdr", kGood + "data file: nowhere.raw\n"), "data file", "nowhere.raw");
  write_file(dir, "two_lines.raw", "one\ntwo\n");
  // An error inside a data file names that file.
  write_file(dir, "lines.nhdr", kGood + "line skip: 5\ndata file: two_lines.raw\n");
  REQUIRE_THROWS_WITH(read_nrrd(dir / "lines.nhdr"), Contains("two_lines.raw") && Contains("line skip"));
  require_rejected(write_file(dir, "list.nhdr", kGood + "data file: LIST\n"), "data file", "no files");
  require_rejected(write_file(dir, "pattern.nhdr", kGood + "data file: s%s.raw 0 1 1\n"), "data file", "conversion");
}

TEST_CASE("NRRD writing fails cleanly", "[nrrd][bad-input]") {
  const auto dir = test::scratch_dir("nrrd_bad_write");
  Volume v;
  v.voxels = Array3<std::int16_t>({2, 2, 2});
  REQUIRE_THROWS_AS(write_nrrd(v, dir / "no" / "such" / "folder.nrrd"), IoError);
  REQUIRE_THROWS_AS(write_nrrd(v, dir / "x.nrrd", {NrrdEncoding::Gzip, 11}), InputError);
  REQUIRE(test::list_dir(dir).empty());
}
