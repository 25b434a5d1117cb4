// PNG reading/writing and picture differences for the backend tests.
#include "support/raster_compare.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace siv::test {

GreyImage read_png(const std::filesystem::path& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    throw std::runtime_error(path.string() + ": " + img.message);
  img.format = PNG_FORMAT_RGBA;
  std::vector<std::uint8_t> rgba(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, rgba.data(), 0, nullptr))
    throw std::runtime_error(path.string() + ": " + img.message);
  GreyImage out{static_cast<int>(img.width), static_cast<int>(img.height), {}};
  out.v.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
  for (std::size_t i = 0; i < out.v.size(); ++i) {
    const double a = rgba[4 * i + 3] / 255.0;
    const double g = (rgba[4 * i] + rgba[4 * i + 1] + rgba[4 * i + 2]) / 3.0;
    out.v[i] = static_cast<std::uint8_t>(std::lround(g * a + 255 * (1 - a)));
  }
  return out;
}

void write_png(const std::filesystem::path& path, const GreyImage& image) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = static_cast<png_uint_32>(image.width);
  img.height = static_cast<png_uint_32>(image.height);
  img.format = PNG_FORMAT_GRAY;
  if (!png_image_write_to_file(&img, path.c_str(), 0, image.v.data(), 0, nullptr))
    throw std::runtime_error(path.string() + ": " + img.message);
}

std::pair<unsigned, unsigned> read_png_phys(const std::filesystem::path& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error(path.string() + ": cannot open");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  std::pair<unsigned, unsigned> out{0, 0};
  if (setjmp(png_jmpbuf(png)) == 0) {
    png_init_io(png, f);
    png_read_info(png, info);
    png_uint_32 x = 0, y = 0;
    int unit = 0;
    if (png_get_pHYs(png, info, &x, &y, &unit) && unit == PNG_RESOLUTION_METER) out = {x, y};
  }
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return out;
}

std::string to_string(const Difference& d) {
  std::ostringstream s;
  s << "mean " << d.mean << ", max " << d.max << ", >32: " << 100 * d.share_over_32 << " %, blurred max "
    << d.blurred_max;
  return s.str();
}

namespace {

std::vector<double> box_blur(const GreyImage& a) {
  std::vector<double> out(a.v.size());
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      double sum = 0;
      int n = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= a.width || yy >= a.height) continue;
          sum += a.at(xx, yy);
          ++n;
        }
      out[static_cast<std::size_t>(y) * static_cast<std::size_t>(a.width) + static_cast<std::size_t>(x)] = sum / n;
    }
  return out;
}

}  // namespace

Difference compare(const GreyImage& a, const GreyImage& b) {
  if (a.width != b.width || a.height != b.height)
    throw std::runtime_error("compare: sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                             " against " + std::to_string(b.width) + "x" + std::to_string(b.height));
  Difference d;
  double sum = 0;
  std::size_t over = 0;
  for (std::size_t i = 0; i < a.v.size(); ++i) {
    const int diff = std::abs(int(a.v[i]) - int(b.v[i]));
    sum += diff;
    d.max = std::max(d.max, diff);
    over += diff > 32;
  }
  d.mean = sum / static_cast<double>(a.v.size());
  d.share_over_32 = static_cast<double>(over) / static_cast<double>(a.v.size());
  const auto ba = box_blur(a), bb = box_blur(b);
  for (std::size_t i = 0; i < ba.size(); ++i) d.blurred_max = std::max(d.blurred_max, std::abs(ba[i] - bb[i]));
  return d;
}

GreyImage difference_image(const GreyImage& a, const GreyImage& b) {
  GreyImage out{a.width, a.height, std::vector<std::uint8_t>(a.v.size())};
  for (std::size_t i = 0; i < a.v.size(); ++i)
    out.v[i] = static_cast<std::uint8_t>(255 - std::min(255, 4 * std::abs(int(a.v[i]) - int(b.v[i]))));
  return out;
}

}  // namespace siv::test
