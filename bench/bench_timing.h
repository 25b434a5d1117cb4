// Timing shared by the benchmarks that print ratios measured in one run (SIV against a baseline or a peer
// library): each benchmark keeps its mean wall time per iteration under a key, and main prints a table from
// them after Google Benchmark's own report.
#pragma once

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <map>
#include <string>

namespace siv::bench {

// Mean seconds per iteration, by key.
inline std::map<std::string, double>& seconds() {
  static std::map<std::string, double> s;
  return s;
}

// Runs `f` once per iteration, keeping the mean wall time under `key`.
template <class F>
void timed(benchmark::State& state, const std::string& key, F&& f) {
  double total = 0;
  std::int64_t n = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++n;
  }
  seconds()[key] = total / static_cast<double>(n);
}

// Initialises Google Benchmark, runs what the command line selects and shuts it down; false when the command
// line holds arguments it does not know.
inline bool run_benchmarks(int& argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return false;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return true;
}

}  // namespace siv::bench
