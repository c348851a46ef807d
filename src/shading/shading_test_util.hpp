// Helpers for the shading tests: double-precision vectors for the reference formulas, lane loading,
// and the width-independence check (the same bits per lane for float and Float<1, 4, 8, 16>).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/math/vec.hpp>
#include <tessera/simd/lanes.hpp>

namespace tessera::shading::test {

inline Vec3d toDouble(const Vec3f& v) { return {double(v.x), double(v.y), double(v.z)}; }
inline Vec3d unitD(const Vec3d& v) { return v / std::sqrt(dot(v, v)); }
inline Vec3f unitF(const Vec3d& v) { return Vec3f(unitD(v)); }

// |got - want| <= abs + rel * |want|, with both values in the message.
inline void expectClose(double got, double want, double rel, double abs, const std::string& what) {
  EXPECT_LE(std::fabs(got - want), abs + rel * std::fabs(want))
      << what << ": got " << got << ", want " << want;
}
inline void expectClose3(const Vec3f& got, const Vec3d& want, double rel, double abs,
                         const std::string& what) {
  expectClose(got.x, want.x, rel, abs, what + ".x");
  expectClose(got.y, want.y, rel, abs, what + ".y");
  expectClose(got.z, want.z, rel, abs, what + ".z");
}

template <class F> F lanes(const std::vector<float>& v, size_t at) {
  if constexpr (std::is_same_v<F, float>) {
    return v[at];
  } else {
    F r;
    for (int i = 0; i < F::kLanes; ++i) r.set(i, v[at + size_t(i)]);
    return r;
  }
}
template <class F> float lane(const F& x, int i) {
  if constexpr (std::is_same_v<F, float>) {
    (void)i;
    return x;
  } else {
    return x[i];
  }
}

constexpr int kWidthInputs = 12;  // random inputs per evaluation, in [-1, 1] unless mapped by fn
constexpr size_t kWidthCount = 512;

inline std::array<std::vector<float>, kWidthInputs> widthInputs(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::array<std::vector<float>, kWidthInputs> in;
  for (auto& v : in) {
    v.resize(kWidthCount);
    for (auto& x : v) x = u(rng);
  }
  // A few edge values, so the guards are exercised at every width.
  const float edges[] = {0.0f, -0.0f, 1.0f, -1.0f, 1e-30f, 0.5f};
  for (size_t k = 0; k < 6; ++k)
    for (auto& v : in) v[k * 7 + 3] = edges[k];
  return in;
}

// fn: [&]<class F>(const std::array<F, kWidthInputs>&) -> std::array<F, M>. Returns the result bits.
template <class F, class Fn>
std::vector<uint32_t> bitsAt(const std::array<std::vector<float>, kWidthInputs>& in, Fn fn) {
  constexpr int kWidth = simd::LaneTraits<F>::kLanes;
  std::vector<uint32_t> out;
  for (size_t at = 0; at < kWidthCount; at += kWidth) {
    std::array<F, kWidthInputs> a;
    for (int k = 0; k < kWidthInputs; ++k) a[size_t(k)] = lanes<F>(in[size_t(k)], at);
    const auto r = fn(a);
    for (int i = 0; i < kWidth; ++i) {
      for (const F& v : r) {
        const float x = lane(v, i);
        uint32_t u;
        std::memcpy(&u, &x, 4);
        out.push_back(u);
      }
    }
  }
  return out;
}

// Float<4> is the reference; float and Float<1> only where the function does not take quads.
template <bool kScalarToo = true, class Fn> void expectSameBitsAtEveryWidth(const std::string& what, Fn fn) {
  const auto in = widthInputs(7);
  const auto reference = bitsAt<Float<4>>(in, fn);
  ASSERT_FALSE(reference.empty());
  if constexpr (kScalarToo) {
    EXPECT_EQ(bitsAt<float>(in, fn), reference) << what << ": float";
    EXPECT_EQ(bitsAt<Float<1>>(in, fn), reference) << what << ": Float<1>";
  }
  EXPECT_EQ(bitsAt<Float<8>>(in, fn), reference) << what << ": Float<8>";
  EXPECT_EQ(bitsAt<Float<16>>(in, fn), reference) << what << ": Float<16>";
}

}  // namespace tessera::shading::test
