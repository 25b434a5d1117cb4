// A dense 3D array that owns its storage, x fastest (index = x + nx * (y + ny * z)).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/error.h"

namespace siv {

// Extent of a 3D grid in samples along x, y and z.
struct Size3 {
  std::int64_t x = 0, y = 0, z = 0;
  std::int64_t count() const { return x * y * z; }
  friend bool operator==(const Size3&, const Size3&) = default;
};

std::string to_string(const Size3& s);  // "256 x 256 x 108"

template <class T>
class Array3 {
 public:
  Array3() = default;
  // All sizes must be >= 0; the caller has checked that the product fits in memory.
  explicit Array3(Size3 size, T fill = T{}) : size_(size) {
    if (size.x < 0 || size.y < 0 || size.z < 0) throw Error("Array3: negative size " + to_string(size));
    data_.assign(static_cast<std::size_t>(size.count()), fill);
  }

  const Size3& size() const { return size_; }
  std::int64_t count() const { return static_cast<std::int64_t>(data_.size()); }
  bool empty() const { return data_.empty(); }

  std::int64_t index(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return x + size_.x * (y + size_.y * z);
  }
  bool contains(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < size_.x && y < size_.y && z < size_.z;
  }
  T& operator()(std::int64_t x, std::int64_t y, std::int64_t z) {
    return data_[static_cast<std::size_t>(index(x, y, z))];
  }
  const T& operator()(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return data_[static_cast<std::size_t>(index(x, y, z))];
  }
  // Bounds-checked access; throws Error outside the grid.
  const T& at(std::int64_t x, std::int64_t y, std::int64_t z) const {
    if (!contains(x, y, z))
      throw Error("Array3: voxel (" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) +
                  ") lies outside " + to_string(size_));
    return (*this)(x, y, z);
  }

  std::span<T> data() { return data_; }
  std::span<const T> data() const { return data_; }

  friend bool operator==(const Array3&, const Array3&) = default;

 private:
  Size3 size_{};
  std::vector<T> data_;
};

}  // namespace siv
