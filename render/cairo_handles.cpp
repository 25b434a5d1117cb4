// Cairo handle owners, stream sink and status checks.
#include "render/cairo_handles.h"

#include "core/error.h"

namespace siv::render {

cairo_status_t write_to_sink(void* closure, const unsigned char* data, unsigned int length) {
  try {
    auto* sink = static_cast<ByteSink*>(closure);
    const auto* bytes = reinterpret_cast<const std::byte*>(data);
    sink->bytes.insert(sink->bytes.end(), bytes, bytes + length);
    return CAIRO_STATUS_SUCCESS;
  } catch (...) {
    return CAIRO_STATUS_WRITE_ERROR;
  }
}

void check_surface(cairo_surface_t* surface, const std::string& what) {
  const cairo_status_t s = cairo_surface_status(surface);
  if (s != CAIRO_STATUS_SUCCESS) throw Error(what + ": cairo: " + cairo_status_to_string(s));
}

void check_context(cairo_t* cr, const std::string& what) {
  const cairo_status_t s = cairo_status(cr);
  if (s != CAIRO_STATUS_SUCCESS) throw Error(what + ": cairo: " + cairo_status_to_string(s));
}

ContextPtr make_context(cairo_surface_t* surface, const std::string& what) {
  check_surface(surface, what);
  ContextPtr cr(cairo_create(surface));
  check_context(cr.get(), what);
  return cr;
}

void finish_surface(cairo_surface_t* surface, const std::string& what) {
  check_surface(surface, what);
  cairo_surface_finish(surface);
  check_surface(surface, what);
}

}  // namespace siv::render
