// Micro-benchmarks of the tiled back end's binning.
//
// Binning is not reachable as a function: it is part of the set-up in renderer.cpp (each part of the
// parallel front end appends each triangle it sets up to the list of every 64x64 tile its bounds touch,
// DrawContext::binTriangle; the tiles are rendered afterwards, DrawContext::renderPending). So it is
// measured through the public Renderer, on the fast path, with as little around it
// as the pipeline allows: vertices that are already clip positions (a pass-through vertex shader, no
// varyings), a depth-only target cleared to 0 with the Less test, so that every binned triangle is
// rejected by hierarchical Z before any fragment is interpolated, and a fragment shader that writes
// nothing. BM_Binning_FrontEndOnly culls every triangle in setup (after its area), before binning; the
// difference between the two is the rest of setup, binning and the hierarchical-Z rejection in the tiles.
#include <array>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include <tessera/pipeline/renderer.hpp>

#include "bench/stage_fixtures.hpp"
#include "setup/triangle_setup.hpp"

namespace tessera::bench {
namespace {

constexpr int kTriangles = 16384;  // one window of the parallel set-up (kSetupWindow)
constexpr int kWidth = 1024, kHeight = 1024;

class BinningFixture {
 public:
  // Triangles with vertices within `size` pixels of centres uniform over the target, at depth 0.5.
  BinningFixture(float size, int threads, CullMode cull) : renderer_(threads), depth_(kWidth, kHeight) {
    Rng rng(5);
    const std::vector<BenchTriangle> triangles = randomTriangles(
        rng, kTriangles, size, size, size, float(kWidth) - size, float(kHeight) - size, kWidth, kHeight, 0);
    std::vector<std::array<float, 4>> positions;
    const setup::TriangleSetupContext ctx = setupContext(kWidth, kHeight, 0);
    for (const BenchTriangle& t : triangles) {
      for (const BenchVertex& v : t.v) positions.push_back({v.f[0], v.f[1], v.f[2], v.f[3]});
      // The bins the renderer appends this triangle to: the tiles its bounds touch.
      setup::TriangleSetup s;
      const std::array<const float*, 3> v = t.pointers();
      if (setup::setupTriangle(ctx, v.data(), s) != setup::SetupResult::Ok) continue;
      binEntries_ += int64_t((s.bounds.x1 - 1) / kTileSize - s.bounds.x0 / kTileSize + 1) *
                     int64_t((s.bounds.y1 - 1) / kTileSize - s.bounds.y0 / kTileSize + 1);
    }
    vertices_ = Buffer::from(positions);
    inputs_.bindings = {VertexBinding{sizeof(float) * 4}};
    inputs_.buffers = {&vertices_};
    inputs_.attributes = {VertexAttribute{0, 0, VertexFormat::Float4, 0}};
    depth_.clear(0.0f);
    framebuffer_.depthStencil = &depth_;
    state_.raster.cullMode = cull;
    state_.depth.testEnable = true;
    state_.depth.compare = CompareOp::Less;
    renderer_.setPath(RenderPath::Fast);
    args_.count = uint32_t(positions.size());
  }

  void run(benchmark::State& state) {
    for (auto _ : state) {
      renderer_.draw(framebuffer_, state_, inputs_, nullShaders(), args_);
      benchmark::ClobberMemory();
    }
    const PipelineStats& s = renderer_.stats();
    const double iterations = double(state.iterations());
    state.SetItemsProcessed(int64_t(state.iterations()) * kTriangles);
    state.counters["binned"] = double(s.primitivesRasterized) / iterations;
    state.counters["binEntries"] =
        state_.raster.cullMode == CullMode::FrontAndBack ? 0.0 : double(binEntries_);
    state.counters["blocksRejected"] = double(s.blocksRejectedHiZ) / iterations;
    benchmark::DoNotOptimize(s.depthFailed);
  }

 private:
  Renderer renderer_;
  DepthStencilTarget depth_;
  Buffer vertices_;
  VertexInputs inputs_;
  Framebuffer framebuffer_;
  PipelineState state_;
  DrawArgs args_;
  int64_t binEntries_ = 0;
};

// Arguments: triangle size (vertices within this many pixels of the centre: at 4 most triangles touch
// one tile, at 16 more touch two or four, and have more blocks to reject), threads (1: the calling thread
// only; 2: the parallel front end and tiles, binning still on the calling thread; timed in real time).
// Items: triangles. Counters per frame: triangles binned, bin entries (tile, triangle pairs) and 8x8
// blocks rejected by hierarchical Z (the back end's remaining work, which grows with the size).
void BM_Binning_HiZRejected(benchmark::State& state) {
  BinningFixture fixture(float(state.range(0)), int(state.range(1)), CullMode::None);
  fixture.run(state);
}
BENCHMARK(BM_Binning_HiZRejected)
    ->ArgNames({"size", "threads"})
    ->Args({4, 1})
    ->Args({16, 1})
    ->Args({4, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The same draw with every triangle culled in setup: vertex fetch and shading, assembly, clip codes and
// setup up to the area, none of binning. Same arguments.
void BM_Binning_FrontEndOnly(benchmark::State& state) {
  BinningFixture fixture(float(state.range(0)), int(state.range(1)), CullMode::FrontAndBack);
  fixture.run(state);
}
BENCHMARK(BM_Binning_FrontEndOnly)
    ->ArgNames({"size", "threads"})
    ->Args({4, 1})
    ->Args({16, 1})
    ->Args({4, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tessera::bench
