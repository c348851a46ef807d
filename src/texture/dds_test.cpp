// readDds / decodeDds. Every test file is built byte by byte here from the layout in Microsoft's DDS
// documentation (DDS_HEADER, DDS_PIXELFORMAT, DDS_HEADER_DXT10), independently of the parser.
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/core/error.hpp>
#include <tessera/texture/dds.hpp>
#include <tessera/texture/sample.hpp>
#include <tessera/texture/sampler.hpp>
#include <tessera/texture/texture.hpp>

namespace tessera {
namespace {

using Bytes = std::vector<uint8_t>;

void put32(Bytes& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void set32(Bytes& out, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) out[at + i] = static_cast<uint8_t>(v >> (8 * i));
}
constexpr uint32_t cc(const char (&s)[5]) {
  return uint32_t{static_cast<uint8_t>(s[0])} | uint32_t{static_cast<uint8_t>(s[1])} << 8 |
         uint32_t{static_cast<uint8_t>(s[2])} << 16 | uint32_t{static_cast<uint8_t>(s[3])} << 24;
}

// Offsets from the start of the file (4-byte magic, then DDS_HEADER).
constexpr size_t kOffHeight = 12, kOffWidth = 16, kOffMipCount = 28, kOffPfFlags = 80, kOffFourCc = 84,
                 kOffCaps2 = 112, kOffDx10 = 128;

struct PixelFormat {
  uint32_t flags = 0x4;  // DDPF_FOURCC
  uint32_t fourCc = cc("DXT1");
  uint32_t bitCount = 0;
  uint32_t masks[4] = {0, 0, 0, 0};
};

Bytes header(uint32_t width, uint32_t height, uint32_t mips, const PixelFormat& pf) {
  Bytes b;
  put32(b, 0x20534444u);                                      // "DDS "
  put32(b, 124);                                              // dwSize
  put32(b, 0x1 | 0x2 | 0x4 | 0x1000 | (mips ? 0x20000 : 0));  // CAPS|HEIGHT|WIDTH|PIXELFORMAT|MIPMAPCOUNT
  put32(b, height);
  put32(b, width);
  put32(b, 0);  // dwPitchOrLinearSize (not trusted)
  put32(b, 0);  // dwDepth
  put32(b, mips);
  for (int i = 0; i < 11; ++i) put32(b, 0);  // dwReserved1
  put32(b, 32);                              // ddspf.dwSize
  put32(b, pf.flags);
  put32(b, pf.fourCc);
  put32(b, pf.bitCount);
  for (uint32_t m : pf.masks) put32(b, m);
  put32(b, 0x1000);                         // dwCaps = DDSCAPS_TEXTURE
  for (int i = 0; i < 4; ++i) put32(b, 0);  // dwCaps2..4, dwReserved2
  EXPECT_EQ(b.size(), 128u);
  return b;
}

Bytes dx10(uint32_t dxgiFormat, uint32_t arraySize = 1, uint32_t dimension = 3, uint32_t misc = 0) {
  Bytes b;
  put32(b, dxgiFormat);
  put32(b, dimension);
  put32(b, misc);
  put32(b, arraySize);
  put32(b, 0);
  return b;
}

// A BC1 block of solid colour `c` (RGB565), all indices 0.
void putSolidBc1(Bytes& out, uint16_t c) {
  out.push_back(static_cast<uint8_t>(c));
  out.push_back(static_cast<uint8_t>(c >> 8));
  for (int i = 0; i < 6; ++i) out.push_back(0);
}

// 8x8 DXT1 with 4 levels (4 + 1 + 1 + 1 blocks), block k solid colour 0x0841 * (k + 1).
Bytes dxt1File() {
  Bytes b = header(8, 8, 4, PixelFormat{});
  for (int k = 0; k < 7; ++k) putSolidBc1(b, static_cast<uint16_t>(0x0841 * (k + 1)));
  return b;
}

DdsTexture decode(const Bytes& b, const std::string& name = "tex.dds") {
  return decodeDds(b.data(), b.size(), name);
}

void expectError(const Bytes& b, ErrorCode code, const std::string& substring) {
  try {
    decode(b);
    FAIL() << "no error, expected one containing: " << substring;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(std::string(e.what()).find(substring), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("tex.dds: ", 0), 0u) << e.what();
  }
}

TEST(Dds, Dxt1WithMipChain) {
  const Bytes file = dxt1File();
  const DdsTexture t = decode(file);
  ASSERT_TRUE(t.compressed);
  EXPECT_EQ(t.blocks.format(), BcFormat::Bc1);
  EXPECT_FALSE(t.srgb);
  EXPECT_EQ(t.width(), 8);
  EXPECT_EQ(t.height(), 8);
  EXPECT_EQ(t.levelCount(), 4);
  EXPECT_EQ(t.blocks.storedBytes(), 56u);
  EXPECT_EQ(0, std::memcmp(t.blocks.data().data(), file.data() + 128, 56));
  // Block (1, 1) of level 0 is the 4th block; level 3 (1x1) the 7th.
  EXPECT_EQ(t.blocks.texel(5, 6, 0), decodeBcTexel(BcFormat::Bc1, file.data() + 128 + 3 * 8, 0));
  EXPECT_EQ(t.blocks.texel(0, 0, 3), decodeBcTexel(BcFormat::Bc1, file.data() + 128 + 6 * 8, 0));
  EXPECT_EQ(t.decodeLevel(2).width, 2);
  const Texture tex = toTexture(t);
  EXPECT_EQ(tex.levels(), 4);
  EXPECT_EQ(tex.width(1), 4);
  EXPECT_EQ(tex.format(), TextureFormat::BC1_UNorm);  // kept compressed
  EXPECT_EQ(tex.sizeBytes(), 56u);
  EXPECT_EQ(0, std::memcmp(tex.data(), file.data() + 128, 56));
}

TEST(Dds, BcFilesLoadAsCompressedTexturesAndSampleAsDecoded) {
  const struct {
    uint32_t dxgi;
    TextureFormat format;
    TextureFormat decoded;
  } cases[] = {{71, TextureFormat::BC1_UNorm, TextureFormat::RGBA8_UNorm},
               {78, TextureFormat::BC3_SRGB, TextureFormat::SRGB8_A8},
               {77, TextureFormat::BC3_UNorm, TextureFormat::RGBA8_UNorm}};
  for (const auto& c : cases) {
    const BcFormat bc = c.format == TextureFormat::BC1_UNorm ? BcFormat::Bc1 : BcFormat::Bc3;
    PixelFormat pf;
    pf.fourCc = cc("DX10");
    Bytes b = header(16, 8, 5, pf);  // 16x8, 8x4, 4x2, 2x1, 1x1: 8 + 2 + 1 + 1 + 1 blocks
    const Bytes ext = dx10(c.dxgi);
    b.insert(b.end(), ext.begin(), ext.end());
    const size_t payload = b.size();
    uint32_t state = 12345u + c.dxgi;
    for (int i = 0; i < 13 * bcBlockBytes(bc); ++i) {
      state = state * 1664525u + 1013904223u;
      b.push_back(static_cast<uint8_t>(state >> 24));
    }
    const DdsTexture t = decode(b);
    const Texture tex = toTexture(t);
    ASSERT_EQ(tex.format(), c.format) << c.dxgi;
    ASSERT_TRUE(tex.compressed());
    ASSERT_EQ(tex.levels(), 5);
    EXPECT_EQ(tex.sizeBytes(), 13u * static_cast<size_t>(bcBlockBytes(bc)));
    EXPECT_EQ(0, std::memcmp(tex.data(), b.data() + payload, tex.sizeBytes()));
    const Texture ref = toTexture(t.blocks);  // every level decompressed to RGBA8
    ASSERT_EQ(ref.format(), c.decoded);
    for (const Sampler& smp : {Sampler::nearest(), Sampler::trilinear(AddressMode::ClampToEdge)}) {
      for (int i = 0; i < 64; ++i) {
        const Vec2f p(static_cast<float>(i % 8) / 7.3f, static_cast<float>(i / 8) / 6.9f);
        const float lod = static_cast<float>(i % 5) * 0.7f;
        const Vec4f a = sampleLevel(tex, smp, p, lod), e = sampleLevel(ref, smp, p, lod);
        ASSERT_EQ(0, std::memcmp(&a, &e, sizeof a)) << c.dxgi << " " << i;
      }
    }
    for (int l = 0; l < 5; ++l) {
      for (int y = 0; y < tex.height(l); ++y) {
        for (int x = 0; x < tex.width(l); ++x) {
          const Rgba8 want = t.blocks.texel(x, y, l);
          const Vec4f v = texelFetch(tex, Vec2<int32_t>(x, y), l);
          ASSERT_EQ(v.w, static_cast<float>(want[3]) / 255.0f);
          if (c.decoded == TextureFormat::RGBA8_UNorm)
            ASSERT_EQ(v.x, static_cast<float>(want[0]) / 255.0f);
          else
            ASSERT_EQ(v.x, texel::kSrgbToLinear[want[0]]);
        }
      }
    }
    EXPECT_THROW(Texture(tex).generateMipmaps(), Error);
  }
}

TEST(Dds, FourCcAndDx10Formats) {
  const struct {
    uint32_t fourCc;
    BcFormat format;
  } fourCcs[] = {{cc("DXT1"), BcFormat::Bc1},
                 {cc("DXT2"), BcFormat::Bc2},
                 {cc("DXT3"), BcFormat::Bc2},
                 {cc("DXT4"), BcFormat::Bc3},
                 {cc("DXT5"), BcFormat::Bc3}};
  for (const auto& f : fourCcs) {
    PixelFormat pf;
    pf.fourCc = f.fourCc;
    Bytes b = header(4, 4, 0, pf);  // no DDSD_MIPMAPCOUNT: one level
    b.resize(b.size() + static_cast<size_t>(bcBlockBytes(f.format)), 0x55);
    const DdsTexture t = decode(b);
    EXPECT_EQ(t.blocks.format(), f.format);
    EXPECT_EQ(t.levelCount(), 1);
  }
  const struct {
    uint32_t dxgi;
    BcFormat format;
    bool srgb;
  } dxgis[] = {{71, BcFormat::Bc1, false}, {72, BcFormat::Bc1, true},  {74, BcFormat::Bc2, false},
               {75, BcFormat::Bc2, true},  {77, BcFormat::Bc3, false}, {78, BcFormat::Bc3, true}};
  for (const auto& f : dxgis) {
    PixelFormat pf;
    pf.fourCc = cc("DX10");
    Bytes b = header(8, 4, 2, pf);
    const Bytes ext = dx10(f.dxgi);
    b.insert(b.end(), ext.begin(), ext.end());
    b.resize(b.size() + 3 * static_cast<size_t>(bcBlockBytes(f.format)), 0x33);  // 2 + 1 blocks
    const DdsTexture t = decode(b);
    EXPECT_EQ(t.blocks.format(), f.format) << f.dxgi;
    EXPECT_EQ(t.srgb, f.srgb) << f.dxgi;
    EXPECT_EQ(t.blocks.srgb(), f.srgb) << f.dxgi;
    EXPECT_EQ(t.levelCount(), 2);
  }
}

TEST(Dds, UncompressedThroughMasks) {
  // A8R8G8B8 (D3DFMT_A8R8G8B8: bytes B, G, R, A), 2x1.
  PixelFormat argb{0x40 | 0x1, 0, 32, {0xff0000u, 0xff00u, 0xffu, 0xff000000u}};
  Bytes b = header(2, 1, 0, argb);
  b.insert(b.end(), {10, 20, 30, 40, 50, 60, 70, 80});
  DdsTexture t = decode(b);
  ASSERT_FALSE(t.compressed);
  ASSERT_EQ(t.levels.size(), 1u);
  EXPECT_EQ(t.levels[0].rgba, (Bytes{30, 20, 10, 40, 70, 60, 50, 80}));

  // R8G8B8 without alpha (alpha mask ignored without DDPF_ALPHAPIXELS -> 255), 24 bits.
  PixelFormat rgb{0x40, 0, 24, {0xffu, 0xff00u, 0xff0000u, 0}};
  b = header(1, 1, 0, rgb);
  b.insert(b.end(), {1, 2, 3});
  EXPECT_EQ(decode(b).levels[0].rgba, (Bytes{1, 2, 3, 255}));

  // R5G6B5: 5/6-bit channels rescaled with rounding (v * 255 + max / 2) / max: r = 31 -> 255,
  // g = 1 -> (255 + 31) / 63 = 4, b = 16 -> (4080 + 15) / 31 = 132.
  PixelFormat r565{0x40, 0, 16, {0xf800u, 0x07e0u, 0x001fu, 0}};
  b = header(1, 1, 0, r565);
  const uint16_t px = static_cast<uint16_t>(31 << 11 | 1 << 5 | 16);
  b.insert(b.end(), {static_cast<uint8_t>(px), static_cast<uint8_t>(px >> 8)});
  EXPECT_EQ(decode(b).levels[0].rgba, (Bytes{255, 4, 132, 255}));

  // L8 and A8 with a 2-level chain (2x2 then 1x1).
  PixelFormat l8{0x20000, 0, 8, {0xffu, 0, 0, 0}};
  b = header(2, 2, 2, l8);
  b.insert(b.end(), {0, 100, 200, 255, 77});
  t = decode(b);
  ASSERT_EQ(t.levels.size(), 2u);
  EXPECT_EQ(t.levels[0].rgba[4 * 1], 100);
  EXPECT_EQ(t.levels[0].rgba[4 * 1 + 2], 100);
  EXPECT_EQ(t.levels[0].rgba[4 * 1 + 3], 255);
  EXPECT_EQ(t.levels[1].rgba, (Bytes{77, 77, 77, 255}));
  const Texture tex = toTexture(t);
  EXPECT_EQ(tex.levels(), 2);
  EXPECT_EQ(tex.texel(0, 1, 0).x, 100.0f / 255.0f);
  PixelFormat a8{0x2, 0, 8, {0, 0, 0, 0xffu}};
  b = header(1, 1, 0, a8);
  b.push_back(9);
  EXPECT_EQ(decode(b).levels[0].rgba, (Bytes{0, 0, 0, 9}));

  // DX10 R8G8B8A8_UNORM_SRGB.
  PixelFormat pf;
  pf.fourCc = cc("DX10");
  b = header(1, 1, 0, pf);
  const Bytes ext = dx10(29);
  b.insert(b.end(), ext.begin(), ext.end());
  b.insert(b.end(), {5, 6, 7, 8});
  t = decode(b);
  EXPECT_TRUE(t.srgb);
  EXPECT_EQ(t.levels[0].rgba, (Bytes{5, 6, 7, 8}));
}

TEST(Dds, MipCountAboveTheChainIsRefused) {
  Bytes b = header(256, 200, 40, PixelFormat{});
  try {
    decode(b);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Format);
    EXPECT_STREQ(e.what(),
                 "tex.dds: header field dwMipMapCount is 40, more than log2(max(width, height)) + 1 = 9");
  }
}

TEST(Dds, MalformedHeadersNameTheField) {
  Bytes good = dxt1File();
  Bytes b = good;
  b[0] = 'X';
  expectError(b, ErrorCode::Format, "not a DDS file");
  b = good;
  set32(b, 4, 100);
  expectError(b, ErrorCode::Format, "header field dwSize is 100, expected 124");
  b = good;
  set32(b, 76, 24);
  expectError(b, ErrorCode::Format, "header field ddspf.dwSize is 24");
  b = good;
  set32(b, kOffWidth, 0);
  expectError(b, ErrorCode::Format, "header field dwWidth is 0");
  b = good;
  set32(b, kOffWidth, 0x80000000u);
  expectError(b, ErrorCode::LimitExceeded, "header field dwWidth is 2147483648, above the limit of 32768");
  b = good;
  set32(b, kOffWidth, 32768);
  set32(b, kOffHeight, 32768);
  expectError(b, ErrorCode::LimitExceeded, "pixels");
  b = good;
  set32(b, kOffWidth, 4096);
  set32(b, kOffHeight, 4096);  // valid sizes, but the file holds 56 bytes of blocks, not ~2.8 MB
  set32(b, kOffMipCount, 13);
  expectError(b, ErrorCode::Format, "truncated: 13 level(s) of 4096x4096");
  b = good;
  set32(b, kOffFourCc, cc("ATI2"));
  expectError(b, ErrorCode::Unsupported, "ddspf.dwFourCC is 'ATI2'");
  b = good;
  set32(b, kOffCaps2, 0x200 | 0xfc00);
  expectError(b, ErrorCode::Unsupported, "cube maps");
  b = good;
  set32(b, kOffPfFlags, 0);
  expectError(b, ErrorCode::Unsupported, "ddspf.dwFlags");

  PixelFormat pf;
  pf.fourCc = cc("DX10");
  b = header(4, 4, 0, pf);
  Bytes ext = dx10(71, 6);
  b.insert(b.end(), ext.begin(), ext.end());
  b.resize(b.size() + 6 * 8);
  expectError(b, ErrorCode::Unsupported, "DX10 header field arraySize is 6");
  set32(b, kOffDx10, 2);  // DXGI_FORMAT_R32G32B32A32_FLOAT
  set32(b, kOffDx10 + 12, 1);
  expectError(b, ErrorCode::Unsupported, "dxgiFormat is 2");

  PixelFormat bad{0x40, 0, 32, {0xf0f0u, 0xff0000u, 0, 0}};  // not contiguous
  b = header(1, 1, 0, bad);
  b.resize(b.size() + 4);
  expectError(b, ErrorCode::Unsupported, "dwRBitMask is 0x0000f0f0, not a contiguous");
  PixelFormat wide{0x40, 0, 16, {0xff0000u, 0, 0, 0}};  // mask above the 16 bits
  b = header(1, 1, 0, wide);
  b.resize(b.size() + 2);
  expectError(b, ErrorCode::Format, "bits above dwRGBBitCount = 16");
}

TEST(Dds, EveryTruncatedPrefixIsRefused) {
  PixelFormat pf;
  pf.fourCc = cc("DX10");
  Bytes withDx10 = header(8, 8, 2, pf);
  const Bytes ext = dx10(77);
  withDx10.insert(withDx10.end(), ext.begin(), ext.end());
  withDx10.resize(withDx10.size() + 5 * 16, 0x77);
  PixelFormat argb{0x41, 0, 32, {0xff0000u, 0xff00u, 0xffu, 0xff000000u}};
  Bytes uncompressed = header(3, 2, 2, argb);
  uncompressed.resize(uncompressed.size() + (6 + 1) * 4, 0x42);
  for (const Bytes& file : {dxt1File(), withDx10, uncompressed}) {
    EXPECT_NO_THROW(decode(file));
    for (size_t n = 0; n < file.size(); ++n) {
      const Bytes prefix(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(n));
      try {
        decode(prefix);
        ADD_FAILURE() << "prefix of " << n << " bytes accepted";
      } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::Format) << n << ": " << e.what();
        EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
      }
    }
  }
}

TEST(Dds, ReadsFilesAndNamesThem) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("tessera_dds_test_" + std::to_string(::getpid()) + ".dds"))
          .string();
  const Bytes file = dxt1File();
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
  }
  const DdsTexture t = readDds(path);
  EXPECT_EQ(t.levelCount(), 4);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(file.data()), 100);
  }
  try {
    readDds(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Format);
    EXPECT_EQ(std::string(e.what()).rfind(path + ": truncated", 0), 0u) << e.what();
  }
  std::filesystem::remove(path);
  try {
    readDds(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Io);
  }
}

}  // namespace
}  // namespace tessera
