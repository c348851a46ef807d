// Loads of 32-bit words from per-lane offsets: texel words for the sampler,
// vertex clip codes for the front of setup.
#pragma once

#include <immintrin.h>

#include <cstdint>
#include <cstring>

#include <tessera/simd/lanes.hpp>

namespace tessera::simd {

// The 32-bit words at base + 4 index[i], each index[i] in [0, 2^31) (AVX2 gathers, where the build has them,
// take signed lanes; loads are exact either way).
template <int N> [[gnu::always_inline]] inline Int<N> gatherWords(const uint8_t* base, Int<N> index) {
#if defined(__AVX2__)
  using V = typename Int<N>::Vec;
  const auto* p = reinterpret_cast<const int*>(base);
  if constexpr (N == 4) return Int<N>::fromVector(V(_mm_i32gather_epi32(p, __m128i(index.v), 4)));
  if constexpr (N == 8) return Int<N>::fromVector(V(_mm256_i32gather_epi32(p, __m256i(index.v), 4)));
  if constexpr (N == 16) {
    using V8 = detail::VectorOf<int32_t, 8>;
    const V8 lo = V8(_mm256_i32gather_epi32(
        p, __m256i(__builtin_shufflevector(index.v, index.v, 0, 1, 2, 3, 4, 5, 6, 7)), 4));
    const V8 hi = V8(_mm256_i32gather_epi32(
        p, __m256i(__builtin_shufflevector(index.v, index.v, 8, 9, 10, 11, 12, 13, 14, 15)), 4));
    return Int<N>::fromVector(
        __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
  }
#endif
  Int<N> r;
  for (int i = 0; i < N; ++i) std::memcpy(&r.v[i], base + size_t(uint32_t(index[i])) * 4, 4);
  return r;
}

}  // namespace tessera::simd
