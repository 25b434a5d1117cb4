// 3D Slicer's segmentation file (.seg.nrrd): a labelmap NRRD whose key/value pairs carry the segment table
// (Segment<N>_ID, _Name, _Color, _LabelValue, _Layer, _Extent, _Tags, ...) and Segmentation_* fields, as
// Slicer's vtkMRMLSegmentationStorageNode writes them. SIV's own fields travel in the segment tags
// (SIV.InterestLabel, SIV.Opacity, SIV.Parent), which Slicer keeps.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/nrrd.h"
#include "io/read_options.h"
#include "segment/region.h"
#include "segment/segmentation.h"

namespace siv {

struct SegNrrdWriteOptions {
  NrrdEncoding encoding = NrrdEncoding::Gzip;  // Gzip (Slicer's default) or Raw
  int gzip_level = 6;                          // 1 (fast) .. 9 (small)
};

// Writes `segmentation` as a single-layer 3D .seg.nrrd in LPS space: "unsigned char" samples when every
// segment id fits in 0..255, else "unsigned short"; one Segment<N>_* group per segment in table order
// (N = position), keys sorted as Slicer's writer sorts them. Atomic. Throws InputError naming `path` when
// the segmentation breaks an invariant (check_segmentation) or a name or tag cannot be stored.
void write_seg_nrrd(const Segmentation& segmentation, const std::filesystem::path& path,
                    const SegNrrdWriteOptions& options = {});

// What reading a .seg.nrrd had to decide on the user's behalf. The counts that change what is drawn
// (overlap, unnamed, outside the extent) are also handed to warn() (core/warnings.h) as the file is read.
struct SegNrrdReadReport {
  int layer_count = 1;                    // 1 for a 3D file; the size of the 'list' axis of a 4D file
  std::int64_t overlap_voxels = 0;        // voxels that more than one layer labels (the last layer won)
  std::int64_t unnamed_voxels = 0;        // voxel samples whose value no segment of their layer declares (left at 0)
  std::int64_t outside_extent_voxels = 0; // voxels outside their segment's Segment<N>_Extent (left at 0)
  Index3 reference_extent_offset;         // Segmentation_ReferenceImageExtentOffset (0 0 0 when absent)
  bool is_plain_labelmap = false;         // no Segment<N>_ fields: one segment per distinct value
  std::vector<std::string> warnings;      // notes that change no voxel (ids moved, names made unique, plain labelmap)
};

// Reads a .seg.nrrd (or a plain labelmap NRRD) into a Segmentation on the file's own grid (check it
// against the volume with check_matches, or place_on_volume_grid for cropped files).
// - 3D files: segment ids are the Segment<N>_LabelValue values.
// - 4D files (first axis 'list', one layer per index, as Slicer writes overlapping segments): layers are
//   flattened in order and a later layer wins where segments overlap; the overlap is counted in the report
//   and a warning says so. Ids are the label values where they are unique, else the lowest free ids.
// - No Segment<N>_ fields: each distinct nonzero value v becomes segment "Segment_<v>" with interest label 3.
// The space must be left-posterior-superior or right-anterior-superior (converted to LPS). Sample types:
// any integer type, or floats holding integers, with values in 0..65535; each Segment<N>_LabelValue must
// lie in 1..the largest value the sample type holds. Voxels whose value no segment declares, voxels outside
// their segment's extent, and voxels of overlapping layers are reported through warn() naming the count.
// With `volume`, the header's grid is checked against the volume's before any sample is decoded or
// allocated: it must be the volume's grid or an integer-offset part of it (a crop, as Slicer writes), with
// the volume's spacing and direction within 1e-4; else InputError naming "sizes", "space directions" or
// "space origin" and both grids. Throws InputError naming the file and the field ("Segment2_LabelValue",
// "space", ...) for anything malformed, ResourceError over options.max_volume_bytes, IoError when the
// file cannot be read.
Segmentation read_seg_nrrd(const std::filesystem::path& path, const ReadOptions& options = {},
                           SegNrrdReadReport* report = nullptr, const Volume* volume = nullptr);

}  // namespace siv
