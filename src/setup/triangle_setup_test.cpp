#include "setup/triangle_setup.hpp"

#include <gtest/gtest.h>

namespace tessera::setup {
namespace {

// A context whose viewport maps clip (x, y) in [-1, 1] onto a 16x16 target
// (Direct3D convention: image y = 8 - 8 y_ndc).
TriangleSetupContext context16() {
  TriangleSetupContext ctx;
  ctx.viewport = ViewportTransform(Viewport{0, 0, 16, 16, 0, 1}, Convention::Direct3D, 16);
  ctx.scissor = PixelRect{0, 0, 16, 16};
  return ctx;
}

// Clip-space vertex at image position (x, y) with w = 1.
struct Vertex {
  float f[5];
};
Vertex at(float x, float y) { return Vertex{{x / 8.0f - 1.0f, 1.0f - y / 8.0f, 0.5f, 1.0f, 0.0f}}; }

SetupResult setup(const TriangleSetupContext& ctx, Vertex a, Vertex b, Vertex c, TriangleSetup& t) {
  const float* v[3] = {a.f, b.f, c.f};
  return setupTriangle(ctx, v, t);
}

TEST(TriangleSetup, ClassifiesTopAndLeftEdgesAsSeenInTheImage) {
  TriangleSetup t;
  // Clockwise in the image: top edge (0,0)-(8,0), right-down diagonal, left edge (0,8)-(0,0).
  ASSERT_EQ(setup(context16(), at(0, 0), at(8, 0), at(0, 8), t), SetupResult::Ok);
  EXPECT_GT(t.area2, 0);
  // Edge i runs from vertex i+1 to vertex i+2: e2 = v0->v1 (top), e1 = v2->v0 (left), e0 the diagonal.
  EXPECT_TRUE(t.topLeft[2]);
  EXPECT_TRUE(t.topLeft[1]);
  EXPECT_FALSE(t.topLeft[0]);
}

TEST(TriangleSetup, CounterClockwiseInputIsReorderedAndFacesFollowFrontFace) {
  TriangleSetupContext ctx = context16();
  TriangleSetup t;
  // Counter-clockwise as seen: (0,0) -> (0,8) -> (8,0).
  ASSERT_EQ(setup(ctx, at(0, 0), at(0, 8), at(8, 0), t), SetupResult::Ok);
  EXPECT_GT(t.area2, 0);
  EXPECT_TRUE(t.frontFacing);
  ctx.frontFace = FrontFace::Clockwise;
  ASSERT_EQ(setup(ctx, at(0, 0), at(0, 8), at(8, 0), t), SetupResult::Ok);
  EXPECT_FALSE(t.frontFacing);
  ctx.cullMode = CullMode::Back;
  EXPECT_EQ(setup(ctx, at(0, 0), at(0, 8), at(8, 0), t), SetupResult::CulledFace);
  ctx.cullMode = CullMode::FrontAndBack;
  EXPECT_EQ(setup(ctx, at(0, 0), at(8, 0), at(0, 8), t), SetupResult::CulledFace);
}

TEST(TriangleSetup, ZeroAreaAfterSnappingIsCulled) {
  TriangleSetup t;
  EXPECT_EQ(setup(context16(), at(1, 1), at(5, 5), at(9, 9), t), SetupResult::CulledArea);
  // Closer than 1/512 pixel snaps onto the same sub-pixel point.
  EXPECT_EQ(setup(context16(), at(1, 1), at(1.001f, 1), at(1, 1.001f), t), SetupResult::CulledArea);
}

TEST(TriangleSetup, BoundsCoverPixelCentresOnlyAndClipToTheScissor) {
  TriangleSetupContext ctx = context16();
  TriangleSetup t;
  ASSERT_EQ(setup(ctx, at(2.5f, 3.2f), at(6.5f, 3.2f), at(2.5f, 7.9f), t), SetupResult::Ok);
  // Centres x + 0.5 in [2.5, 6.5] -> x 2..6; y + 0.5 in [3.2, 7.9] -> y 3..7.
  EXPECT_EQ(t.bounds.x0, 2);
  EXPECT_EQ(t.bounds.x1, 7);
  EXPECT_EQ(t.bounds.y0, 3);
  EXPECT_EQ(t.bounds.y1, 8);
  ctx.scissor = PixelRect{4, 0, 16, 5};
  ASSERT_EQ(setup(ctx, at(2.5f, 3.2f), at(6.5f, 3.2f), at(2.5f, 7.9f), t), SetupResult::Ok);
  EXPECT_EQ(t.bounds.x0, 4);
  EXPECT_EQ(t.bounds.y1, 5);
}

TEST(TriangleSetup, EdgeFunctionsAreExactAtPixelCentres) {
  TriangleSetup t;
  ASSERT_EQ(setup(context16(), at(0, 0), at(8, 0), at(0, 8), t), SetupResult::Ok);
  // The centre (3.5, 4.5) lies on the diagonal x + y = 8: E0 is exactly zero there,
  // and the diagonal is neither top nor left, so the centre is not covered.
  const int64_t cx = 3 * 256 + 128, cy = 4 * 256 + 128;
  const int64_t e[3] = {t.edge(0, cx, cy), t.edge(1, cx, cy), t.edge(2, cx, cy)};
  EXPECT_EQ(e[0], 0);
  EXPECT_FALSE(t.covers(e));
  EXPECT_EQ(e[0] + e[1] + e[2], t.area2);
}

TEST(TriangleSetup, SlopeScaledDepthBiasFollowsTheFormula) {
  TriangleSetupContext ctx = context16();
  ctx.biasSlope = 2.0f;
  ctx.biasConstant = 3.0f;
  ctx.floatDepth = false;
  ctx.depthBits = 24;
  Vertex a = at(0, 0), b = at(8, 0), c = at(0, 8);
  b.f[2] = 0.5f + 0.08f;  // dz/dx = 0.08 / 8 = 0.01 per pixel; dz/dy = 0
  TriangleSetup t;
  ASSERT_EQ(setup(ctx, a, b, c, t), SetupResult::Ok);
  EXPECT_NEAR(t.depthBias, 2.0 * 0.01 + 3.0 / 16777216.0, 1e-7);
}

}  // namespace
}  // namespace tessera::setup
