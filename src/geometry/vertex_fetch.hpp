// Vertex fetch: reads a vertex's attributes from its buffers and converts them
// to vec4 (input assembly, the first stage of the geometry pipeline).
#pragma once

#include <array>
#include <cstdint>
#include <cstring>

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

  // fetch for N vertices at once, lane i = vertices[i]; lanes from `count` on
  // repeat the last vertex (their results are not used).
  template <int N>
  void fetchLanes(const uint32_t* vertices, int count, uint32_t instanceIndex, uint32_t firstInstance,
                  VertexInput<Float<N>>& out) const {
    for (auto& a : out.attributes) a = Vec4<Float<N>>(0.0f, 0.0f, 0.0f, 1.0f);
    for (int k = 0; k < attributeCount_; ++k) {
      const Attribute& a = attributes_[k];
      Vec4<Float<N>>& dst = out.attributes[a.location];
      // Float1..Float4, the common case, as decodeAttribute reads them (the
      // same bits) without its per-component switch.
      const int floats = a.format <= VertexFormat::Float4 ? int(a.format) - int(VertexFormat::Float1) + 1 : 0;
      for (int i = 0; i < N; ++i) {
        const uint32_t vertex = vertices[i < count ? i : count - 1];
        const uint64_t element = a.rate == VertexRate::PerVertex
                                     ? vertex
                                     : uint64_t(firstInstance) + (instanceIndex - firstInstance) / a.divisor;
        const std::byte* p = a.base + element * a.stride + a.offset;
        Vec4f v(0.0f, 0.0f, 0.0f, 1.0f);
        if (floats) {
          float c[4] = {0.0f, 0.0f, 0.0f, 1.0f};
          std::memcpy(c, p, sizeof(float) * size_t(floats));
          v = {c[0], c[1], c[2], c[3]};
        } else {
          v = decodeAttribute(a.format, p);
        }
        dst.x.set(i, v.x);
        dst.y.set(i, v.y);
        dst.z.set(i, v.z);
        dst.w.set(i, v.w);
      }
    }
    for (int i = 0; i < N; ++i) out.vertexIndex.v[i] = int32_t(vertices[i < count ? i : count - 1]);
    out.instanceIndex = Int<N>(int32_t(instanceIndex));
  }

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
