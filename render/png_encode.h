// Writes an 8-bit greyscale or RGB PNG with its resolution in a pHYs chunk (Cairo's own PNG writer records no DPI).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace siv::render {

// `grey` holds height rows of width bytes, `stride` bytes apart. dpi > 0 is stored as pixels per metre
// (rounded). No time chunk: the same pixels give the same bytes. Throws siv::Error if libpng fails.
std::vector<std::byte> encode_grey_png(std::span<const std::uint8_t> grey, int width, int height,
                                       std::ptrdiff_t stride, double dpi);

// The same for 8-bit RGB: height rows of 3 * width bytes (red, green, blue), `stride` bytes apart.
std::vector<std::byte> encode_rgb_png(std::span<const std::uint8_t> rgb, int width, int height, std::ptrdiff_t stride,
                                      double dpi);

}  // namespace siv::render
