// PCG32 and the stream derivation: reference output, reproducibility, independence, distributions.
#include "core/rng.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <tuple>
#include <vector>

namespace {
std::vector<std::uint32_t> first_outputs(siv::Pcg32 rng, int n) {
  std::vector<std::uint32_t> out;
  for (int i = 0; i < n; ++i) out.push_back(rng.next_u32());
  return out;
}
}  // namespace

TEST_CASE("Pcg32(42, 54) reproduces the reference pcg32 demo output", "[rng]") {
  // pcg32-demo from the PCG reference implementation, seed 42, sequence 54.
  const std::vector<std::uint32_t> reference = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u,
                                                0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
  CHECK(first_outputs(siv::Pcg32(42u, 54u), 6) == reference);
}

TEST_CASE("Pcg32 is reproducible and differs across seeds and streams", "[rng]") {
  const auto a = first_outputs(siv::Pcg32(7, 1), 16);
  CHECK(a == first_outputs(siv::Pcg32(7, 1), 16));
  CHECK(a != first_outputs(siv::Pcg32(7, 2), 16));
  CHECK(a != first_outputs(siv::Pcg32(8, 1), 16));
  // Default construction is deterministic too.
  CHECK(first_outputs(siv::Pcg32(), 4) == first_outputs(siv::Pcg32(), 4));
}

TEST_CASE("Pcg32 uniform lies in 0 <= u < 1 with mean 0.5", "[rng]") {
  siv::Pcg32 rng(2024, 17);
  const int n = 100000;
  double sum = 0, lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  CHECK(sum / n == Approx(0.5).margin(0.005));  // sd of the mean is 0.0009
  CHECK(lo < 0.001);
  CHECK(hi > 0.999);
  for (int i = 0; i < 1000; ++i) {
    const double v = rng.uniform(-3.0, 5.0);
    REQUIRE(v >= -3.0);
    REQUIRE(v < 5.0);
  }
}

TEST_CASE("Pcg32 normal has mean 0 and variance 1", "[rng]") {
  siv::Pcg32 rng(99, 3);
  const int n = 100000;
  double sum = 0, sum2 = 0;
  int beyond_2sd = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    sum += x;
    sum2 += x * x;
    beyond_2sd += std::abs(x) > 2 ? 1 : 0;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  CHECK(mean == Approx(0).margin(0.015));           // sd of the mean is 0.0032
  CHECK(var == Approx(1).margin(0.02));             // sd of the variance is 0.0045
  CHECK(beyond_2sd / double(n) == Approx(0.0455).margin(0.003));  // a Gaussian tail, not just two moments
}

TEST_CASE("derive_stream differs per (seed, stage, label) and is reproducible", "[rng]") {
  std::set<std::vector<std::uint32_t>> seen;
  int made = 0;
  for (std::uint64_t seed : {0ull, 1ull, 2ull, 0xffffffffffffffffull})
    for (std::uint64_t stage : {0ull, 1ull, 2ull, 77ull})
      for (std::uint64_t label : {0ull, 1ull, 2ull, 3ull}) {
        seen.insert(first_outputs(siv::derive_stream(seed, stage, label), 4));
        ++made;
      }
  CHECK(static_cast<int>(seen.size()) == made);
  // Swapping the roles of the parts gives another stream.
  CHECK(first_outputs(siv::derive_stream(1, 2, 3), 4) != first_outputs(siv::derive_stream(2, 1, 3), 4));
  CHECK(first_outputs(siv::derive_stream(1, 2, 3), 4) != first_outputs(siv::derive_stream(1, 3, 2), 4));
  CHECK(first_outputs(siv::derive_stream(1, 2, 3), 4) != first_outputs(siv::derive_stream(3, 2, 1), 4));
  CHECK(first_outputs(siv::derive_stream(5, 6, 7), 8) == first_outputs(siv::derive_stream(5, 6, 7), 8));
  CHECK(first_outputs(siv::derive_stream(5, 6), 8) == first_outputs(siv::derive_stream(5, 6, 0), 8));
}
