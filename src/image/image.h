// A 2D image of plain values (G-buffers, light maps, technique images): width x height pixels, row-major,
// top row first, x right and y down; pixel (x, y) covers [x, x + 1) x [y, y + 1) in image px, centre at +0.5.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "core/error.h"

namespace siv {

template <class T>
class Image {
 public:
  Image() = default;
  Image(int width, int height, T fill = T{}) : width_(width), height_(height) {
    if (width < 0 || height < 0)
      throw Error("Image: negative size " + std::to_string(width) + " x " + std::to_string(height));
    pixels_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return pixels_.empty(); }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }

  T& operator()(int x, int y) { return pixels_[index(x, y)]; }
  const T& operator()(int x, int y) const { return pixels_[index(x, y)]; }

  std::span<T> pixels() { return pixels_; }
  std::span<const T> pixels() const { return pixels_; }
  std::span<T> row(int y) { return std::span<T>(pixels_).subspan(index(0, y), static_cast<std::size_t>(width_)); }
  std::span<const T> row(int y) const {
    return std::span<const T>(pixels_).subspan(index(0, y), static_cast<std::size_t>(width_));
  }
  void fill(const T& value) { pixels_.assign(pixels_.size(), value); }

  friend bool operator==(const Image&, const Image&) = default;

 private:
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
  }
  int width_ = 0, height_ = 0;
  std::vector<T> pixels_;
};

}  // namespace siv
