// Vertex fetch: reads a vertex's attributes from its buffers and converts them
// to vec4 (input assembly, the first stage of the geometry pipeline).
#pragma once

#include <algorithm>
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
  // repeat the last vertex (their results are not used). The same bits as
  // fetch, lane by lane. Always inlined into the vertex-shading loop: when
  // GCC stopped inlining it there, W4 took 1.05x the time at one thread.
  template <int N>
  [[gnu::always_inline]] inline void fetchLanes(const uint32_t* vertices, int count, uint32_t instanceIndex,
                                                uint32_t firstInstance, VertexInput<Float<N>>& out) const {
    for (auto& a : out.attributes) a = Vec4<Float<N>>(0.0f, 0.0f, 0.0f, 1.0f);
    for (int k = 0; k < attributeCount_; ++k) {
      const Attribute& a = attributes_[k];
      Vec4<Float<N>>& dst = out.attributes[a.location];
      if (a.rate != VertexRate::PerVertex) {
        // One element for every lane.
        const uint64_t element = uint64_t(firstInstance) + (instanceIndex - firstInstance) / a.divisor;
        const Vec4f v = decodeAttribute(a.format, a.base + element * a.stride + a.offset);
        dst = Vec4<Float<N>>(v.x, v.y, v.z, v.w);
        continue;
      }
      // Float1..Float4, the common case, as decodeAttribute reads them (the same bits) with the
      // component count known to the compiler; the lanes are written to memory and loaded as vectors.
      switch (a.format) {
        case VertexFormat::Float1: fetchFloats<1>(a, vertices, count, dst); break;
        case VertexFormat::Float2: fetchFloats<2>(a, vertices, count, dst); break;
        case VertexFormat::Float3: fetchFloats<3>(a, vertices, count, dst); break;
        case VertexFormat::Float4: fetchFloats<4>(a, vertices, count, dst); break;
        default: {
          alignas(64) float c[4][N];
          for (int i = 0; i < N; ++i) {
            const Vec4f v = decodeAttribute(
                a.format, a.base + uint64_t(vertexAt(vertices, count, i)) * a.stride + a.offset);
            c[0][i] = v.x, c[1][i] = v.y, c[2][i] = v.z, c[3][i] = v.w;
          }
          dst = {Float<N>::load(c[0]), Float<N>::load(c[1]), Float<N>::load(c[2]), Float<N>::load(c[3])};
        }
      }
    }
    for (int i = 0; i < N; ++i) out.vertexIndex.v[i] = int32_t(vertexAt(vertices, count, i));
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
  // count >= 1: the last lane given is vertices[count - 1]. (Inlined into a caller whose count the
  // compiler cannot bound, count - 1 could be negative for all it knows: so the index says it is not.)
  static uint32_t vertexAt(const uint32_t* vertices, int count, int lane) {
    return vertices[lane < count ? lane : std::max(count - 1, 0)];
  }
  // A per-vertex attribute of C floats into dst, the missing components (0, 0, 0, 1).
  template <int C, int N>
  static void fetchFloats(const Attribute& a, const uint32_t* vertices, int count, Vec4<Float<N>>& dst) {
    alignas(64) float c[C][N];
    for (int i = 0; i < N; ++i) {
      const std::byte* p = a.base + uint64_t(vertexAt(vertices, count, i)) * a.stride + a.offset;
      for (int j = 0; j < C; ++j) std::memcpy(&c[j][i], p + sizeof(float) * size_t(j), sizeof(float));
    }
    dst.x = Float<N>::load(c[0]);
    if constexpr (C > 1) dst.y = Float<N>::load(c[1]);
    if constexpr (C > 2) dst.z = Float<N>::load(c[2]);
    if constexpr (C > 3) dst.w = Float<N>::load(c[3]);
  }

  std::array<Attribute, kMaxVertexAttributes> attributes_{};
  int attributeCount_ = 0;
};

}  // namespace tessera::geometry
