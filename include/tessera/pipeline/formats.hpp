// Formats of vertex attributes, indices and render targets.
#pragma once

#include <cstdint>

namespace tessera {

// Vertex attribute formats. Normalised formats map to [0, 1] (UNorm) or
// [-1, 1] (SNorm, max(c / 127, -1) as Vulkan and OpenGL 4.2+). Missing
// components read as 0, and w as 1 (OpenGL's default (0, 0, 0, 1)).
enum class VertexFormat : uint8_t {
  Float1,
  Float2,
  Float3,
  Float4,
  UNorm8x4,
  SNorm8x4,
  UInt8x4,
  UNorm16x2,
  UNorm16x4,
  SNorm16x2,
  SNorm16x4,
  Int32x1,
  Int32x2,
  Int32x3,
  Int32x4,  // converted to float, not normalised
  UInt32x1,
  UInt32x2,
  UInt32x3,
  UInt32x4,
};
// Bytes one attribute of `format` occupies; 0 for an invalid value.
uint32_t vertexFormatSize(VertexFormat format);
int vertexFormatComponents(VertexFormat format);
const char* toString(VertexFormat format);

enum class IndexType : uint8_t { UInt8, UInt16, UInt32 };
uint32_t indexTypeSize(IndexType type);

// Colour target formats, stored row by row, top row first.
enum class ColorFormat : uint8_t {
  RGBA8_UNorm,   // 4 x 8 bit, stored as round(255 * clamp(c, 0, 1))
  RGBA32_Float,  // 4 x 32-bit float, stored as is
  R32_Float,     // 1 x 32-bit float (g, b read as 0, a as 1)
};
uint32_t colorFormatSize(ColorFormat format);
bool isNormalized(ColorFormat format);
const char* toString(ColorFormat format);

// Depth/stencil formats. Fixed-point depth stores round(z * (2^n - 1)).
enum class DepthFormat : uint8_t {
  D16_UNorm,
  D24_UNorm_S8_UInt,
  D32_Float,
  D32_Float_S8_UInt,
};
bool hasStencil(DepthFormat format);
int depthBits(DepthFormat format);  // 16, 24 or 32
const char* toString(DepthFormat format);

}  // namespace tessera
