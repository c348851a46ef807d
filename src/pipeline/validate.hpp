// Validation of a draw before any of it runs: every buffer read in bounds,
// every enum in range, targets that agree. Throws tessera::Error naming the
// field, the value and the limit.
#pragma once

#include <cstdint>
#include <cstring>

#include <tessera/pipeline/renderer.hpp>

namespace tessera::pipeline {

struct DrawExtent {
  uint32_t minVertex = 0, maxVertex = 0;  // vertex indices read (after baseVertex), when any
  bool anyVertex = false;
  int width = 0, height = 0;  // of the framebuffer
};

class ThreadPool;

// `pool`, where given, shares the pass over a long index list (the least and greatest index).
DrawExtent validateDraw(const Framebuffer& fb, const PipelineState& state, const VertexInputs& inputs,
                        const ShaderSet& shaders, const DrawArgs& args, ThreadPool* pool = nullptr);

// The index at position i of an indexed draw (the buffer was validated).
// Inline: the front end reads every index twice (marking, then assembly).
inline uint32_t readIndex(const VertexInputs& in, uint64_t i) {
  const std::byte* p = in.indexBuffer->bytes().data() + in.indexOffset;
  switch (in.indexType) {
    case IndexType::UInt8: return uint32_t(uint8_t(p[i]));
    case IndexType::UInt16: {
      uint16_t v;
      std::memcpy(&v, p + 2 * i, 2);
      return v;
    }
    case IndexType::UInt32: {
      uint32_t v;
      std::memcpy(&v, p + 4 * i, 4);
      return v;
    }
  }
  return 0;
}
uint32_t restartIndex(IndexType type);

}  // namespace tessera::pipeline
