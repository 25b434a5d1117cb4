// Region growing on the sample CT (thesis 4.2.1): SIV's grow_region against a plain queue BFS (the thesis's
// pseudocode, written here) and, when ITK was found at configure time, ITK's ConnectedThresholdImageFilter,
// on three large regions: the air around the head, the brain and the whole skull. Before timing, every
// method's mask is checked voxel for voxel against SIV's. Two streaming passes over the volume are the
// floors. Prints the ratios measured in this run at the end (machines here are shared and noisy, so only
// ratios within one run mean much). Run: build/bench/siv_grow_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "io/volume_io.h"
#include "segment/region_grow.h"

#if defined(SIV_HAVE_ITK)
#include <itkConnectedThresholdImageFilter.h>
#include <itkImage.h>
#endif

namespace {

// The three regions: the seeds and tests chosen for the sample CT (see tests/segment/region_grow_test.cpp).
struct Case {
  const char* name;
  siv::GrowParams params;
};
const std::vector<Case>& cases() {
  static const std::vector<Case> c = [] {
    std::vector<Case> v(3);
    v[0].name = "air";
    v[0].params.seed = {0, 0, 0};
    v[0].params.tolerance = 200;
    v[1].name = "brain";
    v[1].params.seed = {150, 100, 54};
    v[1].params.tolerance = 8;
    v[2].name = "skull";
    v[2].params.seed = {64, 128, 54};
    v[2].params.range = std::pair{300.0, 3000.0};
    return v;
  }();
  return c;
}

const siv::Volume& ct() {
  static const siv::Volume v = siv::read_volume(SIV_SAMPLE_CT);
  return v;
}
const siv::Array3<std::int16_t>& ct_voxels() {
  return std::get<siv::Array3<std::int16_t>>(ct().voxels);
}

// The acceptance interval of a case in int16 (the sample CT's type): [ceil(lo), floor(hi)].
std::pair<std::int16_t, std::int16_t> int16_interval(const siv::GrowParams& p) {
  const double s = ct().value(p.seed.x, p.seed.y, p.seed.z);
  const double lo = p.range ? p.range->first : s - p.tolerance;
  const double hi = p.range ? p.range->second : s + p.tolerance;
  return {static_cast<std::int16_t>(std::max(std::ceil(lo), -32768.0)),
          static_cast<std::int16_t>(std::min(std::floor(hi), 32767.0))};
}

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "region_grow_bench: %s\n", message.c_str());
  std::exit(1);
}

// The straightforward flood: a FIFO of voxel indices in a std::vector, a visited byte per voxel, the six face
// neighbours tested one by one. Buffers are reused between calls (visited is cleared in full each time).
struct QueueBfs {
  std::vector<std::uint8_t> visited;
  struct Voxel {
    std::int32_t x, y, z;
  };
  std::vector<Voxel> queue;

  std::int64_t grow(const siv::Array3<std::int16_t>& v, siv::Index3 seed, std::int16_t lo, std::int16_t hi) {
    const siv::Size3 n = v.size();
    visited.assign(static_cast<std::size_t>(n.count()), 0);
    queue.clear();
    const std::int16_t* data = v.data().data();
    const auto index = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      return x + n.x * (y + n.y * z);
    };
    const auto try_add = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      const std::int64_t i = index(x, y, z);
      if (visited[static_cast<std::size_t>(i)] || data[i] < lo || data[i] > hi) return;
      visited[static_cast<std::size_t>(i)] = 1;
      queue.push_back(
          {static_cast<std::int32_t>(x), static_cast<std::int32_t>(y), static_cast<std::int32_t>(z)});
    };
    try_add(seed.x, seed.y, seed.z);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const Voxel p = queue[head];
      if (p.x > 0) try_add(p.x - 1, p.y, p.z);
      if (p.x + 1 < n.x) try_add(p.x + 1, p.y, p.z);
      if (p.y > 0) try_add(p.x, p.y - 1, p.z);
      if (p.y + 1 < n.y) try_add(p.x, p.y + 1, p.z);
      if (p.z > 0) try_add(p.x, p.y, p.z - 1);
      if (p.z + 1 < n.z) try_add(p.x, p.y, p.z + 1);
    }
    return static_cast<std::int64_t>(queue.size());
  }
};

#if defined(SIV_HAVE_ITK)
using ItkImage = itk::Image<std::int16_t, 3>;
using ItkMask = itk::Image<std::uint8_t, 3>;
using ItkFilter = itk::ConnectedThresholdImageFilter<ItkImage, ItkMask>;

ItkImage::Pointer itk_ct() {
  static const ItkImage::Pointer image = [] {
    const siv::Size3 n = ct().size();
    ItkImage::Pointer im = ItkImage::New();
    ItkImage::SizeType size;
    size[0] = static_cast<itk::SizeValueType>(n.x);
    size[1] = static_cast<itk::SizeValueType>(n.y);
    size[2] = static_cast<itk::SizeValueType>(n.z);
    im->SetRegions(ItkImage::RegionType(size));
    im->Allocate();
    std::copy(ct_voxels().data().begin(), ct_voxels().data().end(), im->GetBufferPointer());
    return im;
  }();
  return image;
}

// A filter set up for one case: face connectivity (ITK's default, SIV's Face6), bounds inclusive.
ItkFilter::Pointer itk_filter(const Case& c) {
  ItkFilter::Pointer f = ItkFilter::New();
  f->SetInput(itk_ct());
  const auto [lo, hi] = int16_interval(c.params);
  f->SetLower(lo);
  f->SetUpper(hi);
  f->SetReplaceValue(1);
  f->SetConnectivity(ItkFilter::FaceConnectivity);
  ItkImage::IndexType seed;
  seed[0] = c.params.seed.x;
  seed[1] = c.params.seed.y;
  seed[2] = c.params.seed.z;
  f->SetSeed(seed);
  return f;
}
#endif

// Every method's mask must equal SIV's, voxel for voxel; aborts otherwise. Returns the largest region's case.
std::size_t check_identical() {
  std::size_t largest = 0;
  std::int64_t largest_count = -1;
  for (std::size_t i = 0; i < cases().size(); ++i) {
    const Case& c = cases()[i];
    // The first grow of a region, with fresh buffers whose pages are faulted in (the first in the process
    // pays most: later allocations get back pages freed before)
    const siv::Volume& volume = ct();
    const auto start = std::chrono::steady_clock::now();
    const siv::Region r = siv::grow_region(volume, c.params);
    const double first_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const auto [lo, hi] = int16_interval(c.params);
    QueueBfs bfs;
    const std::int64_t count = bfs.grow(ct_voxels(), c.params.seed, lo, hi);
    const auto mask = r.mask.data();
    if (count != r.voxel_count || !std::equal(mask.begin(), mask.end(), bfs.visited.begin()))
      fail(std::string(c.name) + ": the queue BFS and SIV disagree (" + std::to_string(count) + " against " +
           std::to_string(r.voxel_count) + " voxels)");
#if defined(SIV_HAVE_ITK)
    ItkFilter::Pointer f = itk_filter(c);
    f->Update();
    const std::uint8_t* itk_mask = f->GetOutput()->GetBufferPointer();
    if (!std::equal(mask.begin(), mask.end(), itk_mask))
      fail(std::string(c.name) + ": ITK's ConnectedThresholdImageFilter and SIV disagree");
#endif
    if (r.voxel_count > largest_count) {
      largest = i;
      largest_count = r.voxel_count;
    }
    std::printf("%-6s %s: %s, first grow %.1f ms; identical masks (SIV, queue BFS%s)\n", c.name,
                siv::to_string(c.params).c_str(), siv::grow_summary(r, ct().unit).c_str(), first_ms,
#if defined(SIV_HAVE_ITK)
                ", ITK"
#else
                ""
#endif
    );
  }
  return largest;
}

void BM_SivGrow(benchmark::State& state, const Case& c) {
  siv::Region region;
  siv::GrowWorkspace workspace;
  siv::grow_region(ct(), c.params, region, workspace);  // allocate and fault in the buffers once
  for (auto _ : state) {
    siv::grow_region(ct(), c.params, region, workspace);
    benchmark::DoNotOptimize(region.voxel_count);
  }
  state.counters["voxels"] = static_cast<double>(region.voxel_count);
}

void BM_QueueBfs(benchmark::State& state, const Case& c) {
  const auto [lo, hi] = int16_interval(c.params);
  QueueBfs bfs;
  bfs.grow(ct_voxels(), c.params.seed, lo, hi);
  for (auto _ : state) benchmark::DoNotOptimize(bfs.grow(ct_voxels(), c.params.seed, lo, hi));
}

#if defined(SIV_HAVE_ITK)
void BM_Itk(benchmark::State& state, const Case& c) {
  ItkFilter::Pointer f = itk_filter(c);
  f->Update();
  for (auto _ : state) {
    f->Modified();
    f->Update();
    benchmark::DoNotOptimize(f->GetOutput()->GetBufferPointer());
  }
}
#endif

// The floors, one streaming pass over the int16 volume each: counting the voxels in the air's range (the
// plain loop, as the compiler vectorises it), and just reading every byte (a sum of 64-bit words), which is
// what the memory system allows.
void BM_FloorCount(benchmark::State& state) {
  const auto [lo, hi] = int16_interval(cases()[0].params);
  const auto data = ct_voxels().data();
  for (auto _ : state) {
    std::int64_t count = 0;
    for (const std::int16_t v : data) count += (v >= lo) & (v <= hi);
    benchmark::DoNotOptimize(count);
  }
}
void BM_FloorRead(benchmark::State& state) {
  const auto data = ct_voxels().data();
  const std::size_t words = data.size_bytes() / sizeof(std::uint64_t);
  for (auto _ : state) {
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < words; ++i) {
      std::uint64_t w;
      std::memcpy(&w, reinterpret_cast<const char*>(data.data()) + 8 * i, 8);
      sum += w;
    }
    benchmark::DoNotOptimize(sum);
  }
}

// Console output plus a record of each benchmark's real and CPU time per iteration (ms), for the ratios.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Iteration && !r.error_occurred)
        times_[r.benchmark_name()] = {r.GetAdjustedRealTime(), r.GetAdjustedCPUTime()};
    ConsoleReporter::ReportRuns(runs);
  }
  // a / b in real time and in CPU time, as "12.3 (CPU 11.9)", or "n/a" if either was not run.
  std::string ratio(const std::string& a, const std::string& b) const {
    const auto ia = times_.find(a), ib = times_.find(b);
    char buf[64];
    if (ia == times_.end() || ib == times_.end() || ib->second.first <= 0 || ib->second.second <= 0)
      std::snprintf(buf, sizeof buf, "%18s", "n/a");
    else
      std::snprintf(buf, sizeof buf, "%6.2f (CPU %6.2f)", ia->second.first / ib->second.first,
                    ia->second.second / ib->second.second);
    return buf;
  }

 private:
  std::map<std::string, std::pair<double, double>> times_;
};

}  // namespace

int main(int argc, char** argv) {
  const std::size_t largest = check_identical();
  for (const Case& c : cases()) {
    const std::string n = c.name;
    benchmark::RegisterBenchmark(("siv_grow/" + n).c_str(), BM_SivGrow, c)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("queue_bfs/" + n).c_str(), BM_QueueBfs, c)->Unit(benchmark::kMillisecond);
#if defined(SIV_HAVE_ITK)
    benchmark::RegisterBenchmark(("itk/" + n).c_str(), BM_Itk, c)->Unit(benchmark::kMillisecond);
#endif
  }
  const Case& big = cases()[largest];
  benchmark::RegisterBenchmark("floor_count", BM_FloorCount)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("floor_read", BM_FloorRead)->Unit(benchmark::kMillisecond);

  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  // The ratios measured in this run (real time; CPU time in brackets, which leaves out time the process
  // waited for a core on a busy machine)
  std::printf("\nratios measured in this run, real time (CPU time):\n");
  std::printf("  %-6s  %-20s  %-20s\n", "region", "queue_bfs/siv_grow", "itk/siv_grow");
  for (const Case& c : cases()) {
    const std::string n = c.name;
    std::printf("  %-6s  %-20s  %-20s\n", c.name, reporter.ratio("queue_bfs/" + n, "siv_grow/" + n).c_str(),
                reporter.ratio("itk/" + n, "siv_grow/" + n).c_str());
  }
  const std::string b = std::string("siv_grow/") + big.name;
  std::printf("  largest region (%s) over the floors: %s floor_count, %s floor_read\n", big.name,
              reporter.ratio(b, "floor_count").c_str(), reporter.ratio(b, "floor_read").c_str());
  return 0;
}
