#include "geometry/primitive_assembly.hpp"

#include <array>
#include <vector>

#include <gtest/gtest.h>

namespace tessera::geometry {
namespace {

struct Prim {
  std::array<uint32_t, 3> v;
  uint32_t provoking;
};

std::vector<Prim> assemble(Topology t, uint32_t count, ProvokingVertex pv) {
  std::vector<Prim> out;
  assemblePrimitives(t, count, pv, [&](const AssembledPrimitive& p) {
    Prim q{{p.v[0], p.vertexCount > 1 ? p.v[1] : 0u, p.vertexCount > 2 ? p.v[2] : 0u}, p.v[p.provoking]};
    out.push_back(q);
  });
  return out;
}

TEST(PrimitiveAssembly, TriangleStripKeepsWindingAndProvokingVertex) {
  const auto last = assemble(Topology::TriangleStrip, 5, ProvokingVertex::Last);
  ASSERT_EQ(last.size(), 3u);
  // Vulkan order: (i, i+1+i%2, i+2-i%2); every triangle has the winding of the first.
  EXPECT_EQ(last[0].v, (std::array<uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(last[1].v, (std::array<uint32_t, 3>{1, 3, 2}));
  EXPECT_EQ(last[2].v, (std::array<uint32_t, 3>{2, 3, 4}));
  // Provoking vertex: last = i + 2 (OpenGL), first = i (Vulkan / Direct3D).
  EXPECT_EQ(last[0].provoking, 2u);
  EXPECT_EQ(last[1].provoking, 3u);
  EXPECT_EQ(last[2].provoking, 4u);
  const auto first = assemble(Topology::TriangleStrip, 5, ProvokingVertex::First);
  EXPECT_EQ(first[1].provoking, 1u);
}

TEST(PrimitiveAssembly, TriangleFanPivotsOnVertexZero) {
  const auto fan = assemble(Topology::TriangleFan, 5, ProvokingVertex::Last);
  ASSERT_EQ(fan.size(), 3u);
  EXPECT_EQ(fan[2].v, (std::array<uint32_t, 3>{3, 4, 0}));
  EXPECT_EQ(fan[2].provoking, 4u);
  EXPECT_EQ(assemble(Topology::TriangleFan, 5, ProvokingVertex::First)[2].provoking, 3u);
}

TEST(PrimitiveAssembly, IncompletePrimitivesAreDropped) {
  EXPECT_EQ(assemble(Topology::TriangleList, 8, ProvokingVertex::Last).size(), 2u);
  EXPECT_EQ(assemble(Topology::LineList, 5, ProvokingVertex::Last).size(), 2u);
  EXPECT_EQ(assemble(Topology::LineStrip, 5, ProvokingVertex::Last).size(), 4u);
  EXPECT_EQ(assemble(Topology::LineStrip, 1, ProvokingVertex::Last).size(), 0u);
  EXPECT_EQ(assemble(Topology::TriangleStrip, 2, ProvokingVertex::Last).size(), 0u);
  EXPECT_EQ(assemble(Topology::PointList, 3, ProvokingVertex::Last).size(), 3u);
}

}  // namespace
}  // namespace tessera::geometry
