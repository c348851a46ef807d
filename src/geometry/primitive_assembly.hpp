// Primitive assembly: turns a run of vertices into points, lines or
// triangles, with the vertex order and provoking vertex of OpenGL / Vulkan.
#pragma once

#include <cstdint>

#include <tessera/pipeline/state.hpp>

namespace tessera::geometry {

struct AssembledPrimitive {
  uint32_t v[3];    // positions in the run, in winding order
  int vertexCount;  // 1, 2 or 3
  int provoking;    // which of v[] is the provoking vertex
};

// Calls emit(const AssembledPrimitive&) for each primitive of a run of
// `count` vertices, numbered 0..count-1. Incomplete trailing primitives are
// dropped. Triangle strips keep their winding: triangle i is
// (i, i + 1 + i % 2, i + 2 - i % 2) (the Vulkan order); fans are (i + 1, i + 2, 0).
template <class Emit>
void assemblePrimitives(Topology topology, uint32_t count, ProvokingVertex provoking, Emit&& emit) {
  const bool first = provoking == ProvokingVertex::First;
  AssembledPrimitive p{};
  switch (topology) {
    case Topology::PointList:
      p.vertexCount = 1;
      p.provoking = 0;
      for (uint32_t i = 0; i < count; ++i) {
        p.v[0] = i;
        emit(p);
      }
      return;
    case Topology::LineList:
      p.vertexCount = 2;
      p.provoking = first ? 0 : 1;
      for (uint32_t i = 0; i + 1 < count; i += 2) {
        p.v[0] = i;
        p.v[1] = i + 1;
        emit(p);
      }
      return;
    case Topology::LineStrip:
      p.vertexCount = 2;
      p.provoking = first ? 0 : 1;
      for (uint32_t i = 0; i + 1 < count; ++i) {
        p.v[0] = i;
        p.v[1] = i + 1;
        emit(p);
      }
      return;
    case Topology::TriangleList:
      p.vertexCount = 3;
      p.provoking = first ? 0 : 2;
      for (uint32_t i = 0; i + 2 < count; i += 3) {
        p.v[0] = i;
        p.v[1] = i + 1;
        p.v[2] = i + 2;
        emit(p);
      }
      return;
    case Topology::TriangleStrip:
      p.vertexCount = 3;
      for (uint32_t i = 0; i + 2 < count; ++i) {
        const uint32_t odd = i & 1u;
        p.v[0] = i;
        p.v[1] = i + 1 + odd;
        p.v[2] = i + 2 - odd;
        // First: vertex i; last: vertex i + 2, wherever the reordering put it.
        p.provoking = first ? 0 : (odd ? 1 : 2);
        emit(p);
      }
      return;
    case Topology::TriangleFan:
      p.vertexCount = 3;
      p.provoking = first ? 0 : 1;  // first: i + 1; last: i + 2
      for (uint32_t i = 0; i + 2 < count; ++i) {
        p.v[0] = i + 1;
        p.v[1] = i + 2;
        p.v[2] = 0;
        emit(p);
      }
      return;
  }
}

}  // namespace tessera::geometry
