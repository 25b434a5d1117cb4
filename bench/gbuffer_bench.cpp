// The G-buffer ray caster (src/gbuffer/raycast) on the sample CT's skull, seen from the front, at 512^2,
// 1024^2 and 2048^2, in the isosurface and sub-voxel mask modes, with empty-space skipping and without (the
// brute-force baseline that marches every ray through the whole volume). The surface field's construction,
// which every cast pays once, is timed on its own as a 16^2 cast (its rays cost next to nothing). Prints
// ms per cast, the skip / brute ratio measured in this run and ns per pixel at the end (machines here are
// shared and noisy: compare only numbers from one run). Run: build/bench/siv_gbuffer_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include "bench_timing.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "gbuffer/raycast.h"
#include "io/volume_io.h"
#include "segment/region_grow.h"

namespace {

struct Scene {
  siv::Volume volume;
  siv::Segmentation segmentation;
};

// The sample CT with its skull: voxels of 300..3100 HU grown from (64, 128, 54).
const Scene& scene() {
  static const Scene s = [] {
    Scene out{siv::read_volume(SIV_SAMPLE_CT), {}};
    out.segmentation = siv::make_segmentation(out.volume);
    siv::GrowParams grow;
    grow.seed = {64, 128, 54};
    grow.range = std::pair{300.0, 3100.0};
    const siv::Region skull = siv::grow_region(out.volume, grow);
    const std::uint16_t id = siv::add_segment(out.segmentation, "skull");
    siv::assign_region(out.segmentation, skull, id);
    return out;
  }();
  return s;
}

siv::Camera anterior(int size) {
  const std::optional<siv::WorldBox> box = siv::drawn_world_box(scene().segmentation, {});
  return siv::frame_box(box->lo_mm, box->hi_mm, siv::view_rotation(siv::ViewPreset::Anterior),
                        siv::Projection::Orthographic, size, size);
}

using siv::bench::seconds;
using siv::bench::timed;

std::string key(siv::SurfaceMode mode, int size, bool skip) {
  return std::string(siv::surface_mode_name(mode)) + "/" + std::to_string(size) + (skip ? "/skip" : "/brute");
}

void bench_cast(benchmark::State& state, siv::SurfaceMode mode, int size, bool skip) {
  const Scene& s = scene();
  const siv::Camera cam = anterior(size);
  siv::RaycastParams p;
  p.surface = mode;
  p.skip_empty_space = skip;
  siv::GBuffers g;
  timed(state, key(mode, size, skip), [&] { g = siv::raycast(s.volume, s.segmentation, cam, p); });
  std::int64_t hits = 0;
  for (std::uint8_t l : g.label.pixels()) hits += l != 0;
  state.counters["hit_fraction"] = static_cast<double>(hits) / (static_cast<double>(size) * size);
  state.SetItemsProcessed(state.iterations() * size * size);
}

const int kSizes[] = {16, 512, 1024, 2048};
const siv::SurfaceMode kModes[] = {siv::SurfaceMode::Isosurface, siv::SurfaceMode::Subvoxel};

void register_all() {
  for (siv::SurfaceMode mode : kModes)
    for (int size : kSizes)
      for (bool skip : {true, false}) {
        if (size == 16 && !skip) continue;
        benchmark::RegisterBenchmark(("raycast/" + key(mode, size, skip)).c_str(),
                                     [=](benchmark::State& st) { bench_cast(st, mode, size, skip); })
            ->Unit(benchmark::kMillisecond)
            ->MinTime(size >= 2048 ? 2.0 : 1.0);
      }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  if (!siv::bench::run_benchmarks(argc, argv)) return 1;
  const auto& s = seconds();
  const auto get = [&](const std::string& k) {
    const auto it = s.find(k);
    return it == s.end() ? NAN : it->second;
  };
  std::printf("\nanterior skull, ms per cast; field = the 16^2 cast (mostly the surface field's construction)\n");
  std::printf("%-11s %7s | %9s %9s %6s %8s | %9s %9s %6s %8s | %9s %9s %6s %8s\n", "mode", "field", "512 skip", "brute",
              "ratio", "ns/px", "1024 skip", "brute", "ratio", "ns/px", "2048 skip", "brute", "ratio", "ns/px");
  for (siv::SurfaceMode mode : kModes) {
    const double field = get(key(mode, 16, true));
    std::printf("%-11s %7.1f", std::string(siv::surface_mode_name(mode)).c_str(), 1e3 * field);
    for (int size : {512, 1024, 2048}) {
      const double a = get(key(mode, size, true)), b = get(key(mode, size, false));
      const double px = static_cast<double>(size) * size;
      std::printf(" | %9.1f %9.1f %6.3f %8.1f", 1e3 * a, 1e3 * b, a / b, 1e9 * (a - field) / px);
    }
    std::printf("\n");
  }
  std::printf("(ns/px: skip time less the field, per pixel)\n");
  return 0;
}
