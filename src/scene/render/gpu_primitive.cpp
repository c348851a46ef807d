#include "scene/render/gpu_primitive.hpp"

#include <cstddef>

namespace tessera::scene::render {

GpuPrimitive makeGpuPrimitive(const Primitive& p) {
  GpuPrimitive g;
  const size_t n = p.vertexCount();
  std::vector<GpuVertex> v(n);
  for (size_t i = 0; i < n; ++i) {
    GpuVertex& o = v[i];
    o.position = p.positions[i];
    o.normal = p.normals.empty() ? Vec3f{0.0f, 0.0f, 0.0f} : p.normals[i];
    o.tangent = p.tangents.empty() ? Vec4f{0.0f, 0.0f, 0.0f, 1.0f} : p.tangents[i];
    o.uv0 = p.texcoords[0].empty() ? Vec2f{0.0f, 0.0f} : p.texcoords[0][i];
    o.uv1 = p.texcoords[1].empty() ? o.uv0 : p.texcoords[1][i];
    o.color = p.colors.empty() ? Vec4f{1.0f, 1.0f, 1.0f, 1.0f} : p.colors[i];
  }
  g.vertices = Buffer::from(v);
  g.hasNormals = !p.normals.empty();
  g.hasTangents = !p.tangents.empty();

  std::vector<uint32_t> indices = p.indices;
  g.indexed = !indices.empty();
  switch (p.topology) {
    case scene::Topology::Points: g.topology = tessera::Topology::PointList; break;
    case scene::Topology::Lines: g.topology = tessera::Topology::LineList; break;
    case scene::Topology::LineStrip: g.topology = tessera::Topology::LineStrip; break;
    case scene::Topology::LineLoop: {
      g.topology = tessera::Topology::LineStrip;
      if (!g.indexed)
        for (uint32_t i = 0; i < uint32_t(n); ++i) indices.push_back(i);
      if (!indices.empty()) indices.push_back(indices.front());
      g.indexed = true;
      break;
    }
    case scene::Topology::Triangles: g.topology = tessera::Topology::TriangleList; break;
    case scene::Topology::TriangleStrip: g.topology = tessera::Topology::TriangleStrip; break;
    case scene::Topology::TriangleFan: g.topology = tessera::Topology::TriangleFan; break;
  }
  g.triangles = g.topology == tessera::Topology::TriangleList ||
                g.topology == tessera::Topology::TriangleStrip ||
                g.topology == tessera::Topology::TriangleFan;
  g.count = uint32_t(g.indexed ? indices.size() : n);
  if (g.indexed) g.indices = Buffer::from(indices);
  return g;
}

VertexInputs GpuPrimitive::inputs() const {
  VertexInputs in;
  in.bindings = {VertexBinding{uint32_t(sizeof(GpuVertex))}};
  in.buffers = {&vertices};
  in.attributes = {
      {kPositionLocation, 0, VertexFormat::Float3, uint32_t(offsetof(GpuVertex, position))},
      {kNormalLocation, 0, VertexFormat::Float3, uint32_t(offsetof(GpuVertex, normal))},
      {kTangentLocation, 0, VertexFormat::Float4, uint32_t(offsetof(GpuVertex, tangent))},
      {kUv0Location, 0, VertexFormat::Float2, uint32_t(offsetof(GpuVertex, uv0))},
      {kUv1Location, 0, VertexFormat::Float2, uint32_t(offsetof(GpuVertex, uv1))},
      {kColorLocation, 0, VertexFormat::Float4, uint32_t(offsetof(GpuVertex, color))},
  };
  if (indexed) {
    in.indexBuffer = &indices;
    in.indexType = IndexType::UInt32;
  }
  return in;
}

DrawArgs GpuPrimitive::args() const {
  DrawArgs a;
  a.count = count;
  a.indexed = indexed;
  return a;
}

}  // namespace tessera::scene::render
