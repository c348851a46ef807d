// Implementation limits, in one place (cf. llvmpipe's lp_limits.h).
#pragma once

#include <cstdint>

namespace tessera {

constexpr int kMaxVertexAttributes = 16;  // vec4 attributes a vertex shader reads
constexpr int kMaxVertexBindings = 16;    // vertex buffers bound at once
constexpr int kMaxVaryings = 32;          // float varyings from vertex to fragment stage
constexpr int kMaxClipDistances = 8;      // user clip planes (gl_ClipDistance)
constexpr int kMaxSamples = 16;           // samples per pixel of a multisampled target
constexpr int kMaxColorTargets = 8;       // colour attachments of a framebuffer
constexpr int kMaxTargetSize = 16384;     // largest width or height of a target, in pixels

// Sub-pixel precision of window coordinates: 8 fractional bits (1/256 pixel),
// as Direct3D 11 requires (it asks for at least 8) and llvmpipe uses.
constexpr int kSubpixelBits = 8;
constexpr int32_t kSubpixelOne = 1 << kSubpixelBits;

// Guard band: primitives are clipped against x, y = +-kGuardBandPixels around
// the viewport centre instead of the viewport edges, so most triangles that
// cross a viewport edge need no clipping. The bound keeps fixed-point window
// coordinates within +-2^(15 + kSubpixelBits) and edge-function products
// within int64 (2 * 2^24 * 2^24 = 2^49).
constexpr float kGuardBandPixels = 16384.0f;

// Screen tiles of the threaded back end: each worker renders whole tiles, so
// no two threads touch the same pixel. Even, so 2x2 quads never straddle tiles.
constexpr int kTileSize = 64;
// Triangles the calling thread sets up before the tiles render them, where a
// draw's set-up does not run in parallel (bounds the memory of its binned
// triangles to a few MiB; the parallel set-up renders a window at a time).
constexpr int kTriangleBatch = 4096;

}  // namespace tessera
