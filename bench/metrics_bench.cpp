// Microbenchmarks for the input and metric kernels. Run: build/bench/meshwave_bench
#include <benchmark/benchmark.h>

#include <cmath>

#include "../codec/metrics/triangle_bvh.h"
#include "meshwave/io.h"
#include "meshwave/metrics.h"
#include "meshwave/procedural.h"

namespace meshwave {
namespace {

void BM_ClosestPointQuery(benchmark::State& state) {
  Animation s = MakeSphere(uint32_t(state.range(0)), uint32_t(2 * state.range(0)), 1.0, 1);
  metrics::TriangleBvh bvh(s, 0);
  size_t i = 0;
  for (auto _ : state) {
    ++i;
    Eigen::Vector3d p(1.1 * std::sin(double(i) * 0.37), 1.1 * std::cos(double(i) * 0.11), 0.9 * std::sin(double(i) * 0.05));
    benchmark::DoNotOptimize(bvh.SquaredDistance(p));
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
  state.counters["triangles"] = double(s.triangles.size());
}
BENCHMARK(BM_ClosestPointQuery)->Arg(32)->Arg(128);

void BM_FrameSurfaceDistance(benchmark::State& state) {
  Animation a = MakeWavingTorus(128, 48, 2);
  for (auto _ : state) benchmark::DoNotOptimize(FrameSurfaceDistance(a, 0, a, 1).rms());
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(a.triangles.size()));
}
BENCHMARK(BM_FrameSurfaceDistance)->Unit(benchmark::kMillisecond);

void BM_ReadPc2(benchmark::State& state) {
  const std::string path = std::string(MESHWAVE_DATA_DIR) + "/samba.pc2";
  size_t values = 0;
  for (auto _ : state) {
    Result<Animation> a = ReadAnimation(path);
    if (!a.ok()) {
      state.SkipWithError(a.status().ToString().c_str());
      return;
    }
    values = a->positions.size();
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(values * 4));
}
BENCHMARK(BM_ReadPc2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace meshwave

BENCHMARK_MAIN();
