#include <algorithm>
#include <bit>
#include <cstring>
#include <string>

#include <tessera/core/error.hpp>
#include <tessera/texture/texture.hpp>

namespace tessera {

const char* toString(TextureType type) {
  switch (type) {
    case TextureType::Tex1D: return "1D";
    case TextureType::Tex2D: return "2D";
    case TextureType::Tex3D: return "3D";
    case TextureType::Cube: return "cube";
    case TextureType::Tex2DArray: return "2D array";
  }
  return "?";
}

namespace {

[[noreturn]] void invalid(const std::string& message) {
  throw Error(ErrorCode::InvalidArgument, "Texture: " + message);
}

void checkPositive(const char* field, int value) {
  if (value < 1) invalid(std::string(field) + " " + std::to_string(value) + " must be >= 1");
}
void checkOne(const char* field, int value, TextureType type) {
  if (value != 1) {
    invalid(std::string(field) + " " + std::to_string(value) + " must be 1 for a " + toString(type) +
            " texture");
  }
}
void checkLimit(const char* field, int value, int limit, TextureType type) {
  if (value > limit) {
    throw Error(ErrorCode::LimitExceeded, "Texture: " + std::string(field) + " " + std::to_string(value) +
                                              " exceeds the limit of " + std::to_string(limit) + " for a " +
                                              toString(type) + " texture");
  }
}

struct Layout {
  int layers = 1;
  std::vector<TextureLevel> levels;
  int64_t bytes = 0;
};

// Validates `desc` and computes the level layout, all before any texel memory exists.
Layout layoutOf(const TextureDesc& desc) {
  const TextureType type = desc.type;
  if (unsigned(type) > unsigned(TextureType::Tex2DArray)) {
    invalid("type " + std::to_string(int(type)) + " is not a TextureType");
  }
  if (!isValid(desc.format))
    invalid("format " + std::to_string(int(desc.format)) + " is not a TextureFormat");
  checkPositive("width", desc.width);
  checkPositive("height", desc.height);
  checkPositive("depth", desc.depth);
  checkPositive("layers", desc.layers);
  int sideLimit = kMaxTextureSize;
  switch (type) {
    case TextureType::Tex1D:
      checkOne("height", desc.height, type);
      checkOne("depth", desc.depth, type);
      checkOne("layers", desc.layers, type);
      break;
    case TextureType::Tex2D:
      checkOne("depth", desc.depth, type);
      checkOne("layers", desc.layers, type);
      break;
    case TextureType::Tex3D:
      checkOne("layers", desc.layers, type);
      sideLimit = kMaxTexture3DSize;
      if (isDepthFormat(desc.format)) {
        invalid(std::string("format ") + toString(desc.format) + " (depth) cannot be a 3D texture");
      }
      break;
    case TextureType::Cube:
      checkOne("depth", desc.depth, type);
      checkOne("layers", desc.layers, type);
      if (desc.width != desc.height) {
        invalid("cube faces must be square, width " + std::to_string(desc.width) + " != height " +
                std::to_string(desc.height));
      }
      break;
    case TextureType::Tex2DArray: checkOne("depth", desc.depth, type); break;
  }
  if (isCompressedFormat(desc.format) && (type == TextureType::Tex1D || type == TextureType::Tex3D)) {
    invalid(std::string("format ") + toString(desc.format) + " (block-compressed) cannot be a " +
            toString(type) + " texture");
  }
  checkLimit("width", desc.width, sideLimit, type);
  checkLimit("height", desc.height, sideLimit, type);
  checkLimit("depth", desc.depth, sideLimit, type);
  checkLimit("layers", desc.layers, kMaxTextureLayers, type);

  const int full = Texture::fullMipCount(desc.width, desc.height, desc.depth);
  if (desc.levels < 0 || desc.levels > full) {
    invalid("levels " + std::to_string(desc.levels) + " must be in [0, " + std::to_string(full) + "] for " +
            std::to_string(desc.width) + "x" + std::to_string(desc.height) + "x" +
            std::to_string(desc.depth) + " (0 = the full chain)");
  }
  Layout layout;
  layout.layers = type == TextureType::Cube ? 6 : desc.layers;
  const int count = desc.levels == 0 ? full : desc.levels;
  const TextureFormatInfo& info = textureFormatInfo(desc.format);
  const int64_t bpp = info.bytesPerTexel;
  int64_t offset = 0;
  for (int l = 0; l < count; ++l) {
    TextureLevel level;
    level.width = std::max(1, desc.width >> l);
    level.height = std::max(1, desc.height >> l);
    level.depth = std::max(1, desc.depth >> l);
    level.offset = size_t(offset);
    if (info.compressed) {
      level.rowBytes = size_t((level.width + 3) / 4) * size_t(info.blockBytes);
      level.sliceBytes = level.rowBytes * size_t((level.height + 3) / 4);
    } else {
      level.rowBytes = size_t(level.width * bpp);
      level.sliceBytes = level.rowBytes * size_t(level.height);
    }
    level.layerBytes = level.sliceBytes * size_t(level.depth);
    level.width256 = float(level.width) * 256.0f;
    level.height256 = float(level.height) * 256.0f;
    level.powerOfTwo =
        std::has_single_bit(unsigned(level.width)) && std::has_single_bit(unsigned(level.height));
    // Each factor is <= 2^14 (2^11 in 3D) and layers <= 2^11, so the product fits int64.
    offset += int64_t(level.layerBytes) * layout.layers;
    layout.levels.push_back(level);
  }
  if (offset > kMaxTextureBytes) {
    throw Error(ErrorCode::LimitExceeded,
                "Texture: total size " + std::to_string(offset) + " bytes (" + std::to_string(desc.width) +
                    "x" + std::to_string(desc.height) + "x" + std::to_string(desc.depth) + ", " +
                    std::to_string(layout.layers) + " layers, " + std::to_string(count) + " levels, " +
                    toString(desc.format) + ") exceeds the limit of " + std::to_string(kMaxTextureBytes));
  }
  layout.bytes = offset;
  return layout;
}

}  // namespace

int Texture::fullMipCount(int width, int height, int depth) {
  int side = std::max({width, height, depth, 1});
  int n = 1;
  while (side > 1) {
    side >>= 1;
    ++n;
  }
  return n;
}

int64_t Texture::requiredBytes(const TextureDesc& desc) { return layoutOf(desc).bytes; }

Texture::Texture(const TextureDesc& desc) {
  Layout layout = layoutOf(desc);  // throws before anything is allocated
  type_ = desc.type;
  format_ = desc.format;
  info_ = &textureFormatInfo(desc.format);
  layers_ = layout.layers;
  levels_ = std::move(layout.levels);
  data_.assign(size_t(layout.bytes), 0);
}

Texture Texture::make1D(TextureFormat format, int width, int levels) {
  return Texture({TextureType::Tex1D, format, width, 1, 1, 1, levels});
}
Texture Texture::make2D(TextureFormat format, int width, int height, int levels) {
  return Texture({TextureType::Tex2D, format, width, height, 1, 1, levels});
}
Texture Texture::make3D(TextureFormat format, int width, int height, int depth, int levels) {
  return Texture({TextureType::Tex3D, format, width, height, depth, 1, levels});
}
Texture Texture::makeCube(TextureFormat format, int size, int levels) {
  return Texture({TextureType::Cube, format, size, size, 1, 1, levels});
}
Texture Texture::make2DArray(TextureFormat format, int width, int height, int layers, int levels) {
  return Texture({TextureType::Tex2DArray, format, width, height, 1, layers, levels});
}

Texture Texture::fromCompressed(const CompressedImage& image) {
  if (image.empty())
    throw Error(ErrorCode::InvalidArgument, "Texture::fromCompressed: empty CompressedImage");
  Texture texture =
      make2D(textureFormatOf(image.format(), image.srgb()), image.width(0), image.height(0), image.levels());
  for (int l = 0; l < image.levels(); ++l) {
    texture.upload(l, image.levelData(l),
                   CompressedImage::levelBytes(image.format(), image.width(l), image.height(l)));
  }
  return texture;
}

size_t Texture::rgba8Bytes() const {
  size_t total = 0;
  for (const TextureLevel& l : levels_) {
    total += size_t(l.width) * size_t(l.height) * size_t(l.depth) * size_t(layers_) * 4u;
  }
  return total;
}

double Texture::storageRatioVsRgba8() const {
  return data_.empty() ? 0.0 : double(rgba8Bytes()) / double(data_.size());
}

const TextureLevel& Texture::level_(int level) const {
  if (level < 0 || level >= levels()) {
    throw Error(ErrorCode::OutOfRange,
                "Texture: level " + std::to_string(level) + " outside [0, " + std::to_string(levels()) + ")");
  }
  return levels_[size_t(level)];
}

void Texture::upload(int level, const void* data, size_t bytes) {
  const TextureLevel& l = level_(level);
  const size_t expected = l.layerBytes * size_t(layers_);
  if (bytes != expected) {
    throw Error(ErrorCode::Mismatch, "Texture::upload: level " + std::to_string(level) + " takes " +
                                         std::to_string(expected) + " bytes, got " + std::to_string(bytes));
  }
  if (bytes != 0) std::memcpy(data_.data() + l.offset, data, bytes);
}

void Texture::upload(int level, int layer, const void* data, size_t bytes) {
  const TextureLevel& l = level_(level);
  // For 3D textures a "layer" is one z slice.
  const int count = type_ == TextureType::Tex3D ? l.depth : layers_;
  const size_t size = type_ == TextureType::Tex3D ? l.sliceBytes : l.layerBytes;
  if (layer < 0 || layer >= count) {
    throw Error(ErrorCode::OutOfRange, "Texture::upload: layer " + std::to_string(layer) + " outside [0, " +
                                           std::to_string(count) + ") of level " + std::to_string(level));
  }
  if (bytes != size) {
    throw Error(ErrorCode::Mismatch, "Texture::upload: a layer of level " + std::to_string(level) +
                                         " takes " + std::to_string(size) + " bytes, got " +
                                         std::to_string(bytes));
  }
  std::memcpy(data_.data() + l.offset + size * size_t(layer), data, bytes);
}

std::span<const uint8_t> Texture::levelData(int level) const {
  const TextureLevel& l = level_(level);
  return {data_.data() + l.offset, l.layerBytes * size_t(layers_)};
}
std::span<uint8_t> Texture::levelData(int level) {
  const TextureLevel& l = level_(level);
  return {data_.data() + l.offset, l.layerBytes * size_t(layers_)};
}

size_t Texture::texelOffset(int level, int x, int y, int z, const char* what) const {
  const TextureLevel& l = level_(level);
  const int zCount = type_ == TextureType::Tex3D ? l.depth : layers_;
  if (x < 0 || x >= l.width || y < 0 || y >= l.height || z < 0 || z >= zCount) {
    throw Error(ErrorCode::OutOfRange, std::string("Texture::") + what + ": texel (" + std::to_string(x) +
                                           ", " + std::to_string(y) + ", " + std::to_string(z) +
                                           ") outside level " + std::to_string(level) + " (" +
                                           std::to_string(l.width) + "x" + std::to_string(l.height) + "x" +
                                           std::to_string(zCount) + ")");
  }
  if (info_->compressed) return l.offset + size_t(z) * l.sliceBytes;  // the layer; x, y are in blocks
  // A 3D slice and a layer are both sliceBytes apart (3D textures have one layer; layers have depth 1).
  return l.offset + size_t(z) * l.sliceBytes + size_t(y) * l.rowBytes +
         size_t(x) * size_t(info_->bytesPerTexel);
}

Vec4f Texture::texel(int level, int x, int y, int z) const {
  if (info_->compressed) {
    const size_t layer = texelOffset(level, x, y, z, "texel");
    return texel::decodeBlockTexel(format_, data_.data() + layer, levels_[size_t(level)].rowBytes, x, y);
  }
  return texel::decode(format_, data_.data() + texelOffset(level, x, y, z, "texel"));
}

void Texture::setTexel(int level, int x, int y, int z, const Vec4f& value) {
  if (info_->compressed) {
    throw Error(ErrorCode::Unsupported, std::string("Texture::setTexel: format ") + toString(format_) +
                                            " is block-compressed; upload whole levels of blocks instead");
  }
  texel::encode(format_, value, data_.data() + texelOffset(level, x, y, z, "setTexel"));
}

namespace {

// Averages `count` source texels of `format` into `dst` by `filter` (see MipmapFilter).
void averageTexels(TextureFormat format, MipmapFilter filter, const uint8_t* const* src, int count,
                   uint8_t* dst) {
  const TextureFormatInfo& info = textureFormatInfo(format);
  if (filter == MipmapFilter::TruncatingBox8) {
    for (int c = 0; c < info.channels; ++c) {
      int sum = 0;
      for (int i = 0; i < count; ++i) sum += src[i][c];
      dst[c] = uint8_t(sum / count);
    }
    return;
  }
  const auto roundedMean = [count](uint32_t sum) { return (sum + uint32_t(count) / 2u) / uint32_t(count); };
  switch (format) {
    case TextureFormat::R8_UNorm:
    case TextureFormat::RG8_UNorm:
    case TextureFormat::RGBA8_UNorm:
      for (int c = 0; c < info.channels; ++c) {
        uint32_t sum = 0;
        for (int i = 0; i < count; ++i) sum += src[i][c];
        dst[c] = uint8_t(roundedMean(sum));
      }
      return;
    case TextureFormat::SRGB8_A8: {
      for (int c = 0; c < 3; ++c) {
        float sum = 0.0f;
        for (int i = 0; i < count; ++i) sum += texel::kSrgbToLinear[src[i][c]];
        dst[c] = texel::linearToSrgb8(sum / float(count));
      }
      uint32_t sum = 0;
      for (int i = 0; i < count; ++i) sum += src[i][3];
      dst[3] = uint8_t(roundedMean(sum));
      return;
    }
    case TextureFormat::D16_UNorm: {
      uint32_t sum = 0;
      for (int i = 0; i < count; ++i) {
        uint16_t v;
        std::memcpy(&v, src[i], 2);
        sum += v;
      }
      const uint16_t v = uint16_t(roundedMean(sum));
      std::memcpy(dst, &v, 2);
      return;
    }
    case TextureFormat::D24_UNorm: {
      uint64_t sum = 0;
      for (int i = 0; i < count; ++i) {
        uint32_t v;
        std::memcpy(&v, src[i], 4);
        sum += v & 0xffffffu;
      }
      const uint32_t v = uint32_t((sum + uint64_t(count) / 2u) / uint64_t(count));
      std::memcpy(dst, &v, 4);
      return;
    }
    default: {  // float formats: decode, average in float, encode
      Vec4f sum(0.0f);
      for (int i = 0; i < count; ++i) sum = sum + texel::decode(format, src[i]);
      texel::encode(format, sum / float(count), dst);
      return;
    }
  }
}

}  // namespace

void Texture::generateMipmaps(MipmapFilter filter) {
  if (info_->compressed) {
    throw Error(ErrorCode::Unsupported, std::string("Texture::generateMipmaps: format ") + toString(format_) +
                                            " is block-compressed; its mip levels must be supplied "
                                            "(upload each level's blocks, as a DDS file's mip chain)");
  }
  if (filter == MipmapFilter::TruncatingBox8 && !info_->eightBit) {
    invalid(std::string("generateMipmaps: filter TruncatingBox8 needs an 8-bit format, not ") +
            toString(format_));
  }
  if (filter != MipmapFilter::Box && filter != MipmapFilter::TruncatingBox8) {
    invalid("generateMipmaps: filter " + std::to_string(int(filter)) + " is not a MipmapFilter");
  }
  const size_t bpp = size_t(info_->bytesPerTexel);
  for (int l = 1; l < levels(); ++l) {
    const TextureLevel& s = levels_[size_t(l - 1)];
    const TextureLevel& d = levels_[size_t(l)];
    const int nx = s.width >= 2 ? 2 : 1, ny = s.height >= 2 ? 2 : 1, nz = s.depth >= 2 ? 2 : 1;
    for (int layer = 0; layer < layers_; ++layer) {
      const uint8_t* srcBase = data_.data() + s.offset + s.layerBytes * size_t(layer);
      uint8_t* dstBase = data_.data() + d.offset + d.layerBytes * size_t(layer);
      for (int z = 0; z < d.depth; ++z) {
        for (int y = 0; y < d.height; ++y) {
          for (int x = 0; x < d.width; ++x) {
            const uint8_t* src[8];
            int count = 0;
            for (int k = 0; k < nz; ++k) {
              for (int j = 0; j < ny; ++j) {
                for (int i = 0; i < nx; ++i) {
                  src[count++] = srcBase + size_t(2 * z + k) * s.sliceBytes + size_t(2 * y + j) * s.rowBytes +
                                 size_t(2 * x + i) * bpp;
                }
              }
            }
            averageTexels(format_, filter, src, count,
                          dstBase + size_t(z) * d.sliceBytes + size_t(y) * d.rowBytes + size_t(x) * bpp);
          }
        }
      }
    }
  }
}

}  // namespace tessera
