// The back end of the pipeline for one 2x2 quad at a time: early or late
// depth/stencil testing, the fragment shader, blending and the colour writes
// (the "output merger").
//
// Early testing is used when the shader neither discards nor writes depth, as
// then the result is the same as testing after shading (OpenGL 4.6, 14.9.4).
//
// Two paths, one arithmetic: the reference path tests and writes one pixel at
// a time through the targets' generic accessors; the fast path does the
// depth test of a whole quad and the RGBA8 colour conversion and blending in
// SIMD lanes, with the same operations per lane, so the same bits.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/shader.hpp>
#include <tessera/pipeline/state.hpp>
#include <tessera/pipeline/stats.hpp>

#include "output/hierarchical_z.hpp"
#include "output/pixel_window.hpp"
#include "output/span_lanes.hpp"
#include "output/tile_memory.hpp"

namespace tessera::output {

// Cache-line aligned: each worker of a draw writes its own back end all the time
// (the spans' shader outputs, the tracked depth writes), and neighbours in a
// vector would otherwise share the line at their boundary.
class alignas(64) FragmentBackend {
 public:
  FragmentBackend(const Framebuffer& fb, const PipelineState& state, const ShaderSet& shaders, float minDepth,
                  float maxDepth, PipelineStats& stats, bool fast = false);

  // Shades the quad whose top-left pixel is (qx, qy) in image space. Bits 0..3
  // of `coverage` are the covered lanes (quad lane order); `in` holds the
  // interpolated inputs of all four lanes (helpers included) except fragCoord
  // x/y, which this fills where the shader reads fragCoord; `z` is the window
  // depth per lane.
  void shadeQuad(int qx, int qy, uint32_t coverage, FragmentInput<FragmentLanes>& in, FragmentLanes z);

  // The fast path's wide step: N / 4 quads side by side (N = 8 or 16), quad q
  // with its top-left pixel at (qx + 2q, qy) and its lanes at 4q..4q+3 of
  // `coverage`, `in` and `z`. Every pixel must lie in the targets, and
  // spans() must be true: no stencil, every colour target RGBA8 (the
  // configurations whose whole-vector loads and stores are written out).
  bool spans() const { return spans_; }

  // Multisampled targets (samples() > 1): bits 0..samples-1 of sampleMasks[lane]
  // are the lane's covered samples and sampleZ[lane][s] their window depths
  // (before the depth-range clamp), zCentre the pixel centres' depth (the
  // shader's fragCoord.z, and its depth output unless it writes one). The
  // shader runs once per pixel on `in`
  // (interpolated at the pixel centre); depth, stencil, blending and the
  // colour writes run per covered sample. shadeQuad on such targets covers
  // all samples of a covered pixel (lines and points).
  int samples() const { return samples_; }
  void shadeQuadSamples(int qx, int qy, const uint32_t sampleMasks[4], FragmentInput<FragmentLanes>& in,
                        FragmentLanes zCentre, const float sampleZ[4][kMaxSamples]);
  // Whether the shader reads FragmentInput::fragCoord (ShaderTable::readsFragCoord): where it does not,
  // neither the rasterizers nor this back end compute it, and it stays NaN.
  bool readsFragCoord() const { return readsFragCoord_; }
  // Whether anything reads a fragment's window depth: the depth or stencil test, a shader that declares
  // kWritesDepth (its FragmentOutput::depth starts at the fragment's) or reads fragCoord. Where nothing
  // does, the fast rasterizer need not interpolate it, and on every path FragmentOutput::depth starts
  // NaN (as fragCoord does for a shader that does not read it).
  bool readsDepth() const { return readsDepth_; }
  template <int N> void shadeSpan(int qx, int qy, uint32_t coverage, FragmentInput<Float<N>>& in, Float<N> z);
  // The spans of one 8x8 block whose 64 pixels are all covered and lie in the targets: kBlockSpans<N>
  // of N lanes (N = 8 or 16), span s with its top-left pixel at blockSpanX<N>(bx, s), blockSpanY<N>(by, s),
  // its inputs in[s] and its depths z[s]. The pixels are those of shadeSpan on each span in turn; the
  // shader is called once for each batch of kBatchSpans spans (once a block at 16 lanes, twice at 8).
  // Always inlined (fragment_backend_spans.hpp), into the rasterizer's function for whole blocks.
  template <int N> static constexpr int kBlockSpans = 64 / N;
  template <int N> static constexpr int blockSpanX(int bx, int s) { return bx + (s % (16 / N)) * (N / 2); }
  template <int N> static constexpr int blockSpanY(int by, int s) { return by + 2 * (s / (16 / N)); }
  template <int N>
  [[gnu::always_inline]] inline void shadeBlockInline(int bx, int by, FragmentInput<Float<N>>* in,
                                                      const Float<N>* z);

  int width() const { return width_; }
  int height() const { return height_; }

  // Whether hierarchical Z may reject blocks for this draw: an early depth
  // test without stencil (so that a rejected fragment has no side effect but
  // the depth_failed count) against a depth target.
  bool hierarchicalZ() const { return hierarchicalZ_; }
  CompareOp depthCompare() const { return state_.depth.compare; }
  // The stored word for window depth z after the clamp to the depth range.
  uint32_t depthWord(float z) const {
    return fb_.depthStencil->encodeDepth(std::clamp(z, minDepth_, maxDepth_));
  }
  // Counts fragments that hierarchical Z rejected as depth failures.
  void rejectFragments(uint32_t count) { stats_.depthFailed += count; }
  // From beginDepthWrites to endDepthWrites, every depth word written is
  // gathered, and the end returns them. Returned by value, in registers: a
  // struct written field by field and then read back whole would wait on
  // store forwarding, once per block.
  void beginDepthWrites() {
    tracking_ = true;
    quadWrites_ = BlockDepthWrites();
    spanWrites_ = span::SpanDepthWrites();
  }
  BlockDepthWrites endDepthWrites() {
    tracking_ = false;
    BlockDepthWrites w = spanWrites_.reduce();
    w.add(quadWrites_);
    return w;
  }
  // While set, the spans' depth test passes every lane without reading the
  // buffer: hierarchical Z has shown (acceptsBlock) that the fragments of the
  // block being shaded all pass.
  void acceptDepth(bool accepted) { depthAccepted_ = accepted; }

  // Tile memory: a tile rendered in a worker's TileMemory, its pixels loaded
  // (or filled with their pending clear) first and written to the targets
  // once, at its end. Every pixel is the same as when rendered in place.
  //
  // Allowed for the tile [x0, x1) x [y0, y1) (clipped to the targets) where
  // every access goes through the windows: the span configurations (RGBA8
  // colour targets, no stencil test, one sample), no target bound to two
  // slots (copies would not see each other's writes), and no quad of the
  // tile cut by the targets' right or bottom edge (those take the generic
  // per-pixel accessors, which address the targets).
  bool tileMemoryAllowed(int x0, int y0, int x1, int y1) const;
  // The colour slots held in tile memory (bit t: the framebuffer's colour t),
  // and whether the depth buffer is.
  uint32_t tileColorSlots() const { return tileColorSlots_; }
  bool tileDepth() const { return depthStencilActive_; }
  // What a tile starts with: per slot of tileColorSlots() and for depth,
  // the pending clear's word (set bits: cleared) or else the target's pixels.
  struct TileStart {
    uint32_t clearedColors = 0;
    uint32_t colorWords[kMaxColorTargets] = {};
    bool depthCleared = false;
    uint32_t depthWord = 0;
  };
  void beginTileMemory(TileMemory& memory, int x0, int y0, int x1, int y1, const TileStart& start);
  // Writes the tile to the targets; the windows address the targets again.
  void endTileMemory();
  // The depth words as the back end reads and writes them now.
  const PixelWindow& depthWindow() const { return depthWindow_; }

 private:
  bool testDepthStencil(int x, int y, float z, bool frontFacing, int sample = 0);
  void setFragCoord(int qx, int qy, FragmentInput<FragmentLanes>& in) const;
  uint32_t testDepthQuad(int qx, int qy, FragmentLanes z, uint32_t live);
  void writeColorsRgba8(const PixelWindow& pixels, const BlendTargetState& b, int qx, int qy, uint32_t mask,
                        const Vec4<FragmentLanes>& src, const Vec4<FragmentLanes>& src1);
  void writeColors(int qx, int qy, uint32_t mask, const FragmentOutput<FragmentLanes>& out, bool quadFast);

  // What a span writes to one colour target, resolved once per draw so that
  // a span branches on none of the state.
  struct SpanTarget {
    enum class Blend : uint8_t {
      Off,
      // Add for colour and alpha, the destination weighted by 1 - source alpha,
      // the source by its alpha or by one (unpremultiplied or premultiplied
      // "over"): blend()'s operations, spelt out.
      Over,
      General,  // blend() with the factors chosen per span
    };
    int output = 0;  // the shader output it stores, and the slot of its target
    Blend blend = Blend::Off;
    bool overColorByAlpha = false, overAlphaByAlpha = false;  // Over: the source factors
    bool src1 = false, constant = false;                      // General: the factors read them
    bool words = false;       // the output is colour 0 of a shader that writes it as RGBA8 words
    uint32_t writeBytes = 0;  // the written channels' bytes
  };
  void resolveSpanTargets();
  // The most spans shaded together.
  static constexpr int kBatchSpans = 4;
  // K spans of disjoint pixels, shaded together: span s has its top-left pixel at (qx[s], qy[s]) and the
  // lanes coverage[s].
  template <int K> struct SpanBatch {
    int qx[K], qy[K];
    uint32_t coverage[K];
  };
  // Always inlined into shadeSpan and shadeBlockInline: called, each would
  // pass its vectors of 8 or 16 lanes through memory on every span.
  template <int N, int K>
  [[gnu::always_inline]] inline void shadeSpans(const SpanBatch<K>& at, FragmentInput<Float<N>>* in,
                                                const Float<N>* z);
  template <int N>
  [[gnu::always_inline]] inline uint32_t testSpanDepth(int qx, int qy, Float<N> depth, uint32_t lanes);
  template <int N, int K>
  [[gnu::always_inline]] inline void writeSpanColors(const SpanBatch<K>& at, const uint32_t live[K],
                                                     const FragmentOutput<Float<N>>* out);
  // One span's writes to one target: its two rows of pixels start at row0 and row0 + pitch.
  template <int N>
  [[gnu::always_inline]] inline void writeTargetSpan(const SpanTarget& target, uint32_t* row0, size_t pitch,
                                                     uint32_t live, const FragmentOutput<Float<N>>& out);
  template <int N>
  [[gnu::always_inline]] inline void writeOverSpan(const SpanTarget& target, uint32_t* row0, size_t pitch,
                                                   uint32_t live, const Vec4<Float<N>>& color);

  const Framebuffer& fb_;
  const PipelineState& state_;
  const ShaderSet& shaders_;
  PipelineStats& stats_;
  float minDepth_, maxDepth_;
  int width_ = 0, height_ = 0;
  int samples_ = 1;
  // The spans' shader outputs, a batch's worth at each width, kept so that
  // each span clears only the colours it can read (a FragmentOutput is 2 KiB
  // at 16 lanes).
  std::array<FragmentOutput<Float<8>>, kBatchSpans> out8_;
  std::array<FragmentOutput<Float<16>>, kBatchSpans> out16_;
  // The colours a span resets, [0, clearedColors_): the bound targets', and [1] if a blend reads it
  // (the shader's entry resets colour 0 as color0Unorm8 where the shader writes it as words).
  int clearedColors_ = 0;
  // One span target, blending off, every channel written: a covered span's store is its words alone.
  bool wholeStore_ = false;
  SpanTarget spanTargets_[kMaxColorTargets];
  int spanTargetCount_ = 0;
  // The RGBA8 colour targets' and the depth buffer's words: the targets', or
  // tile memory's while a tile is rendered there.
  PixelWindow colorWindow_[kMaxColorTargets];
  PixelWindow depthWindow_;
  PixelWindow targetColor_[kMaxColorTargets], targetDepth_;  // the targets' own
  uint32_t tileColorSlots_ = 0;
  int tileX0_ = 0, tileY0_ = 0, tileX1_ = 0, tileY1_ = 0;  // the tile in tile memory (x1 > x0)
  bool tileDepthWritten_ = false;                          // it must be written back
  bool spanDepthFloat_ = false;       // D32 words: the float's bits after encodeDepth's clamp
  bool tracking_ = false;             // between beginDepthWrites and endDepthWrites
  BlockDepthWrites quadWrites_;       // the words written by quads and single pixels
  span::SpanDepthWrites spanWrites_;  // and by spans
  bool depthAccepted_ = false;
  bool fast_ = false;
  bool spans_ = false;
  bool hierarchicalZ_ = false;
  bool earlyTests_ = true;
  bool readsFragCoord_ = true;
  bool color0Unorm8_ = false;  // the shader writes colour 0 in FragmentOutput::color0Unorm8
  bool readsDepth_ = true;
  bool depthStencilActive_ = false;
  bool stencilActive_ = false;
  int colorTargets_ = 0;
};

}  // namespace tessera::output
