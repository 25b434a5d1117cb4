// PNG: the Drawing painted on a Cairo image surface at the chosen DPI, saved as 8-bit grey with pHYs.
#include <cairo.h>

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
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, size.width, size.height));
  {
    ContextPtr cr = make_context(surface.get(), "PNG");
    cairo_scale(cr.get(), o.png_dpi / 72.0, o.png_dpi / 72.0);
    paint_drawing(cr.get(), d, o);
    check_context(cr.get(), "PNG");
  }
  cairo_surface_flush(surface.get());
  check_surface(surface.get(), "PNG");
  // Every colour is a grey (r = g = b): keep one channel of the native-endian xRGB words.
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  GreyImage out{size.width, size.height, std::vector<std::uint8_t>(static_cast<std::size_t>(size.width) * static_cast<std::size_t>(size.height))};
  for (int y = 0; y < size.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < size.width; ++x)
      out.grey[static_cast<std::size_t>(y) * static_cast<std::size_t>(size.width) + static_cast<std::size_t>(x)] =
          static_cast<std::uint8_t>((row[x] >> 8) & 0xff);
  }
  return out;
}

std::vector<std::byte> render_png(const Drawing& d, const RenderOptions& o) {
  const GreyImage img = render_grey(d, o);
  return encode_grey_png(img.grey, img.width, img.height, img.width, o.png_dpi);
}

}  // namespace siv::render
