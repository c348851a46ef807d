// Vertex fetch: reads a vertex's attributes from its buffers and converts them
// to vec4 (input assembly, the first stage of the geometry pipeline).
#pragma once

#include <array>
#include <cstdint>

#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/shader.hpp>

namespace tessera::geometry {

// The attribute at `p` as a vec4; missing components are (0, 0, 0, 1).
Vec4f decodeAttribute(VertexFormat format, const std::byte* p);

class VertexFetcher {
 public:
  // `inputs` must have been validated (validate.hpp): every read is in bounds.
  explicit VertexFetcher(const VertexInputs& inputs);

  // instanceIndex counts from firstInstance (Vulkan's InstanceIndex). A
  // per-instance attribute reads element firstInstance + (instanceIndex -
  // firstInstance) / divisor, as Vulkan and OpenGL's base instance specify.
  void fetch(uint32_t vertexIndex, uint32_t instanceIndex, uint32_t firstInstance,
             VertexInput<VertexLanes>& out) const;

 private:
  struct Attribute {
    VertexFormat format;
    uint32_t location;
    uint32_t offset;
    uint32_t stride;
    VertexRate rate;
    uint32_t divisor;
    const std::byte* base;
  };
  std::array<Attribute, kMaxVertexAttributes> attributes_{};
  int attributeCount_ = 0;
};

}  // namespace tessera::geometry
