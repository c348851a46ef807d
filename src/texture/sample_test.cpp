// Sampling: filters and address modes against hand-computed texels, LOD selection, anisotropy against a
// supersampled ground truth, cube maps, depth comparison, texelFetch, sizes, and lane-width determinism.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/core/error.hpp>
#include <tessera/texture/sample.hpp>
#include <tessera/texture/sampler.hpp>
#include <tessera/texture/texture.hpp>

#include "error_test_util.hpp"

namespace tessera {
namespace {

// A texture of R32_Float texels (every level given, level 0 first), so expected values are exact.
Texture floatTexture(TextureDesc desc, const std::vector<std::vector<float>>& levels) {
  desc.format = TextureFormat::R32_Float;
  desc.levels = int(levels.size());
  Texture t(desc);
  for (size_t l = 0; l < levels.size(); ++l)
    t.upload(int(l), levels[l].data(), levels[l].size() * sizeof(float));
  return t;
}
Texture float2D(int w, int h, const std::vector<float>& texels) {
  return floatTexture({TextureType::Tex2D, TextureFormat::R32_Float, w, h}, {texels});
}

Sampler make(Filter min, Filter mag, MipFilter mip, AddressMode address = AddressMode::ClampToEdge) {
  Sampler s;
  s.minFilter = min;
  s.magFilter = mag;
  s.mipFilter = mip;
  s.addressU = s.addressV = s.addressW = address;
  return s;
}

float at(const Texture& t, const Sampler& s, float u, float v, float lod = 0.0f) {
  return sampleLevel(t, s, Vec2f(u, v), lod).x;
}

using test::expectError;

// ---- filters
// ------------------------------------------------------------------------------------------------

TEST(SamplerFilter, NearestAndBilinearOn2x2) {
  // Row t = 0: 1 2; row 1: 3 4.
  const Texture t = float2D(2, 2, {1, 2, 3, 4});
  const Sampler nearest = Sampler::nearest(AddressMode::ClampToEdge);
  EXPECT_EQ(at(t, nearest, 0.25f, 0.25f), 1.0f);
  EXPECT_EQ(at(t, nearest, 0.75f, 0.25f), 2.0f);
  EXPECT_EQ(at(t, nearest, 0.25f, 0.75f), 3.0f);
  EXPECT_EQ(at(t, nearest, 0.75f, 0.75f), 4.0f);
  EXPECT_EQ(at(t, nearest, 0.5f, 0.49f), 2.0f);  // floor(u): s = 0.5 is texel 1
  EXPECT_EQ(at(t, nearest, 1.0f, 1.0f), 4.0f);   // clamped
  const Sampler linear = Sampler::bilinear(AddressMode::ClampToEdge);
  EXPECT_EQ(at(t, linear, 0.5f, 0.5f), 2.5f);     // all four, equally
  EXPECT_EQ(at(t, linear, 0.25f, 0.25f), 1.0f);   // a texel centre is that texel alone
  EXPECT_EQ(at(t, linear, 0.375f, 0.5f), 2.25f);  // alpha 0.25: (1.25 + 3.25) / 2
  EXPECT_EQ(at(t, linear, 0.0f, 0.0f), 1.0f);     // clamped to the corner texel
  // Repeat wraps the taps across the edge: at (0, 0) the taps are texels 1|0 of rows 1|0.
  EXPECT_EQ(at(t, Sampler::bilinear(AddressMode::Repeat), 0.0f, 0.0f), 2.5f);
  EXPECT_EQ(at(t, Sampler::bilinear(AddressMode::Repeat), 1.0f, 0.25f), 1.5f);
}

TEST(SamplerFilter, OddSizes1DAnd3D) {
  std::vector<float> nine(9);
  for (int i = 0; i < 9; ++i) nine[size_t(i)] = float(i);
  const Texture t3 = float2D(3, 3, nine);
  EXPECT_EQ(at(t3, Sampler::nearest(), 0.5f, 0.5f), 4.0f);
  EXPECT_EQ(at(t3, Sampler::bilinear(), 0.5f, 0.5f), 4.0f);  // centre texel, weight 0
  EXPECT_EQ(at(t3, Sampler::bilinear(AddressMode::ClampToEdge), 1.0f / 3.0f, 0.5f), 3.5f);  // u = 1: 3 | 4

  const Texture line = floatTexture({TextureType::Tex1D, TextureFormat::R32_Float, 4}, {{10, 20, 30, 40}});
  EXPECT_EQ(sampleLevel(line, Sampler::bilinear(AddressMode::ClampToEdge), 0.25f, 0.0f).x, 15.0f);
  EXPECT_EQ(sampleLevel(line, Sampler::nearest(), 0.6f, 0.0f).x, 30.0f);
  EXPECT_EQ(sampleLevel(line, Sampler::bilinear(AddressMode::Repeat), 0.0f, 0.0f).x, 25.0f);  // 40 | 10

  const Texture cube =
      floatTexture({TextureType::Tex3D, TextureFormat::R32_Float, 2, 2, 2}, {{0, 1, 2, 3, 4, 5, 6, 7}});
  EXPECT_EQ(sampleLevel(cube, Sampler::bilinear(AddressMode::ClampToEdge), Vec3f(0.5f, 0.5f, 0.5f), 0.0f).x,
            3.5f);
  EXPECT_EQ(sampleLevel(cube, Sampler::nearest(), Vec3f(0.75f, 0.25f, 0.75f), 0.0f).x, 5.0f);
  EXPECT_EQ(sampleLevel(cube, Sampler::bilinear(AddressMode::ClampToEdge), Vec3f(0.25f, 0.25f, 0.5f), 0.0f).x,
            2.0f);
}

TEST(SamplerFilter, SrgbIsDecodedBeforeFiltering) {
  Texture t = Texture::make2D(TextureFormat::SRGB8_A8, 2, 1);
  const uint8_t texels[8] = {0, 188, 0, 0, 255, 188, 0, 255};
  t.upload(0, texels, 8);
  const Vec4f c = sampleLevel(t, Sampler::bilinear(AddressMode::ClampToEdge), Vec2f(0.5f, 0.5f), 0.0f);
  EXPECT_EQ(c.x, 0.5f);                       // the mean of linear 0 and 1, not of the codes
  EXPECT_EQ(c.y, texel::kSrgbToLinear[188]);  // 0.5029
  EXPECT_EQ(c.w, 0.5f);                       // alpha is linear
}

// ---- RGBA8 in 8.8 fixed point (docs/adr/0012)
// ----------------------------------------------------------------
// An RGBA8 texture from its texels as 0xAABBGGRR words, row 0 first.
Texture rgba8Texture(TextureDesc desc, const std::vector<uint32_t>& texels) {
  desc.format = TextureFormat::RGBA8_UNorm;
  Texture t(desc);
  t.upload(0, texels.data(), texels.size() * 4);
  return t;
}
// Channel c of a lookup, in 1/255 steps (exact for these lookups: every result is c / 255).
int code(const Vec4f& v, int c) {
  const float x = v[c] * 255.0f;
  EXPECT_EQ(x, std::round(x)) << "not a multiple of 1/255: " << v[c];
  return int(std::lround(x));
}

TEST(SamplerFilter, Rgba8LinearWeightsAreEighthsOfATexelRounded) {
  // One row of two texels: r 0 | 255, g 10 | 250, b 255 | 0, a 255 | 255.
  const Texture t =
      rgba8Texture({TextureType::Tex2D, TextureFormat::RGBA8_UNorm, 2, 1}, {0xffff'0a00u, 0xff00'faffu});
  const Sampler s = Sampler::bilinear(AddressMode::ClampToEdge);
  const auto lookup = [&](float u) { return sampleLevel(t, s, Vec2f(u, 0.5f), 0.0f); };
  // u = 0.5 is texel-space 1.0: halfway, w = 128. 255 * 128 / 256 = 127.5 rounds up to 128 (float
  // weights would give 127.5 / 255); 10 + 240 / 2 = 130 exactly; 255 - 127.5 rounds to 128 as well.
  Vec4f c = lookup(0.5f);
  EXPECT_EQ(code(c, 0), 128);
  EXPECT_EQ(code(c, 1), 130);
  EXPECT_EQ(code(c, 2), 128);
  EXPECT_EQ(code(c, 3), 255);
  // Texel-space 0.5 + 77.4 / 256: round(s 2 256) = 205 (not 205.4), w = 77: r = (255 77 + 128) >> 8 = 77,
  // g = (10 179 + 250 77 + 128) >> 8 = 82, b = (255 179 + 128) >> 8 = 178.
  c = lookup((128.0f + 77.4f) / 512.0f);
  EXPECT_EQ(code(c, 0), 77);
  EXPECT_EQ(code(c, 1), 82);
  EXPECT_EQ(code(c, 2), 178);
  // w = 78 from 77.6 / 256: the weight rounds to the nearest 1/256.
  EXPECT_EQ(code(lookup((128.0f + 77.6f) / 512.0f), 0), 78);
  // A texel centre has weight 0: the texel itself.
  EXPECT_EQ(code(lookup(0.25f), 1), 10);
  EXPECT_EQ(code(lookup(0.75f), 1), 250);
  // 1D textures filter the same way.
  const Texture line =
      rgba8Texture({TextureType::Tex1D, TextureFormat::RGBA8_UNorm, 2}, {0xffff'0a00u, 0xff00'faffu});
  EXPECT_EQ(code(sampleLevel(line, s, 0.5f, 0.0f), 0), 128);
}

TEST(SamplerFilter, Rgba8BilinearRoundsAfterEachLerp) {
  // 2x2, red only: row 0: 0 | 1, row 1: 0 | 2. At the centre (w = 128 on both axes): row 0 gives
  // (1 128 + 128) >> 8 = 1, row 1 (2 128 + 128) >> 8 = 1, then 1. One rounding of the exact mean, 0.75,
  // would give 1 too, so take rows 0 | 1 and 2 | 3: rows (1 128 + 128) >> 8 = 1 and
  // (2 128 + 3 128 + 128) >> 8 = 3, then (1 128 + 3 128 + 128) >> 8 = 2 (the exact mean 1.5 is the same
  // 2 here); and rows 0 | 1 and 1 | 1: 1 and 1, then 1 (exact 0.75).
  const Sampler s = Sampler::bilinear(AddressMode::ClampToEdge);
  const auto centre = [&](std::vector<uint32_t> texels) {
    return code(sampleLevel(rgba8Texture({TextureType::Tex2D, TextureFormat::RGBA8_UNorm, 2, 2}, texels), s,
                            Vec2f(0.5f, 0.5f), 0.0f),
                0);
  };
  EXPECT_EQ(centre({0, 1, 2, 3}), 2);
  EXPECT_EQ(centre({0, 1, 1, 1}), 1);
  // Along x first: rows 0 | 3 -> (3 128 + 128) >> 8 = 2 and 0 | 0 -> 0; then (2 128 + 128) >> 8 = 1. Along y
  // first it would be columns 0 | 0 -> 0 and 3 | 0 -> 2, the same 1; with row 1 = 1 | 0: rows 2 and
  // (1 128 + 128) >> 8 = 1, then (2 128 + 1 128 + 128) >> 8 = 2.
  EXPECT_EQ(centre({0, 3, 0, 0}), 1);
  EXPECT_EQ(centre({0, 3, 1, 0}), 2);
  // Quarter weights: u, v = 0.375 (texel-space 0.75, w = 64): rows (0 192 + 255 64 + 128) >> 8 = 64 and
  // (255 192 + 255 64 + 128) >> 8 = 255, then (64 192 + 255 64 + 128) >> 8 = 112.
  EXPECT_EQ(code(sampleLevel(
                     rgba8Texture({TextureType::Tex2D, TextureFormat::RGBA8_UNorm, 2, 2}, {0, 255, 255, 255}),
                     s, Vec2f(0.375f, 0.375f), 0.0f),
                 0),
            112);
}

TEST(SamplerFilter, Rgba8MipFractionIsTruncatedToEightBits) {
  // 2x2 and 1x1 levels: level 0 black, level 1 white (opaque).
  Texture t(TextureDesc{TextureType::Tex2D, TextureFormat::RGBA8_UNorm, 2, 2, 1, 1, 2});
  const std::vector<uint32_t> black(4, 0xff00'0000u), white(1, 0xffff'ffffu);
  t.upload(0, black.data(), 16);
  t.upload(1, white.data(), 4);
  const Sampler s = Sampler::trilinear(AddressMode::Repeat);
  const auto red = [&](float lod) { return code(sampleLevel(t, s, Vec2f(0.3f, 0.6f), lod), 0); };
  EXPECT_EQ(red(0.5f), 128);    // f = 128: (255 128 + 128) >> 8
  EXPECT_EQ(red(0.0039f), 0);   // f = int(0.998) = 0: level 0 alone
  EXPECT_EQ(red(0.0040f), 1);   // f = int(1.024) = 1: (255 + 128) >> 8
  EXPECT_EQ(red(0.999f), 254);  // f = int(255.7) = 255: (255 255 + 128) >> 8
  EXPECT_EQ(red(1.0f), 255);    // the last level
}

// The rule above on random textures, coordinates and levels of detail, against a per-channel evaluation
// written from the formulas (round(s 256 size) - 128, then three lerps), at every lane width.
TEST(SamplerFilter, Rgba8TrilinearMatchesTheFixedPointRule) {
  Texture t(TextureDesc{TextureType::Tex2D, TextureFormat::RGBA8_UNorm, 8, 4, 1, 1, 0});
  std::mt19937 rng(7);
  for (int l = 0; l < t.levels(); ++l)
    for (auto& b : t.levelData(l)) b = uint8_t(rng());
  const Sampler s = Sampler::trilinear(AddressMode::Repeat);
  const auto texel = [&](int level, int x, int y, int c) {
    const TextureLevel& lv = t.level(level);
    x &= lv.width - 1;
    y &= lv.height - 1;
    return int(t.levelData(level)[size_t(y) * lv.rowBytes + size_t(x) * 4 + size_t(c)]);
  };
  const auto lerp8 = [](int a, int b, int w) { return (a * (256 - w) + b * w + 128) >> 8; };
  const auto bilinear = [&](int level, float u, float v, int c) {
    const TextureLevel& lv = t.level(level);
    const int fu = int(std::nearbyint(u * float(lv.width * 256))) - 128;
    const int fv = int(std::nearbyint(v * float(lv.height * 256))) - 128;
    const int x = fu >> 8, y = fv >> 8, wx = fu & 255, wy = fv & 255;
    return lerp8(lerp8(texel(level, x, y, c), texel(level, x + 1, y, c), wx),
                 lerp8(texel(level, x, y + 1, c), texel(level, x + 1, y + 1, c), wx), wy);
  };
  std::uniform_real_distribution<float> coord(-2.0f, 2.0f), lodOf(0.0f, 3.5f);
  constexpr int kLookups = 4096;
  std::vector<float> us(kLookups), vs(kLookups), lods(kLookups);
  for (int i = 0; i < kLookups; ++i)
    us[size_t(i)] = coord(rng), vs[size_t(i)] = coord(rng), lods[size_t(i)] = lodOf(rng);
  for (int i = 0; i < kLookups; ++i) {
    const float lod = lods[size_t(i)];
    const int d = int(std::floor(lod));
    const int f = int((lod - float(d)) * 256.0f);
    const Vec4f got = sampleLevel(t, s, Vec2f(us[size_t(i)], vs[size_t(i)]), lod);
    for (int c = 0; c < 4; ++c) {
      const int first = bilinear(std::min(d, 3), us[size_t(i)], vs[size_t(i)], c);
      const int expected =
          d >= 3 || f == 0 ? first : lerp8(first, bilinear(d + 1, us[size_t(i)], vs[size_t(i)], c), f);
      ASSERT_EQ(code(got, c), expected)
          << "u " << us[size_t(i)] << " v " << vs[size_t(i)] << " lod " << lod << " channel " << c;
    }
  }
  // The same lookups 16 at a time (mixed levels in a vector, so lane by lane) give the same bits.
  for (int i = 0; i < kLookups; i += 16) {
    const auto u = Float<16>::load(&us[size_t(i)]), v = Float<16>::load(&vs[size_t(i)]);
    const Vec4<Float<16>> wide = sampleLevel(t, s, Vec2<Float<16>>(u, v), Float<16>::load(&lods[size_t(i)]));
    for (int lane = 0; lane < 16; ++lane) {
      const Vec4f one =
          sampleLevel(t, s, Vec2f(us[size_t(i + lane)], vs[size_t(i + lane)]), lods[size_t(i + lane)]);
      for (int c = 0; c < 4; ++c) ASSERT_EQ(wide[c][lane], one[c]) << i + lane;
    }
  }
}

// Vectors whose lanes all minify between the same two levels take a path of their own
// (filterRgba8WordsInLevelPair): each lane still gives the bits of the same lookup alone, for both
// minification filters, with repeat and clamp-to-edge, on 4, 8 and 16 lanes; and so do vectors where one
// lane leaves that case (magnifies, or lies in another level pair).
template <int N> void checkLevelPairLanes(const Texture& t, const Sampler& s, std::mt19937& rng) {
  using F = Float<N>;
  std::uniform_real_distribution<float> coord(-2.0f, 2.0f), unit(0.0f, 1.0f);
  for (int round = 0; round < 512; ++round) {
    const int level = int(rng() % unsigned(t.levels() - 1));
    std::array<float, N> u{}, v{}, lod{};
    for (int l = 0; l < N; ++l) {
      u[size_t(l)] = coord(rng), v[size_t(l)] = coord(rng);
      lod[size_t(l)] = std::min(float(level) + unit(rng), std::nextafter(float(level + 1), 0.0f));
    }
    if (round % 4 == 1) lod[size_t(rng() % N)] = float(level);  // one lane at the level: mip weight 0
    if (round % 4 == 2) lod[size_t(rng() % N)] = -0.5f;         // one lane magnifies
    if (round % 4 == 3) lod[size_t(rng() % N)] = float(t.levels()) - 0.5f;  // one lane at the last level
    const Vec4<F> wide =
        sampleLevel(t, s, Vec2<F>(F::load(u.data()), F::load(v.data())), F::load(lod.data()));
    for (int l = 0; l < N; ++l) {
      const Vec4f one = sampleLevel(t, s, Vec2f(u[size_t(l)], v[size_t(l)]), lod[size_t(l)]);
      for (int c = 0; c < 4; ++c) {
        ASSERT_EQ(wide[c][l], one[c])
            << "N " << N << " lane " << l << " lod " << lod[size_t(l)] << " min filter " << int(s.minFilter);
      }
    }
  }
}

TEST(SamplerFilter, Rgba8LanesInOneLevelPairGiveTheirOwnLookups) {
  Texture t(TextureDesc{TextureType::Tex2D, TextureFormat::RGBA8_UNorm, 32, 16, 1, 1, 0});
  std::mt19937 rng(11);
  for (int l = 0; l < t.levels(); ++l)
    for (auto& b : t.levelData(l)) b = uint8_t(rng());
  for (const AddressMode mode : {AddressMode::Repeat, AddressMode::ClampToEdge}) {
    for (const Filter minFilter : {Filter::Linear, Filter::Nearest}) {
      Sampler s = Sampler::trilinear(mode);
      s.minFilter = minFilter;
      checkLevelPairLanes<16>(t, s, rng);
      checkLevelPairLanes<8>(t, s, rng);
      checkLevelPairLanes<4>(t, s, rng);
    }
  }
}

TEST(SamplerFilter, Rgba8HugeAndNanCoordinatesAreDefined) {
  const Texture t =
      rgba8Texture({TextureType::Tex2D, TextureFormat::RGBA8_UNorm, 2, 1}, {0xff00'0010u, 0xff00'0020u});
  const Sampler clamp = Sampler::bilinear(AddressMode::ClampToEdge);
  EXPECT_EQ(code(sampleLevel(t, clamp, Vec2f(1e30f, 0.5f), 0.0f), 0), 0x20);
  EXPECT_EQ(code(sampleLevel(t, clamp, Vec2f(-INFINITY, 0.5f), 0.0f), 0), 0x10);
  EXPECT_EQ(code(sampleLevel(t, clamp, Vec2f(std::nanf(""), 0.5f), 0.0f), 0), 0x10);  // NaN -> -2^22 texels
  const Sampler repeat = Sampler::bilinear(AddressMode::Repeat);
  // Clamped to +-2^22 texels, an edge between two texels (of a 2-texel texture): their mean, 0x18.
  for (const float u : {1e30f, -1e30f, INFINITY, -INFINITY, std::nanf("")}) {
    EXPECT_EQ(code(sampleLevel(t, repeat, Vec2f(u, 0.5f), 0.0f), 0), 0x18) << u;
  }
}

// ---- address modes
// -------------------------------------------------------------------------------------------

TEST(SamplerAddress, EveryModeOnIntegerTexels) {
  const Texture t = float2D(4, 1, {10, 20, 30, 40});
  const int probes[] = {-5, -2, -1, 0, 3, 4, 5, 9};
  struct Case {
    AddressMode mode;
    int expected[8];  // texel index per probe, -1 = border
  };
  const Case cases[] = {
      {AddressMode::Repeat, {3, 2, 3, 0, 3, 0, 1, 1}},
      {AddressMode::MirroredRepeat, {3, 1, 0, 0, 3, 3, 2, 1}},
      {AddressMode::ClampToEdge, {0, 0, 0, 0, 3, 3, 3, 3}},
      {AddressMode::ClampToBorder, {-1, -1, -1, 0, 3, -1, -1, -1}},
      {AddressMode::MirrorClampToEdge, {3, 1, 0, 0, 3, 3, 3, 3}},
  };
  for (const Case& c : cases) {
    Sampler s = Sampler::nearest(c.mode);
    s.addressV = AddressMode::ClampToEdge;
    s.borderColor = {99, 98, 97, 96};
    for (int i = 0; i < 8; ++i) {
      const float u = (float(probes[i]) + 0.5f) / 4.0f;
      const float expected = c.expected[i] < 0 ? 99.0f : 10.0f * float(c.expected[i] + 1);
      EXPECT_EQ(at(t, s, u, 0.5f), expected) << "mode " << int(c.mode) << " texel " << probes[i];
    }
  }
}

TEST(SamplerAddress, BorderColourIsFilteredIn) {
  const Texture t = float2D(2, 2, {1, 2, 3, 4});
  Sampler s = Sampler::bilinear(AddressMode::ClampToBorder);
  s.borderColor = {10, 0, 0, 1};
  EXPECT_EQ(at(t, s, 0.0f, 0.25f), 5.5f);  // (border + texel 0) / 2, row weight 0
  EXPECT_EQ(at(t, s, 0.0f, 0.0f), 7.75f);  // (10 + 10 + 10 + 1) / 4
  const Vec4f far = sampleLevel(t, s, Vec2f(-3.0f, 7.0f), 0.0f);
  EXPECT_EQ(far.x, 10.0f);
  EXPECT_EQ(far.y, 0.0f);
  EXPECT_EQ(far.w, 1.0f);
  // Mirrored repeat at s = 1 (u = 2): taps texel 1 and mirrored texel 1 -> 2 exactly.
  EXPECT_EQ(at(t, Sampler::bilinear(AddressMode::MirroredRepeat), 1.0f, 0.25f), 2.0f);
  // Huge and NaN coordinates are defined (clamped to +-2^30 texels).
  EXPECT_EQ(at(t, Sampler::nearest(AddressMode::ClampToEdge), 1e30f, 0.25f), 2.0f);
  EXPECT_EQ(at(t, Sampler::nearest(AddressMode::ClampToEdge), std::nanf(""), 0.25f), 1.0f);
}

// ---- level of detail
// -------------------------------------------------------------------------------------------

// 16x16 with 5 levels; every texel of level l is l, so a lookup returns the (blended) level it used.
Texture levelTexture() {
  std::vector<std::vector<float>> levels;
  for (int l = 0; l < 5; ++l) levels.emplace_back(size_t((16 >> l) * (16 >> l)), float(l));
  return floatTexture({TextureType::Tex2D, TextureFormat::R32_Float, 16, 16}, levels);
}

float lodAt(const Texture& t, const Sampler& s, Vec2f dx, Vec2f dy = Vec2f(0.0f, 0.0f)) {
  return sampleGrad(t, s, Vec2f(0.5f, 0.5f), dx, dy).x;
}

TEST(SamplerLod, LevelSelectedAtKnownDerivatives) {
  const Texture t = levelTexture();
  const Sampler nearestMip = make(Filter::Nearest, Filter::Nearest, MipFilter::Nearest);
  const auto texels = [](float k) { return Vec2f(k / 16.0f, 0.0f); };  // k texels per pixel along s
  EXPECT_EQ(lodAt(t, nearestMip, texels(1.0f)), 0.0f);                 // lambda 0: magnification
  EXPECT_EQ(lodAt(t, nearestMip, texels(1.4f)), 0.0f);                 // 0.485: ceil(0.985) - 1 = 0
  EXPECT_EQ(lodAt(t, nearestMip, texels(1.5f)), 1.0f);                 // 0.585: level 1
  EXPECT_EQ(lodAt(t, nearestMip, texels(2.0f)), 1.0f);
  EXPECT_EQ(lodAt(t, nearestMip, texels(2.8f)), 1.0f);  // 1.485
  EXPECT_EQ(lodAt(t, nearestMip, texels(2.9f)), 2.0f);  // 1.536
  EXPECT_EQ(lodAt(t, nearestMip, texels(4.0f)), 2.0f);
  EXPECT_EQ(lodAt(t, nearestMip, texels(1024.0f)), 4.0f);  // lambda 10, clamped to the last level
  EXPECT_EQ(lodAt(t, nearestMip, texels(0.0f)), 0.0f);     // log2(0) = -inf: magnified
  const Sampler linearMip = make(Filter::Nearest, Filter::Nearest, MipFilter::Linear);
  EXPECT_NEAR(lodAt(t, linearMip, texels(3.0f)), std::log2(3.0), 2e-6);  // 1 + fract(lambda)
  // rho is the larger length: (3, 4) texels along x is 5, (0, 8) along y is 8.
  EXPECT_NEAR(lodAt(t, linearMip, Vec2f(3.0f / 16, 4.0f / 16)), std::log2(5.0), 2e-6);
  EXPECT_NEAR(lodAt(t, linearMip, Vec2f(3.0f / 16, 4.0f / 16), Vec2f(0.0f, 0.5f)), 3.0f, 2e-6);
  EXPECT_EQ(lodAt(t, linearMip, texels(4.0f)), 2.0f);  // fract 0: one level only
  const Sampler noMip = make(Filter::Nearest, Filter::Nearest, MipFilter::None);
  EXPECT_EQ(lodAt(t, noMip, texels(8.0f)), 0.0f);
}

TEST(SamplerLod, BiasAndClamps) {
  const Texture t = levelTexture();
  Sampler s = make(Filter::Nearest, Filter::Nearest, MipFilter::Nearest);
  s.lodBias = 1.0f;
  EXPECT_EQ(lodAt(t, s, Vec2f(2.0f / 16, 0)), 2.0f);
  s.lodBias = -1.0f;
  EXPECT_EQ(lodAt(t, s, Vec2f(4.0f / 16, 0)), 1.0f);
  s.lodBias = 0.0f;
  s.minLod = 3.0f;
  EXPECT_EQ(lodAt(t, s, Vec2f(1.0f / 16, 0)), 3.0f);  // clamped up, then minified
  s.minLod = -1000.0f;
  Sampler linear = make(Filter::Nearest, Filter::Nearest, MipFilter::Linear);
  linear.maxLod = 1.5f;
  EXPECT_EQ(lodAt(t, linear, Vec2f(1.0f, 0)), 1.5f);
  linear.maxLod = 1000.0f;
  EXPECT_EQ(sampleLevel(t, linear, Vec2f(0.5f, 0.5f), 2.25f).x, 2.25f);
  linear.lodBias = 0.5f;  // explicit LODs are biased too (Vulkan's rule)
  EXPECT_EQ(sampleLevel(t, linear, Vec2f(0.5f, 0.5f), 2.25f).x, 2.75f);
}

TEST(SamplerLod, MagnificationMinificationSwitch) {
  // Level 0 (0 1 / 0 1), level 1 = 7. At the centre Linear gives 0.5, Nearest gives 1.
  const Texture t = floatTexture({TextureType::Tex2D, TextureFormat::R32_Float, 2, 2}, {{0, 1, 0, 1}, {7}});
  // c = 0.5: magFilter Linear with minFilter Nearest and mipmaps (GL 4.6 section 8.16).
  const Sampler a = make(Filter::Nearest, Filter::Linear, MipFilter::Nearest);
  EXPECT_EQ(at(t, a, 0.5f, 0.5f, 0.5f), 0.5f);  // lambda <= c: magnified
  EXPECT_EQ(at(t, a, 0.5f, 0.5f, 0.3f), 0.5f);
  EXPECT_EQ(at(t, a, 0.5f, 0.5f, 0.6f), 7.0f);  // minified, level ceil(1.1) - 1 = 1
  // Without mipmaps c = 0.
  const Sampler b = make(Filter::Nearest, Filter::Linear, MipFilter::None);
  EXPECT_EQ(at(t, b, 0.5f, 0.5f, 0.3f), 1.0f);
  EXPECT_EQ(at(t, b, 0.5f, 0.5f, 0.0f), 0.5f);
  const Sampler c = make(Filter::Linear, Filter::Nearest, MipFilter::Linear);
  EXPECT_EQ(at(t, c, 0.5f, 0.5f, 0.25f), 2.125f);  // 0.5 + (7 - 0.5) * 0.25
  EXPECT_EQ(at(t, c, 0.5f, 0.5f, 0.0f), 1.0f);     // magnified: Nearest
  EXPECT_EQ(at(t, c, 0.5f, 0.5f, -1.0f), 1.0f);
}

TEST(SamplerLod, ImplicitFromTheFragmentQuad) {
  const Texture t = levelTexture();
  const Sampler s = make(Filter::Nearest, Filter::Nearest, MipFilter::Linear);
  for (float k : {0.5f, 1.0f, 3.0f, 6.0f}) {
    FragmentInput<Float<4>> in{};
    const float d = k / 16.0f;
    // Lanes (x, y) = (0, 0), (1, 0), (0, 1), (1, 1): s grows with x, t with y (image y down).
    const Float<4> u = Float<4>::fromVector(Float<4>::Vec{0.25f, 0.25f + d, 0.25f, 0.25f + d});
    const Float<4> v = Float<4>::fromVector(Float<4>::Vec{0.25f, 0.25f, 0.25f + d / 2, 0.25f + d / 2});
    const Vec4<Float<4>> r = sample(t, s, Vec2<Float<4>>(u, v), in);
    const float expected = sampleGrad(t, s, Vec2f(0.25f, 0.25f), Vec2f(d, 0.0f), Vec2f(0.0f, -d / 2)).x;
    for (int i = 0; i < 4; ++i) EXPECT_EQ(r.x[i], expected) << "k " << k << " lane " << i;
    EXPECT_NEAR(expected, std::max(0.0, std::log2(double(k))), 2e-6);
  }
}

// ---- anisotropic filtering
// ---------------------------------------------------------------------------------------

TEST(SamplerAnisotropic, BeatsTrilinearOnAGrazingCheckerboard) {
  // 256^2 checkerboard of 8-texel squares, Box mip chain.
  constexpr int kSize = 256;
  Texture tex = Texture::make2D(TextureFormat::R8_UNorm, kSize, kSize, 0);
  std::vector<uint8_t> texels(size_t(kSize) * kSize);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      texels[size_t(y) * kSize + size_t(x)] = (((x >> 3) ^ (y >> 3)) & 1) ? 255 : 0;
  tex.upload(0, texels.data(), texels.size());
  tex.generateMipmaps();

  // A floor y = -1 seen from the origin looking down -z (vertical fov 60 degrees): screen (sx, sy),
  // sy = 0 at the horizon, maps to uv = (X, Z) / 4 of the hit point, in double.
  constexpr int kWidth = 64, kHeight = 48;
  const double tanHalf = std::tan(30.0 * 3.14159265358979323846 / 180.0);
  const auto uvAt = [&](double sx, double sy) {
    const double dx = (sx / kWidth * 2.0 - 1.0) * tanHalf, dy = -(sy / kHeight) * tanHalf;
    const double t = 1.0 / -dy;
    return Vec2d(dx * t / 4.0, -t / 4.0);
  };
  const Sampler trilinear = Sampler::trilinear(AddressMode::Repeat);
  const Sampler aniso = Sampler::trilinear(AddressMode::Repeat, 16.0f);
  const Sampler point = Sampler::bilinear(AddressMode::Repeat);
  double errTrilinear = 0, errAniso = 0;
  int count = 0;
  for (int py = 6; py < kHeight; ++py) {  // from 6 rows below the horizon (anisotropy ~ 16) down
    for (int px = 0; px < kWidth; ++px) {
      const double cx = px + 0.5, cy = py + 0.5;
      // Ground truth: the pixel's square footprint, 16 x 16 bilinear samples of level 0.
      double truth = 0;
      for (int j = 0; j < 16; ++j) {
        for (int i = 0; i < 16; ++i) {
          const Vec2d p = uvAt(px + (i + 0.5) / 16.0, py + (j + 0.5) / 16.0);
          truth += sampleLevel(tex, point, Vec2f(float(p.x), float(p.y)), 0.0f).x;
        }
      }
      truth /= 256.0;
      const Vec2d c = uvAt(cx, cy), x0 = uvAt(cx - 0.5, cy), x1 = uvAt(cx + 0.5, cy);
      const Vec2d y0 = uvAt(cx, cy - 0.5), y1 = uvAt(cx, cy + 0.5);
      const Vec2f uv(float(c.x), float(c.y)), dx(float(x1.x - x0.x), float(x1.y - x0.y));
      const Vec2f dy(float(y1.x - y0.x), float(y1.y - y0.y));
      const double a = sampleGrad(tex, trilinear, uv, dx, dy).x, b = sampleGrad(tex, aniso, uv, dx, dy).x;
      errTrilinear += (a - truth) * (a - truth);
      errAniso += (b - truth) * (b - truth);
      ++count;
    }
  }
  errTrilinear /= count;
  errAniso /= count;
  std::printf(
      "grazing checkerboard, MSE against a 16x16-supersampled footprint (%d pixels): trilinear %.6f, "
      "anisotropic x16 %.6f (%.2fx lower)\n",
      count, errTrilinear, errAniso, errTrilinear / errAniso);
  EXPECT_LT(errAniso, 0.75 * errTrilinear);  // measured: 1.9x lower
}

TEST(SamplerAnisotropic, ProbeCountAndLod) {
  // Pmax = 8 texels, Pmin = 1: N = 8 probes at LOD log2(8 / 8) = 0 (level 0), where trilinear takes
  // level 3. Capped at 4 probes, the LOD is log2(8 / 4) = 1.
  const Texture t = levelTexture();
  Sampler s = make(Filter::Nearest, Filter::Nearest, MipFilter::Linear);
  const Vec2f dx(8.0f / 16, 0), dy(0, 1.0f / 16);
  EXPECT_EQ(lodAt(t, s, dx, dy), 3.0f);
  s.maxAnisotropy = 16.0f;
  EXPECT_EQ(lodAt(t, s, dx, dy), 0.0f);
  s.maxAnisotropy = 4.5f;  // floor: 4 probes
  EXPECT_EQ(lodAt(t, s, dx, dy), 1.0f);
  // The probes lie along the major axis: on a 1D-like ramp along s they average to the centre value.
  std::vector<float> ramp(16 * 16);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) ramp[size_t(y * 16 + x)] = float(x);
  const Texture r = float2D(16, 16, ramp);
  Sampler lin = make(Filter::Linear, Filter::Linear, MipFilter::None, AddressMode::ClampToEdge);
  lin.maxAnisotropy = 4.0f;
  // N = 4 probes at s = 0.5 + 0.25 * (i / 5 - 0.5): texel u - 0.5 = 7.5 + 4 (i / 5 - 0.5), mean 7.5.
  EXPECT_NEAR(sampleGrad(r, lin, Vec2f(0.5f, 0.5f), Vec2f(0.25f, 0), Vec2f(0, 1.0f / 16)).x, 7.5f, 1e-5);
}

// ---- cube maps
// -------------------------------------------------------------------------------------------------

// 2x2 faces, texel value = 10 * face + (2 * row + column).
Texture faceTexture() {
  std::vector<float> all;
  for (int f = 0; f < 6; ++f)
    for (int i = 0; i < 4; ++i) all.push_back(float(10 * f + i));
  return floatTexture({TextureType::Cube, TextureFormat::R32_Float, 2, 2}, {all});
}

TEST(SamplerCube, FaceSelectionAndFaceCoordinates) {
  const Texture t = faceTexture();
  const Sampler s = Sampler::nearest(AddressMode::Repeat);
  const auto at3 = [&](float x, float y, float z) { return sampleLevel(t, s, Vec3f(x, y, z), 0.0f).x; };
  // OpenGL 4.6 table 8.19 by hand: (s, t) = ((sc / |ma| + 1) / 2, (tc / |ma| + 1) / 2).
  EXPECT_EQ(at3(1, 0.5f, 0.5f), 0.0f);    // +X: sc = -rz, tc = -ry -> (0.25, 0.25)
  EXPECT_EQ(at3(1, -0.5f, -0.5f), 3.0f);  // (0.75, 0.75)
  EXPECT_EQ(at3(1, 0.5f, -0.5f), 1.0f);   // (0.75, 0.25)
  EXPECT_EQ(at3(2, 1, 1), 0.0f);          // only the direction matters
  EXPECT_EQ(at3(-1, 0.5f, 0.5f), 11.0f);  // -X: sc = rz, tc = -ry -> (0.75, 0.25)
  EXPECT_EQ(at3(0.5f, 1, 0.5f), 23.0f);   // +Y: sc = rx, tc = rz -> (0.75, 0.75)
  EXPECT_EQ(at3(0.5f, -1, 0.5f), 31.0f);  // -Y: sc = rx, tc = -rz -> (0.75, 0.25)
  EXPECT_EQ(at3(0.5f, 0.5f, 1), 41.0f);   // +Z: sc = rx, tc = -ry -> (0.75, 0.25)
  EXPECT_EQ(at3(0.5f, 0.5f, -1), 50.0f);  // -Z: sc = -rx, tc = -ry -> (0.25, 0.25)
  EXPECT_EQ(at3(-0.5f, -0.5f, -1), 53.0f);
  // Ties prefer z, then y: (1, 1, 1) is +Z at (1, 0); (1, 1, 0) is +Y at (1, 0.5); (-1, 0, 1) is +Z.
  EXPECT_EQ(at3(1, 1, 1), 41.0f);
  EXPECT_EQ(at3(1, 1, 0), 23.0f);
  EXPECT_EQ(at3(-1, 0, 1), 42.0f);
  // The zero direction is defined: +Z (ties), -0 counting as positive, and s = t = NaN clamp to texel 0.
  EXPECT_EQ(at3(0, 0, 0), 40.0f);
  EXPECT_EQ(at3(0, 0, -0.0f), 40.0f);
}

TEST(SamplerCube, EdgesAreSeamless) {
  const Texture t = faceTexture();
  // Near the +X face's s = 0 edge (rz = +1) the footprint's left column is the +Z face's right column
  // (texels 41, 43), whatever the sampler's address mode: cube_seam_test.cpp has the full story.
  for (AddressMode mode : {AddressMode::Repeat, AddressMode::ClampToEdge, AddressMode::ClampToBorder}) {
    const float v = sampleLevel(t, Sampler::bilinear(mode), Vec3f(1, 0, 0.999f), 0.0f).x;
    const float u = (-0.999f + 1.0f) * 0.5f * 2.0f - 0.5f;  // texel-space s - 1/2 on +X
    const float w = u - std::floor(u);
    const float top = 41.0f + (0.0f - 41.0f) * w, bottom = 43.0f + (2.0f - 43.0f) * w;
    EXPECT_EQ(v, top + (bottom - top) * 0.5f);
  }
}

TEST(SamplerCube, LodFromDirectionDerivatives) {
  std::vector<std::vector<float>> levels;
  for (int l = 0; l < 5; ++l) levels.emplace_back(size_t(6 * (16 >> l) * (16 >> l)), float(l));
  const Texture t = floatTexture({TextureType::Cube, TextureFormat::R32_Float, 16, 16}, levels);
  const Sampler s = make(Filter::Nearest, Filter::Nearest, MipFilter::Linear);
  // On +X, ds/drz = -1 / (2 |rx|): drz = 0.5 is 0.25 of the face, 4 texels -> lambda 2.
  EXPECT_NEAR(sampleGrad(t, s, Vec3f(1, 0, 0), Vec3f(0, 0, 0.5f), Vec3f(0, 0, 0)).x, 2.0f, 1e-6);
  EXPECT_NEAR(sampleGrad(t, s, Vec3f(2, 0, 0), Vec3f(0, 0, 1.0f), Vec3f(0, 0, 0)).x, 2.0f, 1e-6);
  // Moving along the major axis changes nothing at the face centre (sc = 0).
  EXPECT_EQ(sampleGrad(t, s, Vec3f(1, 0, 0), Vec3f(0.5f, 0, 0), Vec3f(0, 0, 0)).x, 0.0f);
  // On -Y, drx = 0.125 is 1 texel: lambda 0; dr = (0, 0, 1) is 8 texels: lambda 3.
  EXPECT_NEAR(sampleGrad(t, s, Vec3f(0, -1, 0), Vec3f(0, 0, 1), Vec3f(0.125f, 0, 0)).x, 3.0f, 1e-6);
}

// ---- depth comparison
// ----------------------------------------------------------------------------------------------

Sampler compareSampler(Filter filter, CompareOp op) {
  Sampler s = make(filter, filter, MipFilter::None);
  s.compareEnable = true;
  s.compareOp = op;
  return s;
}

TEST(SamplerCompare, PerTapResultsFilteredAsPcf) {
  Texture t = Texture::make2D(TextureFormat::D32_Float, 2, 2);
  const float depths[4] = {0.2f, 0.4f, 0.6f, 0.8f};
  t.upload(0, depths, sizeof depths);
  const Sampler nearest = compareSampler(Filter::Nearest, CompareOp::LessOrEqual);
  EXPECT_EQ(sampleCompareLevel(t, nearest, Vec2f(0.25f, 0.25f), 0.5f, 0.0f), 0.0f);  // 0.5 <= 0.2 fails
  EXPECT_EQ(sampleCompareLevel(t, nearest, Vec2f(0.75f, 0.75f), 0.5f, 0.0f), 1.0f);
  const Sampler pcf = compareSampler(Filter::Linear, CompareOp::LessOrEqual);
  EXPECT_EQ(sampleCompareLevel(t, pcf, Vec2f(0.5f, 0.5f), 0.5f, 0.0f), 0.5f);   // 0 0 / 1 1
  EXPECT_EQ(sampleCompareLevel(t, pcf, Vec2f(0.5f, 0.5f), 0.3f, 0.0f), 0.75f);  // 0 1 / 1 1
  EXPECT_EQ(sampleCompareLevel(t, pcf, Vec2f(0.5f, 0.5f), 0.4f, 0.0f), 0.75f);  // 0.4 <= 0.4 holds
  EXPECT_EQ(sampleCompareLevel(t, compareSampler(Filter::Linear, CompareOp::Greater), Vec2f(0.5f, 0.5f), 0.5f,
                               0.0f),
            0.5f);
  EXPECT_EQ(
      sampleCompareLevel(t, compareSampler(Filter::Linear, CompareOp::Always), Vec2f(0.3f, 0.9f), 0.5f, 0.0f),
      1.0f);
  EXPECT_EQ(
      sampleCompareLevel(t, compareSampler(Filter::Linear, CompareOp::Never), Vec2f(0.3f, 0.9f), 0.5f, 0.0f),
      0.0f);
  EXPECT_EQ(sampleCompareGrad(t, pcf, Vec2f(0.5f, 0.5f), 0.3f, Vec2f(0.01f, 0), Vec2f(0, 0.01f)), 0.75f);
  // Plain sampling of a depth texture reads (d, 0, 0, 1).
  const Vec4f d = sampleLevel(t, Sampler::nearest(), Vec2f(0.75f, 0.25f), 0.0f);
  EXPECT_EQ(d.x, 0.4f);
  EXPECT_EQ(d.y, 0.0f);
  EXPECT_EQ(d.w, 1.0f);
}

TEST(SamplerCompare, FixedPointClampsTheReference) {
  Texture d16 = Texture::make2D(TextureFormat::D16_UNorm, 1, 1);
  d16.setTexel(0, 0, 0, 0, Vec4f(1.0f));
  Texture d32 = Texture::make2D(TextureFormat::D32_Float, 1, 1);
  d32.setTexel(0, 0, 0, 0, Vec4f(1.0f));
  const Sampler s = compareSampler(Filter::Nearest, CompareOp::LessOrEqual);
  EXPECT_EQ(sampleCompareLevel(d16, s, Vec2f(0.5f, 0.5f), 1.5f, 0.0f), 1.0f);  // ref clamped to 1
  EXPECT_EQ(sampleCompareLevel(d32, s, Vec2f(0.5f, 0.5f), 1.5f, 0.0f), 0.0f);  // float depth: not clamped
  Texture d24 = Texture::makeCube(TextureFormat::D24_UNorm, 1);
  for (int f = 0; f < 6; ++f) d24.setTexel(0, 0, 0, f, Vec4f(0.1f * float(f)));
  EXPECT_EQ(sampleCompareLevel(d24, s, Vec3f(0, -1, 0), 0.25f, 0.0f), 1.0f);  // face 3: 0.3
  EXPECT_EQ(sampleCompareLevel(d24, s, Vec3f(0, 1, 0), 0.25f, 0.0f), 0.0f);   // face 2: 0.2
}

TEST(SamplerCompare, Errors) {
  const Texture colour = float2D(1, 1, {0.5f});
  expectError(
      [&] {
        sampleCompareLevel(colour, compareSampler(Filter::Nearest, CompareOp::Less), Vec2f(0, 0), 0.5f, 0.0f);
      },
      ErrorCode::InvalidArgument, "not a depth format");
  Texture depth = Texture::make2D(TextureFormat::D32_Float, 1, 1);
  expectError([&] { sampleCompareLevel(depth, Sampler::nearest(), Vec2f(0, 0), 0.5f, 0.0f); },
              ErrorCode::InvalidArgument, "compareEnable");
}

// ---- texelFetch, sizes, validation
// -------------------------------------------------------------------------------

TEST(SamplerFetch, InRangeTexelsElseZero) {
  Texture t = Texture::make2D(TextureFormat::RGBA8_UNorm, 3, 2, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x)
      t.setTexel(0, x, y, 0, Vec4f(float(x) / 255.0f, float(y) / 255.0f, 1.0f, 1.0f));
  t.setTexel(1, 0, 0, 0, Vec4f(0.2f, 0.4f, 0.6f, 0.8f));
  const Vec4f a = texelFetch(t, Vec2<int>(2, 1), 0);
  EXPECT_EQ(a.x, 2 / 255.0f);
  EXPECT_EQ(a.y, 1 / 255.0f);
  EXPECT_EQ(a.z, 1.0f);
  EXPECT_EQ(texelFetch(t, Vec2<int>(0, 0), 1).x, 51 / 255.0f);
  for (const Vec2<int> bad : {Vec2<int>(3, 0), Vec2<int>(-1, 0), Vec2<int>(0, 2), Vec2<int>(1, 0)}) {
    const int level = bad == Vec2<int>(1, 0) ? 1 : 0;  // (1, 0) is outside the 1x1 level 1
    const Vec4f z = texelFetch(t, bad, level);
    EXPECT_EQ(z.x, 0.0f);
    EXPECT_EQ(z.w, 0.0f);
  }
  EXPECT_EQ(texelFetch(t, Vec2<int>(0, 0), 2).w, 0.0f);  // no level 2
  EXPECT_EQ(texelFetch(t, Vec2<int>(0, 0), -1).w, 0.0f);
  // Lanes: each lane checked on its own.
  const Int<4> x = Int<4>::fromVector(Int<4>::Vec{0, 3, -1, 2});
  const Int<4> y = Int<4>::fromVector(Int<4>::Vec{0, 0, 0, 1});
  const Vec4<Float<4>> lanes = texelFetch(t, Vec2<Int<4>>(x, y), Int<4>(0));
  EXPECT_EQ(lanes.w[0], 1.0f);
  EXPECT_EQ(lanes.w[1], 0.0f);
  EXPECT_EQ(lanes.w[2], 0.0f);
  EXPECT_EQ(lanes.x[3], 2 / 255.0f);
  // 1D, 3D and cube forms.
  const Texture line = floatTexture({TextureType::Tex1D, TextureFormat::R32_Float, 4}, {{10, 20, 30, 40}});
  EXPECT_EQ(texelFetch(line, 2, 0).x, 30.0f);
  EXPECT_EQ(texelFetch(line, 4, 0).x, 0.0f);
  const Texture cube = faceTexture();
  EXPECT_EQ(texelFetch(cube, Vec3<int>(1, 0, 4), 0).x, 41.0f);
  EXPECT_EQ(texelFetch(cube, Vec3<int>(1, 0, 6), 0).x, 0.0f);
  expectError([&] { texelFetch(t, 1, 0); }, ErrorCode::InvalidArgument, "2 coordinates");
}

TEST(SamplerFetch, TextureSizes) {
  const Texture a = Texture::make2D(TextureFormat::R8_UNorm, 5, 3, 0);
  EXPECT_EQ(textureSize(a, 0), Vec3<int>(5, 3, 1));
  EXPECT_EQ(textureSize(a, 1), Vec3<int>(2, 1, 1));
  EXPECT_EQ(textureSize(a, 2), Vec3<int>(1, 1, 1));
  EXPECT_THROW(textureSize(a, 3), Error);
  EXPECT_EQ(textureSize(Texture::make3D(TextureFormat::R8_UNorm, 8, 4, 2, 0), 1), Vec3<int>(4, 2, 1));
  EXPECT_EQ(textureSize(Texture::make2DArray(TextureFormat::R8_UNorm, 4, 4, 3, 0), 2), Vec3<int>(1, 1, 3));
  EXPECT_EQ(textureSize(Texture::makeCube(TextureFormat::R8_UNorm, 8, 2), 1), Vec3<int>(4, 4, 6));
  EXPECT_EQ(textureSize(Texture::make1D(TextureFormat::R8_UNorm, 7, 0), 2), Vec3<int>(1, 1, 1));
}

TEST(SamplerValidate, BadFieldsAreNamed) {
  const Texture t = float2D(1, 1, {1});
  const auto bad = [&](auto edit, const char* field) {
    Sampler s;
    edit(s);
    expectError([&] { s.validate(); }, ErrorCode::InvalidArgument, field);
    expectError([&] { sampleLevel(t, s, Vec2f(0, 0), 0.0f); }, ErrorCode::InvalidArgument, field);
  };
  bad([](Sampler& s) { s.maxAnisotropy = 0.5f; }, "maxAnisotropy");
  bad([](Sampler& s) { s.maxAnisotropy = 17.0f; }, "maxAnisotropy");
  bad([](Sampler& s) { s.maxAnisotropy = std::nanf(""); }, "maxAnisotropy");
  bad([](Sampler& s) { s.lodBias = 20.0f; }, "lodBias");
  bad([](Sampler& s) { s.minLod = 2.0f, s.maxLod = 1.0f; }, "minLod");
  bad([](Sampler& s) { s.maxLod = std::nanf(""); }, "maxLod");
  bad([](Sampler& s) { s.minFilter = Filter(5); }, "minFilter");
  bad([](Sampler& s) { s.mipFilter = MipFilter(5); }, "mipFilter");
  bad([](Sampler& s) { s.addressW = AddressMode(9); }, "addressW");
  bad([](Sampler& s) { s.compareOp = CompareOp(12); }, "compareOp");
  // Coordinates that do not fit the texture type.
  expectError([&] { sampleLevel(t, Sampler(), Vec3f(0, 0, 0), 0.0f); }, ErrorCode::InvalidArgument,
              "takes 2 coordinates");
  expectError([&] { sampleLevel(faceTexture(), Sampler(), Vec2f(0, 0), 0.0f); }, ErrorCode::InvalidArgument,
              "cube texture takes 3");
}

// ---- lane-width determinism
// ----------------------------------------------------------------------------------------

constexpr int kInputs = 8;
constexpr int kCount = 256;

// Random inputs with special values mixed in: coordinates, derivatives scaled over 2^-12 .. 2^3, LODs, refs.
std::array<std::vector<float>, kInputs> makeInputs() {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> coord(-3.0f, 3.0f), unit(-0.5f, 0.5f), lod(-2.0f, 12.0f),
      ref(0.0f, 1.0f);
  std::uniform_int_distribution<int> scale(-12, 3);
  std::array<std::vector<float>, kInputs> in;
  for (int i = 0; i < kCount; ++i) {
    in[0].push_back(coord(rng));
    in[1].push_back(coord(rng));
    in[2].push_back(coord(rng));
    for (int k = 3; k < 6; ++k) in[size_t(k)].push_back(std::ldexp(unit(rng), scale(rng)));
    in[6].push_back(lod(rng));
    in[7].push_back(ref(rng));
  }
  const float specials[] = {0.0f, -0.0f, 1.0f, -1.0f, 1e20f, -1e30f, std::nanf(""), INFINITY, 0.5f, 1e-30f};
  for (int i = 0; i < 10; ++i) {
    for (int k = 0; k < kInputs; ++k) in[size_t(k)][size_t(17 * i + k) % kCount] = specials[(i + k) % 10];
  }
  return in;
}

template <class F> F loadLanes(const std::vector<float>& v, int at) {
  if constexpr (std::is_same_v<F, float>) {
    return v[size_t(at)];
  } else {
    return F::load(&v[size_t(at)]);
  }
}

// Runs fn over all inputs in chunks of F's width; the bits of the 4 result channels per input.
template <class F, class Fn>
std::vector<uint32_t> runAt(const std::array<std::vector<float>, kInputs>& in, Fn fn) {
  constexpr int kWidth = simd::LaneTraits<F>::kLanes;
  std::vector<uint32_t> bits;
  for (int at = 0; at < kCount; at += kWidth) {
    std::array<F, kInputs> a;
    for (int k = 0; k < kInputs; ++k) a[size_t(k)] = loadLanes<F>(in[size_t(k)], at);
    const Vec4<F> r = fn(a);
    for (int lane = 0; lane < kWidth; ++lane) {
      for (int c = 0; c < 4; ++c) {
        const float v = detail::tex::get(r[c], lane);
        uint32_t u;
        std::memcpy(&u, &v, 4);
        bits.push_back(u);
      }
    }
  }
  return bits;
}

template <class Fn> void expectSameBitsAtEveryWidth(const char* what, Fn fn, bool withFloat = true) {
  const auto in = makeInputs();
  const std::vector<uint32_t> reference = runAt<Float<4>>(in, fn);
  if (withFloat) {
    EXPECT_EQ(runAt<float>(in, fn), reference) << what << ": float";
  }
  EXPECT_EQ(runAt<Float<1>>(in, fn), reference) << what << ": Float<1>";
  EXPECT_EQ(runAt<Float<8>>(in, fn), reference) << what << ": Float<8>";
  EXPECT_EQ(runAt<Float<16>>(in, fn), reference) << what << ": Float<16>";
}

Texture noiseTexture(TextureDesc desc) {
  Texture t(desc);
  std::mt19937 rng(99);
  for (int l = 0; l < t.levels(); ++l) {
    std::span<uint8_t> bytes = t.levelData(l);
    for (auto& b : bytes) b = uint8_t(rng());
  }
  if (desc.format ==
      TextureFormat::RGBA16_Float) {  // keep the halves finite-ish: clear the exponent's top bit
    for (int l = 0; l < t.levels(); ++l) {
      std::span<uint8_t> bytes = t.levelData(l);
      for (size_t i = 1; i < bytes.size(); i += 2) bytes[i] &= 0xbf;
    }
  }
  return t;
}

// The vectorised RGBA8 path converts c / 255 as c 2^-8 + c 0x1.010102p-16 (no division; one FMA where the
// build has it): the same float as the division and texel::decode's table, for every c and at every width.
TEST(SamplerDeterminism, UNorm8WithoutDivisionIsExact) {
  for (int c = 0; c < 256; ++c) {
    const float expected = float(c) / 255.0f;
    EXPECT_EQ(unorm8ToFloat(float(c)), expected) << c;
    EXPECT_EQ(unorm8ToFloat(Float<4>(float(c)))[3], expected) << c;
    EXPECT_EQ(unorm8ToFloat(Float<8>(float(c)))[5], expected) << c;
    EXPECT_EQ(unorm8ToFloat(Float<16>(float(c)))[13], expected) << c;
    EXPECT_EQ(texel::kUNorm8ToFloat[size_t(c)], expected) << c;
  }
}

// Spans as the fast path shades them: four 2x2 quads side by side, each pixel's coordinates 1 / scale
// texels apart at level 0, so the quads' footprints are coherent (the 16-lane RGBA8 path reads them as
// one texel window per quad instead of gathering). Every lane must give the bits of the one-lane lookup,
// at every scale (magnified to the last levels), origin (across the texture's edges, where windows would
// wrap) and address mode, on power-of-two and other sizes. The last levels (at most 64 texels: 8x8, 16x2,
// 12x5, 8x4 and less) are read whole into registers at 16 lanes.
TEST(SamplerDeterminism, CoherentQuadsGiveTheOneLaneBits) {
  std::vector<Texture> textures;
  for (const auto& [w, h] :
       {std::pair{64, 32}, std::pair{24, 10}, std::pair{4, 4}, std::pair{8, 8}, std::pair{16, 2}}) {
    Texture t = noiseTexture({TextureType::Tex2D, TextureFormat::RGBA8_UNorm, w, h, 1, 1, 0});
    t.generateMipmaps();
    textures.push_back(std::move(t));
  }
  const Sampler samplers[] = {
      Sampler::trilinear(AddressMode::Repeat), Sampler::trilinear(AddressMode::ClampToEdge),
      Sampler::trilinear(AddressMode::MirroredRepeat), Sampler::bilinear(AddressMode::Repeat)};
  using F = Float<16>;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  int lookups = 0;
  for (const Texture& t : textures) {
    for (const Sampler& s : samplers) {
      for (const float scale : {0.3f, 0.9f, 1.0f, 1.7f, 3.0f, 9.0f, 40.0f}) {
        for (int k = 0; k < 64; ++k) {
          const float step = scale / float(t.width());
          const float ox = unit(rng) * 3.0f - 1.0f, oy = unit(rng) * 3.0f - 1.0f;
          F u, v;
          for (int l = 0; l < 16; ++l) {
            u.set(l, ox + float(2 * (l / 4) + (l & 1)) * step);
            v.set(l, oy + float((l >> 1) & 1) * step * float(t.width()) / float(t.height()));
          }
          const Vec2<F> dx(F(step), F(0.0f)), dy(F(0.0f), F(step * float(t.width()) / float(t.height())));
          const Vec4<F> wide = sampleGrad(t, s, Vec2<F>(u, v), dx, dy);
          for (int l = 0; l < 16; ++l) {
            const Vec4f one =
                sampleGrad(t, s, Vec2f(u[l], v[l]), Vec2f(dx.x[l], dx.y[l]), Vec2f(dy.x[l], dy.y[l]));
            for (int c = 0; c < 4; ++c) {
              ASSERT_EQ(wide[c][l], one[c])
                  << t.width() << "x" << t.height() << " scale " << scale << " lane " << l;
            }
          }
          ++lookups;
        }
      }
    }
  }
  EXPECT_EQ(lookups, 5 * 4 * 7 * 64);
}

// The 16-lane RGBA8 path guesses the level from the exponent of rho^2 before the level of detail is
// known (guessLevel) and checks the guess against it. Footprints just below and above powers of two
// (where log2's rounding and the guess disagree), LOD biases and LOD clamps (where the guess is often one
// level off) must all give the one-lane bits.
TEST(SamplerDeterminism, LevelGuessesRightOrWrongGiveTheOneLaneBits) {
  Texture t = noiseTexture({TextureType::Tex2D, TextureFormat::RGBA8_UNorm, 64, 64, 1, 1, 0});
  t.generateMipmaps();
  using F = Float<16>;
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  int lookups = 0;
  for (const float bias : {0.0f, 0.75f, -0.4f, 1.0f}) {
    for (const float minLod : {-1000.0f, 1.5f}) {
      Sampler s = Sampler::trilinear(AddressMode::Repeat);
      s.lodBias = bias;
      s.minLod = minLod;
      s.maxLod = minLod > 0.0f ? 3.25f : 1000.0f;
      for (int k = 0; k < 6; ++k) {
        for (const float nudge : {-1.0f, 0.0f, 1.0f}) {
          // A footprint of 2^k texels a pixel, one float step below or above it.
          const float texels =
              std::nextafter(std::ldexp(1.0f, k), nudge < 0 ? 0.0f : (nudge > 0 ? 1e9f : 1.0f));
          const float step = (nudge == 0.0f ? std::ldexp(1.0f, k) : texels) / float(t.width());
          const float ox = unit(rng), oy = unit(rng);
          F u, v;
          for (int l = 0; l < 16; ++l) {
            u.set(l, ox + float(2 * (l / 4) + (l & 1)) * step);
            v.set(l, oy + float((l >> 1) & 1) * step);
          }
          const Vec2<F> dx(F(step), F(0.0f)), dy(F(0.0f), F(step));
          const Vec4<F> wide = sampleGrad(t, s, Vec2<F>(u, v), dx, dy);
          for (int l = 0; l < 16; ++l) {
            const Vec4f one = sampleGrad(t, s, Vec2f(u[l], v[l]), Vec2f(step, 0.0f), Vec2f(0.0f, step));
            for (int c = 0; c < 4; ++c) {
              ASSERT_EQ(wide[c][l], one[c]) << "bias " << bias << " minLod " << minLod << " 2^" << k
                                            << " nudge " << nudge << " lane " << l;
            }
          }
          ++lookups;
        }
      }
    }
  }
  EXPECT_EQ(lookups, 4 * 2 * 6 * 3);
}

TEST(SamplerDeterminism, SameBitsAtEveryLaneWidth) {
  const Texture rgba = [] {
    Texture t = noiseTexture({TextureType::Tex2D, TextureFormat::RGBA8_UNorm, 64, 32, 1, 1, 0});
    t.generateMipmaps();
    return t;
  }();
  const Texture srgb = noiseTexture({TextureType::Tex2D, TextureFormat::SRGB8_A8, 17, 9, 1, 1, 0});
  const Texture volume = noiseTexture({TextureType::Tex3D, TextureFormat::RGBA8_UNorm, 8, 4, 4, 1, 0});
  const Texture cube = noiseTexture({TextureType::Cube, TextureFormat::RGBA16_Float, 8, 8, 1, 1, 0});
  const Texture array = noiseTexture({TextureType::Tex2DArray, TextureFormat::RG8_UNorm, 8, 8, 1, 5, 0});
  const Texture depth = noiseTexture({TextureType::Tex2D, TextureFormat::D24_UNorm, 16, 16, 1, 1, 0});

  Sampler trilinear = Sampler::trilinear(AddressMode::Repeat);
  Sampler aniso = Sampler::trilinear(AddressMode::MirroredRepeat, 16.0f);
  aniso.lodBias = 0.3f;
  Sampler border = make(Filter::Nearest, Filter::Linear, MipFilter::Nearest, AddressMode::ClampToBorder);
  border.borderColor = {0.25f, 0.5f, 0.75f, 1.0f};
  border.minLod = 0.5f;
  border.maxLod = 3.5f;
  Sampler mirrorOnce =
      make(Filter::Linear, Filter::Nearest, MipFilter::Linear, AddressMode::MirrorClampToEdge);
  mirrorOnce.maxAnisotropy = 3.0f;
  Sampler pcf = compareSampler(Filter::Linear, CompareOp::LessOrEqual);
  pcf.mipFilter = MipFilter::Linear;

  expectSameBitsAtEveryWidth("2D trilinear", [&]<class F>(const std::array<F, kInputs>& a) {
    return sampleGrad(rgba, trilinear, Vec2<F>(a[0], a[1]), Vec2<F>(a[3], a[4]),
                      Vec2<F>(a[5], a[2] * F(0.01f)));
  });
  expectSameBitsAtEveryWidth("2D anisotropic", [&]<class F>(const std::array<F, kInputs>& a) {
    return sampleGrad(rgba, aniso, Vec2<F>(a[0], a[1]), Vec2<F>(a[3], a[4]), Vec2<F>(a[5], a[4] * F(0.1f)));
  });
  expectSameBitsAtEveryWidth("2D border, explicit LOD", [&]<class F>(const std::array<F, kInputs>& a) {
    return sampleLevel(rgba, border, Vec2<F>(a[0], a[1]), a[6] * F(0.3f));
  });
  expectSameBitsAtEveryWidth("sRGB mirror-clamp", [&]<class F>(const std::array<F, kInputs>& a) {
    return sampleGrad(srgb, mirrorOnce, Vec2<F>(a[0], a[1]), Vec2<F>(a[3], a[4]), Vec2<F>(a[5], a[3]));
  });
  expectSameBitsAtEveryWidth("3D", [&]<class F>(const std::array<F, kInputs>& a) {
    return sampleGrad(volume, trilinear, Vec3<F>(a[0], a[1], a[2]), Vec3<F>(a[3], a[4], a[5]),
                      Vec3<F>(a[5], a[3], a[4]));
  });
  expectSameBitsAtEveryWidth("cube", [&]<class F>(const std::array<F, kInputs>& a) {
    return sampleGrad(cube, aniso, Vec3<F>(a[0], a[1], a[2]), Vec3<F>(a[3], a[4], a[5]),
                      Vec3<F>(a[4], a[5], a[3]));
  });
  expectSameBitsAtEveryWidth("2D array", [&]<class F>(const std::array<F, kInputs>& a) {
    return sampleLevel(array, trilinear, Vec3<F>(a[0], a[1], a[2] * F(2.0f)), a[6]);
  });
  expectSameBitsAtEveryWidth("depth comparison", [&]<class F>(const std::array<F, kInputs>& a) {
    const F r =
        sampleCompareGrad(depth, pcf, Vec2<F>(a[0], a[1]), a[7], Vec2<F>(a[3], a[4]), Vec2<F>(a[5], a[3]));
    return Vec4<F>(r, r, r, r);
  });
  // A constant LOD puts every lane in the same levels: wide lanes address the RGBA8 taps on whole vectors
  // (gathers, or quad windows at 16 lanes), float and Float<1> lane by lane; opaque textures too.
  Texture opaque = rgba;
  for (int l = 0; l < opaque.levels(); ++l) {
    std::span<uint8_t> bytes = opaque.levelData(l);
    for (size_t i = 3; i < bytes.size(); i += 4) bytes[i] = 255;
  }
  const Texture npot = [] {
    Texture t = noiseTexture({TextureType::Tex2D, TextureFormat::RGBA8_UNorm, 24, 10, 1, 1, 0});
    t.generateMipmaps();
    return t;
  }();
  const Texture rgbaArray =
      noiseTexture({TextureType::Tex2DArray, TextureFormat::RGBA8_UNorm, 16, 8, 1, 3, 0});
  const Sampler clampEdge = Sampler::trilinear(AddressMode::ClampToEdge);
  for (const float lod : {-1.0f, 0.0f, 1.25f, 2.5f, 20.0f}) {
    for (const Texture* t : std::array<const Texture*, 3>{&rgba, &opaque, &npot}) {
      for (const Sampler* s : std::array<const Sampler*, 3>{&trilinear, &clampEdge, &mirrorOnce}) {
        expectSameBitsAtEveryWidth("RGBA8, one level per vector",
                                   [&]<class F>(const std::array<F, kInputs>& a) {
                                     return sampleLevel(*t, *s, Vec2<F>(a[0], a[1]), F(lod));
                                   });
      }
    }
    expectSameBitsAtEveryWidth("RGBA8 array layer", [&]<class F>(const std::array<F, kInputs>& a) {
      return sampleLevel(rgbaArray, trilinear, Vec3<F>(a[0], a[1], F(1.0f)), F(lod));
    });
  }
  // Implicit LOD needs whole quads: Float<4>, Float<8>, Float<16> (not float, not Float<1>).
  const auto in = makeInputs();
  const auto implicit = [&]<class F>(const std::array<F, kInputs>& a) {
    if constexpr (simd::LaneTraits<F>::kLanes % 4 != 0) {
      return Vec4<F>(F(0.0f));
    } else {
      FragmentInput<F> fragment{};
      return sample(rgba, aniso, Vec2<F>(a[0] * F(0.01f), a[1] * F(0.05f)), fragment);
    }
  };
  const auto reference = runAt<Float<4>>(in, implicit);
  EXPECT_EQ(runAt<Float<8>>(in, implicit), reference);
  EXPECT_EQ(runAt<Float<16>>(in, implicit), reference);
}

// ---- SampledTexture: a texture and a sampler checked once
// --------------------------------------------------------------------

// Every function through a SampledTexture gives the bits of the same lookup with the texture and the
// sampler given separately, at every lane width, for each path a plan can pick: RGBA8 words with and
// without the level pair, BC1 words, float texels (sRGB, border, 3D, cube, array) and depth comparison.
TEST(SampledTexture, GivesTheBitsOfTheTextureAndTheSamplerGivenApart) {
  Texture rgba = noiseTexture({TextureType::Tex2D, TextureFormat::RGBA8_UNorm, 64, 32, 1, 1, 0});
  rgba.generateMipmaps();
  const Texture oneLevel = noiseTexture({TextureType::Tex2D, TextureFormat::RGBA8_UNorm, 16, 16, 1, 1, 1});
  const Texture bc1 = noiseTexture({TextureType::Tex2D, TextureFormat::BC1_UNorm, 16, 8, 1, 1, 0});
  const Texture srgb = noiseTexture({TextureType::Tex2D, TextureFormat::SRGB8_A8, 17, 9, 1, 1, 0});
  const Texture line = noiseTexture({TextureType::Tex1D, TextureFormat::RGBA8_UNorm, 32, 1, 1, 1, 0});
  const Texture volume = noiseTexture({TextureType::Tex3D, TextureFormat::RGBA8_UNorm, 8, 4, 4, 1, 0});
  const Texture cube = noiseTexture({TextureType::Cube, TextureFormat::RGBA16_Float, 8, 8, 1, 1, 0});
  const Texture array = noiseTexture({TextureType::Tex2DArray, TextureFormat::RGBA8_UNorm, 8, 8, 1, 5, 0});
  const Texture depth = noiseTexture({TextureType::Tex2D, TextureFormat::D24_UNorm, 16, 16, 1, 1, 0});

  Sampler aniso = Sampler::trilinear(AddressMode::MirroredRepeat, 4.0f);
  aniso.lodBias = 0.3f;
  Sampler border = make(Filter::Linear, Filter::Linear, MipFilter::Linear, AddressMode::ClampToBorder);
  border.borderColor = {0.25f, 0.5f, 0.75f, 1.0f};
  Sampler pcf = compareSampler(Filter::Linear, CompareOp::LessOrEqual);
  pcf.mipFilter = MipFilter::Linear;
  const Sampler samplers[] = {Sampler::trilinear(AddressMode::Repeat),
                              Sampler::trilinear(AddressMode::ClampToEdge),
                              Sampler::bilinear(AddressMode::Repeat),
                              Sampler::nearest(AddressMode::MirroredRepeat),
                              aniso,
                              border};

  const auto compare = [&](const char* what, auto lookup) {
    const auto in = makeInputs();
    const auto bound = [&](const auto& a) { return lookup(a, std::true_type{}); };
    const auto apart = [&](const auto& a) { return lookup(a, std::false_type{}); };
    EXPECT_EQ(runAt<float>(in, bound), runAt<float>(in, apart)) << what << ": float";
    EXPECT_EQ(runAt<Float<4>>(in, bound), runAt<Float<4>>(in, apart)) << what << ": 4 lanes";
    EXPECT_EQ(runAt<Float<8>>(in, bound), runAt<Float<8>>(in, apart)) << what << ": 8 lanes";
    EXPECT_EQ(runAt<Float<16>>(in, bound), runAt<Float<16>>(in, apart)) << what << ": 16 lanes";
  };
  for (const Sampler& smp : samplers) {
    for (const Texture* t : std::array<const Texture*, 4>{&rgba, &oneLevel, &bc1, &srgb}) {
      const SampledTexture st(*t, smp);
      compare("2D sampleGrad",
              [&]<class F, bool kBound>(const std::array<F, kInputs>& a, std::bool_constant<kBound>) {
                const Vec2<F> c(a[0], a[1]), dx(a[3], a[4]), dy(a[5], a[2] * F(0.01f));
                return kBound ? sampleGrad(st, c, dx, dy) : sampleGrad(*t, smp, c, dx, dy);
              });
      compare("2D sampleLevel",
              [&]<class F, bool kBound>(const std::array<F, kInputs>& a, std::bool_constant<kBound>) {
                const Vec2<F> c(a[0], a[1]);
                return kBound ? sampleLevel(st, c, a[6] * F(0.3f)) : sampleLevel(*t, smp, c, a[6] * F(0.3f));
              });
      compare("2D implicit LOD",
              [&]<class F, bool kBound>(const std::array<F, kInputs>& a, std::bool_constant<kBound>) {
                if constexpr (simd::LaneTraits<F>::kLanes % 4 != 0) {
                  return Vec4<F>(F(0.0f));
                } else {
                  FragmentInput<F> fragment{};
                  const Vec2<F> c(a[0] * F(0.01f), a[1] * F(0.05f));
                  return kBound ? sample(st, c, fragment) : sample(*t, smp, c, fragment);
                }
              });
    }
    const SampledTexture st1(line, smp), st3(volume, smp), stCube(cube, smp), stArray(array, smp);
    compare("1D", [&]<class F, bool kBound>(const std::array<F, kInputs>& a, std::bool_constant<kBound>) {
      return kBound ? sampleGrad(st1, a[0], a[3], a[4]) : sampleGrad(line, smp, a[0], a[3], a[4]);
    });
    compare("3D", [&]<class F, bool kBound>(const std::array<F, kInputs>& a, std::bool_constant<kBound>) {
      const Vec3<F> c(a[0], a[1], a[2]), dx(a[3], a[4], a[5]), dy(a[5], a[3], a[4]);
      return kBound ? sample(st3, c, dx, dy) : sample(volume, smp, c, dx, dy);
    });
    compare("cube", [&]<class F, bool kBound>(const std::array<F, kInputs>& a, std::bool_constant<kBound>) {
      const Vec3<F> c(a[0], a[1], a[2]), dx(a[3], a[4], a[5]), dy(a[4], a[5], a[3]);
      return kBound ? sampleGrad(stCube, c, dx, dy) : sampleGrad(cube, smp, c, dx, dy);
    });
    compare("2D array",
            [&]<class F, bool kBound>(const std::array<F, kInputs>& a, std::bool_constant<kBound>) {
              const Vec3<F> c(a[0], a[1], a[2] * F(2.0f));
              return kBound ? sampleLevel(stArray, c, a[6]) : sampleLevel(array, smp, c, a[6]);
            });
  }
  const SampledTexture shadow(depth, pcf);
  compare("depth comparison", [&]<class F, bool kBound>(const std::array<F, kInputs>& a,
                                                        std::bool_constant<kBound>) {
    const Vec2<F> c(a[0], a[1]), dx(a[3], a[4]), dy(a[5], a[3]);
    F r;
    if constexpr (kBound) {
      r = sampleCompareGrad(shadow, c, a[7], dx, dy) + sampleCompareLevel(shadow, c, a[7], a[6]);
    } else {
      r = sampleCompareGrad(depth, pcf, c, a[7], dx, dy) + sampleCompareLevel(depth, pcf, c, a[7], a[6]);
    }
    if constexpr (simd::LaneTraits<F>::kLanes % 4 == 0) {
      FragmentInput<F> fragment{};
      r = r +
          (kBound ? sampleCompare(shadow, c, a[7], fragment) : sampleCompare(depth, pcf, c, a[7], fragment));
    }
    return Vec4<F>(r, r, r, r);
  });
}

// The sampler is validated when the pair is made, and copied: a later change to the caller's sampler
// neither reaches the lookups nor skips a check. The coordinates are still checked at every lookup.
TEST(SampledTexture, ChecksTheSamplerOnceAndKeepsItsOwnCopy) {
  const Texture t = float2D(2, 1, {1, 2});
  Sampler bad;
  bad.maxAnisotropy = 0.5f;
  expectError([&] { (void)SampledTexture(t, bad); }, ErrorCode::InvalidArgument, "maxAnisotropy");
  bad.maxAnisotropy = 1.0f;
  bad.mipFilter = MipFilter(7);
  expectError([&] { (void)SampledTexture(t, bad); }, ErrorCode::InvalidArgument, "mipFilter");

  Sampler smp = Sampler::nearest(AddressMode::ClampToEdge);
  const SampledTexture st(t, smp);
  smp.magFilter = Filter::Linear;  // the caller's sampler, not the pair's
  smp.minFilter = Filter(9);
  EXPECT_EQ(sampleLevel(st, Vec2f(0.5f, 0.5f), 0.0f).x, 2.0f);  // nearest: texel 1, not the blend 1.5
  EXPECT_EQ(&st.texture(), &t);
  EXPECT_EQ(st.sampler().magFilter, Filter::Nearest);
  expectError([&] { sampleLevel(st, Vec3f(0, 0, 0), 0.0f); }, ErrorCode::InvalidArgument,
              "takes 2 coordinates");
  expectError([&] { sampleLevel(SampledTexture(faceTexture(), Sampler()), Vec2f(0, 0), 0.0f); },
              ErrorCode::InvalidArgument, "cube texture takes 3");
}

// ---- sampleUnorm8: the lookup as RGBA8 words
// ---------------------------------------------------------------------------------

// sampleUnorm8 gives the bytes packUnorm8 makes of sample()'s floats, in both forms and at every width of
// whole quads, for the paths a lookup can take: RGBA8 words in a level pair (its 4x4 windows and its
// gathers), in one level or through selectLevels, BC1 words, float texels (sRGB, RGBA32F beyond [0, 1]
// and NaN), a 2D array, a cube map and anisotropic probes. Two kinds of quads: the random inputs, and
// quads of smooth coordinates (a plane at scales from 1/4 to 64 texels per pixel) as a rasterizer gives.
TEST(SampleUnorm8, GivesThePackedBytesOfSampleOnEveryPath) {
  Texture rgba = noiseTexture({TextureType::Tex2D, TextureFormat::RGBA8_UNorm, 256, 128, 1, 1, 0});
  rgba.generateMipmaps();
  const Texture oneLevel = noiseTexture({TextureType::Tex2D, TextureFormat::RGBA8_UNorm, 16, 16, 1, 1, 1});
  const Texture bc1 = noiseTexture({TextureType::Tex2D, TextureFormat::BC1_UNorm, 16, 8, 1, 1, 0});
  const Texture srgb = noiseTexture({TextureType::Tex2D, TextureFormat::SRGB8_A8, 17, 9, 1, 1, 0});
  const Texture array = noiseTexture({TextureType::Tex2DArray, TextureFormat::RGBA8_UNorm, 8, 8, 1, 5, 0});
  const Texture cube = noiseTexture({TextureType::Cube, TextureFormat::RGBA8_UNorm, 8, 8, 1, 1, 0});
  Texture wide = Texture::make2D(TextureFormat::RGBA32_Float, 4, 4, 1);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) {
      const float v = float(x * 4 + y) / 7.0f - 0.6f;  // -0.6 .. 1.54
      wide.setTexel(0, x, y, 0, {v, 1.0f - v, y == 2 && x == 1 ? std::nanf("") : v * v, 0.5f});
    }
  }
  const Sampler samplers[] = {
      Sampler::trilinear(AddressMode::Repeat), Sampler::trilinear(AddressMode::ClampToEdge),
      Sampler::bilinear(AddressMode::MirroredRepeat), Sampler::nearest(AddressMode::Repeat),
      Sampler::trilinear(AddressMode::Repeat, 4.0f)};

  // The words of one lookup per lane, and packUnorm8 of its floats, both ways.
  const auto expectPacked = [&]<int N>(const char* what, const Texture& t, const Sampler& smp,
                                       const auto& coords) {
    const SampledTexture st(t, smp);
    FragmentInput<Float<N>> fragment{};
    using C = std::decay_t<decltype(coords)>;
    const C& c = coords;
    const simd::Int<N> expected = packUnorm8(sample(st, c, fragment));
    const simd::Int<N> bound = sampleUnorm8(st, c, fragment), apart = sampleUnorm8(t, smp, c, fragment);
    for (int i = 0; i < N; ++i) {
      ASSERT_EQ(uint32_t(bound[i]), uint32_t(expected[i])) << what << ", " << N << " lanes, lane " << i;
      ASSERT_EQ(uint32_t(apart[i]), uint32_t(expected[i])) << what << ", " << N << " lanes, lane " << i;
    }
  };
  const auto in = makeInputs();
  const auto everyWidth = [&]<int N>(const Sampler& smp) {
    for (int at = 0; at < kCount; at += N) {
      std::array<Float<N>, kInputs> a;
      for (int k = 0; k < kInputs; ++k) a[size_t(k)] = loadLanes<Float<N>>(in[size_t(k)], at);
      const Vec2<Float<N>> c(a[0] * Float<N>(0.01f), a[1] * Float<N>(0.05f));
      for (const Texture* t : std::array<const Texture*, 5>{&rgba, &oneLevel, &bc1, &srgb, &wide}) {
        expectPacked.template operator()<N>("2D", *t, smp, c);
      }
      expectPacked.template operator()<N>("2D array", array, smp, Vec3<Float<N>>(c.x, c.y, a[2]));
      expectPacked.template operator()<N>("cube", cube, smp, Vec3<Float<N>>(a[0], a[1], a[2]));
    }
    // Smooth quads: lane i of quad q at pixel (2 q + (i & 1), (i >> 1) & 1) of a row, on a sheared plane.
    for (int level = -2; level <= 6; ++level) {
      const float scale = std::ldexp(1.0f, level) / 256.0f;
      for (int row = 0; row < 40; row += 3) {
        Vec2<Float<N>> c;
        for (int i = 0; i < N; ++i) {
          const float x = float(2 * (i / 4) + (i & 1) + 5 * row), y = float(((i >> 1) & 1) + row);
          c.x.set(i, (x + 0.3f * y) * scale + 0.01f * float(row));
          c.y.set(i, (0.7f * y - 0.2f * x) * scale * 2.0f);
        }
        expectPacked.template operator()<N>("smooth 2D", rgba, smp, c);
      }
    }
  };
  for (const Sampler& smp : samplers) {
    everyWidth.template operator()<4>(smp);
    everyWidth.template operator()<8>(smp);
    everyWidth.template operator()<16>(smp);
  }
}

}  // namespace
}  // namespace tessera
