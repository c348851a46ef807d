// SIMD lane types: the one shader model of every stage.
//
// A shader is a template over a float lane type F. The reference path runs it
// with F = Float<1> (vertices) and F = Float<4> (one 2x2 fragment quad); the
// fast path runs the same source with 8 or 16 lanes. Every operation here is
// element-wise IEEE-754 single precision (add, sub, mul, div and sqrt are
// correctly rounded; min/max/select are defined by comparisons), so a lane
// computes the same bits whatever the width. The project builds with
// -ffp-contract=off: a*b+c is never fused behind the programmer's back.
//
// The storage is a GCC/Clang vector extension; the compiler lowers it to
// SSE/AVX/AVX-512 registers where the target has them, and to scalar code
// where it does not, without changing results.
//
// Quad layout (fragment shading): lanes 4k..4k+3 hold one 2x2 pixel quad as
// (x, y) = (0, 0), (1, 0), (0, 1), (1, 1) in image space (y down).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace tessera::simd {

template <int N> struct Int;
template <int N> struct Mask;

// Whether Mask<16> lives in an AVX-512 mask register (one bit a lane) rather than in a vector of lanes.
// GCC does not keep a compare's result in a mask register on its own: a vector mask costs a conversion
// to a vector and back before every any() or all(), and a blend instead of a masked move.
#if defined(__AVX512F__)
inline constexpr bool kMaskRegisters16 = true;
#else
inline constexpr bool kMaskRegisters16 = false;
#endif

namespace detail {
// Vector-extension types need a concrete size, so each width is spelled out.
template <class T, int N> struct VectorType;
#define TESSERA_VECTOR_TYPE(T, N) \
  template <> struct VectorType<T, N> { typedef T type __attribute__((vector_size(N * sizeof(T)))); };
TESSERA_VECTOR_TYPE(float, 1)
TESSERA_VECTOR_TYPE(float, 4)
TESSERA_VECTOR_TYPE(float, 8)
TESSERA_VECTOR_TYPE(float, 16)
TESSERA_VECTOR_TYPE(int32_t, 1)
TESSERA_VECTOR_TYPE(int32_t, 4)
TESSERA_VECTOR_TYPE(int32_t, 8)
TESSERA_VECTOR_TYPE(int32_t, 16)
TESSERA_VECTOR_TYPE(uint8_t, 8)
TESSERA_VECTOR_TYPE(uint16_t, 2)
TESSERA_VECTOR_TYPE(uint16_t, 8)
TESSERA_VECTOR_TYPE(uint16_t, 16)
TESSERA_VECTOR_TYPE(uint16_t, 32)
TESSERA_VECTOR_TYPE(uint32_t, 4)
TESSERA_VECTOR_TYPE(uint32_t, 8)
TESSERA_VECTOR_TYPE(uint32_t, 16)
TESSERA_VECTOR_TYPE(int64_t, 4)
TESSERA_VECTOR_TYPE(int64_t, 8)
TESSERA_VECTOR_TYPE(int64_t, 16)
TESSERA_VECTOR_TYPE(double, 1)
TESSERA_VECTOR_TYPE(double, 4)
TESSERA_VECTOR_TYPE(double, 8)
TESSERA_VECTOR_TYPE(double, 16)
#undef TESSERA_VECTOR_TYPE
template <class T, int N> using VectorOf = typename VectorType<T, N>::type;
}  // namespace detail

// Comparison `op` of two Lanes (Float or Int): under AVX-512, 16 lanes compare straight into a mask register
// (`compare16` with `predicate`, the C operator's: ordered, but unordered for !=, so the lanes come out
// the same); other widths compare vectors.
#if defined(__AVX512F__)
#define TESSERA_LANE_COMPARE(Lanes, op, compare16, Register, predicate)             \
  friend Mask<N> operator op(Lanes a, Lanes b) {                                    \
    if constexpr (N == 16)                                                          \
      return Mask<N>::fromBits(compare16(Register(a.v), Register(b.v), predicate)); \
    else                                                                            \
      return Mask<N>::fromVector(a.v op b.v);                                       \
  }
#else
#define TESSERA_LANE_COMPARE(Lanes, op, compare16, Register, predicate) \
  friend Mask<N> operator op(Lanes a, Lanes b) { return Mask<N>::fromVector(a.v op b.v); }
#endif

// N lanes of float.
template <int N> struct Float {
  static_assert(N == 1 || N == 4 || N == 8 || N == 16, "supported lane counts: 1, 4, 8, 16");
  using Vec = detail::VectorOf<float, N>;
  using MaskType = Mask<N>;
  using IntType = Int<N>;
  static constexpr int kLanes = N;

  Vec v;

  Float() : v(Vec{}) {}
  // Broadcasting a scalar is the common case. s - 0 is s for every float,
  // -0 and NaN included, so the compiler drops the subtraction (0 + s would
  // turn -0 into +0, and cost an add per broadcast).
  Float(float s) : v(s - Vec{}) {}  // NOLINT
  static Float fromVector(Vec x) {
    Float f;
    f.v = x;
    return f;
  }
  static Float load(const float* p) {
    Float f;
    std::memcpy(&f.v, p, sizeof(Vec));
    return f;
  }
  void store(float* p) const { std::memcpy(p, &v, sizeof(Vec)); }

  float operator[](int i) const { return v[i]; }
  void set(int i, float x) { v[i] = x; }

  friend Float operator+(Float a, Float b) { return fromVector(a.v + b.v); }
  friend Float operator-(Float a, Float b) { return fromVector(a.v - b.v); }
  friend Float operator*(Float a, Float b) { return fromVector(a.v * b.v); }
  friend Float operator/(Float a, Float b) { return fromVector(a.v / b.v); }
  friend Float operator-(Float a) { return fromVector(-a.v); }
  Float& operator+=(Float b) { return *this = *this + b; }
  Float& operator-=(Float b) { return *this = *this - b; }
  Float& operator*=(Float b) { return *this = *this * b; }
  Float& operator/=(Float b) { return *this = *this / b; }

  TESSERA_LANE_COMPARE(Float, <, _mm512_cmp_ps_mask, __m512, _CMP_LT_OS)
  TESSERA_LANE_COMPARE(Float, <=, _mm512_cmp_ps_mask, __m512, _CMP_LE_OS)
  TESSERA_LANE_COMPARE(Float, >, _mm512_cmp_ps_mask, __m512, _CMP_GT_OS)
  TESSERA_LANE_COMPARE(Float, >=, _mm512_cmp_ps_mask, __m512, _CMP_GE_OS)
  TESSERA_LANE_COMPARE(Float, ==, _mm512_cmp_ps_mask, __m512, _CMP_EQ_OQ)
  TESSERA_LANE_COMPARE(Float, !=, _mm512_cmp_ps_mask, __m512, _CMP_NEQ_UQ)
};

// N lanes of int32 (two's complement, wrapping arithmetic is not relied on).
template <int N> struct Int {
  using Vec = detail::VectorOf<int32_t, N>;
  static constexpr int kLanes = N;
  Vec v;

  Int() : v(Vec{}) {}
  Int(int32_t s) : v(Vec{} + s) {}  // NOLINT
  static Int fromVector(Vec x) {
    Int r;
    r.v = x;
    return r;
  }
  int32_t operator[](int i) const { return v[i]; }
  void set(int i, int32_t x) { v[i] = x; }

  friend Int operator+(Int a, Int b) { return fromVector(a.v + b.v); }
  friend Int operator-(Int a, Int b) { return fromVector(a.v - b.v); }
  friend Int operator*(Int a, Int b) { return fromVector(a.v * b.v); }
  friend Int operator&(Int a, Int b) { return fromVector(a.v & b.v); }
  friend Int operator|(Int a, Int b) { return fromVector(a.v | b.v); }
  friend Int operator^(Int a, Int b) { return fromVector(a.v ^ b.v); }
  friend Int operator<<(Int a, int s) { return fromVector(a.v << s); }
  friend Int operator>>(Int a, int s) { return fromVector(a.v >> s); }
  TESSERA_LANE_COMPARE(Int, <, _mm512_cmp_epi32_mask, __m512i, _MM_CMPINT_LT)
  TESSERA_LANE_COMPARE(Int, >, _mm512_cmp_epi32_mask, __m512i, _MM_CMPINT_NLE)
  TESSERA_LANE_COMPARE(Int, ==, _mm512_cmp_epi32_mask, __m512i, _MM_CMPINT_EQ)
};
#undef TESSERA_LANE_COMPARE

// N lanes of boolean, each lane all ones (true) or all zeros (false).
template <int N> struct Mask {
  using Vec = detail::VectorOf<int32_t, N>;
  static constexpr int kLanes = N;
  Vec v;

  Mask() : v(Vec{}) {}
  Mask(bool b) : v(Vec{} + (b ? -1 : 0)) {}  // NOLINT
  static Mask fromVector(Vec x) {
    Mask m;
    m.v = x;
    return m;
  }
  // Lane i set when bit i of `bits` is set.
  static Mask fromBits(uint32_t bits) {
    Mask m;
    for (int i = 0; i < N; ++i) m.v[i] = ((bits >> i) & 1u) ? -1 : 0;
    return m;
  }
  bool operator[](int i) const { return v[i] != 0; }
  void set(int i, bool b) { v[i] = b ? -1 : 0; }

  friend Mask operator&(Mask a, Mask b) { return fromVector(a.v & b.v); }
  friend Mask operator|(Mask a, Mask b) { return fromVector(a.v | b.v); }
  friend Mask operator^(Mask a, Mask b) { return fromVector(a.v ^ b.v); }
  friend Mask operator!(Mask a) { return fromVector(~a.v); }
  Mask& operator&=(Mask b) { return *this = *this & b; }
  Mask& operator|=(Mask b) { return *this = *this | b; }
};

#if defined(__AVX512F__)
// 16 lanes of boolean as the bits of an AVX-512 mask register: the same interface as the vector form.
template <> struct Mask<16> {
  using Vec = detail::VectorOf<int32_t, 16>;
  static constexpr int kLanes = 16;
  __mmask16 k;

  Mask() : k(0) {}
  Mask(bool b) : k(b ? 0xFFFF : 0) {}  // NOLINT
  // From a vector whose lanes are each 0 or -1.
  static Mask fromVector(Vec x) {
#if defined(__AVX512DQ__)
    return fromBits(_mm512_movepi32_mask(__m512i(x)));
#else
    return fromBits(_mm512_cmplt_epi32_mask(__m512i(x), _mm512_setzero_si512()));
#endif
  }
  static Mask fromBits(uint32_t bits) {
    Mask m;
    m.k = __mmask16(bits);
    return m;
  }
  bool operator[](int i) const { return ((k >> i) & 1u) != 0; }
  void set(int i, bool b) { k = __mmask16(b ? (k | (1u << i)) : (k & ~(1u << i))); }

  friend Mask operator&(Mask a, Mask b) { return fromBits(_kand_mask16(a.k, b.k)); }
  friend Mask operator|(Mask a, Mask b) { return fromBits(_kor_mask16(a.k, b.k)); }
  friend Mask operator^(Mask a, Mask b) { return fromBits(_kxor_mask16(a.k, b.k)); }
  friend Mask operator!(Mask a) { return fromBits(_knot_mask16(a.k)); }
  Mask& operator&=(Mask b) { return *this = *this & b; }
  Mask& operator|=(Mask b) { return *this = *this | b; }
};
#endif

// ---- masks -----------------------------------------------------------------
template <int N> uint32_t bits(Mask<N> m) {
  if constexpr (N == 16 && kMaskRegisters16) {
    return m.k;
  } else {
#if defined(__AVX__)
    if constexpr (N == 4) return uint32_t(_mm_movemask_ps(__m128(m.v)));
    if constexpr (N == 8) return uint32_t(_mm256_movemask_ps(__m256(m.v)));
    if constexpr (N == 16) {
      const __m256 lo = __m256(__builtin_shufflevector(m.v, m.v, 0, 1, 2, 3, 4, 5, 6, 7));
      const __m256 hi = __m256(__builtin_shufflevector(m.v, m.v, 8, 9, 10, 11, 12, 13, 14, 15));
      return uint32_t(_mm256_movemask_ps(lo)) | (uint32_t(_mm256_movemask_ps(hi)) << 8);
    }
#endif
    uint32_t r = 0;
    for (int i = 0; i < N; ++i) r |= (m.v[i] != 0 ? 1u : 0u) << i;
    return r;
  }
}
// In a mask register, any() and all() are one kortest.
template <int N> bool any(Mask<N> m) {
#if defined(__AVX512F__)
  if constexpr (N == 16) return !_kortestz_mask16_u8(m.k, m.k);
#endif
  return bits(m) != 0;
}
template <int N> bool all(Mask<N> m) {
#if defined(__AVX512F__)
  if constexpr (N == 16) return _kortestc_mask16_u8(m.k, m.k);
#endif
  return bits(m) == (N == 32 ? ~0u : ((1u << N) - 1u));
}
template <int N> bool none(Mask<N> m) { return !any(m); }
inline bool any(bool b) { return b; }
inline bool all(bool b) { return b; }
inline bool none(bool b) { return !b; }

// ---- select and element-wise functions -------------------------------------
// select(m, a, b): a where m is set, b elsewhere.
namespace detail {
// For Lanes = Float<N> or Int<N>: in a mask register, one blend of the lanes' bits (it takes its second
// operand where the mask is set).
template <int N, class Lanes> Lanes selectLanes(Mask<N> m, Lanes a, Lanes b) {
#if defined(__AVX512F__)
  if constexpr (N == 16)
    return Lanes::fromVector(typename Lanes::Vec(_mm512_mask_blend_epi32(m.k, __m512i(b.v), __m512i(a.v))));
#endif
  if constexpr (N != 16 || !kMaskRegisters16) return Lanes::fromVector(m.v ? a.v : b.v);
}
}  // namespace detail
template <int N> Float<N> select(Mask<N> m, Float<N> a, Float<N> b) { return detail::selectLanes(m, a, b); }
template <int N> Int<N> select(Mask<N> m, Int<N> a, Int<N> b) { return detail::selectLanes(m, a, b); }
template <int N> Mask<N> select(Mask<N> m, Mask<N> a, Mask<N> b) {
  const Mask<N> elsewhere = !m;
  return (m & a) | (elsewhere & b);
}
inline float select(bool m, float a, float b) { return m ? a : b; }
inline int32_t select(bool m, int32_t a, int32_t b) { return m ? a : b; }

#if defined(__AVX__)
namespace detail {
// op4 / op8 / op16 applied to the 4-, 8- or 16-lane pieces of the operands (N = 4, 8, 16): the SSE4.1 /
// AVX / AVX-512 forms of abs, sqrt, floor, ceil, roundEven, trunc, min and max below, which give the same
// bits as the scalar functions (sqrt is correctly rounded, rounding to an integer is exact, abs clears
// the sign bit, MINPS / MAXPS return the second operand for NaNs and zeros, as a < b ? a : b does).
// Without AVX-512, 16 lanes are two 8-lane pieces. (The AVX-512 forms are the masked ones with every
// lane set: GCC 12's unmasked ones start from an undefined vector and warn about it.)
template <int N, class Op4, class Op8, class Op16, class... Operands>
[[gnu::always_inline]] inline Float<N> byPieces(Op4 op4, Op8 op8, [[maybe_unused]] Op16 op16, Operands... a) {
  using V = typename Float<N>::Vec;
  if constexpr (N == 4) {
    return Float<N>::fromVector(V(op4(__m128(a.v)...)));
  } else if constexpr (N == 8) {
    return Float<N>::fromVector(V(op8(__m256(a.v)...)));
  } else {
#if defined(__AVX512F__)
    return Float<N>::fromVector(V(op16(__m512(a.v)...)));
#endif
    using V8 = VectorOf<float, 8>;
    const V8 lo = V8(op8(__m256(__builtin_shufflevector(a.v, a.v, 0, 1, 2, 3, 4, 5, 6, 7))...));
    const V8 hi = V8(op8(__m256(__builtin_shufflevector(a.v, a.v, 8, 9, 10, 11, 12, 13, 14, 15))...));
    return Float<N>::fromVector(
        __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
  }
}
}  // namespace detail
#if defined(__AVX512F__)
#define TESSERA_SIMD_OP16(op16) [](__m512 x) { return op16; }
#define TESSERA_SIMD_OP16_2(op16) [](__m512 x, __m512 y) { return op16; }
#else
#define TESSERA_SIMD_OP16(op16) [](int) { return 0; }
#define TESSERA_SIMD_OP16_2(op16) [](int, int) { return 0; }
#endif
#define TESSERA_SIMD_PIECES(N, a, op4, op8, op16)                                        \
  if constexpr (N > 1)                                                                   \
  return detail::byPieces<N>([](__m128 x) { return op4; }, [](__m256 x) { return op8; }, \
                             TESSERA_SIMD_OP16(op16), a)
// The same for two operands x, y.
#define TESSERA_SIMD_PIECES2(N, a, b, op4, op8, op16)                                                        \
  if constexpr (N > 1)                                                                                       \
  return detail::byPieces<N>([](__m128 x, __m128 y) { return op4; }, [](__m256 x, __m256 y) { return op8; }, \
                             TESSERA_SIMD_OP16_2(op16), a, b)
#else
#define TESSERA_SIMD_PIECES(N, a, op4, op8, op16) static_cast<void>(0)
#define TESSERA_SIMD_PIECES2(N, a, b, op4, op8, op16) static_cast<void>(0)
#endif

// min/max are defined as comparisons: min(a, b) = a < b ? a : b. With a NaN
// operand, or two zeros, the result is b, at every width: MINPS / MAXPS
// compute exactly that, in one instruction where select() takes two.
template <int N> Float<N> min(Float<N> a, Float<N> b) {
  TESSERA_SIMD_PIECES2(N, a, b, _mm_min_ps(x, y), _mm256_min_ps(x, y), _mm512_mask_min_ps(x, 0xFFFF, x, y));
  return select(a < b, a, b);
}
template <int N> Float<N> max(Float<N> a, Float<N> b) {
  TESSERA_SIMD_PIECES2(N, a, b, _mm_max_ps(x, y), _mm256_max_ps(x, y), _mm512_mask_max_ps(x, 0xFFFF, x, y));
  return select(a > b, a, b);
}
inline float min(float a, float b) { return a < b ? a : b; }
inline float max(float a, float b) { return a > b ? a : b; }
template <int N> Int<N> min(Int<N> a, Int<N> b) { return select(a < b, a, b); }
template <int N> Int<N> max(Int<N> a, Int<N> b) { return select(a > b, a, b); }

template <class F> F clamp(F x, F lo, F hi) { return min(max(x, lo), hi); }

// a * b + c for operands whose product a * b is exact (a float holds it, as it holds a small integer times
// a power of two): the sum's one rounding is then the same fused or not, so this is one FMA instruction
// where the target has FMA and a multiply and an add elsewhere, with the same bits. Not for other
// operands: a fused a * b + c skips the product's rounding, and builds would differ.
template <int N> Float<N> mulAddExactProduct(Float<N> a, Float<N> b, Float<N> c) {
#if defined(__FMA__) && defined(__AVX__)
  if constexpr (N > 1) {
    return detail::byPieces<N>([](__m128 x, __m128 y, __m128 z) { return _mm_fmadd_ps(x, y, z); },
                               [](__m256 x, __m256 y, __m256 z) { return _mm256_fmadd_ps(x, y, z); },
#if defined(__AVX512F__)
                               [](__m512 x, __m512 y, __m512 z) { return _mm512_fmadd_ps(x, y, z); },
#else
                               [](int, int, int) { return 0; },
#endif
                               a, b, c);
  }
#endif
  return a * b + c;
}
inline float mulAddExactProduct(float a, float b, float c) { return a * b + c; }

template <int N> Float<N> abs(Float<N> a) {
  TESSERA_SIMD_PIECES(N, a, _mm_andnot_ps(_mm_set1_ps(-0.0f), x), _mm256_andnot_ps(_mm256_set1_ps(-0.0f), x),
                      _mm512_abs_ps(x));
  Float<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = std::fabs(a.v[i]);
  return r;
}
template <int N> Float<N> sqrt(Float<N> a) {
  TESSERA_SIMD_PIECES(N, a, _mm_sqrt_ps(x), _mm256_sqrt_ps(x), _mm512_mask_sqrt_ps(x, 0xFFFF, x));
  Float<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = std::sqrt(a.v[i]);
  return r;
}
template <int N> Float<N> floor(Float<N> a) {
  TESSERA_SIMD_PIECES(N, a, _mm_floor_ps(x), _mm256_floor_ps(x),
                      _mm512_mask_roundscale_ps(x, 0xFFFF, x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
  Float<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = std::floor(a.v[i]);
  return r;
}
template <int N> Float<N> ceil(Float<N> a) {
  TESSERA_SIMD_PIECES(N, a, _mm_ceil_ps(x), _mm256_ceil_ps(x),
                      _mm512_mask_roundscale_ps(x, 0xFFFF, x, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC));
  Float<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = std::ceil(a.v[i]);
  return r;
}
// Round half to even, as the default IEEE rounding mode does.
template <int N> Float<N> roundEven(Float<N> a) {
  TESSERA_SIMD_PIECES(N, a, _mm_round_ps(x, _MM_FROUND_NEARBYINT), _mm256_round_ps(x, _MM_FROUND_NEARBYINT),
                      _mm512_mask_roundscale_ps(x, 0xFFFF, x, _MM_FROUND_CUR_DIRECTION | _MM_FROUND_NO_EXC));
  Float<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = std::nearbyint(a.v[i]);
  return r;
}
template <int N> Float<N> trunc(Float<N> a) {
  TESSERA_SIMD_PIECES(N, a, _mm_round_ps(x, _MM_FROUND_TRUNC), _mm256_round_ps(x, _MM_FROUND_TRUNC),
                      _mm512_mask_roundscale_ps(x, 0xFFFF, x, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC));
  Float<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = std::trunc(a.v[i]);
  return r;
}
#undef TESSERA_SIMD_PIECES
#undef TESSERA_SIMD_PIECES2
#undef TESSERA_SIMD_OP16
#undef TESSERA_SIMD_OP16_2
inline float abs(float a) { return std::fabs(a); }
inline float sqrt(float a) { return std::sqrt(a); }
inline float floor(float a) { return std::floor(a); }
inline float ceil(float a) { return std::ceil(a); }
inline float roundEven(float a) { return std::nearbyint(a); }
inline float trunc(float a) { return std::trunc(a); }

template <int N> Mask<N> isNan(Float<N> a) { return a != a; }
inline bool isNan(float a) { return a != a; }
// Neither infinite nor NaN (std::isfinite per lane).
template <int N> Mask<N> isFinite(Float<N> a) { return abs(a) <= Float<N>(3.40282347e+38f); }

// Conversions. toInt truncates toward zero; values outside int32 are undefined
// in C++, so callers clamp first.
template <int N> Int<N> toInt(Float<N> a) {
  return Int<N>::fromVector(__builtin_convertvector(a.v, typename Int<N>::Vec));
}
template <int N> Float<N> toFloat(Int<N> a) {
  return Float<N>::fromVector(__builtin_convertvector(a.v, typename Float<N>::Vec));
}
template <int N> Int<N> bitcastToInt(Float<N> a) {
  Int<N> r;
  std::memcpy(&r.v, &a.v, sizeof(r.v));
  return r;
}
template <int N> Float<N> bitcastToFloat(Int<N> a) {
  Float<N> r;
  std::memcpy(&r.v, &a.v, sizeof(r.v));
  return r;
}

// ---- 2x2 quad derivatives (fragment lane types only) -----------------------
// Coarse derivatives, as OpenGL's dFdxCoarse/dFdyCoarse: one value per quad,
// the difference along the quad's top row and left column.
template <int N> Float<N> ddx(Float<N> a) {
  static_assert(N % 4 == 0, "derivatives need whole 2x2 quads");
  Float<N> r;
  for (int q = 0; q < N; q += 4) {
    const float d = a.v[q + 1] - a.v[q];
    for (int i = 0; i < 4; ++i) r.v[q + i] = d;
  }
  return r;
}
// y grows downward in image space; OpenGL's window y grows upward, so the
// OpenGL convention flips the sign (see FragmentInput::yDirection).
template <int N> Float<N> ddyImage(Float<N> a) {
  static_assert(N % 4 == 0, "derivatives need whole 2x2 quads");
  Float<N> r;
  for (int q = 0; q < N; q += 4) {
    const float d = a.v[q + 2] - a.v[q];
    for (int i = 0; i < 4; ++i) r.v[q + i] = d;
  }
  return r;
}

// Helpers for code generic over float and lane types.
template <class F> struct LaneTraits;
template <int N> struct LaneTraits<Float<N>> {
  using MaskType = Mask<N>;
  using IntType = Int<N>;
  static constexpr int kLanes = N;
};
template <> struct LaneTraits<float> {
  using MaskType = bool;
  using IntType = int32_t;
  static constexpr int kLanes = 1;
};
template <class F> using MaskOf = typename LaneTraits<F>::MaskType;
template <class F> using IntOf = typename LaneTraits<F>::IntType;

}  // namespace tessera::simd

namespace tessera {
using simd::Float;
using simd::Int;
using simd::Mask;
}  // namespace tessera
