// Copper-plate contour extraction (src/npr/copperplate): the one-pass extractor (all planes in one
// marching-squares pass) against the one-plane-at-a-time reference (the thesis's approach, 6.6.5), on a bumpy
// sphere filling a 512^2, 1024^2 and 2048^2 G-buffer cut by 20, 100 and 500 oblique planes (world spacing
// chosen so the family spans the object with that many planes). The level field is computed once per size
// outside the timing (its cost is printed too). Prints the times and the reference/one-pass ratio.
// Run: build/bench/siv_copperplate_bench [--benchmark_filter=onepass]
#include <benchmark/benchmark.h>

#include "bench_timing.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "npr/copperplate.h"

namespace {

using siv::bench::seconds;
using siv::bench::timed;

constexpr double kWorldMm = 200;  // the view's width, mm

// A sphere of radius 0.45 of the view with a few mm of smooth bumps, seen orthographically by an identity camera.
siv::GBuffers bumpy_sphere(int size) {
  siv::GBuffers g = siv::make_empty_gbuffers(size, size);
  const double mm = kWorldMm / size, r = 0.45 * kWorldMm;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double u = (x + 0.5) * mm - kWorldMm / 2, v = (y + 0.5) * mm - kWorldMm / 2;
      const double q2 = u * u + v * v;
      if (q2 >= r * r) continue;
      const double z = -std::sqrt(r * r - q2) + 3 * std::sin(u / 9) * std::cos(v / 11);
      g.label(x, y) = 1;
      g.segment(x, y) = 1;
      g.coverage(x, y) = 1;
      g.depth_mm(x, y) = static_cast<float>(300 + z);
      g.normal(x, y) = Eigen::Vector3f(0, 0, -1);
      g.world_mm(x, y) = Eigen::Vector3d(u, v, z).cast<float>();
    }
  return g;
}

siv::Camera camera_of(int size) {
  siv::Camera c;
  c.width_px = c.height_px = size;
  c.extent_mm = kWorldMm;
  return c;
}

struct Case {
  siv::LevelField field;
  double field_seconds = 0;
};

const Eigen::Vector3d& normal() {
  static const Eigen::Vector3d n = [] {
    siv::PlaneFamily f;
    f.axis = siv::PlaneAxis::View;
    f.tilt_deg = 55;
    f.azimuth_deg = 20;
    return siv::plane_normal(f, camera_of(64));
  }();
  return n;
}

// The field for a size and plane count (n . p spans about 2 r * 1.2 over the object).
const Case& field_case(int size, int planes) {
  static std::map<std::pair<int, int>, Case> cache;
  const auto key = std::make_pair(size, planes);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const siv::GBuffers g = bumpy_sphere(size);
  siv::CopperplateParams p;
  p.spacing_mode = siv::SpacingMode::World;
  p.spacing_mm = 2 * 0.45 * kWorldMm * 1.2 / planes;
  Case c;
  const auto t0 = std::chrono::steady_clock::now();
  c.field = siv::copperplate_field(g, camera_of(size), 1, normal(), p, 0.1);
  c.field_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return cache.emplace(key, std::move(c)).first->second;
}

std::string key_of(bool is_reference, int size, int planes) {
  return std::string(is_reference ? "reference/" : "onepass/") + std::to_string(size) + "/" + std::to_string(planes);
}

std::map<std::string, std::size_t>& lines() {
  static std::map<std::string, std::size_t> m;
  return m;
}

void bench_extract(benchmark::State& state, bool is_reference, int size, int planes) {
  const Case& c = field_case(size, planes);
  std::size_t n = 0, points = 0;
  timed(state, key_of(is_reference, size, planes), [&] {
    const std::vector<siv::EdgeChain> chains = is_reference ? siv::copperplate_chains_one_plane_at_a_time(c.field)
                                                            : siv::copperplate_chains(c.field);
    n = chains.size();
    points = 0;
    for (const siv::EdgeChain& ch : chains) points += ch.points.size();
    benchmark::DoNotOptimize(n);
  });
  lines()[key_of(is_reference, size, planes)] = n;
  state.counters["chains"] = static_cast<double>(n);
  state.counters["points"] = static_cast<double>(points);
}

const int kSizes[] = {512, 1024, 2048};
const int kPlanes[] = {20, 100, 500};

void register_all() {
  for (int size : kSizes)
    for (int planes : kPlanes)
      for (bool is_reference : {false, true})
        benchmark::RegisterBenchmark(key_of(is_reference, size, planes).c_str(),
                                     [=](benchmark::State& s) { bench_extract(s, is_reference, size, planes); })
            ->Unit(benchmark::kMillisecond)
            ->MinTime(is_reference ? 0.01 : 0.3);
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  if (!siv::bench::run_benchmarks(argc, argv)) return 1;
  const auto& s = seconds();
  std::printf("\n%6s %6s %10s %12s %14s %10s %8s\n", "size", "planes", "field ms", "one-pass ms", "reference ms",
              "ref/one", "chains");
  for (int size : kSizes)
    for (int planes : kPlanes) {
      const auto a = s.find(key_of(false, size, planes)), b = s.find(key_of(true, size, planes));
      if (a == s.end() || b == s.end()) continue;
      const std::size_t na = lines()[key_of(false, size, planes)], nb = lines()[key_of(true, size, planes)];
      std::printf("%6d %6d %10.1f %12.1f %14.1f %10.1f %8zu%s\n", size, planes, 1e3 * field_case(size, planes).field_seconds,
                  1e3 * a->second, 1e3 * b->second, b->second / a->second, na, na == nb ? "" : " (reference differs)");
    }
  return 0;
}
