// Micro-benchmarks of the fast path's per-fragment depth test (FragmentBackend::shadeQuad at 4 lanes,
// shadeSpan<8> and shadeSpan<16>: encode, compare against the stored words, write the passing ones) and
// of hierarchical Z's block bounds (TileDepthBounds, rejectsBlock). The fragment shader writes nothing
// and no colour is stored, so what is measured is the depth test and the back end's fixed cost per quad
// or span. Each iteration tests every pixel of a 64x64 tile (a D32_Float target) once, fully covered.
#include <cstdint>

#include <benchmark/benchmark.h>

#include "bench/stage_fixtures.hpp"
#include "output/fragment_backend.hpp"
#include "output/hierarchical_z.hpp"

namespace tessera::bench {
namespace {

constexpr int kSize = kTileSize;

// Window depths of one quad or span: 0.5 plus a small per-lane ramp, so that lanes write different words.
template <int N> Float<N> laneDepths() {
  Float<N> z;
  for (int i = 0; i < N; ++i) z.set(i, 0.5f + float(i) * 0x1p-12f);
  return z;
}

// Runs every pixel of the tile through the back end once per iteration, `lanes` at a time. Items:
// fragments.
template <int N> void testTile(benchmark::State& state, BackendFixture& fixture) {
  output::FragmentBackend& backend = fixture.backend();
  FragmentInput<Float<N>> in{};
  const Float<N> z = laneDepths<N>();
  constexpr uint32_t kFull = uint32_t((uint64_t(1) << N) - 1);
  constexpr int kStepX = N / 2;  // N / 4 quads of 2 pixels
  for (auto _ : state) {
    for (int qy = 0; qy < kSize; qy += 2) {
      for (int qx = 0; qx < kSize; qx += kStepX) {
        if constexpr (N == 4) {
          backend.shadeQuad(qx, qy, kFull, in, z);
        } else {
          backend.shadeSpan<N>(qx, qy, kFull, in, z);
        }
      }
    }
    benchmark::DoNotOptimize(fixture.stats());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kSize * kSize);
  const PipelineStats& s = fixture.stats();
  state.counters["passed"] = double(s.fragmentsShaded) / double(s.fragmentsShaded + s.depthFailed);
}

void runAtWidth(benchmark::State& state, BackendFixture& fixture) {
  switch (state.range(0)) {
    case 4: testTile<4>(state, fixture); break;
    case 8: testTile<8>(state, fixture); break;
    case 16: testTile<16>(state, fixture); break;
    default: state.SkipWithError("lane width must be 4, 8 or 16");
  }
}

// Every fragment passes and is written: LessOrEqual against a buffer cleared to 1 (after the first
// iteration, against the same depths it wrote). Argument: lane width.
void BM_DepthTest_AllPass(benchmark::State& state) {
  BackendFixture fixture(kSize, kSize, true, CompareOp::LessOrEqual, 1.0f);
  runAtWidth(state, fixture);
}
BENCHMARK(BM_DepthTest_AllPass)->ArgName("lanes")->Arg(4)->Arg(8)->Arg(16);

// Every fragment fails: Less against a buffer cleared to 0, so the shader never runs. Argument: lane
// width.
void BM_DepthTest_AllFail(benchmark::State& state) {
  BackendFixture fixture(kSize, kSize, true, CompareOp::Less, 0.0f);
  runAtWidth(state, fixture);
}
BENCHMARK(BM_DepthTest_AllFail)->ArgName("lanes")->Arg(4)->Arg(8)->Arg(16);

// The baseline of the two above: the same back end without a depth target (fragment coordinates, the
// depth clamp, the shader call and the counters). Argument: lane width.
void BM_DepthTest_Off(benchmark::State& state) {
  BackendFixture fixture(kSize, kSize, false);
  runAtWidth(state, fixture);
}
BENCHMARK(BM_DepthTest_Off)->ArgName("lanes")->Arg(4)->Arg(8)->Arg(16);

// Hierarchical Z's block test: a triangle with depths in [0.8, 0.9] against each of the tile's 64
// blocks, whose stored depths are random in [0.25, 0.75), with Less: every block is rejected. Argument:
// cold (1: the bounds are reset every iteration, so each block's 64 depth words are scanned again, as at
// the start of a batch; 0: the bounds are known). Items: blocks.
void BM_HiZ_RejectBlocks(benchmark::State& state) {
  DepthStencilTarget depth(kSize, kSize, DepthFormat::D32_Float);
  Rng rng(11);
  for (int y = 0; y < kSize; ++y) {
    uint32_t* row = depth.depthRow(y);
    for (int x = 0; x < kSize; ++x) row[x] = depth.encodeDepth(rng.uniform(0.25f, 0.75f));
  }
  const uint32_t lo = depth.encodeDepth(0.8f), hi = depth.encodeDepth(0.9f);
  const bool cold = state.range(0) != 0;
  output::TileDepthBounds hiz;
  hiz.reset(&depth, 0, 0);
  int64_t rejected = 0;
  for (auto _ : state) {
    if (cold) hiz.reset(&depth, 0, 0);
    for (int by = 0; by < output::kTileBlocks; ++by) {
      for (int bx = 0; bx < output::kTileBlocks; ++bx) {
        rejected += output::rejectsBlock(CompareOp::Less, lo, hi, hiz.get(bx, by));
      }
    }
    benchmark::DoNotOptimize(rejected);
    benchmark::DoNotOptimize(hiz);  // so that the known bounds are read again every iteration
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * output::kTileBlocks * output::kTileBlocks);
  state.counters["rejected"] = double(rejected) / (double(state.iterations()) * 64.0);
}
BENCHMARK(BM_HiZ_RejectBlocks)->ArgName("cold")->Arg(0)->Arg(1);

}  // namespace
}  // namespace tessera::bench
