#include <bit>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <tessera/simd/lanes.hpp>

namespace tessera::simd {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// Edge inputs every width must treat alike: zeros, infinities, NaN, denormals.
constexpr float kEdgeInputs[16] = {0.0f,    -0.0f,  1.0f,    -1.0f, kInf, -kInf, kNaN,  1e-45f,
                                   -1e-45f, 1e-38f, 3.4e38f, 0.5f,  1.5f, 2.5f,  -2.5f, 1e30f};

template <int N> Float<N> loadEdge(int start) {
  Float<N> f;
  for (int i = 0; i < N; ++i) f.set(i, kEdgeInputs[(start + i) % 16]);
  return f;
}

// Every lane of a width-N operation equals the scalar operation on that lane.
template <int N> void expectLanewiseEqualsScalar() {
  for (int s = 0; s < 16; ++s) {
    const Float<N> a = loadEdge<N>(s), b = loadEdge<N>(s + 5);
    const Float<N> results[] = {a + b,     a - b,     a * b,  a / b,        sqrt(a), floor(a),
                                min(a, b), max(a, b), abs(a), roundEven(a), ceil(a), trunc(a)};
    for (int i = 0; i < N; ++i) {
      const float x = a[i], y = b[i];
      const float expected[] = {x + y,         x - y,         x * y,         x / y,        std::sqrt(x),
                                std::floor(x), x < y ? x : y, x > y ? x : y, std::fabs(x), std::nearbyint(x),
                                std::ceil(x),  std::trunc(x)};
      for (int k = 0; k < 12; ++k) {
        EXPECT_EQ(std::bit_cast<uint32_t>(results[k][i]), std::bit_cast<uint32_t>(expected[k]))
            << "N=" << N << " op " << k << " lane " << i << " a=" << x << " b=" << y;
      }
    }
  }
}

// mulAddExactProduct with an exact product (integers times powers of two) gives the separate multiply and
// add's bits, fused or not; the sums are chosen to round, so a second rounding would show.
template <int N> void expectExactProductSumsRoundOnce() {
  for (int s = 0; s < 64; ++s) {
    Float<N> a, b, c;
    for (int i = 0; i < N; ++i) {
      a.set(i, float((s * 37 + i * 11) % 256));
      b.set(i, std::ldexp(1.0f, -((s + i) % 20)));
      c.set(i, float(s + 1) * 0x1.010102p-16f * float(i + 3) - (i % 3 == 0 ? 0.75f : 0.0f));
    }
    const Float<N> r = mulAddExactProduct(a, b, c);
    for (int i = 0; i < N; ++i) {
      const float expected = a[i] * b[i] + c[i];  // -ffp-contract=off: two roundings, the first exact
      EXPECT_EQ(std::bit_cast<uint32_t>(r[i]), std::bit_cast<uint32_t>(expected))
          << "N=" << N << " lane " << i;
    }
  }
}

TEST(Lanes, MultiplyAddOfAnExactProductRoundsOnceAtEveryWidth) {
  expectExactProductSumsRoundOnce<1>();
  expectExactProductSumsRoundOnce<4>();
  expectExactProductSumsRoundOnce<8>();
  expectExactProductSumsRoundOnce<16>();
}

TEST(Lanes, EveryWidthComputesTheScalarBitsPerLane) {
  expectLanewiseEqualsScalar<1>();
  expectLanewiseEqualsScalar<4>();
  expectLanewiseEqualsScalar<8>();
  expectLanewiseEqualsScalar<16>();
}

// A broadcast keeps the scalar's bits: -0 stays -0 (1 / -0 is -inf), NaN stays NaN.
template <int N> void expectBroadcastKeepsBits() {
  for (const float s : kEdgeInputs) {
    const Float<N> f(s);
    for (int i = 0; i < N; ++i) EXPECT_EQ(std::bit_cast<uint32_t>(f[i]), std::bit_cast<uint32_t>(s)) << s;
  }
}
TEST(Lanes, BroadcastKeepsTheScalarsBits) {
  expectBroadcastKeepsBits<1>();
  expectBroadcastKeepsBits<4>();
  expectBroadcastKeepsBits<8>();
  expectBroadcastKeepsBits<16>();
}

// min(a, b) = a < b ? a : b and max(a, b) = a > b ? a : b at every width
// (MINPS / MAXPS where the build has them): the second operand where either
// is NaN or both are zeros of either sign.
template <int N> void expectMinMaxTakeTheSecondOperand() {
  const float pairs[][2] = {{0.0f, -0.0f}, {-0.0f, 0.0f}, {kNaN, 1.0f}, {1.0f, kNaN}, {kNaN, -kNaN},
                            {-kNaN, kNaN}, {kInf, kNaN},  {2.0f, 3.0f}, {3.0f, 2.0f}};
  for (const auto& p : pairs) {
    const Float<N> a(p[0]), b(p[1]);
    const float lo = p[0] < p[1] ? p[0] : p[1], hi = p[0] > p[1] ? p[0] : p[1];
    for (int i = 0; i < N; ++i) {
      EXPECT_EQ(std::bit_cast<uint32_t>(min(a, b)[i]), std::bit_cast<uint32_t>(lo)) << N << ": " << p[0];
      EXPECT_EQ(std::bit_cast<uint32_t>(max(a, b)[i]), std::bit_cast<uint32_t>(hi)) << N << ": " << p[0];
    }
  }
}
TEST(Lanes, MinMaxWithNaNOrZerosReturnTheSecondOperand) {
  const Float<4> nan(kNaN), one(1.0f);
  EXPECT_EQ(min(nan, one)[0], 1.0f);
  EXPECT_TRUE(std::isnan(min(one, nan)[0]));
  EXPECT_EQ(max(nan, one)[0], 1.0f);
  expectMinMaxTakeTheSecondOperand<1>();
  expectMinMaxTakeTheSecondOperand<4>();
  expectMinMaxTakeTheSecondOperand<8>();
  expectMinMaxTakeTheSecondOperand<16>();
}

TEST(Lanes, MaskBitsRoundTripAndSelectPicksPerLane) {
  const Mask<8> m = Mask<8>::fromBits(0b10110010u);
  EXPECT_EQ(bits(m), 0b10110010u);
  EXPECT_TRUE(any(m));
  EXPECT_FALSE(all(m));
  EXPECT_TRUE(all(Mask<16>(true)));
  EXPECT_TRUE(none(Mask<4>(false)));
  const Float<8> r = select(m, Float<8>(1.0f), Float<8>(2.0f));
  for (int i = 0; i < 8; ++i) EXPECT_EQ(r[i], ((0b10110010u >> i) & 1u) ? 1.0f : 2.0f) << i;
  EXPECT_EQ(bits(!m), 0b01001101u);
}

// Comparisons, selects and mask logic lane by lane against the scalar operators, NaN and zeros included.
// (Mask<16> lives in an AVX-512 mask register where the build has one: another representation to prove.)
template <int N> void expectMasksMatchScalar() {
  for (int s = 0; s < 16; ++s) {
    const Float<N> a = loadEdge<N>(s), b = loadEdge<N>(s + 3);
    const Mask<N> masks[] = {(a < b), (a <= b), (a > b), (a >= b), (a == b), (a != b)};
    Int<N> ia, ib;
    for (int i = 0; i < N; ++i) ia.set(i, (s * 7 + i * 5) % 9 - 4), ib.set(i, (s + i * 3) % 7 - 3);
    const Mask<N> intMasks[] = {(ia < ib), (ia > ib), (ia == ib)};
    const Mask<N> lt = masks[0], ne = masks[5];
    const Mask<N> logic[] = {lt & ne, lt | masks[4], lt ^ ne, !lt, select(masks[2], lt, ne)};
    const Float<N> picked = select(lt, a, b);
    const Int<N> pickedInt = select(intMasks[0], ia, ib);
    uint32_t expectedBits = 0;
    for (int i = 0; i < N; ++i) {
      const float x = a[i], y = b[i];
      const bool expected[] = {(x < y), (x <= y), (x > y), (x >= y), (x == y), (x != y)};
      for (int k = 0; k < 6; ++k)
        EXPECT_EQ(masks[k][i], expected[k]) << "N=" << N << " op " << k << " lane " << i;
      const bool intExpected[] = {(ia[i] < ib[i]), (ia[i] > ib[i]), (ia[i] == ib[i])};
      for (int k = 0; k < 3; ++k) EXPECT_EQ(intMasks[k][i], intExpected[k]) << "N=" << N << " int op " << k;
      const bool logicExpected[] = {(x < y) && (x != y), (x < y) || (x == y), (x < y) != (x != y), !(x < y),
                                    x > y ? x < y : x != y};
      for (int k = 0; k < 5; ++k) EXPECT_EQ(logic[k][i], logicExpected[k]) << "N=" << N << " logic " << k;
      EXPECT_EQ(std::bit_cast<uint32_t>(picked[i]), std::bit_cast<uint32_t>(x < y ? x : y)) << "N=" << N;
      EXPECT_EQ(pickedInt[i], ia[i] < ib[i] ? ia[i] : ib[i]) << "N=" << N;
      expectedBits |= uint32_t(x < y) << i;
    }
    EXPECT_EQ(bits(lt), expectedBits) << "N=" << N;
    EXPECT_EQ(any(lt), expectedBits != 0) << "N=" << N;
    EXPECT_EQ(all(lt), expectedBits == (1u << N) - 1u) << "N=" << N;
    EXPECT_EQ(bits(Mask<N>::fromBits(expectedBits)), expectedBits) << "N=" << N;
    Mask<N> m(false);
    m.set(N - 1, true);
    m.set(0, true);
    m.set(0, false);
    EXPECT_EQ(bits(m), 1u << (N - 1)) << "N=" << N;
  }
}

TEST(Lanes, MasksMatchTheScalarOperatorsAtEveryWidth) {
  expectMasksMatchScalar<4>();
  expectMasksMatchScalar<8>();
  expectMasksMatchScalar<16>();
  EXPECT_TRUE(all(Mask<16>(true)));
  EXPECT_FALSE(any(Mask<16>(false)));
}

TEST(Lanes, ComparisonsProduceMasks) {
  Float<4> a;
  for (int i = 0; i < 4; ++i) a.set(i, float(i));
  EXPECT_EQ(bits(a < Float<4>(2.0f)), 0b0011u);
  EXPECT_EQ(bits(a >= Float<4>(2.0f)), 0b1100u);
  EXPECT_EQ(bits(a == Float<4>(1.0f)), 0b0010u);
  EXPECT_EQ(bits(isNan(Float<4>(kNaN))), 0b1111u);
}

TEST(Lanes, QuadDerivativesAreCoarsePerQuad) {
  // v = 3x + 5y over two quads laid out (0,0), (1,0), (0,1), (1,1).
  Float<8> v;
  for (int q = 0; q < 2; ++q) {
    for (int i = 0; i < 4; ++i) v.set(4 * q + i, float(3 * (i & 1) + 5 * (i >> 1) + 100 * q));
  }
  const Float<8> dx = ddx(v), dy = ddyImage(v);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(dx[i], 3.0f);
    EXPECT_EQ(dy[i], 5.0f);
  }
}

TEST(Lanes, IntConversionsTruncateTowardZero) {
  Float<4> a;
  a.set(0, 1.7f);
  a.set(1, -1.7f);
  a.set(2, 2.0f);
  a.set(3, -0.2f);
  const Int<4> i = toInt(a);
  EXPECT_EQ(i[0], 1);
  EXPECT_EQ(i[1], -1);
  EXPECT_EQ(i[2], 2);
  EXPECT_EQ(i[3], 0);
  EXPECT_EQ(toFloat(i)[1], -1.0f);
  EXPECT_EQ(bitcastToInt(Float<4>(1.0f))[0], 0x3f800000);
}

}  // namespace
}  // namespace tessera::simd
