// Perlin noise, fBm, turbulence and the colour patterns of procedural.hpp.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/texture/procedural.hpp>

namespace tessera {
namespace {

// Perlin's ImprovedNoise.java, in double, as a reference (the same algorithm and table).
double fadeD(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
double lerpD(double t, double a, double b) { return a + t * (b - a); }
double gradD(int hash, double x, double y, double z) {
  const int h = hash & 15;
  const double u = h < 8 ? x : y, v = h < 4 ? y : h == 12 || h == 14 ? x : z;
  return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}
double referenceNoise(double x, double y, double z) {
  const auto p = [](int i) { return static_cast<int>(kPerlinPermutation[static_cast<size_t>(i & 255)]); };
  const int X = static_cast<int>(std::floor(x)) & 255, Y = static_cast<int>(std::floor(y)) & 255,
            Z = static_cast<int>(std::floor(z)) & 255;
  x -= std::floor(x);
  y -= std::floor(y);
  z -= std::floor(z);
  const double u = fadeD(x), v = fadeD(y), w = fadeD(z);
  const int A = p(X) + Y, AA = p(A) + Z, AB = p(A + 1) + Z, B = p(X + 1) + Y, BA = p(B) + Z,
            BB = p(B + 1) + Z;
  return lerpD(w,
               lerpD(v, lerpD(u, gradD(p(AA), x, y, z), gradD(p(BA), x - 1, y, z)),
                     lerpD(u, gradD(p(AB), x, y - 1, z), gradD(p(BB), x - 1, y - 1, z))),
               lerpD(v, lerpD(u, gradD(p(AA + 1), x, y, z - 1), gradD(p(BA + 1), x - 1, y, z - 1)),
                     lerpD(u, gradD(p(AB + 1), x, y - 1, z - 1), gradD(p(BB + 1), x - 1, y - 1, z - 1))));
}

uint32_t bitsOf(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

// Deterministic sample points, including negatives, lattice points and large coordinates.
std::vector<Vec3f> samplePoints(int n) {
  std::vector<Vec3f> pts;
  uint32_t s = 987654321u;
  const auto next = [&s] {
    s = s * 1664525u + 1013904223u;
    return static_cast<float>(s >> 8) / 16777216.0f;  // [0, 1)
  };
  for (int i = 0; i < n; ++i) {
    const float scale = i % 7 == 0 ? 3000.0f : 40.0f;
    pts.push_back({(next() - 0.5f) * scale, (next() - 0.5f) * scale, (next() - 0.5f) * scale});
  }
  pts.push_back({0, 0, 0});
  pts.push_back({-1, 5, 255});
  pts.push_back({-1e-9f, 1e-9f, 0.5f});
  pts.push_back({16777216.0f, -3.5f, 2.25f});
  while (pts.size() % 16 != 0) pts.push_back({0.25f, 0.5f, 0.75f});
  return pts;
}

TEST(Procedural, PermutationIsPerlinsTable) {
  const std::set<int> values(kPerlinPermutation.begin(), kPerlinPermutation.end());
  EXPECT_EQ(values.size(), 256u);
  EXPECT_EQ(kPerlinPermutation[0], 151);
  EXPECT_EQ(kPerlinPermutation[255], 180);
  // The value Perlin's Java class is known to return for its classic example.
  EXPECT_NEAR(referenceNoise(3.14, 42, 7), 0.13691995878400012, 1e-15);
  EXPECT_NEAR(noise3(3.14f, 42.0f, 7.0f), 0.136919958784, 2e-6);
}

TEST(Procedural, MatchesTheDoubleReference) {
  for (const Vec3f& p : samplePoints(4000)) {
    if (std::fabs(p.x) > 1e6f) continue;  // the double reference's int cast would overflow
    EXPECT_NEAR(noise3(p.x, p.y, p.z), referenceNoise(p.x, p.y, p.z), 2e-5)
        << p.x << " " << p.y << " " << p.z;
  }
}

TEST(Procedural, ZeroAtLatticePoints) {
  for (int x = -20; x <= 20; x += 3) {
    for (int y = -20; y <= 20; y += 5) {
      for (int z = -300; z <= 300; z += 37) {
        EXPECT_EQ(noise3(float(x), float(y), float(z)), 0.0f);
        EXPECT_EQ(noise2(float(x), float(z)), 0.0f);
      }
    }
  }
}

TEST(Procedural, BoundedAndPeriodic) {
  float largest = 0.0f;
  for (const Vec3f& p : samplePoints(20000)) {
    const float n = noise3(p.x, p.y, p.z);
    largest = std::max(largest, std::fabs(n));
    ASSERT_LE(std::fabs(noise2(p.x, p.y)), 1.0f);
    // Period 256 along each axis: bit for bit where p + 256 is exact (p on a 1/1024 grid, |p| < 1000).
    if (std::fabs(p.x) < 1000.0f && std::fabs(p.y) < 1000.0f && std::fabs(p.z) < 1000.0f) {
      const Vec3f q{std::round(p.x * 1024.0f) / 1024.0f, std::round(p.y * 1024.0f) / 1024.0f,
                    std::round(p.z * 1024.0f) / 1024.0f};
      ASSERT_EQ(bitsOf(noise3(q.x + 256.0f, q.y, q.z - 256.0f)), bitsOf(noise3(q.x, q.y, q.z)));
    }
  }
  EXPECT_LE(largest, 1.0f);
  EXPECT_GT(largest, 0.5f);  // it does vary
}

TEST(Procedural, Continuous) {
  // Steps of 1e-3 change the noise by at most ~1e-3 times the gradient bound (|grad noise| < 3);
  // crossing cell boundaries (x = 1, 2, ...) included.
  for (int axis = 0; axis < 3; ++axis) {
    Vec3f p{0.37f, -2.61f, 5.05f};
    float previous = noise3(p.x, p.y, p.z);
    for (int i = 0; i < 4000; ++i) {
      p[axis] += 1e-3f;
      const float n = noise3(p.x, p.y, p.z);
      ASSERT_LE(std::fabs(n - previous), 3.5e-3f) << "axis " << axis << " step " << i;
      previous = n;
    }
  }
}

TEST(Procedural, Noise2IsNoise3OnTheZeroPlaneBitForBit) {
  for (const Vec3f& p : samplePoints(3000))
    ASSERT_EQ(bitsOf(noise2(p.x, p.y)), bitsOf(noise3(p.x, p.y, 0.0f)));
}

TEST(Procedural, FbmAndTurbulenceRanges) {
  EXPECT_EQ(fractalBound(1), 1.0f);
  EXPECT_EQ(fractalBound(6), 1.96875f);
  float lo = 0, hi = 0;
  for (const Vec3f& p : samplePoints(5000)) {
    const float f = fbm(p, 6);
    const float t = turbulence(p, 6);
    ASSERT_LE(std::fabs(f), fractalBound(6));
    ASSERT_GE(t, 0.0f);
    ASSERT_LE(t, fractalBound(6));
    ASSERT_GE(t, std::fabs(f) - 1e-6f);  // |sum| <= sum of |.|
    ASSERT_LE(std::fabs(fbm(Vec2f{p.x, p.y}, 4)), fractalBound(4));
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  EXPECT_LT(lo, -0.5f);
  EXPECT_GT(hi, 0.5f);
  // One octave is the noise itself.
  EXPECT_EQ(fbm(Vec3f{1.3f, 2.7f, -0.4f}, 1), noise3(1.3f, 2.7f, -0.4f));
  EXPECT_EQ(turbulence(Vec3f{1.3f, 2.7f, -0.4f}, 1), std::fabs(noise3(1.3f, 2.7f, -0.4f)));
}

TEST(Procedural, PatternsAreColours) {
  for (const Vec3f& p : samplePoints(2000)) {
    if (std::fabs(p.x) > 1e5f) continue;
    for (const Vec4f& c : {marble(p), wood(p), clouds(p)}) {
      for (int i = 0; i < 4; ++i) {
        ASSERT_GE(c[i], 0.0f);
        ASSERT_LE(c[i], 1.0f);
      }
    }
    EXPECT_EQ(marble(p).w, 1.0f);
  }
}

// Every function, evaluated on lanes of F, against the float overload, bit for bit.
template <class F> void expectSameBitsAsFloat() {
  constexpr int kN = simd::LaneTraits<F>::kLanes;
  const std::vector<Vec3f> pts = samplePoints(1000);
  for (size_t base = 0; base < pts.size(); base += kN) {
    Vec3<F> p;
    for (int k = 0; k < kN; ++k) {
      p.x.set(k, pts[base + k].x);
      p.y.set(k, pts[base + k].y);
      p.z.set(k, pts[base + k].z);
    }
    const F n3 = noise3(p), n2 = noise2(p.x, p.y), f = fbm(p, 5), f2 = fbm(Vec2<F>{p.x, p.z}, 3),
            t = turbulence(p, 4);
    const Vec4<F> m = marble(p), w = wood(p), c = clouds(p);
    for (int k = 0; k < kN; ++k) {
      const Vec3f q = pts[base + k];
      ASSERT_EQ(bitsOf(n3[k]), bitsOf(noise3(q))) << kN << " lanes, point " << base + k;
      ASSERT_EQ(bitsOf(n2[k]), bitsOf(noise2(q.x, q.y)));
      ASSERT_EQ(bitsOf(f[k]), bitsOf(fbm(q, 5)));
      ASSERT_EQ(bitsOf(f2[k]), bitsOf(fbm(Vec2f{q.x, q.z}, 3)));
      ASSERT_EQ(bitsOf(t[k]), bitsOf(turbulence(q, 4)));
      const Vec4f ms = marble(q), ws = wood(q), cs = clouds(q);
      for (int i = 0; i < 4; ++i) {
        ASSERT_EQ(bitsOf(m[i][k]), bitsOf(ms[i]));
        ASSERT_EQ(bitsOf(w[i][k]), bitsOf(ws[i]));
        ASSERT_EQ(bitsOf(c[i][k]), bitsOf(cs[i]));
      }
    }
  }
}

TEST(Procedural, BitIdenticalAtEveryLaneWidth) {
  expectSameBitsAsFloat<Float<1>>();
  expectSameBitsAsFloat<Float<4>>();
  expectSameBitsAsFloat<Float<8>>();
  expectSameBitsAsFloat<Float<16>>();
}

}  // namespace
}  // namespace tessera
