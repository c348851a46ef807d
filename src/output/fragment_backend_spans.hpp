// The fast path's span steps of FragmentBackend (shadeSpan, shadeBlockInline),
// in a header so that the rasterizer's function for whole blocks can have them
// inlined.
#pragma once

#include <bit>
#include <limits>

#include "output/blend.hpp"
#include "output/fragment_backend.hpp"
#include "output/span_lanes.hpp"

namespace tessera::output {

template <int N>
inline void FragmentBackend::shadeBlockInline(int bx, int by, FragmentInput<Float<N>>* in,
                                              const Float<N>* z) {
  // Batches of four spans (the block's rows at 16 lanes, two rows at 8): measured, eight spans of 8 lanes
  // at once ran 1.1x slower than one at a time, four at once no slower.
  constexpr int K = kBatchSpans;
  static_assert(kBlockSpans<N> % K == 0, "whole batches");
  for (int first = 0; first < kBlockSpans<N>; first += K) {
    SpanBatch<K> at;
    for (int s = 0; s < K; ++s) {
      at.qx[s] = blockSpanX<N>(bx, first + s);
      at.qy[s] = blockSpanY<N>(by, first + s);
      at.coverage[s] = (1u << N) - 1u;
    }
    shadeSpans<N, K>(at, in + first, z + first);
  }
}

// Each step runs over the batch's spans before the next: the spans' pixels are
// disjoint, so the order changes no pixel and no counter, and the shader runs
// in one call, where the values it needs stay in registers.
template <int N, int K>
inline void FragmentBackend::shadeSpans(const SpanBatch<K>& at, FragmentInput<Float<N>>* in,
                                        const Float<N>* zIn) {
  using F = Float<N>;
  using L = span::Lanes<N>;
  static_assert(K <= kBatchSpans, "a batch is at most kBatchSpans spans");
  constexpr uint32_t kAllLanes = (1u << N) - 1u;
  F z[K];
  uint32_t live[K];
  uint32_t shaded = 0;  // bit s: span s has live lanes
  // The small loops over the batch are unrolled: a span's values stay in registers, and the constants are
  // set up once for the batch. (The colour writes' loop is not: see writeSpanColors.) The state is read
  // into locals: the stores to the inputs might alias the members, which would be read again per span.
  const Convention convention = state_.raster.convention;
  const bool readsFragCoord = readsFragCoord_, earlyDepth = earlyTests_ && depthStencilActive_;
  const F minDepth(minDepth_), maxDepth(maxDepth_);
#pragma GCC unroll 8
  for (int s = 0; s < K; ++s) {
    if (readsFragCoord) {
      in[s].fragCoord.x = F(float(at.qx[s]) + 0.5f) + L::offsetX();
      const F yImage = F(float(at.qy[s]) + 0.5f) + L::offsetY();
      in[s].fragCoord.y = convention == Convention::OpenGL ? F(float(height_)) - yImage : yImage;
    }
    in[s].convention = convention;
    z[s] = simd::clamp(zIn[s], minDepth, maxDepth);
    live[s] = at.coverage[s];
    if (earlyDepth) live[s] = testSpanDepth<N>(at.qx[s], at.qy[s], z[s], live[s]);
    if (live[s]) shaded |= 1u << s;
  }
  if (!shaded) return;

  // The reference path gives the shader a zeroed FragmentOutput; only the
  // colours read below (those of bound targets, and colours[1] for dual-source
  // blending) and the discard mask matter, and the shader's entry resets them.
  FragmentOutput<F>* const out = [this]() {
    if constexpr (N == 8) {
      return out8_.data();
    } else {
      return out16_.data();
    }
  }();
  uint64_t quads = 0, fragments = 0;
#pragma GCC unroll 8
  for (int s = 0; s < K; ++s) {
    if (!live[s]) continue;
    out[s].depth = readsDepth_ ? z[s] : F(std::numeric_limits<float>::quiet_NaN());
    quads += uint64_t(live[s] == kAllLanes ? N / 4 : span::quadsWithLanes<N>(live[s]));
    fragments += uint64_t(std::popcount(live[s]));
  }
  // Counted on either side of the call: two adjacent counters updated together become one vector add,
  // which takes three times the instructions of two scalar ones.
  stats_.quadsShaded += quads;
  if constexpr (N == 8) {
    shaders_.table->fragment8(shaders_.fragmentShader, in, out, shaded, clearedColors_);
  } else {
    shaders_.table->fragment16(shaders_.fragmentShader, in, out, shaded, clearedColors_);
  }
  stats_.fragmentsShaded += fragments;

  uint64_t passed = 0;
  if (earlyTests_) {
    // The lanes the tests passed are those shaded.
#pragma GCC unroll 8
    for (int s = 0; s < K; ++s) passed += uint64_t(std::popcount(live[s]));
  } else {
#pragma GCC unroll 8
    for (int s = 0; s < K; ++s) {
      if (!live[s]) continue;
      const uint32_t killed = live[s] & simd::bits(out[s].discarded);
      stats_.fragmentsDiscarded += uint64_t(std::popcount(killed));
      live[s] &= ~killed;
      const F fragDepth =
          shaders_.table->writesDepth ? simd::clamp(out[s].depth, F(minDepth_), F(maxDepth_)) : z[s];
      if (depthStencilActive_) live[s] = testSpanDepth<N>(at.qx[s], at.qy[s], fragDepth, live[s]);
      passed += uint64_t(std::popcount(live[s]));
    }
  }
  if (!passed) return;
  stats_.fragmentsPassed += passed;
  writeSpanColors<N, K>(at, live, out);
}

// The span's depth test and write (no stencil on spans): returns the lanes
// of `lanes` that pass.
template <int N>
inline uint32_t FragmentBackend::testSpanDepth(int qx, int qy, Float<N> depth, uint32_t lanes) {
  using L = span::Lanes<N>;
  uint32_t* const row0 = depthWindow_.at(qx, qy);
  uint32_t* const row1 = row0 + depthWindow_.pitch;
  const typename L::Words word =
      spanDepthFloat_ ? span::floatDepthWords<N>(depth) : span::depthWords<N>(*fb_.depthStencil, depth);
  constexpr uint32_t kAllLanes = (1u << N) - 1u;
  if (depthAccepted_ && lanes == kAllLanes) {
    // Every lane passes and is written: the stored words are not needed.
    if (state_.depth.writeEnable) {
      L::scatter(row0, row1, word);
      if (tracking_) spanWrites_.add<N>(lanes, word, qx, qy);
    }
    return lanes;
  }
  const typename L::Words stored = L::gather(row0, row1);
  const uint32_t pass =
      depthAccepted_ ? lanes : span::compareWords<N>(state_.depth.compare, word, stored) & lanes;
  stats_.depthFailed += uint64_t(std::popcount(lanes & ~pass));
  if (state_.depth.writeEnable && pass) {
    const typename L::Words written = L::select(pass, word, stored);
    L::scatter(row0, row1, written);
    if (tracking_) spanWrites_.add<N>(pass, word, qx, qy);
  }
  return pass;
}

// The spans' colour writes: per lane the reference path's conversion, blend
// and write-mask merge of each target. Target by target, so that a target's
// constants and branches are set up once for the batch.
template <int N, int K>
inline void FragmentBackend::writeSpanColors(const SpanBatch<K>& at, const uint32_t live[K],
                                             const FragmentOutput<Float<N>>* out) {
  using L = span::Lanes<N>;
  constexpr uint32_t kAllLanes = (1u << N) - 1u;
  uint32_t pending = 0;  // bit s: span s has lanes to write
#pragma GCC unroll 8
  for (int s = 0; s < K; ++s) {
    if (wholeStore_ && live[s] == kAllLanes) {
      // The common opaque draw: one target, every byte of the span overwritten.
      const SpanTarget& target = spanTargets_[0];
      const PixelWindow& pixels = colorWindow_[target.output];
      uint32_t* const row0 = pixels.at(at.qx[s], at.qy[s]);
      L::scatter(row0, row0 + pixels.pitch,
                 target.words ? span::asWords<N>(out[s].color0Unorm8)
                              : span::pack<N>(out[s].colors[size_t(target.output)]));
    } else if (live[s]) {
      pending |= 1u << s;
    }
  }
  if (!pending) return;
  for (int t = 0; t < spanTargetCount_; ++t) {
    // Copies: the pixel stores may alias the members, which would be reloaded for every span.
    const SpanTarget target = spanTargets_[t];
    const PixelWindow pixels = colorWindow_[target.output];
    // The spans' first rows in an unrolled pass, where a block's rows are found an add apart (the loops
    // below index the spans, which would compute each from its coordinates).
    uint32_t* row[K];
#pragma GCC unroll 8
    for (int s = 0; s < K; ++s) row[s] = pixels.at(at.qx[s], at.qy[s]);
    // Not unrolled: K copies of a blend's code would not stay in the instruction cache. The "over" blend
    // of float colours (W2's) has a loop of its own, which tests none of the target's state per span.
    if (target.blend == SpanTarget::Blend::Over && !target.words) {
#pragma GCC unroll 1
      for (int s = 0; s < K; ++s) {
        if ((pending >> s) & 1u)
          writeOverSpan<N>(target, row[s], pixels.pitch, live[s], out[s].colors[size_t(target.output)]);
      }
    } else {
#pragma GCC unroll 1
      for (int s = 0; s < K; ++s) {
        if ((pending >> s) & 1u) writeTargetSpan<N>(target, row[s], pixels.pitch, live[s], out[s]);
      }
    }
  }
}

// blend() with the factors (SrcAlpha or One, OneMinusSrcAlpha) and Add: the
// same products and sums (a factor of one multiplies exactly), for the lanes
// `live` of a span.
template <int N>
inline void FragmentBackend::writeOverSpan(const SpanTarget& target, uint32_t* row0, size_t pitch,
                                           uint32_t live, const Vec4<Float<N>>& color) {
  using F = Float<N>;
  using L = span::Lanes<N>;
  uint32_t* const row1 = row0 + pitch;
  const typename L::Words old = L::gather(row0, row1);
  const Vec4<F> src = span::clamp01(color);
  const Vec4<F> dst = {span::channel<N>(old, 0), span::channel<N>(old, 1), span::channel<N>(old, 2),
                       span::channel<N>(old, 3)};
  const F one(1.0f);
  const F a = src.w, inverse = one - a;
  const F colorFactor = target.overColorByAlpha ? a : one;
  const F alphaFactor = target.overAlphaByAlpha ? a : one;
  const Vec4<F> blended = {src.x * colorFactor + dst.x * inverse, src.y * colorFactor + dst.y * inverse,
                           src.z * colorFactor + dst.z * inverse, src.w * alphaFactor + dst.w * inverse};
  // With both factors in [0, 1] that sum to one, each rounded term is at
  // most its factor, and their sum at most fl(a + fl(1 - a)) <= 1 + 2^-23
  // (no NaN: the source is clamped, the destination read from bytes):
  // the pack needs no clamp. A colour by one (premultiplied) can exceed 1.
  const typename L::Words packed =
      target.overColorByAlpha ? span::packInRange<N>(blended) : span::pack<N>(blended);
  // Masked channels and lanes keep the stored bytes.
  const typename L::Words write = L::laneWords(live) & target.writeBytes;
  L::scatter(row0, row1, (packed & write) | (old & ~write));
}

// One span's writes to one target.
template <int N>
inline void FragmentBackend::writeTargetSpan(const SpanTarget& target, uint32_t* row0, size_t pitch,
                                             uint32_t live, const FragmentOutput<Float<N>>& out) {
  using F = Float<N>;
  using L = span::Lanes<N>;
  constexpr uint32_t kAllLanes = (1u << N) - 1u;
  uint32_t* const row1 = row0 + pitch;
  const typename L::Words lanes = L::laneWords(live);
  if (target.words && target.blend == SpanTarget::Blend::Off) {
    // Colour 0 of a shader that writes it as RGBA8 words: stored as they are (the bytes pack() gives for
    // their floats).
    const typename L::Words words = span::asWords<N>(out.color0Unorm8);
    if (live == kAllLanes && target.writeBytes == ~0u) {
      L::scatter(row0, row1, words);
    } else {
      const typename L::Words write = lanes & target.writeBytes;
      L::scatter(row0, row1, (words & write) | (L::gather(row0, row1) & ~write));
    }
    return;
  }
  Vec4<F> color = out.colors[size_t(target.output)];
  if (target.blend == SpanTarget::Blend::Off && live == kAllLanes && target.writeBytes == ~0u) {
    // Every byte of the span is overwritten: the stored words are not needed.
    L::scatter(row0, row1, span::pack<N>(color));
    return;
  }
  if (target.blend == SpanTarget::Blend::Over) {
    // Colour 0 as RGBA8 words is blended as the floats it stands for.
    writeOverSpan<N>(target, row0, pitch, live, target.words ? unpackUnorm8(out.color0Unorm8) : color);
    return;
  }
  const typename L::Words old = L::gather(row0, row1);
  typename L::Words packed;
  if (target.blend == SpanTarget::Blend::Off) {
    packed = span::pack<N>(color);
  } else {
    if (target.words) color = unpackUnorm8(out.color0Unorm8);  // blended as the floats it stands for
    BlendSources<F> s;
    s.src = span::clamp01(color);
    s.dst = {span::channel<N>(old, 0), span::channel<N>(old, 1), span::channel<N>(old, 2),
             span::channel<N>(old, 3)};
    if (target.src1) s.src1 = span::clamp01(out.colors[1]);
    if (target.constant) {
      const Vec4f& k = state_.blend.constant;
      s.constant = span::clamp01(Vec4<F>(k.x, k.y, k.z, k.w));
    }
    color = blend(state_.blend.targets[size_t(target.output)], s);
    packed = span::pack<N>(color);
  }
  // Masked channels and lanes keep the stored bytes.
  const typename L::Words write = lanes & target.writeBytes;
  L::scatter(row0, row1, (packed & write) | (old & ~write));
}

}  // namespace tessera::output
