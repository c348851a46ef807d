// DDS parsing (the rules are in include/tessera/texture/dds.hpp). Every field is read through bounds-
// checked helpers from a byte span; nothing is allocated until the whole layout has been checked against
// the file size and the limits.
#include <sys/stat.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <tessera/core/error.hpp>
#include <tessera/texture/dds.hpp>
#include <tessera/texture/texture.hpp>

#include "image/file.hpp"

namespace tessera {
namespace {

constexpr uint32_t kMagic = 0x20534444u;  // "DDS " little-endian
constexpr size_t kHeaderOffset = 4, kHeaderBytes = 124, kPixelFormatOffset = 72, kDx10Bytes = 20;

// DDS_HEADER.dwFlags, DDS_PIXELFORMAT.dwFlags and dwCaps2 bits (Microsoft's ddraw.h / dds.h values).
constexpr uint32_t kDdsdMipMapCount = 0x20000u;
constexpr uint32_t kDdpfAlphaPixels = 0x1u, kDdpfAlpha = 0x2u, kDdpfFourCc = 0x4u, kDdpfRgb = 0x40u,
                   kDdpfLuminance = 0x20000u;
constexpr uint32_t kCaps2Cubemap = 0x200u, kCaps2Volume = 0x200000u;
constexpr uint32_t kDimensionTexture2d = 3, kMiscTextureCube = 0x4u;

constexpr uint32_t fourCc(const char (&s)[5]) {
  return uint32_t{static_cast<uint8_t>(s[0])} | uint32_t{static_cast<uint8_t>(s[1])} << 8 |
         uint32_t{static_cast<uint8_t>(s[2])} << 16 | uint32_t{static_cast<uint8_t>(s[3])} << 24;
}

std::string fourCcText(uint32_t v) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((v >> (8 * i)) & 0xff);
    s += (c >= 32 && c < 127) ? c : '?';
  }
  char hex[16];
  std::snprintf(hex, sizeof hex, " (0x%08x)", v);
  return "'" + s + "'" + hex;
}

uint32_t le32(const uint8_t* p) {
  return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
}

// The header fields this parser uses, by name, for the messages.
struct Header {
  uint32_t size, flags, height, width, depth, mipMapCount, caps2;
  uint32_t pfSize, pfFlags, pfFourCc, pfBitCount, pfMask[4];  // R, G, B, A
};

Header readHeader(const uint8_t* h) {
  Header r{};
  r.size = le32(h);
  r.flags = le32(h + 4);
  r.height = le32(h + 8);
  r.width = le32(h + 12);
  r.depth = le32(h + 20);
  r.mipMapCount = le32(h + 24);
  const uint8_t* pf = h + kPixelFormatOffset;
  r.pfSize = le32(pf);
  r.pfFlags = le32(pf + 4);
  r.pfFourCc = le32(pf + 8);
  r.pfBitCount = le32(pf + 12);
  for (int i = 0; i < 4; ++i) r.pfMask[i] = le32(pf + 16 + 4 * i);
  r.caps2 = le32(h + 108);
  return r;
}

[[noreturn]] void fail(ErrorCode code, const std::string& name, const std::string& what) {
  throw Error(code, name + ": " + what);
}

std::string field(const char* fieldName, uint64_t value) {
  return std::string("header field ") + fieldName + " is " + std::to_string(value);
}

// One channel of an uncompressed pixel format: a contiguous bit mask.
struct Channel {
  bool present = false;
  int shift = 0;
  uint64_t max = 0;  // (1 << bits) - 1
};

Channel channelOf(uint32_t mask, uint32_t bitCount, const char* maskName, const std::string& name) {
  Channel c;
  if (mask == 0) return c;
  if (bitCount < 32 && (uint64_t{mask} >> bitCount) != 0) {
    char text[64];
    std::snprintf(text, sizeof text, "0x%08x", mask);
    fail(ErrorCode::Format, name,
         std::string("header field ddspf.") + maskName + " is " + text +
             ", which has bits above dwRGBBitCount = " + std::to_string(bitCount));
  }
  c.present = true;
  c.shift = std::countr_zero(mask);
  const int bits = std::popcount(mask);
  c.max = (uint64_t{1} << bits) - 1;
  if ((uint64_t{mask} >> c.shift) != c.max) {
    char text[64];
    std::snprintf(text, sizeof text, "0x%08x", mask);
    fail(ErrorCode::Unsupported, name,
         std::string("header field ddspf.") + maskName + " is " + text + ", not a contiguous run of bits");
  }
  return c;
}

uint8_t extract(const Channel& c, uint32_t pixel, uint8_t missing) {
  if (!c.present) return missing;
  const uint64_t v = (uint64_t{pixel} >> c.shift) & c.max;
  return static_cast<uint8_t>((v * 255 + c.max / 2) / c.max);
}

enum class Kind { Bc, Uncompressed };

struct Layout {
  Kind kind = Kind::Uncompressed;
  BcFormat bc = BcFormat::Bc1;
  bool srgb = false;
  uint32_t bitCount = 32;
  uint32_t masks[4] = {};  // R, G, B, A
  bool luminance = false;  // R = G = B from masks[0]
  std::string description;
};

void setMasks(Layout& l, uint32_t r, uint32_t g, uint32_t b, uint32_t a) {
  l.masks[0] = r;
  l.masks[1] = g;
  l.masks[2] = b;
  l.masks[3] = a;
}

// The DX10 header's format.
void readDx10(const uint8_t* d, Layout& l, const std::string& name) {
  const uint32_t format = le32(d), dimension = le32(d + 4), misc = le32(d + 8), arraySize = le32(d + 12);
  if (misc & kMiscTextureCube)
    fail(ErrorCode::Unsupported, name, "cube maps are not supported (DX10 miscFlag)");
  if (dimension != kDimensionTexture2d) {
    fail(ErrorCode::Unsupported, name,
         "DX10 header field resourceDimension is " + std::to_string(dimension) +
             "; only 3 (DDS_DIMENSION_TEXTURE2D) is supported");
  }
  if (arraySize == 0) fail(ErrorCode::Format, name, "DX10 header field arraySize is 0, expected at least 1");
  if (arraySize != 1) {
    fail(
        ErrorCode::Unsupported, name,
        "DX10 header field arraySize is " + std::to_string(arraySize) + "; texture arrays are not supported");
  }
  l.description = "DXGI format " + std::to_string(format);
  switch (format) {
    case 71:
    case 72:
      l.kind = Kind::Bc;
      l.bc = BcFormat::Bc1;
      l.srgb = format == 72;
      return;
    case 74:
    case 75:
      l.kind = Kind::Bc;
      l.bc = BcFormat::Bc2;
      l.srgb = format == 75;
      return;
    case 77:
    case 78:
      l.kind = Kind::Bc;
      l.bc = BcFormat::Bc3;
      l.srgb = format == 78;
      return;
    case 28:
    case 29:
      setMasks(l, 0xffu, 0xff00u, 0xff0000u, 0xff000000u);
      l.srgb = format == 29;
      return;
    case 87:
    case 91:
      setMasks(l, 0xff0000u, 0xff00u, 0xffu, 0xff000000u);
      l.srgb = format == 91;
      return;
    default:
      fail(ErrorCode::Unsupported, name,
           "DX10 header field dxgiFormat is " + std::to_string(format) +
               "; supported: BC1/BC2/BC3_UNORM(_SRGB) 71/72/74/75/77/78, R8G8B8A8 28/29, B8G8R8A8 87/91");
  }
}

DdsTexture parse(const uint8_t* data, size_t size, const std::string& name) {
  if (size < 4) fail(ErrorCode::Format, name, "truncated: " + std::to_string(size) + " bytes, no DDS magic");
  if (le32(data) != kMagic)
    fail(ErrorCode::Format, name, "not a DDS file (the first 4 bytes are not \"DDS \")");
  if (size < kHeaderOffset + kHeaderBytes) {
    fail(ErrorCode::Format, name,
         "truncated: the DDS_HEADER needs 128 bytes, the file has " + std::to_string(size));
  }
  const Header h = readHeader(data + kHeaderOffset);
  if (h.size != kHeaderBytes) fail(ErrorCode::Format, name, field("dwSize", h.size) + ", expected 124");
  if (h.pfSize != 32) fail(ErrorCode::Format, name, field("ddspf.dwSize", h.pfSize) + ", expected 32");
  if (h.width == 0) fail(ErrorCode::Format, name, field("dwWidth", 0) + ", expected at least 1");
  if (h.height == 0) fail(ErrorCode::Format, name, field("dwHeight", 0) + ", expected at least 1");
  if (h.width > static_cast<uint32_t>(kMaxImageSide)) {
    fail(ErrorCode::LimitExceeded, name,
         field("dwWidth", h.width) + ", above the limit of " + std::to_string(kMaxImageSide));
  }
  if (h.height > static_cast<uint32_t>(kMaxImageSide)) {
    fail(ErrorCode::LimitExceeded, name,
         field("dwHeight", h.height) + ", above the limit of " + std::to_string(kMaxImageSide));
  }
  if (uint64_t{h.width} * h.height > static_cast<uint64_t>(kMaxImagePixels)) {
    fail(ErrorCode::LimitExceeded, name,
         "size " + std::to_string(h.width) + "x" + std::to_string(h.height) + " is above the limit of " +
             std::to_string(kMaxImagePixels) + " pixels");
  }
  if (h.caps2 & kCaps2Cubemap) fail(ErrorCode::Unsupported, name, "cube maps are not supported (dwCaps2)");
  if ((h.caps2 & kCaps2Volume) || h.depth > 1) {
    fail(ErrorCode::Unsupported, name, "volume textures are not supported (dwCaps2 / dwDepth)");
  }
  const int width = static_cast<int>(h.width), height = static_cast<int>(h.height);
  const int most = CompressedImage::maxLevels(width, height);
  int levels = 1;
  if ((h.flags & kDdsdMipMapCount) && h.mipMapCount != 0) {
    if (h.mipMapCount > static_cast<uint32_t>(most)) {
      fail(ErrorCode::Format, name,
           field("dwMipMapCount", h.mipMapCount) +
               ", more than log2(max(width, height)) + 1 = " + std::to_string(most));
    }
    levels = static_cast<int>(h.mipMapCount);
  }

  Layout layout;
  size_t offset = kHeaderOffset + kHeaderBytes;
  if (h.pfFlags & kDdpfFourCc) {
    switch (h.pfFourCc) {
      case fourCc("DXT1"):
        layout.kind = Kind::Bc;
        layout.bc = BcFormat::Bc1;
        break;
      case fourCc("DXT2"):
      case fourCc("DXT3"):
        layout.kind = Kind::Bc;
        layout.bc = BcFormat::Bc2;
        break;
      case fourCc("DXT4"):
      case fourCc("DXT5"):
        layout.kind = Kind::Bc;
        layout.bc = BcFormat::Bc3;
        break;
      case fourCc("DX10"):
        if (size < offset + kDx10Bytes) {
          fail(
              ErrorCode::Format, name,
              "truncated: the DDS_HEADER_DXT10 needs 148 bytes in all, the file has " + std::to_string(size));
        }
        readDx10(data + offset, layout, name);
        offset += kDx10Bytes;
        break;
      default:
        fail(ErrorCode::Unsupported, name,
             "header field ddspf.dwFourCC is " + fourCcText(h.pfFourCc) +
                 "; supported: 'DXT1', 'DXT2', 'DXT3', 'DXT4', 'DXT5', 'DX10'");
    }
    if (layout.description.empty()) layout.description = fourCcText(h.pfFourCc);
  } else if (h.pfFlags & (kDdpfRgb | kDdpfLuminance | kDdpfAlpha)) {
    if (h.pfBitCount != 8 && h.pfBitCount != 16 && h.pfBitCount != 24 && h.pfBitCount != 32) {
      fail(ErrorCode::Unsupported, name,
           field("ddspf.dwRGBBitCount", h.pfBitCount) + "; supported: 8, 16, 24, 32");
    }
    layout.bitCount = h.pfBitCount;
    const bool alpha = (h.pfFlags & (kDdpfAlphaPixels | kDdpfAlpha)) != 0;
    if (h.pfFlags & kDdpfRgb) {
      setMasks(layout, h.pfMask[0], h.pfMask[1], h.pfMask[2], alpha ? h.pfMask[3] : 0);
    } else if (h.pfFlags & kDdpfLuminance) {
      layout.luminance = true;
      setMasks(layout, h.pfMask[0], 0, 0, alpha ? h.pfMask[3] : 0);
    } else {
      setMasks(layout, 0, 0, 0, h.pfMask[3]);
      if (h.pfMask[3] == 0)
        fail(ErrorCode::Format, name, "header field ddspf.dwABitMask is 0 in a DDPF_ALPHA format");
    }
    layout.description = std::to_string(h.pfBitCount) + "-bit uncompressed";
  } else {
    char text[32];
    std::snprintf(text, sizeof text, "0x%08x", h.pfFlags);
    fail(ErrorCode::Unsupported, name,
         std::string("header field ddspf.dwFlags is ") + text +
             ": neither DDPF_FOURCC, DDPF_RGB, DDPF_LUMINANCE nor DDPF_ALPHA");
  }

  // The bytes every level needs, against the bytes the file holds (sizes <= 2^28 texels: no overflow).
  uint64_t need = 0;
  for (int l = 0; l < levels; ++l) {
    const int w = std::max(1, width >> l), hh = std::max(1, height >> l);
    need += layout.kind == Kind::Bc
                ? CompressedImage::levelBytes(layout.bc, w, hh)
                : (uint64_t{static_cast<uint32_t>(w)} * layout.bitCount + 7) / 8 * static_cast<uint64_t>(hh);
  }
  const uint64_t have = size - offset;
  if (have < need) {
    fail(ErrorCode::Format, name,
         "truncated: " + std::to_string(levels) + " level(s) of " + std::to_string(width) + "x" +
             std::to_string(height) + " " + layout.description + " need " + std::to_string(need) +
             " bytes after the header, the file has " + std::to_string(have));
  }

  DdsTexture out;
  out.srgb = layout.srgb;
  const uint8_t* pixels = data + offset;
  if (layout.kind == Kind::Bc) {
    out.compressed = true;
    out.blocks =
        CompressedImage(layout.bc, width, height, levels,
                        std::vector<uint8_t>(pixels, pixels + static_cast<size_t>(need)), layout.srgb);
    return out;
  }
  Channel ch[4];
  const char* maskNames[4] = {"dwRBitMask", "dwGBitMask", "dwBBitMask", "dwABitMask"};
  for (int c = 0; c < 4; ++c) ch[c] = channelOf(layout.masks[c], layout.bitCount, maskNames[c], name);
  const size_t bytesPerPixel = layout.bitCount / 8;
  for (int l = 0; l < levels; ++l) {
    const int w = std::max(1, width >> l), hh = std::max(1, height >> l);
    Image8 image(w, hh);
    for (size_t i = 0; i < static_cast<size_t>(w) * static_cast<size_t>(hh); ++i) {
      uint32_t v = 0;
      for (size_t b = 0; b < bytesPerPixel; ++b) v |= uint32_t{pixels[b]} << (8 * b);
      pixels += bytesPerPixel;
      uint8_t* dst = image.rgba.data() + 4 * i;
      dst[0] = extract(ch[0], v, 0);
      dst[1] = layout.luminance ? dst[0] : extract(ch[1], v, 0);
      dst[2] = layout.luminance ? dst[0] : extract(ch[2], v, 0);
      dst[3] = extract(ch[3], v, 255);
    }
    out.levels.push_back(std::move(image));
  }
  return out;
}

}  // namespace

Image8 DdsTexture::decodeLevel(int level) const {
  if (compressed) return blocks.decodeLevel(level);
  if (level < 0 || level >= static_cast<int>(levels.size())) {
    throw Error(ErrorCode::OutOfRange, "DdsTexture: level " + std::to_string(level) + " of a texture with " +
                                           std::to_string(levels.size()) + " levels");
  }
  return levels[static_cast<size_t>(level)];
}

Texture toTexture(const DdsTexture& dds) {
  if (dds.compressed) return Texture::fromCompressed(dds.blocks);  // kept compressed
  if (dds.levels.empty()) throw Error(ErrorCode::InvalidArgument, "toTexture: empty DdsTexture");
  Texture texture =
      Texture::make2D(dds.srgb ? TextureFormat::SRGB8_A8 : TextureFormat::RGBA8_UNorm, dds.levels[0].width,
                      dds.levels[0].height, static_cast<int>(dds.levels.size()));
  for (size_t l = 0; l < dds.levels.size(); ++l) {
    texture.upload(static_cast<int>(l), dds.levels[l].rgba.data(), dds.levels[l].rgba.size());
  }
  return texture;
}

DdsTexture decodeDds(const uint8_t* data, size_t size, const std::string& name) {
  if (!data && size != 0) throw Error(ErrorCode::InvalidArgument, name + ": null DDS data");
  return parse(data, size, name);
}

DdsTexture readDds(const std::string& path) {
  const image::FileHandle handle = image::openForReading(path);
  std::FILE* file = handle.get();
  struct stat st {};
  if (::fstat(::fileno(file), &st) != 0 || !S_ISREG(st.st_mode)) {
    throw Error(ErrorCode::Io, path + ": not a regular file");
  }
  // The largest valid DDS: header + DX10 + a 2^28-texel RGBA8 chain (< 4/3 of 1 GiB). Refuse larger files
  // before reading them into memory.
  const uint64_t most = 148 + (uint64_t{kMaxImagePixels} * 4) * 4 / 3 + 4096;
  if (static_cast<uint64_t>(st.st_size) > most) {
    throw Error(ErrorCode::LimitExceeded, path + ": file is " + std::to_string(st.st_size) +
                                              " bytes, more than any DDS within the limits (" +
                                              std::to_string(most) + ")");
  }
  std::vector<uint8_t> bytes(static_cast<size_t>(st.st_size));
  if (!bytes.empty() && std::fread(bytes.data(), 1, bytes.size(), file) != bytes.size()) {
    throw Error(ErrorCode::Io, path + ": read failed: " +
                                   (std::ferror(file) ? std::strerror(errno) : "file shrank while reading"));
  }
  return parse(bytes.data(), bytes.size(), path);
}

}  // namespace tessera
