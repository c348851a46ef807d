// DDS (DirectDraw Surface) files: 2D textures with their mip chains, BC1/BC2/BC3 compressed or
// uncompressed (docs/adr/0006-texture-compression.md).
//
// Layout read (Microsoft "DDS file layout", "DDS_HEADER", "DDS_PIXELFORMAT", "DDS_HEADER_DXT10"):
//   "DDS " magic (4 bytes) | DDS_HEADER (124 bytes, dwSize = 124, containing a 32-byte DDS_PIXELFORMAT
//   at offset 72) | DDS_HEADER_DXT10 (20 bytes, only when ddspf has DDPF_FOURCC and dwFourCC = "DX10")
//   | level 0, level 1, ... of the main surface, each level tightly packed.
// Accepted pixel formats:
//   DDPF_FOURCC "DXT1" / "DXT3" / "DXT5" (also "DXT2" / "DXT4", the premultiplied-alpha variants,
//       decoded as DXT3 / DXT5 without un-premultiplying);
//   DX10 header with DXGI_FORMAT_BC1/BC2/BC3_UNORM (71, 74, 77) or _UNORM_SRGB (72, 75, 78),
//       R8G8B8A8_UNORM(_SRGB) (28, 29) and B8G8R8A8_UNORM(_SRGB) (87, 91), resource dimension
//       TEXTURE2D and array size 1;
//   uncompressed DDPF_RGB / DDPF_LUMINANCE / DDPF_ALPHA (with or without DDPF_ALPHAPIXELS) of 8, 16, 24
//       or 32 bits per pixel, each channel given by a contiguous bit mask (1 to 32 bits wide) and
//       rescaled to 8 bits with rounding, (v * 255 + max / 2) / max; a missing colour mask reads 0 (or
//       the luminance), a missing alpha mask reads 255. Rows are (width * bits + 7) / 8 bytes with no
//       padding (the pitch that Microsoft's documentation prescribes; dwPitchOrLinearSize is not
//       trusted, as many writers fill it wrongly).
// Not accepted (Unsupported): cube maps, volume textures, texture arrays, and other formats.
// dwMipMapCount is honoured when DDSD_MIPMAPCOUNT is set and nonzero, else the file has 1 level.
//
// Every size is checked before any allocation: dwSize, the sides (1 to kMaxImageSide, at most
// kMaxImagePixels texels), the mip count (at most floor(log2(max(width, height))) + 1) and the bytes
// the levels need against the bytes the file holds. Bytes after the last level are ignored. Errors are
// tessera::Error naming the file and the field: Io (cannot open or read), Format (malformed or
// truncated), LimitExceeded (sizes above the limits), Unsupported (valid DDS of a kind not handled).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <tessera/image/image.hpp>
#include <tessera/texture/compressed.hpp>

namespace tessera {

struct DdsTexture {
  bool compressed = false;     // true: `blocks` holds the levels; false: `levels` does
  CompressedImage blocks;      // BC1/BC2/BC3 files, kept compressed
  std::vector<Image8> levels;  // uncompressed files, converted to RGBA8, level 0 first
  bool srgb = false;           // a DX10 _SRGB format: the stored values are sRGB-encoded

  int width() const { return compressed ? blocks.width(0) : levels.empty() ? 0 : levels[0].width; }
  int height() const { return compressed ? blocks.height(0) : levels.empty() ? 0 : levels[0].height; }
  int levelCount() const { return compressed ? blocks.levels() : static_cast<int>(levels.size()); }
  // Level `level` as RGBA8: decoded from the blocks, or a copy of the uncompressed level.
  Image8 decodeLevel(int level) const;
};

// A 2D Texture of every level (texture.hpp): BC files kept compressed through Texture::fromCompressed
// (format BCn_UNorm, BCn_SRGB for the DX10 _SRGB formats; sampling decodes texels on demand; use
// toTexture(dds.blocks) for a decompressed RGBA8 copy), uncompressed ones uploaded as RGBA8_UNorm
// (SRGB8_A8 for the DX10 _SRGB formats). Row 0 of the file is texture row 0.
Texture toTexture(const DdsTexture& dds);

// Reads the DDS file at `path`.
DdsTexture readDds(const std::string& path);
// Parses a DDS held in memory; `name` stands for the file in error messages.
DdsTexture decodeDds(const uint8_t* data, size_t size, const std::string& name);

}  // namespace tessera
