// Segment tables and operation lists that grow (issue 16, bounded time): replaying 4000, 16000 and 65535
// segment creates, writing and reading a .seg.nrrd of that many segments, and replaying (and reading back
// as a session file) 100k, 200k and 400k table edits of 1000 segments. Prints the times and each one's
// ratio to the smallest size per item: ~1 is linear, ~n/n0 quadratic. One iteration each: the quadratic
// code needed minutes for the largest sizes.
// Run: build/bench/siv_segment_table_bench [--benchmark_filter=create]
#include <benchmark/benchmark.h>

#include "bench_timing.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/seg_nrrd.h"
#include "session/replay.h"
#include "session/session.h"

namespace {

using siv::bench::seconds;
using siv::bench::timed;

const std::filesystem::path& folder() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / "siv_segment_table_bench";
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

const siv::Volume& volume() {
  static const siv::Volume v = [] {
    siv::Volume out;
    out.voxels = siv::Array3<std::int16_t>({16, 16, 16}, 0);
    return out;
  }();
  return v;
}

std::vector<siv::Operation> creates(int n) {
  std::vector<siv::Operation> ops;
  for (int i = 0; i < n; ++i) ops.emplace_back(siv::CreateSegmentOp{"segment " + std::to_string(i), std::nullopt, 1 + i % 5, ""});
  return ops;
}

// 1000 creates, then label, rename, rename back, colour and parent edits of them, `n` operations in all.
std::vector<siv::Operation> edits(int n) {
  std::vector<siv::Operation> ops = creates(1000);
  for (int i = 0; static_cast<int>(ops.size()) < n; ++i) {
    const std::string name = "segment " + std::to_string((i / 5 * 7919) % 1000);
    switch (i % 5) {
      case 0: ops.emplace_back(siv::SetLabelOp{name, 1 + i / 5 % 5}); break;
      case 1: ops.emplace_back(siv::RenameOp{name, name + "'"}); break;
      case 2: ops.emplace_back(siv::RenameOp{name + "'", name}); break;
      case 3: ops.emplace_back(siv::SetColourOp{name, siv::Rgba{0.5f, 0.25f, 1, 1}}); break;
      default: ops.emplace_back(siv::SetParentOp{name, name == "segment 0" || i / 5 % 2 ? "" : "segment 0"});
    }
  }
  return ops;
}

siv::Segmentation replay(const std::vector<siv::Operation>& ops) {
  siv::Segmentation s = siv::make_segmentation(volume());
  siv::ReplayContext c;
  siv::apply_operations(ops, volume(), s, c, "bench");
  return s;
}

// Times `f` (once per iteration) under `key`; a failure is reported as the benchmark's error.
template <class F>
void run(benchmark::State& state, const std::string& key, F&& f) {
  std::string error;
  timed(state, key, [&] {
    try {
      f();
    } catch (const siv::Error& e) {
      error = e.what();
    }
  });
  if (error.empty()) return;
  seconds().erase(key);
  state.SkipWithError(error.c_str());
}

const int kSegments[] = {4000, 16000, 65535};
const int kOperations[] = {100000, 200000, 400000};

void register_all() {
  for (const int n : kSegments) {
    const std::string tag = "/" + std::to_string(n);
    benchmark::RegisterBenchmark(("create" + tag).c_str(), [n, tag](benchmark::State& st) {
      const auto ops = creates(n);
      run(st, "create" + tag, [&] { benchmark::DoNotOptimize(replay(ops).segments.size()); });
    })->Unit(benchmark::kMillisecond)->Iterations(1);
    benchmark::RegisterBenchmark(("seg_nrrd_write" + tag).c_str(), [n, tag](benchmark::State& st) {
      const siv::Segmentation s = replay(creates(n));
      run(st, "seg_nrrd_write" + tag, [&] { siv::write_seg_nrrd(s, folder() / ("s" + tag.substr(1) + ".seg.nrrd")); });
    })->Unit(benchmark::kMillisecond)->Iterations(1);
    benchmark::RegisterBenchmark(("seg_nrrd_read" + tag).c_str(), [n, tag](benchmark::State& st) {
      const auto path = folder() / ("s" + tag.substr(1) + ".seg.nrrd");
      if (!std::filesystem::exists(path)) siv::write_seg_nrrd(replay(creates(n)), path);
      run(st, "seg_nrrd_read" + tag, [&] { benchmark::DoNotOptimize(siv::read_seg_nrrd(path, {}).segments.size()); });
    })->Unit(benchmark::kMillisecond)->Iterations(1);
  }
  for (const int n : kOperations) {
    const std::string tag = "/" + std::to_string(n);
    benchmark::RegisterBenchmark(("replay" + tag).c_str(), [n, tag](benchmark::State& st) {
      const auto ops = edits(n);
      run(st, "replay" + tag, [&] { benchmark::DoNotOptimize(replay(ops).segments.size()); });
    })->Unit(benchmark::kMillisecond)->Iterations(1);
    benchmark::RegisterBenchmark(("session_read" + tag).c_str(), [n, tag](benchmark::State& st) {
      siv::Session session;
      session.volume = folder() / "volume.nrrd";
      session.operations = edits(n);
      const auto path = folder() / ("ops" + tag.substr(1) + ".json");
      siv::write_session(session, path);
      run(st, "session_read" + tag, [&] { benchmark::DoNotOptimize(siv::read_session(path).operations.size()); });
    })->Unit(benchmark::kMillisecond)->Iterations(1);
  }
}

void print_row(const char* what, const int (&sizes)[3]) {
  const auto& s = seconds();
  const auto first = s.find(std::string(what) + "/" + std::to_string(sizes[0]));
  for (const int n : sizes) {
    const auto it = s.find(std::string(what) + "/" + std::to_string(n));
    if (it == s.end()) continue;
    std::printf("%-15s %7d %10.1f", what, n, 1e3 * it->second);
    if (first != s.end()) std::printf(" %10.2f", it->second / first->second / (static_cast<double>(n) / sizes[0]));
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  replay(creates(4000));  // untimed: the allocator's first pages, so that the smallest size is not the slowest
  if (!siv::bench::run_benchmarks(argc, argv)) return 1;
  std::printf("\n%-15s %7s %10s %10s\n", "", "n", "ms", "per-n ratio");
  for (const char* what : {"create", "seg_nrrd_write", "seg_nrrd_read"}) print_row(what, kSegments);
  for (const char* what : {"replay", "session_read"}) print_row(what, kOperations);
  std::error_code ec;
  std::filesystem::remove_all(folder(), ec);
  return 0;
}
