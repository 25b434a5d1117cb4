// 3D Slicer's .seg.nrrd: writing the header fields Slicer's vtkMRMLSegmentationStorageNode writes (through
// vtkTeemNRRDWriter: teem's field order, key/value pairs sorted by key), and reading single-layer (3D) and
// multi-layer (4D) files and plain labelmaps.
#include "io/seg_nrrd.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "core/error.h"
#include "core/warnings.h"
#include "io/compression.h"
#include "io/file_io.h"
#include "io/nrrd_header.h"
#include "io/text_fields.h"
#include "segment/segment_index.h"

namespace siv {
namespace {

constexpr std::string_view kBinaryLabelmap = "Binary labelmap";
const std::string kTagInterestLabel = "SIV.InterestLabel";
const std::string kTagOpacity = "SIV.Opacity";
const std::string kTagParent = "SIV.Parent";
const std::string kLabelCountKey = "SIV_InterestLabelCount";
// The longest header read (and written): room for 65535 segments. SIV writes ~300 bytes of fields a segment
// (19.6 MB for 65535 "Segment_N"), Slicer ~1 kB (its headers of 1000 segments are ~1 MB).
constexpr std::size_t kMaxHeaderBytes = 64u << 20;

// Shortest text that reads back as the same double / float.
std::string number(double v) {
  if (v == 0) return "0";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
std::string number(float v) {
  if (v == 0) return "0";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string vector_text(const Eigen::Vector3d& v) {
  return "(" + number(v.x()) + "," + number(v.y()) + "," + number(v.z()) + ")";
}

// NRRD key/value escapes (teem): a backslash as "\\", a line break as "\n".
std::string escape_value(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '\\') out += "\\\\";
    else if (c == '\n') out += "\\n";
    else out += c;
  }
  return out;
}
std::string unescape_value(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size() && (s[i + 1] == '\\' || s[i + 1] == 'n')) {
      out += s[i + 1] == 'n' ? '\n' : '\\';
      ++i;
    } else {
      out += s[i];
    }
  }
  return out;
}

bool has_control(std::string_view s) {
  return std::any_of(s.begin(), s.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}

// Slicer's tag list: "key:value|key:value|" (the key ends at the first ':'). A last entry without its '|'
// is accepted. Repeated keys and entries without ':' are errors.
std::vector<std::pair<std::string, std::string>> parse_tags(std::string_view text, const std::filesystem::path& file,
                                                            const std::string& field) {
  std::vector<std::pair<std::string, std::string>> out;
  std::set<std::string> keys;  // a set, not a scan of `out`: a field may hold very many tags
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t bar = text.find('|', pos);
    if (bar == std::string_view::npos) bar = text.size();
    const std::string_view entry = text.substr(pos, bar - pos);
    pos = bar + 1;
    if (trim(entry).empty()) continue;
    const std::size_t colon = entry.find(':');
    if (colon == std::string_view::npos || colon == 0)
      throw InputError(file, field, "tag \"" + std::string(entry) + "\" is not \"key:value\"");
    std::string key(entry.substr(0, colon));
    if (!keys.insert(key).second) throw InputError(file, field, "tag \"" + key + "\" is repeated");
    out.emplace_back(std::move(key), std::string(entry.substr(colon + 1)));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// Writing

// The Slicer segment IDs to write: each segment's slicer_id when usable and unique, else "Segment_<id>".
std::vector<std::string> segment_ids(const Segmentation& s) {
  std::vector<std::string> ids;
  std::set<std::string> used;
  auto usable = [&](const std::string& id) {
    return !id.empty() && !has_control(id) && id.find('|') == std::string::npos && !used.count(id);
  };
  for (const Segment& seg : s.segments) {
    std::string id = seg.slicer_id;
    if (!usable(id)) {
      id = "Segment_" + std::to_string(seg.id);
      while (used.count(id)) id += "_" + std::to_string(seg.id);
    }
    used.insert(id);
    ids.push_back(std::move(id));
  }
  return ids;
}

// `index` finds the parent's position in the table.
std::string tags_text(const Segmentation& s, const SegmentIndex& table, std::size_t index, const std::vector<std::string>& ids,
                      const std::filesystem::path& file) {
  const Segment& seg = s.segments[index];
  const std::string field = "segments[" + std::to_string(index) + "].tags";
  std::map<std::string, std::string> tags;  // Slicer writes its tags sorted by key
  for (const auto& [k, v] : seg.tags) {
    if (k.empty() || k.find_first_of(":|") != std::string::npos || has_control(k))
      throw InputError(file, field, "tag key \"" + k + "\" is empty or holds ':', '|' or a control character");
    if (v.find('|') != std::string::npos || has_control(v))
      throw InputError(file, field, "the value of tag \"" + k + "\" holds '|' or a control character");
    if (k == kTagInterestLabel || k == kTagOpacity || k == kTagParent)
      throw InputError(file, field, "tag \"" + k + "\" is written from the segment's own fields; remove it from the tags");
    if (!tags.emplace(k, v).second) throw InputError(file, field, "tag \"" + k + "\" is repeated");
  }
  tags[kTagInterestLabel] = std::to_string(seg.interest_label);
  tags[kTagOpacity] = number(seg.colour_rgba[3]);
  if (seg.parent) tags[kTagParent] = ids[static_cast<std::size_t>(table.position(seg.parent))];
  std::string out;
  for (const auto& [k, v] : tags) out += k + ":" + v + "|";
  return out;
}

// Slicer's "Reference image geometry" conversion parameter: the IJK-to-RAS matrix row by row, then the
// extent, every number followed by ';' (vtkSegmentationConverter::SerializeImageGeometry).
std::string reference_geometry(const Segmentation& s) {
  Eigen::Matrix4d ras_from_ijk = Eigen::Matrix4d::Identity();
  ras_from_ijk.topLeftCorner<3, 3>() = s.direction * s.spacing_mm.asDiagonal();
  ras_from_ijk.topRightCorner<3, 1>() = s.origin_mm;
  ras_from_ijk.row(0) *= -1;  // LPS -> RAS
  ras_from_ijk.row(1) *= -1;
  std::string out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out += number(ras_from_ijk(r, c) == 0 ? 0.0 : ras_from_ijk(r, c)) + ";";
  const Size3 n = s.labels.size();
  for (const std::int64_t e : {std::int64_t{0}, n.x - 1, std::int64_t{0}, n.y - 1, std::int64_t{0}, n.z - 1})
    out += std::to_string(e) + ";";
  return out;
}

}  // namespace

void write_seg_nrrd(const Segmentation& s, const std::filesystem::path& path, const SegNrrdWriteOptions& options) {
  if (options.encoding != NrrdEncoding::Gzip && options.encoding != NrrdEncoding::Raw)
    throw InputError(path, "encoding", "a .seg.nrrd is written gzip-compressed or raw");
  if (options.gzip_level < 1 || options.gzip_level > 9)
    throw InputError(path, "gzip level", "must lie in 1..9, found " + std::to_string(options.gzip_level));
  if (kHostByteOrder != ByteOrder::Little) throw Error("write_seg_nrrd: big-endian hosts are not supported");
  check_segmentation(s, path);
  const Size3 n = s.labels.size();
  if (n.x < 1 || n.y < 1 || n.z < 1) throw InputError(path, "sizes", "the label volume is empty (" + to_string(n) + ")");

  // The segment table as Slicer's key/value pairs, sorted by key as vtkTeemNRRDWriter's std::map sorts them.
  const std::vector<std::string> ids = segment_ids(s);
  const SegmentIndex table(s.segments);  // exact: check_segmentation passed
  const std::string extent = "0 " + std::to_string(n.x - 1) + " 0 " + std::to_string(n.y - 1) + " 0 " + std::to_string(n.z - 1);
  std::map<std::string, std::string> kv;
  std::uint16_t max_id = 0;
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    const Segment& seg = s.segments[i];
    max_id = std::max(max_id, seg.id);
    const std::string p = "Segment" + std::to_string(i) + "_";
    const auto& c = seg.colour_rgba;
    kv[p + "Color"] = number(c[0]) + " " + number(c[1]) + " " + number(c[2]);
    kv[p + "ColorAutoGenerated"] = "0";
    kv[p + "Extent"] = extent;  // the shared layer's extent: Slicer crops a layer to its first segment's extent
    kv[p + "ID"] = ids[i];
    kv[p + "LabelValue"] = std::to_string(seg.id);
    kv[p + "Layer"] = "0";
    kv[p + "Name"] = seg.name;
    kv[p + "NameAutoGenerated"] = "0";
    kv[p + "Tags"] = tags_text(s, table, i, ids, path);
  }
  kv["Segmentation_ContainedRepresentationNames"] = std::string(kBinaryLabelmap) + "|";
  kv["Segmentation_ConversionParameters"] =
      "Reference image geometry|" + reference_geometry(s) +
      "|Image geometry (IJK to RAS matrix by rows, then the extent) of the labelmap, written by SIV&";
  kv["Segmentation_MasterRepresentation"] = std::string(kBinaryLabelmap);
  kv["Segmentation_ReferenceImageExtentOffset"] = "0 0 0";
  kv[kLabelCountKey] = std::to_string(s.label_count);

  // The header in teem's field order.
  const bool one_byte = max_id <= 255;
  const Eigen::Matrix3d axes = s.direction * s.spacing_mm.asDiagonal();
  std::string header = "NRRD0004\n# Complete NRRD file format specification at:\n# http://teem.sourceforge.net/nrrd/format.html\n";
  header += one_byte ? "type: unsigned char\n" : "type: unsigned short\n";
  header += "dimension: 3\nspace: left-posterior-superior\n";
  header += "sizes: " + std::to_string(n.x) + " " + std::to_string(n.y) + " " + std::to_string(n.z) + "\n";
  header += "space directions: " + vector_text(axes.col(0)) + " " + vector_text(axes.col(1)) + " " + vector_text(axes.col(2)) + "\n";
  header += "kinds: domain domain domain\n";
  if (!one_byte) header += "endian: little\n";
  header += options.encoding == NrrdEncoding::Gzip ? "encoding: gzip\n" : "encoding: raw\n";
  header += "space origin: " + vector_text(s.origin_mm) + "\n";
  for (const auto& [k, v] : kv) header += k + ":=" + escape_value(v) + "\n";
  header += "\n";
  if (header.size() > kMaxHeaderBytes)
    throw InputError(path, "segments",
                     "the header of " + std::to_string(s.segments.size()) + " segments would take " +
                         std::to_string(header.size()) + " bytes, more than the " + std::to_string(kMaxHeaderBytes) +
                         " a .seg.nrrd header may have (are the names or tags very long?)");

  // The samples
  std::vector<std::byte> raw;
  const auto labels = s.labels.data();
  if (one_byte) {
    raw.resize(labels.size());
    std::transform(labels.begin(), labels.end(), raw.begin(), [](std::uint16_t v) { return static_cast<std::byte>(v); });
  } else {
    const auto* p = reinterpret_cast<const std::byte*>(labels.data());
    raw.assign(p, p + labels.size_bytes());
  }
  std::vector<std::byte> out;
  append_text(out, header);
  if (options.encoding == NrrdEncoding::Gzip) {
    const std::vector<std::byte> packed = deflate_bytes(raw, DeflateFormat::Gzip, options.gzip_level);
    out.insert(out.end(), packed.begin(), packed.end());
  } else {
    out.insert(out.end(), raw.begin(), raw.end());
  }
  write_file_atomic(path, out);
}

// -------------------------------------------------------------------------------------------------------------
// Reading

namespace {

// One Segment<N>_* group as read.
struct FileSegment {
  int index = 0;
  std::string id;             // Segment<N>_ID
  std::string name;
  std::optional<Rgba> colour;
  std::int64_t label_value = 1;
  std::int64_t layer = 0;
  std::array<std::int64_t, 6> extent{};  // inclusive x0 x1 y0 y1 z0 z1 in file voxels; empty when x1 < x0
  int interest_label = kDefaultInterestLabel;
  float opacity = 1;
  std::string parent_id;      // from SIV.Parent; empty = none
  std::vector<std::pair<std::string, std::string>> tags;
  std::uint16_t siv_id = 0;
};

std::string seg_key(int index, const char* field) { return "Segment" + std::to_string(index) + "_" + field; }

bool inside(const std::array<std::int64_t, 6>& e, std::int64_t x, std::int64_t y, std::int64_t z) {
  return x >= e[0] && x <= e[1] && y >= e[2] && y <= e[3] && z >= e[4] && z <= e[5];
}

// Converts one stored sample to a label value, refusing negatives, values over 65535 and fractions.
template <class T>
std::uint32_t label_of(T raw, std::int64_t x, std::int64_t y, std::int64_t z, const std::filesystem::path& file) {
  bool ok;
  if constexpr (std::is_floating_point_v<T>)
    ok = raw >= 0 && raw <= 65535 && std::floor(raw) == raw;
  else if constexpr (std::is_signed_v<T>)
    ok = raw >= 0 && static_cast<std::int64_t>(raw) <= 65535;
  else
    ok = static_cast<std::uint64_t>(raw) <= 65535;
  if (!ok) {
    const std::string shown = std::is_floating_point_v<T> ? number(static_cast<double>(raw)) : std::to_string(static_cast<std::int64_t>(raw));
    throw InputError(file, "data",
                     "voxel " + to_string(Index3{x, y, z}) + " holds " + shown +
                         "; a segmentation holds whole label values in 0..65535");
  }
  return static_cast<std::uint32_t>(raw);
}

// What flattening needs: per layer, label value -> 1 + index into `segs` (0 = no segment).
struct Flattening {
  std::int64_t layers = 1;
  std::vector<std::vector<std::int32_t>> lookup;
  const std::vector<FileSegment>* segs = nullptr;
  bool plain = false;  // plain labelmap: the value is the id
};

// What flattening left out, for the warnings: the counts go to the report, the details here.
struct FlattenTally {
  std::map<std::pair<std::int64_t, std::uint32_t>, std::int64_t> unnamed;  // (layer, value) -> voxel samples
  std::map<int, std::int64_t> outside_extent;                              // segment index -> voxel samples
  std::map<std::pair<int, int>, std::int64_t> overlap;                     // (loser, winner) index -> voxels
};

template <class T>
void flatten(const T* samples, const Flattening& f, Array3<std::uint16_t>& out, SegNrrdReadReport& report,
             FlattenTally& tally, const std::filesystem::path& file) {
  const Size3 n = out.size();
  std::vector<int> hit_segments;  // indices into segs of this voxel's segments, layer order
  std::int64_t idx = 0;
  for (std::int64_t z = 0; z < n.z; ++z)
    for (std::int64_t y = 0; y < n.y; ++y)
      for (std::int64_t x = 0; x < n.x; ++x, ++idx) {
        std::uint16_t result = 0;
        hit_segments.clear();
        for (std::int64_t l = 0; l < f.layers; ++l) {
          const std::uint32_t v = label_of(samples[l + f.layers * idx], x, y, z, file);
          if (v == 0) continue;
          if (f.plain) {
            result = static_cast<std::uint16_t>(v);
            continue;
          }
          const auto& lut = f.lookup[static_cast<std::size_t>(l)];
          const std::int32_t k = v < lut.size() ? lut[v] : 0;
          if (k == 0) {
            ++report.unnamed_voxels;
            ++tally.unnamed[{l, v}];
            continue;
          }
          const FileSegment& seg = (*f.segs)[static_cast<std::size_t>(k - 1)];
          if (!inside(seg.extent, x, y, z)) {
            ++report.outside_extent_voxels;
            ++tally.outside_extent[seg.index];
            continue;
          }
          hit_segments.push_back(seg.index);
          result = seg.siv_id;  // later layers win
        }
        if (hit_segments.size() > 1) {
          ++report.overlap_voxels;
          for (std::size_t i = 0; i + 1 < hit_segments.size(); ++i) ++tally.overlap[{hit_segments[i], hit_segments.back()}];
        }
        out.data()[static_cast<std::size_t>(idx)] = result;
      }
}

// "a, b, c" of the first `shown` items, then "and N more".
std::string listed(const std::vector<std::string>& items, std::size_t shown = 8) {
  std::string out;
  for (std::size_t i = 0; i < items.size() && i < shown; ++i) out += (i ? ", " : "") + items[i];
  if (items.size() > shown) out += " and " + std::to_string(items.size() - shown) + " more";
  return out;
}

// The warnings for what flattening left out or chose (issue 16: no silent changes).
void warn_flattening(const FlattenTally& tally, const SegNrrdReadReport& report, const std::vector<FileSegment>& segs,
                     std::int64_t layers, const std::filesystem::path& file) {
  if (report.unnamed_voxels) {
    std::vector<std::string> values;
    for (const auto& [key, count] : tally.unnamed)
      values.push_back(std::to_string(key.second) + (layers > 1 ? " in layer " + std::to_string(key.first) : ""));
    const bool one = report.unnamed_voxels == 1;
    const std::string what = layers > 1 ? (one ? " layer sample holds a label value" : " layer samples hold label values")
                                        : (one ? " voxel holds a label value" : " voxels hold label values");
    warn(file, "data",
         std::to_string(report.unnamed_voxels) + what + " no segment" + (layers > 1 ? " of their layer" : "") + " declares (" +
             listed(values) + "); " + (one ? "it is" : "they are") + " left out");
  }
  for (const auto& [index, count] : tally.outside_extent) {
    const FileSegment& s = segs[static_cast<std::size_t>(index)];
    warn(file, seg_key(index, "Extent"),
         std::to_string(count) + (count == 1 ? " voxel" : " voxels") + " of segment \"" + s.name +
             (count == 1 ? "\" lies" : "\" lie") + " outside its extent " + std::to_string(s.extent[0]) + " " +
             std::to_string(s.extent[1]) + " " + std::to_string(s.extent[2]) + " " + std::to_string(s.extent[3]) + " " +
             std::to_string(s.extent[4]) + " " + std::to_string(s.extent[5]) + "; " + (count == 1 ? "it is" : "they are") +
             " left out (as Slicer does)");
  }
  if (report.overlap_voxels) {
    std::vector<std::string> pairs;
    for (const auto& [key, count] : tally.overlap)
      pairs.push_back("\"" + segs[static_cast<std::size_t>(key.second)].name + "\" (layer " +
                      std::to_string(segs[static_cast<std::size_t>(key.second)].layer) + ") over \"" +
                      segs[static_cast<std::size_t>(key.first)].name + "\" (layer " +
                      std::to_string(segs[static_cast<std::size_t>(key.first)].layer) + ") in " + std::to_string(count));
    warn(file, "data",
         std::to_string(report.overlap_voxels) + (report.overlap_voxels == 1 ? " voxel belongs" : " voxels belong") +
             " to segments in more than one layer; SIV keeps one segment per voxel, the one in the later layer: " +
             listed(pairs));
  }
}

template <class T>
void collect_values(const T* samples, std::int64_t count, Size3 n, std::vector<bool>& present, const std::filesystem::path& file) {
  for (std::int64_t i = 0; i < count; ++i) {
    const std::uint32_t v = label_of(samples[i], i % n.x, (i / n.x) % n.y, i / (n.x * n.y), file);
    present[v] = true;
  }
}

template <class F>
void visit_samples(ScalarType type, const std::vector<std::byte>& bytes, F&& f) {
  const std::byte* p = bytes.data();
  switch (type) {
    case ScalarType::U8: return f(reinterpret_cast<const std::uint8_t*>(p));
    case ScalarType::I8: return f(reinterpret_cast<const std::int8_t*>(p));
    case ScalarType::U16: return f(reinterpret_cast<const std::uint16_t*>(p));
    case ScalarType::I16: return f(reinterpret_cast<const std::int16_t*>(p));
    case ScalarType::U32: return f(reinterpret_cast<const std::uint32_t*>(p));
    case ScalarType::I32: return f(reinterpret_cast<const std::int32_t*>(p));
    case ScalarType::F32: return f(reinterpret_cast<const float*>(p));
    case ScalarType::F64: return f(reinterpret_cast<const double*>(p));
  }
}

std::array<std::int64_t, 6> parse_extent(const std::string& text, const std::filesystem::path& file, const std::string& field) {
  const auto v = parse_ints(text, 6, {file, field});
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

bool parse_flag(const std::string& text, const std::filesystem::path& file, const std::string& field) {
  const std::string_view t = trim(text);
  if (t == "0") return false;
  if (t == "1") return true;
  throw InputError(file, field, "must be 0 or 1, found \"" + std::string(t) + "\"");
}

// The largest label value a sample of `type` can hold (SIV's ids stop at 65535).
std::int64_t max_label_value(ScalarType type) {
  switch (type) {
    case ScalarType::U8: return 255;
    case ScalarType::I8: return 127;
    case ScalarType::I16: return 32767;
    default: return 65535;
  }
}

// "32 x 32 x 32 voxels of (0.5, 0.5, 2) mm from (-1, -2, 3) mm" (a grid, for the messages).
std::string grid_text(Size3 size, const Eigen::Vector3d& spacing_mm, const Eigen::Vector3d& origin_mm) {
  auto v = [](const Eigen::Vector3d& x) { return "(" + number(x.x()) + ", " + number(x.y()) + ", " + number(x.z()) + ")"; };
  return to_string(size) + " voxels of " + v(spacing_mm) + " mm from " + v(origin_mm) + " mm";
}

// The header's grid against the volume's, before any sample is decoded (issue 16: a header that declares
// 2048 x 2048 x 512 voxels over a 32^3 volume is refused in microseconds, not after 6 GB and 26 s). Accepts
// what place_on_volume_grid accepts from a file whose grid lies inside the volume's: the same spacing and
// direction within kGridTolerance and an origin on one of the volume's voxels.
constexpr double kGridTolerance = 1e-4;  // mm, or unitless for direction cosines: check_matches' tolerance

void check_grid_fits(Size3 size, const Volume& geometry, const Volume& volume, const std::filesystem::path& file) {
  const std::string source = volume.source_path.empty() ? "the volume" : volume.source_path.string();
  const std::string grids = "the file's grid is " + grid_text(size, geometry.spacing_mm, geometry.origin_mm) + ", " +
                            source + "'s is " + grid_text(volume.size(), volume.spacing_mm, volume.origin_mm);
  if ((geometry.spacing_mm - volume.spacing_mm).cwiseAbs().maxCoeff() > kGridTolerance)
    throw InputError(file, "space directions", "the voxel spacing differs from " + source + "'s: " + grids);
  if ((geometry.direction - volume.direction).cwiseAbs().maxCoeff() > kGridTolerance) {
    std::string m = "the axis directions differ from " + source + "'s:";
    auto v = [](const Eigen::Vector3d& x) { return "(" + number(x.x()) + ", " + number(x.y()) + ", " + number(x.z()) + ")"; };
    for (int c = 0; c < 3; ++c) m += " " + v(geometry.direction.col(c)) + " vs " + v(volume.direction.col(c));
    throw InputError(file, "space directions", m);
  }
  const Eigen::Vector3d offset =
      (volume.direction.transpose() * (geometry.origin_mm - volume.origin_mm)).cwiseQuotient(volume.spacing_mm);
  const Eigen::Vector3d rounded = offset.array().round().matrix();
  if ((offset - rounded).cwiseAbs().maxCoeff() * volume.spacing_mm.maxCoeff() > kGridTolerance)
    throw InputError(file, "space origin", "the origin lies between the voxels of " + source + ": " + grids);
  const Size3 n = volume.size();
  const std::array<double, 3> o{rounded.x(), rounded.y(), rounded.z()};
  const std::array<std::int64_t, 3> s{size.x, size.y, size.z}, vn{n.x, n.y, n.z};
  bool fits = true;
  for (std::size_t a = 0; a < 3; ++a)
    fits = fits && o[a] >= 0 && o[a] + static_cast<double>(s[a]) <= static_cast<double>(vn[a]);
  if (fits) return;
  if (size.x > n.x || size.y > n.y || size.z > n.z)
    throw InputError(file, "sizes", "the grid does not fit inside " + source + "'s: " + grids + "; refused before reading the samples");
  throw InputError(file, "space origin",
                   "the grid, shifted by (" + number(o[0]) + ", " + number(o[1]) + ", " + number(o[2]) +
                       ") voxels, reaches outside " + source + "'s: " + grids + "; refused before reading the samples");
}

}  // namespace

Segmentation read_seg_nrrd(const std::filesystem::path& path, const ReadOptions& options, SegNrrdReadReport* report_out,
                           const Volume* volume) {
  SegNrrdReadReport report;
  // The header first: the grid and the sizes are checked before the data are read, inflated or allocated.
  const NrrdHeader h = parse_nrrd_header(read_header_text(path, kMaxHeaderBytes, "header"), path);

  // Space: LPS, or RAS converted to LPS.
  bool ras = false;
  if (h.space == "right-anterior-superior" || h.space == "ras")
    ras = true;
  else if (h.space != "left-posterior-superior" && h.space != "lps")
    throw InputError(path, "space",
                     h.space.empty() ? "required field is missing (a segmentation needs space left-posterior-superior "
                                       "or right-anterior-superior)"
                                     : "SIV reads segmentations in left-posterior-superior or right-anterior-superior "
                                       "space, found \"" + h.space + "\"");

  // Axes: x y z, or a 'list' axis of layers first.
  if (h.dimension != 3 && h.dimension != 4)
    throw InputError(path, "dimension",
                     "a segmentation has 3 axes (one layer) or 4 (a 'list' axis of layers, then x y z), found " +
                         std::to_string(h.dimension));
  const int first = h.dimension - 3;
  if (h.space_directions.empty()) throw InputError(path, "space directions", "required field is missing");
  if (first == 1) {
    if (h.space_directions[0]) throw InputError(path, "space directions", "the first (layer) axis of a 4D segmentation must be \"none\"");
    if (!h.kinds.empty() && h.kinds[0] != "list" && h.kinds[0] != "vector" && h.kinds[0] != "none" && h.kinds[0] != "???")
      throw InputError(path, "kinds", "the first axis of a 4D segmentation must be a 'list' of layers, found \"" + h.kinds[0] + "\"");
  }
  for (int a = first; a < h.dimension; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    if (!h.space_directions[ua]) throw InputError(path, "space directions", "spatial axis " + std::to_string(a) + " has no direction");
    if (!h.kinds.empty() && h.kinds[ua] != "domain" && h.kinds[ua] != "space")
      throw InputError(path, "kinds", "axis " + std::to_string(a) + " must be \"domain\" or \"space\", found \"" + h.kinds[ua] + "\"");
  }
  const std::int64_t layers = first ? h.sizes[0] : 1;
  const auto fs = static_cast<std::size_t>(first);
  const Size3 size{h.sizes[fs], h.sizes[fs + 1], h.sizes[fs + 2]};

  // Geometry (LPS)
  const Eigen::Vector3d to_lps = ras ? Eigen::Vector3d(-1, -1, 1) : Eigen::Vector3d(1, 1, 1);
  Eigen::Matrix3d axes;
  for (int c = 0; c < 3; ++c) axes.col(c) = h.space_directions[fs + static_cast<std::size_t>(c)]->head<3>().cwiseProduct(to_lps);
  const Eigen::Vector3d origin = h.space_origin ? Eigen::Vector3d(h.space_origin->head<3>().cwiseProduct(to_lps)) : Eigen::Vector3d::Zero();
  Volume geometry;
  set_geometry_from_axes(geometry, axes, origin, path, "space directions");
  if (volume) check_grid_fits(size, geometry, *volume, path);
  checked_voxel_bytes(size, ScalarType::U16, options, path, "sizes");

  // Key/value pairs: the Segmentation_* fields, SIV's label count, and the Segment<N>_* groups.
  std::map<std::string, std::string> kv;
  for (const auto& [k, v] : h.key_values) kv[k] = unescape_value(v);
  auto find = [&](const std::string& key) -> const std::string* {
    const auto it = kv.find(key);
    return it == kv.end() ? nullptr : &it->second;
  };
  for (const char* key : {"Segmentation_MasterRepresentation", "Segmentation_SourceRepresentation"})
    if (const std::string* v = find(key); v && trim(*v) != kBinaryLabelmap)
      throw InputError(path, key, "SIV reads binary labelmap segmentations; this one's source representation is \"" + *v + "\"");
  if (const std::string* v = find("Segmentation_ReferenceImageExtentOffset")) {
    const auto o = parse_ints(*v, 3, {path, "Segmentation_ReferenceImageExtentOffset"});
    report.reference_extent_offset = {o[0], o[1], o[2]};
  }
  std::array<std::int64_t, 3> legacy_offset{0, 0, 0};  // Slicer <= 4.10: Segment extents are in this frame
  if (const std::string* v = find("Segmentation_Extent")) {
    const auto e = parse_extent(*v, path, "Segmentation_Extent");
    legacy_offset = {e[0], e[2], e[4]};
  }
  Segmentation out;
  if (const std::string* v = find(kLabelCountKey)) {
    const std::int64_t c = parse_int(*v, {path, kLabelCountKey});
    if (c < 1 || c > kMaxLabelCount)
      throw InputError(path, kLabelCountKey, "must lie in 1.." + std::to_string(kMaxLabelCount) + ", found " + std::to_string(c));
    out.label_count = static_cast<int>(c);
  }

  std::map<int, std::map<std::string, std::string>> groups;
  for (const auto& [k, v] : kv) {
    if (k.size() < 9 || k.compare(0, 7, "Segment") != 0 || !std::isdigit(static_cast<unsigned char>(k[7]))) continue;
    std::size_t i = 7;
    std::int64_t index = 0;
    while (i < k.size() && std::isdigit(static_cast<unsigned char>(k[i])) && index <= 1'000'000) index = index * 10 + (k[i++] - '0');
    if (i >= k.size() || k[i] != '_' || index > 1'000'000) continue;
    groups[static_cast<int>(index)][k.substr(i + 1)] = v;
  }
  if (!groups.empty() && groups.rbegin()->first >= 65535)
    throw InputError(path, seg_key(groups.rbegin()->first, "ID"),
                     "SIV holds at most 65535 segments; this file has " + std::to_string(groups.rbegin()->first + 1));
  std::vector<FileSegment> segs;
  for (int i = 0; !groups.empty() && i <= groups.rbegin()->first; ++i) {
    const auto g = groups.find(i);
    if (g == groups.end() || !g->second.count("ID"))
      throw InputError(path, seg_key(i, "ID"),
                       "required field is missing (the file has segment fields up to index " +
                           std::to_string(groups.rbegin()->first) + ")");
    const auto& f = g->second;
    auto get = [&](const char* field) -> const std::string* {
      const auto it = f.find(field);
      return it == f.end() ? nullptr : &it->second;
    };
    FileSegment fsg;
    fsg.index = i;
    fsg.id = *get("ID");
    if (trim(fsg.id).empty() || has_control(fsg.id)) throw InputError(path, seg_key(i, "ID"), "must be non-empty and on one line");
    fsg.name = get("Name") ? *get("Name") : fsg.id;
    if (fsg.name.empty()) fsg.name = fsg.id;
    check_segment_name(fsg.name, path, seg_key(i, "Name"));
    const char* colour_field = get("Color") ? "Color" : get("DefaultColor") ? "DefaultColor" : nullptr;
    if (colour_field) {
      const auto c = parse_doubles(*get(colour_field), 3, {path, seg_key(i, colour_field)});
      for (const double v : c)
        if (v < 0 || v > 1)
          throw InputError(path, seg_key(i, colour_field), "colour components must lie in [0, 1], found " + number(v));
      fsg.colour = Rgba{static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]), 1.0f};
    }
    for (const char* flag : {"ColorAutoGenerated", "NameAutoGenerated"})
      if (const std::string* v = get(flag)) parse_flag(*v, path, seg_key(i, flag));
    if (const std::string* v = get("LabelValue")) {
      fsg.label_value = parse_int(*v, {path, seg_key(i, "LabelValue")});
      const std::int64_t most = max_label_value(h.type);
      if (fsg.label_value < 1 || fsg.label_value > most)
        throw InputError(path, seg_key(i, "LabelValue"),
                         "must lie in 1.." + std::to_string(most) +
                             (most < 65535 ? " (the largest value the file's \"" + std::string(nrrd_type_name(h.type)) + "\" samples hold)" : "") +
                             ", found " + std::to_string(fsg.label_value) + "; no voxel could hold it");
    }
    fsg.layer = layers > 1 ? i : 0;  // Slicer's default: one layer per segment
    if (const std::string* v = get("Layer")) fsg.layer = parse_int(*v, {path, seg_key(i, "Layer")});
    if (fsg.layer < 0 || fsg.layer >= layers)
      throw InputError(path, seg_key(i, "Layer"),
                       "layer " + std::to_string(fsg.layer) + " does not exist: the file has " + std::to_string(layers) +
                           (layers == 1 ? " layer" : " layers"));
    fsg.extent = {0, size.x - 1, 0, size.y - 1, 0, size.z - 1};
    if (const std::string* v = get("Extent")) {
      fsg.extent = parse_extent(*v, path, seg_key(i, "Extent"));
      for (int a = 0; a < 3; ++a) {
        fsg.extent[static_cast<std::size_t>(2 * a)] -= legacy_offset[static_cast<std::size_t>(a)];
        fsg.extent[static_cast<std::size_t>(2 * a + 1)] -= legacy_offset[static_cast<std::size_t>(a)];
      }
    }
    if (const std::string* v = get("Tags")) {
      for (auto& [k, tv] : parse_tags(*v, path, seg_key(i, "Tags"))) {
        const std::string field = seg_key(i, "Tags");
        if (k == kTagInterestLabel) {
          const std::int64_t l = parse_int(tv, {path, field + ": " + kTagInterestLabel});
          if (l < 1 || l > out.label_count)
            throw InputError(path, field,
                             kTagInterestLabel + " must lie in 1.." + std::to_string(out.label_count) + ", found " + std::to_string(l));
          fsg.interest_label = static_cast<int>(l);
        } else if (k == kTagOpacity) {
          const double o = parse_double(tv, {path, field + ": " + kTagOpacity});
          if (o < 0 || o > 1) throw InputError(path, field, kTagOpacity + " must lie in [0, 1], found " + number(o));
          fsg.opacity = static_cast<float>(o);
        } else if (k == kTagParent) {
          if (trim(tv).empty()) throw InputError(path, field, kTagParent + " must name a segment ID");
          fsg.parent_id = tv;
        } else {
          fsg.tags.emplace_back(std::move(k), std::move(tv));
        }
      }
    }
    segs.push_back(std::move(fsg));
  }

  // Segment IDs unique; (layer, label value) unique.
  {
    std::map<std::string, int> by_id;
    std::map<std::pair<std::int64_t, std::int64_t>, int> by_value;
    for (const FileSegment& s : segs) {
      if (const auto [it, fresh] = by_id.emplace(s.id, s.index); !fresh)
        throw InputError(path, seg_key(s.index, "ID"), "\"" + s.id + "\" is also the ID of segment " + std::to_string(it->second));
      if (const auto [it, fresh] = by_value.emplace(std::pair{s.layer, s.label_value}, s.index); !fresh)
        throw InputError(path, seg_key(s.index, "LabelValue"),
                         "segments " + std::to_string(it->second) + " and " + std::to_string(s.index) + " both have label value " +
                             std::to_string(s.label_value) + " in layer " + std::to_string(s.layer));
    }
  }

  // SIV ids: the label values where they are unique across layers, else the lowest free ids.
  {
    std::vector<bool> taken(65536, false);
    taken[0] = true;
    std::vector<FileSegment*> later;
    for (FileSegment& s : segs) {
      if (!taken[static_cast<std::size_t>(s.label_value)]) {
        s.siv_id = static_cast<std::uint16_t>(s.label_value);
        taken[static_cast<std::size_t>(s.label_value)] = true;
      } else {
        later.push_back(&s);
      }
    }
    std::size_t next = 1;
    for (FileSegment* s : later) {
      while (taken[next]) ++next;
      s->siv_id = static_cast<std::uint16_t>(next);
      taken[next] = true;
      report.warnings.push_back("segment \"" + s->name + "\": label value " + std::to_string(s->label_value) + " of layer " +
                                std::to_string(s->layer) + " is used in another layer; it gets id " + std::to_string(next));
    }
  }

  // The samples, flattened to one label per voxel.
  std::uint64_t sample_bytes = scalar_size(h.type);
  if (__builtin_mul_overflow(sample_bytes, static_cast<std::uint64_t>(layers), &sample_bytes) ||
      __builtin_mul_overflow(sample_bytes, static_cast<std::uint64_t>(size.count()), &sample_bytes) ||
      sample_bytes > options.max_volume_bytes)
    throw ResourceError(path, "sizes",
                        "the samples would need more than the limit of " + std::to_string(options.max_volume_bytes) +
                            " bytes (raise it with --max-memory or SIV_MAX_VOLUME_BYTES)");
  check_nrrd_data_length(h, path, sample_bytes);
  const std::vector<std::byte> bytes = h.data_files.empty() ? read_file(path) : std::vector<std::byte>{};
  std::vector<std::byte> samples(static_cast<std::size_t>(sample_bytes));
  if (read_nrrd_samples(h, bytes, path, options, samples) != kHostByteOrder) swap_bytes_inplace(samples, scalar_size(h.type));
  out.labels = Array3<std::uint16_t>(size, 0);
  out.spacing_mm = geometry.spacing_mm;
  out.origin_mm = geometry.origin_mm;
  out.direction = geometry.direction;

  FlattenTally tally;
  if (segs.empty()) {
    // A plain labelmap: one segment per distinct nonzero value.
    if (layers > 1)
      throw InputError(path, "sizes", "a 4D file without Segment<N>_ fields is not a segmentation SIV can read");
    report.is_plain_labelmap = true;
    std::vector<bool> present(65536, false);
    visit_samples(h.type, samples, [&](const auto* p) { collect_values(p, size.count(), size, present, path); });
    Flattening f;
    f.plain = true;
    visit_samples(h.type, samples, [&](const auto* p) { flatten(p, f, out.labels, report, tally, path); });
    for (std::size_t v = 1; v < present.size(); ++v)
      if (present[v]) {
        Segment seg;
        seg.id = static_cast<std::uint16_t>(v);
        seg.name = "Segment_" + std::to_string(v);
        seg.colour_rgba = default_colour(seg.id);
        out.segments.push_back(std::move(seg));
      }
    report.warnings.push_back("no Segment fields: read as a plain labelmap, one segment per value (" +
                              std::to_string(out.segments.size()) + " segments, interest label " +
                              std::to_string(kDefaultInterestLabel) + ")");
  } else {
    Flattening f;
    f.layers = layers;
    f.segs = &segs;
    f.lookup.resize(static_cast<std::size_t>(layers));
    for (const FileSegment& s : segs) {
      auto& lut = f.lookup[static_cast<std::size_t>(s.layer)];
      if (lut.size() <= static_cast<std::size_t>(s.label_value)) lut.resize(static_cast<std::size_t>(s.label_value) + 1, 0);
      lut[static_cast<std::size_t>(s.label_value)] = s.index + 1;
    }
    visit_samples(h.type, samples, [&](const auto* p) { flatten(p, f, out.labels, report, tally, path); });

    // The segment table, with unique names and parents resolved.
    std::map<std::string, std::uint16_t> siv_of;
    for (const FileSegment& s : segs) siv_of[s.id] = s.siv_id;
    SegmentIndex table;  // of out.segments, for the names taken so far
    for (const FileSegment& s : segs) {
      Segment seg;
      seg.id = s.siv_id;
      seg.name = unique_segment_name(table, s.name);
      if (seg.name != s.name)
        report.warnings.push_back("segment " + std::to_string(s.index) + ": the name \"" + s.name + "\" is taken; renamed \"" + seg.name + "\"");
      seg.colour_rgba = s.colour ? *s.colour : default_colour(seg.id);
      seg.colour_rgba[3] = s.opacity;
      seg.interest_label = s.interest_label;
      seg.slicer_id = s.id;
      seg.tags = s.tags;
      if (!s.parent_id.empty()) {
        const auto it = siv_of.find(s.parent_id);
        if (it == siv_of.end())
          throw InputError(path, seg_key(s.index, "Tags"), kTagParent + " names segment ID \"" + s.parent_id + "\", which is not in the file");
        seg.parent = it->second;
      }
      out.segments.push_back(std::move(seg));
      table.appended(out.segments.back(), out.segments.size() - 1);
    }
    const std::vector<bool> loops = parent_loops(out.segments);  // out.segments[i] is segs[i]'s
    for (std::size_t i = 0; i < segs.size(); ++i)
      if (loops[i])
        throw InputError(path, seg_key(segs[i].index, "Tags"), kTagParent + " makes segment \"" + segs[i].id + "\" its own ancestor");
  }

  report.layer_count = static_cast<int>(layers);
  check_segmentation(out, path);
  warn_flattening(tally, report, segs, layers, path);  // once the file is known to be good
  if (report_out) *report_out = std::move(report);
  return out;
}

}  // namespace siv
