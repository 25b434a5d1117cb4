// libFuzzer target for the .seg.nrrd reader (src/io/seg_nrrd): any bytes, read as a segmentation (segment
// fields, 4D layers, extents, tags) and placed on a fixed 8 x 8 x 8 volume, must give a segmentation or
// throw a siv::Error. What it reads, written back, must read back the same (labels and segment table).
// Seeds: fuzz/corpus/seg_nrrd, written by make_fuzz_seeds.cpp.
#include <algorithm>

#include "fuzz_input.h"
#include "io/nrrd.h"
#include "io/seg_nrrd.h"

namespace {

// The volume every input is placed on: 8 x 8 x 8 voxels of 1 mm, origin (0, 0, 0), axes along LPS.
const siv::Volume& fixed_volume() {
  static const siv::Volume v = [] {
    siv::Volume out;
    out.voxels = siv::make_voxel_array(siv::ScalarType::I16, {8, 8, 8});
    return out;
  }();
  return v;
}

bool same_geometry(const siv::Segmentation& a, const siv::Segmentation& b) {
  return a.spacing_mm.isApprox(b.spacing_mm, 1e-9) && (a.origin_mm - b.origin_mm).norm() <= 1e-9 * (1 + a.origin_mm.norm()) &&
         a.direction.isApprox(b.direction, 1e-9);
}

std::vector<std::pair<std::string, std::string>> sorted(std::vector<std::pair<std::string, std::string>> tags) {
  std::sort(tags.begin(), tags.end());
  return tags;
}

// The written file read back: the same labels, the same segments, the same label count. Not compared: the
// Slicer ID (replaced when it cannot be written) and the order of the tags (written sorted by key, as
// Slicer writes them).
bool same_segmentation(const siv::Segmentation& a, const siv::Segmentation& b) {
  if (!(a.labels == b.labels) || a.label_count != b.label_count || a.segments.size() != b.segments.size() || !same_geometry(a, b)) return false;
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    const siv::Segment &s = a.segments[i], &t = b.segments[i];
    if (s.id != t.id || s.name != t.name || s.colour_rgba != t.colour_rgba || s.interest_label != t.interest_label ||
        s.parent != t.parent || sorted(s.tags) != sorted(t.tags))
      return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto path = siv::fuzz::scratch_folder() / "input.seg.nrrd";
  static const auto back = siv::fuzz::scratch_folder() / "back.seg.nrrd";
  if (!siv::fuzz::write_input(path, data, size)) return 0;

  // Read and place on the volume's grid
  siv::Segmentation seg;
  siv::SegNrrdReadReport report;
  if (!siv::fuzz::returns_or_throws_error([&] {
        seg = siv::place_on_volume_grid(siv::read_seg_nrrd(path, siv::fuzz::fuzz_read_options(), &report), fixed_volume(), path);
      }))
    return 0;
  if (report.layer_count < 1 || seg.labels.size() != fixed_volume().size()) __builtin_trap();

  // Written back, it reads back the same
  if (!siv::fuzz::returns_or_throws_error([&] { siv::write_seg_nrrd(seg, back, {siv::NrrdEncoding::Raw, 6}); })) return 0;
  siv::Segmentation again;
  try {
    again = siv::read_seg_nrrd(back, siv::fuzz::fuzz_read_options());
  } catch (const siv::Error&) {
    __builtin_trap();  // SIV wrote a file it cannot read
  }
  if (!same_segmentation(seg, again)) __builtin_trap();
  return 0;
}
