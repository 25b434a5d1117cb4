// The PDF's structure for print, made with libqpdf from Cairo's pages (pdf_format.cpp): Cairo draws the paper on
// page 1 and layer i on page i + 2; the result is one page with the paper outside every layer and each layer as a
// form XObject inside the marked content of its own optional content group named `names[i]`, every RGB grey
// rewritten as DeviceGray, written with qpdf's deterministic /ID. Throws siv::Error when qpdf fails.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace siv::render {

std::vector<std::byte> layered_pdf(const std::vector<std::byte>& cairo_pdf, const std::vector<std::string>& names);

}  // namespace siv::render
