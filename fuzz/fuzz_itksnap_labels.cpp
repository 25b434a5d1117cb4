// libFuzzer target for ITK-SNAP label description files (src/io/itksnap_labels): any text must parse or
// throw a siv::Error, with every parsed field in its documented range; text that parses then becomes the
// description of a fixed 8 x 8 x 8 labelmap (read_labelmap: segments, interest labels, parents), and
// what that gives, described again, must parse. Seeds: fuzz/corpus/itksnap_labels (make_fuzz_seeds.cpp).
#include <string_view>

#include "fuzz_input.h"
#include "io/itksnap_labels.h"
#include "io/nrrd.h"

namespace {

// An 8 x 8 x 8 uint16 labelmap holding the values 0..3 (z / 2), written once per process.
const std::filesystem::path& labelmap_path() {
  static const std::filesystem::path path = [] {
    const auto p = siv::fuzz::scratch_folder() / "labels.nrrd";
    siv::Volume v;
    v.voxels = siv::make_voxel_array(siv::ScalarType::U16, {8, 8, 8});
    auto& a = std::get<siv::Array3<std::uint16_t>>(v.voxels);
    for (std::int64_t z = 0; z < 8; ++z)
      for (std::int64_t y = 0; y < 8; ++y)
        for (std::int64_t x = 0; x < 8; ++x) a(x, y, z) = static_cast<std::uint16_t>(z / 2);
    siv::write_nrrd(v, p, {siv::NrrdEncoding::Raw, 6});
    return p;
  }();
  return path;
}

bool in_range(const siv::ItksnapDescription& d) {
  for (const siv::ItksnapLabel& l : d.labels) {
    for (const int c : l.rgb)
      if (c < 0 || c > 255) return false;
    if (!(l.alpha >= 0 && l.alpha <= 1)) return false;
  }
  if (d.label_count && (*d.label_count < 1 || *d.label_count > siv::kMaxLabelCount)) return false;
  for (const auto& e : d.extras)
    if (e.index < 1 || (e.interest_label && (*e.interest_label < 1 || *e.interest_label > siv::kMaxLabelCount))) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto path = siv::fuzz::scratch_folder() / "label_descriptions.txt";
  const std::string_view text(reinterpret_cast<const char*>(data), size);

  // Parse the text alone
  siv::ItksnapDescription d;
  if (!siv::fuzz::returns_or_throws_error([&] { d = siv::parse_itksnap_description(text, path); })) return 0;
  if (!in_range(d)) __builtin_trap();

  // As the description of a labelmap
  if (!siv::fuzz::write_input(path, data, size)) return 0;
  siv::Segmentation seg;
  if (!siv::fuzz::returns_or_throws_error([&] { seg = siv::read_labelmap(labelmap_path(), path, siv::fuzz::fuzz_read_options()); }))
    return 0;

  // What it gave, described again, parses
  std::string again;
  if (!siv::fuzz::returns_or_throws_error([&] { again = siv::itksnap_description_text(seg, path); })) return 0;
  try {
    siv::parse_itksnap_description(again, path);
  } catch (const siv::Error&) {
    __builtin_trap();  // SIV wrote a description it cannot read
  }
  return 0;
}
