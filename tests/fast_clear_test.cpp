// Fast clears: a clear is recorded per tile and written only when a draw
// renders the tile or something reads the pixels. None of that may be visible:
// every accessor sees the cleared values, a draw sees them under its
// triangles, and the image equals the reference path's at every thread count.
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/tessera.hpp>

#include "render_test_util.hpp"

namespace tessera {
namespace {

using test::ConstantColorFs;
using test::PassThroughVs;

constexpr int kW = 200, kH = 150;  // 4 x 3 tiles, the last column and row partial

// A small triangle inside the top-left tile only, at depth 0.
std::vector<Vec4f> cornerTriangle() {
  return {test::imageToClip(4, 4, kW, kH), test::imageToClip(40, 4, kW, kH),
          test::imageToClip(4, 40, kW, kH)};
}

PipelineState depthTested() {
  PipelineState state;
  state.depth.testEnable = true;
  state.depth.compare = CompareOp::Less;
  return state;
}

void drawCorner(Renderer& renderer, ColorTarget& color, DepthStencilTarget& ds, Vec4f rgba = {1, 0, 0, 1}) {
  PassThroughVs<0> vs;
  ConstantColorFs fs{rgba};
  test::drawTriangleList(renderer, {{&color}, &ds}, depthTested(), bindShaders(vs, fs), cornerTriangle());
}

TEST(FastClear, EveryAccessorSeesAPendingClear) {
  ColorTarget color(kW, kH);
  color.clear({0.0f, 0.5f, 1.0f, 1.0f});
  EXPECT_EQ(test::rgba8(color, kW - 1, kH - 1)[1], 128);
  const ColorTarget& constColor = color;
  color.clear({1.0f, 0.0f, 0.0f, 1.0f});
  EXPECT_EQ(constColor.bytes()[0], std::byte{255});
  color.clear({0.2f, 0.0f, 0.0f, 1.0f});
  EXPECT_EQ(color.toRGBA8()[size_t(kW * kH - 1) * 4], 51);
  color.clear({0.0f, 0.0f, 1.0f, 1.0f});
  EXPECT_FLOAT_EQ(color.read(100, 100).z, 1.0f);

  DepthStencilTarget ds(kW, kH, DepthFormat::D24_UNorm_S8_UInt);
  ds.clear(0.25f, 7);
  EXPECT_NEAR(ds.depth(kW - 1, kH - 1), 0.25f, 1e-7);
  EXPECT_EQ(ds.stencil(kW - 1, 0), 7);
  ds.clear(1.0f, 9);
  EXPECT_EQ(ds.depthRow(kH - 1)[kW - 1], 0xffffffu);
  // A clear of one aspect keeps the other aspect's pending clear.
  ds.clear(0.5f, 3);
  ds.clearDepth(1.0f);
  EXPECT_EQ(ds.stencil(kW - 1, kH - 1), 3);
  EXPECT_EQ(ds.depth(0, 0), 1.0f);
}

TEST(FastClear, ConcurrentReadersOfAConstTargetSeeTheClear) {
  ColorTarget color(kW, kH);
  color.clear({0.0f, 1.0f, 0.0f, 1.0f});
  const ColorTarget& c = color;
  std::vector<uint8_t> a, b;
  std::thread t([&] { a = c.toRGBA8(); });
  b = c.toRGBA8();
  t.join();
  EXPECT_EQ(a, b);
  EXPECT_EQ(a[size_t(kW * kH - 1) * 4 + 1], 255);
}

TEST(FastClear, TilesADrawDoesNotTouchStillReadAsCleared) {
  for (const int threads : {1, 2, 3}) {
    SCOPED_TRACE(threads);
    Renderer renderer(threads);
    ColorTarget color(kW, kH);
    DepthStencilTarget ds(kW, kH);
    color.clear({0.0f, 0.0f, 1.0f, 1.0f});
    ds.clear(1.0f);
    drawCorner(renderer, color, ds);
    EXPECT_EQ(test::rgba8(color, 10, 10)[0], 255);          // drawn
    EXPECT_EQ(test::rgba8(color, 60, 60)[2], 255);          // the drawn tile, outside the triangle
    EXPECT_EQ(test::rgba8(color, kW - 1, kH - 1)[2], 255);  // untouched tiles
    EXPECT_EQ(test::rgba8(color, kW - 1, kH - 1)[0], 0);
    EXPECT_EQ(ds.depth(10, 10), 0.5f);
    EXPECT_EQ(ds.depth(kW - 1, kH - 1), 1.0f);
  }
}

// A draw that does not test depth leaves the depth clear pending where it
// draws: the depth still reads as cleared, and a later depth-tested draw
// tests against it (the reference path writes the clear before the draw).
TEST(FastClear, ADrawWithoutDepthTestKeepsTheDepthClear) {
  auto frame = [](RenderPath path, int threads) {
    Renderer renderer(threads);
    renderer.setPath(path);
    ColorTarget color(kW, kH);
    DepthStencilTarget ds(kW, kH);
    color.clear({0.0f, 0.0f, 0.0f, 1.0f});
    ds.clear(0.25f);
    PassThroughVs<0> vs;
    ConstantColorFs blue{{0.0f, 0.0f, 1.0f, 1.0f}};
    const std::vector<Vec4f> screen = {{-1, -1, 0, 1}, {3, -1, 0, 1}, {-1, 3, 0, 1}};
    test::drawTriangleList(renderer, {{&color}, &ds}, PipelineState{}, bindShaders(vs, blue), screen);
    const float afterColorOnly = ds.depth(kW / 2, kH / 2);
    drawCorner(renderer, color, ds);  // at depth 0.5: fails against 0.25
    return std::make_tuple(color.toRGBA8(), afterColorOnly, ds.depth(10, 10));
  };
  const auto reference = frame(RenderPath::Reference, 1);
  EXPECT_EQ(std::get<0>(reference)[(10 * kW + 10) * 4 + 2], 255);  // blue: the corner failed
  for (const int threads : {1, 2}) {
    const auto fast = frame(RenderPath::Fast, threads);
    EXPECT_EQ(std::get<0>(fast), std::get<0>(reference)) << threads << " threads";
    EXPECT_EQ(std::get<1>(fast), 0.25f) << threads << " threads";
    EXPECT_EQ(std::get<2>(fast), 0.25f) << threads << " threads";
  }
}

// The same frames on the fast path (clears written tile by tile) and on the
// reference path (clears written before the draw): clear, draw, clear again
// to other values, draw again; with an application write between.
TEST(FastClear, FramesMatchTheReferencePath) {
  auto frame = [](RenderPath path, int threads) {
    Renderer renderer(threads);
    renderer.setPath(path);
    ColorTarget color(kW, kH);
    DepthStencilTarget ds(kW, kH);
    color.clear({0.1f, 0.2f, 0.3f, 1.0f});
    ds.clear(1.0f);
    drawCorner(renderer, color, ds);
    color.clear({0.9f, 0.8f, 0.7f, 1.0f});
    ds.clear(0.75f);
    // The application's own depth write (after the clear) must hold: the
    // triangle at depth 0.5 fails against it there.
    ds.depthRow(10)[10] = ds.encodeDepth(0.25f);
    drawCorner(renderer, color, ds, {0.0f, 1.0f, 0.0f, 1.0f});
    std::vector<float> depth;
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) depth.push_back(ds.depth(x, y));
    }
    return std::make_pair(color.toRGBA8(), depth);
  };
  const auto reference = frame(RenderPath::Reference, 1);
  EXPECT_EQ(reference.first[(10 * kW + 10) * 4 + 0], 230);  // kept the second clear's colour
  EXPECT_EQ(reference.first[(12 * kW + 12) * 4 + 1], 255);
  for (const int threads : {1, 2, 8}) {
    const auto fast = frame(RenderPath::Fast, threads);
    EXPECT_EQ(fast.first, reference.first) << threads << " threads";
    EXPECT_EQ(fast.second, reference.second) << threads << " threads";
  }
}

TEST(FastClear, MultisampledPlanesAndCopies) {
  Renderer renderer(2);
  ColorTarget color(kW, kH, ColorFormat::RGBA8_UNorm, 4);
  DepthStencilTarget ds(kW, kH, DepthFormat::D32_Float, 4);
  color.clear({1.0f, 1.0f, 1.0f, 1.0f});
  ds.clear(1.0f);
  drawCorner(renderer, color, ds, {0.0f, 0.0f, 0.0f, 1.0f});
  for (int s = 0; s < 4; ++s) {
    EXPECT_EQ(reinterpret_cast<const uint8_t*>(color.samplePixel(kW - 1, kH - 1, s))[0], 255) << s;
    EXPECT_EQ(ds.depth(kW - 1, kH - 1, s), 1.0f) << s;
    EXPECT_EQ(reinterpret_cast<const uint8_t*>(color.samplePixel(10, 10, s))[0], 0) << s;
  }
  // A copy or a move of a target with pending tiles carries the cleared values.
  ColorTarget pending(kW, kH);
  pending.clear({0.0f, 1.0f, 0.0f, 1.0f});
  const ColorTarget copy = pending;
  EXPECT_EQ(test::rgba8(copy, kW - 1, kH - 1)[1], 255);
  pending.clear({1.0f, 0.0f, 0.0f, 1.0f});
  const ColorTarget moved = std::move(pending);
  EXPECT_EQ(test::rgba8(moved, kW - 1, kH - 1)[0], 255);
  DepthStencilTarget depthPending(kW, kH);
  depthPending.clear(0.5f);
  DepthStencilTarget depthCopy(1, 1);
  depthCopy = depthPending;
  EXPECT_EQ(depthCopy.depth(kW - 1, kH - 1), 0.5f);
}

}  // namespace
}  // namespace tessera
