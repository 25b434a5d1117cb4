// Reading the sample CT: gzip NRRD (the shipped form) against the same samples as raw NRRD, plus the bare
// file read as the floor. Prints the gzip/raw ratio measured in the same run (machines here are shared
// and noisy, so only ratios within one run mean much).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <iostream>
#include <map>

#include "io/file_io.h"
#include "io/nrrd.h"

namespace {

const std::filesystem::path& raw_copy() {
  static const std::filesystem::path path = [] {
    const auto dir = std::filesystem::temp_directory_path() / "siv_bench";
    std::filesystem::create_directories(dir);
    const auto p = dir / "cranium_raw.nrrd";
    siv::write_nrrd(siv::read_nrrd(SIV_SAMPLE_CT), p, {siv::NrrdEncoding::Raw, 6});
    return p;
  }();
  return path;
}

void BM_ReadNrrdGzip(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(siv::read_nrrd(SIV_SAMPLE_CT));
  state.SetBytesProcessed(state.iterations() * 256 * 256 * 108 * 2);
}
BENCHMARK(BM_ReadNrrdGzip)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_ReadNrrdRaw(benchmark::State& state) {
  const auto& p = raw_copy();
  for (auto _ : state) benchmark::DoNotOptimize(siv::read_nrrd(p));
  state.SetBytesProcessed(state.iterations() * 256 * 256 * 108 * 2);
}
BENCHMARK(BM_ReadNrrdRaw)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_ReadFileOnly(benchmark::State& state) {
  const auto& p = raw_copy();
  for (auto _ : state) benchmark::DoNotOptimize(siv::read_file(p));
  state.SetBytesProcessed(state.iterations() * 256 * 256 * 108 * 2);
}
BENCHMARK(BM_ReadFileOnly)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// Console output plus a record of each benchmark's real time, for the ratio at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) times_[r.benchmark_name()] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  double time(const std::string& name) const {
    const auto it = times_.find(name);
    return it == times_.end() ? 0 : it->second;
  }

 private:
  std::map<std::string, double> times_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const double gz = reporter.time("BM_ReadNrrdGzip/min_time:1.000"), raw = reporter.time("BM_ReadNrrdRaw/min_time:1.000"),
               file = reporter.time("BM_ReadFileOnly/min_time:1.000");
  if (gz > 0 && raw > 0) std::cout << "ratio gzip NRRD / raw NRRD: " << gz / raw << "\n";
  if (raw > 0 && file > 0) std::cout << "ratio raw NRRD / bare file read: " << raw / file << "\n";
  benchmark::Shutdown();
  return 0;
}
