// The fast path's span step of FragmentBackend (shadeSpan), in a header so that
// the rasterizer's loop over a whole block can have it inlined.
#pragma once

#include <bit>
#include <limits>

#include "output/blend.hpp"
#include "output/fragment_backend.hpp"
#include "output/span_lanes.hpp"

namespace tessera::output {

template <int N>
inline void FragmentBackend::shadeSpanInline(int qx, int qy, uint32_t coverage, FragmentInput<Float<N>>& in,
                                             Float<N> z) {
  using F = Float<N>;
  using L = span::Lanes<N>;
  if (readsFragCoord_) {
    const bool openGL = state_.raster.convention == Convention::OpenGL;
    in.fragCoord.x = F(float(qx) + 0.5f) + L::offsetX();
    const F yImage = F(float(qy) + 0.5f) + L::offsetY();
    in.fragCoord.y = openGL ? F(float(height_)) - yImage : yImage;
  }
  in.convention = state_.raster.convention;
  z = simd::clamp(z, F(minDepth_), F(maxDepth_));

  uint32_t live = coverage;
  if (earlyTests_ && depthStencilActive_) {
    live = testSpanDepth<N>(qx, qy, z, live);
    if (!live) return;
  }

  // The reference path gives the shader a zeroed FragmentOutput; only the
  // colours read below (those of bound targets, and colours[1] for dual-source
  // blending; colour 0 as color0Unorm8 for a shader that declares kColor0Unorm8)
  // and the discard mask matter, so only they are reset.
  FragmentOutput<F>& out = [this]() -> FragmentOutput<F>& {
    if constexpr (N == 8) {
      return out8_;
    } else {
      return out16_;
    }
  }();
  if (clearsColor0_) out.colors[0] = Vec4<F>();
  for (int t = 1; t < clearedColors_; ++t) out.colors[size_t(t)] = Vec4<F>();
  if (color0Unorm8_) out.color0Unorm8 = simd::Int<N>(0);
  out.discarded = simd::MaskOf<F>();
  out.depth = readsDepth_ ? z : F(std::numeric_limits<float>::quiet_NaN());
  // Counted on either side of the call: two adjacent counters updated together become one vector add,
  // which takes three times the instructions of two scalar ones.
  stats_.quadsShaded += uint64_t(span::quadsWithLanes<N>(live));
  if constexpr (N == 8) {
    shaders_.table->fragment8(shaders_.fragmentShader, in, out);
  } else {
    shaders_.table->fragment16(shaders_.fragmentShader, in, out);
  }
  stats_.fragmentsShaded += uint64_t(std::popcount(live));

  if (!earlyTests_) {
    const uint32_t killed = live & simd::bits(out.discarded);
    stats_.fragmentsDiscarded += uint64_t(std::popcount(killed));
    live &= ~killed;
    const F fragDepth = shaders_.table->writesDepth ? simd::clamp(out.depth, F(minDepth_), F(maxDepth_)) : z;
    if (depthStencilActive_) live = testSpanDepth<N>(qx, qy, fragDepth, live);
  }
  if (!live) return;
  stats_.fragmentsPassed += uint64_t(std::popcount(live));
  writeSpanColors<N>(qx, qy, live, out);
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

// The span's colour writes: per lane the reference path's conversion, blend
// and write-mask merge of each target.
template <int N>
inline void FragmentBackend::writeSpanColors(int qx, int qy, uint32_t live,
                                             const FragmentOutput<Float<N>>& out) {
  using F = Float<N>;
  using L = span::Lanes<N>;
  constexpr uint32_t kAllLanes = (1u << N) - 1u;
  if (wholeStore_ && live == kAllLanes) {
    // The common opaque draw: one target, every byte of the span overwritten. Taken before the loop,
    // which would otherwise set up the blends' operands on every span.
    const SpanTarget& target = spanTargets_[0];
    const PixelWindow& pixels = colorWindow_[target.output];
    uint32_t* const row0 = pixels.at(qx, qy);
    L::scatter(
        row0, row0 + pixels.pitch,
        target.words ? span::asWords<N>(out.color0Unorm8) : span::pack<N>(out.colors[size_t(target.output)]));
    return;
  }
  const typename L::Words lanes = L::laneWords(live);
  for (int t = 0; t < spanTargetCount_; ++t) {
    const SpanTarget& target = spanTargets_[t];
    const PixelWindow& pixels = colorWindow_[target.output];
    uint32_t* const row0 = pixels.at(qx, qy);
    uint32_t* const row1 = row0 + pixels.pitch;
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
      continue;
    }
    Vec4<F> color = out.colors[size_t(target.output)];
    if (target.blend == SpanTarget::Blend::Off && live == kAllLanes && target.writeBytes == ~0u) {
      // Every byte of the span is overwritten: the stored words are not needed.
      L::scatter(row0, row1, span::pack<N>(color));
      continue;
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
      if (target.blend == SpanTarget::Blend::Over) {
        // blend() with factors (SrcAlpha or One, OneMinusSrcAlpha) and Add:
        // the same products and sums (a factor of one multiplies exactly).
        const F one(1.0f);
        const F a = s.src.w, inverse = one - a;
        const F colorFactor = target.overColorByAlpha ? a : one;
        const F alphaFactor = target.overAlphaByAlpha ? a : one;
        color = {s.src.x * colorFactor + s.dst.x * inverse, s.src.y * colorFactor + s.dst.y * inverse,
                 s.src.z * colorFactor + s.dst.z * inverse, s.src.w * alphaFactor + s.dst.w * inverse};
        // With both factors in [0, 1] that sum to one, each rounded term is at
        // most its factor, and their sum at most fl(a + fl(1 - a)) <= 1 + 2^-23
        // (no NaN: the source is clamped, the destination read from bytes):
        // the pack needs no clamp. A colour by one (premultiplied) can exceed 1.
        packed = target.overColorByAlpha ? span::packInRange<N>(color) : span::pack<N>(color);
      } else {
        if (target.src1) s.src1 = span::clamp01(out.colors[1]);
        if (target.constant) {
          const Vec4f& k = state_.blend.constant;
          s.constant = span::clamp01(Vec4<F>(k.x, k.y, k.z, k.w));
        }
        color = blend(state_.blend.targets[size_t(target.output)], s);
        packed = span::pack<N>(color);
      }
    }
    // Masked channels and lanes keep the stored bytes.
    const typename L::Words write = lanes & target.writeBytes;
    L::scatter(row0, row1, (packed & write) | (old & ~write));
  }
}

}  // namespace tessera::output
