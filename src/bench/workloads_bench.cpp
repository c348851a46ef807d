// Micro-benchmarks of the WORKLOADS.md frames at reduced sizes, for quick before/after comparisons of a
// change to the pipeline (`tessera bench` times the full-size frames against llvmpipe).
#include <memory>

#include <benchmark/benchmark.h>

#include "bench/workloads.hpp"

namespace tessera::bench {
namespace {

// A frame of `workload` per iteration; items are its work units (fragments or triangles).
void runFrames(benchmark::State& state, Workload& workload) {
  for (auto _ : state) {
    workload.renderFrame();
    benchmark::DoNotOptimize(workload.color().bytes().data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(workload.workPerFrame()));
  state.counters["pixels"] = double(workload.width()) * double(workload.height());
}

// Arguments: target width and height (16:9, so that W4's sphere has the shape it has at 1920x1080).
void BM_W1OverdrawOpaque(benchmark::State& state) {
  const auto workload = makeOverdrawOpaque(int(state.range(0)), int(state.range(1)));
  runFrames(state, *workload);
}
BENCHMARK(BM_W1OverdrawOpaque)->Args({320, 180})->Args({640, 360})->Unit(benchmark::kMillisecond);

void BM_W2OverdrawBlend(benchmark::State& state) {
  const auto workload = makeOverdrawBlend(int(state.range(0)), int(state.range(1)));
  runFrames(state, *workload);
}
BENCHMARK(BM_W2OverdrawBlend)->Args({320, 180})->Args({640, 360})->Unit(benchmark::kMillisecond);

// Arguments: width, height, stacks, slices. 64 x 128 is 16,384 triangles, 128 x 256 is 65,536.
void BM_W4Sphere(benchmark::State& state) {
  const auto workload =
      makeTriangles1M(int(state.range(0)), int(state.range(1)), int(state.range(2)), int(state.range(3)));
  runFrames(state, *workload);
}
BENCHMARK(BM_W4Sphere)->Args({320, 180, 64, 128})->Args({640, 360, 128, 256})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tessera::bench
