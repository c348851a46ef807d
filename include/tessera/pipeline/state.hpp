// Pipeline state: everything a draw needs besides its shaders and data.
//
// Conventions (Convention::OpenGL, the default): NDC z in [-1, 1] maps to the
// depth range; the viewport's and scissor's y are measured up from the bottom
// of the target; counter-clockwise front faces; the provoking vertex of flat
// varyings is the last. Convention::Direct3D: clip z in [0, w]; y measured down
// from the top; the provoking vertex is the first. Both use pixel centres at
// half-integers and the top-left fill rule as the image is seen (top row first).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include <tessera/core/limits.hpp>
#include <tessera/math/vec.hpp>

namespace tessera {

enum class Topology : uint8_t { PointList, LineList, LineStrip, TriangleList, TriangleStrip, TriangleFan };
enum class Convention : uint8_t { OpenGL, Direct3D };
enum class CullMode : uint8_t { None, Front, Back, FrontAndBack };
enum class FrontFace : uint8_t { CounterClockwise, Clockwise };
enum class ProvokingVertex : uint8_t { First, Last };

enum class CompareOp : uint8_t { Never, Less, Equal, LessOrEqual, Greater, NotEqual, GreaterOrEqual, Always };
enum class StencilOp : uint8_t {
  Keep,
  Zero,
  Replace,
  IncrementClamp,
  DecrementClamp,
  Invert,
  IncrementWrap,
  DecrementWrap
};
enum class BlendFactor : uint8_t {
  Zero,
  One,
  SrcColor,
  OneMinusSrcColor,
  DstColor,
  OneMinusDstColor,
  SrcAlpha,
  OneMinusSrcAlpha,
  DstAlpha,
  OneMinusDstAlpha,
  ConstantColor,
  OneMinusConstantColor,
  ConstantAlpha,
  OneMinusConstantAlpha,
  SrcAlphaSaturate,
  Src1Color,
  OneMinusSrc1Color,
  Src1Alpha,
  OneMinusSrc1Alpha,  // dual-source: colour output 1
};
enum class BlendOp : uint8_t { Add, Subtract, ReverseSubtract, Min, Max };

enum ColorWriteBits : uint8_t { kWriteR = 1, kWriteG = 2, kWriteB = 4, kWriteA = 8, kWriteAll = 15 };

struct Viewport {
  float x = 0, y = 0, width = 0, height = 0;  // pixels; y per the convention
  float minDepth = 0, maxDepth = 1;           // depth range, each in [0, 1]
};

struct Scissor {
  int x = 0, y = 0, width = 0, height = 0;  // pixels; y per the convention
};

struct RasterState {
  Convention convention = Convention::OpenGL;
  CullMode cullMode = CullMode::None;
  FrontFace frontFace = FrontFace::CounterClockwise;
  std::optional<ProvokingVertex> provokingVertex;  // default: the convention's
  float lineWidth = 1.0f;                          // aliased lines, rounded to whole pixels
  float pointSize = 1.0f;                          // used unless programPointSize
  bool programPointSize = false;                   // take VertexOutput::pointSize
  uint32_t clipDistanceMask = 0;                   // bit i enables VertexOutput::clipDistances[i]
  bool depthClamp = false;                         // no near/far clipping; depth clamped to the range
};

struct DepthState {
  bool testEnable = false;
  bool writeEnable = true;  // only when testEnable (OpenGL: no depth writes without the test)
  CompareOp compare = CompareOp::Less;
  // Polygon offset: o = slope * max(|dz/dx|, |dz/dy|) + constant * r, r the format's
  // smallest resolvable difference. A positive clamp caps o from above, a
  // negative one from below, 0 means no clamp (Direct3D / OpenGL 4.6).
  float biasConstant = 0, biasSlope = 0, biasClamp = 0;
};

struct StencilFaceState {
  StencilOp failOp = StencilOp::Keep;       // stencil test fails
  StencilOp depthFailOp = StencilOp::Keep;  // stencil passes, depth fails
  StencilOp passOp = StencilOp::Keep;       // both pass
  CompareOp compare = CompareOp::Always;    // (reference & readMask) OP (stored & readMask)
  uint8_t readMask = 0xFF, writeMask = 0xFF, reference = 0;
};

struct StencilState {
  bool enable = false;
  StencilFaceState front, back;  // back applies to back-facing triangles only
};

struct BlendTargetState {
  bool enable = false;
  BlendFactor srcColor = BlendFactor::One, dstColor = BlendFactor::Zero;
  BlendOp colorOp = BlendOp::Add;
  BlendFactor srcAlpha = BlendFactor::One, dstAlpha = BlendFactor::Zero;
  BlendOp alphaOp = BlendOp::Add;
  uint8_t writeMask = kWriteAll;
};

struct BlendState {
  std::array<BlendTargetState, kMaxColorTargets> targets{};
  Vec4f constant{0.0f, 0.0f, 0.0f, 0.0f};
};

struct PipelineState {
  Topology topology = Topology::TriangleList;
  bool primitiveRestart = false;  // index 0xFF / 0xFFFF / 0xFFFFFFFF starts a new strip or fan
  RasterState raster;
  std::optional<Viewport> viewport;  // default: the whole framebuffer, depth range [0, 1]
  std::optional<Scissor> scissor;    // default: no scissor test
  DepthState depth;
  StencilState stencil;
  BlendState blend;
};

}  // namespace tessera
