// Textures stored block-compressed (BC1/BC2/BC3 TextureFormats): sampling decodes only the texels it reads
// and must give exactly what sampling the same levels decompressed to RGBA8 (SRGB8_A8) gives, for every
// filter, address mode and lane width; storage is 1/8 (BC1) or 1/4 (BC2/BC3) of RGBA8; mipmaps must be
// supplied.
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/core/error.hpp>
#include <tessera/texture/compressed.hpp>
#include <tessera/texture/sample.hpp>
#include <tessera/texture/sampler.hpp>
#include <tessera/texture/texture.hpp>

namespace tessera {
namespace {

// Random blocks (all BC1 modes and BC3 alpha modes occur), full mip chain unless `levels` is given.
CompressedImage randomImage(BcFormat format, int w, int h, bool srgb, uint32_t seed, int levels = 0) {
  if (levels == 0) levels = CompressedImage::maxLevels(w, h);
  std::mt19937 rng(seed);
  std::vector<uint8_t> blocks(CompressedImage::totalBytes(format, w, h, levels));
  for (uint8_t& b : blocks) b = uint8_t(rng() >> 24);
  return CompressedImage(format, w, h, levels, std::move(blocks), srgb);
}

bool sameBits(const Vec4f& a, const Vec4f& b) { return std::memcmp(&a, &b, sizeof(Vec4f)) == 0; }

::testing::AssertionResult sameBits(const Vec4f& a, const Vec4f& b, const char* what, int i) {
  if (sameBits(a, b)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << what << " #" << i << ": (" << a.x << ", " << a.y << ", " << a.z << ", " << a.w << ") != (" << b.x
         << ", " << b.y << ", " << b.z << ", " << b.w << ")";
}

// Samples `bc` and `ref` with many coordinates, gradients and LODs under `smp`; all results bit-equal.
void expectSameSampling(const Texture& bc, const Texture& ref, const Sampler& smp, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coord(-1.5f, 2.5f), grad(-0.4f, 0.4f), lod(-1.0f, 5.0f);
  for (int i = 0; i < 400; ++i) {
    const Vec2f p(coord(rng), coord(rng));
    const Vec2f dx(grad(rng), grad(rng) * 0.2f), dy(grad(rng) * 0.1f, grad(rng));
    const float l = lod(rng);
    ASSERT_TRUE(sameBits(sampleLevel(bc, smp, p, l), sampleLevel(ref, smp, p, l), "sampleLevel", i));
    ASSERT_TRUE(sameBits(sampleGrad(bc, smp, p, dx, dy), sampleGrad(ref, smp, p, dx, dy), "sampleGrad", i));
  }
}

std::vector<Sampler> samplers() {
  Sampler aniso = Sampler::trilinear(AddressMode::Repeat, 8.0f);
  Sampler border = Sampler::trilinear(AddressMode::ClampToBorder);
  border.borderColor = Vec4f(0.25f, 0.5f, 0.75f, 1.0f);
  Sampler nearestMip = Sampler::nearest(AddressMode::MirroredRepeat);
  nearestMip.mipFilter = MipFilter::Nearest;
  return {Sampler::nearest(),
          Sampler::nearest(AddressMode::ClampToEdge),
          Sampler::bilinear(AddressMode::MirroredRepeat),
          Sampler::trilinear(),
          Sampler::trilinear(AddressMode::MirrorClampToEdge),
          border,
          nearestMip,
          aniso};
}

TEST(BcTexture, FormatsAndInfo) {
  const struct {
    TextureFormat format;
    BcFormat bc;
    bool srgb;
    int blockBytes;
  } cases[] = {{TextureFormat::BC1_UNorm, BcFormat::Bc1, false, 8},
               {TextureFormat::BC1_SRGB, BcFormat::Bc1, true, 8},
               {TextureFormat::BC2_UNorm, BcFormat::Bc2, false, 16},
               {TextureFormat::BC2_SRGB, BcFormat::Bc2, true, 16},
               {TextureFormat::BC3_UNorm, BcFormat::Bc3, false, 16},
               {TextureFormat::BC3_SRGB, BcFormat::Bc3, true, 16}};
  for (const auto& c : cases) {
    const TextureFormatInfo& info = textureFormatInfo(c.format);
    EXPECT_TRUE(info.compressed) << info.name;
    EXPECT_EQ(info.blockBytes, c.blockBytes) << info.name;
    EXPECT_EQ(info.srgb, c.srgb) << info.name;
    EXPECT_TRUE(isCompressedFormat(c.format));
    EXPECT_EQ(bcFormatOf(c.format), c.bc);
    EXPECT_EQ(textureFormatOf(c.bc, c.srgb), c.format);
  }
  EXPECT_FALSE(isCompressedFormat(TextureFormat::RGBA8_UNorm));
  EXPECT_FALSE(textureFormatInfo(TextureFormat::D32_Float).compressed);
  EXPECT_STREQ(toString(TextureFormat::BC3_SRGB), "BC3_SRGB");
}

TEST(BcTexture, SamplesExactlyAsDecompressedRgba8) {
  for (BcFormat format : {BcFormat::Bc1, BcFormat::Bc2, BcFormat::Bc3}) {
    for (bool srgb : {false, true}) {
      // 12x10: padding blocks on level 0 and a 6x5, 3x2, 1x1 chain below it.
      const CompressedImage image = randomImage(format, 12, 10, srgb, 7u + uint32_t(format) * 2u + srgb);
      const Texture bc = Texture::fromCompressed(image);
      const Texture ref = toTexture(image);
      ASSERT_TRUE(bc.compressed());
      EXPECT_EQ(bc.format(), textureFormatOf(format, srgb));
      EXPECT_EQ(ref.format(), srgb ? TextureFormat::SRGB8_A8 : TextureFormat::RGBA8_UNorm);
      ASSERT_EQ(bc.levels(), 4);
      for (int l = 0; l < bc.levels(); ++l) {
        ASSERT_EQ(bc.width(l), ref.width(l));
        ASSERT_EQ(bc.height(l), ref.height(l));
        for (int y = 0; y < bc.height(l); ++y) {
          for (int x = 0; x < bc.width(l); ++x) {
            ASSERT_TRUE(sameBits(bc.texel(l, x, y), ref.texel(l, x, y), "texel", x + 100 * y));
            ASSERT_TRUE(sameBits(texelFetch(bc, Vec2<int32_t>(x, y), l),
                                 texelFetch(ref, Vec2<int32_t>(x, y), l), "texelFetch", x + 100 * y));
          }
        }
      }
      // Out of range: (0, 0, 0, 0) from both.
      EXPECT_TRUE(sameBits(texelFetch(bc, Vec2<int32_t>(12, 0), 0), Vec4f(0.0f)));
      EXPECT_TRUE(sameBits(texelFetch(bc, Vec2<int32_t>(0, 0), 4), Vec4f(0.0f)));
      EXPECT_THROW(bc.texel(0, 12, 0), Error);
      const std::vector<Sampler> all = samplers();
      for (size_t s = 0; s < all.size(); ++s) {
        SCOPED_TRACE(::testing::Message() << toString(bc.format()) << " sampler " << s);
        expectSameSampling(bc, ref, all[s], uint32_t(100 + s));
      }
    }
  }
}

TEST(BcTexture, SameBitsAtEveryLaneWidth) {
  const CompressedImage image = randomImage(BcFormat::Bc3, 16, 16, true, 99u);
  const Texture bc = Texture::fromCompressed(image);
  const Texture ref = toTexture(image);
  const Sampler smp = Sampler::trilinear(AddressMode::Repeat, 4.0f);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> coord(-1.0f, 2.0f), grad(-0.3f, 0.3f);
  for (int round = 0; round < 50; ++round) {
    Vec2<simd::Float<8>> p, dx, dy;
    for (int i = 0; i < 8; ++i) {
      p.x.v[i] = coord(rng);
      p.y.v[i] = coord(rng);
      dx.x.v[i] = grad(rng);
      dx.y.v[i] = grad(rng) * 0.1f;
      dy.x.v[i] = grad(rng) * 0.1f;
      dy.y.v[i] = grad(rng);
    }
    const Vec4<simd::Float<8>> wide = sampleGrad(bc, smp, p, dx, dy);
    for (int i = 0; i < 8; ++i) {
      const Vec2f pi(p.x.v[i], p.y.v[i]), dxi(dx.x.v[i], dx.y.v[i]), dyi(dy.x.v[i], dy.y.v[i]);
      const Vec4f one = sampleGrad(bc, smp, pi, dxi, dyi);
      const Vec4f lane(wide.x.v[i], wide.y.v[i], wide.z.v[i], wide.w.v[i]);
      ASSERT_TRUE(sameBits(lane, one, "lane", i));
      ASSERT_TRUE(sameBits(one, sampleGrad(ref, smp, pi, dxi, dyi), "vs RGBA8", i));
    }
  }
}

TEST(BcTexture, StorageIsAnEighthOrAQuarterOfRgba8) {
  for (BcFormat format : {BcFormat::Bc1, BcFormat::Bc2, BcFormat::Bc3}) {
    const Texture bc = Texture::fromCompressed(randomImage(format, 64, 32, false, 3u, 4));  // down to 8x4
    const Texture rgba = Texture::make2D(TextureFormat::RGBA8_UNorm, 64, 32, 4);
    const size_t divisor = format == BcFormat::Bc1 ? 8u : 4u;
    EXPECT_EQ(bc.sizeBytes() * divisor, rgba.sizeBytes()) << toString(format);
    EXPECT_EQ(bc.rgba8Bytes(), rgba.sizeBytes());
    EXPECT_EQ(bc.storageRatioVsRgba8(), double(divisor));
    EXPECT_EQ(bc.storageRatioVsRgba8(), bcRatioVsRgba8(format));
    EXPECT_EQ(rgba.storageRatioVsRgba8(), 1.0);
    EXPECT_EQ(bc.level(0).rowBytes, size_t(16 * bcBlockBytes(format)));
  }
  // Padding blocks: a 1x1 BC1 level takes a whole 8-byte block (ratio 0.5).
  const Texture tiny = Texture::make2D(TextureFormat::BC1_UNorm, 1, 1);
  EXPECT_EQ(tiny.sizeBytes(), 8u);
  EXPECT_EQ(tiny.storageRatioVsRgba8(), 0.5);
  // Full chain of 16x16 BC3: 16 + 4 + 1 + 1 + 1 blocks.
  EXPECT_EQ(Texture::make2D(TextureFormat::BC3_UNorm, 16, 16, 0).sizeBytes(), 23u * 16u);
  // Arrays and cube maps hold blocks per layer.
  EXPECT_EQ(Texture::makeCube(TextureFormat::BC1_SRGB, 8).sizeBytes(), 6u * 4u * 8u);
  EXPECT_EQ(Texture::make2DArray(TextureFormat::BC2_UNorm, 8, 8, 3).sizeBytes(), 3u * 4u * 16u);
}

TEST(BcTexture, UploadAndRefusals) {
  Texture t = Texture::make2D(TextureFormat::BC1_UNorm, 8, 8, 4);
  EXPECT_THROW(t.upload(0, std::vector<uint8_t>(31).data(), 31), Error);
  const CompressedImage image = randomImage(BcFormat::Bc1, 8, 8, false, 11u);
  for (int l = 0; l < 4; ++l)
    t.upload(l, image.levelData(l),
             CompressedImage::levelBytes(BcFormat::Bc1, image.width(l), image.height(l)));
  EXPECT_EQ(0, std::memcmp(t.data(), image.data().data(), image.storedBytes()));
  try {
    t.generateMipmaps();
    FAIL() << "generateMipmaps on BC1 did not throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Unsupported) << e.what();
    EXPECT_NE(std::string(e.what()).find("BC1_UNorm"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("supplied"), std::string::npos) << e.what();
  }
  try {
    t.generateMipmaps(MipmapFilter::TruncatingBox8);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Unsupported);
  }
  try {
    t.setTexel(0, 0, 0, 0, Vec4f(1.0f));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Unsupported);
  }
  for (TextureDesc desc : {TextureDesc{TextureType::Tex1D, TextureFormat::BC3_UNorm, 8, 1, 1, 1, 1},
                           TextureDesc{TextureType::Tex3D, TextureFormat::BC3_UNorm, 8, 8, 4, 1, 1}}) {
    try {
      Texture bad(desc);
      FAIL() << toString(desc.type);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find("block-compressed"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(Texture::fromCompressed(CompressedImage()), Error);
}

TEST(BcTexture, CubeAndArrayLayers) {
  // A 2D array of two BC3 layers, each uploaded from its own image, samples as the RGBA8 array.
  const CompressedImage a = randomImage(BcFormat::Bc3, 8, 8, false, 21u, 1);
  const CompressedImage b = randomImage(BcFormat::Bc3, 8, 8, false, 22u, 1);
  Texture bc = Texture::make2DArray(TextureFormat::BC3_UNorm, 8, 8, 2);
  Texture ref = Texture::make2DArray(TextureFormat::RGBA8_UNorm, 8, 8, 2);
  const CompressedImage* layers[2] = {&a, &b};
  for (int layer = 0; layer < 2; ++layer) {
    bc.upload(0, layer, layers[layer]->levelData(0), layers[layer]->storedBytes());
    const Image8 d = layers[layer]->decodeLevel(0);
    ref.upload(0, layer, d.rgba.data(), d.rgba.size());
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> coord(-0.5f, 1.5f), layer(-0.5f, 2.0f);
  for (const Sampler& smp : {Sampler::nearest(), Sampler::bilinear()}) {
    for (int i = 0; i < 200; ++i) {
      const Vec3f p(coord(rng), coord(rng), layer(rng));
      ASSERT_TRUE(sameBits(sampleLevel(bc, smp, p, 0.0f), sampleLevel(ref, smp, p, 0.0f), "array", i));
    }
  }
  for (int z = 0; z < 2; ++z) {
    for (int y = 0; y < 8; ++y) {
      for (int x = 0; x < 8; ++x) {
        ASSERT_TRUE(sameBits(texelFetch(bc, Vec3<int32_t>(x, y, z), 0),
                             texelFetch(ref, Vec3<int32_t>(x, y, z), 0), "array fetch", x));
      }
    }
  }
}

}  // namespace
}  // namespace tessera
