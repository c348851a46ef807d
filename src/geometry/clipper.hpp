// Clipping in homogeneous clip space (G3, G6).
//
// Planes, as signed distances d(v) >= 0 inside:
//   0..3  x and y against the guard band: gx w +- x, gy w +- y (gx, gy >= 1)
//   4     near: z + w (OpenGL) or z (Direct3D)
//   5     far:  w - z
//   6..13 user clip distances
// Trivial reject uses the real frustum (gx = gy = 1): a primitive entirely
// outside one plane is discarded. Clipping uses the guard band instead, so a
// triangle that merely crosses a viewport edge is left to the rasterizer's
// scissor; only those leaving the guard band or crossing near/far are cut.
#pragma once

#include <cstdint>

#include "geometry/clip_vertex.hpp"

namespace tessera::geometry {

constexpr int kPlaneCount = 6 + kMaxClipDistances;
// Vertices a polygon can have after clipping a triangle against every plane.
constexpr int kMaxClippedVertices = 3 + kPlaneCount;

struct ClipPlanes {
  float guardX = 1, guardY = 1;  // guard band half extents in NDC units
  bool zeroToOneDepth = false;   // Direct3D's 0 <= z <= w
  bool clipDepth = true;         // false with depth clamping: no near/far planes
  uint32_t userMask = 0;         // enabled clip distances
  int clipDistanceOffset = 0;    // where they are in ClipVertex::f
  int floatCount = 5;            // floats to interpolate

  float distance(int plane, const float* v, bool guard) const;
  // Bit p set when v is outside plane p of the frustum (for trivial reject).
  uint32_t outsideCode(const float* v) const;
  // Bit p set when v is outside plane p of the clipping volume (guard band).
  uint32_t clipCode(const float* v) const;
};

// Clips the convex polygon poly[0..n) against the planes in `planes` (clip
// codes), using scratch of the same capacity. Returns the new vertex count
// (0 when nothing is left); the result is in poly. Cut points are computed
// from the inside vertex towards the outside one, so an edge shared by two
// triangles is cut at the same point whichever way each traverses it.
int clipPolygon(const ClipPlanes& cp, uint32_t planes, ClipVertex* poly, int n, ClipVertex* scratch);

// Clips the segment (a, b) in place; returns false when nothing is left.
bool clipLine(const ClipPlanes& cp, uint32_t planes, ClipVertex& a, ClipVertex& b);

}  // namespace tessera::geometry
