// Greyscale pictures for the backend tests: PNG reading and writing (libpng), and the difference metrics the
// tests state (mean, maximum, share above a threshold, maximum after a 3 x 3 box blur).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace siv::test {

// 8-bit grey, row-major, top row first.
struct GreyImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> v;
  std::uint8_t at(int x, int y) const { return v[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)]; }
};

// Reads any PNG; colour becomes the mean of R, G, B, and alpha is composited over white. Throws on failure.
GreyImage read_png(const std::filesystem::path& path);
void write_png(const std::filesystem::path& path, const GreyImage& image);
// The pHYs chunk in pixels per metre (0, 0 when absent).
std::pair<unsigned, unsigned> read_png_phys(const std::filesystem::path& path);

struct Difference {
  double mean = 0;         // mean |a - b| over all pixels, 0..255
  int max = 0;             // max |a - b|
  double share_over_32 = 0;  // fraction of pixels off by more than 32
  double blurred_max = 0;  // max |blur(a) - blur(b)| with a 3 x 3 box: differences of antialiasing average out
};
std::string to_string(const Difference& d);

// Throws if the sizes differ.
Difference compare(const GreyImage& a, const GreyImage& b);

// |a - b| scaled by 4 (clamped), for looking at.
GreyImage difference_image(const GreyImage& a, const GreyImage& b);

}  // namespace siv::test
