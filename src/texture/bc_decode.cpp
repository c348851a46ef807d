// BC1/BC2/BC3 decoding (layouts and rounding rule in include/tessera/texture/compressed.hpp).
#include <string>
#include <utility>

#include <tessera/core/error.hpp>
#include <tessera/texture/compressed.hpp>
#include <tessera/texture/texture.hpp>

namespace tessera {
namespace {

uint32_t load16(const uint8_t* p) { return uint32_t{p[0]} | uint32_t{p[1]} << 8; }
uint32_t load32(const uint8_t* p) { return load16(p) | load16(p + 2) << 16; }
uint64_t load48(const uint8_t* p) { return uint64_t{load32(p)} | uint64_t{load16(p + 4)} << 32; }
uint64_t load64(const uint8_t* p) { return uint64_t{load32(p)} | uint64_t{load32(p + 4)} << 32; }

// RGB565 widened to 8 bits per channel by bit replication (KDFS 19.1).
void expand565(uint32_t c, int rgb[3]) {
  const int r = static_cast<int>(c >> 11) & 31, g = static_cast<int>(c >> 5) & 63,
            b = static_cast<int>(c) & 31;
  rgb[0] = r << 3 | r >> 2;
  rgb[1] = g << 2 | g >> 4;
  rgb[2] = b << 3 | b >> 2;
}

// Palette entry `index` (0..3) of a colour block. `allowThreeColour` is true for BC1 only: BC2/BC3
// colour blocks always use the four-colour palette whatever the endpoint order (KDFS 19.2, 19.3).
Rgba8 colourEntry(const uint8_t* block, int index, bool allowThreeColour) {
  const uint32_t c0 = load16(block), c1 = load16(block + 2);
  int e0[3], e1[3];
  expand565(c0, e0);
  expand565(c1, e1);
  Rgba8 out{0, 0, 0, 255};
  const bool four = !allowThreeColour || c0 > c1;
  for (int ch = 0; ch < 3; ++ch) {
    int v;
    switch (index) {
      case 0: v = e0[ch]; break;
      case 1: v = e1[ch]; break;
      case 2: v = four ? (2 * e0[ch] + e1[ch] + 1) / 3 : (e0[ch] + e1[ch] + 1) / 2; break;
      default: v = four ? (e0[ch] + 2 * e1[ch] + 1) / 3 : 0; break;
    }
    out[ch] = static_cast<uint8_t>(v);
  }
  if (!four && index == 3) out[3] = 0;  // transparent black
  return out;
}

int colourIndex(const uint8_t* block, int i) { return static_cast<int>(load32(block + 4) >> (2 * i)) & 3; }

// BC3 alpha palette entry `index` (0..7) from the endpoints (KDFS 19.3).
int bc3AlphaEntry(int a0, int a1, int index) {
  if (index == 0) return a0;
  if (index == 1) return a1;
  const int k = index - 1;  // 1..6
  if (a0 > a1) return ((7 - k) * a0 + k * a1 + 3) / 7;
  if (index == 6) return 0;
  if (index == 7) return 255;
  return ((5 - k) * a0 + k * a1 + 2) / 5;
}

int alphaOf(BcFormat format, const uint8_t* block, int i) {
  switch (format) {
    case BcFormat::Bc1: return 255;  // set by the colour entry (0 for index 3 in three-colour mode)
    case BcFormat::Bc2: return static_cast<int>((load64(block) >> (4 * i)) & 15) * 17;
    case BcFormat::Bc3: {
      const int index = static_cast<int>((load48(block + 2) >> (3 * i)) & 7);
      return bc3AlphaEntry(block[0], block[1], index);
    }
  }
  return 255;
}

}  // namespace

const char* toString(BcFormat format) {
  switch (format) {
    case BcFormat::Bc1: return "BC1";
    case BcFormat::Bc2: return "BC2";
    case BcFormat::Bc3: return "BC3";
  }
  return "BC?";
}

Rgba8 decodeBcTexel(BcFormat format, const uint8_t* block, int i) {
  if (format == BcFormat::Bc1) return colourEntry(block, colourIndex(block, i), true);
  const uint8_t* colour = block + 8;
  Rgba8 out = colourEntry(colour, colourIndex(colour, i), false);
  out[3] = static_cast<uint8_t>(alphaOf(format, block, i));
  return out;
}

void decodeBcBlock(BcFormat format, const uint8_t* block, uint8_t out[64]) {
  // Build the palettes once, then index them: the same values decodeBcTexel computes per texel.
  const bool bc1 = format == BcFormat::Bc1;
  const uint8_t* colour = bc1 ? block : block + 8;
  Rgba8 palette[4];
  for (int k = 0; k < 4; ++k) palette[k] = colourEntry(colour, k, bc1);
  int alpha[8] = {};
  if (format == BcFormat::Bc3) {
    for (int k = 0; k < 8; ++k) alpha[k] = bc3AlphaEntry(block[0], block[1], k);
  }
  const uint32_t indices = load32(colour + 4);
  const uint64_t alphaBits = format == BcFormat::Bc2 ? load64(block) : load48(block + 2);
  for (int i = 0; i < 16; ++i) {
    const Rgba8& c = palette[(indices >> (2 * i)) & 3];
    out[4 * i] = c[0];
    out[4 * i + 1] = c[1];
    out[4 * i + 2] = c[2];
    switch (format) {
      case BcFormat::Bc1: out[4 * i + 3] = c[3]; break;
      case BcFormat::Bc2: out[4 * i + 3] = static_cast<uint8_t>(((alphaBits >> (4 * i)) & 15) * 17); break;
      case BcFormat::Bc3: out[4 * i + 3] = static_cast<uint8_t>(alpha[(alphaBits >> (3 * i)) & 7]); break;
    }
  }
}

// ---- CompressedImage -------------------------------------------------------------------------------

int CompressedImage::maxLevels(int width, int height) {
  int side = width > height ? width : height, levels = 1;
  while (side > 1) {
    side >>= 1;
    ++levels;
  }
  return levels;
}

size_t CompressedImage::levelBytes(BcFormat format, int width, int height) {
  const size_t bx = (static_cast<size_t>(width) + 3) / 4, by = (static_cast<size_t>(height) + 3) / 4;
  return bx * by * static_cast<size_t>(bcBlockBytes(format));
}

size_t CompressedImage::totalBytes(BcFormat format, int width, int height, int levels) {
  size_t total = 0;
  for (int l = 0; l < levels; ++l) {
    total += levelBytes(format, (width >> l) > 1 ? width >> l : 1, (height >> l) > 1 ? height >> l : 1);
  }
  return total;
}

CompressedImage::CompressedImage(BcFormat format, int width, int height, int levels,
                                 std::vector<uint8_t> blocks, bool srgb)
    : format_(format), srgb_(srgb) {
  const std::string what = std::string("CompressedImage(") + toString(format) + ")";
  if (width < 1 || height < 1) {
    throw Error(ErrorCode::InvalidArgument, what + ": size " + std::to_string(width) + "x" +
                                                std::to_string(height) + " is not at least 1x1");
  }
  if (width > kMaxImageSide || height > kMaxImageSide || int64_t{width} * height > kMaxImagePixels) {
    throw Error(ErrorCode::LimitExceeded, what + ": size " + std::to_string(width) + "x" +
                                              std::to_string(height) + " is above the limit of " +
                                              std::to_string(kMaxImageSide) + " pixels per side and " +
                                              std::to_string(kMaxImagePixels) + " pixels");
  }
  const int most = maxLevels(width, height);
  if (levels < 1 || levels > most) {
    throw Error(ErrorCode::InvalidArgument, what + ": " + std::to_string(levels) + " mip levels for " +
                                                std::to_string(width) + "x" + std::to_string(height) +
                                                ", expected 1 to " + std::to_string(most));
  }
  const size_t expected = totalBytes(format, width, height, levels);
  if (blocks.size() != expected) {
    throw Error(ErrorCode::Mismatch, what + ": " + std::to_string(blocks.size()) + " bytes of blocks for " +
                                         std::to_string(width) + "x" + std::to_string(height) + " with " +
                                         std::to_string(levels) + " levels, expected " +
                                         std::to_string(expected));
  }
  width_ = width;
  height_ = height;
  levels_ = levels;
  blocks_ = std::move(blocks);
  size_t offset = 0;
  for (int l = 0; l < levels; ++l) {
    levelOffsets_.push_back(offset);
    offset += levelBytes(format, this->width(l), this->height(l));
  }
}

int CompressedImage::width(int level) const {
  if (level < 0 || level >= levels_) {
    throw Error(ErrorCode::OutOfRange, "CompressedImage: level " + std::to_string(level) +
                                           " of an image with " + std::to_string(levels_) + " levels");
  }
  return (width_ >> level) > 1 ? width_ >> level : 1;
}

int CompressedImage::height(int level) const {
  if (level < 0 || level >= levels_) {
    throw Error(ErrorCode::OutOfRange, "CompressedImage: level " + std::to_string(level) +
                                           " of an image with " + std::to_string(levels_) + " levels");
  }
  return (height_ >> level) > 1 ? height_ >> level : 1;
}

const uint8_t* CompressedImage::levelData(int level) const {
  width(level);  // checks the level
  return blocks_.data() + levelOffsets_[static_cast<size_t>(level)];
}

const uint8_t* CompressedImage::block(int blockX, int blockY, int level) const {
  const int bw = (width(level) + 3) / 4, bh = (height(level) + 3) / 4;
  if (blockX < 0 || blockY < 0 || blockX >= bw || blockY >= bh) {
    throw Error(ErrorCode::OutOfRange, "CompressedImage::block(" + std::to_string(blockX) + ", " +
                                           std::to_string(blockY) + ") outside the " + std::to_string(bw) +
                                           "x" + std::to_string(bh) + " blocks of level " +
                                           std::to_string(level));
  }
  const size_t index = static_cast<size_t>(blockY) * static_cast<size_t>(bw) + static_cast<size_t>(blockX);
  return levelData(level) + index * static_cast<size_t>(bcBlockBytes(format_));
}

Rgba8 CompressedImage::texel(int x, int y, int level) const {
  const int w = width(level), h = height(level);
  if (x < 0 || y < 0 || x >= w || y >= h) {
    throw Error(ErrorCode::OutOfRange, "CompressedImage::texel(" + std::to_string(x) + ", " +
                                           std::to_string(y) + ") outside the " + std::to_string(w) + "x" +
                                           std::to_string(h) + " level " + std::to_string(level));
  }
  return decodeBcTexel(format_, block(x / 4, y / 4, level), (y % 4) * 4 + x % 4);
}

Image8 CompressedImage::decodeLevel(int level) const {
  const int w = width(level), h = height(level);
  Image8 image(w, h);
  uint8_t texels[64];
  for (int by = 0; by < (h + 3) / 4; ++by) {
    for (int bx = 0; bx < (w + 3) / 4; ++bx) {
      decodeBcBlock(format_, block(bx, by, level), texels);
      for (int ty = 0; ty < 4 && by * 4 + ty < h; ++ty) {
        for (int tx = 0; tx < 4 && bx * 4 + tx < w; ++tx) {
          uint8_t* dst = image.rgba.data() + (static_cast<size_t>(by * 4 + ty) * static_cast<size_t>(w) +
                                              static_cast<size_t>(bx * 4 + tx)) *
                                                 4;
          for (int ch = 0; ch < 4; ++ch) dst[ch] = texels[(ty * 4 + tx) * 4 + ch];
        }
      }
    }
  }
  return image;
}

std::vector<Image8> CompressedImage::decodeAll() const {
  std::vector<Image8> out;
  out.reserve(static_cast<size_t>(levels_));
  for (int l = 0; l < levels_; ++l) out.push_back(decodeLevel(l));
  return out;
}

size_t CompressedImage::rgba8Bytes() const {
  size_t total = 0;
  for (int l = 0; l < levels_; ++l)
    total += static_cast<size_t>(width(l)) * static_cast<size_t>(height(l)) * 4;
  return total;
}

double CompressedImage::storageRatioVsRgba8() const {
  return blocks_.empty() ? 0.0 : static_cast<double>(rgba8Bytes()) / static_cast<double>(blocks_.size());
}

Texture toTexture(const CompressedImage& image) {
  if (image.empty()) throw Error(ErrorCode::InvalidArgument, "toTexture: empty CompressedImage");
  Texture texture = Texture::make2D(image.srgb() ? TextureFormat::SRGB8_A8 : TextureFormat::RGBA8_UNorm,
                                    image.width(0), image.height(0), image.levels());
  for (int l = 0; l < image.levels(); ++l) {
    const Image8 level = image.decodeLevel(l);
    texture.upload(l, level.rgba.data(), level.rgba.size());
  }
  return texture;
}

}  // namespace tessera
