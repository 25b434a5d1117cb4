// PNG: the Drawing painted on a Cairo image surface at the chosen DPI, saved as 8-bit grey with pHYs.
#include <cairo.h>

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

#include "core/error.h"
#include "render/cairo_handles.h"
#include "render/formats.h"
#include "render/paint.h"
#include "render/png_encode.h"

namespace siv::render {

GreyImage render_grey(const Drawing& d, const RenderOptions& o) {
  validate(d);
  validate(o);
  const PixelSize size = png_size(d, o.png_dpi);
  if (static_cast<double>(size.width) * size.height > 1e9)
    throw InputError({}, "png_dpi", "the image would have more than 10^9 pixels");
  GreyImage out{size.width, size.height, std::vector<std::uint8_t>(static_cast<std::size_t>(size.width) * static_cast<std::size_t>(size.height))};
  // Horizontal bands, each its own surface with the page moved up by the band's top: Cairo computes a pixel's
  // coverage from the geometry alone, so the bands join without a seam (sampled rasters may round one level
  // apart; a test bounds it). Errors in a band are carried out to this thread.
  const int bands = std::clamp(std::min(o.raster_threads, size.height / 32), 1, 64);
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(bands));
  const auto paint_band = [&](int b) {
    try {
      const int y0 = static_cast<int>(static_cast<long long>(size.height) * b / bands);
      const int y1 = static_cast<int>(static_cast<long long>(size.height) * (b + 1) / bands);
      SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, size.width, y1 - y0));
      {
        ContextPtr cr = make_context(surface.get(), "PNG");
        // The whole surface is paper first: a page that is not a whole number of pixels wide rounds its last
        // column up, and the page's paper rectangle covers only part of it.
        const double paper = paper_grey(d.polarity);
        cairo_set_source_rgb(cr.get(), paper, paper, paper);
        cairo_paint(cr.get());
        cairo_translate(cr.get(), 0, -y0);
        cairo_scale(cr.get(), o.png_dpi / 72.0, o.png_dpi / 72.0);
        paint_drawing(cr.get(), d, o);
        check_context(cr.get(), "PNG");
      }
      cairo_surface_flush(surface.get());
      check_surface(surface.get(), "PNG");
      // Every colour is a grey (r = g = b): keep one channel of the native-endian xRGB words.
      const unsigned char* data = cairo_image_surface_get_data(surface.get());
      const int stride = cairo_image_surface_get_stride(surface.get());
      for (int y = y0; y < y1; ++y) {
        const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y - y0) * stride);
        std::uint8_t* dst = &out.grey[static_cast<std::size_t>(y) * static_cast<std::size_t>(size.width)];
        for (int x = 0; x < size.width; ++x) dst[x] = static_cast<std::uint8_t>((row[x] >> 8) & 0xff);
      }
    } catch (...) {
      errors[static_cast<std::size_t>(b)] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int b = 1; b < bands; ++b) pool.emplace_back(paint_band, b);
  paint_band(0);
  for (std::thread& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

std::vector<std::byte> render_png(const Drawing& d, const RenderOptions& o) {
  const GreyImage img = render_grey(d, o);
  return encode_grey_png(img.grey, img.width, img.height, img.width, o.png_dpi);
}

}  // namespace siv::render
