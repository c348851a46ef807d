// The fixed-function combiner operations of combiners.hpp, against their formulas.
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/texture/combiners.hpp>

namespace tessera {
namespace {

using namespace tessera::combine;

float clamp01(float x) { return x < 0.0f ? 0.0f : x > 1.0f ? 1.0f : x; }

void expectVec(const Vec4f& got, const Vec4f& want, const char* what) {
  for (int i = 0; i < 4; ++i) EXPECT_EQ(got[i], want[i]) << what << " channel " << i;
}

const Vec4f kA{0.25f, 0.5f, 0.75f, 1.0f};
const Vec4f kB{0.5f, 0.75f, 1.0f, 0.25f};

TEST(Combiners, HandValues) {
  expectVec(modulate(kA, kB), {0.125f, 0.375f, 0.75f, 0.25f}, "modulate");
  expectVec(modulate2x(kA, kB), {0.25f, 0.75f, 1.0f, 0.5f}, "modulate2x clamps 1.5");
  expectVec(modulate4x(kA, kB), {0.5f, 1.0f, 1.0f, 1.0f}, "modulate4x");
  expectVec(add(kA, kB), {0.75f, 1.0f, 1.0f, 1.0f}, "add");
  expectVec(addSigned(kA, kB), {0.25f, 0.75f, 1.0f, 0.75f}, "addSigned");
  expectVec(addSigned2x(kA, kB), {0.5f, 1.0f, 1.0f, 1.0f}, "addSigned2x");
  expectVec(addSmooth(kA, kB), {0.625f, 0.875f, 1.0f, 1.0f}, "addSmooth");
  expectVec(subtract(kA, kB), {0.0f, 0.0f, 0.0f, 0.75f}, "subtract clamps negatives");
  expectVec(subtract(kB, kA), {0.25f, 0.25f, 0.25f, 0.0f}, "subtract");
  expectVec(blendFirstAlpha(kA, kB), kA, "a.w = 1 keeps a");
  expectVec(blendSecondAlpha(kA, kB), {0.4375f, 0.6875f, 0.9375f, 0.4375f}, "b.w = 0.25: a/4 + 3b/4");
  expectVec(blendCurrentAlpha(kA, kB, Vec4f{0, 0, 0, 0.5f}), {0.375f, 0.625f, 0.875f, 0.625f}, "current.w");
  expectVec(lerp(kA, kB, Vec4f{1, 0, 0.5f, 0.5f}), {0.25f, 0.75f, 0.875f, 0.625f}, "lerp per channel");
  expectVec(multiplyAdd(kA, kB, kB), {0.5f, 1.0f, 1.0f, 1.0f}, "multiplyAdd");
  // dot3 of the "flat" normal (0.5, 0.5, 1) with itself: 4 * 0.25 = 1 in all channels.
  expectVec(dot3(Vec4f{0.5f, 0.5f, 1.0f, 0.0f}, Vec4f{0.5f, 0.5f, 1.0f, 0.0f}), Vec4f(1.0f), "dot3");
  expectVec(dot3(Vec4f{1.0f, 0.5f, 0.5f, 0}, Vec4f{0.0f, 0.5f, 0.5f, 0}), Vec4f(0.0f), "dot3 clamps -1");
}

TEST(Combiners, FormulasOverAGrid) {
  std::vector<float> values;
  for (int i = 0; i <= 16; ++i) values.push_back(i / 16.0f);
  values.push_back(0.3f);
  values.push_back(0.7f);
  for (float a : values) {
    for (float b : values) {
      const Vec4f va(a), vb(b);
      ASSERT_EQ(modulate(va, vb).x, clamp01(a * b));
      ASSERT_EQ(modulate2x(va, vb).y, clamp01(a * b * 2.0f));
      ASSERT_EQ(modulate4x(va, vb).z, clamp01(a * b * 4.0f));
      ASSERT_EQ(add(va, vb).w, clamp01(a + b));
      ASSERT_EQ(addSigned(va, vb).x, clamp01(a + b - 0.5f));
      ASSERT_EQ(addSigned2x(va, vb).x, clamp01((a + b - 0.5f) * 2.0f));
      ASSERT_EQ(addSmooth(va, vb).x, clamp01(a + b - a * b));
      ASSERT_EQ(subtract(va, vb).x, clamp01(a - b));
      ASSERT_EQ(blendByAlpha(va, vb, 0.3f).x, clamp01(a * 0.3f + b * (1.0f - 0.3f)));
      for (int c = 0; c < 4; ++c) {
        ASSERT_GE(modulate4x(va, vb)[c], 0.0f);
        ASSERT_LE(addSigned2x(va, vb)[c], 1.0f);
      }
    }
  }
}

TEST(Combiners, ClampingEdgeCases) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  expectVec(add(Vec4f(nan), Vec4f(0.5f)), Vec4f(0.0f), "NaN clamps to 0");
  expectVec(add(Vec4f(-3.0f), Vec4f(0.5f)), Vec4f(0.0f), "below 0");
  expectVec(modulate(Vec4f(7.0f), Vec4f(1.0f)), Vec4f(1.0f), "above 1");
}

TEST(Combiners, ClassicUses) {
  // Light map at half intensity: 0.5 leaves the base as it is, 1.0 doubles it (clamped), 0.25 halves it.
  const Vec4f base{0.375f, 0.25f, 0.625f, 1.0f};  // dyadic, so (base + 0.5) - 0.5 is exact
  expectVec(modulate2x(base, Vec4f(0.5f)), base, "unlit light map texel");
  expectVec(modulate2x(base, Vec4f(1.0f)), {0.75f, 0.5f, 1.0f, 1.0f}, "bright");
  // Detail map centred on 0.5 keeps the mean.
  expectVec(addSigned(base, Vec4f(0.5f)), base, "neutral detail");
  // Decal over base by the decal's alpha.
  expectVec(blendFirstAlpha(Vec4f{1, 0, 0, 0}, base), base, "transparent decal");
}

TEST(Combiners, LanesGiveTheFloatBits) {
  const auto bits = [](float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
  };
  Vec4<Float<16>> a, b, c;
  std::vector<Vec4f> as, bs, cs;
  for (int k = 0; k < 16; ++k) {
    as.push_back({k / 15.0f, 0.1f * (k % 7), 1.0f - k / 20.0f, 0.33f * (k % 4)});
    bs.push_back({0.9f - k / 17.0f, k / 13.0f, 0.5f, 1.0f / (k + 1)});
    cs.push_back({0.2f, 0.4f, k / 16.0f, k / 9.0f});
    for (int i = 0; i < 4; ++i) {
      a[i].set(k, as[k][i]);
      b[i].set(k, bs[k][i]);
      c[i].set(k, cs[k][i]);
    }
  }
  const Vec4<Float<16>> results[] = {modulate(a, b),
                                     modulate2x(a, b),
                                     modulate4x(a, b),
                                     add(a, b),
                                     addSigned(a, b),
                                     addSigned2x(a, b),
                                     addSmooth(a, b),
                                     subtract(a, b),
                                     lerp(a, b, c),
                                     blendFirstAlpha(a, b),
                                     blendCurrentAlpha(a, b, c),
                                     multiplyAdd(a, b, c),
                                     dot3(a, b)};
  for (int k = 0; k < 16; ++k) {
    const Vec4f& x = as[k];
    const Vec4f& y = bs[k];
    const Vec4f& z = cs[k];
    const Vec4f scalar[] = {modulate(x, y),
                            modulate2x(x, y),
                            modulate4x(x, y),
                            add(x, y),
                            addSigned(x, y),
                            addSigned2x(x, y),
                            addSmooth(x, y),
                            subtract(x, y),
                            lerp(x, y, z),
                            blendFirstAlpha(x, y),
                            blendCurrentAlpha(x, y, z),
                            multiplyAdd(x, y, z),
                            dot3(x, y)};
    for (size_t r = 0; r < std::size(scalar); ++r) {
      for (int i = 0; i < 4; ++i) ASSERT_EQ(bits(results[r][i][k]), bits(scalar[r][i])) << r << " " << k;
    }
  }
}

}  // namespace
}  // namespace tessera
