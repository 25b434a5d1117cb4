// A numbered sequence of 2D slices read as one volume (thesis section 5.1): naming and selecting the slice
// files, decoding greyscale PNG (libpng) and TIFF (libtiff) slices straight into the voxel array, and
// writing a volume back out as 8/16-bit PNG slices.
#include "io/slice_sequence.h"

#include <png.h>
#include <tiffio.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <utility>

#include "core/byte_order.h"
#include "core/error.h"
#include "io/file_io.h"

namespace siv {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------------------
// Slice file names

enum class SliceFormat { Png, Tiff };

std::optional<SliceFormat> format_from_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png") return SliceFormat::Png;
  if (ext == ".tif" || ext == ".tiff") return SliceFormat::Tiff;
  return std::nullopt;
}

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

struct NumberedFile {
  std::int64_t number = 0;
  fs::path path;
};

// A file name split around its slice number: prefix, digits, suffix (extension included).
struct NameParts {
  std::string prefix, digits, suffix;
};

// Splits `name` around its last run of digits; nullopt if it holds none.
std::optional<NameParts> split_at_last_number(const std::string& name) {
  std::size_t end = name.size();
  while (end > 0 && !is_digit(name[end - 1])) --end;
  if (end == 0) return std::nullopt;
  std::size_t begin = end;
  while (begin > 0 && is_digit(name[begin - 1])) --begin;
  return NameParts{name.substr(0, begin), name.substr(begin, end - begin), name.substr(end)};
}

std::int64_t parse_slice_number(const std::string& digits, const fs::path& file) {
  std::int64_t n = 0;
  const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (ec != std::errc() || p != digits.data() + digits.size())
    throw InputError(file, "slice number", "'" + digits + "' is too large for a slice number");
  return n;
}

// "slice_#.png (12 files)" for error messages.
std::string describe_series(const std::string& prefix, const std::string& suffix, std::size_t count) {
  return prefix + "#" + suffix + " (" + std::to_string(count) + (count == 1 ? " file)" : " files)");
}

// Every numbered .png/.tif/.tiff file of `folder`; they must form one series (one prefix and suffix).
std::vector<NumberedFile> list_numbered_folder(const fs::path& folder) {
  std::map<std::pair<std::string, std::string>, std::vector<NumberedFile>> series;
  std::error_code ec;
  fs::directory_iterator it(folder, ec);
  if (ec) throw IoError(folder, "cannot list the folder: " + ec.message());
  for (const fs::directory_iterator end; it != end; it.increment(ec)) {
    if (ec) throw IoError(folder, "cannot list the folder: " + ec.message());
    const fs::path& path = it->path();
    const std::string name = path.filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code type_ec;
    if (!fs::is_regular_file(path, type_ec) || !format_from_extension(path)) continue;
    const auto parts = split_at_last_number(name);
    if (!parts) continue;
    series[{parts->prefix, parts->suffix}].push_back({parse_slice_number(parts->digits, path), path});
  }
  if (ec) throw IoError(folder, "cannot list the folder: " + ec.message());
  if (series.empty())
    throw InputError(folder, "slices",
                     "the folder holds no .png, .tif or .tiff file with a number in its name");
  if (series.size() > 1) {
    std::string list;
    for (const auto& [key, files] : series)
      list += (list.empty() ? "" : ", ") + describe_series(key.first, key.second, files.size());
    throw InputError(folder, "slices",
                     "the folder holds several numbered series: " + list +
                         "; name one with a pattern such as " + (folder / "slice_%03d.png").string());
  }
  return std::move(series.begin()->second);
}

// A file-name pattern "prefix%0Nd suffix" ("%%" stands for '%').
struct NamePattern {
  std::string prefix, suffix;
  int width = 0;  // minimum digit count when writing (the N of %0Nd; 0 for %d)
};

// Parses the one %d / %0Nd conversion of a file name; nullopt if the name holds no conversion at all.
std::optional<NamePattern> parse_name_pattern(const std::string& name, const fs::path& pattern) {
  NamePattern out;
  int conversions = 0;
  for (std::size_t i = 0; i < name.size(); ++i) {
    std::string& part = conversions == 0 ? out.prefix : out.suffix;
    if (name[i] != '%') {
      part += name[i];
      continue;
    }
    if (i + 1 < name.size() && name[i + 1] == '%') {
      part += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    const bool zero_pad = j < name.size() && name[j] == '0';
    if (zero_pad) ++j;
    const std::size_t width_begin = j;
    while (j < name.size() && is_digit(name[j])) ++j;
    const std::string width = name.substr(width_begin, j - width_begin);
    if (j >= name.size() || name[j] != 'd' || (!width.empty() && !zero_pad) || width.size() > 2)
      throw InputError(pattern, "pattern",
                       "unsupported conversion '" + name.substr(i, std::min(j + 1, name.size()) - i) +
                           "' in the file name; use %d or a zero-padded %0Nd such as %03d (and %% for '%')");
    if (++conversions > 1)
      throw InputError(pattern, "pattern",
                       "the file name holds more than one number conversion; use exactly one");
    out.width = width.empty() ? 0 : std::stoi(width);
    i = j;
  }
  if (conversions == 0) return std::nullopt;
  return out;
}

NamePattern require_name_pattern(const fs::path& pattern) {
  const auto parsed = parse_name_pattern(pattern.filename().string(), pattern);
  if (!parsed)
    throw InputError(pattern, "pattern",
                     "is neither a folder nor a file-name pattern with one %d or %0Nd conversion "
                     "(such as ct/slice_%03d.png)");
  if (!format_from_extension(pattern))
    throw InputError(pattern, "pattern", "the slice files must end in .png, .tif or .tiff");
  return *parsed;
}

// The files of the folder that match the pattern; the number may have any count of digits.
std::vector<NumberedFile> list_matching_pattern(const fs::path& pattern) {
  const NamePattern name_pattern = require_name_pattern(pattern);
  const fs::path folder = pattern.has_parent_path() ? pattern.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(pattern, "pattern", "the folder " + folder.string() + " does not exist");
  std::vector<NumberedFile> out;
  fs::directory_iterator it(folder, ec);
  if (ec) throw IoError(folder, "cannot list the folder: " + ec.message());
  const std::size_t fixed = name_pattern.prefix.size() + name_pattern.suffix.size();
  for (const fs::directory_iterator end; it != end; it.increment(ec)) {
    if (ec) throw IoError(folder, "cannot list the folder: " + ec.message());
    const std::string name = it->path().filename().string();
    if (name.size() <= fixed || !name.starts_with(name_pattern.prefix) ||
        !name.ends_with(name_pattern.suffix))
      continue;
    const std::string digits = name.substr(name_pattern.prefix.size(), name.size() - fixed);
    if (!std::all_of(digits.begin(), digits.end(), is_digit)) continue;
    std::error_code type_ec;
    if (!fs::is_regular_file(it->path(), type_ec)) continue;
    const fs::path path = pattern.has_parent_path() ? folder / name : fs::path(name);
    out.push_back({parse_slice_number(digits, path), path});
  }
  if (ec) throw IoError(folder, "cannot list the folder: " + ec.message());
  if (out.empty()) throw InputError(pattern, "slices", "no file matches the pattern");
  return out;
}

std::string describe_selection(const SliceSelection& s) {
  std::string out =
      std::to_string(s.first) + ".." + (s.last < 0 ? std::string("highest") : std::to_string(s.last));
  if (s.step != 1) out += " step " + std::to_string(s.step);
  return out;
}

void validate_selection(const SliceSelection& s, const fs::path& pattern) {
  if (s.step < 1)
    throw InputError(pattern, "slices", "the step is " + std::to_string(s.step) + "; it must be at least 1");
  if (s.first < 0)
    throw InputError(pattern, "slices",
                     "the first slice number is " + std::to_string(s.first) + "; it must be >= 0");
  if (s.last >= 0 && s.first > s.last)
    throw InputError(pattern, "slices",
                     "the first slice number " + std::to_string(s.first) + " lies after the last " +
                         std::to_string(s.last));
}

// ---------------------------------------------------------------------------------------------------------
// Decoded slice layout, shared by the PNG and TIFF readers

struct SliceHeader {
  std::int64_t width = 0, height = 0;
  ScalarType type = ScalarType::U8;
};

// Called once the header is known: checks it and returns where the width * height samples go (x fastest).
using PlacePixels = std::function<std::span<std::byte>(const SliceHeader&)>;

// "8-bit", "16-bit signed", "32-bit float".
std::string depth_name(ScalarType type) {
  std::string out = std::to_string(scalar_size(type) * 8) + "-bit";
  if (is_floating(type)) return out + " float";
  if (is_signed(type)) return out + " signed";
  return out;
}

std::string describe_slice(const SliceHeader& h) {
  return std::to_string(h.width) + "x" + std::to_string(h.height) + ", " + depth_name(h.type);
}

// ---------------------------------------------------------------------------------------------------------
// PNG reading (libpng). libpng reports errors by longjmp: every setjmp lives in a small function whose
// frame holds no C++ object with a destructor, and the callbacks hold none either.

struct PngMemory {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
  std::size_t offset = 0;
};

struct PngMessage {
  char text[512] = {};
};

[[noreturn]] void png_error_to_message(png_structp png, png_const_charp message) {
  auto* out = static_cast<PngMessage*>(png_get_error_ptr(png));
  if (out) std::snprintf(out->text, sizeof out->text, "%s", message ? message : "unknown libpng error");
  png_longjmp(png, 1);
}

void png_ignore_warning(png_structp, png_const_charp) {}

void png_read_from_memory(png_structp png, png_bytep out, std::size_t count) {
  auto* in = static_cast<PngMemory*>(png_get_io_ptr(png));
  if (count > in->size - in->offset) png_error(png, "the file ends early (truncated)");
  std::memcpy(out, in->data + in->offset, count);
  in->offset += count;
}

// Move-only owner of a libpng read struct and its info struct.
class PngReadHandle {
 public:
  explicit PngReadHandle(PngMessage* message) {
    png_ = png_create_read_struct(PNG_LIBPNG_VER_STRING, message, png_error_to_message, png_ignore_warning);
    if (png_) info_ = png_create_info_struct(png_);
  }
  ~PngReadHandle() {
    if (png_) png_destroy_read_struct(&png_, info_ ? &info_ : nullptr, nullptr);
  }
  PngReadHandle(const PngReadHandle&) = delete;
  PngReadHandle& operator=(const PngReadHandle&) = delete;
  bool ok() const { return png_ && info_; }
  png_structp png() const { return png_; }
  png_infop info() const { return info_; }

 private:
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

// The image after the read transformations: 1 or 3 channels (alpha stripped), 8 or 16 bits each.
struct PngLayout {
  png_uint_32 width = 0, height = 0;
  int color_type = 0;  // as stored in the file
  int bit_depth = 0;   // after the transformations
  int channels = 0;    // after the transformations
  int passes = 1;
  std::size_t row_bytes = 0;
};

// Reads the header and sets the transformations; false (message set) on a libpng error.
bool png_read_layout(png_structp png, png_infop info, PngLayout* out) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  out->width = png_get_image_width(png, info);
  out->height = png_get_image_height(png, info);
  out->color_type = png_get_color_type(png, info);
  if (out->color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (out->color_type == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8)
    png_set_expand_gray_1_2_4_to_8(png);
  png_set_strip_alpha(png);
  if constexpr (kHostByteOrder == ByteOrder::Little) png_set_swap(png);  // 16-bit samples are big-endian
  out->passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  out->bit_depth = png_get_bit_depth(png, info);
  out->channels = png_get_channels(png, info);
  out->row_bytes = png_get_rowbytes(png, info);
  return true;
}

// Decodes every row (all interlace passes) into `pixels`, row_bytes apart, then reads the end of the file.
bool png_read_rows(png_structp png, png_infop info, unsigned char* pixels, const PngLayout* layout) {
  if (setjmp(png_jmpbuf(png))) return false;
  for (int pass = 0; pass < layout->passes; ++pass)
    for (png_uint_32 y = 0; y < layout->height; ++y)
      png_read_row(png, pixels + y * layout->row_bytes, nullptr);
  png_read_end(png, info);
  return true;
}

std::string png_color_type_name(int color_type) {
  switch (color_type) {
    case PNG_COLOR_TYPE_GRAY:
      return "grey";
    case PNG_COLOR_TYPE_GRAY_ALPHA:
      return "grey+alpha";
    case PNG_COLOR_TYPE_PALETTE:
      return "palette";
    case PNG_COLOR_TYPE_RGB:
      return "RGB";
    case PNG_COLOR_TYPE_RGB_ALPHA:
      return "RGB+alpha";
    default:
      return "unknown (" + std::to_string(color_type) + ")";
  }
}

// Copies the first channel of 3-channel pixels into `grey`, refusing any pixel whose channels differ.
template <class T>
void collapse_grey_rgb(std::span<const std::byte> rgb, std::span<std::byte> grey, std::int64_t width,
                       const fs::path& file, int color_type) {
  const std::size_t count = grey.size() / sizeof(T);
  for (std::size_t i = 0; i < count; ++i) {
    T c[3];
    std::memcpy(c, rgb.data() + 3 * i * sizeof(T), sizeof c);
    if (c[0] != c[1] || c[0] != c[2])
      throw InputError(file, "color type",
                       "the image is " + png_color_type_name(color_type) +
                           " and its pixel at x = " + std::to_string(static_cast<std::int64_t>(i) % width) +
                           ", y = " + std::to_string(static_cast<std::int64_t>(i) / width) +
                           " is not grey (" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " +
                           std::to_string(c[2]) +
                           "); SIV reads greyscale slices: convert the images to greyscale first");
    std::memcpy(grey.data() + i * sizeof(T), c, sizeof(T));
  }
}

void read_png_slice(const fs::path& file, const PlacePixels& place) {
  const std::vector<std::byte> bytes = read_file(file);
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 8 || png_sig_cmp(data, 0, 8) != 0)
    throw InputError(file, "signature", "is not a PNG file (it does not start with the PNG signature)");

  // Header
  PngMessage message;
  PngMemory memory{data, bytes.size(), 0};
  PngReadHandle handle(&message);
  if (!handle.ok()) throw ResourceError(file, "", "libpng could not allocate its decoder");
  png_set_read_fn(handle.png(), &memory, png_read_from_memory);
  PngLayout layout;
  if (!png_read_layout(handle.png(), handle.info(), &layout))
    throw InputError(file, "header", std::string("not a readable PNG: ") + message.text);
  if ((layout.channels != 1 && layout.channels != 3) || (layout.bit_depth != 8 && layout.bit_depth != 16))
    throw InputError(file, "color type",
                     "unsupported PNG layout: " + png_color_type_name(layout.color_type) + " with " +
                         std::to_string(layout.channels) + " channels of " +
                         std::to_string(layout.bit_depth) + " bits after expansion");
  const SliceHeader header{layout.width, layout.height,
                           layout.bit_depth == 8 ? ScalarType::U8 : ScalarType::U16};
  const std::size_t sample = scalar_size(header.type);
  if (layout.row_bytes !=
      static_cast<std::size_t>(layout.width) * sample * static_cast<std::size_t>(layout.channels))
    throw InputError(file, "header", "libpng reports an unexpected row size");

  // Pixels: grey rows go straight into the volume; colour rows through a buffer that must turn out grey
  const std::span<std::byte> target = place(header);
  std::vector<std::byte> rgb;
  unsigned char* rows = reinterpret_cast<unsigned char*>(target.data());
  if (layout.channels == 3) {
    rgb.resize(target.size() * 3);
    rows = reinterpret_cast<unsigned char*>(rgb.data());
  }
  if (!png_read_rows(handle.png(), handle.info(), rows, &layout))
    throw InputError(file, "image data", std::string("corrupt PNG: ") + message.text);
  if (layout.channels == 3) {
    if (sample == 1)
      collapse_grey_rgb<std::uint8_t>(rgb, target, header.width, file, layout.color_type);
    else
      collapse_grey_rgb<std::uint16_t>(rgb, target, header.width, file, layout.color_type);
  }
}

// ---------------------------------------------------------------------------------------------------------
// TIFF reading (libtiff). Messages go to a per-file collector through libtiff 4.5's per-handle handlers;
// the process-wide handlers are replaced once by ones that feed the collector of the calling thread (for
// the few libtiff paths that still use them) and otherwise pass on to the handlers they replaced.

struct TiffMessages {
  std::string errors, warnings;
};

thread_local TiffMessages* tls_tiff_messages = nullptr;
TIFFErrorHandler previous_tiff_error_handler = nullptr;
TIFFErrorHandler previous_tiff_warning_handler = nullptr;

[[gnu::format(printf, 3, 0)]] void append_tiff_message(std::string& to, const char* module,
                                                       const char* format, va_list args) noexcept {
  try {
    char text[512];
    std::vsnprintf(text, sizeof text, format, args);
    if (to.size() > 2000) return;
    if (!to.empty()) to += "; ";
    if (module && *module) to.append(module).append(": ");
    to += text;
  } catch (...) {
    // Out of memory while recording a message: the message is dropped, the failure itself still reported.
  }
}

[[gnu::format(printf, 4, 0)]] int tiff_error_to_messages(TIFF*, void* user, const char* module,
                                                         const char* format, va_list args) {
  append_tiff_message(static_cast<TiffMessages*>(user)->errors, module, format, args);
  return 1;
}

[[gnu::format(printf, 4, 0)]] int tiff_warning_to_messages(TIFF*, void* user, const char* module,
                                                           const char* format, va_list args) {
  append_tiff_message(static_cast<TiffMessages*>(user)->warnings, module, format, args);
  return 1;
}

[[gnu::format(printf, 2, 0)]] void tiff_global_error(const char* module, const char* format, va_list args) {
  if (tls_tiff_messages)
    append_tiff_message(tls_tiff_messages->errors, module, format, args);
  else if (previous_tiff_error_handler)
    previous_tiff_error_handler(module, format, args);
}

[[gnu::format(printf, 2, 0)]] void tiff_global_warning(const char* module, const char* format, va_list args) {
  if (tls_tiff_messages)
    append_tiff_message(tls_tiff_messages->warnings, module, format, args);
  else if (previous_tiff_warning_handler)
    previous_tiff_warning_handler(module, format, args);
}

// Points the calling thread's legacy libtiff messages at `messages` while it lives.
class TiffMessageScope {
 public:
  explicit TiffMessageScope(TiffMessages* messages) : saved_(tls_tiff_messages) {
    static std::once_flag installed;
    std::call_once(installed, [] {
      previous_tiff_error_handler = TIFFSetErrorHandler(tiff_global_error);
      previous_tiff_warning_handler = TIFFSetWarningHandler(tiff_global_warning);
    });
    tls_tiff_messages = messages;
  }
  ~TiffMessageScope() { tls_tiff_messages = saved_; }
  TiffMessageScope(const TiffMessageScope&) = delete;
  TiffMessageScope& operator=(const TiffMessageScope&) = delete;

 private:
  TiffMessages* saved_;
};

struct TiffOptionsFree {
  void operator()(TIFFOpenOptions* o) const { TIFFOpenOptionsFree(o); }
};
struct TiffClose {
  void operator()(TIFF* t) const { TIFFClose(t); }
};

std::string libtiff_says(const TiffMessages& m) {
  std::string out = m.errors.empty() ? std::string("libtiff reports no detail") : "libtiff: " + m.errors;
  if (!m.warnings.empty()) out += " (warnings: " + m.warnings + ")";
  return out;
}

std::optional<ScalarType> tiff_scalar_type(std::uint16_t bits, std::uint16_t format) {
  const bool is_unsigned = format == SAMPLEFORMAT_UINT || format == SAMPLEFORMAT_VOID;
  if (is_unsigned && bits == 8) return ScalarType::U8;
  if (is_unsigned && bits == 16) return ScalarType::U16;
  if (is_unsigned && bits == 32) return ScalarType::U32;
  if (format == SAMPLEFORMAT_INT && bits == 8) return ScalarType::I8;
  if (format == SAMPLEFORMAT_INT && bits == 16) return ScalarType::I16;
  if (format == SAMPLEFORMAT_INT && bits == 32) return ScalarType::I32;
  if (format == SAMPLEFORMAT_IEEEFP && bits == 32) return ScalarType::F32;
  if (format == SAMPLEFORMAT_IEEEFP && bits == 64) return ScalarType::F64;
  return std::nullopt;
}

std::string tiff_sample_format_name(std::uint16_t format) {
  switch (format) {
    case SAMPLEFORMAT_UINT:
      return "unsigned integer";
    case SAMPLEFORMAT_INT:
      return "signed integer";
    case SAMPLEFORMAT_IEEEFP:
      return "float";
    case SAMPLEFORMAT_VOID:
      return "untyped";
    default:
      return "format " + std::to_string(format);
  }
}

// Checks the first directory of an open TIFF and returns its slice layout.
SliceHeader read_tiff_header(TIFF* tif, const fs::path& file) {
  std::uint32_t width = 0, height = 0, depth = 1;
  std::uint16_t samples = 1, bits = 1, format = SAMPLEFORMAT_UINT, photometric = PHOTOMETRIC_MINISBLACK;
  TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &width);
  TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &height);
  TIFFGetFieldDefaulted(tif, TIFFTAG_IMAGEDEPTH, &depth);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &samples);
  TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &format);
  const bool has_photometric = TIFFGetField(tif, TIFFTAG_PHOTOMETRIC, &photometric) == 1;
  if (samples != 1)
    throw InputError(file, "samples per pixel",
                     "the image has " + std::to_string(samples) +
                         " samples per pixel; SIV reads greyscale slices with one sample per pixel");
  if (has_photometric && photometric != PHOTOMETRIC_MINISBLACK)
    throw InputError(file, "photometric",
                     "the photometric interpretation is " + std::to_string(photometric) +
                         (photometric == PHOTOMETRIC_MINISWHITE ? " (min-is-white)" : "") +
                         "; SIV reads min-is-black greyscale slices (photometric 1)");
  if (depth != 1)
    throw InputError(file, "image depth",
                     "the image is a 3D TIFF of depth " + std::to_string(depth) +
                         "; SIV reads one 2D image per slice file");
  const auto type = tiff_scalar_type(bits, format);
  if (!type)
    throw InputError(
        file, "bit depth",
        std::to_string(bits) + "-bit " + tiff_sample_format_name(format) +
            " samples are not supported; SIV reads 8, 16 or 32-bit integers and 32 or 64-bit floats");
  return {width, height, *type};
}

void read_tiff_strips(TIFF* tif, const SliceHeader& h, std::span<std::byte> target, const fs::path& file,
                      const TiffMessages& messages) {
  const std::size_t row_bytes = static_cast<std::size_t>(h.width) * scalar_size(h.type);
  if (TIFFScanlineSize64(tif) != row_bytes)
    throw InputError(file, "strips",
                     "libtiff's row size differs from width x sample size; " + libtiff_says(messages));
  for (std::int64_t y = 0; y < h.height; ++y)
    if (TIFFReadScanline(tif, target.data() + static_cast<std::size_t>(y) * row_bytes,
                         static_cast<std::uint32_t>(y), 0) < 0)
      throw InputError(file, "image data",
                       "cannot decode row " + std::to_string(y) + ": " + libtiff_says(messages));
}

void read_tiff_tiles(TIFF* tif, const SliceHeader& h, std::span<std::byte> target, const fs::path& file,
                     const TiffMessages& messages) {
  std::uint32_t tile_width = 0, tile_height = 0;
  TIFFGetField(tif, TIFFTAG_TILEWIDTH, &tile_width);
  TIFFGetField(tif, TIFFTAG_TILELENGTH, &tile_height);
  const std::size_t sample = scalar_size(h.type);
  const std::uint64_t tile_bytes = std::uint64_t{tile_width} * tile_height * sample;
  // A tile larger than both the slice and 64 MiB is no real tiling, only a way to make us allocate.
  const std::uint64_t max_tile_bytes = std::max<std::uint64_t>(target.size(), std::uint64_t{64} << 20);
  if (tile_width == 0 || tile_height == 0 || tile_bytes > max_tile_bytes)
    throw InputError(file, "tile size",
                     "tiles of " + std::to_string(tile_width) + "x" + std::to_string(tile_height) +
                         " are empty or far larger than the " + std::to_string(h.width) + "x" +
                         std::to_string(h.height) + " image");
  if (static_cast<std::uint64_t>(TIFFTileSize64(tif)) != tile_bytes)
    throw InputError(
        file, "tile size",
        "libtiff's tile size differs from tile width x height x sample size; " + libtiff_says(messages));
  std::vector<std::byte> tile(static_cast<std::size_t>(tile_bytes));
  const std::size_t row_bytes = static_cast<std::size_t>(h.width) * sample;
  for (std::int64_t ty = 0; ty < h.height; ty += tile_height) {
    for (std::int64_t tx = 0; tx < h.width; tx += tile_width) {
      if (TIFFReadTile(tif, tile.data(), static_cast<std::uint32_t>(tx), static_cast<std::uint32_t>(ty), 0,
                       0) < 0)
        throw InputError(file, "image data",
                         "cannot decode the tile at x = " + std::to_string(tx) +
                             ", y = " + std::to_string(ty) + ": " + libtiff_says(messages));
      const std::int64_t rows = std::min<std::int64_t>(tile_height, h.height - ty);
      const std::size_t copy =
          static_cast<std::size_t>(std::min<std::int64_t>(tile_width, h.width - tx)) * sample;
      for (std::int64_t r = 0; r < rows; ++r)
        std::memcpy(target.data() + static_cast<std::size_t>(ty + r) * row_bytes +
                        static_cast<std::size_t>(tx) * sample,
                    tile.data() + static_cast<std::size_t>(r) * tile_width * sample, copy);
    }
  }
}

void read_tiff_slice(const fs::path& file, const ReadOptions& options, const PlacePixels& place) {
  TiffMessages messages;
  const TiffMessageScope scope(&messages);
  const std::unique_ptr<TIFFOpenOptions, TiffOptionsFree> open_options(TIFFOpenOptionsAlloc());
  if (!open_options) throw ResourceError(file, "", "libtiff could not allocate its options");
  TIFFOpenOptionsSetErrorHandlerExtR(open_options.get(), tiff_error_to_messages, &messages);
  TIFFOpenOptionsSetWarningHandlerExtR(open_options.get(), tiff_warning_to_messages, &messages);
  // No single libtiff allocation needs more than the whole volume may take (16 MiB at the least).
  const std::uint64_t max_alloc =
      std::clamp<std::uint64_t>(options.max_volume_bytes, std::uint64_t{16} << 20,
                                static_cast<std::uint64_t>(std::numeric_limits<tmsize_t>::max()));
  TIFFOpenOptionsSetMaxSingleMemAlloc(open_options.get(), static_cast<tmsize_t>(max_alloc));
  // "m": read with read(2), not a memory map, so a file truncated meanwhile is an error and not SIGBUS.
  const std::unique_ptr<TIFF, TiffClose> tif(TIFFOpenExt(file.c_str(), "rm", open_options.get()));
  if (!tif) throw InputError(file, "header", "not a readable TIFF file: " + libtiff_says(messages));

  const SliceHeader header = read_tiff_header(tif.get(), file);
  const std::span<std::byte> target = place(header);
  if (TIFFIsTiled(tif.get()))
    read_tiff_tiles(tif.get(), header, target, file, messages);
  else
    read_tiff_strips(tif.get(), header, target, file, messages);
}

// ---------------------------------------------------------------------------------------------------------
// PNG writing (libpng, into memory)

struct PngSink {
  std::vector<std::byte>* bytes = nullptr;
};

void png_write_to_memory(png_structp png, png_bytep data, std::size_t count) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  bool ok = true;
  try {
    const auto* p = reinterpret_cast<const std::byte*>(data);
    sink->bytes->insert(sink->bytes->end(), p, p + count);
  } catch (...) {
    ok = false;
  }
  if (!ok) png_error(png, "out of memory while encoding");
}

void png_flush_nothing(png_structp) {}

// Move-only owner of a libpng write struct and its info struct.
class PngWriteHandle {
 public:
  explicit PngWriteHandle(PngMessage* message) {
    png_ = png_create_write_struct(PNG_LIBPNG_VER_STRING, message, png_error_to_message, png_ignore_warning);
    if (png_) info_ = png_create_info_struct(png_);
  }
  ~PngWriteHandle() {
    if (png_) png_destroy_write_struct(&png_, info_ ? &info_ : nullptr);
  }
  PngWriteHandle(const PngWriteHandle&) = delete;
  PngWriteHandle& operator=(const PngWriteHandle&) = delete;
  bool ok() const { return png_ && info_; }
  png_structp png() const { return png_; }
  png_infop info() const { return info_; }

 private:
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

struct PngImage {
  const unsigned char* pixels = nullptr;  // rows top first, x fastest, samples in host byte order
  png_uint_32 width = 0, height = 0;
  int bit_depth = 8;
};

bool png_encode_grey(png_structp png, png_infop info, const PngImage* image) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, image->width, image->height, image->bit_depth, PNG_COLOR_TYPE_GRAY,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (image->bit_depth == 16 && kHostByteOrder == ByteOrder::Little) png_set_swap(png);
  const std::size_t row_bytes =
      static_cast<std::size_t>(image->width) * static_cast<std::size_t>(image->bit_depth / 8);
  for (png_uint_32 y = 0; y < image->height; ++y) png_write_row(png, image->pixels + y * row_bytes);
  png_write_end(png, info);
  return true;
}

std::vector<std::byte> encode_png(const PngImage& image, const fs::path& file) {
  std::vector<std::byte> out;
  PngSink sink{&out};
  PngMessage message;
  PngWriteHandle handle(&message);
  if (!handle.ok()) throw ResourceError(file, "", "libpng could not allocate its encoder");
  png_set_write_fn(handle.png(), &sink, png_write_to_memory, png_flush_nothing);
  if (!png_encode_grey(handle.png(), handle.info(), &image))
    throw InputError(file, "image", std::string("cannot encode the PNG: ") + message.text);
  return out;
}

std::string numbered_name(const NamePattern& p, std::int64_t number) {
  std::string digits = std::to_string(number);
  if (static_cast<int>(digits.size()) < p.width)
    digits.insert(0, static_cast<std::size_t>(p.width) - digits.size(), '0');
  return p.prefix + digits + p.suffix;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Public API

std::vector<std::filesystem::path> list_slice_files(const std::filesystem::path& pattern,
                                                    const SliceSelection& selection) {
  validate_selection(selection, pattern);
  std::error_code ec;
  std::vector<NumberedFile> files =
      fs::is_directory(pattern, ec) ? list_numbered_folder(pattern) : list_matching_pattern(pattern);

  // Sort by number; a number twice ("a01.png" and "a1.png") is ambiguous
  std::sort(files.begin(), files.end(), [](const NumberedFile& a, const NumberedFile& b) {
    return a.number != b.number ? a.number < b.number : a.path < b.path;
  });
  for (std::size_t i = 1; i < files.size(); ++i)
    if (files[i].number == files[i - 1].number)
      throw InputError(pattern, "slices",
                       "slice number " + std::to_string(files[i].number) +
                           " appears twice: " + files[i - 1].path.filename().string() + " and " +
                           files[i].path.filename().string());

  // Apply the selection to the numbers (gaps in the numbering are simply skipped)
  std::vector<fs::path> out;
  for (const NumberedFile& f : files) {
    if (f.number < selection.first || (selection.last >= 0 && f.number > selection.last)) continue;
    if ((f.number - selection.first) % selection.step != 0) continue;
    out.push_back(f.path);
  }
  if (out.empty())
    throw InputError(pattern, "slices",
                     "no slice numbered " + describe_selection(selection) + "; the files are numbered " +
                         std::to_string(files.front().number) + ".." + std::to_string(files.back().number));
  return out;
}

Volume read_slice_sequence(const std::filesystem::path& pattern, const SliceSequenceParams& params,
                           const ReadOptions& options) {
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(params.spacing_mm[a]) || params.spacing_mm[a] <= 0)
      throw InputError(pattern, "spacing",
                       "spacing along axis " + std::to_string(a) + " is " +
                           std::to_string(params.spacing_mm[a]) + " mm; it must be a finite number above 0");
  const std::vector<fs::path> files = list_slice_files(pattern, params.selection);
  const auto slice_count = static_cast<std::int64_t>(files.size());

  Volume volume;
  volume.spacing_mm = params.spacing_mm;
  volume.source_path = pattern;
  SliceHeader first;
  for (std::int64_t z = 0; z < slice_count; ++z) {
    const fs::path& file = files[static_cast<std::size_t>(z)];
    // The first slice fixes size and type (and the memory is checked before allocating); the rest must match
    const PlacePixels place = [&](const SliceHeader& h) -> std::span<std::byte> {
      if (z == 0) {
        checked_voxel_bytes({h.width, h.height, slice_count}, h.type, options, file, "size");
        volume.voxels = make_voxel_array(h.type, {h.width, h.height, slice_count});
        first = h;
      } else if (h.width != first.width || h.height != first.height) {
        throw InputError(file, "size",
                         "the slice is " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                             ", which differs from the first slice " + files[0].string() + " (" +
                             describe_slice(first) + ")");
      } else if (h.type != first.type) {
        throw InputError(file, "bit depth",
                         "the slice is " + depth_name(h.type) + ", which differs from the first slice " +
                             files[0].string() + " (" + describe_slice(first) + ")");
      }
      const std::size_t slice_bytes = static_cast<std::size_t>(h.width * h.height) * scalar_size(h.type);
      return voxel_bytes(volume).subspan(static_cast<std::size_t>(z) * slice_bytes, slice_bytes);
    };
    const auto format = format_from_extension(file);
    if (format == SliceFormat::Png)
      read_png_slice(file, place);
    else if (format == SliceFormat::Tiff)
      read_tiff_slice(file, options, place);
    else
      throw InputError(file, "pattern", "slice files must end in .png, .tif or .tiff");
  }
  return volume;
}

void write_slice_sequence(const Volume& volume, const std::filesystem::path& pattern) {
  const ScalarType type = volume.type();
  if (type != ScalarType::U8 && type != ScalarType::U16)
    throw InputError(pattern, "type",
                     "PNG slices hold 8 or 16-bit unsigned samples; the volume is " +
                         std::string(long_name(type)) + " (convert it to uint8 or uint16 first)");
  const NamePattern name = require_name_pattern(pattern);
  if (format_from_extension(pattern) != SliceFormat::Png)
    throw InputError(pattern, "pattern", "slices are written as PNG: the pattern must end in .png");
  const Size3 size = volume.size();
  if (size.count() == 0) throw InputError(pattern, "size", "the volume is empty (" + to_string(size) + ")");
  constexpr std::int64_t kMaxPngExtent = 0x7fffffff;
  if (size.x > kMaxPngExtent || size.y > kMaxPngExtent)
    throw InputError(pattern, "size", "slices of " + to_string(size) + " are too large for PNG");

  const std::span<const std::byte> bytes = voxel_bytes(volume);
  const std::size_t slice_bytes = static_cast<std::size_t>(size.x * size.y) * scalar_size(type);
  for (std::int64_t z = 0; z < size.z; ++z) {
    const fs::path file = pattern.parent_path() / numbered_name(name, z);
    const PngImage image{
        reinterpret_cast<const unsigned char*>(bytes.data() + static_cast<std::size_t>(z) * slice_bytes),
        static_cast<png_uint_32>(size.x), static_cast<png_uint_32>(size.y), type == ScalarType::U8 ? 8 : 16};
    const std::vector<std::byte> png = encode_png(image, file);
    write_file_atomic(file, png);
  }
}

}  // namespace siv
