// Texture objects: 1D, 2D, 3D, cube-map and 2D-array images with their mip levels, in one of the
// formats of format.hpp. Sampled with the functions of sample.hpp through a Sampler (sampler.hpp).
//
// Sizes: level l is max(1, width >> l) x max(1, height >> l) x max(1, depth >> l) (depth only for 3D;
// array layers and the 6 cube faces do not shrink), OpenGL's rule for every size, power of two or not.
// A full chain has floor(log2(max side)) + 1 levels.
//
// Memory layout of a level: layers (or cube faces, in the order +X -X +Y -Y +Z -Z) one after another,
// each slices (3D) of rows; row 0 is the t = 0 row (the first row uploaded, as glTexImage*), texels
// left to right from s = 0; no padding. The levels follow each other, level 0 first.
//
// Limits (checked before any memory is allocated; tessera::Error(LimitExceeded) names the dimension):
// 16384 texels per side for 1D, 2D, cube and array textures, 2048 per side for 3D, 2048 array layers,
// and kMaxTextureBytes (1 GiB) for all levels together. Bad arguments (sizes < 1, a cube that is not
// square, a depth format for a 3D texture, a level count above the full chain) throw InvalidArgument
// naming the field.
//
// Block-compressed formats (BC1/BC2/BC3, format.hpp): only 2D, cube and 2D-array textures (1D and 3D
// throw InvalidArgument). A level's layer is ceil(w / 4) x ceil(h / 4) blocks, block rows top to bottom
// (the layout of compressed.hpp and of a DDS file), so rowBytes is the bytes of one row of blocks. The
// levels must be supplied by upload() (or fromCompressed()): generateMipmaps() and setTexel() throw
// Unsupported. Sampling decodes only the texels it reads, as the same levels stored as RGBA8_UNorm
// (SRGB8_A8 for the _SRGB formats) would sample.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <tessera/math/vec.hpp>
#include <tessera/texture/compressed.hpp>
#include <tessera/texture/format.hpp>

namespace tessera {

enum class TextureType : uint8_t { Tex1D, Tex2D, Tex3D, Cube, Tex2DArray };
// Cube faces, as layers 0..5 of a cube texture (GL_TEXTURE_CUBE_MAP_POSITIVE_X + i, Vulkan's order).
enum class CubeFace : uint8_t { PositiveX, NegativeX, PositiveY, NegativeY, PositiveZ, NegativeZ };

constexpr int kMaxTextureSize = 16384;                  // per side, 1D / 2D / cube / 2D array
constexpr int kMaxTexture3DSize = 2048;                 // per side, 3D
constexpr int kMaxTextureLayers = 2048;                 // 2D array layers
constexpr int64_t kMaxTextureBytes = int64_t{1} << 30;  // all levels, all layers
constexpr int kMaxTextureLevels = 15;                   // log2(16384) + 1

const char* toString(TextureType type);

// How generateMipmaps() makes level l + 1 from level l. Each texel (x, y, z) of level l + 1 takes the
// texels (2x + i, 2y + j, 2z + k), i, j, k in {0, 1}, of level l that exist: all 4 (8 in 3D) when
// that side of level l is >= 2, only i = 0 (j = 0, k = 0) along a side of 1. With the floor sizes
// above, an odd side 2n + 1 halves to n, so its last row / column of texels does not reach the next
// level (the plain 2x2 box of OpenGL implementations; a polyphase NPOT filter is not done).
enum class MipmapFilter : uint8_t {
  // The average of the texels, rounded to nearest: 8- and 16-bit UNorm channels as integers,
  // (sum + count / 2) / count; sRGB colour channels decoded to linear, averaged in float and
  // re-encoded (alpha is linear); float formats averaged in float (sum / count) and rounded to the
  // format (binary16 to nearest even).
  Box,
  // WORKLOADS.md W3: per byte, (a + b + c + d) >> 2, i.e. sum / count rounded down, on the stored
  // bytes (sRGB bytes included, undecoded). Only for the 8-bit formats (else InvalidArgument).
  TruncatingBox8,
};

struct TextureDesc {
  TextureType type = TextureType::Tex2D;
  TextureFormat format = TextureFormat::RGBA8_UNorm;
  int width = 1;
  int height = 1;  // 1 for 1D; equal to width for cube maps
  int depth = 1;   // 3D only
  int layers = 1;  // 2D arrays only (cube maps have 6 faces implicitly)
  int levels = 1;  // mip levels; 0 = the full chain
};

// Where one level lives in Texture::data(), and its size.
struct TextureLevel {
  int width = 0, height = 0, depth = 0;
  size_t offset = 0;      // bytes from data() to the level's first texel
  size_t rowBytes = 0;    // width * bytesPerTexel; BC formats: ceil(width / 4) * blockBytes (a block row)
  size_t sliceBytes = 0;  // rowBytes * height; BC formats: rowBytes * ceil(height / 4)
  size_t layerBytes = 0;  // sliceBytes * depth
  // Derived from the size once, for the samplers' fixed-point addressing (sample.hpp): 256 width and
  // 256 height as floats (exact), and whether both sides are powers of two.
  float width256 = 0, height256 = 0;
  bool powerOfTwo = false;
};

class Texture {
 public:
  // Allocates every level (zero-filled) after validating `desc` (see the header comment).
  explicit Texture(const TextureDesc& desc);
  static Texture make1D(TextureFormat format, int width, int levels = 1);
  static Texture make2D(TextureFormat format, int width, int height, int levels = 1);
  static Texture make3D(TextureFormat format, int width, int height, int depth, int levels = 1);
  static Texture makeCube(TextureFormat format, int size, int levels = 1);
  static Texture make2DArray(TextureFormat format, int width, int height, int layers, int levels = 1);
  // A 2D texture holding `image`'s blocks as they are (every level, no decoding): format BCn_SRGB when
  // image.srgb(), else BCn_UNorm. Block row 0 is texture row 0, t = 0 (Direct3D's convention, as
  // toTexture). Throws InvalidArgument for an empty image and what the constructor throws.
  static Texture fromCompressed(const CompressedImage& image);

  // floor(log2(max(width, height, depth))) + 1.
  static int fullMipCount(int width, int height = 1, int depth = 1);
  // Bytes of all levels of `desc`, computed without allocating; throws as the constructor does.
  static int64_t requiredBytes(const TextureDesc& desc);

  TextureType type() const { return type_; }
  TextureFormat format() const { return format_; }
  const TextureFormatInfo& formatInfo() const { return *info_; }
  int levels() const { return int(levels_.size()); }
  int layers() const { return layers_; }  // 1, the array's layers, or 6 for a cube
  int width(int level = 0) const { return level_(level).width; }
  int height(int level = 0) const { return level_(level).height; }
  int depth(int level = 0) const { return level_(level).depth; }
  // Throws OutOfRange for a level outside [0, levels()).
  const TextureLevel& level(int level) const { return level_(level); }
  // Unchecked, for the sampling functions (level in range).
  const TextureLevel& levelUnchecked(int level) const { return levels_[size_t(level)]; }
  const uint8_t* data() const { return data_.data(); }
  size_t sizeBytes() const { return data_.size(); }
  bool compressed() const { return info_->compressed; }
  // Bytes the same levels and layers take as RGBA8 (4 per texel, no padding), and sizeBytes() against
  // it: 1 for RGBA8, 8 for BC1 and 4 for BC2 / BC3 when every level's sides are multiples of 4 (less
  // when padding blocks are stored).
  size_t rgba8Bytes() const;
  double storageRatioVsRgba8() const;

  // Copies a whole level (every layer / face / slice: layerBytes * layers() bytes), or one layer of it
  // (a cube face, an array layer, or for 3D the slice z = layer). Throws OutOfRange for a bad level or
  // layer and Mismatch when `bytes` is not the exact size.
  void upload(int level, const void* data, size_t bytes);
  void upload(int level, int layer, const void* data, size_t bytes);
  template <class T> void upload(int level, std::span<const T> data) {
    upload(level, data.data(), data.size_bytes());
  }
  std::span<const uint8_t> levelData(int level) const;
  std::span<uint8_t> levelData(int level);

  // One texel, decoded / encoded as format.hpp says; z is the layer, face or 3D slice. OutOfRange
  // outside the level. setTexel on a BC format throws Unsupported.
  Vec4f texel(int level, int x, int y = 0, int z = 0) const;
  void setTexel(int level, int x, int y, int z, const Vec4f& value);

  // Fills levels 1..levels()-1 from level 0 (see MipmapFilter). BC formats throw Unsupported: their
  // levels must be supplied (as in DDS files).
  void generateMipmaps(MipmapFilter filter = MipmapFilter::Box);

 private:
  const TextureLevel& level_(int level) const;
  size_t texelOffset(int level, int x, int y, int z, const char* what) const;

  TextureType type_;
  TextureFormat format_;
  const TextureFormatInfo* info_;
  int layers_;
  std::vector<TextureLevel> levels_;
  std::vector<uint8_t> data_;
};

}  // namespace tessera
