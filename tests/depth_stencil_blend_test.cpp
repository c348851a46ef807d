// Output merger: depth tests and quantisation per format, depth writes, depth
// bias, stencil ops with masks and separate front/back state, every blend
// factor and op against the OpenGL formulas, colour write masks, early versus
// late depth with discard, and shader-written depth.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/tessera.hpp>

#include "render_test_util.hpp"

namespace tessera {
namespace {

constexpr int kS = 8;

// Two triangles covering the whole viewport at NDC depth z (w = 1). Direct3D maps NDC z
// to window depth unchanged with the default depth range, so window z = z exactly.
std::vector<Vec4f> fullScreen(float z) {
  return {{-1, -1, z, 1}, {1, -1, z, 1}, {1, 1, z, 1}, {-1, -1, z, 1}, {1, 1, z, 1}, {-1, 1, z, 1}};
}

PipelineState d3d() {
  PipelineState s;
  s.raster.convention = Convention::Direct3D;
  return s;
}

void drawQuad(Renderer& r, const Framebuffer& fb, const PipelineState& state, float z,
              Vec4f color = {1, 1, 1, 1}) {
  test::PassThroughVs<0> vs;
  test::ConstantColorFs fs{color};
  test::drawTriangleList(r, fb, state, bindShaders(vs, fs), fullScreen(z));
}

uint32_t quantised(DepthFormat f, float z) {
  if (f == DepthFormat::D32_Float || f == DepthFormat::D32_Float_S8_UInt) return std::bit_cast<uint32_t>(z);
  const double scale = std::ldexp(1.0, depthBits(f)) - 1;
  return uint32_t(std::llround(double(z) * scale));
}

bool compare(CompareOp op, double a, double b) {
  switch (op) {
    case CompareOp::Never: return false;
    case CompareOp::Less: return a < b;
    case CompareOp::Equal: return a == b;
    case CompareOp::LessOrEqual: return a <= b;
    case CompareOp::Greater: return a > b;
    case CompareOp::NotEqual: return a != b;
    case CompareOp::GreaterOrEqual: return a >= b;
    case CompareOp::Always: return true;
  }
  return false;
}

constexpr CompareOp kCompareOps[] = {CompareOp::Never,          CompareOp::Less,    CompareOp::Equal,
                                     CompareOp::LessOrEqual,    CompareOp::Greater, CompareOp::NotEqual,
                                     CompareOp::GreaterOrEqual, CompareOp::Always};

// ---- depth -------------------------------------------------------------------------

class DepthFormatTest : public ::testing::TestWithParam<DepthFormat> {};

TEST_P(DepthFormatTest, EveryCompareOpPassesExactlyWhenTheQuantisedDepthsCompareSo) {
  const DepthFormat format = GetParam();
  for (CompareOp op : kCompareOps)
    for (float z : {0.25f, 0.5f, 0.75f}) {
      ColorTarget color(kS, kS);
      color.clear({0, 0, 0, 0});
      DepthStencilTarget depth(kS, kS, format);
      depth.clear(0.5f);
      Framebuffer fb{{&color}, &depth};
      PipelineState state = d3d();
      state.depth.testEnable = true;
      state.depth.compare = op;
      Renderer r;
      drawQuad(r, fb, state, z);
      const bool pass = compare(op, quantised(format, z), quantised(format, 0.5f));
      const uint32_t want = quantised(format, pass ? z : 0.5f);
      for (int y = 0; y < kS; ++y)
        for (int x = 0; x < kS; ++x) {
          ASSERT_EQ(test::red8(color, x, y), pass ? 255 : 0)
              << "op " << int(op) << " z " << z << " at " << x << "," << y;
          ASSERT_EQ(depth.depthRow(y)[x], want) << "op " << int(op) << " z " << z << " at " << x << "," << y;
        }
    }
}

TEST_P(DepthFormatTest, StoredDepthIsRoundZTimesTwoToTheNMinusOne) {
  // Flat quads: the interpolated window z equals the vertex z exactly (zero gradients).
  const DepthFormat format = GetParam();
  int checked = 0;
  for (int i = 1; i < 60; ++i) {
    const float z = float(i) / 61.0f + 0.000123f;
    const double scaled = double(z) * (std::ldexp(1.0, depthBits(format)) - 1);
    if (depthBits(format) < 32 && std::abs(scaled - std::floor(scaled) - 0.5) < 0.05) continue;  // near a tie
    ColorTarget color(kS, kS);
    DepthStencilTarget depth(kS, kS, format);
    depth.clear(1.0f);
    Framebuffer fb{{&color}, &depth};
    PipelineState state = d3d();
    state.depth.testEnable = true;
    Renderer r;
    drawQuad(r, fb, state, z);
    ASSERT_EQ(depth.encodeDepth(z), quantised(format, z)) << "encodeDepth(" << z << ")";
    for (int y = 0; y < kS; ++y)
      for (int x = 0; x < kS; ++x)
        ASSERT_EQ(depth.depthRow(y)[x], quantised(format, z)) << "z " << z << " at " << x << "," << y;
    ASSERT_EQ(depth.depth(5, 3), depth.decodeDepth(quantised(format, z)));
    ++checked;
  }
  EXPECT_GT(checked, 40);
}

TEST_P(DepthFormatTest, DepthWritesFollowWriteEnableAndNeedTheTest) {
  const DepthFormat format = GetParam();
  struct Case {
    bool test, write, wantWrite;
  };
  for (const Case c : {Case{true, true, true}, Case{true, false, false}, Case{false, true, false}}) {
    ColorTarget color(kS, kS);
    color.clear({0, 0, 0, 0});
    DepthStencilTarget depth(kS, kS, format);
    depth.clear(0.75f);
    Framebuffer fb{{&color}, &depth};
    PipelineState state = d3d();
    state.depth.testEnable = c.test;
    state.depth.writeEnable = c.write;
    Renderer r;
    drawQuad(r, fb, state, 0.25f);
    EXPECT_EQ(test::red8(color, 2, 2), 255) << "test " << c.test << " write " << c.write;
    EXPECT_EQ(depth.depthRow(2)[2], quantised(format, c.wantWrite ? 0.25f : 0.75f))
        << "test " << c.test << " write " << c.write;
  }
}

TEST_P(DepthFormatTest, OpenGLMapsNdcDepthMinusOneToOneOntoTheDepthRange) {
  // NDC z = -0.5 is window z (z + 1) / 2 = 0.25 with the default range [0, 1].
  const DepthFormat format = GetParam();
  ColorTarget color(kS, kS);
  DepthStencilTarget depth(kS, kS, format);
  depth.clear(1.0f);
  Framebuffer fb{{&color}, &depth};
  PipelineState state;
  state.depth.testEnable = true;
  Renderer r;
  drawQuad(r, fb, state, -0.5f);
  EXPECT_EQ(depth.depthRow(4)[4], quantised(format, 0.25f));
}

INSTANTIATE_TEST_SUITE_P(Formats, DepthFormatTest,
                         ::testing::Values(DepthFormat::D16_UNorm, DepthFormat::D24_UNorm_S8_UInt,
                                           DepthFormat::D32_Float),
                         [](const ::testing::TestParamInfo<DepthFormat>& info) {
                           return std::string(info.param == DepthFormat::D16_UNorm           ? "D16"
                                              : info.param == DepthFormat::D24_UNorm_S8_UInt ? "D24S8"
                                                                                             : "D32F");
                         });

TEST(DepthBiasTest, ConstantBiasAddsThatManyUnitsOfTheFixedPointFormat) {
  // z = 0.25: D16 stores round(16383.75) = 16384, D24 round(4194303.75) = 4194304; a constant
  // of +-4 moves them by exactly 4 (r = 1 / (2^n - 1); with r = 2^-n the rounding is the same).
  for (DepthFormat format : {DepthFormat::D16_UNorm, DepthFormat::D24_UNorm_S8_UInt})
    for (float bias : {4.0f, -4.0f}) {
      ColorTarget color(kS, kS);
      DepthStencilTarget depth(kS, kS, format);
      depth.clear(1.0f);
      Framebuffer fb{{&color}, &depth};
      PipelineState state = d3d();
      state.depth.testEnable = true;
      state.depth.compare = CompareOp::Always;
      state.depth.biasConstant = bias;
      Renderer r;
      drawQuad(r, fb, state, 0.25f);
      EXPECT_EQ(int64_t(depth.depthRow(1)[1]), int64_t(quantised(format, 0.25f)) + int64_t(bias))
          << toString(format) << " bias " << bias;
    }
}

TEST(DepthBiasTest, SlopeBiasAddsSlopeTimesTheLargerDepthGradientAndClampLimitsIt) {
  // z = 0.3 + 0.1 * ndc.x on a 64-wide target: dz/dx = 0.1 / 32 per pixel, dz/dy = 0.
  constexpr int kW = 64;
  const double gradient = 0.1 / 32;
  // OpenGL's glPolygonOffsetClamp and Direct3D's DepthBiasClamp: a positive clamp bounds the
  // offset from above (o = min(o, clamp)), a negative one from below (o = max(o, clamp)).
  struct Case {
    float slope, clamp;
    double offset;
  };
  for (const Case c :
       {Case{2, 0, 2 * gradient}, Case{-3, 0, -3 * gradient}, Case{2, 0.002f, 0.002},
        Case{-3, -0.002f, -0.002}, Case{-3, 0.002f, -3 * gradient}, Case{2, -0.002f, 2 * gradient}}) {
    ColorTarget color(kW, kW);
    DepthStencilTarget depth(kW, kW, DepthFormat::D32_Float);
    depth.clear(1.0f);
    Framebuffer fb{{&color}, &depth};
    PipelineState state = d3d();
    state.depth.testEnable = true;
    state.depth.compare = CompareOp::Always;
    state.depth.biasSlope = c.slope;
    state.depth.biasClamp = c.clamp;
    auto v = [](float x, float y) { return Vec4f{x, y, 0.3f + 0.1f * x, 1}; };
    test::PassThroughVs<0> vs;
    test::ConstantColorFs fs;
    Renderer r;
    test::drawTriangleList(r, fb, state, bindShaders(vs, fs),
                           {v(-1, -1), v(1, -1), v(1, 1), v(-1, -1), v(1, 1), v(-1, 1)});
    for (int x = 0; x < kW; x += 7) {
      const double z = 0.3 + 0.1 * ((x + 0.5) / 32 - 1);
      // 1e-6: float interpolation and bias arithmetic on values below 1.
      EXPECT_NEAR(depth.depth(x, 10), z + double(float(c.offset)), 1e-6)
          << "slope " << c.slope << " clamp " << c.clamp << " x " << x;
    }
  }
}

// ---- stencil -------------------------------------------------------------------------

constexpr StencilOp kStencilOps[] = {StencilOp::Keep,           StencilOp::Zero,           StencilOp::Replace,
                                     StencilOp::IncrementClamp, StencilOp::DecrementClamp, StencilOp::Invert,
                                     StencilOp::IncrementWrap,  StencilOp::DecrementWrap};

uint8_t applyStencil(StencilOp op, uint8_t old, uint8_t ref, uint8_t writeMask) {
  int v = old;
  switch (op) {
    case StencilOp::Keep: break;
    case StencilOp::Zero: v = 0; break;
    case StencilOp::Replace: v = ref; break;
    case StencilOp::IncrementClamp: v = std::min(old + 1, 255); break;
    case StencilOp::DecrementClamp: v = std::max(old - 1, 0); break;
    case StencilOp::Invert: v = ~old & 0xFF; break;
    case StencilOp::IncrementWrap: v = (old + 1) & 0xFF; break;
    case StencilOp::DecrementWrap: v = (old + 255) & 0xFF; break;
  }
  return uint8_t((old & ~writeMask) | (v & writeMask));
}

class StencilFormatTest : public ::testing::TestWithParam<DepthFormat> {};

TEST_P(StencilFormatTest, EveryOpInEveryOutcomeSlotWritesThroughTheWriteMask) {
  enum Slot { kPass, kFail, kDepthFail };
  for (Slot slot : {kPass, kFail, kDepthFail})
    for (StencilOp op : kStencilOps)
      for (uint8_t old : {uint8_t(0), uint8_t(0x5A), uint8_t(0xFF)})
        for (uint8_t writeMask : {uint8_t(0xFF), uint8_t(0x0F)}) {
          ColorTarget color(kS, kS);
          color.clear({0, 0, 0, 0});
          DepthStencilTarget ds(kS, kS, GetParam());
          ds.clear(0.5f, old);
          Framebuffer fb{{&color}, &ds};
          PipelineState state = d3d();
          state.stencil.enable = true;
          StencilFaceState face;
          face.reference = 0x3C;
          face.writeMask = writeMask;
          face.compare = slot == kFail ? CompareOp::Never : CompareOp::Always;
          (slot == kPass ? face.passOp : slot == kFail ? face.failOp : face.depthFailOp) = op;
          state.stencil.front = state.stencil.back = face;
          state.depth.testEnable = true;
          state.depth.compare = slot == kDepthFail ? CompareOp::Never : CompareOp::Always;
          Renderer r;
          drawQuad(r, fb, state, 0.25f);
          const uint8_t want = applyStencil(op, old, 0x3C, writeMask);
          ASSERT_EQ(ds.stencil(3, 4), want)
              << "slot " << slot << " op " << int(op) << " old " << int(old) << " mask " << int(writeMask);
          ASSERT_EQ(test::red8(color, 3, 4), slot == kPass ? 255 : 0) << "slot " << slot << " op " << int(op);
        }
}

TEST_P(StencilFormatTest, EveryCompareOpComparesReferenceAndStoredThroughTheReadMask) {
  // Stored stencil = 0..255 over a 16 x 16 target; reference 0x5A, read mask 0xF0.
  constexpr int kT = 16;
  for (CompareOp op : kCompareOps) {
    ColorTarget color(kT, kT);
    color.clear({0, 0, 0, 0});
    DepthStencilTarget ds(kT, kT, GetParam());
    ds.clear(1.0f, 0);
    for (int y = 0; y < kT; ++y)
      for (int x = 0; x < kT; ++x) ds.stencilRow(y)[x] = uint8_t(y * kT + x);
    Framebuffer fb{{&color}, &ds};
    PipelineState state = d3d();
    state.stencil.enable = true;
    StencilFaceState face;
    face.compare = op;
    face.reference = 0x5A;
    face.readMask = 0xF0;
    face.passOp = StencilOp::Zero;
    state.stencil.front = state.stencil.back = face;
    Renderer r;
    drawQuad(r, fb, state, 0.5f);
    for (int y = 0; y < kT; ++y)
      for (int x = 0; x < kT; ++x) {
        const int stored = y * kT + x;
        const bool pass = compare(op, 0x5A & 0xF0, stored & 0xF0);
        ASSERT_EQ(test::red8(color, x, y), pass ? 255 : 0) << "op " << int(op) << " stored " << stored;
        ASSERT_EQ(ds.stencil(x, y), pass ? 0 : stored) << "op " << int(op) << " stored " << stored;
      }
  }
}

TEST_P(StencilFormatTest, BackFacingTrianglesUseTheBackState) {
  // Left half: counter-clockwise as seen (front by default); right half: clockwise (back).
  constexpr int kT = 16;
  for (Convention convention : {Convention::OpenGL, Convention::Direct3D}) {
    ColorTarget color(kT, kT);
    color.clear({0, 0, 0, 0});
    DepthStencilTarget ds(kT, kT, GetParam());
    ds.clear(1.0f, 7);
    Framebuffer fb{{&color}, &ds};
    PipelineState state;
    state.raster.convention = convention;
    state.stencil.enable = true;
    state.stencil.front.passOp = StencilOp::Replace;
    state.stencil.front.reference = 1;
    state.stencil.back.passOp = StencilOp::Replace;
    state.stencil.back.reference = 2;
    state.stencil.back.compare = CompareOp::NotEqual;  // back: (2 & 0x0F) != (7 & 0x0F) passes ...
    state.stencil.back.readMask = 0x0F;
    // Image space: front (0,0) (0,16) (8,16) is counter-clockwise as seen; back (8,0) (16,0) (16,16)
    // clockwise.
    auto c = [](double x, double y) { return test::imageToClip(x, y, kT, kT); };
    test::PassThroughVs<0> vs;
    test::ConstantColorFs fs;
    Renderer r;
    test::drawTriangleList(r, fb, state, bindShaders(vs, fs),
                           {c(0, 0), c(0, 16), c(8, 16), c(8, 0), c(16, 0), c(16, 16)});
    EXPECT_EQ(ds.stencil(1, 14), 1) << test::name(convention) << ": front triangle";
    EXPECT_EQ(ds.stencil(14, 1), 2) << test::name(convention) << ": back triangle";
    EXPECT_EQ(ds.stencil(14, 14), 7) << test::name(convention) << ": uncovered";
    // ... and a second back-facing draw now fails the back compare (2 != 2 is false) and keeps 2;
    // the front state (Always) would have zeroed it.
    state.stencil.back.passOp = StencilOp::Zero;
    state.stencil.front.passOp = StencilOp::Zero;
    test::drawTriangleList(r, fb, state, bindShaders(vs, fs), {c(8, 0), c(16, 0), c(16, 16)});
    EXPECT_EQ(ds.stencil(14, 1), 2) << test::name(convention) << ": back compare not applied";
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, StencilFormatTest,
                         ::testing::Values(DepthFormat::D24_UNorm_S8_UInt, DepthFormat::D32_Float_S8_UInt),
                         [](const ::testing::TestParamInfo<DepthFormat>& info) {
                           return std::string(info.param == DepthFormat::D24_UNorm_S8_UInt ? "D24S8"
                                                                                           : "D32FS8");
                         });

// ---- blending ------------------------------------------------------------------------

constexpr BlendFactor kFactors[] = {BlendFactor::Zero,
                                    BlendFactor::One,
                                    BlendFactor::SrcColor,
                                    BlendFactor::OneMinusSrcColor,
                                    BlendFactor::DstColor,
                                    BlendFactor::OneMinusDstColor,
                                    BlendFactor::SrcAlpha,
                                    BlendFactor::OneMinusSrcAlpha,
                                    BlendFactor::DstAlpha,
                                    BlendFactor::OneMinusDstAlpha,
                                    BlendFactor::ConstantColor,
                                    BlendFactor::OneMinusConstantColor,
                                    BlendFactor::ConstantAlpha,
                                    BlendFactor::OneMinusConstantAlpha,
                                    BlendFactor::SrcAlphaSaturate,
                                    BlendFactor::Src1Color,
                                    BlendFactor::OneMinusSrc1Color,
                                    BlendFactor::Src1Alpha,
                                    BlendFactor::OneMinusSrc1Alpha};
constexpr BlendOp kOps[] = {BlendOp::Add, BlendOp::Subtract, BlendOp::ReverseSubtract, BlendOp::Min,
                            BlendOp::Max};

struct BlendInputs {
  std::array<double, 4> s, s1, d, k;
};

// Component i (0..3 = r, g, b, a) of factor f, as OpenGL's blend factor table.
double factor(BlendFactor f, int i, const BlendInputs& in) {
  switch (f) {
    case BlendFactor::Zero: return 0;
    case BlendFactor::One: return 1;
    case BlendFactor::SrcColor: return in.s[i];
    case BlendFactor::OneMinusSrcColor: return 1 - in.s[i];
    case BlendFactor::DstColor: return in.d[i];
    case BlendFactor::OneMinusDstColor: return 1 - in.d[i];
    case BlendFactor::SrcAlpha: return in.s[3];
    case BlendFactor::OneMinusSrcAlpha: return 1 - in.s[3];
    case BlendFactor::DstAlpha: return in.d[3];
    case BlendFactor::OneMinusDstAlpha: return 1 - in.d[3];
    case BlendFactor::ConstantColor: return in.k[i];
    case BlendFactor::OneMinusConstantColor: return 1 - in.k[i];
    case BlendFactor::ConstantAlpha: return in.k[3];
    case BlendFactor::OneMinusConstantAlpha: return 1 - in.k[3];
    case BlendFactor::SrcAlphaSaturate: return i == 3 ? 1 : std::min(in.s[3], 1 - in.d[3]);
    case BlendFactor::Src1Color: return in.s1[i];
    case BlendFactor::OneMinusSrc1Color: return 1 - in.s1[i];
    case BlendFactor::Src1Alpha: return in.s1[3];
    case BlendFactor::OneMinusSrc1Alpha: return 1 - in.s1[3];
  }
  return NAN;
}

double blendOne(BlendOp op, double s, double fs, double d, double fd) {
  switch (op) {
    case BlendOp::Add: return s * fs + d * fd;
    case BlendOp::Subtract: return s * fs - d * fd;
    case BlendOp::ReverseSubtract: return d * fd - s * fs;
    case BlendOp::Min: return std::min(s, d);  // factors ignored
    case BlendOp::Max: return std::max(s, d);
  }
  return NAN;
}

struct DualSourceFs {
  static constexpr int kColorOutputs = 2;
  Vec4f c0, c1;
  template <class F> void operator()(const FragmentInput<F>&, FragmentOutput<F>& out) const {
    out.colors[0] = test::broadcast<F>(c0);
    out.colors[1] = test::broadcast<F>(c1);
  }
};

Vec4f toVec(const std::array<double, 4>& a) { return {float(a[0]), float(a[1]), float(a[2]), float(a[3])}; }

// Draws source s (and s1) over destination d with `blend` into a 16 x 16 target of `format` (big
// enough for the fast path's 8-lane spans) and returns pixel (9, 9).
Vec4f blendPixel(ColorFormat format, const BlendTargetState& blend, const BlendInputs& in) {
  ColorTarget color(16, 16, format);
  color.clear(toVec(in.d));
  Framebuffer fb{{&color}, nullptr};
  PipelineState state = d3d();
  state.blend.targets[0] = blend;
  state.blend.constant = toVec(in.k);
  test::PassThroughVs<0> vs;
  DualSourceFs fs{toVec(in.s), toVec(in.s1)};
  Renderer r;
  test::drawTriangleList(r, fb, state, bindShaders(vs, fs), fullScreen(0.5f));
  return color.read(9, 9);
}

// Destination values are multiples of 1/255, so an RGBA8 target holds them exactly.
const BlendInputs kInputs{{0.9, 0.3, 0.55, 0.35},
                          {0.15, 0.8, 0.45, 0.65},
                          {51 / 255.0, 153 / 255.0, 102 / 255.0, 180 / 255.0},
                          {0.25, 0.5, 0.75, 0.4}};

// Compares every channel: RGBA8 against round(255 * clamp(result, 0, 1)) exactly, except
// within 1e-2 of a rounding tie, where float evaluation may land on either side (+-1 then);
// RGBA32F against the unclamped result, relative 1e-6 (float versus double arithmetic).
void expectBlend(ColorFormat format, const BlendTargetState& b, const BlendInputs& inputs) {
  BlendInputs in = inputs;
  for (int i = 0; i < 4; ++i) in.s[i] = float(in.s[i]), in.s1[i] = float(in.s1[i]), in.k[i] = float(in.k[i]);
  if (format == ColorFormat::RGBA32_Float)
    for (int i = 0; i < 4; ++i) in.d[i] = float(in.d[i]);
  const Vec4f got = blendPixel(format, b, inputs);
  for (int i = 0; i < 4; ++i) {
    const bool alpha = i == 3;
    const double fs = factor(alpha ? b.srcAlpha : b.srcColor, i, in),
                 fd = factor(alpha ? b.dstAlpha : b.dstColor, i, in);
    const double v = blendOne(alpha ? b.alphaOp : b.colorOp, in.s[i], fs, in.d[i], fd);
    const std::string what = "channel " + std::to_string(i) + " src " + std::to_string(int(b.srcColor)) +
                             "/" + std::to_string(int(b.srcAlpha)) + " dst " +
                             std::to_string(int(b.dstColor)) + "/" + std::to_string(int(b.dstAlpha)) +
                             " op " + std::to_string(int(b.colorOp)) + "/" + std::to_string(int(b.alphaOp));
    if (format == ColorFormat::RGBA32_Float) {
      ASSERT_NEAR(got[i], v, 1e-6 * std::max(1.0, std::abs(v))) << what;
      continue;
    }
    const double scaled = 255 * std::clamp(v, 0.0, 1.0);
    const double gotByte = std::round(double(got[i]) * 255);
    const bool nearTie = std::abs(scaled - std::floor(scaled) - 0.5) < 1e-2;
    if (nearTie)
      ASSERT_TRUE(gotByte == std::floor(scaled) || gotByte == std::ceil(scaled))
          << what << " got " << gotByte;
    else
      ASSERT_EQ(gotByte, std::round(scaled)) << what << " (exact " << scaled << ")";
  }
}

class BlendTest : public ::testing::TestWithParam<ColorFormat> {};

TEST_P(BlendTest, EverySourceAndDestinationFactorPairWithAdd) {
  for (BlendFactor src : kFactors)
    for (BlendFactor dst : kFactors) {
      BlendTargetState b;
      b.enable = true;
      b.srcColor = b.srcAlpha = src;
      b.dstColor = b.dstAlpha = dst;
      expectBlend(GetParam(), b, kInputs);
    }
}

TEST_P(BlendTest, EveryOpWithSeparateColourAndAlphaFactors) {
  for (BlendOp colorOp : kOps)
    for (BlendOp alphaOp : kOps)
      for (BlendFactor f : kFactors) {
        BlendTargetState b;
        b.enable = true;
        b.colorOp = colorOp;
        b.alphaOp = alphaOp;
        b.srcColor = f;
        b.dstColor = BlendFactor::OneMinusSrcAlpha;
        b.srcAlpha = BlendFactor::DstColor;  // alpha uses the factor's alpha component (A_d)
        b.dstAlpha = f;
        expectBlend(GetParam(), b, kInputs);
      }
}

INSTANTIATE_TEST_SUITE_P(Formats, BlendTest,
                         ::testing::Values(ColorFormat::RGBA8_UNorm, ColorFormat::RGBA32_Float),
                         [](const ::testing::TestParamInfo<ColorFormat>& info) {
                           return std::string(info.param == ColorFormat::RGBA8_UNorm ? "RGBA8" : "RGBA32F");
                         });

TEST(BlendFloatTest, FloatTargetsBlendOutOfRangeValuesUnclamped) {
  BlendInputs in{
      {1.5, -0.25, 2.0, 0.5}, {3.0, 0.5, -1.0, 1.25}, {0.2, 4.0, -0.5, 0.7}, {2.0, 0.5, 0.75, -0.5}};
  for (BlendOp op : kOps)
    for (BlendFactor f : kFactors) {
      BlendTargetState b;
      b.enable = true;
      b.colorOp = b.alphaOp = op;
      b.srcColor = b.srcAlpha = f;
      b.dstColor = b.dstAlpha = BlendFactor::Src1Color;
      expectBlend(ColorFormat::RGBA32_Float, b, in);
    }
}

TEST(BlendUNormTest, SourceIsClampedToZeroOneBeforeBlendingIntoAUNormTarget) {
  // OpenGL and Direct3D clamp source, constant and factors for fixed-point targets:
  // 1 * clamp(1.5) - 1 * 0.6 = 0.4 (102), not 0.9.
  BlendInputs in{
      {1.5, 1.5, 1.5, 1.5}, {0, 0, 0, 0}, {153 / 255.0, 153 / 255.0, 153 / 255.0, 153 / 255.0}, {0, 0, 0, 0}};
  BlendTargetState b;
  b.enable = true;
  b.srcColor = b.dstColor = b.srcAlpha = b.dstAlpha = BlendFactor::One;
  b.colorOp = b.alphaOp = BlendOp::Subtract;
  const Vec4f got = blendPixel(ColorFormat::RGBA8_UNorm, b, in);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(std::lround(got[i] * 255), 102) << "channel " << i;
}

TEST(ColorWriteMaskTest, EachMaskWritesExactlyItsChannels) {
  const Vec4f dst{51 / 255.0f, 153 / 255.0f, 102 / 255.0f, 180 / 255.0f}, src{1, 0, 1, 0};
  for (uint8_t mask = 0; mask < 16; ++mask)
    for (bool blending : {false, true}) {
      ColorTarget color(2, 2);
      color.clear(dst);
      Framebuffer fb{{&color}, nullptr};
      PipelineState state = d3d();
      state.blend.targets[0].writeMask = mask;
      state.blend.targets[0].enable = blending;  // One/Zero Add: same result as no blending
      Renderer r;
      drawQuad(r, fb, state, 0.5f, src);
      const uint8_t* p = test::rgba8(color, 0, 1);
      const uint8_t want[4] = {uint8_t(mask & kWriteR ? 255 : 51), uint8_t(mask & kWriteG ? 0 : 153),
                               uint8_t(mask & kWriteB ? 255 : 102), uint8_t(mask & kWriteA ? 0 : 180)};
      for (int i = 0; i < 4; ++i) EXPECT_EQ(p[i], want[i]) << "mask " << int(mask) << " channel " << i;
    }
}

// ---- early / late depth, discard and shader depth --------------------------------------

struct DiscardLeftHalfFs {
  static constexpr bool kMayDiscard = true;
  float split = 4.0f;
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    out.colors[0] = Vec4<F>(F(0.0f), F(1.0f), F(0.0f), F(1.0f));
    out.discard(in.fragCoord.x < F(split));
  }
};

TEST(EarlyLateDepthTest, DiscardedFragmentsLeaveDepthAndColourUntouched) {
  ColorTarget color(kS, kS);
  color.clear({0, 0, 0, 0});
  DepthStencilTarget depth(kS, kS, DepthFormat::D32_Float);
  depth.clear(1.0f);
  Framebuffer fb{{&color}, &depth};
  PipelineState state = d3d();
  state.depth.testEnable = true;
  test::PassThroughVs<0> vs;
  DiscardLeftHalfFs discarding;
  Renderer r;
  test::drawTriangleList(r, fb, state, bindShaders(vs, discarding), fullScreen(0.5f));
  EXPECT_EQ(r.stats().fragmentsDiscarded, uint64_t(kS * kS / 2));
  for (int y = 0; y < kS; ++y)
    for (int x = 0; x < kS; ++x) {
      ASSERT_EQ(depth.depth(x, y), x < 4 ? 1.0f : 0.5f) << x << "," << y;
      ASSERT_EQ(test::rgba8(color, x, y)[1], x < 4 ? 0 : 255) << x << "," << y;
    }
  // A later draw at 0.75 passes exactly where the discards left the depth at 1.
  drawQuad(r, fb, state, 0.75f, {1, 0, 0, 1});
  for (int y = 0; y < kS; ++y)
    for (int x = 0; x < kS; ++x) ASSERT_EQ(test::red8(color, x, y), x < 4 ? 255 : 0) << x << "," << y;
}

TEST(EarlyLateDepthTest, OccludedFragmentsAreNotShadedUnlessTheShaderMayDiscard) {
  ColorTarget color(kS, kS);
  DepthStencilTarget depth(kS, kS, DepthFormat::D32_Float);
  depth.clear(1.0f);
  Framebuffer fb{{&color}, &depth};
  PipelineState state = d3d();
  state.depth.testEnable = true;
  Renderer r;
  drawQuad(r, fb, state, 0.25f);
  r.resetStats();
  drawQuad(r, fb, state, 0.75f);  // early depth: rejected before shading
  EXPECT_EQ(r.stats().depthFailed, uint64_t(kS * kS));
  EXPECT_EQ(r.stats().fragmentsShaded, 0u);
  r.resetStats();
  test::PassThroughVs<0> vs;
  DiscardLeftHalfFs discarding;
  discarding.split = -1.0f;  // discards nothing, but may: the test runs after shading
  test::drawTriangleList(r, fb, state, bindShaders(vs, discarding), fullScreen(0.75f));
  EXPECT_EQ(r.stats().fragmentsShaded, uint64_t(kS * kS));
  EXPECT_EQ(r.stats().depthFailed, uint64_t(kS * kS));
  EXPECT_EQ(depth.depth(2, 2), 0.25f);
}

struct DepthWritingFs {
  static constexpr bool kWritesDepth = true;
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    out.colors[0] = Vec4<F>(F(1.0f), F(1.0f), F(1.0f), F(1.0f));
    out.depth = F(0.1f) + F(0.01f) * in.fragCoord.x;
  }
};

TEST(ShaderDepthTest, WrittenDepthReplacesTheInterpolatedDepthInTestAndStore) {
  // Geometry at 0.9 would fail against 0.5; the shader's 0.1 + 0.01 x passes for x + 0.5 < 40.
  constexpr int kW = 64;
  ColorTarget color(kW, 4);
  color.clear({0, 0, 0, 0});
  DepthStencilTarget depth(kW, 4, DepthFormat::D32_Float);
  depth.clear(0.5f);
  Framebuffer fb{{&color}, &depth};
  PipelineState state = d3d();
  state.depth.testEnable = true;
  test::PassThroughVs<0> vs;
  DepthWritingFs fs;
  Renderer r;
  test::drawTriangleList(r, fb, state, bindShaders(vs, fs), fullScreen(0.9f));
  for (int x = 0; x < kW; ++x) {
    const float written = 0.1f + 0.01f * (float(x) + 0.5f);
    const bool pass = written < 0.5f;
    EXPECT_EQ(test::red8(color, x, 2), pass ? 255 : 0) << "x " << x;
    EXPECT_EQ(depth.depth(x, 2), pass ? written : 0.5f) << "x " << x;
  }
}

}  // namespace
}  // namespace tessera
