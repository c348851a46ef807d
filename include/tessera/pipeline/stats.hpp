// Pipeline statistics (T2): counts per stage, accumulated over draws until reset.
#pragma once

#include <cstdint>
#include <string>

namespace tessera {

struct PipelineStats {
  uint64_t verticesShaded = 0;
  uint64_t verticesReferenced = 0;    // vertex uses by primitives; 1 - shaded / referenced = cache hit rate
  uint64_t primitivesAssembled = 0;   // points, lines and triangles after assembly
  uint64_t primitivesRejected = 0;    // trivially rejected by outcodes (outside one plane)
  uint64_t primitivesClipped = 0;     // sent through the clipper
  uint64_t primitivesInvalid = 0;     // NaN / infinite positions
  uint64_t primitivesCulledFace = 0;  // back- or front-face culled
  uint64_t primitivesCulledArea = 0;  // zero area after snapping, or no pixel centre covered
  uint64_t primitivesRasterized = 0;  // triangles, lines and points set up for rasterization
  uint64_t tilesTouched = 0;          // fast path: (tile, batch) pairs with at least one triangle
  uint64_t tilesInTileMemory = 0;     // of those, rendered in tile memory (Renderer::setTileMemory)
  uint64_t blocksRasterized = 0;      // fast path: 8x8 blocks with covered pixels
  uint64_t blocksRejectedHiZ = 0;     // of those, rejected whole by hierarchical Z
  uint64_t quadsShaded = 0;           // 2x2 quads the fragment shader ran on
  uint64_t fragmentsShaded = 0;       // covered pixels shaded (not helpers)
  uint64_t fragmentsDiscarded = 0;    // killed by the shader
  uint64_t stencilFailed = 0;
  uint64_t depthFailed = 0;
  uint64_t fragmentsPassed = 0;  // reached the colour stage

  PipelineStats& operator+=(const PipelineStats& o);
  std::string toString() const;  // one "name value" pair per line
};

}  // namespace tessera
