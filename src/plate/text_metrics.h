// How much room a line of text takes on the page, as the plate's layout needs it. The core cannot open a font
// (no Cairo here, STYLE.md habit 6): the command line passes render/text_measure.h's Cairo measure, the tests
// and anything without a font pass the estimate below.
#pragma once

#include <functional>
#include <string>

namespace siv {

// One line of text set at a size: its advance width and the font's ascent above and descent below the
// baseline (the whole face's, not this string's ink), all in page mm.
struct TextMetrics {
  double width_mm = 0, ascent_mm = 0, descent_mm = 0;
};

// Measures `utf8` at `size_pt`.
using MeasureText = std::function<TextMetrics(const std::string& utf8, double size_pt)>;

// A font-free stand-in: 0.62 em a byte (DejaVu Sans's widest lower case is about 0.63 em), ascent 0.93 em,
// descent 0.24 em (DejaVu Sans's). Deterministic everywhere, so layouts made with it can be golden files.
TextMetrics estimate_text_metrics(const std::string& utf8, double size_pt);

}  // namespace siv
