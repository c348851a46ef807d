// Texture objects: formats and their conversions, size limits and errors, uploads, mip-chain generation.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/core/error.hpp>
#include <tessera/texture/format.hpp>
#include <tessera/texture/texture.hpp>

#include "error_test_util.hpp"

namespace tessera {
namespace {

uint32_t bitsOf(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

using test::expectError;

TEST(TextureFormat, HalfFloatRoundTripsEveryValue) {
  for (uint32_t h = 0; h < 65536; ++h) {
    const float f = texel::halfToFloat(uint16_t(h));
    const bool nan = (h & 0x7c00u) == 0x7c00u && (h & 0x3ffu) != 0;
    if (nan) {
      EXPECT_TRUE(std::isnan(f));
      EXPECT_EQ(texel::floatToHalf(f) & 0x7c00u, 0x7c00u);
    } else {
      ASSERT_EQ(texel::floatToHalf(f), h) << h;
    }
  }
  EXPECT_EQ(texel::halfToFloat(0x3c00), 1.0f);
  EXPECT_EQ(texel::halfToFloat(0x0001), std::ldexp(1.0f, -24));
  EXPECT_EQ(texel::halfToFloat(0x7bff), 65504.0f);
}

TEST(TextureFormat, HalfFloatRoundsToNearestEven) {
  EXPECT_EQ(texel::floatToHalf(1.0f + std::ldexp(1.0f, -11)), 0x3c00);      // tie -> even (1.0)
  EXPECT_EQ(texel::floatToHalf(1.0f + 3 * std::ldexp(1.0f, -11)), 0x3c02);  // tie -> even (up)
  EXPECT_EQ(texel::floatToHalf(65519.0f), 0x7bff);
  EXPECT_EQ(texel::floatToHalf(65520.0f), 0x7c00);  // rounds to infinity
  EXPECT_EQ(texel::floatToHalf(-1e10f), 0xfc00);
  EXPECT_EQ(texel::floatToHalf(std::ldexp(1.0f, -25)), 0x0000);  // tie with 0 -> 0
  EXPECT_EQ(texel::floatToHalf(std::ldexp(3.0f, -26)), 0x0001);  // 0.75 units of 2^-24 -> 1
  EXPECT_EQ(texel::floatToHalf(std::ldexp(3.0f, -25)), 0x0002);  // 1.5 units -> 2 (even)
  EXPECT_EQ(texel::floatToHalf(-0.0f), 0x8000);
}

TEST(TextureFormat, SrgbTableIsTheExactEotf) {
  EXPECT_EQ(texel::kSrgbToLinear[0], 0.0f);
  EXPECT_EQ(texel::kSrgbToLinear[255], 1.0f);
  for (int c = 0; c < 256; ++c) {
    const double v = c / 255.0;
    const double exact = v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
    EXPECT_NEAR(texel::kSrgbToLinear[c], exact, 1e-7 * exact + 1e-12) << c;
    if (c > 0) {
      EXPECT_GT(texel::kSrgbToLinear[c], texel::kSrgbToLinear[c - 1]);
    }
  }
  EXPECT_NEAR(texel::kSrgbToLinear[188], 0.5029, 1e-4);
}

TEST(TextureFormat, SrgbRoundTrips) {
  for (int c = 0; c < 256; ++c) EXPECT_EQ(texel::linearToSrgb8(texel::kSrgbToLinear[c]), c);
  EXPECT_EQ(texel::linearToSrgb8(0.5f), 188);  // 255 * OETF(0.5) = 187.5 + 0.02
  EXPECT_EQ(texel::linearToSrgb8(-1.0f), 0);
  EXPECT_EQ(texel::linearToSrgb8(2.0f), 255);
  EXPECT_EQ(texel::linearToSrgb8(std::nanf("")), 0);
  // Encoding picks the code nearest to 255 * OETF(x), checked against double arithmetic.
  for (int i = 0; i <= 1000; ++i) {
    const float x = float(i) / 1000.0f;
    const double e = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(double(x), 1.0 / 2.4) - 0.055;
    EXPECT_NEAR(double(texel::linearToSrgb8(x)), e * 255.0, 0.5 + 1e-6) << x;
  }
}

TEST(TextureFormat, DecodeAndEncodeEveryFormat) {
  struct Case {
    TextureFormat format;
    Vec4f in, out;
  };
  const Case cases[] = {
      {TextureFormat::R8_UNorm, {0.5f, 0.7f, 0.1f, 0.2f}, {128 / 255.0f, 0, 0, 1}},
      {TextureFormat::RG8_UNorm, {1.5f, -1.0f, 0, 0}, {1, 0, 0, 1}},
      {TextureFormat::RGBA8_UNorm,
       {0.1f, 0.2f, 0.3f, 0.4f},
       {26 / 255.0f, 51 / 255.0f, 77 / 255.0f, 102 / 255.0f}},
      {TextureFormat::SRGB8_A8, {0.5f, 0.0f, 1.0f, 0.5f}, {texel::kSrgbToLinear[188], 0, 1, 128 / 255.0f}},
      {TextureFormat::R16_Float,
       {0.333f, 9, 9, 9},
       {texel::halfToFloat(texel::floatToHalf(0.333f)), 0, 0, 1}},
      {TextureFormat::RGBA16_Float, {1, -2, 65504, 0.5f}, {1, -2, 65504, 0.5f}},
      {TextureFormat::R32_Float, {0.1f, 9, 9, 9}, {0.1f, 0, 0, 1}},
      {TextureFormat::RGBA32_Float, {0.1f, -1e30f, 3, 4}, {0.1f, -1e30f, 3, 4}},
      {TextureFormat::D16_UNorm, {0.5f, 0, 0, 0}, {32768 / 65535.0f, 0, 0, 1}},
      {TextureFormat::D24_UNorm, {0.25f, 0, 0, 0}, {4194304 / 16777215.0f, 0, 0, 1}},
      {TextureFormat::D32_Float, {0.3f, 0, 0, 0}, {0.3f, 0, 0, 1}},
  };
  for (const Case& c : cases) {
    uint8_t bytes[16] = {};
    texel::encode(c.format, c.in, bytes);
    const Vec4f v = texel::decode(c.format, bytes);
    for (int i = 0; i < 4; ++i)
      EXPECT_EQ(bitsOf(v[i]), bitsOf(c.out[i])) << toString(c.format) << " channel " << i;
  }
  // D24 ignores the top byte.
  const uint32_t word = 0xff000000u | 16777215u;
  EXPECT_EQ(texel::decode(TextureFormat::D24_UNorm, reinterpret_cast<const uint8_t*>(&word)).x, 1.0f);
  EXPECT_EQ(textureFormatInfo(TextureFormat::RGBA16_Float).bytesPerTexel, 8);
  expectError([] { textureFormatInfo(TextureFormat(99)); }, ErrorCode::InvalidArgument, "format");
}

TEST(TextureLimits, TooLargeIsRefusedBeforeAllocation) {
  expectError([] { Texture::make2D(TextureFormat::R8_UNorm, 16385, 4); }, ErrorCode::LimitExceeded,
              "width 16385");
  expectError([] { Texture::make2D(TextureFormat::R8_UNorm, 4, 20000); }, ErrorCode::LimitExceeded,
              "height 20000");
  expectError([] { Texture::make1D(TextureFormat::R8_UNorm, 16385); }, ErrorCode::LimitExceeded, "width");
  expectError([] { Texture::make3D(TextureFormat::R8_UNorm, 4, 4, 2049); }, ErrorCode::LimitExceeded,
              "depth 2049");
  expectError([] { Texture::makeCube(TextureFormat::R8_UNorm, 16385); }, ErrorCode::LimitExceeded, "width");
  expectError([] { Texture::make2DArray(TextureFormat::R8_UNorm, 4, 4, 2049); }, ErrorCode::LimitExceeded,
              "layers 2049");
  // 16384^2 RGBA32F is 4 GiB: refused from the arithmetic alone (allocating it would fail the test run).
  expectError([] { Texture::make2D(TextureFormat::RGBA32_Float, 16384, 16384); }, ErrorCode::LimitExceeded,
              "total size");
  expectError(
      [] {
        Texture::requiredBytes({TextureType::Tex3D, TextureFormat::RGBA32_Float, 2048, 2048, 2048});
      },
      ErrorCode::LimitExceeded, "total size");
  expectError([] { Texture::make2DArray(TextureFormat::RGBA8_UNorm, 16384, 16384, 2048); },
              ErrorCode::LimitExceeded, "total size");
  // Exactly at the limit is fine (16384 x 16384 R8 with its chain is ~358 MB: only computed here).
  EXPECT_EQ(Texture::requiredBytes({TextureType::Tex2D, TextureFormat::R8_UNorm, 16384, 1, 1, 1, 0}), 32767);
}

TEST(TextureLimits, BadArgumentsNameTheField) {
  expectError([] { Texture::make2D(TextureFormat::R8_UNorm, 0, 4); }, ErrorCode::InvalidArgument, "width 0");
  expectError([] { Texture::make2D(TextureFormat::R8_UNorm, 4, -1); }, ErrorCode::InvalidArgument,
              "height -1");
  expectError(
      [] {
        Texture({TextureType::Tex2D, TextureFormat::R8_UNorm, 4, 4, 2});
      },
      ErrorCode::InvalidArgument, "depth 2");
  expectError(
      [] {
        Texture({TextureType::Tex1D, TextureFormat::R8_UNorm, 4, 2});
      },
      ErrorCode::InvalidArgument, "height 2");
  expectError(
      [] {
        Texture({TextureType::Cube, TextureFormat::R8_UNorm, 4, 8});
      },
      ErrorCode::InvalidArgument, "square");
  expectError([] { Texture::make2D(TextureFormat::R8_UNorm, 4, 4, 4); }, ErrorCode::InvalidArgument,
              "levels 4");
  expectError([] { Texture::make2D(TextureFormat::R8_UNorm, 4, 4, -1); }, ErrorCode::InvalidArgument,
              "levels");
  expectError([] { Texture::make3D(TextureFormat::D32_Float, 4, 4, 4); }, ErrorCode::InvalidArgument,
              "format");
  expectError(
      [] {
        Texture({TextureType(9), TextureFormat::R8_UNorm, 4, 4});
      },
      ErrorCode::InvalidArgument, "type");
  expectError(
      [] {
        Texture({TextureType::Tex2D, TextureFormat(42), 4, 4});
      },
      ErrorCode::InvalidArgument, "format");
}

TEST(TextureObject, SizesLevelsAndUploads) {
  Texture t = Texture::make2D(TextureFormat::RGBA8_UNorm, 5, 3, 0);
  ASSERT_EQ(t.levels(), 3);  // 5x3, 2x1, 1x1
  EXPECT_EQ(t.width(1), 2);
  EXPECT_EQ(t.height(1), 1);
  EXPECT_EQ(t.width(2), 1);
  EXPECT_EQ(Texture::fullMipCount(1024, 1024), 11);
  EXPECT_EQ(Texture::fullMipCount(1, 1), 1);
  EXPECT_EQ(Texture::fullMipCount(3, 17, 1), 5);
  EXPECT_EQ(t.sizeBytes(), size_t(4 * (15 + 2 + 1)));
  std::vector<uint8_t> level1 = {1, 2, 3, 4, 5, 6, 7, 8};
  t.upload(1, level1.data(), level1.size());
  EXPECT_EQ(t.levelData(1)[5], 6);
  EXPECT_EQ(t.texel(1, 1, 0).x, 5 / 255.0f);
  expectError([&] { t.upload(1, level1.data(), 7); }, ErrorCode::Mismatch, "8 bytes");
  expectError([&] { t.upload(3, level1.data(), 8); }, ErrorCode::OutOfRange, "level 3");
  expectError([&] { (void)t.texel(0, 5, 0); }, ErrorCode::OutOfRange, "texel (5, 0, 0)");

  Texture cube = Texture::makeCube(TextureFormat::R8_UNorm, 2);
  EXPECT_EQ(cube.layers(), 6);
  const uint8_t face[4] = {9, 9, 9, 9};
  cube.upload(0, int(CubeFace::NegativeY), face, 4);
  EXPECT_EQ(cube.levelData(0)[3 * 4], 9);
  EXPECT_EQ(cube.levelData(0)[2 * 4], 0);
  expectError([&] { cube.upload(0, 6, face, 4); }, ErrorCode::OutOfRange, "layer 6");

  Texture volume = Texture::make3D(TextureFormat::R8_UNorm, 2, 2, 4, 0);
  EXPECT_EQ(volume.levels(), 3);
  EXPECT_EQ(volume.depth(1), 2);
  volume.upload(0, 3, face, 4);  // slice z = 3
  EXPECT_EQ(volume.texel(0, 1, 1, 3).x, 9 / 255.0f);
}

std::vector<uint8_t> bytesOfLevel(const Texture& t, int level) {
  const auto s = t.levelData(level);
  return {s.begin(), s.end()};
}

TEST(TextureMipmap, PowerOfTwoBoxRoundsToNearest) {
  Texture t = Texture::make2D(TextureFormat::R8_UNorm, 4, 4, 0);
  const uint8_t l0[16] = {0,   1,   10,  20,  //
                          2,   4,   30,  41,  //
                          100, 100, 255, 255, 101, 100, 254, 255};
  t.upload(0, l0, 16);
  t.generateMipmaps();
  // (0 + 1 + 2 + 4) / 4 = 1.75 -> 2; (10 + 20 + 30 + 41) / 4 = 25.25 -> 25; 401 / 4 = 100.25 -> 100;
  // 1019 -> 254.75 -> 255.
  EXPECT_EQ(bytesOfLevel(t, 1), (std::vector<uint8_t>{2, 25, 100, 255}));
  EXPECT_EQ(bytesOfLevel(t, 2), (std::vector<uint8_t>{96}));  // (2 + 25 + 100 + 255 + 2) / 4 = 95.5 -> 96

  Texture w3 = Texture::make2D(TextureFormat::R8_UNorm, 4, 4, 0);
  w3.upload(0, l0, 16);
  w3.generateMipmaps(MipmapFilter::TruncatingBox8);  // WORKLOADS.md W3: (a + b + c + d) >> 2
  EXPECT_EQ(bytesOfLevel(w3, 1), (std::vector<uint8_t>{1, 25, 100, 254}));
  EXPECT_EQ(bytesOfLevel(w3, 2), (std::vector<uint8_t>{95}));
  Texture f = Texture::make2D(TextureFormat::R32_Float, 2, 2, 0);
  expectError([&] { f.generateMipmaps(MipmapFilter::TruncatingBox8); }, ErrorCode::InvalidArgument, "8-bit");
}

TEST(TextureMipmap, NonPowerOfTwoUsesTheTexelsThatExist) {
  // 5x3 -> 2x1 -> 1x1. Level 1 texel (x, 0) averages (2x..2x+1, 0..1): column 4 and row 2 are dropped.
  Texture t = Texture::make2D(TextureFormat::R32_Float, 5, 3, 0);
  const float l0[15] = {1,   2,   3,   4,   100,  //
                        5,   6,   7,   8,   100,  //
                        100, 100, 100, 100, 100};
  t.upload(0, l0, sizeof l0);
  t.generateMipmaps();
  EXPECT_EQ(t.texel(1, 0, 0).x, (1 + 2 + 5 + 6) / 4.0f);
  EXPECT_EQ(t.texel(1, 1, 0).x, (3 + 4 + 7 + 8) / 4.0f);
  // 2x1 -> 1x1: height 1 contributes one row, so two texels.
  EXPECT_EQ(t.texel(2, 0, 0).x, (3.5f + 5.5f) / 2.0f);

  // 1D 3 -> 1, and 3D 2x2x2 -> 1 (eight texels).
  Texture line = Texture::make1D(TextureFormat::RGBA8_UNorm, 3, 0);
  const uint8_t row[12] = {10, 0, 0, 255, 21, 0, 0, 255, 200, 0, 0, 255};
  line.upload(0, row, 12);
  line.generateMipmaps();
  EXPECT_EQ(bytesOfLevel(line, 1), (std::vector<uint8_t>{16, 0, 0, 255}));  // 15.5 -> 16
  Texture volume = Texture::make3D(TextureFormat::R8_UNorm, 2, 2, 2, 0);
  const uint8_t v[8] = {0, 1, 2, 3, 4, 5, 6, 8};
  volume.upload(0, v, 8);
  volume.generateMipmaps();
  EXPECT_EQ(bytesOfLevel(volume, 1), (std::vector<uint8_t>{4}));  // 29 / 8 = 3.625 -> 4
}

TEST(TextureMipmap, SrgbAveragesInLinear) {
  Texture t = Texture::make2D(TextureFormat::SRGB8_A8, 2, 1, 0);
  const uint8_t l0[8] = {0, 0, 255, 0, 255, 255, 255, 255};
  t.upload(0, l0, 8);
  t.generateMipmaps();
  // Linear mean 0.5 re-encodes to 188 (a naive byte average would give 128); alpha is linear: 128.
  EXPECT_EQ(bytesOfLevel(t, 1), (std::vector<uint8_t>{188, 188, 255, 128}));
  // An array keeps its layers apart; a cube its faces.
  Texture array = Texture::make2DArray(TextureFormat::R8_UNorm, 2, 2, 2, 0);
  const uint8_t layers[8] = {4, 4, 4, 4, 8, 8, 8, 8};
  array.upload(0, layers, 8);
  array.generateMipmaps();
  EXPECT_EQ(bytesOfLevel(array, 1), (std::vector<uint8_t>{4, 8}));
}

}  // namespace
}  // namespace tessera
