// One entry point for reading and writing volumes in any supported format.
#include "io/volume_io.h"

#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "io/metaimage.h"
#include "io/nifti.h"
#include "io/text_fields.h"

namespace siv {

namespace {

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool has_integer_conversion(const std::string& name) {
  for (std::size_t i = 0; i + 1 < name.size(); ++i) {
    if (name[i] != '%') continue;
    std::size_t j = i + 1;
    while (j < name.size() && std::isdigit(static_cast<unsigned char>(name[j]))) ++j;
    if (j < name.size() && name[j] == 'd') return true;
  }
  return false;
}

// Reads up to 352 bytes from the start of a file for sniffing; empty if it cannot be read.
std::string file_start(const std::filesystem::path& path) {
  std::string out(352, '\0');
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return {};
  out.resize(std::fread(out.data(), 1, out.size(), f));
  std::fclose(f);
  return out;
}

}  // namespace

std::string_view to_string(VolumeFormat format) {
  switch (format) {
    case VolumeFormat::Nrrd: return "NRRD";
    case VolumeFormat::Nifti: return "NIfTI-1";
    case VolumeFormat::MetaImage: return "MetaImage";
    case VolumeFormat::Raw: return "raw";
    case VolumeFormat::SliceSequence: return "slice sequence";
    case VolumeFormat::Dicom: return "DICOM";
  }
  return "?";
}

std::optional<VolumeFormat> detect_volume_format(const std::filesystem::path& path) {
  const std::string name = to_lower(path.filename().string());
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec) && is_dicom_input(path)) return VolumeFormat::Dicom;
  if (std::filesystem::is_directory(path, ec) || has_integer_conversion(name)) return VolumeFormat::SliceSequence;
  if (ends_with(name, ".nrrd") || ends_with(name, ".nhdr")) return VolumeFormat::Nrrd;
  if (ends_with(name, ".nii") || ends_with(name, ".nii.gz") || ends_with(name, ".hdr") || ends_with(name, ".img") ||
      ends_with(name, ".img.gz"))
    return VolumeFormat::Nifti;
  if (ends_with(name, ".mha") || ends_with(name, ".mhd")) return VolumeFormat::MetaImage;
  if (ends_with(name, ".raw")) return VolumeFormat::Raw;
  if (ends_with(name, ".dcm") || name == "dicomdir" || is_dicom_input(path)) return VolumeFormat::Dicom;
  // Unknown extension: look at the magic bytes.
  const std::string head = file_start(path);
  if (head.rfind("NRRD000", 0) == 0) return VolumeFormat::Nrrd;
  if (head.size() >= 348 && (std::memcmp(head.data() + 344, "n+1", 4) == 0 || std::memcmp(head.data() + 344, "ni1", 4) == 0))
    return VolumeFormat::Nifti;
  if (head.find("ObjectType") != std::string::npos || head.find("NDims") != std::string::npos) return VolumeFormat::MetaImage;
  return std::nullopt;
}

Volume read_volume(const std::filesystem::path& path, const VolumeReadParams& params) {
  if (params.raw) return read_raw(path, *params.raw, params.options);
  const auto format = detect_volume_format(path);
  if (!format) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw IoError(path, "no such file");
    throw InputError(path, "format",
                     "cannot tell the format (SIV reads .nrrd .nhdr .nii .nii.gz .hdr .mha .mhd, DICOM files, "
                     "folders and DICOMDIRs, slice folders and patterns; raw files need --raw-size and --raw-type)");
  }
  switch (*format) {
    case VolumeFormat::Nrrd: return read_nrrd(path, params.options);
    case VolumeFormat::Nifti: return read_nifti(path, params.options);
    case VolumeFormat::MetaImage: return read_metaimage(path, params.options);
    case VolumeFormat::SliceSequence: return read_slice_sequence(path, params.slices, params.options);
    case VolumeFormat::Dicom: return read_dicom(path, params.dicom, params.options);
    case VolumeFormat::Raw:
      throw InputError(path, "format", "a raw file needs its size and type (--raw-size X,Y,Z --raw-type i16)");
  }
  throw InputError(path, "format", "unsupported format");
}

void write_volume(const Volume& volume, const std::filesystem::path& path, const VolumeWriteParams& params) {
  const std::string name = to_lower(path.filename().string());
  if (has_integer_conversion(name) && ends_with(name, ".png")) return write_slice_sequence(volume, path);
  if (ends_with(name, ".nrrd") || ends_with(name, ".nhdr")) return write_nrrd(volume, path, params.nrrd);
  if (ends_with(name, ".nii") || ends_with(name, ".nii.gz") || ends_with(name, ".hdr")) return write_nifti(volume, path);
  if (ends_with(name, ".mha") || ends_with(name, ".mhd")) return write_metaimage(volume, path, params.compress);
  throw InputError(path, "format",
                   "cannot tell the output format from the name (use .nrrd .nhdr .nii .nii.gz .hdr .mha .mhd, or "
                   "a pattern like slice_%03d.png)");
}

}  // namespace siv
