// Fixed row tiles for the light stages' per-pixel loops: the same result on any number of threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace siv::light_detail {

// Runs f(y_begin, y_end) over fixed tiles of kTileRows rows, on up to hardware_concurrency threads when the
// image holds at least kParallelPixels pixels. Every pixel is computed by the same code whichever thread
// takes its tile, so the result does not depend on the thread count. Measured with bench/light_bench.cpp on
// the 2-core build machine while other builds held it (load ~5): the main thread's CPU time halves
// (blur 1024^2 sigma 2: 14-18 ms against 23 ms single-threaded) but wall time did not improve (24-33 ms
// against 24 ms), as the second core was not free; the speed-up on an idle machine is still to be measured.
inline constexpr int kTileRows = 32;
inline constexpr std::int64_t kParallelPixels = std::int64_t{1} << 16;

template <class F>
void for_row_tiles(int width, int height, F&& f) {
  const int tiles = (height + kTileRows - 1) / kTileRows;
  const auto run_tile = [&](int t) { f(t * kTileRows, std::min(height, (t + 1) * kTileRows)); };
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::int64_t{width} * height < kParallelPixels ? 1 : std::min(hardware, tiles);
  if (threads <= 1) {
    for (int t = 0; t < tiles; ++t) run_tile(t);
    return;
  }
  std::atomic<int> next{0};
  const auto worker = [&] {
    for (int t = next.fetch_add(1); t < tiles; t = next.fetch_add(1)) run_tile(t);
  };
  std::vector<std::jthread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
}

}  // namespace siv::light_detail
