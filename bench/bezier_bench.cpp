// Fitting Bézier chains (lines/bezier_fit): 1000 noisy smooth open chains of 200 points each, at three
// tolerances. items_per_second is input points per second.
// Run: build/bench/siv_bezier_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "lines/bezier_fit.h"

namespace {

// 1000 chains of 200 points 1 px apart: headings that wander as slow sines (radius of curvature >= 20 px),
// with 0.15 px Gaussian noise, as sub-pixel edge chains have.
const std::vector<std::vector<Eigen::Vector2d>>& chains() {
  static const std::vector<std::vector<Eigen::Vector2d>> all = [] {
    std::vector<std::vector<Eigen::Vector2d>> v;
    for (std::uint64_t c = 0; c < 1000; ++c) {
      siv::Pcg32 rng = siv::derive_stream(7, 31, c);
      double a[3], w[3], phase[3];
      for (int k = 0; k < 3; ++k) {
        w[k] = rng.uniform(0.005, 0.05);
        a[k] = rng.uniform(0.2, 1.0) * (1.0 / 20 / 3) / w[k];
        phase[k] = rng.uniform(0, 6.283185307179586);
      }
      const double heading0 = rng.uniform(0, 6.283185307179586);
      Eigen::Vector2d p(rng.uniform(0, 1000), rng.uniform(0, 1000));
      std::vector<Eigen::Vector2d> pts;
      for (int i = 0; i < 200; ++i) {
        pts.push_back(p + 0.15 * Eigen::Vector2d(rng.normal(), rng.normal()));
        double h = heading0;
        for (int k = 0; k < 3; ++k) h += a[k] * std::sin(w[k] * (i + 0.5) + phase[k]);
        p += Eigen::Vector2d(std::cos(h), std::sin(h));
      }
      v.push_back(std::move(pts));
    }
    return v;
  }();
  return all;
}

void BM_fit_bezier_chains(benchmark::State& state) {
  const auto& all = chains();
  siv::BezierFitParams params;
  params.tolerance_px = static_cast<double>(state.range(0)) / 100;
  std::int64_t points = 0, segments = 0;
  for (const auto& c : all) points += static_cast<std::int64_t>(c.size());
  for (auto _ : state) {
    segments = 0;
    for (const auto& c : all) {
      const siv::BezierChain fit = siv::fit_bezier_chain(c, false, params);
      segments += static_cast<std::int64_t>(fit.nodes.size()) - 1;
      benchmark::DoNotOptimize(fit.controls.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * points);
  state.counters["segments_per_chain"] = static_cast<double>(segments) / static_cast<double>(all.size());
}
// Argument: tolerance in hundredths of a px (0.25, 0.5, 1 px).
BENCHMARK(BM_fit_bezier_chains)->Arg(25)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
