// Clipping: triangles crossing the six planes of the view volume, vertices behind
// the eye, user clip distances, the viewport bound, non-finite and huge inputs,
// and Direct3D's [0, w] depth range. Pixel sets are compared against analytic
// expectations; pixels whose centre is within a small margin of a cut are
// skipped where the cut is computed in floating point (the margin is named).
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/tessera.hpp>

#include "render_test_util.hpp"

namespace tessera {
namespace {

constexpr int kSize = 64;

struct Ndc {
  double x, y;
};

// Signed distance (pixels, positive inside) of image point p to triangle a, b, c.
double triangleMargin(Vec2d a, Vec2d b, Vec2d c, Vec2d p) {
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (area < 0) std::swap(b, c);
  const Vec2d v[3] = {a, b, c};
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const Vec2d s = v[i], e = v[(i + 1) % 3];
    const double dx = e.x - s.x, dy = e.y - s.y;
    m = std::min(m, (dx * (p.y - s.y) - dy * (p.x - s.x)) / std::sqrt(dx * dx + dy * dy));
  }
  return m;
}

// Image-space position (pixels) of an NDC point for a full kSize x kSize viewport.
Vec2d ndcToImage(double x, double y) { return {(x + 1) * 0.5 * kSize, (1 - y) * 0.5 * kSize}; }

// Compares `got` with the pixels whose centre has margin(centre) > 0, ignoring
// pixels with |margin| < tolerance. Returns the number of pixels compared.
int expectCoverage(const std::vector<uint8_t>& got, const std::function<double(Vec2d)>& margin,
                   double tolerance, const std::string& what) {
  int compared = 0, bad = 0;
  std::string where;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const double m = margin({x + 0.5, y + 0.5});
      if (std::abs(m) < tolerance) continue;
      ++compared;
      if ((m > 0) != (got[size_t(y) * kSize + x] != 0)) {
        if (bad++ < 12)
          where += std::to_string(x) + "," + std::to_string(y) + (m > 0 ? "(missing) " : "(extra) ");
      }
    }
  EXPECT_EQ(bad, 0) << what << ": " << where;
  return compared;
}

struct Target {
  ColorTarget color{kSize, kSize};
  DepthStencilTarget depth{kSize, kSize, DepthFormat::D32_Float};
  Framebuffer fb{{&color}, &depth};
  Target() {
    color.clear({0, 0, 0, 0});
    depth.clear(1.0f);
  }
};

PipelineState stateFor(Convention c) {
  PipelineState s;
  s.raster.convention = c;
  return s;
}

void drawWhite(Target& t, const PipelineState& state, const std::vector<Vec4f>& clip) {
  test::PassThroughVs<0> vs;
  test::ConstantColorFs fs;
  Renderer r;
  test::drawTriangleList(r, t.fb, state, bindShaders(vs, fs), clip);
}

class ClippingTest : public ::testing::TestWithParam<Convention> {};

TEST_P(ClippingTest, TrianglesCrossingEachSidePlaneWithinTheGuardBandCoverExactlyTheirVisiblePixels) {
  // Vertices on the 1/256 grid (image space) with one corner 3 viewports beyond each side:
  // the guard band takes them unclipped, so the fill rule applies exactly.
  const std::vector<std::vector<Vec2d>> tris = {
      {{-150.25, 20.5}, {40.75, 5.25}, {30.5, 50.125}},  // left
      {{210.5, 40.5}, {20.25, 10.75}, {25.5, 60.25}},    // right
      {{30.5, -170.75}, {10.25, 40.5}, {55.125, 30.5}},  // top
      {{33.5, 230.25}, {5.5, 20.5}, {60.75, 12.25}},     // bottom
  };
  for (const auto& tri : tris) {
    Target t;
    std::vector<Vec4f> clip;
    for (const auto& p : tri) clip.push_back(test::imageToClip(p.x, p.y, kSize, kSize));
    drawWhite(t, stateFor(GetParam()), clip);
    const auto want = test::referenceMask(kSize, kSize, tri);
    const auto got = test::redMask(t.color);
    EXPECT_EQ(got, want) << test::maskDiff(got, want, kSize);
  }
}

TEST_P(ClippingTest, TrianglesCrossingEachSidePlaneFarBeyondTheGuardBandCoverTheirVisiblePixels) {
  // One vertex at NDC +-2000 (64000 px from the centre, past kGuardBandPixels), or +-1e6 (past what
  // the rasterizer's fixed point holds, so that only the clipper can draw it): the cut points are
  // computed in float, so centres within 1e-3 px of an edge are not compared.
  const std::vector<std::vector<Ndc>> tris = {
      {{-2000, 0.3}, {0.8, -0.9}, {0.6, 0.7}},  {{2000, -0.2}, {-0.7, 0.8}, {-0.5, -0.6}},
      {{0.1, 2000}, {-0.9, -0.4}, {0.9, -0.8}}, {{-0.3, -2000}, {0.9, 0.5}, {-0.8, 0.9}},
      {{-1e6, 0.3}, {0.8, -0.9}, {0.6, 0.7}},   {{1e6, -0.2}, {-0.7, 0.8}, {-0.5, -0.6}},
      {{0.1, 1e6}, {-0.9, -0.4}, {0.9, -0.8}},  {{-0.3, -1e6}, {0.9, 0.5}, {-0.8, 0.9}},
  };
  for (const auto& tri : tris) {
    Target t;
    std::vector<Vec4f> clip;
    std::vector<Vec2d> image;
    for (const auto& p : tri) {
      clip.push_back({float(p.x), float(p.y), 0.0f, 1.0f});
      image.push_back(ndcToImage(float(p.x), float(p.y)));
    }
    drawWhite(t, stateFor(GetParam()), clip);
    const int n = expectCoverage(
        test::redMask(t.color), [&](Vec2d p) { return triangleMargin(image[0], image[1], image[2], p); },
        1e-3, "far vertex");
    EXPECT_GT(n, kSize * kSize - 4 * kSize);  // the margin skips at most a few pixels per edge
  }
}

// z = 2 * ndc.x + 0.5 across a full-screen quad with w = 1: OpenGL keeps z in [-1, 1], so the
// near plane cuts at window x = 8 and the far plane at x = 40; Direct3D keeps z in [0, 1]:
// cuts at x = 24 and 40. All cuts fall on pixel boundaries.
TEST_P(ClippingTest, NearAndFarPlanesCutAtTheColumnsTheConventionsDepthRangeGives) {
  const Convention c = GetParam();
  Target t;
  PipelineState state = stateFor(c);
  state.depth.testEnable = true;
  state.depth.compare = CompareOp::Always;
  auto v = [](float x, float y) { return Vec4f{x, y, 2 * x + 0.5f, 1.0f}; };
  drawWhite(t, state, {v(-1, -1), v(1, -1), v(1, 1), v(-1, -1), v(1, 1), v(-1, 1)});
  const int firstColumn = c == Convention::OpenGL ? 8 : 24;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const bool want = x >= firstColumn && x < 40;
      ASSERT_EQ(test::red8(t.color, x, y) != 0, want) << "pixel " << x << "," << y;
      if (!want) {
        EXPECT_EQ(t.depth.depth(x, y), 1.0f) << "pixel " << x << "," << y;
        continue;
      }
      // Window depth: OpenGL (z + 1) / 2, Direct3D z. Tolerance 1e-6: float interpolation of values < 1.
      const double ndcX = (x + 0.5) / 32.0 - 1.0, z = 2 * ndcX + 0.5;
      const double wantDepth = c == Convention::OpenGL ? (z + 1) / 2 : z;
      EXPECT_NEAR(t.depth.depth(x, y), wantDepth, 1e-6) << "pixel " << x << "," << y;
    }
}

TEST_P(ClippingTest, TriangleCrossingSeveralPlanesAtOnceCoversTheAnalyticRegion) {
  // Vertices beyond the left, right, top and bottom planes; z = zNear + 0.3 x + 0.5 y (w = 1),
  // so the near plane cuts the screen along 0.3 x + 0.5 y = 0 and the far plane nowhere.
  const Convention c = GetParam();
  const double zNear = c == Convention::OpenGL ? -1.0 : 0.0;
  auto zAt = [&](double x, double y) { return zNear + 0.3 * x + 0.5 * y; };
  const Ndc v[3] = {{-5, 3}, {4, 4}, {0.5, -6}};
  Target t;
  std::vector<Vec4f> clip;
  std::vector<Vec2d> image;
  for (const auto& p : v) {
    clip.push_back({float(p.x), float(p.y), float(zAt(p.x, p.y)), 1.0f});
    image.push_back(ndcToImage(p.x, p.y));
  }
  drawWhite(t, stateFor(c), clip);
  auto margin = [&](Vec2d p) {
    const double x = p.x / (0.5 * kSize) - 1, y = 1 - p.y / (0.5 * kSize);
    const double z = zAt(x, y);
    // z margin in pixels through its screen gradient, |(0.3, 0.5)| / 32 per pixel.
    const double grad = std::sqrt(0.3 * 0.3 + 0.5 * 0.5) / (0.5 * kSize);
    return std::min({triangleMargin(image[0], image[1], image[2], p), (z - zNear) / grad, (1 - z) / grad});
  };
  const auto mask = test::redMask(t.color);
  const int n = expectCoverage(mask, margin, 1e-3, "several planes");
  int covered = 0;
  for (uint8_t m : mask) covered += m;
  EXPECT_GT(covered, kSize * kSize / 4);      // the near plane cuts through the middle: part covered,
  EXPECT_LT(covered, n - kSize * kSize / 4);  // part not
  EXPECT_GT(n, kSize * kSize - 2 * kSize);
}

// A ground plane y = -0.5 seen by a camera at the origin looking down -z (f = 1, near 1,
// far 1000). The quad, x in [-200, 200], extends to z = +10 behind the eye (w = -10). On
// screen it covers rows from its far edge (depth 128: image y = 64 * (1 + 0.5 / 128) = 64.25)
// down to the near clip line (depth 1: image y = 96): centres 64.5 .. 95.5, rows 64..95, and
// every column (x = +-200 is at ndc x +-1.56 at depth 128). Every vertex, including those the
// near plane creates, lands on the 1/256 sub-pixel grid and inside the guard band, so
// snapping moves nothing and the analytic values hold to float precision.
TEST_P(ClippingTest, GroundPlaneBehindTheEyeRendersExactlyTheVisibleRowsWithCorrectVaryings) {
  constexpr int kGround = 128;
  // Each convention's perspective matrix: OpenGL maps depth n..f to z in [-w, w], Direct3D to [0, w].
  const bool gl = GetParam() == Convention::OpenGL;
  const double n = 1, f = 1000;
  const double A = gl ? -(f + n) / (f - n) : f / (n - f), B = gl ? -2 * f * n / (f - n) : n * f / (n - f);
  auto project = [&](double x, double y, double z) {
    return Vec4f{float(x), float(y), float(A * z + B), float(-z)};
  };
  const std::vector<Vec4f> q = {project(-200, -0.5, 10), project(200, -0.5, 10), project(200, -0.5, -128),
                                project(-200, -0.5, -128)};
  const std::vector<Vec4f> clip = {q[0], q[1], q[2], q[0], q[2], q[3]};
  ColorTarget color(kGround, kGround, ColorFormat::RGBA32_Float);
  color.clear({0, 0, 0, 0});
  Framebuffer fb{{&color}, nullptr};
  PipelineState state = stateFor(GetParam());
  test::PassThroughVs<4> vs;  // varyings = the clip position, a linear function of it
  test::VaryingColorFs fs;
  Renderer r;
  test::drawTriangleList(r, fb, state, bindShaders(vs, fs), clip, {clip});
  for (int y = 0; y < kGround; ++y)
    for (int x = 0; x < kGround; ++x) {
      const Vec4f got = color.read(x, y);
      const bool covered = got.w != 0.0f;
      ASSERT_EQ(covered, y >= 64 && y <= 95) << "pixel " << x << "," << y;
      if (!covered) continue;
      // The ray through the pixel centre meets the ground at depth w = -0.5 / ndc.y.
      const double ndcX = (x + 0.5) / (kGround / 2.0) - 1, ndcY = 1 - (y + 0.5) / (kGround / 2.0);
      const double w = -0.5 / ndcY;
      const double want[4] = {ndcX * w, -0.5, A * -w + B, w};
      const double have[4] = {got.x, got.y, got.z, got.w};
      for (int i = 0; i < 4; ++i)  // relative 1e-4: float clipping and perspective interpolation
        ASSERT_NEAR(have[i], want[i], 1e-4 * std::max(1.0, std::abs(want[i])))
            << "varying " << i << " at pixel " << x << "," << y;
    }
}

TEST_P(ClippingTest, OutputStaysInsideASmallViewportEvenForGuardBandAndFarClippedTriangles) {
  // Viewport (16, 8) 32 x 40: OpenGL measures y up from the bottom (rows 16..55 of the image),
  // Direct3D down from the top (rows 8..47).
  const Convention c = GetParam();
  for (const float reach : {4.0f, 1.0e4f}) {  // within the guard band, and far beyond it
    Target t;
    PipelineState state = stateFor(c);
    state.viewport = Viewport{16, 8, 32, 40, 0, 1};
    drawWhite(t, state, {{-reach, -reach, 0, 1}, {reach, -reach, 0, 1}, {0, reach, 0, 1}});
    const int top = c == Convention::OpenGL ? kSize - 8 - 40 : 8;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const bool inside = x >= 16 && x < 48 && y >= top && y < top + 40;
        ASSERT_EQ(test::red8(t.color, x, y) != 0, inside) << "reach " << reach << " pixel " << x << "," << y;
      }
  }
}

struct ClipDistanceVs {
  static constexpr int kVaryingCount = 0;
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    const Vec4<F>& p = in.attributes[0];
    out.position = p;
    out.clipDistances[0] = p.x - F(0.3f) * p.w;  // keep ndc x >= 0.3
    out.clipDistances[1] = F(-1.0f);             // would remove everything if enabled
    out.clipDistances[3] = p.y + F(0.5f) * p.w;  // keep ndc y >= -0.5
  }
};

TEST_P(ClippingTest, UserClipDistancesCutWhereTheirMaskEnablesThem) {
  // A screen-covering triangle with w = 1, 2, 3 at its corners (same NDC shape).
  const std::vector<Vec4f> clip = {{-1, -1, 0, 1}, {3 * 2, -1 * 2, 0, 2}, {-1 * 3, 3 * 3, 0, 3}};
  ClipDistanceVs vs;
  test::ConstantColorFs fs;
  for (uint32_t mask : {0u, 1u, 9u}) {
    Target t;
    PipelineState state = stateFor(GetParam());
    state.raster.clipDistanceMask = mask;
    Renderer r;
    test::drawTriangleList(r, t.fb, state, bindShaders(vs, fs), clip);
    // ndc x = 0.3 is window x = 41.6: columns 42.. ; ndc y = -0.5 is image row 48: rows 0..47.
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const bool want = (!(mask & 1) || x >= 42) && (!(mask & 8) || y < 48);
        ASSERT_EQ(test::red8(t.color, x, y) != 0, want) << "mask " << mask << " pixel " << x << "," << y;
      }
  }
}

TEST_P(ClippingTest, NonFiniteVerticesDropTheirTrianglesAndHugeOnesStayFinite) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  std::vector<Vec4f> clip = {
      // A vertex at x = 1e30: a strip between ndc y = -0.5 and 0.5 right of ndc x = 0, i.e.
      // columns 32..63, rows 16..47 (all its edges lie on pixel boundaries).
      {0, -0.5f, 0, 1},
      {0, 0.5f, 0, 1},
      {1e30f, 0, 0, 1},
      // An ordinary triangle in the top-left quarter.
      {-0.875f, 0.875f, 0, 1},
      {-0.125f, 0.875f, 0, 1},
      {-0.875f, 0.125f, 0, 1},
  };
  const std::vector<Vec4f> bad = {{nan, 0, 0, 1}, {0, inf, 0, 1}, {-inf, 0, 0, 1}, {0, 0, nan, 1},
                                  {0, 0, 0, nan}, {0, 0, 0, inf}, {0, 0, inf, 1}};
  for (const Vec4f& b : bad) clip.insert(clip.end(), {{-0.5f, -0.9f, 0, 1}, b, {0.9f, -0.9f, 0, 1}});
  test::PassThroughVs<0> vs;
  test::ConstantColorFs fs;
  // The reference path assembles triangle by triangle (runSegment), the fast path a list in parts.
  for (const RenderPath path : {RenderPath::Reference, RenderPath::Fast}) {
    Target t;
    Renderer r;
    r.setPath(path);
    test::drawTriangleList(r, t.fb, stateFor(GetParam()), bindShaders(vs, fs), clip);
    EXPECT_EQ(r.stats().primitivesInvalid, bad.size());
    const std::vector<Vec2d> ordinary = {ndcToImage(-0.875, 0.875), ndcToImage(-0.125, 0.875),
                                         ndcToImage(-0.875, 0.125)};
    const auto ordinaryMask = test::referenceMask(kSize, kSize, ordinary);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const bool want = (x >= 32 && y >= 16 && y < 48) || ordinaryMask[size_t(y) * kSize + x];
        ASSERT_EQ(test::red8(t.color, x, y) != 0, want) << "pixel " << x << "," << y;
      }
  }
}

// varying = 3x - 2y + 5z + 7w of the clip position; outputs (varying, fragCoord.z, fragCoord.w, 1).
struct LinearClipVaryingVs {
  static constexpr int kVaryingCount = 1;
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    const Vec4<F>& p = in.attributes[0];
    out.position = p;
    out.varyings[0] = F(3.0f) * p.x - F(2.0f) * p.y + F(5.0f) * p.z + F(7.0f) * p.w;
  }
};
struct VaryingAndFragCoordFs {
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    out.colors[0] = Vec4<F>(in.varyings[0], in.fragCoord.z, in.fragCoord.w, F(1.0f));
  }
};

TEST_P(ClippingTest, VaryingsAtTheNearCutMatchTheLinearFunctionOfClipPosition) {
  // Perspective triangle crossing the near plane with different w at each vertex; the
  // varying is 3x - 2y + 5z + 7w (clip space), so at every covered pixel it equals that
  // function of the clip position the pixel sees: clip = (ndc.x w, ndc.y w, ndc.z w, w)
  // with 1 / w = fragCoord.w.
  const Convention c = GetParam();
  const std::vector<Vec4f> clip = {{-2, -1.5f, -3, 0.5f}, {3, -2, 2, 3}, {0.5f, 4, 1, 2.5f}};
  ColorTarget color(kSize, kSize, ColorFormat::RGBA32_Float);
  color.clear({0, 0, 0, 0});
  Framebuffer fb{{&color}, nullptr};
  LinearClipVaryingVs vs;
  VaryingAndFragCoordFs fs;
  Renderer r;
  test::drawTriangleList(r, fb, stateFor(c), bindShaders(vs, fs), clip);
  int covered = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const Vec4f got = color.read(x, y);
      if (got.w == 0) continue;
      ++covered;
      const double w = 1.0 / got.z;
      const double ndcX = (x + 0.5) / 32.0 - 1, ndcY = 1 - (y + 0.5) / 32.0;
      const double ndcZ = c == Convention::OpenGL ? 2.0 * got.y - 1 : got.y;  // viewport depth [0, 1]
      const double want = 3 * ndcX * w - 2 * ndcY * w + 5 * ndcZ * w + 7 * w;
      // 1e-4 relative: float interpolation of the varying, of 1/w and of z.
      ASSERT_NEAR(got.x, want, 1e-4 * std::max(1.0, std::abs(want))) << "pixel " << x << "," << y;
      ASSERT_GE(ndcZ, c == Convention::OpenGL ? -1 - 1e-5 : -1e-5)
          << "pixel " << x << "," << y << " in front of near";
    }
  // Vertex 0 lies in front of the near plane (z < -w in OpenGL, z < 0 in Direct3D): part is cut.
  EXPECT_GT(covered, 50);
  EXPECT_GT(r.stats().primitivesClipped, 0u);
}

INSTANTIATE_TEST_SUITE_P(Conventions, ClippingTest,
                         ::testing::Values(Convention::OpenGL, Convention::Direct3D),
                         [](const ::testing::TestParamInfo<Convention>& info) {
                           return test::name(info.param);
                         });

}  // namespace
}  // namespace tessera
