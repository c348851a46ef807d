// The reference triangle rasterizer: every 2x2 quad of the bounding box, edge
// functions evaluated exactly at each pixel centre. The fast path walks
// blocks incrementally but computes the same integers, so the same pixels.
#include <algorithm>

#include <tessera/pipeline/multisample.hpp>

#include "raster/rasterizer.hpp"
#include "setup/interpolation.hpp"

namespace tessera::raster {

namespace {
// Multisampled targets: a pixel is covered where any of its samples is; each
// sample's coverage is the edge test (top-left rule) at its standard position
// and its depth the triangle's plane there, interpolated as at the centre.
void rasterizeTriangleSamples(const setup::TriangleSetup& t, const InterpolationInfo& info,
                              const setup::PixelRect& r, output::FragmentBackend& backend) {
  constexpr int64_t kHalf = kSubpixelOne / 2;
  constexpr int64_t kSixteenth = kSubpixelOne / 16;
  const std::span<const SampleOffset> positions = standardSamplePositions(backend.samples());
  FragmentInput<FragmentLanes> in;
  in.frontFacing = t.frontFacing;
  in.primitiveId = info.primitiveId;
  for (int qy = r.y0 & ~1; qy < r.y1; qy += 2) {
    for (int qx = r.x0 & ~1; qx < r.x1; qx += 2) {
      uint32_t masks[4] = {0, 0, 0, 0};
      float sampleZ[4][kMaxSamples];
      FragmentLanes l[3];
      for (int lane = 0; lane < 4; ++lane) {
        const int px = qx + (lane & 1), py = qy + (lane >> 1);
        const int64_t cx = int64_t(px) * kSubpixelOne + kHalf, cy = int64_t(py) * kSubpixelOne + kHalf;
        for (int i = 0; i < 3; ++i) l[i].set(lane, float(t.edge(i, cx, cy)));
        if (!(px >= r.x0 && px < r.x1 && py >= r.y0 && py < r.y1)) continue;
        for (size_t s = 0; s < positions.size(); ++s) {
          const int64_t sx = cx + positions[s].x * kSixteenth, sy = cy + positions[s].y * kSixteenth;
          int64_t e[3];
          for (int i = 0; i < 3; ++i) e[i] = t.edge(i, sx, sy);
          if (!t.covers(e)) continue;
          masks[lane] |= 1u << s;
          sampleZ[lane][s] = setup::depthAt(t, float(e[1]), float(e[2]));
        }
      }
      if (!(masks[0] | masks[1] | masks[2] | masks[3])) continue;
      FragmentLanes z;
      setup::interpolateTriangle(t, l, info.varyingCount, info.modes, info.flat, backend.readsFragCoord(), in,
                                 z);
      backend.shadeQuadSamples(qx, qy, masks, in, z, sampleZ);
    }
  }
}
}  // namespace

void rasterizeTriangle(const setup::TriangleSetup& t, const InterpolationInfo& info,
                       const setup::PixelRect& clip, output::FragmentBackend& backend) {
  constexpr int64_t kHalf = kSubpixelOne / 2;
  const setup::PixelRect r{std::max(t.bounds.x0, clip.x0), std::max(t.bounds.y0, clip.y0),
                           std::min(t.bounds.x1, clip.x1), std::min(t.bounds.y1, clip.y1)};
  if (backend.samples() > 1) {
    rasterizeTriangleSamples(t, info, r, backend);
    return;
  }
  FragmentInput<FragmentLanes> in;
  in.frontFacing = t.frontFacing;
  in.primitiveId = info.primitiveId;
  for (int qy = r.y0 & ~1; qy < r.y1; qy += 2) {
    for (int qx = r.x0 & ~1; qx < r.x1; qx += 2) {
      uint32_t coverage = 0;
      FragmentLanes l[3];
      for (int lane = 0; lane < 4; ++lane) {
        const int px = qx + (lane & 1), py = qy + (lane >> 1);
        const int64_t cx = int64_t(px) * kSubpixelOne + kHalf, cy = int64_t(py) * kSubpixelOne + kHalf;
        int64_t e[3];
        for (int i = 0; i < 3; ++i) {
          e[i] = t.edge(i, cx, cy);
          l[i].set(lane, float(e[i]));
        }
        const bool inRect = px >= r.x0 && px < r.x1 && py >= r.y0 && py < r.y1;
        if (inRect && t.covers(e)) coverage |= 1u << lane;
      }
      if (!coverage) continue;
      FragmentLanes z;
      setup::interpolateTriangle(t, l, info.varyingCount, info.modes, info.flat, backend.readsFragCoord(), in,
                                 z);
      backend.shadeQuad(qx, qy, coverage, in, z);
    }
  }
}

}  // namespace tessera::raster
