// BC1/BC2/BC3 block decoding and CompressedImage.
//
// Provenance of the reference data:
//  - "spec" expectations are computed here, in double precision, from the formulas of the Khronos Data
//    Format Specification 1.3, section 19 (S3TC), and rounded to nearest (the rule compressed.hpp
//    states); a few are also written out by hand.
//  - kSquishBc1 / kSquishBc3 are the outputs of libsquish 1.15 (Debian package libsquish-dev,
//    squish::Decompress with kDxt1 / kDxt5) for the blocks kBlockBc1 / kBlockBc3, pasted here so the
//    test needs no libsquish. libsquish truncates the interpolated values ((2a + b) / 3 in integers),
//    so the test checks that it equals the truncated spec formula, and that our decode is within 1 of
//    it, equal on the endpoints. (The same comparison over 600,000 random blocks, outside the tree:
//    33.1M channels equal, 5.3M off by one, none further.)
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/core/error.hpp>
#include <tessera/texture/compressed.hpp>
#include <tessera/texture/texture.hpp>

namespace tessera {
namespace {

struct Rgb {
  int r, g, b;
};
Rgb expand(uint16_t c) {
  const int r = c >> 11, g = (c >> 5) & 63, b = c & 31;
  return {(r << 3) | (r >> 2), (g << 2) | (g >> 4), (b << 3) | (b >> 2)};
}

// Exact value of the spec's weighted mean, rounded to nearest (no ties occur for /3, /5, /7).
int roundedMean(int a, int wa, int b, int wb) {
  return static_cast<int>(
      std::floor((static_cast<double>(wa) * a + static_cast<double>(wb) * b) / (wa + wb) + 0.5));
}
int truncatedMean(int a, int wa, int b, int wb) { return (wa * a + wb * b) / (wa + wb); }

std::vector<uint8_t> bc1Block(uint16_t c0, uint16_t c1, uint32_t indices) {
  return {static_cast<uint8_t>(c0),
          static_cast<uint8_t>(c0 >> 8),
          static_cast<uint8_t>(c1),
          static_cast<uint8_t>(c1 >> 8),
          static_cast<uint8_t>(indices),
          static_cast<uint8_t>(indices >> 8),
          static_cast<uint8_t>(indices >> 16),
          static_cast<uint8_t>(indices >> 24)};
}

// Texel i gets colour index i % 4: 0b11100100 repeated.
constexpr uint32_t kIndicesRamp = 0xE4E4E4E4u;

TEST(BcDecode, Bc1FourColourModeHandValues) {
  // colour0 = pure red 0xF800 > colour1 = pure blue 0x001F.
  const auto block = bc1Block(0xF800, 0x001F, kIndicesRamp);
  uint8_t out[64];
  decodeBcBlock(BcFormat::Bc1, block.data(), out);
  const uint8_t expected[4][4] = {{255, 0, 0, 255}, {0, 0, 255, 255}, {170, 0, 85, 255}, {85, 0, 170, 255}};
  for (int i = 0; i < 16; ++i) {
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(out[4 * i + c], expected[i % 4][c]) << "texel " << i << " channel " << c;
  }
}

TEST(BcDecode, Bc1ThirdsRoundToNearest) {
  // colour0 red5 = 1 (8 after widening), colour1 = 0: (2*8 + 0) / 3 = 5.33 -> 5, (8 + 0) / 3 = 2.67 -> 3
  // (a truncating decoder gives 2).
  const auto block = bc1Block(0x0800, 0x0000, kIndicesRamp);
  EXPECT_EQ(decodeBcTexel(BcFormat::Bc1, block.data(), 0)[0], 8);
  EXPECT_EQ(decodeBcTexel(BcFormat::Bc1, block.data(), 2)[0], 5);
  EXPECT_EQ(decodeBcTexel(BcFormat::Bc1, block.data(), 3)[0], 3);
  EXPECT_EQ(decodeBcTexel(BcFormat::Bc1, block.data(), 3)[3], 255);
}

TEST(BcDecode, Bc1ThreeColourModeHasTransparentBlack) {
  // colour0 = blue 0x001F <= colour1 = red 0xF800: c2 = (c0 + c1) / 2 = 127.5 -> 128 (halves round up),
  // index 3 = (0, 0, 0, 0).
  const auto block = bc1Block(0x001F, 0xF800, kIndicesRamp);
  uint8_t out[64];
  decodeBcBlock(BcFormat::Bc1, block.data(), out);
  const uint8_t expected[4][4] = {{0, 0, 255, 255}, {255, 0, 0, 255}, {128, 0, 128, 255}, {0, 0, 0, 0}};
  for (int i = 0; i < 16; ++i) {
    for (int c = 0; c < 4; ++c) EXPECT_EQ(out[4 * i + c], expected[i % 4][c]) << "texel " << i;
  }
  // Equal endpoints also select the three-colour mode (colour0 <= colour1).
  const auto equal = bc1Block(0x1234, 0x1234, 0xFFFFFFFFu);
  EXPECT_EQ(decodeBcTexel(BcFormat::Bc1, equal.data(), 7), (Rgba8{0, 0, 0, 0}));
}

TEST(BcDecode, Bc2AndBc3ColourBlocksAlwaysUseFourColours) {
  // The same colour block with colour0 <= colour1 inside BC2/BC3: index 3 is (c0 + 2 c1) / 3, opaque in
  // BC2 when its alpha nibble is 15.
  const auto colour = bc1Block(0x001F, 0xF800, 0xFFFFFFFFu);
  std::vector<uint8_t> bc2(8, 0xFF);
  bc2.insert(bc2.end(), colour.begin(), colour.end());
  EXPECT_EQ(decodeBcTexel(BcFormat::Bc2, bc2.data(), 0), (Rgba8{170, 0, 85, 255}));
  std::vector<uint8_t> bc3 = {255, 255, 0, 0, 0, 0, 0, 0};  // alpha0 = alpha1 = 255, all indices 0
  bc3.insert(bc3.end(), colour.begin(), colour.end());
  EXPECT_EQ(decodeBcTexel(BcFormat::Bc3, bc3.data(), 15), (Rgba8{170, 0, 85, 255}));
}

TEST(BcDecode, Bc2ExplicitAlpha) {
  // Texel i has alpha nibble i: 0x..3210 little-endian, so a8 = 17 i.
  std::vector<uint8_t> block = {0x10, 0x32, 0x54, 0x76, 0x98, 0xBA, 0xDC, 0xFE};
  const auto colour = bc1Block(0xFFFF, 0x0000, 0);
  block.insert(block.end(), colour.begin(), colour.end());
  uint8_t out[64];
  decodeBcBlock(BcFormat::Bc2, block.data(), out);
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(out[4 * i + 3], 17 * i);
    EXPECT_EQ(out[4 * i], 255);
  }
}

std::vector<uint8_t> bc3Block(uint8_t a0, uint8_t a1, const int indices[16]) {
  uint64_t bits = 0;
  for (int i = 0; i < 16; ++i) bits |= static_cast<uint64_t>(indices[i]) << (3 * i);
  std::vector<uint8_t> block = {a0, a1};
  for (int k = 0; k < 6; ++k) block.push_back(static_cast<uint8_t>(bits >> (8 * k)));
  const auto colour = bc1Block(0x0000, 0xFFFF, 0);
  block.insert(block.end(), colour.begin(), colour.end());
  return block;
}

TEST(BcDecode, Bc3EightValueAlpha) {
  const int indices[16] = {0, 1, 2, 3, 4, 5, 6, 7, 7, 6, 5, 4, 3, 2, 1, 0};
  const auto block = bc3Block(255, 0, indices);
  // By hand: 255, 0, then (k a1 + (7 - k) a0) / 7 = 218.57, 182.14, 145.71, 109.29, 72.86, 36.43.
  const int expected[8] = {255, 0, 219, 182, 146, 109, 73, 36};
  uint8_t out[64];
  decodeBcBlock(BcFormat::Bc3, block.data(), out);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(out[4 * i + 3], expected[indices[i]]) << "texel " << i;
  // And from the formula for other endpoints.
  const auto other = bc3Block(200, 13, indices);
  for (int i = 0; i < 16; ++i) {
    const int k = indices[i];
    const int want = k == 0 ? 200 : k == 1 ? 13 : roundedMean(200, 8 - k, 13, k - 1);
    EXPECT_EQ(decodeBcTexel(BcFormat::Bc3, other.data(), i)[3], want) << "index " << k;
  }
}

TEST(BcDecode, Bc3SixValueAlpha) {
  const int indices[16] = {0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7};
  const auto block = bc3Block(0, 255, indices);
  // alpha0 <= alpha1: 0, 255, 51, 102, 153, 204, then 0 and 255.
  const int expected[8] = {0, 255, 51, 102, 153, 204, 0, 255};
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(decodeBcTexel(BcFormat::Bc3, block.data(), i)[3], expected[indices[i]]);
  }
  const auto other = bc3Block(17, 100, indices);
  for (int i = 0; i < 16; ++i) {
    const int k = indices[i];
    const int want = k == 0   ? 17
                     : k == 1 ? 100
                     : k == 6 ? 0
                     : k == 7 ? 255
                              : roundedMean(17, 6 - k, 100, k - 1);
    EXPECT_EQ(decodeBcTexel(BcFormat::Bc3, other.data(), i)[3], want) << "index " << k;
  }
  // Equal endpoints are the six-value mode too.
  const auto equal = bc3Block(90, 90, indices);
  EXPECT_EQ(decodeBcTexel(BcFormat::Bc3, equal.data(), 6)[3], 0);
  EXPECT_EQ(decodeBcTexel(BcFormat::Bc3, equal.data(), 3)[3], 90);
}

// ---- against libsquish 1.15 ------------------------------------------------------------------------------

constexpr uint8_t kBlockBc1[8] = {0x3c, 0xa5, 0x81, 0x2b, 0xe4, 0x1b, 0x93, 0x6c};
constexpr uint8_t kBlockBc3[16] = {0xd7, 0x2a, 0x88, 0xc6, 0xfa, 0x05, 0x31, 0x9e,
                                   0x3c, 0xa5, 0x81, 0x2b, 0xe4, 0x1b, 0x93, 0x6c};
constexpr uint8_t kSquishBc1[64] = {
    165, 166, 231, 255, 41,  113, 8,   255, 123, 148, 156, 255, 82,  130, 82,  255,  //
    82,  130, 82,  255, 123, 148, 156, 255, 41,  113, 8,   255, 165, 166, 231, 255,  //
    82,  130, 82,  255, 165, 166, 231, 255, 41,  113, 8,   255, 123, 148, 156, 255,  //
    165, 166, 231, 255, 82,  130, 82,  255, 123, 148, 156, 255, 41,  113, 8,   255};
constexpr uint8_t kSquishBc3[64] = {
    165, 166, 231, 215, 41,  113, 8,   42,  123, 148, 156, 190, 82,  130, 82,  165,  //
    82,  130, 82,  140, 123, 148, 156, 116, 41,  113, 8,   91,  165, 166, 231, 66,   //
    82,  130, 82,  116, 165, 166, 231, 215, 41,  113, 8,   140, 123, 148, 156, 215,  //
    165, 166, 231, 165, 82,  130, 82,  140, 123, 148, 156, 66,  41,  113, 8,   140};

void checkAgainstSquish(BcFormat format, const uint8_t* block, const uint8_t* squish) {
  const uint8_t* colour = format == BcFormat::Bc1 ? block : block + 8;
  const uint16_t c0 = static_cast<uint16_t>(colour[0] | colour[1] << 8);
  const uint16_t c1 = static_cast<uint16_t>(colour[2] | colour[3] << 8);
  ASSERT_GT(c0, c1);  // four-colour blocks
  const Rgb e0 = expand(c0), e1 = expand(c1);
  const int a0 = block[0], a1 = block[1];
  const uint32_t indices =
      colour[4] | colour[5] << 8 | colour[6] << 16 | static_cast<uint32_t>(colour[7]) << 24;
  uint64_t alphaBits = 0;
  for (int k = 0; k < 6; ++k) alphaBits |= static_cast<uint64_t>(block[2 + k]) << (8 * k);
  uint8_t out[64];
  decodeBcBlock(format, block, out);
  for (int i = 0; i < 16; ++i) {
    const int index = static_cast<int>(indices >> (2 * i)) & 3;
    const int ends[2][3] = {{e0.r, e0.g, e0.b}, {e1.r, e1.g, e1.b}};
    for (int c = 0; c < 3; ++c) {
      int spec, truncated;
      if (index < 2) {
        spec = truncated = ends[index][c];
      } else {
        const int w0 = index == 2 ? 2 : 1;
        spec = roundedMean(ends[0][c], w0, ends[1][c], 3 - w0);
        truncated = truncatedMean(ends[0][c], w0, ends[1][c], 3 - w0);
      }
      EXPECT_EQ(squish[4 * i + c], truncated) << "squish is the truncated formula, texel " << i;
      EXPECT_EQ(out[4 * i + c], spec) << "texel " << i << " channel " << c;
      EXPECT_LE(std::abs(out[4 * i + c] - squish[4 * i + c]), index < 2 ? 0 : 1);
    }
    if (format == BcFormat::Bc3) {
      ASSERT_GT(a0, a1);
      const int k = static_cast<int>(alphaBits >> (3 * i)) & 7;
      const int spec = k == 0 ? a0 : k == 1 ? a1 : roundedMean(a0, 8 - k, a1, k - 1);
      const int truncated = k == 0 ? a0 : k == 1 ? a1 : truncatedMean(a0, 8 - k, a1, k - 1);
      EXPECT_EQ(squish[4 * i + 3], truncated);
      EXPECT_EQ(out[4 * i + 3], spec) << "texel " << i << " alpha index " << k;
    } else {
      EXPECT_EQ(out[4 * i + 3], 255);
    }
  }
}

TEST(BcDecode, AgreesWithLibsquishUpToItsTruncation) {
  checkAgainstSquish(BcFormat::Bc1, kBlockBc1, kSquishBc1);
  checkAgainstSquish(BcFormat::Bc3, kBlockBc3, kSquishBc3);
  // This block does separate the two rules: (2 * 165 + 41) / 3 = 123.67 is 124 here, 123 in libsquish.
  EXPECT_EQ(decodeBcTexel(BcFormat::Bc1, kBlockBc1, 2)[0], 124);
}

TEST(BcDecode, TexelMatchesBlockForEveryIndex) {
  uint32_t state = 12345;
  for (int trial = 0; trial < 3000; ++trial) {
    uint8_t block[16];
    for (uint8_t& b : block) {
      state = state * 1664525u + 1013904223u;
      b = static_cast<uint8_t>(state >> 24);
    }
    for (BcFormat format : {BcFormat::Bc1, BcFormat::Bc2, BcFormat::Bc3}) {
      uint8_t out[64];
      decodeBcBlock(format, block, out);
      for (int i = 0; i < 16; ++i) {
        const Rgba8 t = decodeBcTexel(format, block, i);
        for (int c = 0; c < 4; ++c) ASSERT_EQ(t[c], out[4 * i + c]);
      }
    }
  }
}

// ---- CompressedImage ---------------------------------------------------------------------------------

TEST(CompressedImage, SizesAndRatios) {
  EXPECT_EQ(bcBlockBytes(BcFormat::Bc1), 8);
  EXPECT_EQ(bcBlockBytes(BcFormat::Bc3), 16);
  EXPECT_EQ(bcRatioVsRgba8(BcFormat::Bc1), 8.0);
  EXPECT_EQ(bcRatioVsRgb8(BcFormat::Bc1), 6.0);
  EXPECT_EQ(bcRatioVsRgba8(BcFormat::Bc2), 4.0);
  EXPECT_EQ(bcRatioVsRgba8(BcFormat::Bc3), 4.0);
  EXPECT_EQ(CompressedImage::maxLevels(1, 1), 1);
  EXPECT_EQ(CompressedImage::maxLevels(256, 17), 9);
  EXPECT_EQ(CompressedImage::maxLevels(5, 3), 3);
  EXPECT_EQ(CompressedImage::levelBytes(BcFormat::Bc1, 5, 3), 2u * 1u * 8u);
  // 8x8 BC1 with 4 levels: 8x8 (4 blocks), 4x4 (1), 2x2 (1), 1x1 (1).
  EXPECT_EQ(CompressedImage::totalBytes(BcFormat::Bc1, 8, 8, 4), 7u * 8u);

  const CompressedImage bc1(BcFormat::Bc1, 64, 32, 1, std::vector<uint8_t>(16 * 8 * 8));
  EXPECT_EQ(bc1.storedBytes(), 1024u);
  EXPECT_EQ(bc1.rgba8Bytes(), 64u * 32u * 4u);
  EXPECT_EQ(bc1.storageRatioVsRgba8(), 8.0);
  const CompressedImage bc3(BcFormat::Bc3, 64, 32, 1, std::vector<uint8_t>(16 * 8 * 16));
  EXPECT_EQ(bc3.storageRatioVsRgba8(), 4.0);
  // With the small padded levels of a full chain the ratio drops below nominal.
  const CompressedImage chain(BcFormat::Bc1, 64, 64, 7,
                              std::vector<uint8_t>(CompressedImage::totalBytes(BcFormat::Bc1, 64, 64, 7)));
  EXPECT_LT(chain.storageRatioVsRgba8(), 8.0);
  EXPECT_GT(chain.storageRatioVsRgba8(), 7.0);
}

TEST(CompressedImage, RejectsBadArguments) {
  EXPECT_THROW(CompressedImage(BcFormat::Bc1, 0, 4, 1, {}), Error);
  EXPECT_THROW(CompressedImage(BcFormat::Bc1, 4, 4, 4, std::vector<uint8_t>(32)), Error);  // 4x4 has 3 levels
  EXPECT_THROW(CompressedImage(BcFormat::Bc1, 4, 4, 1, std::vector<uint8_t>(7)), Error);
  EXPECT_THROW(CompressedImage(BcFormat::Bc1, 40000, 4, 1, {}), Error);
  try {
    CompressedImage(BcFormat::Bc3, 4, 4, 1, std::vector<uint8_t>(8));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Mismatch);
  }
}

TEST(CompressedImage, TexelDecodesOnDemandAcrossBlocksAndLevels) {
  // 6x5 BC1, 3 levels: level 0 is 2x2 blocks, level 1 (3x2) and level 2 (1x1) one block each.
  // Each block is a solid colour chosen by its position: colour0 = id, indices all 0.
  const int levels = 3;
  std::vector<uint8_t> data;
  std::vector<uint16_t> ids;
  for (int l = 0; l < levels; ++l) {
    const int w = std::max(1, 6 >> l), h = std::max(1, 5 >> l);
    for (int by = 0; by < (h + 3) / 4; ++by) {
      for (int bx = 0; bx < (w + 3) / 4; ++bx) {
        const uint16_t id = static_cast<uint16_t>(0x0841 * (1 + ids.size()));  // grey-ish, distinct
        ids.push_back(id);
        const auto b = bc1Block(id, 0, 0);
        data.insert(data.end(), b.begin(), b.end());
      }
    }
  }
  const CompressedImage image(BcFormat::Bc1, 6, 5, levels, data);
  EXPECT_EQ(image.width(1), 3);
  EXPECT_EQ(image.height(1), 2);
  EXPECT_EQ(image.width(2), 1);
  const auto colourOf = [](uint16_t id) {
    const Rgb e = expand(id);
    return Rgba8{static_cast<uint8_t>(e.r), static_cast<uint8_t>(e.g), static_cast<uint8_t>(e.b), 255};
  };
  EXPECT_EQ(image.texel(0, 0, 0), colourOf(ids[0]));
  EXPECT_EQ(image.texel(5, 0, 0), colourOf(ids[1]));
  EXPECT_EQ(image.texel(3, 4, 0), colourOf(ids[2]));
  EXPECT_EQ(image.texel(5, 4, 0), colourOf(ids[3]));
  EXPECT_EQ(image.texel(2, 1, 1), colourOf(ids[4]));
  EXPECT_EQ(image.texel(0, 0, 2), colourOf(ids[5]));
  EXPECT_THROW(image.texel(6, 0, 0), Error);
  EXPECT_THROW(image.texel(0, 2, 1), Error);
  EXPECT_THROW(image.texel(0, 0, 3), Error);

  const Image8 decoded = image.decodeLevel(0);
  ASSERT_EQ(decoded.width, 6);
  ASSERT_EQ(decoded.height, 5);
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 6; ++x) {
      const Rgba8 t = image.texel(x, y, 0);
      for (int c = 0; c < 4; ++c) ASSERT_EQ(decoded.at(x, y)[c], t[c]);
    }
  }
  EXPECT_EQ(image.decodeAll().size(), 3u);

  // The bridge to the texture module: every level decoded into an RGBA8 Texture.
  const Texture texture = toTexture(image);
  EXPECT_EQ(texture.format(), TextureFormat::RGBA8_UNorm);
  ASSERT_EQ(texture.levels(), 3);
  for (int l = 0; l < 3; ++l) {
    for (int y = 0; y < image.height(l); ++y) {
      for (int x = 0; x < image.width(l); ++x) {
        const Rgba8 t = image.texel(x, y, l);
        const Vec4f v = texture.texel(l, x, y);
        for (int c = 0; c < 4; ++c) ASSERT_EQ(v[c], static_cast<float>(t[c]) / 255.0f);
      }
    }
  }
  const CompressedImage srgb(BcFormat::Bc3, 4, 4, 1, std::vector<uint8_t>(16), true);
  EXPECT_EQ(toTexture(srgb).format(), TextureFormat::SRGB8_A8);
}

}  // namespace
}  // namespace tessera
