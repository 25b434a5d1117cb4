// libFuzzer target for the length-before-allocation class (issue 16): a NRRD header built from fuzz-chosen
// sizes (gigabytes allowed), type, encoding, byte order, skips and data file layout, then a short payload,
// read by the volume reader (read_nrrd) or the segmentation reader (read_seg_nrrd) with the CLI's default
// 8 GiB limit. The volume fuzzers read with a 64 MiB limit, which hides a header declaring gigabytes over a
// few bytes; here tools/fuzz.sh sets -malloc_limit_mb=512 with inputs of at most 4 KB, so a reader that
// allocates for the declared samples before it knows the bytes can hold them is a finding.
// Input (24 bytes of choices, the payload is the rest):
//   byte 0       bit 0 reader (0 read_nrrd, 1 read_seg_nrrd), bits 1-2 dimension - 1, bits 3-5 encoding
//                (raw, gzip, bzip2, ascii, hex; modulo 5), bits 6-7 endian (none, little, big, none)
//   byte 1       bits 0-2 type, bits 3-4 data (attached, one data file, LIST, pattern), bit 5 space and
//                space directions, bit 6 compress the payload as the encoding says, bit 7 byte skip -1
//   byte 2       byte skip (unless -1); byte 3: bits 0-1 line skip, bits 2-3 data files - 1, bits 4-5
//                LIST subdimension (0 = none)
//   bytes 4-23   per axis 0..3, 5 bytes: mode (modulo 4: 1..16, 1..65536, 1..2^31-1, signed 32-bit times
//                1000003, reaching past 2^31 and 2^64) and a 32-bit little-endian value
// Data files are written beside the header, each holding the payload. SIV_FUZZ_SHOW=1 prints each header.
#include <cstdlib>
#include <iostream>
#include <string>

#include "fuzz_input.h"
#include "io/compression.h"
#include "io/nrrd.h"
#include "io/seg_nrrd.h"

namespace {

constexpr std::size_t kChoiceBytes = 24;

std::uint32_t u32(const std::uint8_t* p) {
  return p[0] | p[1] << 8 | p[2] << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

std::string axis_size(const std::uint8_t* p) {
  const std::uint32_t v = u32(p + 1);
  switch (p[0] % 4) {
    case 0: return std::to_string(1 + v % 16);
    case 1: return std::to_string(1 + v % 65536);
    case 2: return std::to_string(1 + v % 2147483647u);
    default: return std::to_string(static_cast<std::int64_t>(static_cast<std::int32_t>(v)) * 1000003);
  }
}

struct Input {
  std::string header;                 // up to and including the blank line (attached) or the last line
  std::vector<std::byte> payload;     // attached after the header, or the content of each data file
  std::vector<std::string> data_files;
  bool seg = false;
};

Input build(const std::uint8_t* c, const std::uint8_t* payload, std::size_t payload_size) {
  static constexpr const char* kTypes[] = {"uchar", "signed char", "ushort", "short", "uint", "int", "float", "double"};
  static constexpr const char* kEncodings[] = {"raw", "gzip", "bzip2", "ascii", "hex"};
  Input in;
  in.seg = c[0] & 1;
  const int dimension = 1 + ((c[0] >> 1) & 3);
  const int encoding = ((c[0] >> 3) & 7) % 5;
  const int endian = (c[0] >> 6) & 3;
  const int layout = (c[1] >> 3) & 3;
  const int files = 1 + ((c[3] >> 2) & 3);

  // Fields
  std::string& h = in.header;
  h = "NRRD0004\ntype: " + std::string(kTypes[c[1] & 7]) + "\ndimension: " + std::to_string(dimension) + "\nsizes:";
  for (int a = 0; a < dimension; ++a) h += " " + axis_size(c + 4 + 5 * a);
  h += "\nencoding: " + std::string(kEncodings[encoding]) + "\n";
  if (endian == 1) h += "endian: little\n";
  if (endian == 2) h += "endian: big\n";
  if (c[1] & 32) {
    static constexpr const char* kAxes[] = {"(1,0,0)", "(0,1,0)", "(0,0,1)"};
    h += "space: left-posterior-superior\nspace directions:";
    for (int a = 0; a < dimension; ++a) h += std::string(" ") + (dimension == 4 ? (a == 0 ? "none" : kAxes[a - 1]) : kAxes[a]);
    h += dimension == 4 ? "\nkinds: list domain domain domain\n" : "\n";
  }
  h += "byte skip: " + ((c[1] & 128) ? std::string("-1") : std::to_string(c[2])) + "\n";
  if (c[3] & 3) h += "line skip: " + std::to_string(c[3] & 3) + "\n";

  // The payload, compressed when asked
  const auto raw = std::as_bytes(std::span(payload, payload_size));
  if ((c[1] & 64) && encoding == 1)
    in.payload = siv::deflate_bytes(raw, siv::DeflateFormat::Gzip);
  else if ((c[1] & 64) && encoding == 2)
    in.payload = siv::bzip2_bytes(raw);
  else
    in.payload.assign(raw.begin(), raw.end());

  // Where the data are: attached after a blank line, or in data files (LIST must end the header)
  if (layout == 1) {
    in.data_files = {"input.raw"};
    h += "data file: input.raw\n";
  } else if (layout == 2) {
    const int sub = (c[3] >> 4) & 3;
    h += "data file: LIST" + (sub ? " " + std::to_string(sub) : std::string()) + "\n";
    for (int i = 0; i < files; ++i) {
      in.data_files.push_back("input" + std::to_string(i) + ".raw");
      h += in.data_files.back() + "\n";
    }
  } else if (layout == 3) {
    for (int i = 0; i < files; ++i) in.data_files.push_back("input" + std::to_string(i) + ".raw");
    h += "data file: input%d.raw 0 " + std::to_string(files - 1) + " 1\n";
  }
  if (in.data_files.empty()) h += "\n";
  return in;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < kChoiceBytes) return 0;
  static const bool show = std::getenv("SIV_FUZZ_SHOW") != nullptr;
  const Input in = build(data, data + kChoiceBytes, size - kChoiceBytes);
  if (show) std::cerr << in.header << "[" << in.payload.size() << " payload bytes]\n";

  // The files
  const auto& folder = siv::fuzz::scratch_folder();
  const auto path = folder / (in.seg ? "input.seg.nrrd" : "input.nrrd");
  std::vector<std::uint8_t> file(in.header.begin(), in.header.end());
  const auto* payload = reinterpret_cast<const std::uint8_t*>(in.payload.data());
  if (in.data_files.empty()) file.insert(file.end(), payload, payload + in.payload.size());
  if (!siv::fuzz::write_input(path, file.data(), file.size())) return 0;
  for (const std::string& name : in.data_files)
    if (!siv::fuzz::write_input(folder / name, payload, in.payload.size())) return 0;

  // Read
  if (in.seg)
    siv::fuzz::returns_or_throws_error([&] { siv::read_seg_nrrd(path, siv::fuzz::large_read_options()); });
  else
    siv::fuzz::expect_volume_or_error([&] { return siv::read_nrrd(path, siv::fuzz::large_read_options()); });
  return 0;
}
