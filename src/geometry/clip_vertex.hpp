// A vertex between the vertex shader and the rasterizer: its clip-space
// position followed by the values that are interpolated with it.
//
// Layout of ClipVertex::f (floats):
//   [0, 4)                 clip position x, y, z, w
//   [4, 4 + varyings)      varyings
//   [.., + clipDistances)  user clip distances (the enabled prefix only)
//   [last]                 point size, only in draws that read it (points with a
//                          programmed size): a million-vertex mesh keeps 4 MB less
// Clipping interpolates every float of the layout, so clip distances stay
// consistent for the planes that come after a cut.
#pragma once

#include <bit>
#include <cstdint>

#include <tessera/core/limits.hpp>

namespace tessera::geometry {

constexpr int kMaxVertexFloats = 4 + kMaxVaryings + kMaxClipDistances + 1;

struct ClipVertex {
  float f[kMaxVertexFloats];
};

struct VertexLayoutInfo {
  int varyingCount = 0;
  int clipDistanceCount = 0;  // highest enabled clip distance + 1
  bool pointSize = true;      // the layout ends with the point size
  int floatCount = 5;         // floats used of ClipVertex::f

  VertexLayoutInfo() = default;
  VertexLayoutInfo(int varyings, uint32_t clipDistanceMask, bool withPointSize)
      : varyingCount(varyings),
        clipDistanceCount(clipDistanceMask ? 32 - std::countl_zero(clipDistanceMask) : 0),
        pointSize(withPointSize),
        floatCount(4 + varyings + clipDistanceCount + (withPointSize ? 1 : 0)) {}
  int varyingOffset() const { return 4; }
  int clipDistanceOffset() const { return 4 + varyingCount; }
  int pointSizeOffset() const { return 4 + varyingCount + clipDistanceCount; }
};

}  // namespace tessera::geometry
