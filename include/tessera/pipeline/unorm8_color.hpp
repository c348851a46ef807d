// RGBA8 words: four UNorm8 channels packed in one 32-bit word per lane, r in the low byte. It is the form
// RGBA8_UNorm texels and RGBA8_UNorm colour targets store, and the one a fragment shader may write colour 0
// in (FragmentOutput::color0Unorm8), so that a texel that goes to the target unchanged is never converted
// to float and back.
//
// The two conversions are the pipeline's: a channel byte b reads as b / 255 (unorm8ToFloat, the float
// nearest it), and a colour target stores the value c as ColorTarget::write does: 0 for NaN and c <= 0,
// 255 from 1 up, else floor(255 c + 0.5). Storing a read byte gives it back (checked for all 256 by
// src/output/span_lanes_test.cpp), so packUnorm8(unpackUnorm8(w)) == w.
#pragma once

#include <bit>
#include <cstdint>

#include <tessera/math/functions.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/simd/lanes.hpp>

namespace tessera {

// The byte a UNorm8 target stores for c, per lane. Clamping 255 c + 0.5 to [0, 255] and truncating gives
// the rule's bytes: c <= 0 leaves at most 0.5, c >= 1 at least 255.5, and max(NaN, 0) is 0 (simd::max
// keeps its second operand unless the first is greater); in between, truncation is floor.
template <int N> [[gnu::always_inline]] inline simd::Int<N> unorm8Byte(simd::Float<N> c) {
  using F = simd::Float<N>;
  const F scaled = c * F(255.0f) + F(0.5f);
  return simd::toInt(simd::clamp(scaled, F(0.0f), F(255.0f)));
}

// The byte of a c known to lie in [0, 1 + 2^-22] (not NaN): 255 c + 0.5 then lies in [0.5, 256), where
// truncation alone gives unorm8Byte's byte (its clamp to 255 changes only values that truncate to 255).
template <int N> [[gnu::always_inline]] inline simd::Int<N> unorm8ByteInRange(simd::Float<N> c) {
  using F = simd::Float<N>;
  return simd::toInt(c * F(255.0f) + F(0.5f));
}

// The four channels of c as RGBA8 words, each byte by `byte` (unorm8Byte unless the caller knows the range).
template <int N, simd::Int<N> (*byte)(simd::Float<N>) = unorm8Byte<N>>
[[gnu::always_inline]] inline simd::Int<N> packUnorm8(const Vec4<simd::Float<N>>& c) {
  return byte(c.x) | (byte(c.y) << 8) | (byte(c.z) << 16) | (byte(c.w) << 24);
}

// Channel k (0 = r .. 3 = a) of RGBA8 words as floats: byte / 255.
template <int N>
[[gnu::always_inline]] inline simd::Float<N> unorm8Channel(const simd::Int<N>& words, int k) {
  return unorm8ToFloat(simd::toFloat((words >> (8 * k)) & simd::Int<N>(0xff)));
}

// The same for one plain word (the samplers' scalar lane type).
[[gnu::always_inline]] inline float unorm8Channel(int32_t word, int k) {
  return unorm8ToFloat(float((word >> (8 * k)) & 0xff));
}

// The four channels of RGBA8 words as floats.
template <int N> [[gnu::always_inline]] inline Vec4<simd::Float<N>> unpackUnorm8(const simd::Int<N>& words) {
  return {unorm8Channel(words, 0), unorm8Channel(words, 1), unorm8Channel(words, 2), unorm8Channel(words, 3)};
}
[[gnu::always_inline]] inline Vec4<float> unpackUnorm8(int32_t word) {
  return {unorm8Channel(word, 0), unorm8Channel(word, 1), unorm8Channel(word, 2), unorm8Channel(word, 3)};
}

}  // namespace tessera
