// Short hatching (placement, orientation and exact clipping) for about 10 000 and 100 000 strokes, and
// stippling (placement and 6 relaxation steps) for about 100 000 and 1 000 000 dots, on a ball filling 90 % of
// a square G-buffer with light rising left to right; the image grows with the count, so a constant time per
// primitive means linear. The region polygon (label_region_clip, O(pixels), part of every run) is timed alone too.
// Run: build/bench/siv_hatching_bench [--benchmark_filter=stipple]
#include <benchmark/benchmark.h>

#include "bench_timing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "npr/hatching.h"
#include "npr/silhouette.h"
#include "npr/stipple.h"

namespace {

using siv::bench::seconds;
using siv::bench::timed;

constexpr double kMmPerPx = 0.1;
constexpr double kHatchSpacingMm = 0.4;    // 4 px: about 0.0226 size^2 strokes at mean darkness 0.5
constexpr double kStippleSpacingMm = 0.2;  // 2 px: about 0.0905 size^2 dots
const int kHatchSizes[] = {665, 2100};
const int kStippleSizes[] = {1050, 3320};

struct Scene {
  siv::GBuffers g;
  siv::LightMap light;
  siv::Camera camera;
};

// A ball of radius 0.48 size seen by the identity camera (1 mm per px), light = x / (size - 1).
const Scene& scene(int size) {
  static std::map<int, Scene> cache;
  auto it = cache.find(size);
  if (it != cache.end()) return it->second;
  Scene s{siv::make_empty_gbuffers(size, size), {}, {}};
  s.light = {siv::Image<float>(size, size, 0.0f), siv::Image<float>(size, size, 0.0f)};
  s.camera.width_px = s.camera.height_px = size;
  const double c = size / 2.0, r = 0.48 * size;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double u = (x + 0.5 - c) / r, v = (y + 0.5 - c) / r, rho = std::sqrt(u * u + v * v);
      s.g.coverage(x, y) = static_cast<float>(std::clamp(0.5 + (1 - rho) * r / 2, 0.0, 1.0));
      if (rho >= 1) continue;
      const double z = -std::sqrt(1 - rho * rho);
      s.g.label(x, y) = 1;
      s.g.segment(x, y) = 1;
      s.g.depth_mm(x, y) = static_cast<float>(100 + r * z);
      s.g.normal(x, y) = Eigen::Vector3f(static_cast<float>(u), static_cast<float>(v), static_cast<float>(z));
      s.g.world_mm(x, y) = Eigen::Vector3f(static_cast<float>(u * r), static_cast<float>(v * r), static_cast<float>(z * r));
      s.g.value(x, y) = 0;
      s.light.blurred(x, y) = s.light.raw(x, y) = static_cast<float>(x) / static_cast<float>(size - 1);
    }
  return cache.emplace(size, std::move(s)).first->second;
}

siv::HatchingParams hatch_params(siv::HatchOrientation o) {
  siv::HatchingParams p;
  p.spacing_mm = kHatchSpacingMm;
  p.tone_low = 0;
  p.tone_high = 1;
  p.orientation = o;
  return p;
}

siv::StippleParams stipple_params() {
  siv::StippleParams p;
  p.spacing_mm = kStippleSpacingMm;
  p.tone_low = 0;
  p.tone_high = 1;
  return p;
}

const char* orientation_name(siv::HatchOrientation o) {
  return o == siv::HatchOrientation::Static ? "static" : o == siv::HatchOrientation::Normal ? "normal" : "curvature";
}

std::map<std::string, std::size_t>& counts() {
  static std::map<std::string, std::size_t> c;
  return c;
}

void bench_region(benchmark::State& state, int size) {
  const Scene& s = scene(size);
  timed(state, "region/" + std::to_string(size), [&] {
    const siv::ClipPath clip = siv::label_region_clip(s.g, 1);
    benchmark::DoNotOptimize(clip.subpaths.data());
  });
}

void bench_hatching(benchmark::State& state, int size, siv::HatchOrientation o) {
  const Scene& s = scene(size);
  const siv::HatchingParams p = hatch_params(o);
  const std::string key = std::string("hatching/") + orientation_name(o) + "/" + std::to_string(size);
  std::size_t n = 0;
  timed(state, key, [&] {
    const siv::Layer l = siv::hatching_layer(s.g, s.camera, s.light, 1, p, kMmPerPx, "ball/hatching");
    n = l.strokes.size();
    benchmark::DoNotOptimize(l.strokes.data());
  });
  counts()[key] = n;
  state.counters["strokes"] = static_cast<double>(n);
}

void bench_stipple(benchmark::State& state, int size) {
  const Scene& s = scene(size);
  const siv::StippleParams p = stipple_params();
  const std::string key = "stipple/" + std::to_string(size);
  std::size_t n = 0;
  timed(state, key, [&] {
    const siv::Layer l = siv::stipple_layer(s.g, s.camera, s.light, 1, p, kMmPerPx, "ball/stipple");
    n = l.dots.size();
    benchmark::DoNotOptimize(l.dots.data());
  });
  counts()[key] = n;
  state.counters["dots"] = static_cast<double>(n);
}

void register_all() {
  for (int size : kHatchSizes) {
    benchmark::RegisterBenchmark(("region/" + std::to_string(size)).c_str(), [size](benchmark::State& st) { bench_region(st, size); })
        ->Unit(benchmark::kMillisecond)->Iterations(3);
    for (siv::HatchOrientation o : {siv::HatchOrientation::Static, siv::HatchOrientation::Normal, siv::HatchOrientation::Curvature})
      benchmark::RegisterBenchmark((std::string("hatching/") + orientation_name(o) + "/" + std::to_string(size)).c_str(),
                                   [size, o](benchmark::State& st) { bench_hatching(st, size, o); })
          ->Unit(benchmark::kMillisecond)->Iterations(3);
  }
  for (int size : kStippleSizes) {
    benchmark::RegisterBenchmark(("region/" + std::to_string(size)).c_str(), [size](benchmark::State& st) { bench_region(st, size); })
        ->Unit(benchmark::kMillisecond)->Iterations(3);
    benchmark::RegisterBenchmark(("stipple/" + std::to_string(size)).c_str(), [size](benchmark::State& st) { bench_stipple(st, size); })
        ->Unit(benchmark::kMillisecond)->Iterations(3);
  }
}

// One line per run: the total and its cost per primitive, and the region polygon alone (it is part of the
// total and costs O(pixels); on a busy machine the two are timed under different load, so no difference).
void report(const std::string& key, const std::string& region_key, int size, const char* what) {
  const auto& s = seconds();
  const auto t = s.find(key), r = s.find(region_key);
  if (t == s.end() || r == s.end()) return;
  const std::size_t n = counts()[key];
  std::printf("%-24s %4d^2 px %8zu %s: %8.1f ms, %6.3f us per %s  (region polygon alone %6.1f ms, %5.1f ns per px)\n",
              key.c_str(), size, n, what, 1e3 * t->second, n ? 1e6 * t->second / static_cast<double>(n) : 0.0, what,
              1e3 * r->second, 1e9 * r->second / (static_cast<double>(size) * size));
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  if (!siv::bench::run_benchmarks(argc, argv)) return 1;
  std::printf("\n");
  for (int size : kHatchSizes)
    for (const char* o : {"static", "normal", "curvature"})
      report(std::string("hatching/") + o + "/" + std::to_string(size), "region/" + std::to_string(size), size, "stroke");
  for (int size : kStippleSizes) report("stipple/" + std::to_string(size), "region/" + std::to_string(size), size, "dot");
  return 0;
}
