// Procedural meshes for the demo scene and tests: interleaved vertices
// (position, normal, uv) and 32-bit triangle-list indices.
//
// Conventions: right-handed object space, y up. Front faces are counter-
// clockwise seen from outside (the side the normals point to), so back-face
// culling with FrontFace::CounterClockwise keeps the outer surface. Normals are
// unit length. Every generator is deterministic: angles go through tessera::sin and
// cos (double, no libm), so the same arguments give the same bytes on every CPU.
#pragma once

#include <cstdint>
#include <vector>

#include <tessera/math/vec.hpp>
#include <tessera/pipeline/resources.hpp>

namespace tessera::demo {

// One vertex, 32 bytes: position at byte 0 (Float3), normal at 12 (Float3), uv at 24 (Float2).
struct MeshVertex {
  Vec3f position;
  Vec3f normal;
  Vec2f uv;
};
static_assert(sizeof(MeshVertex) == 32, "MeshVertex must stay tightly packed for the vertex layout");

// Attribute locations of the layout meshVertexInputs() describes.
constexpr uint32_t kPositionLocation = 0;
constexpr uint32_t kNormalLocation = 1;
constexpr uint32_t kUvLocation = 2;

struct Mesh {
  std::vector<MeshVertex> vertices;
  std::vector<uint32_t> indices;  // triangle list, 3 per triangle

  uint32_t triangleCount() const { return uint32_t(indices.size() / 3); }
};

// A sphere of `radius` around the origin, `segments` >= 3 around y and `rings` >= 2
// from pole to pole. u runs once around (0 at +x), v from 0 at the top pole to 1 at
// the bottom; the seam repeats a column so uv has no wrap. Degenerate pole
// triangles are left out. Throws tessera::Error (InvalidArgument) for smaller counts.
Mesh makeUvSphere(float radius, int segments, int rings);

// An axis-aligned box from -halfExtents to +halfExtents: 24 vertices (4 per face,
// flat normals), 12 triangles, uv (0,0)..(1,1) on every face.
Mesh makeBox(Vec3f halfExtents);

// A flat grid in the y = 0 plane, normal +y, sizeX by sizeZ centred on the origin,
// divided into divisionsX by divisionsZ (each >= 1) quads. u follows +x, v follows +z,
// both 0..1 over the whole plane.
Mesh makePlane(float sizeX, float sizeZ, int divisionsX, int divisionsZ);

// A torus around the y axis: tube centre at `majorRadius` from the axis, tube radius
// `minorRadius`, `majorSegments` >= 3 around y, `minorSegments` >= 3 around the tube.
Mesh makeTorus(float majorRadius, float minorRadius, int majorSegments, int minorSegments);

// A mesh held in pipeline buffers, ready to draw as an indexed triangle list.
struct GpuMesh {
  Buffer vertexBuffer;
  Buffer indexBuffer;
  uint32_t indexCount = 0;

  explicit GpuMesh(const Mesh& mesh);
  GpuMesh(const GpuMesh&) = delete;  // inputs() points into the buffers
  GpuMesh& operator=(const GpuMesh&) = delete;

  // The vertex layout: one interleaved binding with position, normal and uv at
  // kPositionLocation, kNormalLocation and kUvLocation; 32-bit indices.
  VertexInputs inputs() const;
};

}  // namespace tessera::demo
