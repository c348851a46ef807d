// Primitive types and draw forms: points (fixed and shader sizes), lines and
// line strips (half-open endpoints), triangle strips and fans (winding),
// indexed draws with each index type, baseVertex, primitive restart and
// instancing with per-instance attributes and divisors, primitive ids.
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/tessera.hpp>

#include "render_test_util.hpp"

namespace tessera {
namespace {

constexpr int kS = 32;

Vec4f at(double x, double y) { return test::imageToClip(x, y, kS, kS); }

// Hit counts per pixel (additive 1/255 blending), image space.
struct Counter {
  ColorTarget color{kS, kS};
  Framebuffer fb{{&color}, nullptr};
  PipelineState state;
  Counter(Convention c, Topology t) {
    color.clear({0, 0, 0, 0});
    state.raster.convention = c;
    state.topology = t;
    auto& b = state.blend.targets[0];
    b.enable = true;
    b.srcColor = b.dstColor = b.srcAlpha = b.dstAlpha = BlendFactor::One;
  }
  std::vector<uint8_t> hits() const {
    std::vector<uint8_t> h;
    for (int y = 0; y < kS; ++y)
      for (int x = 0; x < kS; ++x) h.push_back(test::red8(color, x, y));
    return h;
  }
  void draw(const std::vector<Vec4f>& pos, Renderer* renderer = nullptr) {
    test::PassThroughVs<0> vs;
    test::ConstantColorFs fs{{1.0f / 255, 0, 0, 1.0f / 255}};
    Renderer local;
    test::drawArrays(renderer ? *renderer : local, fb, state, bindShaders(vs, fs), pos);
  }
};

std::vector<uint8_t> pixels(std::initializer_list<std::pair<int, int>> list) {
  std::vector<uint8_t> m(kS * kS);
  for (auto [x, y] : list) m[y * kS + x] += 1;
  return m;
}
std::vector<uint8_t> rect(int x0, int y0, int x1, int y1) {  // inclusive
  std::vector<uint8_t> m(kS * kS);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) m[y * kS + x] = 1;
  return m;
}
std::vector<uint8_t> operator|(std::vector<uint8_t> a, const std::vector<uint8_t>& b) {
  for (size_t i = 0; i < a.size(); ++i) a[i] += b[i];
  return a;
}

class PrimitivesTest : public ::testing::TestWithParam<Convention> {};

// ---- points --------------------------------------------------------------------------

TEST_P(PrimitivesTest, PointsCoverThePixelCentresInsideTheirSquare) {
  Counter c(GetParam(), Topology::PointList);
  c.state.raster.pointSize = 1;
  c.draw({at(3.5, 2.5), at(7.7, 9.2)});  // size 1: squares [3, 4]x[2, 3] and [7.2, 8.2]x[8.7, 9.7]
  c.state.raster.pointSize = 5;
  c.draw({at(10.5, 10.5)});  // [8, 13]^2: pixels 8..12
  c.state.raster.pointSize = 2;
  c.draw({at(20, 6)});  // [19, 21]x[5, 7]: pixels 19, 20 x 5, 6
  c.state.raster.pointSize = 4;
  c.draw({at(25, 25)});  // [23, 27]^2: pixels 23..26
  const auto want = pixels({{3, 2}, {7, 9}}) | rect(8, 8, 12, 12) | rect(19, 5, 20, 6) | rect(23, 23, 26, 26);
  EXPECT_EQ(c.hits(), want) << test::maskDiff(c.hits(), want, kS);
}

TEST_P(PrimitivesTest, PointOnAPixelCornerLightsExactlyOnePixel) {
  Counter c(GetParam(), Topology::PointList);
  c.draw({at(10, 10)});  // the square's corners are the four neighbouring centres
  int total = 0, lit = 0;
  for (uint8_t h : c.hits()) total += h, lit += h != 0;
  EXPECT_EQ(total, 1);
  EXPECT_EQ(lit, 1);
}

struct SizedPointVs {
  static constexpr int kVaryingCount = 0;
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    out.position = in.attributes[0];
    out.pointSize = in.attributes[1].x;
  }
};

TEST_P(PrimitivesTest, ProgramPointSizeTakesTheShadersSizeAndOnlyThen) {
  for (bool program : {true, false}) {
    Counter c(GetParam(), Topology::PointList);
    c.state.raster.programPointSize = program;
    c.state.raster.pointSize = 3;
    SizedPointVs vs;
    test::ConstantColorFs fs{{1.0f / 255, 0, 0, 1}};
    Renderer r;
    test::drawArrays(r, c.fb, c.state, bindShaders(vs, fs), {at(5.5, 5.5), at(20.5, 20.5)},
                     {{{1, 0, 0, 0}, {5, 0, 0, 0}}});
    const auto want =
        program ? rect(5, 5, 5, 5) | rect(18, 18, 22, 22) : rect(4, 4, 6, 6) | rect(19, 19, 21, 21);
    EXPECT_EQ(c.hits(), want) << "programPointSize " << program << ": " << test::maskDiff(c.hits(), want, kS);
  }
}

// ---- lines ---------------------------------------------------------------------------

TEST_P(PrimitivesTest, LinesLightTheirStartPixelButNotTheirEndPixel) {
  struct Case {
    Vec2d a, b;
    std::vector<uint8_t> want;
  };
  const Case cases[] = {
      {{2.5, 5.5}, {12.5, 5.5}, rect(2, 5, 11, 5)},  // horizontal, centre to centre
      {{12.5, 5.5}, {2.5, 5.5}, rect(3, 5, 12, 5)},  // reversed
      {{7.5, 1.5}, {7.5, 9.5}, rect(7, 1, 7, 8)},    // vertical, downward in the image
      {{7.5, 9.5}, {7.5, 1.5}, rect(7, 2, 7, 9)},    // upward
      {{2.0, 5.3}, {8.0, 5.3}, rect(2, 5, 7, 5)},    // endpoints off centre
      {{1.5, 1.5}, {9.5, 9.5}, pixels({{1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}, {6, 6}, {7, 7}, {8, 8}})},
      {{20.5, 3.5},
       {12.5, 11.5},
       pixels({{20, 3}, {19, 4}, {18, 5}, {17, 6}, {16, 7}, {15, 8}, {14, 9}, {13, 10}})},
  };
  for (const Case& k : cases) {
    Counter c(GetParam(), Topology::LineList);
    c.draw({at(k.a.x, k.a.y), at(k.b.x, k.b.y)});
    EXPECT_EQ(c.hits(), k.want) << "line (" << k.a.x << "," << k.a.y << ")-(" << k.b.x << "," << k.b.y
                                << "): " << test::maskDiff(c.hits(), k.want, kS);
  }
}

TEST_P(PrimitivesTest, LineStripLightsEachSharedVertexOnce) {
  Counter c(GetParam(), Topology::LineStrip);
  c.draw({at(2.5, 2.5), at(10.5, 2.5), at(10.5, 10.5), at(2.5, 10.5)});
  const auto want = rect(2, 2, 9, 2) | rect(10, 2, 10, 9) | rect(3, 10, 10, 10);
  EXPECT_EQ(c.hits(), want) << test::maskDiff(c.hits(), want, kS);
}

// ---- strips and fans -----------------------------------------------------------------

// A zigzag strip: top vertices (2 + 3i, 4), bottom (2 + 3i, 12); triangle 0 is
// counter-clockwise as seen, so every triangle is front-facing under the strip rule.
std::vector<Vec2d> stripVertices() {
  std::vector<Vec2d> v;
  for (int i = 0; i < 5; ++i) v.insert(v.end(), {{2.0 + 3 * i, 4}, {2.0 + 3 * i, 12}});
  return v;
}

TEST_P(PrimitivesTest, TriangleStripAlternatesWindingSoAllFacesAreFront) {
  for (FrontFace front : {FrontFace::CounterClockwise, FrontFace::Clockwise}) {
    Counter c(GetParam(), Topology::TriangleStrip);
    c.state.raster.cullMode = CullMode::Back;
    c.state.raster.frontFace = front;
    std::vector<Vec4f> pos;
    for (const auto& p : stripVertices()) pos.push_back(at(p.x, p.y));
    Renderer r;
    c.draw(pos, &r);
    // Counter-clockwise front: the rectangle [2, 14) x [4, 12), each pixel once; clockwise: all culled.
    const auto want =
        front == FrontFace::CounterClockwise ? rect(2, 4, 13, 11) : std::vector<uint8_t>(kS * kS);
    EXPECT_EQ(c.hits(), want) << test::maskDiff(c.hits(), want, kS);
    EXPECT_EQ(r.stats().primitivesCulledFace, front == FrontFace::CounterClockwise ? 0u : 8u);
  }
}

TEST_P(PrimitivesTest, TriangleFanSharesItsFirstVertex) {
  Counter c(GetParam(), Topology::TriangleFan);
  c.state.raster.cullMode = CullMode::Back;
  // Centre, then the rim counter-clockwise as seen (image y down: right, up, left, down).
  const std::vector<Vec2d> v = {{16, 16}, {26, 16}, {16, 6}, {6, 16}, {16, 26}, {26, 16}};
  std::vector<Vec4f> pos;
  std::vector<Vec2d> tris;
  for (const auto& p : v) pos.push_back(at(p.x, p.y));
  for (size_t i = 1; i + 1 < v.size(); ++i) tris.insert(tris.end(), {v[0], v[i], v[i + 1]});
  c.draw(pos);
  const auto want = test::referenceMask(kS, kS, tris);
  EXPECT_EQ(c.hits(), want) << test::maskDiff(c.hits(), want, kS);
  int n = 0;
  for (uint8_t h : want) n += h;
  EXPECT_EQ(n, 200);  // the diamond |x - 16| + |y - 16| < 10 at centres, top-left closed
}

// ---- indexed draws -------------------------------------------------------------------

// Draws `indices` of `type` from `vertices` (a triangle list or strip) with baseVertex.
std::vector<uint8_t> drawIndexedAs(Convention conv, Topology topology, IndexType type,
                                   const std::vector<uint32_t>& indices, const std::vector<Vec4f>& vertices,
                                   int32_t baseVertex, bool restart, uint64_t indexOffset = 0) {
  std::vector<std::byte> bytes(indexOffset);
  for (uint32_t i : indices) {
    const uint32_t size = indexTypeSize(type);
    for (uint32_t b = 0; b < size; ++b) bytes.push_back(std::byte((i >> (8 * b)) & 0xFF));
  }
  const Buffer indexBuffer(bytes);
  test::Streams streams({vertices});
  streams.inputs.indexBuffer = &indexBuffer;
  streams.inputs.indexType = type;
  streams.inputs.indexOffset = indexOffset;
  Counter c(conv, topology);
  c.state.primitiveRestart = restart;
  test::PassThroughVs<0> vs;
  test::ConstantColorFs fs{{1.0f / 255, 0, 0, 1}};
  DrawArgs args;
  args.indexed = true;
  args.count = uint32_t(indices.size());
  args.baseVertex = baseVertex;
  Renderer r;
  r.draw(c.fb, c.state, streams.inputs, bindShaders(vs, fs), args);
  return c.hits();
}

TEST_P(PrimitivesTest, IndexedTrianglesReadTheSameVerticesForEveryIndexType) {
  // Four junk vertices first; baseVertex 4 skips them. Quad [4, 12) x [4, 12) as two triangles.
  std::vector<Vec4f> v(4, Vec4f{0.5f, 0.5f, 0, 1});
  for (const auto& p : {Vec2d{4, 4}, Vec2d{12, 4}, Vec2d{12, 12}, Vec2d{4, 12}}) v.push_back(at(p.x, p.y));
  const std::vector<uint32_t> idx = {0, 1, 2, 0, 2, 3};
  for (IndexType type : {IndexType::UInt8, IndexType::UInt16, IndexType::UInt32})
    for (uint64_t offset : {uint64_t(0), uint64_t(8)}) {
      const auto got = drawIndexedAs(GetParam(), Topology::TriangleList, type, idx, v, 4, false, offset);
      EXPECT_EQ(got, rect(4, 4, 11, 11)) << "type " << int(type) << " offset " << offset << ": "
                                         << test::maskDiff(got, rect(4, 4, 11, 11), kS);
    }
  // A negative baseVertex: indices 10..13 minus 6 read vertices 4..7.
  const auto got = drawIndexedAs(GetParam(), Topology::TriangleList, IndexType::UInt16,
                                 {10, 11, 12, 10, 12, 13}, v, -6, false);
  EXPECT_EQ(got, rect(4, 4, 11, 11)) << test::maskDiff(got, rect(4, 4, 11, 11), kS);
}

struct VertexIndexVs {
  static constexpr int kVaryingCount = 4;
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    out.position = in.attributes[0];
    const F index = simd::toFloat(in.vertexIndex);
    for (int i = 0; i < 4; ++i) out.varyings[i] = index;
  }
};

TEST_P(PrimitivesTest, VertexIndexIncludesBaseVertex) {
  std::vector<Vec4f> v(9, Vec4f{0, 0, 0, 1});
  for (const auto& p : {Vec2d{0, 0}, Vec2d{32, 0}, Vec2d{0, 32}})
    v.push_back(at(p.x, p.y));  // vertices 9, 10, 11
  const Buffer indexBuffer = Buffer::from(std::vector<uint32_t>{2, 2, 2, 0, 1, 2});
  test::Streams streams({v});
  streams.inputs.indexBuffer = &indexBuffer;
  ColorTarget color(kS, kS, ColorFormat::RGBA32_Float);
  color.clear({0, 0, 0, 0});
  Framebuffer fb{{&color}, nullptr};
  PipelineState state;
  state.raster.convention = GetParam();
  state.raster.provokingVertex = ProvokingVertex::First;
  VertexIndexVs vs;
  test::VaryingColorFs fs;
  DrawArgs args;
  args.indexed = true;
  args.first = 3;
  args.count = 3;
  args.baseVertex = 9;
  Renderer r;
  r.draw(fb, state, streams.inputs, bindShaders(vs, fs), args);
  // Smooth interpolation of 9, 10, 11 at the top-left pixel centre (0.5, 0.5) of the half-target triangle.
  const double b1 = 0.5 / 32, b2 = 0.5 / 32, want = 9 * (1 - b1 - b2) + 10 * b1 + 11 * b2;
  EXPECT_NEAR(color.read(0, 0).x, want, 1e-4);
}

TEST_P(PrimitivesTest, PrimitiveRestartStartsANewStripForEachIndexType) {
  // Two strips (quads [2, 10) x [2, 10) and [16, 28) x [16, 28)) separated by the restart index;
  // without restart, the index would be read as a vertex (bridging triangles or an error).
  std::vector<Vec4f> v;
  for (const auto& p : {Vec2d{2, 2}, Vec2d{2, 10}, Vec2d{10, 2}, Vec2d{10, 10}, Vec2d{16, 16}, Vec2d{16, 28},
                        Vec2d{28, 16}, Vec2d{28, 28}})
    v.push_back(at(p.x, p.y));
  const auto want = rect(2, 2, 9, 9) | rect(16, 16, 27, 27);
  for (auto [type, restart] : {std::pair{IndexType::UInt8, 0xFFu}, std::pair{IndexType::UInt16, 0xFFFFu},
                               std::pair{IndexType::UInt32, 0xFFFFFFFFu}}) {
    const auto got = drawIndexedAs(GetParam(), Topology::TriangleStrip, type,
                                   {0, 1, 2, 3, restart, 4, 5, 6, 7}, v, 0, true);
    EXPECT_EQ(got, want) << "type " << int(type) << ": " << test::maskDiff(got, want, kS);
  }
  // The restart index of a narrower type is an ordinary index in a wider one: 0xFF in 16-bit
  // indices restarts nothing (and reads past the 8 vertices: an error).
  EXPECT_THROW(drawIndexedAs(GetParam(), Topology::TriangleStrip, IndexType::UInt16,
                             {0, 1, 2, 3, 0xFF, 4, 5, 6, 7}, v, 0, true),
               Error);
}

// ---- instancing ------------------------------------------------------------------------

struct InstancedVs {
  static constexpr int kVaryingCount = 4;
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    out.position = in.attributes[0] + in.attributes[1];  // per-instance clip offset
    for (int i = 0; i < 4; ++i) out.varyings[i] = in.attributes[2][i];
  }
};

TEST_P(PrimitivesTest, PerInstanceAttributesAdvancePerDivisorInstancesFromFirstInstance) {
  // A 4 x 4 pixel quad at [0, 4)^2, moved by instance offsets of 6 px in x (divisor 1), coloured
  // by a per-instance colour with divisor 2. firstInstance 1: offsets 1..4, colours 1, 1, 2, 2.
  const std::vector<Vec4f> quad = {at(0, 0), at(4, 0), at(4, 4), at(0, 0), at(4, 4), at(0, 4)};
  std::vector<Vec4f> offsets, colors;
  for (int i = 0; i < 6; ++i) offsets.push_back({float(i * 6) * 2 / kS, 0, 0, 0});
  for (int i = 0; i < 4; ++i) colors.push_back({float(i * 60) / 255, 1, 0, 1});
  const Buffer quadBuffer = test::makeBuffer(quad), offsetBuffer = test::makeBuffer(offsets),
               colorBuffer = test::makeBuffer(colors);
  VertexInputs inputs;
  inputs.bindings = {
      {16, VertexRate::PerVertex, 1}, {16, VertexRate::PerInstance, 1}, {16, VertexRate::PerInstance, 2}};
  inputs.buffers = {&quadBuffer, &offsetBuffer, &colorBuffer};
  inputs.attributes = {
      {0, 0, VertexFormat::Float4, 0}, {1, 1, VertexFormat::Float4, 0}, {2, 2, VertexFormat::Float4, 0}};
  ColorTarget color(kS, kS);
  color.clear({0, 0, 0, 0});
  Framebuffer fb{{&color}, nullptr};
  PipelineState state;
  state.raster.convention = GetParam();
  InstancedVs vs;
  test::VaryingColorFs fs;
  DrawArgs args;
  args.count = 6;
  args.instanceCount = 4;
  args.firstInstance = 1;
  Renderer r;
  r.draw(fb, state, inputs, bindShaders(vs, fs), args);
  const int wantColor[4] = {60, 60, 120, 120};
  for (int y = 0; y < kS; ++y)
    for (int x = 0; x < kS; ++x) {
      const int slot = x / 6, inQuad = x % 6;
      const bool covered = y < 4 && inQuad < 4 && slot >= 1 && slot <= 4;
      const uint8_t* p = test::rgba8(color, x, y);
      ASSERT_EQ(p[1], covered ? 255 : 0) << "pixel " << x << "," << y;
      if (covered) {
        ASSERT_EQ(p[0], wantColor[slot - 1]) << "pixel " << x << "," << y;
      }
    }
  EXPECT_EQ(r.stats().primitivesAssembled, 8u);
}

// gl_PrimitiveID / SV_PrimitiveID: the draw's triangles counted from 0 in draw order, from 0 again for
// each instance (instance 1 is moved 16 px right).
struct InstanceOffsetVs {
  static constexpr int kVaryingCount = 0;
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    out.position = in.attributes[0];
    out.position.x = out.position.x + simd::toFloat(in.instanceIndex) * F(16.0f * 2 / kS);
  }
};
struct PrimitiveIdFs {
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    out.colors[0] = Vec4<F>(F(float(in.primitiveId) / 255), F(1.0f), F(0.0f), F(1.0f));
  }
};

TEST_P(PrimitivesTest, PrimitiveIdCountsTheTrianglesOfEachInstanceInDrawOrder) {
  // 4 x 8 cells of 4 x 4 px in the left half, two triangles each: 64 triangles, several groups of the front
  // end. Cell c's first triangle covers its top-right pixel, its second its bottom-left one.
  std::vector<Vec4f> v;
  std::vector<uint32_t> indices;
  for (int cy = 0; cy < 8; ++cy)
    for (int cx = 0; cx < 4; ++cx) {
      const double x = 4 * cx, y = 4 * cy;
      for (const auto& p : {Vec2d{x, y}, Vec2d{x + 4, y}, Vec2d{x + 4, y + 4}, Vec2d{x, y},
                            Vec2d{x + 4, y + 4}, Vec2d{x, y + 4}}) {
        indices.push_back(uint32_t(v.size()));
        v.push_back(at(p.x, p.y));
      }
    }
  for (int threads : {1, 2})
    for (bool indexed : {false, true}) {
      test::Streams streams({v});
      const Buffer indexBuffer = Buffer::from(indices);
      streams.inputs.indexBuffer = &indexBuffer;
      ColorTarget color(kS, kS);
      color.clear({0, 0, 0, 0});
      Framebuffer fb{{&color}, nullptr};
      PipelineState state;
      state.raster.convention = GetParam();
      InstanceOffsetVs vs;
      PrimitiveIdFs fs;
      DrawArgs args;
      args.count = uint32_t(v.size());
      args.indexed = indexed;
      args.instanceCount = 2;
      Renderer r(threads);
      r.draw(fb, state, streams.inputs, bindShaders(vs, fs), args);
      for (int instance = 0; instance < 2; ++instance)
        for (int cell = 0; cell < 32; ++cell) {
          const int x = instance * 16 + 4 * (cell % 4), y = 4 * (cell / 4);
          ASSERT_EQ(int(test::red8(color, x + 3, y)), 2 * cell)
              << "threads " << threads << " indexed " << indexed << " instance " << instance << " cell "
              << cell;
          ASSERT_EQ(int(test::red8(color, x, y + 3)), 2 * cell + 1)
              << "threads " << threads << " indexed " << indexed << " instance " << instance << " cell "
              << cell;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Conventions, PrimitivesTest,
                         ::testing::Values(Convention::OpenGL, Convention::Direct3D),
                         [](const ::testing::TestParamInfo<Convention>& info) {
                           return test::name(info.param);
                         });

}  // namespace
}  // namespace tessera
