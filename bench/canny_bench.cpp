// Sub-pixel Canny chains (src/lines/canny) on a synthetic depth image (discs and ellipses at several depths)
// and a normal image of spheres at 512^2, 1024^2 and 2048^2; when OpenCV was found at configure time,
// cv::Canny on the same depth image (8-bit, Sobel 3, L2 gradient; alone and after cv::GaussianBlur), one
// thread, in the same run. Prints the SIV / OpenCV time ratios at the end.
// Run: build/bench/siv_canny_bench [--benchmark_filter=depth]
#include <benchmark/benchmark.h>

#include "bench_timing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>

#include "lines/canny.h"

#if defined(SIV_HAVE_OPENCV)
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif

namespace {

using Eigen::Vector3f;

// Depth-like image, mm: a far background (400) with ellipses at nearer depths, drawn far to near, so the
// silhouettes are C0 steps of 20 .. 150 mm; every size has the same picture scaled.
const siv::Image<float>& depth_image(int size) {
  static std::map<int, siv::Image<float>> cache;
  auto it = cache.find(size);
  if (it != cache.end()) return it->second;
  struct Ellipse {
    double cx, cy, rx, ry, angle, depth;
  };
  const Ellipse ellipses[] = {{0.30, 0.35, 0.22, 0.15, 0.3, 250}, {0.70, 0.30, 0.18, 0.18, 0.0, 300},
                              {0.55, 0.65, 0.30, 0.12, -0.7, 200}, {0.25, 0.75, 0.12, 0.20, 1.2, 230},
                              {0.80, 0.80, 0.10, 0.07, 0.5, 180},  {0.45, 0.45, 0.08, 0.08, 0.0, 160}};
  siv::Image<float> image(size, size, 400.0f);
  for (const Ellipse& e : ellipses) {
    const double c = std::cos(e.angle), s = std::sin(e.angle);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const double u = (x + 0.5) / size - e.cx, v = (y + 0.5) / size - e.cy;
        const double a = (c * u + s * v) / e.rx, b = (-s * u + c * v) / e.ry;
        if (a * a + b * b < 1) image(x, y) = std::min(image(x, y), static_cast<float>(e.depth));
      }
  }
  return cache.emplace(size, std::move(image)).first->second;
}

// Unit normals of overlapping spheres (the nearest one wins), (0, 0, 0) where there is none.
const siv::Image<Vector3f>& normal_image(int size) {
  static std::map<int, siv::Image<Vector3f>> cache;
  auto it = cache.find(size);
  if (it != cache.end()) return it->second;
  struct Sphere {
    double cx, cy, r, z;  // centre and radius as fractions of the size, z = depth of the centre
  };
  const Sphere spheres[] = {{0.35, 0.40, 0.25, 0.5}, {0.65, 0.55, 0.22, 0.45}, {0.40, 0.75, 0.15, 0.3},
                            {0.75, 0.22, 0.12, 0.4}};
  siv::Image<Vector3f> image(size, size, Vector3f::Zero());
  siv::Image<float> depth(size, size, 1e9f);
  for (const Sphere& s : spheres)
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const double u = ((x + 0.5) / size - s.cx) / s.r, v = ((y + 0.5) / size - s.cy) / s.r;
        const double w2 = 1 - u * u - v * v;
        if (w2 <= 0) continue;
        const double z = s.z - s.r * std::sqrt(w2);
        if (z >= depth(x, y)) continue;
        depth(x, y) = static_cast<float>(z);
        image(x, y) = Vector3f(static_cast<float>(u), static_cast<float>(v), static_cast<float>(-std::sqrt(w2)));
      }
  return cache.emplace(size, std::move(image)).first->second;
}

using siv::bench::seconds;

// siv::bench::timed, also counting the pixels processed (state.range(0) is the image size).
template <class F>
void timed(benchmark::State& state, const std::string& key, F&& f) {
  siv::bench::timed(state, key, std::forward<F>(f));
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(0));
}

void count_points(benchmark::State& state, const std::vector<siv::EdgeChain>& chains) {
  double points = 0;
  for (const siv::EdgeChain& c : chains) points += static_cast<double>(c.points.size());
  state.counters["chains"] = static_cast<double>(chains.size());
  state.counters["points"] = points;
}

void BM_canny_depth(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  const siv::Image<float>& image = depth_image(size);
  std::vector<siv::EdgeChain> chains;
  timed(state, "siv/depth/" + std::to_string(size), [&] {
    chains = siv::canny_chains(image, siv::CannyParams{});
    benchmark::DoNotOptimize(chains.data());
  });
  count_points(state, chains);
}

void BM_canny_normal(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  const siv::Image<Vector3f>& image = normal_image(size);
  std::vector<siv::EdgeChain> chains;
  timed(state, "siv/normal/" + std::to_string(size), [&] {
    chains = siv::canny_chains(image, siv::CannyParams{});
    benchmark::DoNotOptimize(chains.data());
  });
  count_points(state, chains);
}

BENCHMARK(BM_canny_depth)->Arg(512)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_canny_normal)->Arg(512)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond);

#if defined(SIV_HAVE_OPENCV)
// The depth image as 8 bits (0 .. 400 mm onto 0 .. 255) and OpenCV's thresholds matching SIV's defaults:
// a 3 x 3 Sobel is 8 times the central difference SIV uses.
constexpr double kScale8 = 255.0 / 400.0;

cv::Mat depth_8bit(int size) {
  const siv::Image<float>& image = depth_image(size);
  cv::Mat f(size, size, CV_32F, const_cast<float*>(image.pixels().data()));
  cv::Mat u8;
  f.convertTo(u8, CV_8U, kScale8);
  return u8;
}

void BM_opencv_canny(benchmark::State& state, bool is_blurred) {
  cv::setNumThreads(1);
  const int size = static_cast<int>(state.range(0));
  const cv::Mat u8 = depth_8bit(size);
  const siv::CannyParams p;
  const double low = 8 * kScale8 * p.low, high = 8 * kScale8 * p.high;
  cv::Mat blurred, edges;
  timed(state, std::string(is_blurred ? "opencv_blur/depth/" : "opencv/depth/") + std::to_string(size), [&] {
    if (is_blurred) {
      cv::GaussianBlur(u8, blurred, cv::Size(7, 7), p.sigma_px, p.sigma_px, cv::BORDER_REPLICATE);
      cv::Canny(blurred, edges, low, high, 3, true);
    } else {
      cv::Canny(u8, edges, low, high, 3, true);
    }
    benchmark::DoNotOptimize(edges.data);
  });
  state.counters["points"] = static_cast<double>(cv::countNonZero(edges));
}

BENCHMARK_CAPTURE(BM_opencv_canny, canny, false)->Arg(512)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_opencv_canny, blur_canny, true)->Arg(512)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond);
#endif

}  // namespace

int main(int argc, char** argv) {
  if (!siv::bench::run_benchmarks(argc, argv)) return 1;
  std::printf("\n%-20s %10s %10s %10s   %s\n", "", "512^2", "1024^2", "2048^2", "ms");
  for (const char* stage : {"siv/depth", "siv/normal", "opencv/depth", "opencv_blur/depth"}) {
    std::printf("%-20s", stage);
    for (int size : {512, 1024, 2048}) {
      const auto it = seconds().find(std::string(stage) + "/" + std::to_string(size));
      if (it == seconds().end())
        std::printf(" %10s", "-");
      else
        std::printf(" %10.2f", 1e3 * it->second);
    }
    std::printf("\n");
  }
  for (const char* base : {"opencv/depth", "opencv_blur/depth"})
    for (int size : {512, 1024, 2048}) {
      const auto s = seconds().find("siv/depth/" + std::to_string(size));
      const auto o = seconds().find(std::string(base) + "/" + std::to_string(size));
      if (s != seconds().end() && o != seconds().end())
        std::printf("siv/depth / %s at %d^2: %.2f\n", base, size, s->second / o->second);
    }
  return 0;
}
