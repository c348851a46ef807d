// Determinism across thread counts: the threaded tiled back end must give
// the same bits and the same statistics as the single-threaded reference
// path, for order-dependent work (blending, depth, stencil) and across tiles.
#include <cstdlib>
#include <random>

#include <gtest/gtest.h>

#include <tessera/tessera.hpp>

#include "bench/workloads.hpp"
#include "demo/demo_scene.hpp"
#include "render_test_util.hpp"

namespace tessera {
namespace {

constexpr int kThreadCounts[] = {1, 2, 3, 8};

// Position and colour (attributes 0 and 1) passed through; colour = varyings 0..3.
using ColorVs = test::PassThroughVs<4>;
using ColorFs = test::VaryingColorFs;

struct Frame {
  std::vector<uint8_t> color;
  std::vector<float> depth;
  std::vector<uint8_t> stencil;
  std::string stats;
};

void expectSameFrame(const Frame& a, const Frame& b, int threads) {
  EXPECT_TRUE(a.color == b.color) << "colour differs at " << threads << " threads";
  EXPECT_TRUE(a.depth == b.depth) << "depth differs at " << threads << " threads";
  EXPECT_TRUE(a.stencil == b.stencil) << "stencil differs at " << threads << " threads";
  EXPECT_EQ(a.stats, b.stats) << "statistics differ at " << threads << " threads";
}

// 3,000 random overlapping triangles, blended (order-dependent), depth-tested
// with LessOrEqual and counting overdraw in the stencil, over a 200x150
// target: every tile sees many triangles, and most triangles span tiles.
Frame renderRandomScene(int threads) {
  struct Vertex {
    Vec4f position, color;
  };
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> pos(-1.3f, 1.3f), depth(-1.0f, 1.0f), unit(0.0f, 1.0f);
  std::vector<Vertex> vertices;
  for (int i = 0; i < 3000 * 3; ++i) {
    vertices.push_back(
        {{pos(rng), pos(rng), depth(rng), 1.0f}, {unit(rng), unit(rng), unit(rng), unit(rng)}});
  }
  const Buffer buffer = Buffer::from(vertices);
  VertexInputs inputs;
  inputs.bindings = {VertexBinding{sizeof(Vertex)}};
  inputs.buffers = {&buffer};
  inputs.attributes = {{0, 0, VertexFormat::Float4, 0}, {1, 0, VertexFormat::Float4, 16}};

  ColorVs vs;
  ColorFs fs;

  ColorTarget color(200, 150);
  DepthStencilTarget ds(200, 150, DepthFormat::D24_UNorm_S8_UInt);
  color.clear({0.2f, 0.3f, 0.4f, 1.0f});
  ds.clear(1.0f, 0);
  PipelineState state;
  state.depth.testEnable = true;
  state.depth.compare = CompareOp::LessOrEqual;
  state.stencil.enable = true;
  state.stencil.front.passOp = state.stencil.back.passOp = StencilOp::IncrementWrap;
  state.stencil.front.depthFailOp = state.stencil.back.depthFailOp = StencilOp::Invert;
  BlendTargetState& b = state.blend.targets[0];
  b.enable = true;
  b.srcColor = BlendFactor::SrcAlpha;
  b.dstColor = BlendFactor::OneMinusSrcAlpha;
  b.srcAlpha = BlendFactor::One;
  b.dstAlpha = BlendFactor::OneMinusSrcAlpha;

  Renderer renderer(threads);
  EXPECT_EQ(renderer.threadCount(), threads);
  DrawArgs args;
  args.count = uint32_t(vertices.size());
  renderer.draw({{&color}, &ds}, state, inputs, bindShaders(vs, fs), args);

  Frame f;
  f.color = color.toRGBA8();
  for (int y = 0; y < 150; ++y) {
    for (int x = 0; x < 200; ++x) {
      f.depth.push_back(ds.depth(x, y));
      f.stencil.push_back(ds.stencil(x, y));
    }
  }
  f.stats = renderer.stats().toString();
  return f;
}

TEST(Threading, RandomBlendedSceneIsBitIdenticalAtEveryThreadCount) {
  const Frame reference = renderRandomScene(1);
  for (const int threads : kThreadCounts) expectSameFrame(reference, renderRandomScene(threads), threads);
}

Frame renderWorkload(const std::string& id, int threads) {
  bench::WorkloadOptions options;
  options.width = 320;
  options.height = 180;
  // W4: 65,536 triangles, four windows of the parallel front end (and more batches), so that the
  // comparisons cross their boundaries.
  options.stacks = 128;
  options.slices = 256;
  auto w = bench::makeWorkload(id, options);
  EXPECT_TRUE(w) << id;
  w->setThreads(threads);
  EXPECT_EQ(w->threads(), threads);
  w->renderFrame();
  Frame f;
  f.color = w->color().toRGBA8();
  for (int y = 0; y < w->height(); ++y) {
    for (int x = 0; x < w->width(); ++x) f.depth.push_back(w->depth().depth(x, y));
  }
  f.stats = w->stats().toString();
  return f;
}

TEST(Threading, WorkloadsAreBitIdenticalAtEveryThreadCount) {
  for (const std::string id : {"W1", "W2", "W4", "W4-MSAA4"}) {
    SCOPED_TRACE(id);
    const Frame reference = renderWorkload(id, 1);
    for (const int threads : kThreadCounts) expectSameFrame(reference, renderWorkload(id, threads), threads);
  }
}

TEST(Threading, DemoSceneIsBitIdenticalWithTheThreadCountFromTheEnvironment) {
  auto render = [](const char* threads) {
    setenv("TESSERA_THREADS", threads, 1);
    ColorTarget color(320, 180);
    DepthStencilTarget depth(320, 180);
    const scene::SceneRenderStats stats = demo::renderDemoScene(color, depth);
    unsetenv("TESSERA_THREADS");
    return std::make_pair(color.toRGBA8(), stats.toString());
  };
  const auto reference = render("1");
  for (const char* threads : {"2", "3", "8"}) {
    const auto frame = render(threads);
    EXPECT_TRUE(frame.first == reference.first) << threads << " threads";
    EXPECT_EQ(frame.second, reference.second) << threads << " threads";
  }
}

TEST(Threading, BadThreadCountsAreRefused) {
  EXPECT_THROW(Renderer(300), Error);
  setenv("TESSERA_THREADS", "lots", 1);
  EXPECT_THROW(Renderer(), Error);
  setenv("TESSERA_THREADS", "0", 1);
  EXPECT_THROW(Renderer(), Error);
  setenv("TESSERA_THREADS", "4", 1);
  EXPECT_EQ(Renderer().threadCount(), 4);
  unsetenv("TESSERA_THREADS");
  EXPECT_EQ(Renderer(1).threadCount(), 1);
}

}  // namespace
}  // namespace tessera
