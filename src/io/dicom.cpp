// DICOM input (issue 22): series found by SeriesInstanceUID, slices ordered by ImagePositionPatient on
// the slice normal, LPS geometry from ImageOrientationPatient (PS3.3 C.7.6.2.1.1), the modality rescale
// applied (C.11.1.1.2). The files and pixels come from io/dicom_files (GDCM); this file holds the rules.
#include "io/dicom.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/warnings.h"
#include "io/dicom_files.h"

namespace siv {
namespace {

namespace fs = std::filesystem;
using dicom::Frame;
using dicom::ImageHeader;

std::string mm(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// ---------------------------------------------------------------------------------------------------------
// Finding the files

constexpr int kMaxFolderDepth = 16;

// Every regular, non-hidden file under `folder` (recursively, sorted by path).
std::vector<fs::path> files_under(const fs::path& folder) {
  std::vector<fs::path> out;
  std::error_code ec;
  fs::recursive_directory_iterator it(folder, ec);
  if (ec) throw IoError(folder, "cannot list the folder: " + ec.message());
  for (const fs::recursive_directory_iterator end; it != end; it.increment(ec)) {
    if (ec) throw IoError(folder, "cannot list the folder: " + ec.message());
    const std::string name = it->path().filename().string();
    std::error_code type_ec;
    if (name.empty() || name[0] == '.') {
      if (it->is_directory(type_ec)) it.disable_recursion_pending();
      continue;
    }
    if (it->is_directory(type_ec)) {
      if (it.depth() >= kMaxFolderDepth) it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file(type_ec)) out.push_back(it->path());
  }
  if (ec) throw IoError(folder, "cannot list the folder: " + ec.message());
  std::sort(out.begin(), out.end());
  return out;
}

// The candidate files of a folder, DICOMDIR or single file.
std::vector<fs::path> input_files(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return files_under(path);
  if (!fs::exists(path, ec)) throw IoError(path, "no such file or folder");
  if (dicom::is_dicomdir(path)) return dicom::dicomdir_files(path);
  return {path};
}

// The image headers of every DICOM image among the input's files; non-DICOM files are skipped with one
// warning. InputError when none is left.
std::vector<ImageHeader> read_headers(const fs::path& path) {
  std::vector<ImageHeader> out;
  std::vector<fs::path> skipped;
  for (const fs::path& file : input_files(path)) {
    auto h = dicom::read_image_header(file);
    if (h)
      out.push_back(std::move(*h));
    else if (!dicom::has_dicom_magic(file))
      skipped.push_back(file);
  }
  std::error_code ec;
  if (out.empty() && skipped.size() == 1 && !fs::is_directory(path, ec))
    throw InputError(path, "preamble", "has no \"DICM\" at byte 128: not a DICOM Part 10 file");
  if (out.empty())
    throw InputError(path, "DICOM", "holds no DICOM image (no file with rows, columns and pixel data)");
  if (!skipped.empty())
    warn(path, "DICOM",
         std::to_string(skipped.size()) + (skipped.size() == 1 ? " file is" : " files are") +
             " not DICOM and left out (" + skipped.front().filename().string() + (skipped.size() > 1 ? ", ..." : "") + ")");
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// Series

struct Series {
  std::string uid;
  std::vector<const ImageHeader*> images;  // sorted by file name
};

std::vector<Series> group_series(const std::vector<ImageHeader>& headers) {
  std::map<std::string, Series> by_uid;
  for (const ImageHeader& h : headers) {
    Series& s = by_uid[h.series_uid];
    s.uid = h.series_uid;
    s.images.push_back(&h);
  }
  std::vector<Series> out;
  for (auto& [uid, s] : by_uid) out.push_back(std::move(s));
  // By series number (numerically where it is a number), then UID.
  const auto number = [](const Series& s) {
    char* end = nullptr;
    const std::string& n = s.images.front()->series_number;
    const double v = std::strtod(n.c_str(), &end);
    return n.empty() || *end ? std::numeric_limits<double>::infinity() : v;
  };
  std::stable_sort(out.begin(), out.end(), [&](const Series& a, const Series& b) {
    const double na = number(a), nb = number(b);
    return na != nb ? na < nb : a.uid < b.uid;
  });
  return out;
}

// The unit direction of the slice normal (row x column) of a frame's orientation, if well formed.
std::optional<Eigen::Vector3d> normal_of(const Frame& f) {
  if (!f.orientation) return std::nullopt;
  const auto& o = *f.orientation;
  const Eigen::Vector3d r(o[0], o[1], o[2]), c(o[3], o[4], o[5]);
  const Eigen::Vector3d n = r.cross(c);
  if (n.norm() < 1e-6) return std::nullopt;
  return n.normalized();
}

DicomSeriesInfo info_of(const Series& s) {
  DicomSeriesInfo info;
  const ImageHeader& first = *s.images.front();
  info.uid = s.uid;
  info.number = first.series_number;
  info.modality = first.modality;
  info.description = first.description;
  info.columns = first.columns;
  info.rows = first.rows;
  if (first.frames.front().pixel_spacing_mm) info.pixel_spacing_mm = *first.frames.front().pixel_spacing_mm;
  std::vector<double> d;
  const auto n = normal_of(first.frames.front());
  bool is_one_orientation = true;
  for (const ImageHeader* h : s.images) {
    info.files.push_back(h->file);
    info.slice_count += static_cast<std::int64_t>(h->frames.size());
    for (const Frame& f : h->frames) {
      const auto nf = normal_of(f);
      if (!n || !nf || (*nf - *n).norm() > 1e-4) is_one_orientation = false;
      if (n && f.position_mm) d.push_back(n->dot(*f.position_mm));
    }
  }
  if (!is_one_orientation) d.clear();  // no slice gap in a series of several orientations
  std::sort(d.begin(), d.end());
  std::vector<double> gaps;
  for (std::size_t i = 1; i < d.size(); ++i) gaps.push_back(d[i] - d[i - 1]);
  if (!gaps.empty()) {
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
    info.slice_gap_mm = gaps[gaps.size() / 2];
  }
  return info;
}

const Series& choose_series(const std::vector<Series>& all, const fs::path& path, const std::string& wanted) {
  const auto list = [&] {
    std::vector<DicomSeriesInfo> infos;
    for (const Series& s : all) infos.push_back(info_of(s));
    return describe_dicom_series(infos);
  };
  if (wanted.empty()) {
    if (all.size() == 1) return all.front();
    throw InputError(path, "--series",
                     "holds " + std::to_string(all.size()) +
                         " series; pick one with --series NUMBER or --series UID:\n" + list());
  }
  std::vector<const Series*> by_number;
  for (const Series& s : all) {
    if (s.uid == wanted) return s;
    if (s.images.front()->series_number == wanted) by_number.push_back(&s);
  }
  if (by_number.size() == 1) return *by_number.front();
  if (by_number.empty())
    throw InputError(path, "--series", "no series has the number or UID \"" + wanted + "\"; the input holds:\n" + list());
  throw InputError(path, "--series",
                   std::to_string(by_number.size()) + " series have the number " + wanted +
                       "; pick one by its UID:\n" + list());
}

// ---------------------------------------------------------------------------------------------------------
// Geometry

struct Plane {
  const ImageHeader* image;
  const Frame* frame;
  double depth_mm;  // position projected on the normal
};

std::string frame_name(const Plane& p) {
  std::string s = p.frame->file.string();
  if (p.image->frame_count > 1) s += " frame " + std::to_string(p.frame->index + 1);
  return s;
}

// Checks that every image of the series describes the same grid and samples as the first.
void check_images_alike(const Series& s) {
  const ImageHeader& a = *s.images.front();
  for (const ImageHeader* h : s.images) {
    if (h->photometric != "MONOCHROME2" && h->photometric != "MONOCHROME1")
      throw InputError(h->file, dicom::kPhotometric,
                       "is \"" + h->photometric + "\"; SIV reads greyscale (MONOCHROME1, MONOCHROME2) images only");
    if (h->samples_per_pixel != 1)
      throw InputError(h->file, dicom::kSamplesPerPixel,
                       "is " + std::to_string(h->samples_per_pixel) + ": colour images are not volumes SIV reads");
    if (h->bits_allocated != 8 && h->bits_allocated != 16 && h->bits_allocated != 32)
      throw InputError(h->file, dicom::kBitsAllocated,
                       "is " + std::to_string(h->bits_allocated) + "; SIV reads 8, 16 and 32-bit samples");
    if (h->rows != a.rows || h->columns != a.columns)
      throw InputError(h->file, h->rows != a.rows ? dicom::kRows : dicom::kColumns,
                       "the image is " + std::to_string(h->columns) + " x " + std::to_string(h->rows) + ", but " +
                           a.file.string() + " of the same series is " + std::to_string(a.columns) + " x " +
                           std::to_string(a.rows));
    if (h->bits_allocated != a.bits_allocated || h->pixel_representation != a.pixel_representation ||
        h->bits_stored != a.bits_stored)
      throw InputError(h->file, dicom::kBitsAllocated,
                       "the samples differ from those of " + a.file.string() + " (bits allocated/stored, sign)");
  }
}

struct Stack {
  std::vector<Plane> planes;  // sorted by depth
  Eigen::Matrix3d direction;  // columns: row direction, column direction, normal (LPS)
  Eigen::Vector2d pixel_spacing_mm;
  double gap_mm = 1;          // the (finest) gap between planes
  bool is_uneven = false;
};

Stack sort_planes(const Series& s, const fs::path& path, const DicomParams& params) {
  Stack st;
  const Frame* first = nullptr;
  for (const ImageHeader* h : s.images)
    for (const Frame& f : h->frames) {
      if (!f.position_mm)
        throw InputError(f.file, dicom::kPosition, f.position_error.empty() ? "is missing" : f.position_error);
      if (!f.orientation)
        throw InputError(f.file, dicom::kOrientation, f.orientation_error.empty() ? "is missing" : f.orientation_error);
      if (!f.pixel_spacing_error.empty()) throw InputError(f.file, dicom::kPixelSpacing, f.pixel_spacing_error);
      const auto& o = *f.orientation;
      const Eigen::Vector3d r(o[0], o[1], o[2]), c(o[3], o[4], o[5]);
      if (std::abs(r.norm() - 1) > 1e-3 || std::abs(c.norm() - 1) > 1e-3 || std::abs(r.dot(c)) > 1e-3)
        throw InputError(f.file, dicom::kOrientation,
                         "the row (" + mm(r.x()) + ", " + mm(r.y()) + ", " + mm(r.z()) + ") and column (" + mm(c.x()) +
                             ", " + mm(c.y()) + ", " + mm(c.z()) + ") directions are not orthogonal unit vectors");
      if (!first) {
        first = &f;
        st.direction.col(0) = r.normalized();
        st.direction.col(1) = c.normalized();
        st.direction.col(2) = r.cross(c).normalized();
      } else if ((st.direction.col(0) - r).norm() > 1e-4 || (st.direction.col(1) - c).norm() > 1e-4) {
        throw InputError(f.file, dicom::kOrientation,
                         "differs from that of " + first->file.string() +
                             " in the same series (mixed orientations: a localizer? pick another series)");
      }
      st.planes.push_back({h, &f, 0});
    }
  const Eigen::Vector3d n = st.direction.col(2);
  for (Plane& p : st.planes) p.depth_mm = n.dot(*p.frame->position_mm);
  std::stable_sort(st.planes.begin(), st.planes.end(),
                   [](const Plane& a, const Plane& b) { return a.depth_mm < b.depth_mm; });

  // In-plane spacing: the first plane's, and every plane must agree.
  const Frame& f0 = *st.planes.front().frame;
  if (!f0.pixel_spacing_mm)
    throw InputError(f0.file, dicom::kPixelSpacing, "is missing (in the image and its functional groups)");
  st.pixel_spacing_mm = *f0.pixel_spacing_mm;
  for (const Plane& p : st.planes) {
    if (!p.frame->pixel_spacing_mm)
      throw InputError(p.frame->file, dicom::kPixelSpacing, "is missing (" + f0.file.string() + " of the same series has it)");
    if ((*p.frame->pixel_spacing_mm - st.pixel_spacing_mm).norm() > 1e-4)
      throw InputError(p.frame->file, dicom::kPixelSpacing,
                       "differs from that of " + f0.file.string() + " in the same series");
  }

  // Gaps along the normal: no duplicates, even (or resampled).
  const std::size_t count = st.planes.size();
  if (count == 1) {
    const ImageHeader& h = *st.planes.front().image;
    if (h.spacing_between_slices_mm && *h.spacing_between_slices_mm > 0)
      st.gap_mm = *h.spacing_between_slices_mm;
    else if (h.slice_thickness_mm && *h.slice_thickness_mm > 0)
      st.gap_mm = *h.slice_thickness_mm;
    else
      warn(h.file, "SliceThickness (0018,0050)", "one slice and no slice thickness: 1 mm taken");
    return st;
  }
  // Gantry tilt, checked before the gaps (which a tilt makes uneven too): the positions must move along the
  // normal only; a tilted gantry shears the stack.
  const Eigen::Vector3d p0 = *st.planes.front().frame->position_mm;
  for (const Plane& p : st.planes) {
    const Eigen::Vector3d across = *p.frame->position_mm - p0 - (p.depth_mm - st.planes.front().depth_mm) * n;
    const double allowed = std::max(1e-2, 1e-3 * std::abs(p.depth_mm - st.planes.front().depth_mm));
    if (across.norm() > allowed) {
      const ImageHeader& h = *p.image;
      const std::string tilt = h.gantry_tilt_deg && *h.gantry_tilt_deg != 0
                                   ? "is " + mm(*h.gantry_tilt_deg) + " degrees: "
                                   : std::string();
      throw InputError(p.frame->file, tilt.empty() ? dicom::kPosition : dicom::kGantryTilt,
                       tilt + "gantry tilt: the slices are sheared, " + frame_name(p) + " lies " + mm(across.norm()) +
                           " mm off the slice normal through " + frame_name(st.planes.front()) +
                           "; SIV does not de-shear tilted series (reconstruct them without tilt)");
    }
  }
  double finest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < count; ++i) {
    const double gap = st.planes[i].depth_mm - st.planes[i - 1].depth_mm;
    if (gap < 1e-3)
      throw InputError(st.planes[i].frame->file, dicom::kPosition,
                       "the same position as " + frame_name(st.planes[i - 1]) + " (gap " + mm(gap) +
                           " mm along the slice normal): duplicate slices, or several echoes or phases in one series");
    finest = std::min(finest, gap);
  }
  st.gap_mm = finest;
  const double tolerance = std::max(1e-3, 0.01 * finest);
  for (std::size_t i = 1; i < count; ++i) {
    const double gap = st.planes[i].depth_mm - st.planes[i - 1].depth_mm;
    if (gap - finest <= tolerance) continue;
    st.is_uneven = true;
    if (!params.resample_uneven)
      throw InputError(path, dicom::kPosition,
                       "uneven slice gaps: " + frame_name(st.planes[i - 1]) + " and " + frame_name(st.planes[i]) +
                           " lie " + mm(gap) + " mm apart, the finest gap is " + mm(finest) +
                           " mm; give --resample-uneven to resample the series to " + mm(finest) + " mm");
  }

  return st;
}

// ---------------------------------------------------------------------------------------------------------
// Values

// The stored sample `i` of a frame's bytes: unused high bits dropped, signed values sign-extended.
std::int64_t stored_sample(const std::byte* frame, std::int64_t i, const ImageHeader& h) {
  std::uint64_t raw = 0;
  switch (h.bits_allocated) {
    case 8: raw = static_cast<std::uint8_t>(frame[i]); break;
    case 16: {
      std::uint16_t v;
      std::memcpy(&v, frame + 2 * i, 2);
      raw = v;
      break;
    }
    default: {
      std::uint32_t v;
      std::memcpy(&v, frame + 4 * i, 4);
      raw = v;
      break;
    }
  }
  const int shift = h.high_bit + 1 - h.bits_stored;
  raw = (raw >> shift) & ((std::uint64_t{1} << h.bits_stored) - 1);
  if (h.pixel_representation == 1 && (raw >> (h.bits_stored - 1)) & 1)
    return static_cast<std::int64_t>(raw) - (std::int64_t{1} << h.bits_stored);
  return static_cast<std::int64_t>(raw);
}

bool is_whole(double v) { return std::floor(v) == v && std::abs(v) < 9e15; }

// The narrowest type that holds every value in [lo, hi]: integers if `integral`, else f32 (f64 when f32
// would round the stored integers: 32-bit samples).
ScalarType narrowest_type(double lo, double hi, bool integral, int bits_allocated) {
  if (integral) {
    if (lo >= 0 && hi <= 255) return ScalarType::U8;
    if (lo >= -128 && hi <= 127) return ScalarType::I8;
    if (lo >= 0 && hi <= 65535) return ScalarType::U16;
    if (lo >= -32768 && hi <= 32767) return ScalarType::I16;
    if (lo >= 0 && hi <= 4294967295.0) return ScalarType::U32;
    if (lo >= -2147483648.0 && hi <= 2147483647.0) return ScalarType::I32;
    return ScalarType::F64;
  }
  return bits_allocated > 16 ? ScalarType::F64 : ScalarType::F32;
}

// One output slice: planes[a] * (1 - t) + planes[b] * t.
struct SliceSource {
  std::size_t a = 0, b = 0;
  double t = 0;
};

std::vector<SliceSource> slice_sources(const Stack& st) {
  std::vector<SliceSource> out;
  if (!st.is_uneven) {
    for (std::size_t i = 0; i < st.planes.size(); ++i) out.push_back({i, i, 0});
    return out;
  }
  const double d0 = st.planes.front().depth_mm;
  const double span = st.planes.back().depth_mm - d0;
  const auto count = static_cast<std::size_t>(std::llround(span / st.gap_mm)) + 1;
  std::size_t a = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double d = std::min(d0 + static_cast<double>(k) * st.gap_mm, st.planes.back().depth_mm);
    while (a + 2 < st.planes.size() && st.planes[a + 1].depth_mm <= d) ++a;
    const std::size_t b = std::min(a + 1, st.planes.size() - 1);
    const double width = st.planes[b].depth_mm - st.planes[a].depth_mm;
    const double t = width > 0 ? std::clamp((d - st.planes[a].depth_mm) / width, 0.0, 1.0) : 0.0;
    out.push_back({a, b, t});
  }
  return out;
}

template <class T>
void fill_slices(Array3<T>& out, const Stack& st, const std::vector<SliceSource>& sources,
                 const std::map<const ImageHeader*, std::vector<std::byte>>& pixels) {
  const std::int64_t plane = out.size().x * out.size().y;
  const auto frame_bytes = [&](const Plane& p) {
    const ImageHeader& h = *p.image;
    return pixels.at(&h).data() + static_cast<std::size_t>(p.frame->index) * static_cast<std::size_t>(plane) *
                                      static_cast<std::size_t>(h.bits_allocated / 8);
  };
  T* dst = out.data().data();
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const SliceSource& src = sources[k];
    const Plane& pa = st.planes[src.a];
    const Plane& pb = st.planes[src.b];
    const std::byte* a = frame_bytes(pa);
    const std::byte* b = frame_bytes(pb);
    T* slice = dst + static_cast<std::int64_t>(k) * plane;
    for (std::int64_t i = 0; i < plane; ++i) {
      double v = static_cast<double>(stored_sample(a, i, *pa.image)) * pa.frame->slope + pa.frame->intercept;
      if (src.t > 0) {
        const double w = static_cast<double>(stored_sample(b, i, *pb.image)) * pb.frame->slope + pb.frame->intercept;
        v = v * (1 - src.t) + w * src.t;
      }
      if constexpr (std::is_integral_v<T>)
        slice[i] = static_cast<T>(std::llround(v));
      else
        slice[i] = static_cast<T>(v);
    }
  }
}

std::string unit_of(const ImageHeader& h) {
  if (!h.rescale_type.empty() && h.rescale_type != "US") return h.rescale_type;
  if (h.modality == "CT") return "HU";
  if (!h.units.empty()) return h.units;
  return "";
}

}  // namespace

bool is_dicom_input(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return fs::is_regular_file(path, ec) && dicom::has_dicom_magic(path);
  // Breadth first, so a folder of PNG slices is judged by its own files without walking far.
  std::vector<fs::path> level{path};
  for (int depth = 0; depth < 4 && !level.empty(); ++depth) {
    std::vector<fs::path> next;
    for (const fs::path& folder : level) {
      fs::directory_iterator it(folder, ec);
      if (ec) continue;
      for (const fs::directory_iterator end; it != end; it.increment(ec)) {
        if (ec) break;
        const std::string name = it->path().filename().string();
        if (name.empty() || name[0] == '.') continue;
        std::error_code type_ec;
        if (it->is_directory(type_ec))
          next.push_back(it->path());
        else if (it->is_regular_file(type_ec) && dicom::has_dicom_magic(it->path()))
          return true;
      }
    }
    std::sort(next.begin(), next.end());
    level = std::move(next);
  }
  return false;
}

std::vector<DicomSeriesInfo> list_dicom_series(const fs::path& path) {
  const std::vector<ImageHeader> headers = read_headers(path);
  std::vector<DicomSeriesInfo> out;
  for (const Series& s : group_series(headers)) out.push_back(info_of(s));
  return out;
}

std::string describe_dicom_series(const std::vector<DicomSeriesInfo>& series) {
  std::ostringstream os;
  char line[512];
  std::snprintf(line, sizeof line, "  %-8s %-8s %7s  %-17s %-28s %s\n", "series", "modality", "images", "size",
                "spacing (mm)", "description / UID");
  os << line;
  for (const DicomSeriesInfo& s : series) {
    const std::string size = std::to_string(s.columns) + " x " + std::to_string(s.rows) + " x " + std::to_string(s.slice_count);
    const std::string spacing = s.pixel_spacing_mm.x() > 0
                                    ? mm(s.pixel_spacing_mm.x()) + " x " + mm(s.pixel_spacing_mm.y()) + " x " +
                                          (s.slice_gap_mm > 0 ? mm(s.slice_gap_mm) : std::string("?"))
                                    : std::string("?");
    std::snprintf(line, sizeof line, "  %-8s %-8s %7lld  %-17s %-28s %s\n", s.number.empty() ? "-" : s.number.c_str(),
                  s.modality.empty() ? "-" : s.modality.c_str(), static_cast<long long>(s.slice_count), size.c_str(),
                  spacing.c_str(), s.description.empty() ? "(no description)" : s.description.c_str());
    os << line << "  " << std::string(74, ' ') << "UID " << (s.uid.empty() ? "(none)" : s.uid) << "\n";
  }
  return os.str();
}

Volume read_dicom(const fs::path& path, const DicomParams& params, const ReadOptions& options) {
  const std::vector<ImageHeader> headers = read_headers(path);
  const std::vector<Series> all = group_series(headers);
  const Series& series = choose_series(all, path, params.series);
  check_images_alike(series);
  const Stack st = sort_planes(series, path, params);
  const ImageHeader& first = *series.images.front();

  // Sizes and the memory limit, before any pixel is decoded.
  const std::vector<SliceSource> sources = slice_sources(st);
  const Size3 size{first.columns, first.rows, static_cast<std::int64_t>(sources.size())};
  const ScalarType stored_type = first.bits_allocated == 8 ? ScalarType::U8
                                 : first.bits_allocated == 16 ? ScalarType::U16
                                                              : ScalarType::U32;
  checked_voxel_bytes({first.columns, first.rows, static_cast<std::int64_t>(st.planes.size())}, stored_type, options,
                      path, "DICOM");
  checked_voxel_bytes(size, stored_type, options, path, "DICOM");

  // Decode every file once; the value range picks the type.
  std::map<const ImageHeader*, std::vector<std::byte>> pixels;
  for (const ImageHeader* h : series.images) pixels[h] = dicom::decode_pixels(*h);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  bool integral = true;
  const std::int64_t plane = first.columns * first.rows;
  for (const Plane& p : st.planes) {
    const ImageHeader& h = *p.image;
    if (!is_whole(p.frame->slope) || !is_whole(p.frame->intercept)) integral = false;
    const std::byte* bytes = pixels.at(&h).data() + static_cast<std::size_t>(p.frame->index) *
                                                        static_cast<std::size_t>(plane) *
                                                        static_cast<std::size_t>(h.bits_allocated / 8);
    std::int64_t smin = std::numeric_limits<std::int64_t>::max(), smax = std::numeric_limits<std::int64_t>::min();
    for (std::int64_t i = 0; i < plane; ++i) {
      const std::int64_t s = stored_sample(bytes, i, h);
      smin = std::min(smin, s);
      smax = std::max(smax, s);
    }
    const double a = static_cast<double>(smin) * p.frame->slope + p.frame->intercept;
    const double b = static_cast<double>(smax) * p.frame->slope + p.frame->intercept;
    lo = std::min({lo, a, b});
    hi = std::max({hi, a, b});
  }
  const ScalarType type = narrowest_type(lo, hi, integral, first.bits_allocated);
  checked_voxel_bytes(size, type, options, path, "DICOM");

  Volume v;
  v.voxels = make_voxel_array(type, size);
  std::visit([&](auto& a) { fill_slices(a, st, sources, pixels); }, v.voxels);
  v.direction = st.direction;
  v.spacing_mm = Eigen::Vector3d(st.pixel_spacing_mm.x(), st.pixel_spacing_mm.y(), st.gap_mm);
  v.origin_mm = *st.planes.front().frame->position_mm;
  v.unit = unit_of(first);
  v.source_path = path;
  if (first.photometric == "MONOCHROME1")
    warn(first.file, dicom::kPhotometric,
         "MONOCHROME1: scanners show low values bright; SIV keeps the values as stored (after rescale)");
  return v;
}

}  // namespace siv
