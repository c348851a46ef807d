// Block-compressed textures: BC1 (DXT1), BC2 (DXT3) and BC3 (DXT5), kept compressed in memory and
// decoded on demand, one 4x4 block (or one texel of it) at a time (docs/adr/0006-texture-compression.md).
//
// Block layouts (Khronos Data Format Specification 1.3, section 19 "S3TC Compressed Texture Image
// Formats"; Microsoft "Block Compression (Direct3D 10)"). Every multi-byte field is little-endian, and
// texel i of a block is the texel at (x, y) = (i % 4, i / 4), rows top to bottom:
//   BC1, 8 bytes:  colour0 (RGB565, u16) | colour1 (RGB565, u16) | 16 x 2-bit colour indices (u32,
//                  texel i in bits 2i+1..2i)
//   BC2, 16 bytes: 16 x 4-bit alpha (u64, texel i in bits 4i+3..4i) | a BC1 colour block
//   BC3, 16 bytes: alpha0 (u8) | alpha1 (u8) | 16 x 3-bit alpha indices (48 bits, texel i in bits
//                  3i+2..3i) | a BC1 colour block
// RGB565: red in bits 15..11, green 10..5, blue 4..0; widened to 8 bits by bit replication
// (r8 = r5 << 3 | r5 >> 2, g8 = g6 << 2 | g6 >> 4), as both specifications say.
//
// Palettes, from the widened 8-bit endpoints c0, c1 (per channel) and a0, a1:
//   BC1 colour0 > colour1 (as u16), and every BC2/BC3 colour block: four opaque colours
//       c0, c1, (2 c0 + c1) / 3, (c0 + 2 c1) / 3
//   BC1 colour0 <= colour1: three colours and transparent black ("1-bit alpha")
//       c0, c1, (c0 + c1) / 2, and index 3 = (0, 0, 0, 0)
//   BC2 alpha: a4 * 17 (= a4 << 4 | a4, exact)
//   BC3 alpha0 > alpha1: eight values a0, a1, ((7 - k) a0 + k a1) / 7 for k = 1..6 (indices 2..7)
//   BC3 alpha0 <= alpha1: six values a0, a1, ((5 - k) a0 + k a1) / 5 for k = 1..4 (indices 2..5),
//       then 0 (index 6) and 255 (index 7)
// Rounding: the specifications give these values in exact arithmetic and let hardware land within a
// tolerance of them. This decoder returns the exact value rounded to the nearest integer: (2a + b + 1)
// / 3 for the thirds, (n + 3) / 7 and (n + 2) / 5 for the sevenths and fifths (an odd divisor never
// ties), and (a + b + 1) / 2 -- halves rounded up -- for BC1's three-colour midpoint. It is the rule the
// D3D10 documentation's float formulas give when their result is stored as UNORM8, and it differs by at
// most 1 from decoders that truncate (libsquish 1.15 does; see bc_decode_test.cpp).
//
// sRGB: blocks are decoded to their stored (encoded) 8-bit values; `srgb` only records how a sampler
// should interpret them (the decode of an _SRGB format is the same bytes).
//
// Storage ratios (nominal, for sizes that are multiples of 4): BC1 stores 4 bits per texel, 8:1 against
// RGBA8 (32 bits) and 6:1 against RGB8 (24 bits); BC2 and BC3 store 8 bits per texel, 4:1 against RGBA8
// (and 3:1 against RGB8, though they also carry alpha). Sizes that are not multiples of 4 are padded to
// whole blocks, so a real image's ratio (storageRatioVsRgba8()) is lower: a 1x1 BC1 level takes 8 bytes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <tessera/image/image.hpp>

namespace tessera {

class Texture;  // texture.hpp

enum class BcFormat : uint8_t {
  Bc1,  // DXT1: RGB + 1-bit alpha, 8 bytes per block
  Bc2,  // DXT3: RGB + explicit 4-bit alpha, 16 bytes per block
  Bc3,  // DXT5: RGB + interpolated 8-bit alpha, 16 bytes per block
};

const char* toString(BcFormat format);

using Rgba8 = std::array<uint8_t, 4>;

constexpr int kBcBlockSide = 4;
// Bytes of one 4x4 block: 8 for BC1, 16 for BC2 and BC3.
constexpr int bcBlockBytes(BcFormat format) { return format == BcFormat::Bc1 ? 8 : 16; }
// Bits stored per texel (block bytes * 8 / 16): 4 for BC1, 8 for BC2 and BC3.
constexpr int bcBitsPerTexel(BcFormat format) { return bcBlockBytes(format) / 2; }
// Nominal ratios (see the header comment): BC1 8 and 6, BC2/BC3 4 and 3.
constexpr double bcRatioVsRgba8(BcFormat format) { return 32.0 / bcBitsPerTexel(format); }
constexpr double bcRatioVsRgb8(BcFormat format) { return 24.0 / bcBitsPerTexel(format); }

// One block of `format` (bcBlockBytes(format) bytes at `block`) to 16 RGBA8 texels, texel i at
// out[4 i .. 4 i + 3], i = 4 y + x.
void decodeBcBlock(BcFormat format, const uint8_t* block, uint8_t out[64]);
// Texel i (0..15, i = 4 y + x) of one block, without decoding the other 15.
Rgba8 decodeBcTexel(BcFormat format, const uint8_t* block, int i);

// A block-compressed image with its mip levels. Level l is max(1, width >> l) x max(1, height >> l)
// texels, stored as ceil(w / 4) x ceil(h / 4) blocks, block rows top to bottom, blocks left to right;
// the levels follow each other from level 0 down (the layout of a DDS file's main surface). Texels of
// padding blocks outside the level are never returned.
class CompressedImage {
 public:
  CompressedImage() = default;
  // Takes `blocks` (exactly totalBytes(format, width, height, levels) bytes). Throws tessera::Error:
  // InvalidArgument for sizes < 1 or levels outside [1, maxLevels(width, height)], LimitExceeded for
  // sizes above kMaxImageSide / kMaxImagePixels, Mismatch when blocks has the wrong size.
  CompressedImage(BcFormat format, int width, int height, int levels, std::vector<uint8_t> blocks,
                  bool srgb = false);

  // floor(log2(max(width, height))) + 1: the levels of a full mip chain down to 1x1.
  static int maxLevels(int width, int height);
  // Bytes of one level of a w x h image, and of `levels` levels from a w x h level 0.
  static size_t levelBytes(BcFormat format, int width, int height);
  static size_t totalBytes(BcFormat format, int width, int height, int levels);

  BcFormat format() const { return format_; }
  bool srgb() const { return srgb_; }
  int levels() const { return levels_; }
  int width(int level = 0) const;   // max(1, width >> level); throws OutOfRange for a bad level
  int height(int level = 0) const;  // max(1, height >> level)
  bool empty() const { return levels_ == 0; }

  // The compressed bytes of level `level` (levelBytes(...) of them), and of one block of it.
  const uint8_t* levelData(int level) const;
  const uint8_t* block(int blockX, int blockY, int level = 0) const;
  const std::vector<uint8_t>& data() const { return blocks_; }

  // Texel (x, y) of level `level`, decoding only that texel of its block. Throws OutOfRange outside
  // the level (samplers apply wrap/clamp before calling).
  Rgba8 texel(int x, int y, int level = 0) const;
  // The whole level, decoded to RGBA8 (what a texture object that stores RGBA8 levels is built from).
  Image8 decodeLevel(int level) const;
  // Every level, decoded.
  std::vector<Image8> decodeAll() const;

  // Bytes held compressed (all levels), the bytes the same levels take as RGBA8 (4 per texel, no
  // padding), and their ratio: 8.0 for BC1 and 4.0 for BC2/BC3 when every level's sides are multiples
  // of 4, less when padding blocks are stored.
  size_t storedBytes() const { return blocks_.size(); }
  size_t rgba8Bytes() const;
  double storageRatioVsRgba8() const;

 private:
  BcFormat format_ = BcFormat::Bc1;
  bool srgb_ = false;
  int width_ = 0, height_ = 0, levels_ = 0;
  std::vector<size_t> levelOffsets_;
  std::vector<uint8_t> blocks_;
};

// A 2D Texture (texture.hpp) with every level of `image` decoded: format SRGB8_A8 when image.srgb(), else
// RGBA8_UNorm, so the sampling functions of sample.hpp (filtering, mipmaps, addressing) apply. Block row 0
// (the top of the image in a DDS file) becomes texture row 0, t = 0: Direct3D's convention; an OpenGL-style
// t-up mapping sees it upside down. Throws what Texture throws (e.g. LimitExceeded above 16384 per side).
// The texture holds 4 bytes per texel: Texture::fromCompressed (texture.hpp) keeps the blocks compressed
// and samples them the same.
Texture toTexture(const CompressedImage& image);

}  // namespace tessera
