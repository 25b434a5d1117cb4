// Hausdorff distance (grid with early exit against brute force) on near-duplicate chains of 100, 1000 and
// 10 000 points, and remove_near_duplicates for 500 weaker chains of 50 points against 500 dominant ones in a
// 2048^2 image, against brute-force marking (every weaker point against every dominant segment). Prints the
// ratios at the end.
// Run: build/bench/siv_hausdorff_bench [--benchmark_filter=hausdorff]
#include <benchmark/benchmark.h>

#include "bench_timing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "core/rng.h"
#include "lines/hausdorff.h"

namespace {

using V2 = Eigen::Vector2d;

using siv::bench::seconds;
using siv::bench::timed;

// An edge-like chain: unit steps with a slowly turning heading, turned back at the image border.
siv::EdgeChain wander(siv::Pcg32& rng, V2 p, int n, double size) {
  siv::EdgeChain c;
  double heading = rng.uniform(0, 6.283185307179586);
  for (int i = 0; i < n; ++i) {
    heading += 0.08 * rng.normal();
    V2 step(std::cos(heading), std::sin(heading));
    if (p.x() + step.x() < 1 || p.x() + step.x() > size - 1) step.x() = -step.x(), heading = std::atan2(step.y(), step.x());
    if (p.y() + step.y() < 1 || p.y() + step.y() > size - 1) step.y() = -step.y(), heading = std::atan2(step.y(), step.x());
    p += step;
    c.points.push_back(p);
    c.strength.push_back(rng.uniform(10, 100));
  }
  return c;
}

// A chain of n points and its near duplicate: 1.5 px off with 0.3 px noise, the last 5 % drifting up to 20 px away
// (what the depth and the normal buffer's detectors give for one edge).
struct ChainPair {
  std::vector<V2> a, b;
};
const ChainPair& chain_pair(int n) {
  static std::map<int, ChainPair> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  siv::Pcg32 rng = siv::derive_stream(3, 652, static_cast<std::uint64_t>(n));
  ChainPair pair;
  pair.a = wander(rng, V2(1024, 1024), n, 2048).points;
  const int tail = n - n / 20;
  for (int i = 0; i < n; ++i) {
    const double drift = i < tail ? 0.0 : 20.0 * (i - tail) / std::max(1, n - tail);
    pair.b.push_back(pair.a[static_cast<std::size_t>(i)] + V2(1.5 + drift + 0.3 * rng.normal(), 0.3 * rng.normal()));
  }
  return cache.emplace(n, std::move(pair)).first->second;
}

void bench_hausdorff(benchmark::State& state, int n, bool is_brute) {
  const ChainPair& p = chain_pair(n);
  timed(state, std::string("hausdorff/") + (is_brute ? "brute/" : "grid/") + std::to_string(n), [&] {
    const double h = is_brute ? siv::hausdorff_distance_brute(p.a, p.b) : siv::hausdorff_distance(p.a, p.b);
    benchmark::DoNotOptimize(h);
  });
  state.SetItemsProcessed(state.iterations() * 2 * n);
}

// 500 dominant chains of 50 points over a 2048^2 image; 500 weaker ones: 60 % follow a dominant chain 1 px off
// (half of them shifted along it by 25 points, so they overlap only partly), 40 % lie anywhere.
struct Scene {
  std::vector<siv::EdgeChain> dominant, weaker;
};
const Scene& scene() {
  static const Scene s = [] {
    Scene sc;
    siv::Pcg32 rng = siv::derive_stream(4, 652);
    for (int k = 0; k < 500; ++k) sc.dominant.push_back(wander(rng, V2(rng.uniform(0, 2048), rng.uniform(0, 2048)), 50, 2048));
    for (int k = 0; k < 500; ++k) {
      if (k % 5 < 3) {
        const siv::EdgeChain& d = sc.dominant[static_cast<std::size_t>(k)];
        siv::EdgeChain w = d;
        if (k % 2 == 1) {  // continue past the dominant chain's end for 25 points
          siv::EdgeChain ext = wander(rng, d.points.back(), 25, 2048);
          w.points.erase(w.points.begin(), w.points.begin() + 25);
          w.strength.erase(w.strength.begin(), w.strength.begin() + 25);
          w.points.insert(w.points.end(), ext.points.begin(), ext.points.end());
          w.strength.insert(w.strength.end(), ext.strength.begin(), ext.strength.end());
        }
        for (V2& p : w.points) p += V2(0.7 + 0.2 * rng.normal(), 0.7 + 0.2 * rng.normal());
        sc.weaker.push_back(std::move(w));
      } else {
        sc.weaker.push_back(wander(rng, V2(rng.uniform(0, 2048), rng.uniform(0, 2048)), 50, 2048));
      }
    }
    return sc;
  }();
  return s;
}

constexpr double kThreshold = 2.0;

double segment_distance_sq(const V2& p, const V2& a, const V2& b) {
  const V2 d = b - a;
  const double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * d - p).squaredNorm();
}

// The brute-force reference for the marking step (cutting afterwards is linear in the points): each weaker point
// against every dominant segment until one is within the threshold. Returns the number of points kept.
std::size_t brute_kept(const Scene& s) {
  std::size_t kept = 0;
  for (const siv::EdgeChain& w : s.weaker)
    for (const V2& p : w.points) {
      bool is_near = false;
      for (const siv::EdgeChain& d : s.dominant) {
        for (std::size_t i = 1; i < d.points.size() && !is_near; ++i)
          is_near = segment_distance_sq(p, d.points[i - 1], d.points[i]) < kThreshold * kThreshold;
        if (is_near) break;
      }
      kept += is_near ? 0 : 1;
    }
  return kept;
}

std::size_t grid_kept(const Scene& s) {
  std::size_t kept = 0;
  for (const siv::EdgeChain& c : siv::remove_near_duplicates(s.dominant, s.weaker, kThreshold, 0.0)) kept += c.points.size();
  return kept;
}

void bench_dedupe(benchmark::State& state, bool is_brute) {
  const Scene& s = scene();
  std::size_t kept = 0;
  timed(state, is_brute ? "dedupe/brute" : "dedupe/grid", [&] {
    kept = is_brute ? brute_kept(s) : grid_kept(s);
    benchmark::DoNotOptimize(kept);
  });
  state.counters["kept_points"] = static_cast<double>(kept);
  state.SetItemsProcessed(state.iterations() * 500 * 50);
}

const int kSizes[] = {100, 1000, 10000};

void register_all() {
  for (int n : kSizes)
    for (bool is_brute : {false, true})
      benchmark::RegisterBenchmark((std::string("hausdorff/") + (is_brute ? "brute/" : "grid/") + std::to_string(n)).c_str(),
                                   [n, is_brute](benchmark::State& s) { bench_hausdorff(s, n, is_brute); })
          ->Unit(benchmark::kMicrosecond);
  for (bool is_brute : {false, true})
    benchmark::RegisterBenchmark(is_brute ? "dedupe/brute" : "dedupe/grid", [is_brute](benchmark::State& s) { bench_dedupe(s, is_brute); })
        ->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  if (!siv::bench::run_benchmarks(argc, argv)) return 1;
  const auto& s = seconds();
  std::printf("\n");
  for (int n : kSizes) {
    const auto g = s.find("hausdorff/grid/" + std::to_string(n)), b = s.find("hausdorff/brute/" + std::to_string(n));
    if (g != s.end() && b != s.end()) {
      const ChainPair& p = chain_pair(n);
      const double hg = siv::hausdorff_distance(p.a, p.b), hb = siv::hausdorff_distance_brute(p.a, p.b);
      std::printf("hausdorff, 2 x %5d points: grid %9.1f us, brute %9.1f us, brute/grid %7.1f  (H = %.3f px, %s)\n", n,
                  1e6 * g->second, 1e6 * b->second, b->second / g->second, hg, hg == hb ? "equal" : "DIFFERENT");
    }
  }
  const auto g = s.find("dedupe/grid"), b = s.find("dedupe/brute");
  if (g != s.end() && b != s.end()) {
    const std::size_t kg = grid_kept(scene()), kb = brute_kept(scene());
    std::printf("remove_near_duplicates, 500 x 50 points vs 500 x 50: grid %.2f ms, brute marking %.1f ms, brute/grid %.0f"
                "  (kept %zu of 25000 points, brute %zu)\n",
                1e3 * g->second, 1e3 * b->second, b->second / g->second, kg, kb);
  }
  return 0;
}
