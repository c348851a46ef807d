// Validation of a draw before any of it runs: every buffer read in bounds,
// every enum in range, targets that agree. Throws tessera::Error naming the
// field, the value and the limit.
#pragma once

#include <cstdint>

#include <tessera/pipeline/renderer.hpp>

namespace tessera::pipeline {

struct DrawExtent {
  uint32_t minVertex = 0, maxVertex = 0;  // vertex indices read (after baseVertex), when any
  bool anyVertex = false;
  int width = 0, height = 0;  // of the framebuffer
};

DrawExtent validateDraw(const Framebuffer& fb, const PipelineState& state, const VertexInputs& inputs,
                        const ShaderSet& shaders, const DrawArgs& args);

// The index at position i of an indexed draw (the buffer was validated).
uint32_t readIndex(const VertexInputs& inputs, uint64_t i);
uint32_t restartIndex(IndexType type);

}  // namespace tessera::pipeline
