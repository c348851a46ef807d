// Rasterization (S1, S2): triangles, lines and points turned into 2x2 quads
// of fragments with interpolated inputs, handed to the fragment back end one
// quad at a time. The reference path scans a triangle's bounding box quad by
// quad; the fast path walks a tile's 8x8 blocks (hierarchical rasterization
// with hierarchical Z). Both compute the same integer edge values, so the
// same fragments.
#pragma once

#include <tessera/pipeline/shader.hpp>

#include "geometry/clip_vertex.hpp"
#include "output/fragment_backend.hpp"
#include "setup/interpolation.hpp"
#include "setup/triangle_setup.hpp"

namespace tessera::raster {

// What interpolation needs besides the primitive itself.
struct InterpolationInfo {
  int varyingCount = 0;
  const Interpolation* modes = nullptr;
  // The same modes grouped, made once per draw; the fast rasterizer groups
  // them itself where this is null.
  const setup::VaryingGroups* groups = nullptr;
  const float* flat = nullptr;  // the provoking vertex's varyings
  uint32_t primitiveId = 0;
};

// Rasterizes the part of `t` inside `clip` (whose corners are at even pixel
// coordinates, so that no 2x2 quad straddles it: tiles of the threaded path).
void rasterizeTriangle(const setup::TriangleSetup& t, const InterpolationInfo& info,
                       const setup::PixelRect& clip, output::FragmentBackend& backend);

// Edge values of a span's N lanes relative to its top-left pixel centre, for
// one triangle: computed on its first span (most triangles of a dense mesh
// have none).
template <int N> struct SpanOffsets {
  simd::detail::VectorOf<int64_t, N> edge[3]{};
  bool ready = false;
  const SpanOffsets& get(const int64_t stepX[3], const int64_t stepY[3]);
};

// Per-thread storage of the fast rasterizer, kept between triangles: the
// fragment inputs at each width are 0.5 to 2 KiB and the span offsets
// hundreds of bytes, too much to clear for every small triangle. A block's
// worth of span inputs at 8 and 16 lanes, for its spans shaded together; a
// span on its own takes the first.
struct BlockRasterScratch {
  FragmentInput<Float<4>> in4;
  std::array<FragmentInput<Float<8>>, output::FragmentBackend::kBlockSpans<8>> in8;
  std::array<FragmentInput<Float<16>>, output::FragmentBackend::kBlockSpans<16>> in16;
  SpanOffsets<8> offsets8;
  SpanOffsets<16> offsets16;
  bool fragCoordWritten = false;  // the inputs' fragCoord holds values (else its NaN default)
};

// The fast path for the part of `t` inside `tile` (a kTileSize-aligned tile):
// 8x8 blocks that the edge functions show to be outside are skipped without
// visiting a pixel, blocks wholly inside need no per-pixel edge test, and,
// where the back end allows it, blocks whose stored depths the triangle's
// depth range cannot pass are rejected before interpolation (`hiz` holds the
// tile's block bounds; may be null).
// `laneWidth` (4, 8 or 16) is how many lanes the fragment stages run at once:
// 4 shades quad by quad, 8 and 16 two and four quads side by side where the
// back end has spans.
void rasterizeTriangleBlocks(const setup::TriangleSetup& t, const InterpolationInfo& info,
                             const setup::PixelRect& tile, output::FragmentBackend& backend,
                             output::TileDepthBounds* hiz, int laneWidth, BlockRasterScratch& scratch,
                             PipelineStats& stats);

struct LineContext {
  setup::ViewportTransform viewport;
  setup::PixelRect scissor;
  int width = 1;  // whole pixels
};
// Vertices point at floats in the ClipVertex layout.
// Aliased lines, x- or y-major: a fragment per column (row) whose centre lies
// in the half-open span from the first to the second end point, in the row
// (column) the line crosses there, widened to `width` along the minor axis.
// Returns false when the line produced no fragments.
bool rasterizeLine(const LineContext& ctx, const float* a, const float* b, const InterpolationInfo& info,
                   output::FragmentBackend& backend);

struct PointContext {
  setup::ViewportTransform viewport;
  setup::PixelRect scissor;
  float size = 1;
};
// A square of side `size` centred on the vertex; pixels whose centres lie in
// [x - size/2, x + size/2) x [y - size/2, y + size/2). All varyings are the
// vertex's; pointCoord runs (0, 0) at the top-left to (1, 1).
bool rasterizePoint(const PointContext& ctx, const float* v, const InterpolationInfo& info,
                    output::FragmentBackend& backend);

}  // namespace tessera::raster
