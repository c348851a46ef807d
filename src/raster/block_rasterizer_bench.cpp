// Micro-benchmarks of the fast rasterizer (rasterizeTriangleBlocks: one 64x64 tile -> 8x8 blocks ->
// quads or spans, with interpolation of 4 smooth varyings) against a back end whose fragment shader
// writes nothing, so that the time is the rasterizer's and interpolation's, plus the back end's fixed
// cost per quad or span. Inputs are set up once; every iteration rasterizes the same triangles into the
// same tile, as the tiled back end does with one tile's bin.
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/stage_fixtures.hpp"
#include "output/hierarchical_z.hpp"
#include "raster/rasterizer.hpp"
#include "setup/triangle_setup.hpp"

namespace tessera::bench {
namespace {

constexpr int kVaryings = 4;
constexpr setup::PixelRect kTile{0, 0, kTileSize, kTileSize};

std::vector<setup::TriangleSetup> setUpAll(const std::vector<BenchTriangle>& triangles) {
  const setup::TriangleSetupContext ctx = setupContext(kTileSize, kTileSize, kVaryings);
  std::vector<setup::TriangleSetup> out;
  for (const BenchTriangle& t : triangles) {
    setup::TriangleSetup s;
    const std::array<const float*, 3> v = t.pointers();
    if (setup::setupTriangle(ctx, v.data(), s) == setup::SetupResult::Ok) out.push_back(s);
  }
  return out;
}

BenchTriangle imageTriangle(float x0, float y0, float x1, float y1, float x2, float y2) {
  BenchTriangle t;
  t.v[0] = vertexAt(x0, y0, 0.5f, 1.0f, kTileSize, kTileSize, kVaryings);
  t.v[1] = vertexAt(x1, y1, 0.5f, 1.0f, kTileSize, kTileSize, kVaryings);
  t.v[2] = vertexAt(x2, y2, 0.5f, 1.0f, kTileSize, kTileSize, kVaryings);
  return t;
}

// One triangle far larger than the tile, which it covers: 64 blocks, every one wholly inside.
std::vector<setup::TriangleSetup> fullTile() {
  return setUpAll({imageTriangle(-8.0f, -8.0f, 200.0f, -8.0f, -8.0f, 200.0f)});
}

// A regular mesh of 8x8-pixel cells, two triangles each, offset by (4, 4) pixels from the block grid, so
// that edges cross every block: 162 triangles covering the tile once, each touching up to four blocks.
std::vector<setup::TriangleSetup> offsetMesh() {
  std::vector<BenchTriangle> triangles;
  for (int j = 0; j < 9; ++j) {
    for (int i = 0; i < 9; ++i) {
      const float x0 = float(8 * i - 4), y0 = float(8 * j - 4), x1 = x0 + 8.0f, y1 = y0 + 8.0f;
      triangles.push_back(imageTriangle(x0, y0, x1, y0, x1, y1));
      triangles.push_back(imageTriangle(x0, y0, x1, y1, x0, y1));
    }
  }
  return setUpAll(triangles);
}

// 4096 random triangles of a few pixels (vertices within 3 pixels of their centre) inside the tile.
std::vector<setup::TriangleSetup> smallTriangles() {
  Rng rng(7);
  return setUpAll(
      randomTriangles(rng, 4096, 3.0f, 4.0f, 4.0f, 60.0f, 60.0f, kTileSize, kTileSize, kVaryings));
}

// Rasterizes `triangles` into the tile once per iteration. `hiz` (may be null) is reset at the start of
// every iteration when `resetHiZ`, as the tiled back end resets it for every batch, else once.
void rasterizeTile(benchmark::State& state, const std::vector<setup::TriangleSetup>& triangles,
                   BackendFixture& fixture, int laneWidth, output::TileDepthBounds* hiz, bool resetHiZ) {
  const raster::InterpolationInfo info = smoothInterpolation(kVaryings);
  raster::BlockRasterScratch scratch;
  PipelineStats& stats = fixture.stats();
  if (hiz) hiz->reset(fixture.depth(), kTile.x0, kTile.y0);
  stats = {};
  for (auto _ : state) {
    if (hiz && resetHiZ) hiz->reset(fixture.depth(), kTile.x0, kTile.y0);
    for (const setup::TriangleSetup& t : triangles) {
      raster::rasterizeTriangleBlocks(t, info, kTile, fixture.backend(), hiz, laneWidth, scratch, stats);
    }
    benchmark::DoNotOptimize(stats);
    benchmark::ClobberMemory();
  }
  const double iterations = double(state.iterations());
  state.counters["blocks"] = double(stats.blocksRasterized) / iterations;
  state.counters["fragments/s"] =
      benchmark::Counter(double(stats.fragmentsShaded), benchmark::Counter::kIsRate);
}

// Argument: lane width (4: quad by quad; 8, 16: spans). Items: blocks rasterized (64 per iteration).
void BM_BlockRaster_FullTile(benchmark::State& state) {
  BackendFixture fixture(kTileSize, kTileSize, false);
  rasterizeTile(state, fullTile(), fixture, int(state.range(0)), nullptr, false);
  state.SetItemsProcessed(int64_t(fixture.stats().blocksRasterized));
}
BENCHMARK(BM_BlockRaster_FullTile)->ArgName("lanes")->Arg(4)->Arg(8)->Arg(16);

// Argument: lane width. Items: blocks rasterized, every one crossed by edges (about 4 per triangle).
void BM_BlockRaster_EdgeBlocks(benchmark::State& state) {
  BackendFixture fixture(kTileSize, kTileSize, false);
  rasterizeTile(state, offsetMesh(), fixture, int(state.range(0)), nullptr, false);
  state.SetItemsProcessed(int64_t(fixture.stats().blocksRasterized));
}
BENCHMARK(BM_BlockRaster_EdgeBlocks)->ArgName("lanes")->Arg(4)->Arg(8)->Arg(16);

// The per-triangle cost on a dense mesh. Argument: lane width. Items: triangles.
void BM_BlockRaster_SmallTriangles(benchmark::State& state) {
  BackendFixture fixture(kTileSize, kTileSize, false);
  const std::vector<setup::TriangleSetup> triangles = smallTriangles();
  rasterizeTile(state, triangles, fixture, int(state.range(0)), nullptr, false);
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(triangles.size()));
}
BENCHMARK(BM_BlockRaster_SmallTriangles)
    ->ArgName("lanes")
    ->Arg(4)
    ->Arg(8)
    ->Arg(16)
    ->Unit(benchmark::kMicrosecond);

// The edge-crossing mesh with the depth test on (LessOrEqual; after the first iteration every fragment
// passes at the depth it already wrote) and hierarchical Z kept up to date by the writes, bounds reset
// every iteration: the cost that hierarchical Z adds where it rejects nothing. Argument: lane width.
// Items: blocks rasterized.
void BM_BlockRaster_DepthPassHiZ(benchmark::State& state) {
  BackendFixture fixture(kTileSize, kTileSize, true, CompareOp::LessOrEqual, 1.0f);
  output::TileDepthBounds hiz;
  rasterizeTile(state, offsetMesh(), fixture, int(state.range(0)), &hiz, true);
  state.SetItemsProcessed(int64_t(fixture.stats().blocksRasterized));
}
BENCHMARK(BM_BlockRaster_DepthPassHiZ)->ArgName("lanes")->Arg(4)->Arg(8)->Arg(16);

// Hierarchical Z rejecting everything: the depth buffer holds 0, the triangles are at 0.5, the test is
// Less. Arguments: level (0: the full-tile triangle, rejected by the tile's bounds in one step; 1: the
// edge-crossing mesh, rejected block by block), cold (1: the bounds are reset every iteration, so every
// block's depths are scanned again; 0: reset once). Items: blocks rejected.
void BM_BlockRaster_HiZReject(benchmark::State& state) {
  BackendFixture fixture(kTileSize, kTileSize, true, CompareOp::Less, 0.0f);
  output::TileDepthBounds hiz;
  rasterizeTile(state, state.range(0) ? offsetMesh() : fullTile(), fixture, 8, &hiz, state.range(1) != 0);
  state.SetItemsProcessed(int64_t(fixture.stats().blocksRejectedHiZ));
}
BENCHMARK(BM_BlockRaster_HiZReject)
    ->ArgNames({"level", "cold"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1});

}  // namespace
}  // namespace tessera::bench
