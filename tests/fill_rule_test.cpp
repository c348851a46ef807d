// The top-left fill rule as the image is seen (top row first), in both
// conventions: pixel centres exactly on a shared edge belong to exactly one of
// the two triangles, the one for which the edge is a top edge (horizontal, the
// triangle below it) or a left edge (the triangle to its right).
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/tessera.hpp>

#include "render_test_util.hpp"

namespace tessera {
namespace {

constexpr int kSize = 16;

struct Hits {
  std::vector<uint8_t> a, b;  // per pixel: hits by triangle A (red), by triangle B (green)
};

// Draws triangles A and B (image-space pixel coordinates) in one draw with additive
// blending, A adding 1/255 to red and B 1/255 to green, so double hits show as 2.
Hits drawPair(Convention convention, bool reversed, std::vector<Vec2d> a, std::vector<Vec2d> b) {
  if (reversed) {
    std::swap(a[1], a[2]);
    std::swap(b[1], b[2]);
  }
  std::vector<Vec4f> pos, col;
  const Vec4f red{1.0f / 255, 0, 0, 0}, green{0, 1.0f / 255, 0, 0};
  for (const auto& p : a) pos.push_back(test::imageToClip(p.x, p.y, kSize, kSize)), col.push_back(red);
  for (const auto& p : b) pos.push_back(test::imageToClip(p.x, p.y, kSize, kSize)), col.push_back(green);
  ColorTarget target(kSize, kSize);
  target.clear({0, 0, 0, 0});
  Framebuffer fb{{&target}, nullptr};
  PipelineState state;
  state.raster.convention = convention;
  auto& blend = state.blend.targets[0];
  blend.enable = true;
  blend.srcColor = blend.dstColor = blend.srcAlpha = blend.dstAlpha = BlendFactor::One;
  test::PassThroughVs<4> vs;
  test::VaryingColorFs fs;
  Renderer renderer;
  test::drawTriangleList(renderer, fb, state, bindShaders(vs, fs), pos, {col});
  Hits h;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      h.a.push_back(test::rgba8(target, x, y)[0]);
      h.b.push_back(test::rgba8(target, x, y)[1]);
    }
  return h;
}

std::vector<uint8_t> maskOf(int width, bool (*in)(int x, int y)) {
  std::vector<uint8_t> m(size_t(width) * width);
  for (int y = 0; y < width; ++y)
    for (int x = 0; x < width; ++x) m[size_t(y) * width + x] = in(x, y) ? 1 : 0;
  return m;
}

struct Case {
  Convention convention;
  bool reversed;
};

class FillRuleTest : public ::testing::TestWithParam<Case> {};

TEST_P(FillRuleTest, CentresOnASharedVerticalEdgeBelongToTheTriangleOnItsRight) {
  // Shared edge x = 4.5 from y = 1.25 to 11.75 runs through the centres of column 4, rows 1..11.
  const std::vector<Vec2d> left{{4.5, 1.25}, {4.5, 11.75}, {1.0, 6.5}};
  const std::vector<Vec2d> right{{4.5, 1.25}, {4.5, 11.75}, {9.0, 6.5}};
  const Hits h = drawPair(GetParam().convention, GetParam().reversed, left, right);
  for (int y = 1; y <= 11; ++y) {
    EXPECT_EQ(h.a[y * kSize + 4], 0) << "row " << y << ": the left triangle owns a centre of its right edge";
    EXPECT_EQ(h.b[y * kSize + 4], 1) << "row " << y
                                     << ": the right triangle misses a centre of its left edge";
  }
  EXPECT_EQ(h.a, test::referenceMask(kSize, kSize, left))
      << test::maskDiff(h.a, test::referenceMask(kSize, kSize, left), kSize);
  EXPECT_EQ(h.b, test::referenceMask(kSize, kSize, right))
      << test::maskDiff(h.b, test::referenceMask(kSize, kSize, right), kSize);
}

TEST_P(FillRuleTest, CentresOnASharedHorizontalEdgeBelongToTheTriangleBelowIt) {
  // Shared edge y = 6.5 (image space) from x = 1.25 to 12.75 runs through the centres of row 6.
  const std::vector<Vec2d> above{{1.25, 6.5}, {12.75, 6.5}, {7.0, 1.0}};
  const std::vector<Vec2d> below{{1.25, 6.5}, {12.75, 6.5}, {7.0, 12.0}};
  const Hits h = drawPair(GetParam().convention, GetParam().reversed, above, below);
  for (int x = 1; x <= 12; ++x) {
    EXPECT_EQ(h.a[6 * kSize + x], 0) << "column " << x
                                     << ": the triangle above owns a centre of its bottom edge";
    EXPECT_EQ(h.b[6 * kSize + x], 1) << "column " << x
                                     << ": the triangle below misses a centre of its top edge";
  }
  EXPECT_EQ(h.a, test::referenceMask(kSize, kSize, above))
      << test::maskDiff(h.a, test::referenceMask(kSize, kSize, above), kSize);
  EXPECT_EQ(h.b, test::referenceMask(kSize, kSize, below))
      << test::maskDiff(h.b, test::referenceMask(kSize, kSize, below), kSize);
}

TEST_P(FillRuleTest, SquareSplitAlongTheMainDiagonalGivesTheDiagonalToTheUpperRightHalf) {
  // Square with corners on the centres (0.5, 0.5) .. (7.5, 7.5): the diagonal runs from the
  // top-left to the bottom-right corner; it is a left edge of the upper-right half.
  const std::vector<Vec2d> upperRight{{0.5, 0.5}, {7.5, 7.5}, {7.5, 0.5}};
  const std::vector<Vec2d> lowerLeft{{0.5, 0.5}, {0.5, 7.5}, {7.5, 7.5}};
  const Hits h = drawPair(GetParam().convention, GetParam().reversed, upperRight, lowerLeft);
  // Column 7 and row 7 lie on right and bottom edges: no centre there is covered.
  EXPECT_EQ(h.a, maskOf(kSize, [](int x, int y) { return y <= x && x <= 6; }))
      << test::maskDiff(h.a, maskOf(kSize, [](int x, int y) { return y <= x && x <= 6; }), kSize);
  EXPECT_EQ(h.b, maskOf(kSize, [](int x, int y) { return x < y && y <= 6; }))
      << test::maskDiff(h.b, maskOf(kSize, [](int x, int y) { return x < y && y <= 6; }), kSize);
}

TEST_P(FillRuleTest, SquareSplitAlongTheAntiDiagonalGivesTheDiagonalToTheLowerRightHalf) {
  // The anti-diagonal runs from the top-right to the bottom-left corner: a right edge of the
  // upper-left half and a left edge of the lower-right half.
  const std::vector<Vec2d> upperLeft{{0.5, 0.5}, {7.5, 0.5}, {0.5, 7.5}};
  const std::vector<Vec2d> lowerRight{{7.5, 0.5}, {7.5, 7.5}, {0.5, 7.5}};
  const Hits h = drawPair(GetParam().convention, GetParam().reversed, upperLeft, lowerRight);
  auto ul = [](int x, int y) { return x + y <= 6; };
  auto lr = [](int x, int y) { return x + y >= 7 && x <= 6 && y <= 6; };
  EXPECT_EQ(h.a, maskOf(kSize, ul)) << test::maskDiff(h.a, maskOf(kSize, ul), kSize);
  EXPECT_EQ(h.b, maskOf(kSize, lr)) << test::maskDiff(h.b, maskOf(kSize, lr), kSize);
}

TEST_P(FillRuleTest, UnitSquareSplitThroughItsPixelCentreCoversThatPixelOnceFromTheLowerRightHalf) {
  // The pixel square [5, 6]^2 split along the anti-diagonal through the centre (5.5, 5.5):
  // the upper-left half has it on a right edge and covers nothing at all.
  const std::vector<Vec2d> upperLeft{{5, 5}, {6, 5}, {5, 6}};
  const std::vector<Vec2d> lowerRight{{6, 5}, {6, 6}, {5, 6}};
  const Hits h = drawPair(GetParam().convention, GetParam().reversed, upperLeft, lowerRight);
  std::vector<uint8_t> only55(kSize * kSize);
  only55[5 * kSize + 5] = 1;
  EXPECT_EQ(h.a, std::vector<uint8_t>(kSize * kSize))
      << test::maskDiff(h.a, std::vector<uint8_t>(kSize * kSize), kSize);
  EXPECT_EQ(h.b, only55) << test::maskDiff(h.b, only55, kSize);
}

TEST_P(FillRuleTest, SubPixelTriangleAroundACentreCoversExactlyThatPixel) {
  const std::vector<Vec2d> tiny{{5.125, 5.125}, {5.875, 5.25}, {5.375, 5.875}};
  const std::vector<Vec2d> elsewhere{
      {10.125, 10.125}, {10.375, 10.125}, {10.125, 10.375}};  // no centre inside
  const Hits h = drawPair(GetParam().convention, GetParam().reversed, tiny, elsewhere);
  std::vector<uint8_t> only55(kSize * kSize);
  only55[5 * kSize + 5] = 1;
  EXPECT_EQ(h.a, only55) << test::maskDiff(h.a, only55, kSize);
  EXPECT_EQ(h.b, std::vector<uint8_t>(kSize * kSize))
      << test::maskDiff(h.b, std::vector<uint8_t>(kSize * kSize), kSize);
}

TEST_P(FillRuleTest, TrianglesWithAllVerticesOnCentresCoverTheirTopLeftClosedInterior) {
  // Upper-left: the top-left vertex (1.5, 1.5) is covered, the two on the hypotenuse (a right
  // edge) are not: x, y >= 1 and x + y <= 6, 15 pixels.
  const std::vector<Vec2d> upperLeft{{1.5, 1.5}, {6.5, 1.5}, {1.5, 6.5}};
  // Lower-right, offset by 8 columns: hypotenuse is a left edge (covered), the right column and
  // bottom row are not: x + y >= 7 (relative), x, y <= 5, 10 pixels.
  const std::vector<Vec2d> lowerRight{{14.5, 6.5}, {9.5, 6.5}, {14.5, 1.5}};
  const Hits h = drawPair(GetParam().convention, GetParam().reversed, upperLeft, lowerRight);
  auto ul = [](int x, int y) { return x >= 1 && y >= 1 && x + y <= 6; };
  auto lr = [](int x, int y) { return x >= 8 && (x - 8) + y >= 7 && x - 8 <= 5 && y <= 5; };
  EXPECT_EQ(h.a, maskOf(kSize, ul)) << test::maskDiff(h.a, maskOf(kSize, ul), kSize);
  EXPECT_EQ(h.b, maskOf(kSize, lr)) << test::maskDiff(h.b, maskOf(kSize, lr), kSize);
  int na = 0, nb = 0;
  for (int i = 0; i < kSize * kSize; ++i) na += h.a[i], nb += h.b[i];
  EXPECT_EQ(na, 15);
  EXPECT_EQ(nb, 10);
}

TEST_P(FillRuleTest, RandomQuarterPixelTrianglesMatchTheReferenceRule) {
  // Vertices on the quarter-pixel lattice put many edges and vertices exactly on centres.
  uint64_t s = 99;
  auto next = [&s](int n) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return int((s >> 33) % uint64_t(n));
  };
  for (int t = 0; t < 200; ++t) {
    std::vector<Vec2d> tri, none{{0, 0}, {0, 0}, {0, 0}};
    for (int v = 0; v < 3; ++v) tri.push_back({next(kSize * 4 + 1) / 4.0, next(kSize * 4 + 1) / 4.0});
    const Hits h = drawPair(GetParam().convention, GetParam().reversed, tri, none);
    const auto want = test::referenceMask(kSize, kSize, tri);
    ASSERT_EQ(h.a, want) << "triangle (" << tri[0].x << "," << tri[0].y << ") (" << tri[1].x << ","
                         << tri[1].y << ") (" << tri[2].x << "," << tri[2].y
                         << "): " << test::maskDiff(h.a, want, kSize);
  }
}

INSTANTIATE_TEST_SUITE_P(ConventionsAndWindings, FillRuleTest,
                         ::testing::Values(Case{Convention::OpenGL, false}, Case{Convention::OpenGL, true},
                                           Case{Convention::Direct3D, false},
                                           Case{Convention::Direct3D, true}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(test::name(info.param.convention)) +
                                  (info.param.reversed ? "Reversed" : "AsGiven");
                         });

}  // namespace
}  // namespace tessera
