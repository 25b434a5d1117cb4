// Gradient estimation (gradient_at, regression against central differences) on a 256 x 256 x 108 field,
// and the light map and its Gaussian blur at 512^2, 1024^2 and 2048^2. Prints the regression / central
// cost ratio and the per-pixel cost by size at the end.
// Run: build/bench/siv_light_bench [--benchmark_filter=blur]
#include <benchmark/benchmark.h>

#include "bench_timing.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "core/rng.h"
#include "gbuffer/gradient.h"
#include "light/light_map.h"

namespace {

// A smooth field of CT-like size with structure at several scales (so no estimator meets constant data).
const siv::Array3<float>& field() {
  static const siv::Array3<float> f = [] {
    siv::Array3<float> a(siv::Size3{256, 256, 108});
    for (std::int64_t z = 0; z < 108; ++z)
      for (std::int64_t y = 0; y < 256; ++y)
        for (std::int64_t x = 0; x < 256; ++x)
          a(x, y, z) = static_cast<float>(1000 * std::sin(0.05 * x) * std::cos(0.07 * y) + 300 * std::sin(0.3 * z + 0.1 * x));
    return a;
  }();
  return f;
}

// 200 000 positions: scattered uniformly over the grid (every lookup a cache miss), or coherent (short runs
// along x, as the hits of neighbouring pixels are).
const std::vector<Eigen::Vector3d>& positions(bool is_coherent) {
  static const std::vector<Eigen::Vector3d> scattered = [] {
    std::vector<Eigen::Vector3d> v;
    siv::Pcg32 rng = siv::derive_stream(1, 21);
    for (int i = 0; i < 200000; ++i) v.emplace_back(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 107));
    return v;
  }();
  static const std::vector<Eigen::Vector3d> coherent = [] {
    std::vector<Eigen::Vector3d> v;
    siv::Pcg32 rng = siv::derive_stream(1, 22);
    while (v.size() < 200000) {
      const Eigen::Vector3d start(rng.uniform(0, 100), rng.uniform(0, 255), rng.uniform(0, 107));
      for (int i = 0; i < 400; ++i) v.push_back(start + Eigen::Vector3d(0.37 * i, 0.01 * i, 0.005 * i));
    }
    return v;
  }();
  return is_coherent ? coherent : scattered;
}

// G-buffers of a ball filling 90 % of a size x size image, seen by the identity camera.
siv::GBuffers ball(int size) {
  siv::GBuffers g;
  g.depth_mm = siv::Image<float>(size, size, INFINITY);
  g.normal = siv::Image<Eigen::Vector3f>(size, size, Eigen::Vector3f::Zero());
  g.world_mm = siv::Image<Eigen::Vector3f>(size, size, Eigen::Vector3f::Constant(NAN));
  g.label = siv::Image<std::uint8_t>(size, size, 0);
  g.segment = siv::Image<std::uint16_t>(size, size, 0);
  g.value = siv::Image<float>(size, size, NAN);
  g.coverage = siv::Image<float>(size, size, 0.0f);
  const double c = size / 2.0, r = 0.45 * size;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double u = (x + 0.5 - c) / r, v = (y + 0.5 - c) / r;
      if (u * u + v * v >= 1) continue;
      g.label(x, y) = 1;
      g.segment(x, y) = 1;
      g.normal(x, y) = Eigen::Vector3f(static_cast<float>(u), static_cast<float>(v), static_cast<float>(-std::sqrt(1 - u * u - v * v)));
      g.world_mm(x, y) = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), 0);
      g.depth_mm(x, y) = 100;
      g.value(x, y) = static_cast<float>(u + v);
    }
  return g;
}

using siv::bench::seconds;
using siv::bench::timed;

std::string gradient_key(siv::GradientMethod method, bool is_coherent) {
  return std::string("gradient_at/") + std::string(siv::gradient_method_name(method)) +
         (is_coherent ? "/coherent" : "/scattered");
}

void bench_gradient(benchmark::State& state, siv::GradientMethod method, bool is_coherent) {
  const siv::Array3<float>& f = field();
  const Eigen::Vector3d spacing(0.49, 0.49, 1.25);
  const std::vector<Eigen::Vector3d>& ps = positions(is_coherent);
  timed(state, gradient_key(method, is_coherent), [&] {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : ps) sum += siv::gradient_at(f, spacing, p, method);
    benchmark::DoNotOptimize(sum);
  });
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(ps.size()));
}

void bench_light_map(benchmark::State& state, int size) {
  const siv::GBuffers g = ball(size);
  siv::LightParams p;
  p.specular = 0.3;
  p.specular_exponent = 8;
  p.value_weight = 0.3;
  p.blur_sigma_px = 2;
  timed(state, "light_map/" + std::to_string(size), [&] {
    const siv::LightMap m = siv::compute_light_map(g, siv::Camera{}, p);
    benchmark::DoNotOptimize(m.blurred.pixels().data());
  });
  state.SetItemsProcessed(state.iterations() * size * size);
}

void bench_blur(benchmark::State& state, int size, double sigma) {
  const siv::GBuffers g = ball(size);
  siv::Image<float> image(size, size);
  siv::Pcg32 rng = siv::derive_stream(2, 21);
  for (float& v : image.pixels()) v = static_cast<float>(rng.uniform());
  timed(state, "blur/" + std::to_string(size) + "/sigma" + std::to_string(static_cast<int>(sigma)), [&] {
    const siv::Image<float> out = siv::gaussian_blur(image, sigma, &g.label);
    benchmark::DoNotOptimize(out.pixels().data());
  });
  state.SetItemsProcessed(state.iterations() * size * size);
}

const int kSizes[] = {512, 1024, 2048};
const double kSigmas[] = {2, 8};

void register_all() {
  for (bool is_coherent : {false, true})
    for (siv::GradientMethod m : {siv::GradientMethod::Regression, siv::GradientMethod::CentralDifference})
      benchmark::RegisterBenchmark(gradient_key(m, is_coherent).c_str(),
                                   [m, is_coherent](benchmark::State& s) { bench_gradient(s, m, is_coherent); })
          ->Unit(benchmark::kMillisecond);
  for (int size : kSizes)
    benchmark::RegisterBenchmark(("light_map/" + std::to_string(size)).c_str(),
                                 [size](benchmark::State& s) { bench_light_map(s, size); })
        ->Unit(benchmark::kMillisecond);
  for (double sigma : kSigmas)
    for (int size : kSizes)
      benchmark::RegisterBenchmark(("blur/" + std::to_string(size) + "/sigma" + std::to_string(static_cast<int>(sigma))).c_str(),
                                   [size, sigma](benchmark::State& s) { bench_blur(s, size, sigma); })
          ->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  if (!siv::bench::run_benchmarks(argc, argv)) return 1;
  const auto& s = seconds();
  std::printf("\n");
  for (bool is_coherent : {false, true}) {
    const auto reg = s.find(gradient_key(siv::GradientMethod::Regression, is_coherent));
    const auto cen = s.find(gradient_key(siv::GradientMethod::CentralDifference, is_coherent));
    if (reg != s.end() && cen != s.end())
      std::printf("gradient_at, 200 000 %s positions: regression %.1f ms, central %.1f ms, ratio %.2f\n",
                  is_coherent ? "coherent" : "scattered", 1e3 * reg->second, 1e3 * cen->second,
                  reg->second / cen->second);
  }
  std::printf("\n%-12s %10s %10s %10s   %s\n", "stage", "512^2", "1024^2", "2048^2", "ms (ns per pixel)");
  for (const std::string stage : {"light_map", "blur/sigma2", "blur/sigma8"}) {
    std::printf("%-12s", stage.c_str());
    for (int size : kSizes) {
      const std::string key = stage == "light_map" ? "light_map/" + std::to_string(size)
                                                   : "blur/" + std::to_string(size) + stage.substr(4);
      const auto it = s.find(key);
      const double sec = it == s.end() ? NAN : it->second;
      std::printf(" %7.2f (%.1f)", 1e3 * sec, 1e9 * sec / (static_cast<double>(size) * size));
    }
    std::printf("\n");
  }
  return 0;
}
