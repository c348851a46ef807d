// The renderer: runs draws through the whole pipeline.
//
//   vertex fetch -> vertex shader -> primitive assembly -> clipping (outcodes,
//   guard band, Sutherland-Hodgman) -> perspective divide and viewport ->
//   triangle setup (fixed point, culling) -> rasterization in 2x2 quads ->
//   early or late depth/stencil -> fragment shader -> blending -> targets.
//
// This is the reference path: one thread, one primitive at a time, in order.
#pragma once

#include <cstdint>

#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/shader.hpp>
#include <tessera/pipeline/state.hpp>
#include <tessera/pipeline/stats.hpp>

namespace tessera {

struct DrawArgs {
  uint32_t count = 0;          // vertices (non-indexed) or indices (indexed)
  uint32_t first = 0;          // first vertex, or first index
  bool indexed = false;        // read VertexInputs::indexBuffer
  int32_t baseVertex = 0;      // added to each index
  uint32_t instanceCount = 1;
  uint32_t firstInstance = 0;
};

class Renderer {
 public:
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
};

}  // namespace tessera
