// The renderer: runs draws through the whole pipeline.
//
//   vertex fetch -> vertex shader -> primitive assembly -> clipping (outcodes,
//   guard band, Sutherland-Hodgman) -> perspective divide and viewport ->
//   triangle setup (fixed point, culling) -> rasterization in 2x2 quads ->
//   early or late depth/stencil -> fragment shader -> blending -> targets.
//
// Vertex processing, clipping and setup run on the calling thread, one
// primitive at a time in submission order. Rasterization and per-fragment
// work run either on that thread too (one thread: the reference path), or,
// for triangles with more threads, on screen tiles in parallel: each tile
// takes the draw's triangles in submission order and no two threads touch a
// pixel, so the image is the same bits at every thread count.
#pragma once

#include <cstdint>
#include <memory>

#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/shader.hpp>
#include <tessera/pipeline/state.hpp>
#include <tessera/pipeline/stats.hpp>

namespace tessera {

struct DrawArgs {
  uint32_t count = 0;      // vertices (non-indexed) or indices (indexed)
  uint32_t first = 0;      // first vertex, or first index
  bool indexed = false;    // read VertexInputs::indexBuffer
  int32_t baseVertex = 0;  // added to each index
  uint32_t instanceCount = 1;
  uint32_t firstInstance = 0;
};

namespace pipeline {
class ThreadPool;
}

class Renderer {
 public:
  // `threads` <= 0: the environment variable TESSERA_THREADS when set, else
  // the machine's hardware threads. 1 renders on the calling thread only.
  explicit Renderer(int threads = 0);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int threadCount() const;
  // Changes the thread count (same rule as the constructor); not during a draw.
  void setThreadCount(int threads);

  // Draws `args` with `state` and `shaders` into `target`. Validates every
  // input first (buffer ranges, attribute layouts, target sizes, enum values,
  // viewport) and throws tessera::Error naming the problem before touching a
  // pixel.
  void draw(const Framebuffer& target, const PipelineState& state, const VertexInputs& inputs,
            const ShaderSet& shaders, const DrawArgs& args);

  const PipelineStats& stats() const { return stats_; }
  void resetStats() { stats_ = {}; }

 private:
  PipelineStats stats_;
  std::unique_ptr<pipeline::ThreadPool> pool_;
};

// The thread count a Renderer(0) uses: TESSERA_THREADS, else the hardware's.
int defaultThreadCount();

}  // namespace tessera
