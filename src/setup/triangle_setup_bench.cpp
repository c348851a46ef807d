// Micro-benchmark of triangle setup (setupTriangle: divide, viewport, snapping, culling, edges, bounds,
// polygon offset) on 4096 fixed random small triangles over a 1024x1024 target.
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/stage_fixtures.hpp"
#include "setup/triangle_setup.hpp"

namespace tessera::bench {
namespace {

constexpr int kTriangles = 4096;
constexpr int kTarget = 1024;

// Arguments: varyings per vertex (copied into the setup), back-face culling (0 or 1: about half the
// triangles are then culled after the area), polygon offset (0 or 1). The vertices have clip w in
// [1, 4), so the divide is a real one. Items: triangles set up (culled ones included).
void BM_SetupTriangle(benchmark::State& state) {
  const int varyings = int(state.range(0));
  setup::TriangleSetupContext ctx = setupContext(kTarget, kTarget, varyings);
  if (state.range(1)) ctx.cullMode = CullMode::Back;
  if (state.range(2)) {
    ctx.biasConstant = 1.0f;
    ctx.biasSlope = 1.0f;
  }
  Rng rng(3);
  const std::vector<BenchTriangle> triangles =
      randomTriangles(rng, kTriangles, 8.0f, 16.0f, 16.0f, float(kTarget - 16), float(kTarget - 16), kTarget,
                      kTarget, varyings, 0.5f, 4.0f);
  std::vector<std::array<const float*, 3>> vertices;
  for (const BenchTriangle& t : triangles) vertices.push_back(t.pointers());
  // One output per triangle, as the renderer sets up a batch in place.
  std::vector<setup::TriangleSetup> out(vertices.size());

  int64_t accepted = 0;
  for (auto _ : state) {
    for (size_t i = 0; i < vertices.size(); ++i) {
      const setup::SetupResult r = setup::setupTriangle(ctx, vertices[i].data(), out[i]);
      accepted += r == setup::SetupResult::Ok;
      benchmark::DoNotOptimize(r);
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(vertices.size()));
  state.counters["accepted"] =
      benchmark::Counter(double(accepted) / (double(state.iterations()) * double(vertices.size())));
}
BENCHMARK(BM_SetupTriangle)
    ->ArgNames({"varyings", "cull", "bias"})
    ->Args({0, 0, 0})
    ->Args({4, 0, 0})
    ->Args({16, 0, 0})
    ->Args({4, 1, 0})
    ->Args({4, 0, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tessera::bench
