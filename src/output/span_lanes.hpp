// Lane layout of the fast path's spans: N / 4 quads side by side in a strip
// two pixels high, lanes 4q..4q+3 being quad q's pixels (0,0) (1,0) (0,1)
// (1,1). Gathers the strip's 32-bit words (depth words or RGBA8 pixels) from
// its two rows into lane order and scatters them back, and does per lane what
// the reference path does per pixel: depth encoding and comparison, the
// RGBA8 conversions (for any N: the quad path uses them at N = 4).
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#if defined(__BMI2__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

#include <tessera/math/functions.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/state.hpp>
#include <tessera/pipeline/unorm8_color.hpp>
#include <tessera/simd/lanes.hpp>

#include "output/hierarchical_z.hpp"

namespace tessera::output::span {

template <int N> struct Lanes {
  static_assert(N == 8 || N == 16, "spans of 2 or 4 quads");
  using Words = simd::detail::VectorOf<uint32_t, N>;
  using Ints = simd::detail::VectorOf<int32_t, N>;
  using Row = simd::detail::VectorOf<uint32_t, N / 2>;  // the strip's words in one row

  // Pixel offsets of lane i from the strip's top-left pixel.
  static constexpr int laneX(int i) { return 2 * (i / 4) + (i & 1); }
  static constexpr int laneY(int i) { return (i >> 1) & 1; }
  static Float<N> offsetX() {
    Float<N> r;
    for (int i = 0; i < N; ++i) r.set(i, float(laneX(i)));
    return r;
  }
  static Float<N> offsetY() {
    Float<N> r;
    for (int i = 0; i < N; ++i) r.set(i, float(laneY(i)));
    return r;
  }

  static Words gather(const uint32_t* row0, const uint32_t* row1) {
    Row a, b;
    std::memcpy(&a, row0, sizeof(Row));
    std::memcpy(&b, row1, sizeof(Row));
    if constexpr (N == 8) {
      return __builtin_shufflevector(a, b, 0, 1, 4, 5, 2, 3, 6, 7);
    } else {
      return __builtin_shufflevector(a, b, 0, 1, 8, 9, 2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15);
    }
  }
  static void scatter(uint32_t* row0, uint32_t* row1, Words w) {
    Row a, b;
    if constexpr (N == 8) {
      a = __builtin_shufflevector(w, w, 0, 1, 4, 5);
      b = __builtin_shufflevector(w, w, 2, 3, 6, 7);
    } else {
      a = __builtin_shufflevector(w, w, 0, 1, 4, 5, 8, 9, 12, 13);
      b = __builtin_shufflevector(w, w, 2, 3, 6, 7, 10, 11, 14, 15);
    }
    std::memcpy(row0, &a, sizeof(Row));
    std::memcpy(row1, &b, sizeof(Row));
  }

  // All-ones words in the lanes set in `bits`.
  static Words laneWords(uint32_t bits) {
#if defined(__AVX512DQ__) && defined(__AVX512VL__)
    // One instruction from a mask register.
    if constexpr (N == 16) {
      return Words(_mm512_movm_epi32(__mmask16(bits)));
    } else {
      return Words(_mm256_movm_epi32(__mmask8(bits)));
    }
#else
    Words iota;
    for (int i = 0; i < N; ++i) iota[i] = uint32_t(i);
    return -((Words{} + bits) >> iota & 1u);
#endif
  }
  static Words select(uint32_t bits, Words a, Words b) {
    const Words m = laneWords(bits);
    return (a & m) | (b & ~m);
  }
  // The lanes' top bits.
  static uint32_t bitsOf(Words mask) {
#if defined(__AVX512DQ__) && defined(__AVX512VL__)
    if constexpr (N == 16) {
      return uint32_t(_mm512_movepi32_mask(__m512i(mask)));
    } else {
      return uint32_t(_mm256_movepi32_mask(__m256i(mask)));
    }
#else
    uint32_t r = 0;
    for (int i = 0; i < N; ++i) r |= (mask[i] >> 31) << i;
    return r;
#endif
  }
};

// DepthStencilTarget::encodeDepth per lane for the D32 float formats:
// encodeDepth's clamp (NaN and -0 to +0, at most 1), then the float's bits.
template <int N> typename Lanes<N>::Words floatDepthWords(Float<N> z) {
  typename Lanes<N>::Words w;
  const Float<N> zero(0.0f), one(1.0f);
  // max(z, 0) is z > 0 ? z : 0, and min(1, c) is 1 < c ? 1 : c.
  const Float<N> c = simd::min(one, simd::max(z, zero));
  std::memcpy(&w, &c.v, sizeof(w));
  return w;
}

// DepthStencilTarget::encodeDepth per lane.
template <int N> typename Lanes<N>::Words depthWords(const DepthStencilTarget& ds, Float<N> z) {
  typename Lanes<N>::Words w;
  if (ds.format() == DepthFormat::D32_Float || ds.format() == DepthFormat::D32_Float_S8_UInt) {
    w = floatDepthWords<N>(z);
  } else {
    for (int i = 0; i < N; ++i) w[i] = ds.encodeDepth(z[i]);
  }
  return w;
}

// Lanes where `incoming OP stored` holds, as bits.
template <int N> uint32_t compareWords(CompareOp op, typename Lanes<N>::Words a, typename Lanes<N>::Words b) {
  using W = typename Lanes<N>::Words;
  W m{};
  switch (op) {
    case CompareOp::Never: return 0;
    case CompareOp::Less: m = W(a < b); break;
    case CompareOp::Equal: m = W(a == b); break;
    case CompareOp::LessOrEqual: m = W(a <= b); break;
    case CompareOp::Greater: m = W(a > b); break;
    case CompareOp::NotEqual: m = W(a != b); break;
    case CompareOp::GreaterOrEqual: m = W(a >= b); break;
    case CompareOp::Always: return N == 32 ? ~0u : (1u << N) - 1u;
  }
  return Lanes<N>::bitsOf(m);
}

// The depth words the spans write into one block, kept lane-wise (8 lanes)
// while the block is shaded and reduced to a BlockDepthWrites once, at its
// end: a reduction across lanes per span would cost more than the span's
// depth test.
struct SpanDepthWrites {
  using Row = BlockRowWords;
  Row lo, hi;
  uint64_t pixels = 0;
  SpanDepthWrites() : lo(Row{} + ~0u), hi(Row{}) {}

  // The words of lanes `bits` of the span at (qx, qy), and their pixels in
  // the 8x8 block.
  template <int N>
  [[gnu::always_inline]] void add(uint32_t bits, typename Lanes<N>::Words words, int qx, int qy) {
    using L = Lanes<N>;
    const typename L::Words l = L::select(bits, words, typename L::Words{} + ~0u);
    const typename L::Words h = L::select(bits, words, typename L::Words{});
    if constexpr (N == 16) {
      const Row a = __builtin_shufflevector(l, l, 0, 1, 2, 3, 4, 5, 6, 7);
      const Row b = __builtin_shufflevector(l, l, 8, 9, 10, 11, 12, 13, 14, 15);
      const Row c = __builtin_shufflevector(h, h, 0, 1, 2, 3, 4, 5, 6, 7);
      const Row d = __builtin_shufflevector(h, h, 8, 9, 10, 11, 12, 13, 14, 15);
      lo = lo < a ? lo : a;
      lo = lo < b ? lo : b;
      hi = hi > c ? hi : c;
      hi = hi > d ? hi : d;
    } else {
      lo = lo < l ? lo : l;
      hi = hi > h ? hi : h;
    }
    // Quad q's lanes 4q, 4q + 1 (top row) and 4q + 2, 4q + 3 (bottom row).
    uint32_t top, bottom;
#if defined(__BMI2__)
    constexpr uint32_t kTop = N == 8 ? 0x33u : 0x3333u;
    top = _pext_u32(bits, kTop);
    bottom = _pext_u32(bits, kTop << 2);
#else
    top = bottom = 0;
    for (int q = 0; q < N / 4; ++q) {
      top |= ((bits >> (4 * q)) & 3u) << (2 * q);
      bottom |= ((bits >> (4 * q + 2)) & 3u) << (2 * q);
    }
#endif
    // qx, qy >= 0: the masks are their remainders by 8 (a signed % is longer).
    const int shift = (qy & (kBlockSize - 1)) * kBlockSize + (qx & (kBlockSize - 1));
    pixels |= (uint64_t(top) | uint64_t(bottom) << kBlockSize) << shift;
  }

  // The range of every word added and their pixels; nothing added: none.
  BlockDepthWrites reduce() const {
    const DepthBounds range = laneRange(lo, hi);
    BlockDepthWrites w;
    w.lo = range.lo;
    w.hi = range.hi;
    w.pixels = pixels;
    return w;
  }
};

template <int N> uint32_t quadsWithLanes(uint32_t bits) {
  // Bit 4q of `any` is set where quad q has a lane.
  const uint32_t any = (bits | bits >> 1 | bits >> 2 | bits >> 3) & (N == 8 ? 0x11u : 0x1111u);
  return uint32_t(std::popcount(any));
}

template <class F> Vec4<F> clamp01(const Vec4<F>& c) {
  const F zero(0.0f), one(1.0f);
  return {simd::clamp(c.x, zero, one), simd::clamp(c.y, zero, one), simd::clamp(c.z, zero, one),
          simd::clamp(c.w, zero, one)};
}

// The RGBA8 conversions per lane, for any N (the quad path uses N = 4).
template <int N> using WordsOf = simd::detail::VectorOf<uint32_t, N>;

// The conversions of pipeline/unorm8_color.hpp on the spans' raw word vectors (inlined: a call would
// pass the colour through memory).
template <int N> [[gnu::always_inline]] inline simd::Int<N> asInt(WordsOf<N> w) {
  return simd::Int<N>::fromVector(std::bit_cast<typename simd::Int<N>::Vec>(w));
}
template <int N> [[gnu::always_inline]] inline WordsOf<N> asWords(simd::Int<N> w) {
  return std::bit_cast<WordsOf<N>>(w.v);
}

// Channel c of RGBA8 pixels as floats: byte / 255.0f (ColorTarget::read), the same bits without the
// division.
template <int N> [[gnu::always_inline]] inline Float<N> channel(WordsOf<N> w, int c) {
  return unorm8Channel(asInt<N>(w), c);
}

// ColorTarget::write's float -> UNorm8 rule per lane (unorm8Byte), four channels to a word.
template <int N> [[gnu::always_inline]] inline WordsOf<N> pack(const Vec4<Float<N>>& c) {
  return asWords<N>(packUnorm8<N>(c));
}
// pack of four channels that each lie in [0, 1 + 2^-22] (unorm8ByteInRange).
template <int N> [[gnu::always_inline]] inline WordsOf<N> packInRange(const Vec4<Float<N>>& c) {
  return asWords<N>(packUnorm8<N, unorm8ByteInRange<N>>(c));
}

}  // namespace tessera::output::span
