// Array3: x-fastest layout, bounds and checked access.
#include "core/array3.h"

#include <catch2/catch.hpp>

#include <cstdint>

TEST_CASE("Array3 indexes x fastest, then y, then z", "[array3]") {
  siv::Array3<int> a(siv::Size3{4, 3, 2});
  CHECK(a.count() == 24);
  CHECK(a.size().count() == 24);
  CHECK(a.index(0, 0, 0) == 0);
  CHECK(a.index(1, 0, 0) == 1);
  CHECK(a.index(0, 1, 0) == 4);
  CHECK(a.index(0, 0, 1) == 12);
  CHECK(a.index(3, 2, 1) == 23);
  for (std::int64_t z = 0; z < 2; ++z)
    for (std::int64_t y = 0; y < 3; ++y)
      for (std::int64_t x = 0; x < 4; ++x) a(x, y, z) = static_cast<int>(100 * z + 10 * y + x);
  // Storage order: walking data() visits x first.
  const auto d = a.data();
  CHECK(d[0] == 0);
  CHECK(d[1] == 1);
  CHECK(d[3] == 3);
  CHECK(d[4] == 10);
  CHECK(d[12] == 100);
  CHECK(d[23] == 123);
  const auto& c = a;
  CHECK(c(2, 1, 1) == 112);
  CHECK(c.at(2, 1, 1) == 112);
}

TEST_CASE("Array3 fill value, equality and empty arrays", "[array3]") {
  siv::Array3<float> a(siv::Size3{2, 2, 2}, 1.5f);
  for (const float v : a.data()) CHECK(v == 1.5f);
  siv::Array3<float> b = a;
  CHECK(a == b);
  b(1, 1, 1) = 0;
  CHECK_FALSE(a == b);
  CHECK(siv::Array3<float>().empty());
  CHECK(siv::Array3<float>(siv::Size3{0, 5, 5}).empty());
  CHECK_FALSE(a.empty());
}

TEST_CASE("Array3 contains is true exactly inside the grid", "[array3]") {
  const siv::Array3<std::uint8_t> a(siv::Size3{5, 6, 7});
  CHECK(a.contains(0, 0, 0));
  CHECK(a.contains(4, 5, 6));
  CHECK_FALSE(a.contains(5, 0, 0));
  CHECK_FALSE(a.contains(0, 6, 0));
  CHECK_FALSE(a.contains(0, 0, 7));
  CHECK_FALSE(a.contains(-1, 0, 0));
  CHECK_FALSE(a.contains(0, -1, 0));
  CHECK_FALSE(a.contains(0, 0, -1));
}

TEST_CASE("Array3 at() throws outside the grid and names the voxel", "[array3]") {
  const siv::Array3<std::int16_t> a(siv::Size3{3, 3, 3}, 7);
  CHECK(a.at(2, 2, 2) == 7);
  CHECK_THROWS_AS(a.at(3, 0, 0), siv::Error);
  CHECK_THROWS_AS(a.at(0, 3, 0), siv::Error);
  CHECK_THROWS_AS(a.at(0, 0, 3), siv::Error);
  CHECK_THROWS_AS(a.at(-1, 0, 0), siv::Error);
  CHECK_THROWS_WITH(a.at(0, -2, 9), Catch::Contains("(0, -2, 9)") && Catch::Contains("3 x 3 x 3"));
}

TEST_CASE("Array3 refuses negative sizes, Size3 prints itself", "[array3]") {
  CHECK_THROWS_AS(siv::Array3<int>(siv::Size3{2, -1, 2}), siv::Error);
  CHECK(siv::to_string(siv::Size3{256, 256, 108}) == "256 x 256 x 108");
  CHECK(siv::Size3{2, 3, 4}.count() == 24);
  CHECK(siv::Size3{2, 3, 4} == siv::Size3{2, 3, 4});
  CHECK_FALSE(siv::Size3{2, 3, 4} == siv::Size3{2, 4, 3});
}
