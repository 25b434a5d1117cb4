// Writing NRRD0004 volumes: attached (.nrrd) or detached (.nhdr + data file), in LPS space, little-endian.
#include <charconv>
#include <cmath>

#include "core/error.h"
#include "io/file_io.h"
#include "io/nrrd.h"
#include "io/nrrd_header.h"

namespace siv {
namespace {

// Shortest text that reads back as the same double.
std::string number(double v) {
  if (v == 0) return "0";  // also turns -0 into 0
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string vector_text(const Eigen::Vector3d& v) {
  return "(" + number(v.x()) + "," + number(v.y()) + "," + number(v.z()) + ")";
}

std::string_view data_suffix(NrrdEncoding e) {
  switch (e) {
    case NrrdEncoding::Raw: return ".raw";
    case NrrdEncoding::Gzip: return ".raw.gz";
    case NrrdEncoding::Bzip2: return ".raw.bz2";
    case NrrdEncoding::Ascii:
    case NrrdEncoding::Hex: return ".txt";
  }
  return ".raw";
}

template <class T>
void append_ascii(std::vector<std::byte>& out, std::span<const T> samples, std::int64_t row) {
  char buf[40];
  std::int64_t i = 0;
  for (const T s : samples) {
    char* end;
    if constexpr (std::is_floating_point_v<T>) {
      if (std::isnan(s)) end = std::copy_n("nan", 3, buf);
      else if (std::isinf(s)) end = s > 0 ? std::copy_n("inf", 3, buf) : std::copy_n("-inf", 4, buf);
      else end = std::to_chars(buf, buf + sizeof buf, s).ptr;
    } else {
      end = std::to_chars(buf, buf + sizeof buf, s).ptr;
    }
    const auto* p = reinterpret_cast<const std::byte*>(buf);
    out.insert(out.end(), p, reinterpret_cast<const std::byte*>(end));
    out.push_back(static_cast<std::byte>(++i % row == 0 ? '\n' : ' '));
  }
}

std::vector<std::byte> encode_samples(const Volume& volume, const NrrdWriteOptions& options) {
  const auto raw = voxel_bytes(volume);
  switch (options.encoding) {
    case NrrdEncoding::Raw: return {raw.begin(), raw.end()};
    case NrrdEncoding::Gzip: return deflate_bytes(raw, DeflateFormat::Gzip, options.gzip_level);
    case NrrdEncoding::Bzip2: return bzip2_bytes(raw);
    case NrrdEncoding::Ascii: {
      std::vector<std::byte> out;
      visit_voxels(volume, [&](const auto& a) { append_ascii(out, a.data(), std::max<std::int64_t>(a.size().x, 1)); });
      return out;
    }
    case NrrdEncoding::Hex: {
      static const char digits[] = "0123456789abcdef";
      std::vector<std::byte> out;
      out.reserve(raw.size() * 2 + raw.size() / 32);
      for (std::size_t i = 0; i < raw.size(); ++i) {
        const auto b = static_cast<unsigned>(raw[i]);
        out.push_back(static_cast<std::byte>(digits[b >> 4]));
        out.push_back(static_cast<std::byte>(digits[b & 15]));
        if (i % 32 == 31 || i + 1 == raw.size()) out.push_back(static_cast<std::byte>('\n'));
      }
      return out;
    }
  }
  return {};
}

}  // namespace

void write_nrrd(const Volume& volume, const std::filesystem::path& path, const NrrdWriteOptions& options) {
  if (static_cast<std::uint32_t>(options.gzip_level) - 1 > 8)
    throw InputError(path, "gzip level", "must lie in 1..9, found " + std::to_string(options.gzip_level));
  if (kHostByteOrder != ByteOrder::Little) throw Error("write_nrrd: big-endian hosts are not supported");
  const Size3 s = volume.size();
  const Eigen::Matrix3d axes = volume.direction * volume.spacing_mm.asDiagonal();
  const bool detached = path.extension() == ".nhdr";

  std::string header = "NRRD0004\n# Written by SIV\n";
  header += "type: " + std::string(nrrd_type_name(volume.type())) + "\n";
  header += "dimension: 3\n";
  header += "space: left-posterior-superior\n";
  header += "sizes: " + std::to_string(s.x) + " " + std::to_string(s.y) + " " + std::to_string(s.z) + "\n";
  header += "space directions: " + vector_text(axes.col(0)) + " " + vector_text(axes.col(1)) + " " +
            vector_text(axes.col(2)) + "\n";
  header += "kinds: domain domain domain\n";
  if (scalar_size(volume.type()) > 1 && options.encoding != NrrdEncoding::Ascii) header += "endian: little\n";
  header += "encoding: " + std::string(nrrd_encoding_name(options.encoding)) + "\n";
  header += "space origin: " + vector_text(volume.origin_mm) + "\n";
  if (!volume.unit.empty()) {
    if (volume.unit.find('\n') != std::string::npos) throw InputError(path, "sample units", "must not contain a line break");
    header += "sample units: " + volume.unit + "\n";
  }

  std::vector<std::byte> data = encode_samples(volume, options);
  if (!detached) {
    header += "\n";
    std::vector<std::byte> out;
    out.reserve(header.size() + data.size());
    append_text(out, header);
    out.insert(out.end(), data.begin(), data.end());
    write_file_atomic(path, out);
    return;
  }
  std::filesystem::path data_path = path;
  data_path.replace_extension(std::string(data_suffix(options.encoding)));
  header += "data file: " + data_path.filename().string() + "\n";
  std::vector<PendingFile> files(2);
  files[0].path = path;
  append_text(files[0].bytes, header);
  files[1].path = data_path;
  files[1].bytes = std::move(data);
  write_files_atomic(files);
}

}  // namespace siv
