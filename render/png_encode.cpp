// Greyscale and RGB PNG encoding with libpng, into memory, with a pHYs chunk.
#include "render/png_encode.h"

#include <png.h>

#include <cmath>
#include <string>

#include "core/error.h"

namespace siv::render {
namespace {

void on_write(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::byte>*>(png_get_io_ptr(png));
  const auto* bytes = reinterpret_cast<const std::byte*>(data);
  out->insert(out->end(), bytes, bytes + length);
}
void on_flush(png_structp) {}
[[noreturn]] void on_error(png_structp, png_const_charp message) { throw Error(std::string("PNG encoder: ") + message); }
void on_warning(png_structp, png_const_charp) {}

}  // namespace

namespace {

std::vector<std::byte> encode_png(std::span<const std::uint8_t> grey, int width, int height, std::ptrdiff_t stride,
                                  double dpi, int channels) {
  if (width <= 0 || height <= 0 || stride < width * channels ||
      grey.size() < static_cast<std::size_t>(stride) * static_cast<std::size_t>(height - 1) + static_cast<std::size_t>(width * channels))
    throw Error("PNG encoder: bad image size");
  std::vector<std::byte> out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, on_error, on_warning);
  if (!png) throw Error("PNG encoder: out of memory");
  png_infop info = png_create_info_struct(png);
  try {
    if (!info) throw Error("PNG encoder: out of memory");
    png_set_write_fn(png, &out, on_write, on_flush);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
                 channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    const auto ppm = static_cast<png_uint_32>(std::lround(dpi / 0.0254));
    png_set_pHYs(png, info, ppm, ppm, PNG_RESOLUTION_METER);
    png_write_info(png, info);
    for (int y = 0; y < height; ++y)
      png_write_row(png, const_cast<png_bytep>(grey.data() + static_cast<std::ptrdiff_t>(y) * stride));
    png_write_end(png, info);
  } catch (...) {
    png_destroy_write_struct(&png, &info);
    throw;
  }
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace

std::vector<std::byte> encode_grey_png(std::span<const std::uint8_t> grey, int width, int height,
                                       std::ptrdiff_t stride, double dpi) {
  return encode_png(grey, width, height, stride, dpi, 1);
}

std::vector<std::byte> encode_rgb_png(std::span<const std::uint8_t> rgb, int width, int height, std::ptrdiff_t stride,
                                      double dpi) {
  return encode_png(rgb, width, height, stride, dpi, 3);
}

}  // namespace siv::render
