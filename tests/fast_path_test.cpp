// The fast path against the reference path: tiles, 8x8 blocks, hierarchical
// Z, whole-quad depth and RGBA8 code and 8- and 16-lane spans must give the
// same bits in colour, depth and stencil, and the same statistics (but for
// the fast path's own tile and block counters), at every lane width and
// thread count, on scenes that reach every branch: spans and quad-at-a-time
// fallbacks (stencil, odd target edges, float targets), discard, depth
// writes, every depth compare, colour write masks and the W1-W4 workloads.
#include <array>
#include <optional>
#include <random>
#include <span>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <tessera/tessera.hpp>

#include "bench/workloads.hpp"
#include "render_test_util.hpp"

namespace tessera {
namespace {

struct Config {
  RenderPath path;
  int lanes;
  int threads;
  TileMemoryMode tileMemory = TileMemoryMode::Auto;
  std::string name() const {
    const char* tiles[] = {"auto", "always", "never"};
    return std::string(path == RenderPath::Fast ? "fast" : "reference") + " lanes=" + std::to_string(lanes) +
           " threads=" + std::to_string(threads) + " tile memory=" + tiles[int(tileMemory)];
  }
};
const Config kConfigs[] = {{RenderPath::Fast, 4, 1},
                           {RenderPath::Fast, 8, 1},
                           {RenderPath::Fast, 16, 1},
                           {RenderPath::Fast, 8, 3},
                           {RenderPath::Fast, 16, 2},
                           {RenderPath::Fast, 4, 8},
                           {RenderPath::Fast, 16, 1, TileMemoryMode::Always},
                           {RenderPath::Fast, 8, 3, TileMemoryMode::Never}};

// The statistics both paths keep (the fast path's tile and block counters dropped).
std::string sharedStats(const PipelineStats& s) {
  PipelineStats c = s;
  c.tilesTouched = c.tilesInTileMemory = c.blocksRasterized = c.blocksRejectedHiZ = 0;
  return c.toString();
}

struct Frame {
  std::vector<uint8_t> color;
  std::vector<float> colorFloat;
  std::vector<float> depth;
  std::vector<uint8_t> stencil;
  std::string stats;
  uint64_t blocksRejected = 0;
  uint64_t blocksRasterized = 0;
  uint64_t tilesTouched = 0;
  uint64_t tilesInTileMemory = 0;
  uint64_t culledFace = 0, clipped = 0, rasterized = 0;
};

void expectSame(const Frame& reference, const Frame& f, const std::string& what) {
  EXPECT_TRUE(reference.color == f.color) << "colour differs: " << what;
  EXPECT_TRUE(reference.colorFloat == f.colorFloat) << "float colour differs: " << what;
  EXPECT_TRUE(reference.depth == f.depth) << "depth differs: " << what;
  EXPECT_TRUE(reference.stencil == f.stencil) << "stencil differs: " << what;
  EXPECT_EQ(reference.stats, f.stats) << what;
}

// Position and colour (attributes 0 and 1) passed through; colour = varyings 0..3.
using ColorVs = test::PassThroughVs<4>;
using ColorFs = test::VaryingColorFs;
// Discards where the red varying is above 0.7 and writes its own depth:
// the late-test branch.
struct DiscardDepthFs {
  static constexpr bool kMayDiscard = true;
  static constexpr bool kWritesDepth = true;
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    out.colors[0] = Vec4<F>(in.varyings[1], in.varyings[0], in.varyings[2], in.varyings[3]);
    out.depth = in.fragCoord.z * F(0.5f) + in.varyings[2] * F(0.25f);
    out.discard(in.varyings[0] > F(0.7f));
  }
};

// Discards as DiscardDepthFs but keeps the rasterizer's depth: the late test of each span with its own
// interpolated depths.
struct DiscardFs {
  static constexpr bool kMayDiscard = true;
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    out.colors[0] = Vec4<F>(in.varyings[1], in.varyings[0], in.varyings[2], in.varyings[3]);
    out.discard(in.varyings[0] > F(0.7f));
  }
};

// Two outputs, for one target bound to two colour slots: the second slot's
// writes land on (and blend with) the first's.
struct TwoOutputsFs {
  static constexpr int kColorOutputs = 2;
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    out.colors[0] = Vec4<F>(in.varyings[0], in.varyings[1], in.varyings[2], in.varyings[3]);
    out.colors[1] = Vec4<F>(in.varyings[2], in.varyings[0], in.varyings[1], F(0.5f));
  }
};

// Writes colour 0 only where the red varying is below 0.5: the other lanes keep the zeros that the reference
// path's FragmentOutput starts with, which spans must reset for every span.
struct PartialColorFs {
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    const auto written = in.varyings[0] < F(0.5f);
    const Vec4<F> c(in.varyings[1], in.varyings[0], in.varyings[2], in.varyings[3]);
    Vec4<F>& o = out.colors[0];
    o = {simd::select(written, c.x, o.x), simd::select(written, c.y, o.y), simd::select(written, c.z, o.z),
         simd::select(written, c.w, o.w)};
  }
};

struct SceneOptions {
  int width = 203, height = 151;  // odd: quads and spans hang over the right and bottom edges
  ColorFormat colorFormat = ColorFormat::RGBA8_UNorm;
  DepthFormat depthFormat = DepthFormat::D32_Float;
  CompareOp compare = CompareOp::Less;
  bool stencil = false;      // a stencil test (D24S8)
  uint8_t clearStencil = 0;  // the stencil plane's clear value
  bool depthWrite = true;
  bool aliasedSlots = false;  // the colour target in slots 0 and 1, written by TwoOutputsFs
  bool blend = true;
  bool discard = false;       // DiscardDepthFs
  bool discardOnly = false;   // DiscardFs
  bool partialColor = false;  // PartialColorFs
  uint8_t writeMask = kWriteAll;
  int triangles = 1500;
  // Indexed draws: indices of this type (nothing: not indexed), a base vertex
  // past leading unused vertices, and optionally primitive restarts with
  // incomplete triangles before them.
  std::optional<IndexType> indexType;
  bool restart = false;
  // Indexed draws: the triangles' vertex i at i * vertexSpacing of the buffer, unused vertices between.
  // Spread wide, the vertex numbers of a draw span more than the draw's vertex cache maps directly (four
  // times its indices), and the fast path sets its triangles up on the calling thread.
  int vertexSpacing = 1;
  // The blend factors and ops (nothing: SrcAlpha, OneMinusSrcAlpha for colour, One,
  // OneMinusSrcAlpha for alpha, Add); enable and writeMask come from the fields above.
  std::optional<BlendTargetState> blendState;
  CullMode cull = CullMode::None;
  FrontFace frontFace = FrontFace::CounterClockwise;
  // Clip w from 0.3 to 3, and every seventh triangle with a vertex behind
  // the eye (w < 0), which the near plane clips.
  bool perspective = false;
};

// Random overlapping triangles, some huge, drawn over a cleared target.
Frame renderRandom(const SceneOptions& o, const Config& c) {
  struct Vertex {
    Vec4f position, color;
  };
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> pos(-1.2f, 1.2f), wide(-4.0f, 4.0f), depth(-1.0f, 1.0f),
      unit(0.0f, 1.0f);
  std::vector<Vertex> vertices;
  for (int i = 0; i < o.triangles; ++i) {
    const bool big = i % 50 == 0;
    const float z = depth(rng);
    for (int k = 0; k < 3; ++k) {
      // A third of the triangles have constant depth (as W1's quads).
      const float vz = i % 3 == 0 ? z : depth(rng);
      const float w = !o.perspective ? 1.0f : (i % 7 == 0 && k == 0) ? -0.5f : 0.3f + 2.7f * unit(rng);
      vertices.push_back(
          {{(big ? wide(rng) : pos(rng)) * w, (big ? wide(rng) : pos(rng)) * w, vz * std::abs(w), w},
           {unit(rng), unit(rng), unit(rng), unit(rng)}});
    }
  }
  constexpr int kUnusedVertices = 7;
  std::vector<uint32_t> indices;
  if (o.indexType) {
    const uint32_t restartIndex = o.indexType == IndexType::UInt8    ? 0xffu
                                  : o.indexType == IndexType::UInt16 ? 0xffffu
                                                                     : 0xffffffffu;
    const Vertex unused{{9.0f, 9.0f, 9.0f, 1.0f}, {}};
    std::vector<Vertex> spread;
    for (uint32_t i = 0; i < vertices.size(); ++i) {
      const uint32_t v = i * uint32_t(o.vertexSpacing);
      indices.push_back(v);
      if (o.restart && i % 21 == 20)
        indices.insert(indices.end(), {v, v - uint32_t(o.vertexSpacing), restartIndex});
      spread.push_back(vertices[i]);
      if (i + 1 < vertices.size()) spread.insert(spread.end(), size_t(o.vertexSpacing - 1), unused);
    }
    vertices = std::move(spread);
    vertices.insert(vertices.begin(), kUnusedVertices, unused);
  }
  std::vector<std::byte> indexBytes;
  for (const uint32_t i : indices) {
    const size_t size = o.indexType == IndexType::UInt8 ? 1 : o.indexType == IndexType::UInt16 ? 2 : 4;
    const auto* p = reinterpret_cast<const std::byte*>(&i);
    indexBytes.insert(indexBytes.end(), p, p + size);  // little endian
  }
  const Buffer indexBuffer = Buffer::from(indexBytes);
  const Buffer buffer = Buffer::from(vertices);
  VertexInputs inputs;
  inputs.bindings = {VertexBinding{sizeof(Vertex)}};
  inputs.buffers = {&buffer};
  inputs.attributes = {{0, 0, VertexFormat::Float4, 0}, {1, 0, VertexFormat::Float4, 16}};
  if (o.indexType) {
    inputs.indexBuffer = &indexBuffer;
    inputs.indexType = *o.indexType;
  }

  ColorTarget color(o.width, o.height, o.colorFormat);
  DepthStencilTarget ds(o.width, o.height, o.stencil ? DepthFormat::D24_UNorm_S8_UInt : o.depthFormat);
  color.clear({0.2f, 0.3f, 0.4f, 1.0f});
  ds.clear(o.compare == CompareOp::Greater || o.compare == CompareOp::GreaterOrEqual ? 0.0f : 1.0f,
           o.clearStencil);
  PipelineState state;
  state.depth.testEnable = true;
  state.depth.writeEnable = o.depthWrite;
  state.depth.compare = o.compare;
  state.raster.cullMode = o.cull;
  state.raster.frontFace = o.frontFace;
  if (o.stencil) {
    state.stencil.enable = true;
    state.stencil.front.passOp = state.stencil.back.passOp = StencilOp::IncrementWrap;
    state.stencil.front.depthFailOp = state.stencil.back.depthFailOp = StencilOp::Invert;
  }
  BlendTargetState& b = state.blend.targets[0];
  if (o.blendState) {
    b = *o.blendState;
  } else {
    b.srcColor = BlendFactor::SrcAlpha;
    b.dstColor = BlendFactor::OneMinusSrcAlpha;
    b.srcAlpha = BlendFactor::One;
    b.dstAlpha = BlendFactor::OneMinusSrcAlpha;
  }
  b.enable = o.blend;
  b.writeMask = o.writeMask;
  state.blend.targets[1] = b;
  state.blend.constant = {0.3f, 0.6f, 0.1f, 0.45f};

  Renderer renderer(c.threads);
  renderer.setPath(c.path);
  renderer.setLaneWidth(c.lanes);
  renderer.setTileMemory(c.tileMemory);
  state.primitiveRestart = o.restart;
  DrawArgs args;
  if (o.indexType) {
    args.indexed = true;
    args.baseVertex = kUnusedVertices;
  }
  const uint32_t total = uint32_t(o.indexType ? indices.size() : vertices.size());
  ColorVs vs;
  ColorFs fs;
  DiscardDepthFs discardDepthFs;
  DiscardFs discardFs;
  TwoOutputsFs twoFs;
  PartialColorFs partialFs;
  const ShaderSet shaders = o.aliasedSlots   ? bindShaders(vs, twoFs)
                            : o.discard      ? bindShaders(vs, discardDepthFs)
                            : o.discardOnly  ? bindShaders(vs, discardFs)
                            : o.partialColor ? bindShaders(vs, partialFs)
                                             : bindShaders(vs, fs);
  const Framebuffer fb = o.aliasedSlots ? Framebuffer{{&color, &color}, &ds} : Framebuffer{{&color}, &ds};
  // Two draws: the second starts from the first's depth (HiZ bounds are per draw).
  args.count = total / 2 / 3 * 3;
  renderer.draw(fb, state, inputs, shaders, args);
  args.first = args.count;
  args.count = total - args.first;
  renderer.draw(fb, state, inputs, shaders, args);

  Frame f;
  f.color = color.toRGBA8();
  for (int y = 0; y < o.height; ++y) {
    for (int x = 0; x < o.width; ++x) {
      if (o.colorFormat != ColorFormat::RGBA8_UNorm) {
        const Vec4f v = color.read(x, y);
        f.colorFloat.insert(f.colorFloat.end(), {v.x, v.y, v.z, v.w});
      }
      f.depth.push_back(ds.depth(x, y));
      f.stencil.push_back(ds.stencil(x, y));
    }
  }
  f.stats = sharedStats(renderer.stats());
  f.blocksRejected = renderer.stats().blocksRejectedHiZ;
  f.tilesTouched = renderer.stats().tilesTouched;
  f.tilesInTileMemory = renderer.stats().tilesInTileMemory;
  f.culledFace = renderer.stats().primitivesCulledFace;
  f.clipped = renderer.stats().primitivesClipped;
  f.rasterized = renderer.stats().primitivesRasterized;
  return f;
}

void expectAllConfigsMatch(const SceneOptions& o) {
  const Frame reference = renderRandom(o, {RenderPath::Reference, 4, 1});
  for (const Config& c : kConfigs) expectSame(reference, renderRandom(o, c), c.name());
}

TEST(FastPath, BlendedDepthTestedTrianglesMatchTheReference) { expectAllConfigsMatch({}); }

// The fast path culls its triangles 16 at a time before setup, and sends
// those that need clipping the scalar way: every cull mode and winding, with
// perspective, near-plane clipping and indexed draws.
TEST(FastPath, CulledAndClippedTrianglesMatchTheReference) {
  const std::pair<CullMode, FrontFace> modes[] = {{CullMode::None, FrontFace::CounterClockwise},
                                                  {CullMode::Back, FrontFace::CounterClockwise},
                                                  {CullMode::Back, FrontFace::Clockwise},
                                                  {CullMode::Front, FrontFace::CounterClockwise},
                                                  {CullMode::FrontAndBack, FrontFace::Clockwise}};
  for (const auto& [cull, front] : modes) {
    SCOPED_TRACE("cull " + std::to_string(int(cull)) + ", front face " + std::to_string(int(front)));
    SceneOptions o;
    o.cull = cull;
    o.frontFace = front;
    o.perspective = true;
    o.indexType = IndexType::UInt16;
    const Frame reference = renderRandom(o, {RenderPath::Reference, 4, 1});
    EXPECT_GT(reference.clipped, 0u);
    if (cull == CullMode::None) {
      EXPECT_EQ(reference.culledFace, 0u);
    } else {
      EXPECT_GT(reference.culledFace, 0u);
    }
    if (cull == CullMode::FrontAndBack) {
      EXPECT_EQ(reference.rasterized, 0u);
    } else {
      EXPECT_GT(reference.rasterized, 100u);
    }
    for (const Config& c : kConfigs) expectSame(reference, renderRandom(o, c), c.name());
  }
}

// The fast path's own index reading (marking the vertices to shade ahead,
// assembling a triangle list in parallel) for every index type, with a base
// vertex, a first index, and restarts that leave incomplete triangles.
TEST(FastPath, IndexedTriangleListsMatchTheReference) {
  for (const IndexType type : {IndexType::UInt8, IndexType::UInt16, IndexType::UInt32}) {
    for (const bool restart : {false, true}) {
      SCOPED_TRACE(std::to_string(int(type)) + (restart ? " with restarts" : ""));
      SceneOptions o;
      o.indexType = type;
      o.restart = restart;
      if (type == IndexType::UInt8) o.triangles = 70;  // indices up to 210, below the restart index 255
      expectAllConfigsMatch(o);
    }
  }
}

// Vertex numbers too far apart for the direct-mapped vertex cache: the
// triangles are set up on the calling thread into a batch that the tiles
// render each time it holds kTriangleBatch (4096) triangles or more (each
// draw here has 4,500).
TEST(FastPath, WidelySpreadVerticesMatchTheReference) {
  SceneOptions o;
  o.indexType = IndexType::UInt32;
  o.vertexSpacing = 9;
  o.triangles = 9000;
  o.perspective = true;  // with clipped triangles, whose pieces go to the batch together
  expectAllConfigsMatch(o);
}

TEST(FastPath, EveryDepthCompareMatchesTheReference) {
  for (const CompareOp op :
       {CompareOp::Never, CompareOp::Less, CompareOp::LessOrEqual, CompareOp::Equal, CompareOp::Greater,
        CompareOp::GreaterOrEqual, CompareOp::NotEqual, CompareOp::Always}) {
    SCOPED_TRACE(int(op));
    SceneOptions o;
    o.compare = op;
    o.blend = false;
    o.triangles = 600;
    expectAllConfigsMatch(o);
  }
}

TEST(FastPath, FixedPointDepthMatchesTheReference) {
  for (const DepthFormat f : {DepthFormat::D16_UNorm, DepthFormat::D24_UNorm_S8_UInt}) {
    SceneOptions o;
    o.depthFormat = f;
    o.triangles = 800;
    expectAllConfigsMatch(o);
  }
}

TEST(FastPath, StencilFallsBackToQuadsAndMatches) {
  SceneOptions o;
  o.stencil = true;
  expectAllConfigsMatch(o);
}

TEST(FastPath, DiscardAndShaderDepthMatch) {
  SceneOptions o;
  o.discard = true;
  expectAllConfigsMatch(o);
}

// Discard moves the depth test after the shader; the spans shaded together then test each its own depths.
TEST(FastPath, DiscardWithInterpolatedDepthMatches) {
  SceneOptions o;
  o.discardOnly = true;
  expectAllConfigsMatch(o);
}

TEST(FastPath, ColoursTheShaderLeavesUnwrittenAreZeroAsOnTheReference) {
  for (const bool blend : {false, true}) {
    SceneOptions o;
    o.partialColor = true;
    o.blend = blend;
    expectAllConfigsMatch(o);
  }
}

TEST(FastPath, ColorWriteMaskAndFloatTargetsMatch) {
  SceneOptions masked;
  masked.writeMask = kWriteR | kWriteA;
  expectAllConfigsMatch(masked);
  SceneOptions floats;
  floats.colorFormat = ColorFormat::RGBA32_Float;
  floats.triangles = 800;
  expectAllConfigsMatch(floats);
}

// The spans resolve each target's blend once per draw: the "over" factors
// (SrcAlpha or One over OneMinusSrcAlpha, Add) are spelt out, the rest go
// through blend(). Both must give the reference path's bits, also for
// factors next to "over" that must not take its branch.
TEST(FastPath, BlendFactorsAndOpsMatchTheReferenceInSpans) {
  const BlendFactor kSources[] = {
      BlendFactor::SrcAlpha,        BlendFactor::One,           BlendFactor::Zero,
      BlendFactor::DstColor,        BlendFactor::ConstantColor, BlendFactor::SrcAlphaSaturate,
      BlendFactor::OneMinusSrcAlpha};
  const BlendFactor kDestinations[] = {BlendFactor::OneMinusSrcAlpha, BlendFactor::SrcAlpha,
                                       BlendFactor::OneMinusDstAlpha, BlendFactor::OneMinusConstantAlpha,
                                       BlendFactor::Src1Color};
  std::vector<BlendTargetState> states;
  for (const BlendFactor colorSource : kSources) {
    for (const BlendFactor alphaSource : {BlendFactor::SrcAlpha, BlendFactor::One, BlendFactor::DstAlpha}) {
      for (const BlendFactor destination : kDestinations) {
        BlendTargetState b;
        b.srcColor = colorSource;
        b.srcAlpha = alphaSource;
        b.dstColor = b.dstAlpha = destination;
        states.push_back(b);
      }
    }
  }
  for (const BlendOp op : {BlendOp::Subtract, BlendOp::ReverseSubtract, BlendOp::Min, BlendOp::Max}) {
    BlendTargetState b;  // "over" factors with another op: not "over"
    b.srcColor = b.srcAlpha = BlendFactor::SrcAlpha;
    b.dstColor = b.dstAlpha = BlendFactor::OneMinusSrcAlpha;
    b.colorOp = op;
    states.push_back(b);
    b.colorOp = BlendOp::Add;
    b.alphaOp = op;
    states.push_back(b);
  }
  for (const BlendTargetState& b : states) {
    SCOPED_TRACE("src " + std::to_string(int(b.srcColor)) + "/" + std::to_string(int(b.srcAlpha)) + " dst " +
                 std::to_string(int(b.dstColor)) + " ops " + std::to_string(int(b.colorOp)) + "/" +
                 std::to_string(int(b.alphaOp)));
    SceneOptions o;
    o.width = 64;  // even: every quad row is a span
    o.height = 48;
    o.triangles = 40;
    o.blendState = b;
    const Frame reference = renderRandom(o, {RenderPath::Reference, 4, 1});
    for (const Config& c : {Config{RenderPath::Fast, 8, 1}, Config{RenderPath::Fast, 16, 2}})
      expectSame(reference, renderRandom(o, c), c.name());
  }
}

TEST(FastPath, EvenTargetsUseSpansAndMatch) {
  SceneOptions o;
  o.width = 256;
  o.height = 128;
  expectAllConfigsMatch(o);
}

// Tile memory holds a tile's colour and depth words while its triangles are
// shaded: loaded from the targets (the second draw) or filled with their
// pending clear (the first), written back once. Allowed tiles only: none with
// a stencil test, none whose quads the target's odd right or bottom edge
// cuts; each must give the reference path's bits.
TEST(FastPath, TileMemoryHoldsTheTilesItMayAndMatches) {
  auto expectTiles = [](const SceneOptions& o, bool all, bool some, const std::string& what) {
    SCOPED_TRACE(what);
    const Frame reference = renderRandom(o, {RenderPath::Reference, 4, 1});
    for (const Config& c : {Config{RenderPath::Fast, 16, 1, TileMemoryMode::Always},
                            Config{RenderPath::Fast, 8, 3, TileMemoryMode::Always},
                            Config{RenderPath::Fast, 4, 2, TileMemoryMode::Always}}) {
      const Frame f = renderRandom(o, c);
      expectSame(reference, f, c.name());
      if (all) {
        EXPECT_EQ(f.tilesInTileMemory, f.tilesTouched) << c.name();
      }
      if (some) {
        EXPECT_GT(f.tilesInTileMemory, 0u) << c.name();
      } else {
        EXPECT_EQ(f.tilesInTileMemory, 0u) << c.name();
      }
      if (some && !all) {
        EXPECT_LT(f.tilesInTileMemory, f.tilesTouched) << c.name();
      }
    }
    const Frame never = renderRandom(o, {RenderPath::Fast, 16, 2, TileMemoryMode::Never});
    expectSame(reference, never, "never");
    EXPECT_EQ(never.tilesInTileMemory, 0u);
  };
  SceneOptions even;
  even.width = 256;
  even.height = 130;  // a bottom row of tiles two pixels high
  expectTiles(even, true, true, "even target");
  expectTiles({}, false, true, "odd target: the right column and bottom row in place");
  SceneOptions stencilPlane = even;  // D24S8 without a stencil test: its stencil clear is not in tile memory
  stencilPlane.depthFormat = DepthFormat::D24_UNorm_S8_UInt;
  stencilPlane.clearStencil = 0x5a;
  expectTiles(stencilPlane, true, true, "D24S8 without a stencil test");
  SceneOptions noDepthWrites = even;
  noDepthWrites.depthWrite = false;
  expectTiles(noDepthWrites, true, true, "depth writes off");
  SceneOptions masked = even;
  masked.writeMask = kWriteG | kWriteA;
  masked.blend = false;
  expectTiles(masked, true, true, "colour write mask");
  SceneOptions stencil = even;
  stencil.stencil = true;
  expectTiles(stencil, false, false, "stencil test: in place");
  SceneOptions floats = even;
  floats.colorFormat = ColorFormat::RGBA32_Float;
  floats.triangles = 500;
  expectTiles(floats, false, false, "float colour: in place");
  SceneOptions aliased = even;
  aliased.aliasedSlots = true;
  expectTiles(aliased, false, false, "one target in two slots: in place");
}

TEST(FastPath, HierarchicalZRejectsBlocksOfOccludedTriangles) {
  // Opaque, constant-depth triangles from front to back: later ones lie behind
  // the depth already written, whole blocks at a time.
  SceneOptions o;
  o.blend = false;
  const Frame fast = renderRandom(o, {RenderPath::Fast, 8, 1});
  EXPECT_GT(fast.blocksRejected, 0u);
  expectSame(renderRandom(o, {RenderPath::Reference, 4, 1}), fast, "fast lanes=8");
}

Frame renderWorkload(const std::string& id, const Config& c) {
  bench::WorkloadOptions options;
  options.width = 320;
  options.height = 180;
  // W4: 65,536 triangles, four windows of the parallel front end (and more batches), so that the
  // comparisons cross their boundaries.
  options.stacks = 128;
  options.slices = 256;
  auto w = bench::makeWorkload(id, options);
  EXPECT_TRUE(w) << id;
  w->setThreads(c.threads);
  w->renderer().setPath(c.path);
  w->renderer().setLaneWidth(c.lanes);
  w->renderer().setTileMemory(c.tileMemory);
  w->renderFrame();
  Frame f;
  f.color = w->color().toRGBA8();
  for (int y = 0; y < w->height(); ++y) {
    for (int x = 0; x < w->width(); ++x) f.depth.push_back(w->depth().depth(x, y));
  }
  f.stats = sharedStats(w->stats());
  f.blocksRejected = w->stats().blocksRejectedHiZ;
  f.blocksRasterized = w->stats().blocksRasterized;
  f.tilesTouched = w->stats().tilesTouched;
  f.tilesInTileMemory = w->stats().tilesInTileMemory;
  return f;
}

TEST(FastPath, WorkloadsMatchTheReferenceAtEveryLaneWidth) {
  for (const std::string id : {"W1", "W2", "W3", "W4"}) {
    SCOPED_TRACE(id);
    const Frame reference = renderWorkload(id, {RenderPath::Reference, 4, 1});
    for (const Config& c : kConfigs) expectSame(reference, renderWorkload(id, c), c.name());
  }
}

TEST(FastPath, W1RejectsTheHiddenQuadsByBlocks) {
  for (const int threads : {1, 2}) {
    const Frame f = renderWorkload("W1", {RenderPath::Fast, 8, threads});
    // Each of the 16 quads meets the same blocks, and quads 1..15 are hidden
    // in all of them: also in the blocks the diagonal cuts, whose bounds
    // become exact once quad 0's two triangles have both written there.
    ASSERT_EQ(f.blocksRasterized % 16, 0u);
    EXPECT_EQ(f.blocksRejected, f.blocksRasterized / 16 * 15) << threads << " threads";
  }
}

// Large triangles behind a near, full-target occluder fail against each
// tile's depth bounds as a whole, so their covered blocks and fragments are
// counted without the block loop (countCoverage). The counts must be those
// the block loop finds when the same triangles are drawn alone and shaded:
// every covered block rasterized and rejected, every covered fragment a
// depth failure. The triangles are large and random, many of them slivers,
// so that their edges cross the tiles' blocks at every angle and their
// bounding boxes cut blocks on all four sides.
PipelineStats renderBehindOccluder(bool occluder, bool triangles, RenderPath path) {
  struct Vertex {
    Vec4f position, color;
  };
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> pos(-1.6f, 1.6f), depth(0.1f, 0.9f), unit(0.0f, 1.0f);
  std::vector<Vertex> vertices;
  if (occluder) {
    for (const auto& c : {std::array{-1.0f, -1.0f},
                          {1.0f, -1.0f},
                          {1.0f, 1.0f},
                          {-1.0f, -1.0f},
                          {1.0f, 1.0f},
                          {-1.0f, 1.0f}}) {
      vertices.push_back({{c[0], c[1], -0.5f, 1.0f}, {1.0f, 0.0f, 0.0f, 1.0f}});
    }
  }
  for (int i = 0; i < (triangles ? 80 : 0); ++i) {
    Vec4f p[3];
    for (Vec4f& v : p) v = {pos(rng), pos(rng), depth(rng), 1.0f};
    if (i % 4 == 1) {
      // Vertices at pixel centres (some at a tile's edge), so that edges pass
      // exactly through pixel centres and the top-left rule decides them.
      std::uniform_int_distribution<int> px(-20, 270), py(-20, 210);
      for (Vec4f& v : p) {
        const int x = i % 8 == 1 ? 64 * (px(rng) / 64) : px(rng);
        v.x = (float(x) + 0.5f) * 2.0f / 250.0f - 1.0f;
        v.y = (float(py(rng)) + 0.5f) * 2.0f / 190.0f - 1.0f;
      }
    } else if (i % 3 == 0) {
      // A sliver: the third vertex just off the line through the first two.
      const float t = unit(rng), off = 0.002f + 0.02f * unit(rng);
      p[2] = {p[0].x + t * (p[1].x - p[0].x) + off, p[0].y + t * (p[1].y - p[0].y) - off, p[2].z, 1.0f};
    }
    for (const Vec4f& v : p) vertices.push_back({v, {unit(rng), unit(rng), unit(rng), 1.0f}});
  }
  const Buffer buffer = Buffer::from(vertices);
  VertexInputs inputs;
  inputs.bindings = {VertexBinding{sizeof(Vertex)}};
  inputs.buffers = {&buffer};
  inputs.attributes = {{0, 0, VertexFormat::Float4, 0}, {1, 0, VertexFormat::Float4, 16}};
  ColorTarget color(250, 190, ColorFormat::RGBA8_UNorm);  // 4 x 3 tiles, the last ones cut
  DepthStencilTarget ds(250, 190, DepthFormat::D32_Float);
  color.clear({0.0f, 0.0f, 0.0f, 1.0f});
  ds.clear(1.0f, 0);
  PipelineState state;
  state.depth.testEnable = true;
  state.depth.writeEnable = true;
  state.depth.compare = CompareOp::Less;
  state.raster.cullMode = CullMode::None;
  Renderer renderer(1);
  renderer.setPath(path);
  renderer.setLaneWidth(path == RenderPath::Fast ? 16 : 4);
  ColorVs vs;
  ColorFs fs;
  const ShaderSet shaders = bindShaders(vs, fs);
  const Framebuffer fb{{&color}, &ds};
  DrawArgs args;
  if (occluder && triangles) {
    // Its own draw, so that the tile bounds the other triangles meet are its depth everywhere.
    args.count = 6;
    renderer.draw(fb, state, inputs, shaders, args);
    args.first = 6;
  }
  args.count = uint32_t(vertices.size()) - args.first;
  renderer.draw(fb, state, inputs, shaders, args);
  return renderer.stats();
}

TEST(FastPath, TrianglesHiddenFromWholeTilesAreCountedAsTheirBlocksWouldBe) {
  const PipelineStats hidden = renderBehindOccluder(true, true, RenderPath::Fast);
  const PipelineStats alone = renderBehindOccluder(false, true, RenderPath::Fast);
  const PipelineStats occluderOnly = renderBehindOccluder(true, false, RenderPath::Fast);
  const uint64_t covered = alone.depthFailed + alone.fragmentsPassed;
  ASSERT_GT(alone.blocksRasterized, 1000u);
  EXPECT_EQ(hidden.blocksRasterized, occluderOnly.blocksRasterized + alone.blocksRasterized);
  EXPECT_EQ(hidden.blocksRejectedHiZ, alone.blocksRasterized);
  EXPECT_EQ(hidden.depthFailed, covered);
  EXPECT_EQ(hidden.fragmentsPassed, uint64_t(250 * 190));
  EXPECT_EQ(sharedStats(hidden), sharedStats(renderBehindOccluder(true, true, RenderPath::Reference)));
}

// Auto renders in tile memory where a tile's targets wait for their clear
// (W3's two planes cover each tile once; W4's first batch) or its triangles
// cover it about twice over (W1's 16 full-screen quads), in place where
// neither holds (W4's later batches of small triangles, drawn over the
// first).
TEST(FastPath, AutoTileMemoryFollowsPendingClearsAndHowMuchOfATileTheTrianglesCover) {
  const Frame w1 = renderWorkload("W1", {RenderPath::Fast, 16, 2});
  EXPECT_EQ(w1.tilesInTileMemory, w1.tilesTouched);
  const Frame w3 = renderWorkload("W3", {RenderPath::Fast, 16, 2});
  EXPECT_GT(w3.tilesTouched, 0u);
  EXPECT_EQ(w3.tilesInTileMemory, w3.tilesTouched);
  const Frame w4 = renderWorkload("W4", {RenderPath::Fast, 16, 2});
  EXPECT_GT(w4.tilesTouched, 0u);
  EXPECT_GT(w4.tilesInTileMemory, 0u);
  EXPECT_LT(w4.tilesInTileMemory, w4.tilesTouched);
}

// Without pending clears, Auto renders a tile in tile memory when its triangles' bounding boxes
// (clipped to the tile) add up to twice its pixels, counted as the front end bins them: one
// triangle over the whole target covers each tile once, two cover each twice.
TEST(FastPath, AutoTileMemoryAddsUpTheTrianglesBoundingBoxesOverEachTile) {
  ColorTarget color(128, 128, ColorFormat::RGBA8_UNorm);  // 2 x 2 tiles
  DepthStencilTarget ds(128, 128, DepthFormat::D32_Float);
  color.clear({0.0f, 0.0f, 0.0f, 1.0f});
  ds.clear(1.0f, 0);
  const Framebuffer fb{{&color}, &ds};
  PipelineState state;
  state.depth.testEnable = true;
  state.depth.writeEnable = true;
  state.depth.compare = CompareOp::LessOrEqual;
  state.raster.cullMode = CullMode::None;
  ColorVs vs;
  ColorFs fs;
  const ShaderSet shaders = bindShaders(vs, fs);
  const std::vector<Vec4f> big = {{-1, -1, 0.5f, 1}, {3, -1, 0.5f, 1}, {-1, 3, 0.5f, 1}};
  const std::vector<Vec4f> grey(3, Vec4f{0.5f, 0.5f, 0.5f, 1});
  for (int threads : {1, 2}) {
    SCOPED_TRACE("threads=" + std::to_string(threads));
    Renderer renderer(threads);
    renderer.setPath(RenderPath::Fast);
    test::drawTriangleList(renderer, fb, state, shaders, big, {grey});  // takes the pending clears
    renderer.resetStats();
    test::drawTriangleList(renderer, fb, state, shaders, big, {grey});
    EXPECT_EQ(renderer.stats().tilesTouched, 4u);
    EXPECT_EQ(renderer.stats().tilesInTileMemory, 0u);
    renderer.resetStats();
    std::vector<Vec4f> twice = big, greyTwice = grey;
    twice.insert(twice.end(), big.begin(), big.end());
    greyTwice.insert(greyTwice.end(), grey.begin(), grey.end());
    test::drawTriangleList(renderer, fb, state, shaders, twice, {greyTwice});
    EXPECT_EQ(renderer.stats().tilesTouched, 4u);
    EXPECT_EQ(renderer.stats().tilesInTileMemory, 4u);
  }
}

// Without TESSERA_LANES: 16 lanes where a Float<16> is one register (an AVX-512 build), else 8.
TEST(FastPath, DefaultLaneWidthFollowsTheBuildsRegisters) {
  unsetenv("TESSERA_LANES");
#if defined(__AVX512F__)
  EXPECT_EQ(Renderer(1).laneWidth(), 16);
#else
  EXPECT_EQ(Renderer(1).laneWidth(), 8);
#endif
}

TEST(FastPath, BadLaneWidthsAreRefused) {
  Renderer r(1);
  EXPECT_THROW(r.setLaneWidth(5), Error);
  EXPECT_THROW(r.setLaneWidth(32), Error);
  r.setLaneWidth(16);
  EXPECT_EQ(r.laneWidth(), 16);
  setenv("TESSERA_LANES", "12", 1);
  EXPECT_THROW(Renderer(1), Error);
  setenv("TESSERA_LANES", "4", 1);
  EXPECT_EQ(Renderer(1).laneWidth(), 4);
  unsetenv("TESSERA_LANES");
  setenv("TESSERA_PATH", "slow", 1);
  EXPECT_THROW(Renderer(1), Error);
  setenv("TESSERA_PATH", "reference", 1);
  EXPECT_EQ(Renderer(1).path(), RenderPath::Reference);
  unsetenv("TESSERA_PATH");
}

}  // namespace
}  // namespace tessera
