// Writing a Drawing of 10 000 varying-width cubic Bézier strokes to each format (render/), against the same
// strokes at constant width (real Cairo strokes). Prints the time and size ratios at the end.
// Run: build/bench/siv_drawing_bench [--benchmark_filter=pdf]
#include <benchmark/benchmark.h>

#include "bench_timing.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "core/rng.h"
#include "drawing/drawing.h"
#include "render/render.h"

namespace {

using siv::render::Format;

// 10 000 strokes of 3 cubic segments each over an A4 page (image px = 0.1 mm), widths 0.3..2 pt.
siv::Drawing make_drawing(bool varying_width) {
  siv::Drawing d;
  d.width_mm = 210;
  d.height_mm = 297;
  d.page_from_image = siv::Affine2::scale(0.1, 0.1);
  siv::Layer layer;
  layer.name = "bench/strokes";
  siv::Pcg32 rng = siv::derive_stream(1, 7);
  for (int i = 0; i < 10000; ++i) {
    siv::Stroke s;
    s.kind = siv::CurveKind::Bezier;
    Eigen::Vector2d p(rng.uniform(100, 2000), rng.uniform(100, 2870));
    const double heading = rng.uniform(0, 6.283185307179586);
    for (int k = 0; k < 4; ++k) {
      const double w = varying_width ? 0.3 + 1.7 * std::abs(std::sin(1.3 * k + i)) : 0.8;
      s.nodes.push_back({p, w, 1.0});
      if (k == 3) break;
      const double a = heading + rng.uniform(-0.8, 0.8);
      const Eigen::Vector2d step(60 * std::cos(a), 60 * std::sin(a));
      s.controls.push_back(p + step / 3 + Eigen::Vector2d(rng.uniform(-8, 8), rng.uniform(-8, 8)));
      s.controls.push_back(p + 2 * step / 3 + Eigen::Vector2d(rng.uniform(-8, 8), rng.uniform(-8, 8)));
      p += step;
    }
    layer.strokes.push_back(std::move(s));
  }
  d.layers.push_back(std::move(layer));
  return d;
}

const siv::Drawing& drawing(bool varying) {
  static const siv::Drawing v = make_drawing(true), c = make_drawing(false);
  return varying ? v : c;
}

struct Result {
  double seconds = 0;
  std::size_t bytes = 0;
};
std::map<std::pair<Format, bool>, Result>& results() {
  static std::map<std::pair<Format, bool>, Result> r;
  return r;
}

void write_format(benchmark::State& state, Format format, bool varying) {
  siv::render::RenderOptions o;
  o.png_dpi = 150;
  std::size_t bytes = 0;
  double total = 0;
  std::int64_t n = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto out = siv::render::render_drawing(drawing(varying), format, o);
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++n;
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
  results()[{format, varying}] = {total / static_cast<double>(n), bytes};
}

// render_grey in bands on 1 and 2 threads (RenderOptions::raster_threads, the viewer's previews use 2).
std::map<int, double>& band_results() {
  static std::map<int, double> r;
  return r;
}

void grey_bands(benchmark::State& state, int threads) {
  siv::render::RenderOptions o;
  o.png_dpi = 150;
  o.raster_threads = threads;
  double total = 0;
  std::int64_t n = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto img = siv::render::render_grey(drawing(true), o);
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++n;
    benchmark::DoNotOptimize(img.grey.data());
  }
  band_results()[threads] = total / static_cast<double>(n);
}

void register_all() {
  for (int threads : {1, 2, 1, 2})  // alternating, so a load change hits both
    benchmark::RegisterBenchmark(("grey_bands/threads:" + std::to_string(threads)).c_str(),
                                 [threads](benchmark::State& s) { grey_bands(s, threads); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(4);
  for (Format f : siv::render::all_formats())
    for (bool varying : {true, false}) {
      const std::string name =
          std::string("write_") + siv::render::format_name(f) + (varying ? "/varying_width" : "/constant_width");
      benchmark::RegisterBenchmark(name.c_str(), [f, varying](benchmark::State& s) { write_format(s, f, varying); })
          ->Unit(benchmark::kMillisecond)
          ->Iterations(2);
    }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  if (!siv::bench::run_benchmarks(argc, argv)) return 1;
  std::printf("\n10 000 Bezier strokes (3 segments each): varying width / constant width\n");
  std::printf("%-5s %12s %12s %8s %14s %14s %8s\n", "fmt", "varying ms", "constant ms", "time x", "varying bytes",
              "constant bytes", "size x");
  for (Format f : siv::render::all_formats()) {
    const auto v = results().find({f, true}), c = results().find({f, false});
    if (v == results().end() || c == results().end()) continue;
    std::printf("%-5s %12.1f %12.1f %8.2f %14zu %14zu %8.2f\n", siv::render::format_name(f), 1e3 * v->second.seconds,
                1e3 * c->second.seconds, v->second.seconds / c->second.seconds, v->second.bytes, c->second.bytes,
                static_cast<double>(v->second.bytes) / static_cast<double>(c->second.bytes));
  }
  if (band_results().count(1) && band_results().count(2))
    std::printf("\nrender_grey at 150 dpi: 1 band %.1f ms, 2 bands %.1f ms (x%.2f)\n", 1e3 * band_results()[1],
                1e3 * band_results()[2], band_results()[1] / band_results()[2]);
  return 0;
}
