// A scene Primitive converted for Renderer::draw: one interleaved vertex buffer (every attribute the
// shaders read, defaults where the primitive has none) and the index list of its topology.
#pragma once

#include <cstdint>
#include <vector>

#include <tessera/pipeline/renderer.hpp>
#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/state.hpp>
#include <tessera/scene/scene.hpp>

namespace tessera::scene::render {

// Attribute locations of the scene shaders' vertex input.
constexpr uint32_t kPositionLocation = 0;  // Float3
constexpr uint32_t kNormalLocation = 1;    // Float3; (0, 0, 0) when the primitive has no normals
constexpr uint32_t kTangentLocation = 2;   // Float4; (0, 0, 0, 1) when it has no tangents
constexpr uint32_t kUv0Location = 3;       // Float2
constexpr uint32_t kUv1Location = 4;       // Float2
constexpr uint32_t kColorLocation = 5;     // Float4; (1, 1, 1, 1) when it has no COLOR_0

// 72 bytes per vertex, the order above.
struct GpuVertex {
  Vec3f position;
  Vec3f normal;
  Vec4f tangent;
  Vec2f uv0, uv1;
  Vec4f color;
};
static_assert(sizeof(GpuVertex) == 72, "GpuVertex is read with the offsets of its fields, unpadded");

struct GpuPrimitive {
  Buffer vertices;
  Buffer indices;  // uint32; empty for non-indexed draws
  uint32_t count = 0;
  bool indexed = false;
  tessera::Topology topology = tessera::Topology::TriangleList;
  bool hasNormals = false, hasTangents = false;
  bool triangles = false;  // a triangle topology (else points or lines)

  VertexInputs inputs() const;
  DrawArgs args() const;
};

// LineLoop becomes a LineStrip whose index list returns to the first vertex.
GpuPrimitive makeGpuPrimitive(const Primitive& primitive);

}  // namespace tessera::scene::render
