#include <tessera/pipeline/formats.hpp>

namespace tessera {

namespace {
struct VertexFormatInfo {
  const char* name;
  uint32_t size;
  int components;
};
// Indexed by VertexFormat.
constexpr VertexFormatInfo kVertexFormats[] = {
    {"Float1", 4, 1},    {"Float2", 8, 2},   {"Float3", 12, 3},   {"Float4", 16, 4},   {"UNorm8x4", 4, 4},
    {"SNorm8x4", 4, 4},  {"UInt8x4", 4, 4},  {"UNorm16x2", 4, 2}, {"UNorm16x4", 8, 4}, {"SNorm16x2", 4, 2},
    {"SNorm16x4", 8, 4}, {"Int32x1", 4, 1},  {"Int32x2", 8, 2},   {"Int32x3", 12, 3},  {"Int32x4", 16, 4},
    {"UInt32x1", 4, 1},  {"UInt32x2", 8, 2}, {"UInt32x3", 12, 3}, {"UInt32x4", 16, 4},
};
constexpr int kVertexFormatCount = sizeof(kVertexFormats) / sizeof(kVertexFormats[0]);
}  // namespace

uint32_t vertexFormatSize(VertexFormat format) {
  const int i = int(format);
  return i < kVertexFormatCount ? kVertexFormats[i].size : 0;
}
int vertexFormatComponents(VertexFormat format) {
  const int i = int(format);
  return i < kVertexFormatCount ? kVertexFormats[i].components : 0;
}
const char* toString(VertexFormat format) {
  const int i = int(format);
  return i < kVertexFormatCount ? kVertexFormats[i].name : "(invalid VertexFormat)";
}

uint32_t indexTypeSize(IndexType type) {
  switch (type) {
    case IndexType::UInt8: return 1;
    case IndexType::UInt16: return 2;
    case IndexType::UInt32: return 4;
  }
  return 0;
}

uint32_t colorFormatSize(ColorFormat format) {
  switch (format) {
    case ColorFormat::RGBA8_UNorm: return 4;
    case ColorFormat::RGBA32_Float: return 16;
    case ColorFormat::R32_Float: return 4;
  }
  return 0;
}
bool isNormalized(ColorFormat format) { return format == ColorFormat::RGBA8_UNorm; }
const char* toString(ColorFormat format) {
  switch (format) {
    case ColorFormat::RGBA8_UNorm: return "RGBA8_UNorm";
    case ColorFormat::RGBA32_Float: return "RGBA32_Float";
    case ColorFormat::R32_Float: return "R32_Float";
  }
  return "(invalid ColorFormat)";
}

bool hasStencil(DepthFormat format) {
  return format == DepthFormat::D24_UNorm_S8_UInt || format == DepthFormat::D32_Float_S8_UInt;
}
int depthBits(DepthFormat format) {
  switch (format) {
    case DepthFormat::D16_UNorm: return 16;
    case DepthFormat::D24_UNorm_S8_UInt: return 24;
    case DepthFormat::D32_Float:
    case DepthFormat::D32_Float_S8_UInt: return 32;
  }
  return 0;
}
const char* toString(DepthFormat format) {
  switch (format) {
    case DepthFormat::D16_UNorm: return "D16_UNorm";
    case DepthFormat::D24_UNorm_S8_UInt: return "D24_UNorm_S8_UInt";
    case DepthFormat::D32_Float: return "D32_Float";
    case DepthFormat::D32_Float_S8_UInt: return "D32_Float_S8_UInt";
  }
  return "(invalid DepthFormat)";
}

}  // namespace tessera
