// Lane-generic elementary functions for shaders: exp2, log2, exp, log, pow, sin, cos, tan, atan, atan2,
// asin, acos, and the GLSL helpers fract, step, smoothstep, sign.
//
// Why not std::exp & co.: glibc picks its code path at run time (FMA or not, per CPU), and different
// libms round differently, so the same shader would not give the same bits everywhere. Everything here
// is written only with IEEE-754 single-precision +, -, *, /, sqrt, floor, comparisons, select and bit
// casts (lanes.hpp). Those are exactly rounded or exact, and the project builds with -ffp-contract=off,
// so a lane of Float<1>, Float<4>, Float<8>, Float<16> and a plain float all get the same bits on any
// x86-64 CPU. Every function is branch-free over lanes: all paths are computed and select() picks.
//
// NaN results: every NaN a function returns is the canonical quiet NaN (bits 0x7fc00000), whatever the
// inputs' payloads. (Which operand's payload an x86 instruction propagates depends on operand order,
// which the compiler may swap for commutative operations; canonicalising keeps the bits deterministic.)
//
// Accuracy (measured by functions_test.cpp against double-precision std:: references; "ulp" is the
// float ulp of the exact result):
//   exp2, exp            <= 2 ulp over the whole range, including subnormal results (one final rounding)
//   log2, log            <= 1 ulp (computed in double-float, so nearly correctly rounded)
//   pow                  <= 1e-6 relative for normal results (double-float log2 times y, then exp2)
//   sin, cos             <= 2 ulp for |x| < 10 and <= 3 ulp for |x| < 1e5, or 1e-7 absolute near zeros
//   tan                  <= 4 ulp (sin / cos of the same reduced argument)
//   atan, atan2          <= 3 ulp;  asin, acos <= 3 ulp
//
// The double overloads sin(double), cos(double) and atan2(double, double) at the end exist for the
// matrix builders (transform.hpp, quat.hpp), which work in double and cast to float: they use the
// fdlibm kernels in plain double arithmetic so that the built matrices are also the same bits on every
// CPU. They are not lane functions.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <limits>

#include <tessera/simd/lanes.hpp>

namespace tessera {

// The float lane types these functions accept: float and simd::Float<N>.
template <class F>
concept LaneFloat = std::same_as<F, float> || std::same_as<F, simd::Float<1>> ||
    std::same_as<F, simd::Float<4>> || std::same_as<F, simd::Float<8>> || std::same_as<F, simd::Float<16>>;

// c / 255 for the integers c in [0, 255] (as floats, any lane type) without a division: c 2^-8 is
// exact, c 0x1.010102p-16 is rounded once, and their rounded sum is the float nearest c / 255 for every
// such c (texel::decode's table and ColorTarget::read's division; checked for all 256 by
// sample_test.cpp), so every form gives the same bits. The exact product lets the sum be one FMA.
template <class F> [[gnu::always_inline]] inline F unorm8ToFloat(F c) {
  return simd::mulAddExactProduct(c, F(0x1p-8f), c * F(0x1.010102p-16f));
}

namespace detail::fn {

// ---- uniform spellings for float and Float<N> ------------------------------------------------------
inline int32_t asInt(float x) {
  int32_t i;
  std::memcpy(&i, &x, sizeof i);
  return i;
}
template <int N> simd::Int<N> asInt(simd::Float<N> x) { return simd::bitcastToInt(x); }
inline float asFloat(int32_t i) {
  float x;
  std::memcpy(&x, &i, sizeof x);
  return x;
}
template <int N> simd::Float<N> asFloat(simd::Int<N> i) { return simd::bitcastToFloat(i); }
// Truncating conversions; callers keep the values well inside int32.
inline int32_t truncToInt(float x) { return static_cast<int32_t>(x); }
template <int N> simd::Int<N> truncToInt(simd::Float<N> x) { return simd::toInt(x); }
inline float intToFloat(int32_t i) { return static_cast<float>(i); }
template <int N> simd::Float<N> intToFloat(simd::Int<N> i) { return simd::toFloat(i); }

inline bool mAnd(bool a, bool b) { return a && b; }
inline bool mOr(bool a, bool b) { return a || b; }
inline bool mNot(bool a) { return !a; }
template <int N> simd::Mask<N> mAnd(simd::Mask<N> a, simd::Mask<N> b) { return a & b; }
template <int N> simd::Mask<N> mOr(simd::Mask<N> a, simd::Mask<N> b) { return a | b; }
template <int N> simd::Mask<N> mNot(simd::Mask<N> a) { return !a; }

template <class F> F sel(simd::MaskOf<F> m, F a, F b) { return simd::select(m, a, b); }

inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
inline constexpr float kInf = std::numeric_limits<float>::infinity();
inline constexpr int32_t kSignBit = std::numeric_limits<int32_t>::min();

// Canonical NaN for every NaN lane (see the header comment).
template <class F> F canonical(F r) { return sel<F>(simd::isNan(r), F(kNaN), r); }
// |x| <= FLT_MAX, false for infinities and NaN.
template <class F> simd::MaskOf<F> isFinite(F x) {
  return simd::abs(x) <= F(std::numeric_limits<float>::max());
}
template <class F> simd::IntOf<F> signBits(F x) { return asInt(x) & simd::IntOf<F>(kSignBit); }
// |v| with the sign bit of `s` (copysign); also right for zeros and infinities.
template <class F> F withSignOf(F v, F s) { return asFloat(asInt(simd::abs(v)) | signBits(s)); }

// ---- error-free transformations (double-float arithmetic without FMA) ------------------------------
// twoSum: a + b = s + e exactly (Knuth, any magnitudes).
template <class F> void twoSum(F a, F b, F& s, F& e) {
  s = a + b;
  const F bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}
// Veltkamp split into 12 + 12 significant bits; |a| < 2^115 so 4097 a does not overflow.
template <class F> void split(F a, F& hi, F& lo) {
  const F t = a * F(4097.0f);
  hi = t - (t - a);
  lo = a - hi;
}
// Dekker's product: a b = p + e exactly (barring underflow).
template <class F> void twoProd(F a, F b, F& p, F& e) {
  p = a * b;
  F ah, al, bh, bl;
  split(a, ah, al);
  split(b, bh, bl);
  e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
}

// ---- exp2 core ---------------------------------------------------------------------------------------
// 2^(hi + lo) for |lo| << 1. hi is clamped to [-160, 160], which keeps every later step finite and
// still overflows / underflows exactly where the true result does (2^128 = inf, 2^-150 rounds to 0).
// n = round(hi), f = (hi - n) + lo in [-0.5, 0.5] (hi - n is exact); 2^f by the degree-7 Taylor series
// of e^(f ln 2) (truncation error 7e-9 relative). The result p 2^n is scaled in two exact power-of-two
// steps so that subnormal results are rounded only once, by the last multiplication.
template <class F> F exp2Core(F hi, F lo) {
  const F h = simd::min(simd::max(hi, F(-160.0f)), F(160.0f));
  const F n = simd::floor(h + F(0.5f));
  // A clamped hi saturates the result; its lo (up to ulp(hi) / 2, possibly huge) must not reach f.
  const F f = (h - n) + sel<F>(h == hi, lo, F(0.0f));
  F p = F(1.5252733646775596e-05f);  // ln2^7 / 7!
  p = p * f + F(1.540352968731895e-04f);
  p = p * f + F(1.3333557872101665e-03f);
  p = p * f + F(9.618128649890423e-03f);
  p = p * f + F(5.550410971045494e-02f);
  p = p * f + F(2.4022650718688965e-01f);
  p = p * f + F(6.931471824645996e-01f);
  p = p * f + F(1.0f);
  const auto ni = truncToInt(n);
  const auto n1 = ni >> 1;  // arithmetic shift: floor(n / 2), n1, n - n1 in [-80, 80]
  const auto n2 = ni - n1;
  const F s1 = asFloat((n1 + simd::IntOf<F>(127)) << 23);
  const F s2 = asFloat((n2 + simd::IntOf<F>(127)) << 23);
  return (p * s1) * s2;
}

// ---- log2 core -----------------------------------------------------------------------------------------
// log2(x) = hi + lo (double-float, ~2^-40 relative) for finite x > 0, subnormals included.
// x = 2^e m with m in [sqrt(1/2), sqrt(2)); log2(m) = 2 log2(e) atanh(s), s = (m - 1) / (m + 1),
// |s| <= 0.1716, so the odd series s (K1 + K3 s^2 + ... + K11 s^10) truncates at 5e-11 relative. The
// leading term s K1 is carried in double-float (s, K1 and the product each as hi + lo); the rest is a
// correction below 1% of it, so plain float is enough there.
// x = 2^e m, m in [sqrt(1/2), sqrt(2)), for normal finite x > 0.
template <class F> [[gnu::always_inline]] inline void log2ReduceNormal(F x, F& e, F& m) {
  using I = simd::IntOf<F>;
  const I bits = asInt(x);
  e = intToFloat((bits >> 23) & I(0xff)) - F(127.0f);
  m = asFloat((bits & I(0x007fffff)) | I(0x3f800000));  // [1, 2)
  const auto big = m > F(1.4142135381698608f);
  m = sel<F>(big, m * F(0.5f), m);
  e = sel<F>(big, e + F(1.0f), e);
}
// The same for finite x > 0, subnormals included (e is an integer: the order of its steps is exact).
template <class F> [[gnu::always_inline]] inline void log2Reduce(F x, F& e, F& m) {
  const auto sub = x < F(1.17549435e-38f);  // subnormal: scale by 2^23 first (exact)
  log2ReduceNormal(sel<F>(sub, x * F(8388608.0f), x), e, m);
  e = sel<F>(sub, e - F(23.0f), e);
}

template <class F> [[gnu::always_inline]] inline void log2Core(F x, F& hi, F& lo) {
  F e, m;
  log2Reduce(x, e, m);
  const F f = m - F(1.0f);  // exact (Sterbenz)
  F denHi, denLo;
  twoSum(m, F(1.0f), denHi, denLo);
  const F sHi = f / denHi;
  F p, pe;
  twoProd(sHi, denHi, p, pe);
  const F sLo = (((f - p) - pe) - sHi * denLo) / denHi;  // f - p is exact
  const F s2 = sHi * sHi;

  F q = F(0.26230818033218384f);  // K11 = 2 log2(e) / 11
  q = q * s2 + F(0.32059890031814575f);
  q = q * s2 + F(0.41219857335090637f);
  q = q * s2 + F(0.5770780444145203f);
  q = q * s2 + F(0.9617967009544373f);
  const F tail = sHi * s2 * q;

  constexpr float kK1Hi = 2.885390043258667f, kK1Lo = 3.851926067000022e-08f;  // 2 log2(e)
  F mHi, mLo;
  twoProd(sHi, F(kK1Hi), mHi, mLo);
  const F low = ((mLo + sHi * F(kK1Lo)) + sLo * F(kK1Hi)) + tail;

  F sum, err;
  twoSum(e, mHi, sum, err);
  const F l = err + low;
  hi = sum + l;
  lo = l - (hi - sum);  // fast two-sum, |sum| >= |l|
}

// ---- sin / cos core -------------------------------------------------------------------------------------
// Cody-Waite reduction x = n pi/2 + r with pi/2 = C1 + C2 + C3 + C4: C1..C3 have 8 significant bits, so
// n Ci is exact for |n| < 2^16 (|x| < ~1.03e5), and the 48-bit sum leaves an error below 1e-11 there.
// Beyond that the reduction error grows like ulp(x); past ~1e7 the results are meaningless (but kept in
// [-1, 1]). quadrant = n mod 4 is returned as a float in {0, 1, 2, 3}.
template <class F> void reduceHalfPi(F x, F& r, F& quadrant) {
  F n = simd::floor(x * F(0.6366197466850281f) + F(0.5f));
  n = sel<F>(isFinite(n), n, F(0.0f));
  r = x - n * F(1.5703125f);
  r = r - n * F(4.825592041015625e-04f);
  r = r - n * F(1.2665987014770508e-06f);
  r = r - n * F(9.92093629470503e-10f);
  quadrant = n - F(4.0f) * simd::floor(n * F(0.25f));
}
// Cephes sinf / cosf minimax polynomials on [-pi/4, pi/4].
template <class F> F sinPoly(F r) {
  const F z = r * r;
  return ((F(-1.9515295891e-4f) * z + F(8.3321608736e-3f)) * z - F(1.6666654611e-1f)) * z * r + r;
}
template <class F> F cosPoly(F r) {
  const F z = r * r;
  return ((F(2.443315711809948e-5f) * z - F(1.388731625493765e-3f)) * z + F(4.166664568298827e-2f)) * z * z -
         F(0.5f) * z + F(1.0f);
}

// ---- atan / asin core -------------------------------------------------------------------------------------
// Constants as hi + lo floats: hi is the nearest float, lo the rest.
inline constexpr float kPiHi = 3.1415927410125732f, kPiLo = -8.742277657347586e-08f;
inline constexpr float kPio2Hi = 1.5707963705062866f, kPio2Lo = -4.371138828673793e-08f;
inline constexpr float kPio4Hi = 0.7853981852531433f, kPio4Lo = -2.1855694143368964e-08f;

// atan(t) for t >= 0 (or NaN). Cephes atanf: reduce by tan(3pi/8) and tan(pi/8) to |u| <= tan(pi/8),
// then a degree-9 odd minimax polynomial; the offsets pi/2, pi/4 are added as hi + lo.
template <class F> F atanNonNeg(F t) {
  const auto big = t > F(2.414213562373095f);
  const auto mid = mAnd(t > F(0.4142135623730950f), mNot(big));
  const F u = sel<F>(big, F(-1.0f) / t, sel<F>(mid, (t - F(1.0f)) / (t + F(1.0f)), t));
  const F offHi = sel<F>(big, F(kPio2Hi), sel<F>(mid, F(kPio4Hi), F(0.0f)));
  const F offLo = sel<F>(big, F(kPio2Lo), sel<F>(mid, F(kPio4Lo), F(0.0f)));
  const F z = u * u;
  const F p = (((F(8.05374449538e-2f) * z - F(1.38776856032e-1f)) * z + F(1.99777106478e-1f)) * z -
               F(3.33329491539e-1f)) *
                  z * u +
              u;
  return offHi + (p + offLo);
}
// asin(s) for s in [0, 0.5]: Cephes asinf polynomial, s + s^3 P(s^2).
template <class F> F asinSmall(F s, F z) {
  return ((((F(4.2163199048e-2f) * z + F(2.4181311049e-2f)) * z + F(4.5470025998e-2f)) * z +
           F(7.4953002686e-2f)) *
              z +
          F(1.6666752422e-1f)) *
             z * s +
         s;
}

}  // namespace detail::fn

// ================================================================================================
// Exponentials and logarithms
// ================================================================================================

// 2^x. exp2(+-0) = 1 and exp2(integer) is exact; x >= 128 -> +inf; x < -150 -> +0 (subnormal results
// below -126 are correctly scaled, rounded once); exp2(-inf) = 0, exp2(+inf) = inf, NaN -> NaN.
template <LaneFloat F> F exp2(F x) {
  using namespace detail::fn;
  return canonical(sel<F>(simd::isNan(x), x, exp2Core(x, F(0.0f))));
}

// e^x = 2^(x log2 e), with x log2 e formed exactly in double-float (so large |x| loses no accuracy).
// exp(+-0) = 1; x > 88.73 -> +inf; x < -103.98 -> +0; exp(-inf) = 0, exp(+inf) = inf, NaN -> NaN.
template <LaneFloat F> F exp(F x) {
  using namespace detail::fn;
  const F xc = simd::min(simd::max(x, F(-200.0f)), F(200.0f));
  F hi, lo;
  twoProd(xc, F(1.4426950216293335f), hi, lo);
  lo = lo + xc * F(1.925963033500011e-08f);
  return canonical(sel<F>(simd::isNan(x), x, exp2Core(hi, lo)));
}

// log2(x). log2(1) = 0 and log2(2^k) = k exactly; subnormals are exact-scaled first;
// log2(+-0) = -inf; x < 0 (including -inf) -> NaN; log2(+inf) = +inf; NaN -> NaN.
template <LaneFloat F> [[gnu::always_inline]] inline F log2(F x) {
  using namespace detail::fn;
  F hi, lo;
  log2Core(x, hi, lo);
  F r = sel<F>(x == F(kInf), F(kInf), hi);
  r = sel<F>(x == F(0.0f), F(-kInf), r);
  r = sel<F>(mOr(x < F(0.0f), simd::isNan(x)), F(kNaN), r);
  return canonical(r);
}

namespace detail::fn {
// log2Float's series at x = 2^e m: e + log2(m).
template <class F> [[gnu::always_inline]] inline F log2FloatSeries(F e, F m) {
  const F s = (m - F(1.0f)) / (m + F(1.0f));
  const F s2 = s * s;
  F q = F(0.32059890031814575f);  // K9; K_k = 2 log2(e) / k
  q = q * s2 + F(0.41219857335090637f);
  q = q * s2 + F(0.5770780444145203f);
  q = q * s2 + F(0.9617967009544373f);
  return e + (s * F(2.885390043258667f) + s * s2 * q);
}
}  // namespace detail::fn

// log2(x) to float accuracy (within a few ulp of the result), for the texture samplers' level of
// detail: the reduction of log2Core, then the series in plain float, to s^9 (the rest is below 2e-9),
// one division and no double-float steps. Exact where log2 is: log2(1) = 0 and log2(2^k) = k, since
// m = 1 gives s = 0. Special values as log2.
template <LaneFloat F> [[gnu::always_inline]] inline F log2Float(F x) {
  using namespace detail::fn;
  F e, m;
  if (simd::all(mAnd(x >= F(std::numeric_limits<float>::min()), x < F(kInf)))) {
    // Every lane normal, finite and positive (the common case): no subnormal scaling and no special
    // values, the same bits.
    log2ReduceNormal(x, e, m);
    return log2FloatSeries(e, m);
  }
  log2Reduce(x, e, m);
  F r = log2FloatSeries(e, m);
  r = sel<F>(x == F(kInf), F(kInf), r);
  r = sel<F>(x == F(0.0f), F(-kInf), r);
  r = sel<F>(mOr(x < F(0.0f), simd::isNan(x)), F(kNaN), r);
  return canonical(r);
}

// Natural logarithm: (log2 x as double-float) times ln 2 (as hi + lo). log(1) = 0; edge inputs as log2.
template <LaneFloat F> F log(F x) {
  using namespace detail::fn;
  F hi, lo;
  log2Core(x, hi, lo);
  constexpr float kLn2Hi = 0.6931471824645996f, kLn2Lo = -1.9046542121259336e-09f;
  F p, pe;
  twoProd(hi, F(kLn2Hi), p, pe);
  F r = p + ((pe + hi * F(kLn2Lo)) + lo * F(kLn2Hi));
  r = sel<F>(x == F(kInf), F(kInf), r);
  r = sel<F>(x == F(0.0f), F(-kInf), r);
  r = sel<F>(mOr(x < F(0.0f), simd::isNan(x)), F(kNaN), r);
  return canonical(r);
}

// x^y, GLSL semantics for x >= 0 and IEEE-754 pow() where GLSL leaves the result undefined:
//   pow(x, +-0) = 1 for every x (NaN and negative x included); pow(1, y) = 1 for every y;
//   x < 0 (including -inf; -0 counts as zero) -> NaN; pow(+-0, y > 0) = +0, pow(+-0, y < 0) = +inf;
//   pow(+inf, y > 0) = +inf, pow(+inf, y < 0) = +0; y = +-inf follows the limits (x < 1: 0 / inf);
//   any other NaN input -> NaN.
// Method: exp2(y log2 x) with log2 x in double-float and the product formed exactly (Dekker), so the
// result keeps ~1-2 ulp accuracy even for large |y log2 x|. |y| is clamped to 2^64 first, which changes
// no result (any x != 1 has |log2 x| >= 8.6e-8, and 2^64 * 8.6e-8 saturates exp2).
template <LaneFloat F> F pow(F x, F y) {
  using namespace detail::fn;
  const F yc = simd::min(simd::max(y, F(-1.8446744e19f)), F(1.8446744e19f));
  F lh, ll;
  log2Core(x, lh, ll);
  F th, te;
  twoProd(yc, lh, th, te);
  F r = exp2Core(th, te + yc * ll);
  const auto yPos = y > F(0.0f), yNeg = y < F(0.0f);
  // x = +-0 and x = +inf: r from the limits.
  r = sel<F>(x == F(0.0f), sel<F>(yPos, F(0.0f), sel<F>(yNeg, F(kInf), F(kNaN))), r);
  r = sel<F>(x == F(kInf), sel<F>(yPos, F(kInf), sel<F>(yNeg, F(0.0f), F(kNaN))), r);
  r = sel<F>(mOr(x < F(0.0f), simd::isNan(x)), F(kNaN), r);
  r = sel<F>(simd::isNan(y), F(kNaN), r);
  r = sel<F>(mOr(y == F(0.0f), x == F(1.0f)), F(1.0f), r);
  return canonical(r);
}

// ================================================================================================
// Trigonometry
// ================================================================================================

// sin(x): Cody-Waite reduction to [-pi/4, pi/4] (accurate for |x| < 1e5, see reduceHalfPi), then the
// Cephes polynomials. Computed on |x| with the sign put back, so sin is exactly odd: sin(-x) == -sin(x)
// bit for bit, and sin(+-0) = +-0, subnormal x -> x; +-inf and NaN -> NaN.
template <LaneFloat F> F sin(F x) {
  using namespace detail::fn;
  F r, q;
  reduceHalfPi(simd::abs(x), r, q);
  const auto odd = mOr(q == F(1.0f), q == F(3.0f));
  F v = sel<F>(odd, cosPoly(r), sinPoly(r));
  v = sel<F>(q >= F(2.0f), -v, v);
  v = simd::min(simd::max(v, F(-1.0f)), F(1.0f));
  v = asFloat(asInt(v) ^ signBits(x));
  return canonical(sel<F>(isFinite(x), v, F(kNaN)));
}

// cos(x): as sin, one quadrant on, computed on |x| (exactly even). cos(+-0) = 1; +-inf and NaN -> NaN.
template <LaneFloat F> F cos(F x) {
  using namespace detail::fn;
  F r, q;
  reduceHalfPi(simd::abs(x), r, q);
  const auto odd = mOr(q == F(1.0f), q == F(3.0f));
  F v = sel<F>(odd, sinPoly(r), cosPoly(r));
  v = sel<F>(mOr(q == F(1.0f), q == F(2.0f)), -v, v);
  v = simd::min(simd::max(v, F(-1.0f)), F(1.0f));
  return canonical(sel<F>(isFinite(x), v, F(kNaN)));
}

// tan(x) = sin r / cos r (even quadrant) or -cos r / sin r (odd), from one reduction of |x|, sign put
// back (exactly odd). tan(+-0) = +-0; near the poles the result is large and finite; +-inf, NaN -> NaN.
template <LaneFloat F> F tan(F x) {
  using namespace detail::fn;
  F r, q;
  reduceHalfPi(simd::abs(x), r, q);
  const F s = sinPoly(r), c = cosPoly(r);
  const auto odd = mOr(q == F(1.0f), q == F(3.0f));
  F v = sel<F>(odd, -c / s, s / c);
  v = asFloat(asInt(v) ^ signBits(x));
  return canonical(sel<F>(isFinite(x), v, F(kNaN)));
}

// atan(x) in [-pi/2, pi/2]. atan(+-0) = +-0; atan(+-inf) = +-pi/2 (the float nearest pi/2); NaN -> NaN.
template <LaneFloat F> F atan(F x) {
  using namespace detail::fn;
  return canonical(withSignOf(atanNonNeg(simd::abs(x)), x));
}

// atan2(y, x) in [-pi, pi], the angle of the point (x, y), with the IEEE-754 / C99 edge cases:
//   atan2(+-0, +0 or x > 0) = +-0; atan2(+-0, -0 or x < 0) = +-pi; atan2(y != 0, +-0) = +-pi/2;
//   atan2(+-inf, +inf) = +-pi/4; atan2(+-inf, -inf) = +-3pi/4; atan2(+-inf, finite) = +-pi/2;
//   atan2(+-finite, +inf) = +-0; atan2(+-finite, -inf) = +-pi; any NaN -> NaN.
// Method: b = atan(min(|x|,|y|) / max(|x|,|y|)) <= pi/4, then the angle is C +- b with C = 0, pi/2 or pi
// by octant, evaluated as C_hi + (C_lo +- b) so that only the last addition rounds at full size.
template <LaneFloat F> F atan2(F y, F x) {
  using namespace detail::fn;
  F ax = simd::abs(x), ay = simd::abs(y);
  const auto bothInf = mAnd(ax == F(kInf), ay == F(kInf));
  ax = sel<F>(bothInf, F(1.0f), ax);
  ay = sel<F>(bothInf, F(1.0f), ay);
  const auto swap = ay > ax;
  const F num = sel<F>(swap, ax, ay), den = sel<F>(swap, ay, ax);
  const F t = sel<F>(den == F(0.0f), F(0.0f), num / den);  // both zero -> 0
  const F b = atanNonNeg(t);
  const auto xNeg = signBits(x) == simd::IntOf<F>(kSignBit);
  // x >= 0: b or pi/2 - b (swap); x < 0: pi - b or pi/2 + b (swap).
  const F cHi = sel<F>(swap, F(kPio2Hi), sel<F>(xNeg, F(kPiHi), F(0.0f)));
  const F cLo = sel<F>(swap, F(kPio2Lo), sel<F>(xNeg, F(kPiLo), F(0.0f)));
  const auto minus = mAnd(mOr(swap, xNeg), mNot(mAnd(swap, xNeg)));
  F a = cHi + (cLo + sel<F>(minus, -b, b));
  a = sel<F>(mOr(simd::isNan(x), simd::isNan(y)), F(kNaN), a);
  return canonical(withSignOf(a, y));
}

// asin(x) in [-pi/2, pi/2]: for |x| <= 0.5 the Cephes polynomial, above it
// asin|x| = pi/2 - 2 asin(sqrt((1 - |x|) / 2)). asin(+-0) = +-0; asin(+-1) = +-pi/2; |x| > 1, NaN -> NaN.
template <LaneFloat F> F asin(F x) {
  using namespace detail::fn;
  const F a = simd::abs(x);
  const auto big = a > F(0.5f);
  const F z = sel<F>(big, F(0.5f) * (F(1.0f) - a), a * a);  // 1 - a is exact for a in [0.5, 1]
  const F s = sel<F>(big, simd::sqrt(z), a);
  const F p = asinSmall(s, z);
  const F v = sel<F>(big, (F(kPio2Hi) - F(2.0f) * p) + F(kPio2Lo), p);
  return canonical(sel<F>(a > F(1.0f), F(kNaN), withSignOf(v, x)));
}

// acos(x) in [0, pi]: pi/2 - asin(x) for |x| <= 0.5, 2 asin(sqrt((1 - x) / 2)) for x > 0.5 and
// pi - 2 asin(sqrt((1 + x) / 2)) for x < -0.5. acos(1) = +0; acos(-1) = pi (float); |x| > 1, NaN -> NaN.
template <LaneFloat F> F acos(F x) {
  using namespace detail::fn;
  const F a = simd::abs(x);
  const auto big = a > F(0.5f);
  const F z = sel<F>(big, F(0.5f) * (F(1.0f) - a), a * a);
  const F s = sel<F>(big, simd::sqrt(z), a);
  const F p = asinSmall(s, z);
  const auto neg = x < F(0.0f);
  const F small = (F(kPio2Hi) - withSignOf(p, x)) + F(kPio2Lo);
  const F large = sel<F>(neg, (F(kPiHi) - F(2.0f) * p) + F(kPiLo), F(2.0f) * p);
  return canonical(sel<F>(a > F(1.0f), F(kNaN), sel<F>(big, large, small)));
}

// ================================================================================================
// GLSL helpers
// ================================================================================================

// fract(x) = x - floor(x), clamped to the largest float below 1, so the result is always in [0, 1):
// GLSL's formula returns exactly 1.0 for tiny negative x (-1e-9 - floor(-1e-9) rounds to 1), which
// would break texture wrapping. fract(+-inf) and NaN -> NaN.
template <LaneFloat F> F fract(F x) {
  using namespace detail::fn;
  return canonical(simd::min(F(0.99999994f), x - simd::floor(x)));  // min(a, NaN) = NaN
}

// step(edge, x) = x < edge ? 0 : 1, as GLSL. A NaN operand gives 1 (the comparison is false).
template <LaneFloat F> F step(F edge, F x) { return detail::fn::sel<F>(x < edge, F(0.0f), F(1.0f)); }

// smoothstep(e0, e1, x): t = clamp((x - e0) / (e1 - e0), 0, 1), t^2 (3 - 2t), as GLSL. Defined only for
// e0 < e1 (GLSL leaves e0 >= e1 undefined; here e0 == e1 gives a hard step, e0 > e1 a reversed ramp).
// A NaN t clamps to 0.
template <LaneFloat F> F smoothstep(F e0, F e1, F x) {
  const F t = simd::min(simd::max((x - e0) / (e1 - e0), F(0.0f)), F(1.0f));
  return t * t * (F(3.0f) - F(2.0f) * t);
}

// sign(x): 1 for x > 0, -1 for x < 0, and x itself for +-0 (so sign(-0) = -0); NaN -> NaN.
template <LaneFloat F> F sign(F x) {
  using namespace detail::fn;
  return canonical(sel<F>(x > F(0.0f), F(1.0f), sel<F>(x < F(0.0f), F(-1.0f), x)));
}

// ================================================================================================
// Double precision for the matrix builders (not lane functions)
// ================================================================================================
namespace detail::fn {

// fdlibm's __kernel_sin / __kernel_cos on [-pi/4, pi/4], for x + y (y the reduction tail).
inline double kernelSin(double x, double y) {
  constexpr double kS1 = -1.66666666666666324348e-01, kS2 = 8.33333333332248946124e-03,
                   kS3 = -1.98412698298579493134e-04, kS4 = 2.75573137070700676789e-06,
                   kS5 = -2.50507602534068634195e-08, kS6 = 1.58969099521155010221e-10;
  const double z = x * x, v = z * x;
  const double r = kS2 + z * (kS3 + z * (kS4 + z * (kS5 + z * kS6)));
  return x - ((z * (0.5 * y - v * r) - y) - v * kS1);
}
inline double kernelCos(double x, double y) {
  constexpr double kC1 = 4.16666666666666019037e-02, kC2 = -1.38888888888741095749e-03,
                   kC3 = 2.48015872894767294178e-05, kC4 = -2.75573143513906633035e-07,
                   kC5 = 2.08757232129817482790e-09, kC6 = -1.13596475577881948265e-11;
  const double z = x * x, w2 = z * z;
  const double r = z * (kC1 + z * (kC2 + z * kC3)) + w2 * w2 * (kC4 + z * (kC5 + z * kC6));
  const double hz = 0.5 * z, w = 1.0 - hz;
  return w + (((1.0 - w) - hz) + (z * r - x * y));
}
// fdlibm's medium-size __ieee754_rem_pio2 (two steps of 33-bit pieces of pi/2): exact products for
// |n| < 2^20, i.e. |x| < ~1.6e6, which is far beyond any angle a matrix builder sees.
inline int reduceHalfPi(double x, double& y0, double& y1) {
  constexpr double kInvPio2 = 6.36619772367581382433e-01, kPio2_1 = 1.57079632673412561417e+00,
                   kPio2_2 = 6.07710050630396597660e-11, kPio2_2t = 2.02226624879595063154e-21;
  const double n = std::floor(x * kInvPio2 + 0.5);
  const double r0 = x - n * kPio2_1;
  const double w0 = n * kPio2_2;
  const double r = r0 - w0;
  const double w = n * kPio2_2t - ((r0 - r) - w0);
  y0 = r - w;
  y1 = (r - y0) - w;
  const double q = n - 4.0 * std::floor(n * 0.25);
  return static_cast<int>(q);
}

}  // namespace detail::fn

// sin(x) in double, deterministic (fdlibm kernels, no libm call); within 1 ulp of the exact result for
// |x| < 1.6e6. +-inf and NaN -> NaN.
inline double sin(double x) {
  if (!(std::fabs(x) <= std::numeric_limits<double>::max())) return std::numeric_limits<double>::quiet_NaN();
  double y0, y1;
  const int q = detail::fn::reduceHalfPi(x, y0, y1);
  switch (q) {
    case 0: return detail::fn::kernelSin(y0, y1);
    case 1: return detail::fn::kernelCos(y0, y1);
    case 2: return -detail::fn::kernelSin(y0, y1);
    default: return -detail::fn::kernelCos(y0, y1);
  }
}
// cos(x) in double, as sin(double).
inline double cos(double x) {
  if (!(std::fabs(x) <= std::numeric_limits<double>::max())) return std::numeric_limits<double>::quiet_NaN();
  double y0, y1;
  const int q = detail::fn::reduceHalfPi(x, y0, y1);
  switch (q) {
    case 0: return detail::fn::kernelCos(y0, y1);
    case 1: return -detail::fn::kernelSin(y0, y1);
    case 2: return -detail::fn::kernelCos(y0, y1);
    default: return detail::fn::kernelSin(y0, y1);
  }
}
// atan2(y, x) in double, deterministic: the float atan2 of the scaled inputs, refined by one Newton
// step on f(t) = x sin t - y cos t, whose error contracts cubically (e -> e^3 / 3: 1e-7 -> 1e-21),
// so the result is within ~1 ulp. Edge cases (zeros, infinities, NaN) as the float atan2.
inline double atan2(double y, double x) {
  constexpr double kPi = 3.14159265358979311600e+00;
  if (y != y || x != x) return std::numeric_limits<double>::quiet_NaN();
  const bool xNeg = std::signbit(x);
  if (x == 0.0 && y == 0.0) return std::copysign(xNeg ? kPi : 0.0, y);
  const double inf = std::numeric_limits<double>::infinity();
  if (std::fabs(x) == inf || std::fabs(y) == inf) {  // reduce to the finite direction it points to
    x = std::copysign(std::fabs(x) == inf ? 1.0 : 0.0, x);
    y = std::copysign(std::fabs(y) == inf ? 1.0 : 0.0, y);
  } else {  // exact power-of-two scaling to max(|x|, |y|) in [0.5, 1)
    int e;
    std::frexp(std::fmax(std::fabs(x), std::fabs(y)), &e);
    x = std::ldexp(x, -e);
    y = std::ldexp(y, -e);
  }
  const double t = static_cast<double>(atan2(static_cast<float>(y), static_cast<float>(x)));
  const double s = sin(t), c = cos(t);
  return t - (x * s - y * c) / (x * c + y * s);
}

}  // namespace tessera
