#include "geometry/vertex_fetch.hpp"

#include <cstring>

namespace tessera::geometry {

namespace {
template <class T> T loadAs(const std::byte* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}
float snorm8(int8_t v) { return v <= -127 ? -1.0f : float(v) / 127.0f; }
float snorm16(int16_t v) { return v <= -32767 ? -1.0f : float(v) / 32767.0f; }
}  // namespace

Vec4f decodeAttribute(VertexFormat format, const std::byte* p) {
  float c[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  const int n = vertexFormatComponents(format);
  for (int i = 0; i < n; ++i) {
    switch (format) {
      case VertexFormat::Float1:
      case VertexFormat::Float2:
      case VertexFormat::Float3:
      case VertexFormat::Float4: c[i] = loadAs<float>(p + 4 * i); break;
      case VertexFormat::UNorm8x4: c[i] = float(loadAs<uint8_t>(p + i)) / 255.0f; break;
      case VertexFormat::SNorm8x4: c[i] = snorm8(loadAs<int8_t>(p + i)); break;
      case VertexFormat::UInt8x4: c[i] = float(loadAs<uint8_t>(p + i)); break;
      case VertexFormat::UNorm16x2:
      case VertexFormat::UNorm16x4: c[i] = float(loadAs<uint16_t>(p + 2 * i)) / 65535.0f; break;
      case VertexFormat::SNorm16x2:
      case VertexFormat::SNorm16x4: c[i] = snorm16(loadAs<int16_t>(p + 2 * i)); break;
      case VertexFormat::Int32x1:
      case VertexFormat::Int32x2:
      case VertexFormat::Int32x3:
      case VertexFormat::Int32x4: c[i] = float(loadAs<int32_t>(p + 4 * i)); break;
      case VertexFormat::UInt32x1:
      case VertexFormat::UInt32x2:
      case VertexFormat::UInt32x3:
      case VertexFormat::UInt32x4: c[i] = float(loadAs<uint32_t>(p + 4 * i)); break;
    }
  }
  return {c[0], c[1], c[2], c[3]};
}

VertexFetcher::VertexFetcher(const VertexInputs& inputs) {
  for (const VertexAttribute& a : inputs.attributes) {
    const VertexBinding& b = inputs.bindings[a.binding];
    attributes_[attributeCount_++] = Attribute{a.format,
                                               a.location,
                                               a.offset,
                                               b.stride,
                                               b.rate,
                                               b.divisor,
                                               inputs.buffers[a.binding]->bytes().data()};
  }
}

void VertexFetcher::fetch(uint32_t vertexIndex, uint32_t instanceIndex, uint32_t firstInstance,
                          VertexInput<VertexLanes>& out) const {
  for (auto& a : out.attributes) a = Vec4<VertexLanes>(0.0f, 0.0f, 0.0f, 1.0f);
  for (int i = 0; i < attributeCount_; ++i) {
    const Attribute& a = attributes_[i];
    const uint64_t element = a.rate == VertexRate::PerVertex
                                 ? vertexIndex
                                 : uint64_t(firstInstance) + (instanceIndex - firstInstance) / a.divisor;
    const Vec4f v = decodeAttribute(a.format, a.base + element * a.stride + a.offset);
    out.attributes[a.location] = Vec4<VertexLanes>(v.x, v.y, v.z, v.w);
  }
  out.vertexIndex = int32_t(vertexIndex);
  out.instanceIndex = int32_t(instanceIndex);
}

}  // namespace tessera::geometry
