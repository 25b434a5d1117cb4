// Move-only owners of Cairo handles, the byte sink that Cairo's stream surfaces write into, and the status
// checks that turn Cairo's sticky error statuses into siv::Error (STYLE.md habit 9).
#pragma once

#include <cairo.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace siv::render {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

// Collects what a stream surface writes; pass `&sink` as the closure of write_to_sink.
struct ByteSink {
  std::vector<std::byte> bytes;
};
cairo_status_t write_to_sink(void* closure, const unsigned char* data, unsigned int length);

// Throws siv::Error("WHAT: cairo: MESSAGE") unless the surface / context status is success.
void check_surface(cairo_surface_t* surface, const std::string& what);
void check_context(cairo_t* cr, const std::string& what);

// A context on `surface`, checked.
ContextPtr make_context(cairo_surface_t* surface, const std::string& what);

// Finishes the surface (flushing its stream) and checks the status afterwards.
void finish_surface(cairo_surface_t* surface, const std::string& what);

}  // namespace siv::render
