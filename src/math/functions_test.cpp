// Tests for the lane-generic elementary functions: accuracy against double-precision std:: references
// over dense sweeps, edge-input tables (+-0, +-inf, NaN, subnormals, huge values), and bit-identical
// results for float, Float<1>, Float<4>, Float<8> and Float<16>.
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/math/functions.hpp>

namespace tessera {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kMax = std::numeric_limits<float>::max();
constexpr float kMinNormal = std::numeric_limits<float>::min();
constexpr float kMinSub = std::numeric_limits<float>::denorm_min();
constexpr float kPiF = std::numbers::pi_v<float>;

uint32_t bitsOf(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}
float fromBits(uint32_t u) {
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

// Error of `got` in units of the float ulp at the exact result `ref` (the spacing of floats around
// |ref|; subnormal spacing below the normal range). A reference beyond FLT_MAX counts as infinity.
double ulpError(float got, double ref) {
  if (std::isnan(ref)) return std::isnan(got) ? 0.0 : 1e30;
  if (std::fabs(ref) > 3.4028235677973366e38) ref = std::copysign(INFINITY, ref);
  if (std::isinf(ref) || std::isinf(got)) return double(got) == ref ? 0.0 : 1e30;
  int e;
  std::frexp(std::max(std::fabs(ref), double(kMinNormal)), &e);
  return std::fabs(double(got) - ref) / std::ldexp(1.0, e - 24);
}

struct Worst {
  double err = 0;
  float at = 0;
  void add(double e, float x) {
    if (e > err) err = e, at = x;
  }
};

// Sweep n + 1 evenly spaced inputs in [lo, hi]; returns the worst ulp error. absTol: errors up to this
// absolute amount also pass (for functions with zeros inside the range).
Worst sweep(const std::function<float(float)>& fn, const std::function<double(double)>& ref, float lo,
            float hi, int n, double absTol = 0) {
  Worst w;
  for (int i = 0; i <= n; ++i) {
    const float x = lo + (hi - lo) * (static_cast<float>(i) / static_cast<float>(n));
    const float got = fn(x);
    const double r = ref(double(x));
    double e = ulpError(got, r);
    if (absTol > 0 && std::fabs(double(got) - r) <= absTol) e = 0;
    w.add(e, x);
  }
  return w;
}
// Every `stride`-th positive float bit pattern in [lo, hi] (so every binade is covered evenly).
Worst sweepBits(const std::function<float(float)>& fn, const std::function<double(double)>& ref, float lo,
                float hi, uint32_t stride) {
  Worst w;
  for (uint32_t b = bitsOf(lo); b <= bitsOf(hi); b += stride) {
    const float x = fromBits(b);
    w.add(ulpError(fn(x), ref(double(x))), x);
  }
  return w;
}

#define EXPECT_WORST_LE(worst, limit)                     \
  do {                                                    \
    const Worst w_ = (worst);                             \
    EXPECT_LE(w_.err, limit) << "worst at x = " << w_.at; \
  } while (0)

// ---- accuracy --------------------------------------------------------------------------------------------
TEST(FunctionsTest, Exp2Accuracy) {
  auto f = [](float x) { return exp2(x); };
  auto r = [](double x) { return std::exp2(x); };
  EXPECT_WORST_LE(sweep(f, r, -1.0f, 1.0f, 1000000), 2.0);
  EXPECT_WORST_LE(sweep(f, r, -126.0f, 128.0f, 1000000), 2.0);
  EXPECT_WORST_LE(sweep(f, r, -150.0f, -126.0f, 200000), 1.0);  // subnormal results: one rounding
  EXPECT_WORST_LE(sweepBits(f, r, kMinSub, 1e-3f, 4099), 1.0);  // exp2 of tiny x is 1
}

TEST(FunctionsTest, ExpAccuracy) {
  auto f = [](float x) { return exp(x); };
  auto r = [](double x) { return std::exp(x); };
  EXPECT_WORST_LE(sweep(f, r, -1.0f, 1.0f, 1000000), 2.0);
  EXPECT_WORST_LE(sweep(f, r, -103.0f, 89.0f, 1000000), 2.0);
  EXPECT_WORST_LE(sweep(f, r, -90.0f, 90.0f, 1000000), 2.0);
}

TEST(FunctionsTest, Log2AndLogAccuracy) {
  auto f2 = [](float x) { return log2(x); };
  auto r2 = [](double x) { return std::log2(x); };
  auto fe = [](float x) { return log(x); };
  auto re = [](double x) { return std::log(x); };
  // Every binade, subnormals included.
  EXPECT_WORST_LE(sweepBits(f2, r2, kMinSub, kMax, 997), 1.0);
  EXPECT_WORST_LE(sweepBits(fe, re, kMinSub, kMax, 997), 1.0);
  // Dense around 1, where the result goes to zero (relative accuracy still holds).
  EXPECT_WORST_LE(sweepBits(f2, r2, 0.5f, 2.0f, 7), 1.0);
  EXPECT_WORST_LE(sweepBits(fe, re, 0.5f, 2.0f, 7), 1.0);
}

// log2Float (the samplers' level of detail) is accurate in absolute terms: within 1.2e-7 of log2 where
// |log2 x| <= 1, and within 1.2e-7 |log2 x| beyond, in every binade, subnormals included; exact at
// powers of two.
TEST(FunctionsTest, Log2FloatIsWithinAnUlpOfLog2sMagnitude) {
  double worst = 0;
  for (uint32_t b = 1; b < 0x7f800000u; b += 101) {
    const float x = fromBits(b);
    const double r = std::log2(double(x));
    worst = std::max(worst, std::fabs(double(log2Float(x)) - r) / std::max(1.0, std::fabs(r)));
  }
  EXPECT_LE(worst, 1.2e-7);
  EXPECT_GT(worst, 0.0);  // the sweep reached inexact results
  for (int k = -149; k < 128; ++k) EXPECT_EQ(log2Float(std::ldexp(1.0f, k)), float(k)) << k;
}

TEST(FunctionsTest, PowAccuracy) {
  std::mt19937 rng(30);
  double worst = 0;
  auto check = [&](float x, float y) {
    const double r = std::pow(double(x), double(y));
    if (!(r > 1e-37 && r < 1e38)) return;  // normal results only
    worst = std::max(worst, std::fabs(double(pow(x, y)) - r) / r);
  };
  std::uniform_real_distribution<float> x01(0, 1), x4(0, 4), yGamma(0.3f, 3.0f), yWide(-40, 40);
  for (int i = 0; i < 500000; ++i) {
    check(x01(rng), yGamma(rng));  // gamma curves, specular exponents
    check(x4(rng), yWide(rng));
  }
  for (int i = 0; i < 100000; ++i) {
    std::uniform_real_distribution<float> e(-120, 120);
    const float x = std::exp2(e(rng));
    check(x, std::uniform_real_distribution<float>(-1.0f, 1.0f)(rng));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst, 4e-7);  // in practice ~1-2 ulp
  // Exact cases.
  EXPECT_EQ(pow(2.0f, 10.0f), 1024.0f);
  EXPECT_EQ(pow(3.0f, 2.0f), 9.0f);
  EXPECT_EQ(pow(4.0f, 0.5f), 2.0f);
  EXPECT_EQ(pow(0.5f, -3.0f), 8.0f);
}

TEST(FunctionsTest, SinCosAccuracy) {
  auto fs = [](float x) { return sin(x); };
  auto rs = [](double x) { return std::sin(x); };
  auto fc = [](float x) { return cos(x); };
  auto rc = [](double x) { return std::cos(x); };
  EXPECT_WORST_LE(sweep(fs, rs, -10.0f, 10.0f, 2000000), 2.0);
  EXPECT_WORST_LE(sweep(fc, rc, -10.0f, 10.0f, 2000000), 2.0);
  // Large arguments: 3 ulp, or 1e-7 absolute close to the zeros where the result is tiny.
  EXPECT_WORST_LE(sweep(fs, rs, -1e5f, 1e5f, 2000000, 1e-7), 3.0);
  EXPECT_WORST_LE(sweep(fc, rc, -1e5f, 1e5f, 2000000, 1e-7), 3.0);
  // Near zero sin(x) ~ x: relative accuracy all the way down.
  EXPECT_WORST_LE(sweepBits(fs, rs, kMinSub, 0.5f, 1001), 1.0);
  // The floats nearest the multiples of pi / 2 (worst cancellation in the reduction).
  double worstAbs = 0;
  for (int k = -20000; k <= 20000; ++k) {
    const float x = static_cast<float>(k * (std::numbers::pi / 2));
    worstAbs = std::max({worstAbs, std::fabs(double(sin(x)) - std::sin(double(x))),
                         std::fabs(double(cos(x)) - std::cos(double(x)))});
  }
  EXPECT_LT(worstAbs, 1e-7);
}

TEST(FunctionsTest, TanAccuracy) {
  auto f = [](float x) { return tan(x); };
  auto r = [](double x) { return std::tan(x); };
  EXPECT_WORST_LE(sweep(f, r, -1.5f, 1.5f, 1000000), 4.0);
  EXPECT_WORST_LE(sweep(f, r, -20.0f, 20.0f, 1000000, 1e-7), 4.0);
}

TEST(FunctionsTest, InverseTrigAccuracy) {
  EXPECT_WORST_LE(
      sweep([](float x) { return atan(x); }, [](double x) { return std::atan(x); }, -50, 50, 1000000), 3.0);
  EXPECT_WORST_LE(
      sweepBits([](float x) { return atan(x); }, [](double x) { return std::atan(x); }, kMinSub, kMax, 997),
      3.0);
  EXPECT_WORST_LE(
      sweep([](float x) { return asin(x); }, [](double x) { return std::asin(x); }, -1, 1, 1000000), 3.0);
  EXPECT_WORST_LE(
      sweep([](float x) { return acos(x); }, [](double x) { return std::acos(x); }, -1, 1, 1000000), 3.0);
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> d(-10, 10);
  Worst w;
  for (int i = 0; i < 1000000; ++i) {
    const float y = d(rng), x = d(rng);
    w.add(ulpError(atan2(y, x), std::atan2(double(y), double(x))), y);
  }
  // Points on the axes and on the diagonals.
  for (float v : {0.5f, 1.0f, 3.0f, 1e-20f, 1e20f})
    for (float sy : {-1.0f, 1.0f})
      for (float sx : {-1.0f, 1.0f}) {
        w.add(ulpError(atan2(sy * v, sx * v), std::atan2(double(sy * v), double(sx * v))), v);
        w.add(ulpError(atan2(sy * v, sx * 1.0f), std::atan2(double(sy * v), double(sx))), v);
      }
  EXPECT_LE(w.err, 3.0) << w.at;
}

// ---- edge inputs
// -------------------------------------------------------------------------------------------
struct Edge {
  float in;
  float expected;
};
void expectSame(float got, float expected, const char* what, float in) {
  if (std::isnan(expected)) {
    EXPECT_EQ(bitsOf(got), 0x7fc00000u) << what << "(" << in << ") should be the canonical NaN, got " << got;
  } else {
    EXPECT_EQ(bitsOf(got), bitsOf(expected))
        << what << "(" << in << ") = " << got << ", expected " << expected;
  }
}

TEST(FunctionsTest, EdgeInputsOneArgument) {
  const float negNaN = -kNaN;
  const float snanLike = fromBits(0x7fa00001u);  // a NaN with a payload
  struct Case {
    const char* name;
    float (*fn)(float);
    std::vector<Edge> edges;
  };
  const Case cases[] = {
      {"exp2",
       [](float x) { return exp2(x); },
       {{0.0f, 1.0f},       {-0.0f, 1.0f},    {1.0f, 2.0f},         {-1.0f, 0.5f},      {10.0f, 1024.0f},
        {127.0f, 0x1p127f}, {128.0f, kInf},   {-126.0f, 0x1p-126f}, {-149.0f, kMinSub}, {-149.5f, kMinSub},
        {-151.0f, 0.0f},    {-1000.0f, 0.0f}, {1000.0f, kInf},      {kInf, kInf},       {-kInf, 0.0f},
        {kNaN, kNaN},       {negNaN, kNaN},   {snanLike, kNaN},     {kMinSub, 1.0f},    {kMax, kInf},
        {-kMax, 0.0f}}},
      {"exp",
       [](float x) { return exp(x); },
       {{0.0f, 1.0f},
        {-0.0f, 1.0f},
        {89.0f, kInf},
        {-104.0f, 0.0f},
        {kInf, kInf},
        {-kInf, 0.0f},
        {kNaN, kNaN},
        {kMinSub, 1.0f},
        {kMax, kInf},
        {-kMax, 0.0f}}},
      {"log2",
       [](float x) { return log2(x); },
       {{1.0f, 0.0f},
        {2.0f, 1.0f},
        {0.5f, -1.0f},
        {1024.0f, 10.0f},
        {0x1p-126f, -126.0f},
        {kMinSub, -149.0f},
        {0x1p-140f, -140.0f},
        {0.0f, -kInf},
        {-0.0f, -kInf},
        {-1.0f, kNaN},
        {-kMinSub, kNaN},
        {kInf, kInf},
        {-kInf, kNaN},
        {kNaN, kNaN},
        {snanLike, kNaN},
        {0x1p127f, 127.0f}}},
      {"log2Float",
       [](float x) { return log2Float(x); },
       {{1.0f, 0.0f},
        {0.5f, -1.0f},
        {kMinSub, -149.0f},
        {0.0f, -kInf},
        {-0.0f, -kInf},
        {-kMinSub, kNaN},
        {kInf, kInf},
        {-kInf, kNaN},
        {kNaN, kNaN},
        {snanLike, kNaN},
        {kMax, 128.0f}}},
      {"log",
       [](float x) { return log(x); },
       {{1.0f, 0.0f},
        {0.0f, -kInf},
        {-0.0f, -kInf},
        {-2.0f, kNaN},
        {kInf, kInf},
        {-kInf, kNaN},
        {kNaN, kNaN}}},
      {"sin",
       [](float x) { return sin(x); },
       {{0.0f, 0.0f},
        {-0.0f, -0.0f},
        {kMinSub, kMinSub},
        {-kMinSub, -kMinSub},
        {1e-30f, 1e-30f},
        {kInf, kNaN},
        {-kInf, kNaN},
        {kNaN, kNaN}}},
      {"cos",
       [](float x) { return cos(x); },
       {{0.0f, 1.0f}, {-0.0f, 1.0f}, {kMinSub, 1.0f}, {kInf, kNaN}, {-kInf, kNaN}, {kNaN, kNaN}}},
      {"tan",
       [](float x) { return tan(x); },
       {{0.0f, 0.0f}, {-0.0f, -0.0f}, {kMinSub, kMinSub}, {kInf, kNaN}, {kNaN, kNaN}}},
      {"atan",
       [](float x) { return atan(x); },
       {{0.0f, 0.0f},
        {-0.0f, -0.0f},
        {kMinSub, kMinSub},
        {kInf, kPiF / 2},
        {-kInf, -kPiF / 2},
        {kNaN, kNaN},
        {kMax, kPiF / 2},
        {1.0f, kPiF / 4}}},
      {"asin",
       [](float x) { return asin(x); },
       {{0.0f, 0.0f},
        {-0.0f, -0.0f},
        {1.0f, kPiF / 2},
        {-1.0f, -kPiF / 2},
        {1.0000001f, kNaN},
        {-2.0f, kNaN},
        {kInf, kNaN},
        {kNaN, kNaN},
        {kMinSub, kMinSub}}},
      {"acos",
       [](float x) { return acos(x); },
       {{1.0f, 0.0f},
        {-1.0f, kPiF},
        {0.0f, kPiF / 2},
        {-0.0f, kPiF / 2},
        {1.0000001f, kNaN},
        {-kInf, kNaN},
        {kNaN, kNaN}}},
      {"fract",
       [](float x) { return fract(x); },
       {{0.0f, 0.0f},
        {1.0f, 0.0f},
        {2.25f, 0.25f},
        {-0.25f, 0.75f},
        {-1e-9f, 0.99999994f},
        {-kMinSub, 0.99999994f},
        {1e20f, 0.0f},
        {kInf, kNaN},
        {-kInf, kNaN},
        {kNaN, kNaN}}},
      {"sign",
       [](float x) { return sign(x); },
       {{3.0f, 1.0f},
        {-3.0f, -1.0f},
        {0.0f, 0.0f},
        {-0.0f, -0.0f},
        {kMinSub, 1.0f},
        {-kMinSub, -1.0f},
        {kInf, 1.0f},
        {-kInf, -1.0f},
        {kNaN, kNaN}}},
  };
  for (const Case& c : cases)
    for (const Edge& e : c.edges) expectSame(c.fn(e.in), e.expected, c.name, e.in);
}

TEST(FunctionsTest, EdgeInputsPow) {
  struct PowCase {
    float x, y, expected;
  };
  const PowCase cases[] = {
      {2.0f, 0.0f, 1.0f},        {kNaN, 0.0f, 1.0f},        {-3.0f, -0.0f, 1.0f},     {kInf, 0.0f, 1.0f},
      {1.0f, kNaN, 1.0f},        {1.0f, kInf, 1.0f},        {1.0f, -1e30f, 1.0f},     {0.0f, 2.0f, 0.0f},
      {-0.0f, 2.0f, 0.0f},       {0.0f, 0.5f, 0.0f},        {0.0f, -1.0f, kInf},      {0.0f, kNaN, kNaN},
      {0.0f, kInf, 0.0f},        {0.0f, -kInf, kInf},       {-1.0f, 2.0f, kNaN},      {-kMinSub, 0.5f, kNaN},
      {-kInf, 2.0f, kNaN},       {kInf, 2.0f, kInf},        {kInf, -2.0f, 0.0f},      {kNaN, 1.0f, kNaN},
      {2.0f, kNaN, kNaN},        {0.5f, kInf, 0.0f},        {0.5f, -kInf, kInf},      {2.0f, kInf, kInf},
      {2.0f, -kInf, 0.0f},       {2.0f, 128.0f, kInf},      {2.0f, -149.0f, kMinSub}, {2.0f, -200.0f, 0.0f},
      {1.0000001f, 1e30f, kInf}, {0.9999999f, 1e30f, 0.0f}, {kMinSub, 1.0f, kMinSub}, {kMinSub, 0.0f, 1.0f},
      {kMax, 1.0f, kMax},        {kMax, 2.0f, kInf},        {4.0f, -0.5f, 0.5f},
  };
  for (const PowCase& c : cases) {
    const float got = pow(c.x, c.y);
    if (std::isnan(c.expected))
      EXPECT_EQ(bitsOf(got), 0x7fc00000u) << "pow(" << c.x << ", " << c.y << ") = " << got;
    else
      EXPECT_EQ(bitsOf(got), bitsOf(c.expected)) << "pow(" << c.x << ", " << c.y << ") = " << got;
  }
}

TEST(FunctionsTest, EdgeInputsAtan2) {
  const float pi = kPiF, pio2 = kPiF / 2, pio4 = kPiF / 4, tpio4 = 2.3561945f;
  struct Case {
    float y, x, expected;
  };
  const Case cases[] = {
      {0.0f, 0.0f, 0.0f},    {-0.0f, 0.0f, -0.0f},   {0.0f, -0.0f, pi},      {-0.0f, -0.0f, -pi},
      {0.0f, 5.0f, 0.0f},    {-0.0f, 5.0f, -0.0f},   {0.0f, -5.0f, pi},      {-0.0f, -5.0f, -pi},
      {3.0f, 0.0f, pio2},    {3.0f, -0.0f, pio2},    {-3.0f, 0.0f, -pio2},   {kInf, kInf, pio4},
      {-kInf, kInf, -pio4},  {kInf, -kInf, tpio4},   {-kInf, -kInf, -tpio4}, {kInf, 1.0f, pio2},
      {-kInf, -1.0f, -pio2}, {1.0f, kInf, 0.0f},     {-1.0f, kInf, -0.0f},   {1.0f, -kInf, pi},
      {-1.0f, -kInf, -pi},   {kNaN, 1.0f, kNaN},     {1.0f, kNaN, kNaN},     {kNaN, kNaN, kNaN},
      {1.0f, 1.0f, pio4},    {-1.0f, -1.0f, -tpio4}, {kMax, kMax, pio4},     {kMinSub, kMinSub, pio4},
      {kMinSub, kMax, 0.0f}, {kMax, kMinSub, pio2},
  };
  for (const Case& c : cases) {
    const float got = atan2(c.y, c.x);
    if (std::isnan(c.expected))
      EXPECT_EQ(bitsOf(got), 0x7fc00000u) << "atan2(" << c.y << ", " << c.x << ")";
    else
      EXPECT_EQ(bitsOf(got), bitsOf(c.expected)) << "atan2(" << c.y << ", " << c.x << ") = " << got;
  }
}

TEST(FunctionsTest, StepAndSmoothstep) {
  EXPECT_EQ(step(1.0f, 0.5f), 0.0f);
  EXPECT_EQ(step(1.0f, 1.0f), 1.0f);  // x >= edge gives 1
  EXPECT_EQ(step(1.0f, 2.0f), 1.0f);
  EXPECT_EQ(step(1.0f, kNaN), 1.0f);
  EXPECT_EQ(smoothstep(0.0f, 1.0f, -1.0f), 0.0f);
  EXPECT_EQ(smoothstep(0.0f, 1.0f, 0.0f), 0.0f);
  EXPECT_EQ(smoothstep(0.0f, 1.0f, 0.5f), 0.5f);
  EXPECT_EQ(smoothstep(0.0f, 1.0f, 1.0f), 1.0f);
  EXPECT_EQ(smoothstep(0.0f, 1.0f, 7.0f), 1.0f);
  EXPECT_EQ(smoothstep(2.0f, 4.0f, 3.0f), 0.5f);
  EXPECT_FLOAT_EQ(smoothstep(0.0f, 2.0f, 0.5f), 0.15625f);  // t = 0.25: 0.0625 * 2.5
  EXPECT_EQ(smoothstep(0.0f, 1.0f, kNaN), 0.0f);
  for (int i = 0; i <= 100; ++i) {  // monotonic on [e0, e1]
    const float a = smoothstep(-1.0f, 3.0f, -1.0f + 0.04f * i),
                b = smoothstep(-1.0f, 3.0f, -1.0f + 0.04f * (i + 1));
    EXPECT_LE(a, b);
  }
  EXPECT_EQ(fract(5.75f), 0.75f);
  EXPECT_EQ(fract(-5.75f), 0.25f);
}

// ---- bit-identical results across lane widths ------------------------------------------------------------
std::vector<float> laneInputs(float lo, float hi, int count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(lo, hi);
  std::vector<float> v = {0.0f,   -0.0f,  1.0f,    -1.0f,   0.5f,        -0.5f,      2.0f, kInf,
                          -kInf,  kNaN,   -kNaN,   kMinSub, -kMinSub,    kMinNormal, kMax, -kMax,
                          1e-30f, 100.0f, -100.0f, 1e5f,    0.99999994f, 1.0000001f};
  while (static_cast<int>(v.size()) < count) v.push_back(d(rng));
  while (v.size() % 16 != 0) v.push_back(d(rng));
  return v;
}

template <int N, class Fn>
void expectLanesMatchScalar(const char* name, Fn fn, const std::vector<float>& a,
                            const std::vector<float>& b) {
  using F = simd::Float<N>;
  for (size_t i = 0; i < a.size(); i += N) {
    const F r = fn(F::load(&a[i]), F::load(&b[i]));
    for (int k = 0; k < N; ++k) {
      const float s = fn(a[i + k], b[i + k]);
      ASSERT_EQ(bitsOf(r[k]), bitsOf(s)) << name << " N=" << N << " inputs " << a[i + k] << ", " << b[i + k];
    }
  }
}
template <class Fn>
void expectAllWidthsMatch(const char* name, Fn fn, const std::vector<float>& a, const std::vector<float>& b) {
  expectLanesMatchScalar<1>(name, fn, a, b);
  expectLanesMatchScalar<4>(name, fn, a, b);
  expectLanesMatchScalar<8>(name, fn, a, b);
  expectLanesMatchScalar<16>(name, fn, a, b);
}

#define TESSERA_UNARY(f) [](auto x, auto) { return f(x); }
#define TESSERA_BINARY(f) [](auto x, auto y) { return f(x, y); }

TEST(FunctionsTest, BitIdenticalAcrossLaneWidths) {
  const auto wide = laneInputs(-200.0f, 200.0f, 4096, 40);
  const auto huge = laneInputs(-1e6f, 1e6f, 4096, 41);
  const auto unit = laneInputs(-1.2f, 1.2f, 4096, 42);
  const auto pos = laneInputs(0.0f, 50.0f, 4096, 43);
  const auto other = laneInputs(-60.0f, 60.0f, 4096, 44);
  for (const auto* in : {&wide, &huge, &unit, &pos}) {
    const auto& v = *in;
    expectAllWidthsMatch("exp2", TESSERA_UNARY(exp2), v, v);
    expectAllWidthsMatch("exp", TESSERA_UNARY(exp), v, v);
    expectAllWidthsMatch("log2", TESSERA_UNARY(log2), v, v);
    expectAllWidthsMatch("log2Float", TESSERA_UNARY(log2Float), v, v);
    expectAllWidthsMatch("log", TESSERA_UNARY(log), v, v);
    expectAllWidthsMatch("sin", TESSERA_UNARY(sin), v, v);
    expectAllWidthsMatch("cos", TESSERA_UNARY(cos), v, v);
    expectAllWidthsMatch("tan", TESSERA_UNARY(tan), v, v);
    expectAllWidthsMatch("atan", TESSERA_UNARY(atan), v, v);
    expectAllWidthsMatch("asin", TESSERA_UNARY(asin), v, v);
    expectAllWidthsMatch("acos", TESSERA_UNARY(acos), v, v);
    expectAllWidthsMatch("fract", TESSERA_UNARY(fract), v, v);
    expectAllWidthsMatch("sign", TESSERA_UNARY(sign), v, v);
    expectAllWidthsMatch("pow", TESSERA_BINARY(pow), v, other);
    expectAllWidthsMatch("pow", TESSERA_BINARY(pow), pos, v);
    expectAllWidthsMatch("atan2", TESSERA_BINARY(atan2), v, other);
    expectAllWidthsMatch("atan2", TESSERA_BINARY(atan2), other, v);
    expectAllWidthsMatch("step", TESSERA_BINARY(step), v, other);
    expectAllWidthsMatch(
        "smoothstep", [](auto x, auto y) { return smoothstep(decltype(x)(-1.0f), decltype(x)(2.0f), x * y); },
        v, other);
  }
}

// ---- double versions for the matrix builders -----------------------------------------------------------
TEST(FunctionsTest, DoubleSinCosAtan2MatchLibm) {
  double worstS = 0, worstC = 0, worstA = 0;
  auto rel = [](double got, double ref) { return std::fabs(got - ref) / std::max(std::fabs(ref), 1e-300); };
  for (int i = 0; i <= 1000000; ++i) {
    const double x = -1000.0 + 2000.0 * i / 1000000;
    worstS = std::max(worstS, rel(sin(x), std::sin(x)));
    worstC = std::max(worstC, rel(cos(x), std::cos(x)));
    const double y = std::sin(x * 0.37) * 3, xx = std::cos(x * 1.1) * 0.5;
    worstA = std::max(worstA, rel(atan2(y, xx), std::atan2(y, xx)));
  }
  const double eps = std::numeric_limits<double>::epsilon();
  EXPECT_LE(worstS, 2 * eps);
  EXPECT_LE(worstC, 2 * eps);
  EXPECT_LE(worstA, 4 * eps);
  EXPECT_EQ(sin(0.0), 0.0);
  EXPECT_TRUE(std::signbit(sin(-0.0)));
  EXPECT_EQ(cos(0.0), 1.0);
  EXPECT_TRUE(std::isnan(sin(std::numeric_limits<double>::infinity())));
  EXPECT_EQ(atan2(0.0, -1.0), std::numbers::pi);
  EXPECT_EQ(atan2(-0.0, -0.0), -std::numbers::pi);
  EXPECT_EQ(atan2(1.0, 0.0), std::numbers::pi / 2);
  EXPECT_NEAR(atan2(std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()),
              3 * std::numbers::pi / 4, 1e-15);
  EXPECT_NEAR(atan2(1e-300, 1e300), 0.0, 1e-300);
  EXPECT_NEAR(atan2(1e300, 1e-300), std::numbers::pi / 2, 1e-15);
}

}  // namespace
}  // namespace tessera
