#include "geometry/vertex_fetch.hpp"

#include <bit>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/pipeline/formats.hpp>

namespace tessera::geometry {
namespace {

// Every format once, at its own location, some per instance: 19 attributes would exceed the 16
// locations, so the formats are split over two layouts.
struct Layout {
  std::vector<VertexFormat> formats;
  uint32_t perInstanceMask;  // bit k: formats[k] reads the per-instance binding
};

uint32_t bitsOf(float f) { return std::bit_cast<uint32_t>(f); }

void expectLanesMatchOneAtATime(const Layout& layout) {
  // Random bytes: float formats then hold NaNs, infinities and denormals too, compared by their bits.
  std::mt19937 rng(17);
  constexpr uint32_t kVertices = 40, kStride = 96, kInstances = 5;
  std::vector<std::byte> vertexBytes(kVertices * kStride), instanceBytes(kInstances * kStride);
  for (std::byte& b : vertexBytes) b = std::byte(rng() & 0xff);
  for (std::byte& b : instanceBytes) b = std::byte(rng() & 0xff);
  const Buffer vertexBuffer = Buffer::from(vertexBytes);
  const Buffer instanceBuffer = Buffer::from(instanceBytes);
  VertexInputs inputs;
  inputs.bindings = {VertexBinding{kStride}, VertexBinding{kStride, VertexRate::PerInstance, 2}};
  inputs.buffers = {&vertexBuffer, &instanceBuffer};
  uint32_t offset = 0;
  for (size_t k = 0; k < layout.formats.size(); ++k) {
    const uint32_t binding = (layout.perInstanceMask >> k) & 1u;
    // Locations out of order and with gaps, so that unbound ones stay (0, 0, 0, 1).
    inputs.attributes.push_back({uint32_t(15 - k), binding, layout.formats[k], offset % 80});
    offset += vertexFormatSize(layout.formats[k]) + 3;
  }
  const VertexFetcher fetcher(inputs);
  // Lanes of one batch: runs, repeats and gaps; and fewer than eight (the last vertex repeated).
  const uint32_t vertices[8] = {3, 4, 5, 39, 0, 17, 17, 2};
  for (const int count : {8, 5, 1}) {
    for (const uint32_t instance : {1u, 4u}) {
      VertexInput<Float<8>> lanes;
      fetcher.fetchLanes<8>(vertices, count, instance, 1, lanes);
      for (int i = 0; i < 8; ++i) {
        const uint32_t vertex = vertices[i < count ? i : count - 1];
        VertexInput<VertexLanes> one;
        fetcher.fetch(vertex, instance, 1, one);
        const std::string where = "lane " + std::to_string(i) + " of " + std::to_string(count) + ", vertex " +
                                  std::to_string(vertex) + ", instance " + std::to_string(instance);
        for (size_t a = 0; a < one.attributes.size(); ++a) {
          const Vec4<VertexLanes>& want = one.attributes[a];
          const Vec4<Float<8>>& got = lanes.attributes[a];
          EXPECT_EQ(bitsOf(got.x[i]), bitsOf(want.x[0])) << where << ", location " << a << " x";
          EXPECT_EQ(bitsOf(got.y[i]), bitsOf(want.y[0])) << where << ", location " << a << " y";
          EXPECT_EQ(bitsOf(got.z[i]), bitsOf(want.z[0])) << where << ", location " << a << " z";
          EXPECT_EQ(bitsOf(got.w[i]), bitsOf(want.w[0])) << where << ", location " << a << " w";
        }
        EXPECT_EQ(lanes.vertexIndex[i], one.vertexIndex[0]) << where;
        EXPECT_EQ(lanes.instanceIndex[i], one.instanceIndex[0]) << where;
      }
    }
  }
}

TEST(VertexFetch, EightLanesGiveEachVertexsOwnBitsInEveryFormat) {
  expectLanesMatchOneAtATime(
      {{VertexFormat::Float1, VertexFormat::Float2, VertexFormat::Float3, VertexFormat::Float4,
        VertexFormat::UNorm8x4, VertexFormat::SNorm8x4, VertexFormat::UInt8x4, VertexFormat::UNorm16x2,
        VertexFormat::UNorm16x4, VertexFormat::SNorm16x2},
       0b0000100100u});
  expectLanesMatchOneAtATime(
      {{VertexFormat::SNorm16x4, VertexFormat::Int32x1, VertexFormat::Int32x2, VertexFormat::Int32x3,
        VertexFormat::Int32x4, VertexFormat::UInt32x1, VertexFormat::UInt32x2, VertexFormat::UInt32x3,
        VertexFormat::UInt32x4, VertexFormat::Float3, VertexFormat::Float4},
       0b10000000010u});
}

}  // namespace
}  // namespace tessera::geometry
