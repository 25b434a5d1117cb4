// The one face every format sets text in (DejaVu Sans, Debian's fonts-dejavu-core: free, well hinted, with
// Latin, Greek and Cyrillic), with metric hinting off so that a text is as wide in a PNG as in a PDF, and the
// measure that plate layouts use (plate/text_metrics.h), taken from the same face at the same settings.
#pragma once

#include <cairo.h>

#include <string>

#include "plate/text_metrics.h"

namespace siv::render {

inline constexpr const char* kTextFamily = "DejaVu Sans";

// Sets the face, the size (pt in the context's user space, which must be page points) and unhinted metrics.
void set_text_face(cairo_t* cr, double size_pt);

// The advance width of `utf8` and the face's ascent and descent at `size_pt`, in page mm. Throws siv::Error
// when Cairo fails.
TextMetrics measure_text(const std::string& utf8, double size_pt);

}  // namespace siv::render
