// Filtering of RGBA8 texels in 8.8 fixed point, on packed texel words (r in the low byte), for the
// sampler's RGBA8 lookups (sample.hpp, docs/adr/0012). A lerp of two texels with weight w / 256,
// w in [0, 255], is per channel
//   lerp(a, b, w) = (a (256 - w) + b w + 128) >> 8  =  a + floor(((b - a) w + 128) / 256),
// that is a + (b - a) w / 256 rounded to nearest (halves up), 8 bits again; lerp(a, a, w) = a. A
// bilinear lookup rounds after each of its three lerps, as llvmpipe's sampler and Direct3D's 8-bit
// sub-texel precision do.
//
// Arithmetic: a word's four channels are split into two words of two 16-bit fields each, the even
// channels (r, b) and the odd ones (g, a), each field holding 0..255. Where the build has a rounding
// high multiply of 16-bit lanes (PMULHRSW: SSSE3, AVX2, AVX-512BW) a lerp is a + ((b - a) 128 w + 2^14) >>
// 15, which is a + (((b - a) w + 128) >> 8) exactly: three operations a field vector, the difference signed
// (-255..255) and its product under 2^23. Elsewhere it is (a (256 - w) + b w + 128) >> 8 with plain 16-bit
// multiplies, every intermediate at most 255 * 256 + 128 < 2^16 so that no field carries into its
// neighbour; a plain int32 computes that with 32-bit operations and a mask. The two forms are the same
// integer (256 a is a multiple of 256), so every width gives the same bits.
#pragma once

#include <immintrin.h>

#include <bit>
#include <cstdint>

#include <tessera/simd/lanes.hpp>

namespace tessera::detail::tex {

// ---- the two-field words ----------------------------------------------------------------------------------
template <int N> using Fields16 = simd::detail::VectorOf<uint16_t, 2 * N>;
template <int N> [[gnu::always_inline]] inline Fields16<N> asFields(const simd::Int<N>& x) {
  return std::bit_cast<Fields16<N>>(x.v);
}
template <int N> [[gnu::always_inline]] inline simd::Int<N> fromFields(const Fields16<N>& f) {
  return simd::Int<N>::fromVector(std::bit_cast<typename simd::Int<N>::Vec>(f));
}

// Channels 0 and 2 (r, b) of each word, in the low bytes of its two 16-bit fields.
template <int N> [[gnu::always_inline]] inline simd::Int<N> evenChannels(const simd::Int<N>& w) {
  return w & simd::Int<N>(0x00ff00ff);
}
inline int32_t evenChannels(int32_t w) { return w & 0x00ff00ff; }

// Channels 1 and 3 (g, a) of each word, in the low bytes of its two 16-bit fields.
template <int N> [[gnu::always_inline]] inline simd::Int<N> oddChannels(const simd::Int<N>& w) {
  return fromFields<N>(asFields<N>(w) >> 8);
}
inline int32_t oddChannels(int32_t w) { return int32_t((uint32_t(w) >> 8) & 0x00ff00ffu); }

// The word whose channels are the fields of `even` (r, b) and `odd` (g, a).
template <int N>
[[gnu::always_inline]] inline simd::Int<N> joinChannels(const simd::Int<N>& even, const simd::Int<N>& odd) {
  return fromFields<N>(asFields<N>(even) | (asFields<N>(odd) << 8));
}
inline int32_t joinChannels(int32_t even, int32_t odd) {
  return int32_t(uint32_t(even) | (uint32_t(odd) << 8));
}

// A weight in both 16-bit fields of a word: w (0x10001).
template <class I> [[gnu::always_inline]] inline I bothFields(const I& w) { return w | (w << 16); }

// ---- the rounding high multiply --------------------------------------------------------------------------
// (x y + 2^14) >> 15 per signed 16-bit field (PMULHRSW), for the widths where the build has it: 4 lanes
// from SSSE3, 8 and 16 (as two halves without AVX-512BW) from AVX2.
template <int N>
inline constexpr bool kHasMulhrs =
#if defined(__AVX2__)
    N == 4 || N == 8 || N == 16;
#elif defined(__SSSE3__)
    N == 4;
#else
    false;
#endif

template <int N>
[[gnu::always_inline]] inline Fields16<N> mulhrs(const Fields16<N>& x, const Fields16<N>& y) {
  static_assert(kHasMulhrs<N>);
  if constexpr (N == 4) {
    return Fields16<4>(_mm_mulhrs_epi16(__m128i(x), __m128i(y)));
  } else if constexpr (N == 8) {
    return Fields16<8>(_mm256_mulhrs_epi16(__m256i(x), __m256i(y)));
  } else {
#if defined(__AVX512BW__)
    return Fields16<16>(_mm512_mulhrs_epi16(__m512i(x), __m512i(y)));
#else
    using Half = Fields16<8>;
    const Half lo =
        mulhrs<8>(__builtin_shufflevector(x, x, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15),
                  __builtin_shufflevector(y, y, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
    const Half hi = mulhrs<8>(
        __builtin_shufflevector(x, x, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31),
        __builtin_shufflevector(y, y, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31));
    return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18,
                                   19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31);
#endif
  }
}

// Whether lerps of the lane type I use mulhrs (a plain int32 never does).
template <class I> inline constexpr bool kMulhrsLerps = false;
template <int N> inline constexpr bool kMulhrsLerps<simd::Int<N>> = kHasMulhrs<N>;

// ---- lerps of packed RGBA8 words --------------------------------------------------------------------------
// The weights of one lerp, w / 256 for the second operand, in both fields of a word: 128 w for the
// rounding high multiply, else (256 - w) and w.
template <class I> struct Unorm8Weight {
  I first, second;  // first is unused with mulhrs
  [[gnu::always_inline]] explicit Unorm8Weight(const I& w) {
    if constexpr (kMulhrsLerps<I>) {
      second = bothFields(w << 7);
    } else {
      first = bothFields(I(256) - w);
      second = bothFields(w);
    }
  }
};

// Per field: (a (256 - w) + b w + 128) >> 8 with the weights k of w.
template <int N>
[[gnu::always_inline]] inline simd::Int<N> lerpFields(const simd::Int<N>& a, const simd::Int<N>& b,
                                                      const Unorm8Weight<simd::Int<N>>& k) {
  if constexpr (kMulhrsLerps<simd::Int<N>>) {
    return fromFields<N>(asFields<N>(a) + mulhrs<N>(asFields<N>(b) - asFields<N>(a), asFields<N>(k.second)));
  } else {
    const Fields16<N> sum =
        asFields<N>(a) * asFields<N>(k.first) + asFields<N>(b) * asFields<N>(k.second) + 128;
    return fromFields<N>(sum >> 8);
  }
}
inline int32_t lerpFields(int32_t a, int32_t b, const Unorm8Weight<int32_t>& k) {
  // One 32-bit product per operand holds both fields' products: neither reaches 2^16.
  const uint32_t sum = uint32_t(a) * (uint32_t(k.first) & 0xffffu) +
                       uint32_t(b) * (uint32_t(k.second) & 0xffffu) + 0x00800080u;
  return int32_t((sum >> 8) & 0x00ff00ffu);
}

// lerp(a, b, w) of every channel of the words a and b, w in [0, 255] per lane.
template <class I> [[gnu::always_inline]] inline I lerpUnorm8(const I& a, const I& b, const I& w) {
  const Unorm8Weight<I> k(w);
  return joinChannels(lerpFields(evenChannels(a), evenChannels(b), k),
                      lerpFields(oddChannels(a), oddChannels(b), k));
}

// The bilinear blend of four words (x0, y0), (x1, y0), (x0, y1), (x1, y1): along x with weight wx,
// then along y with wy, each lerp rounded to 8 bits.
template <class I>
[[gnu::always_inline]] inline I bilerpUnorm8(const I& t00, const I& t10, const I& t01, const I& t11,
                                             const I& wx, const I& wy) {
  const Unorm8Weight<I> kx(wx), ky(wy);
  const I even = lerpFields(lerpFields(evenChannels(t00), evenChannels(t10), kx),
                            lerpFields(evenChannels(t01), evenChannels(t11), kx), ky);
  const I odd = lerpFields(lerpFields(oddChannels(t00), oddChannels(t10), kx),
                           lerpFields(oddChannels(t01), oddChannels(t11), kx), ky);
  return joinChannels(even, odd);
}

}  // namespace tessera::detail::tex
