// Attribute interpolation: perspective-correct varyings against analytic
// ray-plane intersections, flat shading's provoking vertex, noperspective
// varyings, fragCoord and screen-space derivatives, in both conventions.
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/tessera.hpp>

#include "render_test_util.hpp"

namespace tessera {
namespace {

// Position from attribute 0; varying i from attribute 1 + i / 4, component i % 4,
// interpolated as kModes[i].
template <Interpolation... kModes> struct ModesVs {
  static constexpr int kVaryingCount = sizeof...(kModes);
  static constexpr std::array<Interpolation, sizeof...(kModes)> kInterpolation{kModes...};
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    out.position = in.attributes[0];
    for (int i = 0; i < kVaryingCount; ++i) out.varyings[i] = in.attributes[1 + i / 4][i % 4];
  }
};

// ---- perspective ground plane ---------------------------------------------------

constexpr int kGround = 128;
constexpr double kPitch = 0.35;                // radians, looking down
constexpr double kEyeHeight = 1.5;             // eye at (0, 1.5, 0)
constexpr double kFocal = 1.7320508075688772;  // 1 / tan(30 deg): 60 degree field of view
constexpr double kNear = 0.1, kFar = 100;

struct Camera {
  // View basis in world space: right, up, back (view z axis; the camera looks down -back).
  Vec3d right{1, 0, 0}, up{0, std::cos(kPitch), -std::sin(kPitch)},
      back{0, std::sin(kPitch), std::cos(kPitch)};
  Vec3d eye{0, kEyeHeight, 0};
  Vec4f clip(double x, double y, double z) const {
    const Vec3d p{x - eye.x, y - eye.y, z - eye.z};
    const double vx = dot(right, p), vy = dot(up, p), vz = dot(back, p);
    const double a = -(kFar + kNear) / (kFar - kNear), b = -2 * kFar * kNear / (kFar - kNear);
    return {float(kFocal * vx), float(kFocal * vy), float(a * vz + b), float(-vz)};
  }
};

// u, v = world x, z; checker = (floor(u) + floor(v)) mod 2; a = fragCoord.w.
struct CheckerFs {
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    const F u = in.varyings[0], v = in.varyings[1];
    const F s = simd::floor(u) + simd::floor(v);
    const F checker = s - F(2.0f) * simd::floor(s * F(0.5f));
    out.colors[0] = Vec4<F>(u, v, checker, in.fragCoord.w);
  }
};

class InterpolationTest : public ::testing::TestWithParam<Convention> {};

// A triangle of the ground as rasterized: view-space corners rebuilt from the snapped window
// positions (1/256 px) and clip w, with their uv.
struct SnappedTriangle {
  Vec2d image[3];
  Vec3d view[3];
  Vec2d uv[3];
};

SnappedTriangle snapTriangle(const Vec4f clip[3], const Vec2d uv[3]) {
  SnappedTriangle t;
  for (int i = 0; i < 3; ++i) {
    const double w = clip[i].w, nx = clip[i].x / w, ny = clip[i].y / w;
    const Vec2d image{(nx + 1) * kGround / 2, (1 - ny) * kGround / 2};
    t.image[i] = {double(test::snap(image.x)) / kSubpixelOne, double(test::snap(image.y)) / kSubpixelOne};
    const double sx = t.image[i].x / (kGround / 2.0) - 1, sy = 1 - t.image[i].y / (kGround / 2.0);
    t.view[i] = {sx * w / kFocal, sy * w / kFocal, -w};
    t.uv[i] = uv[i];
  }
  return t;
}

// The ray through view direction d meets the triangle's plane at depth `depth`; returns uv there.
Vec2d rayHit(const SnappedTriangle& t, const Vec3d& d, double* depth) {
  const Vec3d e1 = t.view[1] - t.view[0], e2 = t.view[2] - t.view[0], n = cross(e1, e2);
  const double s = dot(n, t.view[0]) / dot(n, d);
  const Vec3d h = d * s;
  *depth = s;  // d.z = -1
  const double nn = dot(n, n);
  const double b1 = dot(cross(h - t.view[0], e2), n) / nn, b2 = dot(cross(e1, h - t.view[0]), n) / nn;
  const double b0 = 1 - b1 - b2;
  return t.uv[0] * b0 + t.uv[1] * b1 + t.uv[2] * b2;
}

TEST_P(InterpolationTest, PerspectiveGroundPlaneUvMatchesTheRayPlaneIntersectionAtEachPixelCentre) {
  // Ground quad y = 0, x in [-20, 20], z in [-60, -0.5], u = x, v = z, wholly in front of the
  // near plane (so the clipper does not move its vertices). The expected uv is the ray-plane
  // intersection at each pixel centre, with the plane spanned by each triangle's corners at
  // their snapped window positions: near the horizon a 1/512 px snap moves uv by more than
  // 1e-4, while the rasterizer's own float error stays far below it. The unsnapped world
  // plane y = 0 is checked with 1e-3, the size of that snapping effect.
  const Camera cam;
  const double x0 = -20, x1 = 20, z0 = -60, z1 = -0.5;
  const Vec4f corners[4] = {cam.clip(x0, 0, z1), cam.clip(x1, 0, z1), cam.clip(x1, 0, z0),
                            cam.clip(x0, 0, z0)};
  const Vec2d uvs[4] = {{x0, z1}, {x1, z1}, {x1, z0}, {x0, z0}};
  const Vec4f clipA[3] = {corners[0], corners[1], corners[2]},
              clipB[3] = {corners[0], corners[2], corners[3]};
  const Vec2d uvA[3] = {uvs[0], uvs[1], uvs[2]}, uvB[3] = {uvs[0], uvs[2], uvs[3]};
  const SnappedTriangle tris[2] = {snapTriangle(clipA, uvA), snapTriangle(clipB, uvB)};
  std::vector<Vec4f> pos, uvAttr;
  for (int i : {0, 1, 2, 0, 2, 3}) {
    pos.push_back(corners[i]);
    uvAttr.push_back({float(uvs[i].x), float(uvs[i].y), 0, 0});
  }
  ColorTarget color(kGround, kGround, ColorFormat::RGBA32_Float);
  color.clear({-1, -1, -1, 0});
  Framebuffer fb{{&color}, nullptr};
  PipelineState state;
  state.raster.convention = GetParam();
  ModesVs<Interpolation::Smooth, Interpolation::Smooth> vs;
  CheckerFs fs;
  Renderer r;
  test::drawTriangleList(r, fb, state, bindShaders(vs, fs), pos, {uvAttr});
  int checked = 0, checkers = 0;
  for (int y = 0; y < kGround; ++y)
    for (int x = 0; x < kGround; ++x) {
      const Vec4f got = color.read(x, y);
      int tri = -1;
      for (int i = 0; i < 2; ++i)
        if (test::referenceCovers(tris[i].image[0], tris[i].image[1], tris[i].image[2], x, y)) tri = i;
      ASSERT_EQ(got.w != 0.0f, tri >= 0) << "coverage of pixel " << x << "," << y;
      if (tri < 0) continue;
      const double nx = (x + 0.5) / (kGround / 2.0) - 1, ny = 1 - (y + 0.5) / (kGround / 2.0);
      double depth = 0;
      const Vec2d want = rayHit(tris[tri], Vec3d{nx / kFocal, ny / kFocal, -1}, &depth);
      // Relative error 1e-4 (of max(1, |value|)): float setup and perspective interpolation.
      ASSERT_NEAR(got.x, want.x, 1e-4 * std::max(1.0, std::abs(want.x))) << "u at pixel " << x << "," << y;
      ASSERT_NEAR(got.y, want.y, 1e-4 * std::max(1.0, std::abs(want.y))) << "v at pixel " << x << "," << y;
      ASSERT_NEAR(got.w, 1.0 / depth, 1e-4 / depth) << "fragCoord.w at pixel " << x << "," << y;
      // Against the world plane y = 0 (ray from the eye in world space).
      const Vec3d d = cam.right * (nx / kFocal) + cam.up * (ny / kFocal) - cam.back;
      const double t = -cam.eye.y / d.y, u = cam.eye.x + t * d.x, v = cam.eye.z + t * d.z;
      ASSERT_NEAR(got.x, u, 1e-3 * std::max(1.0, std::abs(u))) << "world u at pixel " << x << "," << y;
      ASSERT_NEAR(got.y, v, 1e-3 * std::max(1.0, std::abs(v))) << "world v at pixel " << x << "," << y;
      ++checked;
      // The checker colour, where the square is unambiguous.
      const double fu = want.x - std::floor(want.x), fv = want.y - std::floor(want.y);
      if (fu > 1e-3 && fu < 1 - 1e-3 && fv > 1e-3 && fv < 1 - 1e-3) {
        const double sum = std::floor(want.x) + std::floor(want.y);
        ASSERT_EQ(got.z, float(sum - 2 * std::floor(sum / 2))) << "checker at pixel " << x << "," << y;
        ++checkers;
      }
    }
  EXPECT_GT(checked, kGround * kGround / 2);
  EXPECT_GT(checkers, kGround * kGround / 3);
}

// ---- flat ------------------------------------------------------------------------

struct FlatCase {
  Convention convention;
  std::optional<ProvokingVertex> provoking;
  bool wantLast;
};

class FlatTest : public ::testing::TestWithParam<FlatCase> {};

// Reads varying 0 at the centre of each of two triangles of `topology` drawn from the
// vertices below (flat varying = the vertex number + 1).
std::array<float, 2> flatValues(const FlatCase& c, Topology topology) {
  constexpr int kS = 16;
  // List: two separate triangles (left half, right half). Strip: the quad's two halves.
  std::vector<Vec2d> image;
  if (topology == Topology::TriangleList)
    image = {{1, 1}, {7, 1}, {1, 15}, {9, 1}, {15, 1}, {15, 15}};
  else
    image = {{1, 1}, {1, 15}, {15, 1}, {15, 15}};  // triangle 0: left-top, triangle 1: right-bottom
  std::vector<Vec4f> pos, values;
  for (size_t i = 0; i < image.size(); ++i) {
    pos.push_back(test::imageToClip(image[i].x, image[i].y, kS, kS));
    values.push_back({float(i + 1), 0, 0, 0});
  }
  ColorTarget color(kS, kS, ColorFormat::RGBA32_Float);
  color.clear({0, 0, 0, 0});
  Framebuffer fb{{&color}, nullptr};
  PipelineState state;
  state.topology = topology;
  state.raster.convention = c.convention;
  state.raster.provokingVertex = c.provoking;
  ModesVs<Interpolation::Flat, Interpolation::Flat, Interpolation::Flat, Interpolation::Flat> vs;
  test::VaryingColorFs fs;
  Renderer r;
  test::drawArrays(r, fb, state, bindShaders(vs, fs), pos, {values});
  if (topology == Topology::TriangleList) return {color.read(2, 4).x, color.read(14, 4).x};
  return {color.read(3, 3).x, color.read(12, 12).x};
}

TEST_P(FlatTest, TriangleListTakesTheProvokingVertexOfEachTriangle) {
  const auto v = flatValues(GetParam(), Topology::TriangleList);
  // Triangle 0 is vertices 0, 1, 2 (values 1, 2, 3); triangle 1 is 3, 4, 5 (values 4, 5, 6).
  EXPECT_EQ(v[0], GetParam().wantLast ? 3.0f : 1.0f);
  EXPECT_EQ(v[1], GetParam().wantLast ? 6.0f : 4.0f);
}

TEST_P(FlatTest, TriangleStripProvokingVertexIsIPlusTwoForLastAndIForFirst) {
  // OpenGL/Vulkan: strip triangle i's provoking vertex is i + 2 (last) or i (first), whatever
  // order the odd triangles' vertices are swapped into for winding.
  const auto v = flatValues(GetParam(), Topology::TriangleStrip);
  EXPECT_EQ(v[0], GetParam().wantLast ? 3.0f : 1.0f);
  EXPECT_EQ(v[1], GetParam().wantLast ? 4.0f : 2.0f);
}

INSTANTIATE_TEST_SUITE_P(ProvokingVertices, FlatTest,
                         ::testing::Values(FlatCase{Convention::OpenGL, std::nullopt, true},
                                           FlatCase{Convention::Direct3D, std::nullopt, false},
                                           FlatCase{Convention::OpenGL, ProvokingVertex::First, false},
                                           FlatCase{Convention::Direct3D, ProvokingVertex::Last, true},
                                           FlatCase{Convention::OpenGL, ProvokingVertex::Last, true},
                                           FlatCase{Convention::Direct3D, ProvokingVertex::First, false}),
                         [](const ::testing::TestParamInfo<FlatCase>& info) {
                           const char* p = !info.param.provoking                             ? "Default"
                                           : *info.param.provoking == ProvokingVertex::First ? "First"
                                                                                             : "Last";
                           return std::string(test::name(info.param.convention)) + p;
                         });

// ---- noperspective and smooth on one triangle -------------------------------------

TEST_P(InterpolationTest, NoPerspectiveIsLinearInScreenSpaceAndSmoothIsPerspectiveCorrect) {
  constexpr int kS = 64;
  const Vec2d image[3] = {{2.5, 3.25}, {61.75, 10.5}, {20.125, 60.5}};
  const double w[3] = {1, 2.5, 4}, value[3] = {0, 10, 20};
  std::vector<Vec4f> pos, vary;
  for (int i = 0; i < 3; ++i) {
    pos.push_back(test::imageToClip(image[i].x, image[i].y, kS, kS, 0.25f, float(w[i])));
    vary.push_back({float(value[i]), float(value[i]), 0, 0});
  }
  ColorTarget color(kS, kS, ColorFormat::RGBA32_Float);
  color.clear({0, 0, 0, 0});
  Framebuffer fb{{&color}, nullptr};
  PipelineState state;
  state.raster.convention = GetParam();
  ModesVs<Interpolation::NoPerspective, Interpolation::Smooth, Interpolation::Smooth, Interpolation::Smooth>
      vs;
  test::VaryingColorFs fs;
  Renderer r;
  test::drawTriangleList(r, fb, state, bindShaders(vs, fs), pos, {vary});
  // vary.w = 0, so the colour's alpha is 0 everywhere: coverage from the reference rule.
  const auto mask = test::referenceMask(kS, kS, {image[0], image[1], image[2]});
  const double area = (image[1].x - image[0].x) * (image[2].y - image[0].y) -
                      (image[1].y - image[0].y) * (image[2].x - image[0].x);
  int checked = 0;
  for (int y = 0; y < kS; ++y)
    for (int x = 0; x < kS; ++x) {
      if (!mask[size_t(y) * kS + x]) continue;
      const Vec2d p{x + 0.5, y + 0.5};
      auto sub = [&](Vec2d a, Vec2d b) { return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x); };
      const double b0 = sub(image[1], image[2]) / area, b1 = sub(image[2], image[0]) / area, b2 = 1 - b0 - b1;
      const double linear = b0 * value[0] + b1 * value[1] + b2 * value[2];
      const double perspective = (b0 * value[0] / w[0] + b1 * value[1] / w[1] + b2 * value[2] / w[2]) /
                                 (b0 / w[0] + b1 / w[1] + b2 / w[2]);
      const Vec4f got = color.read(x, y);
      // Tolerance 1e-4 (values up to 20): float barycentrics from the snapped positions.
      EXPECT_NEAR(got.x, linear, 1e-4 * std::max(1.0, linear)) << "noperspective at " << x << "," << y;
      EXPECT_NEAR(got.y, perspective, 1e-4 * std::max(1.0, perspective)) << "smooth at " << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 1000);
}

// ---- fragCoord -------------------------------------------------------------------

struct FragCoordFs {
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    out.colors[0] = in.fragCoord;
  }
};

TEST_P(InterpolationTest, FragCoordIsThePixelCentreInWindowCoordinatesWithWindowDepthAndOneOverW) {
  // Viewport (8, 4) 48 x 40 with depth range [0.25, 0.75]; NDC z = 0.25 and clip w = 2
  // everywhere. OpenGL: window y up from the bottom, z = 0.25 + 0.5 * (0.25 + 1) / 2 = 0.5625;
  // Direct3D: y down from the top, z = 0.25 + 0.5 * 0.25 = 0.375. w = 1 / 2.
  constexpr int kS = 64;
  const Convention c = GetParam();
  ColorTarget color(kS, kS, ColorFormat::RGBA32_Float);
  color.clear({0, 0, 0, 0});
  Framebuffer fb{{&color}, nullptr};
  PipelineState state;
  state.raster.convention = c;
  state.viewport = Viewport{8, 4, 48, 40, 0.25f, 0.75f};
  test::PassThroughVs<0> vs;
  FragCoordFs fs;
  Renderer r;
  test::drawTriangleList(r, fb, state, bindShaders(vs, fs),
                         {{-6, -6, 0.5f, 2}, {6, -6, 0.5f, 2}, {0, 6, 0.5f, 2}});
  const int top = c == Convention::OpenGL ? kS - 4 - 40 : 4;
  const float wantZ = c == Convention::OpenGL ? 0.5625f : 0.375f;
  int checked = 0;
  for (int y = 0; y < kS; ++y)
    for (int x = 0; x < kS; ++x) {
      const Vec4f got = color.read(x, y);
      const bool inside = x >= 8 && x < 56 && y >= top && y < top + 40;
      ASSERT_EQ(got.w != 0.0f, inside) << "pixel " << x << "," << y;
      if (!inside) continue;
      const float wantY = c == Convention::OpenGL ? float(kS - y) - 0.5f : float(y) + 0.5f;
      ASSERT_EQ(got.x, float(x) + 0.5f) << "pixel " << x << "," << y;
      ASSERT_EQ(got.y, wantY) << "pixel " << x << "," << y;
      ASSERT_NEAR(got.z, wantZ, 1e-6) << "pixel " << x << "," << y;  // float viewport transform
      ASSERT_NEAR(got.w, 0.5f, 1e-6) << "pixel " << x << "," << y;   // interpolated 1/w of a constant
      ++checked;
    }
  EXPECT_EQ(checked, 48 * 40);
}

// A shader that declares kReadsFragCoord = false and reads it anyway: 1 in each component that is NaN.
struct UndeclaredFragCoordFs {
  static constexpr bool kReadsFragCoord = false;
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    const F one(1.0f), zero(0.0f);
    out.colors[0] = Vec4<F>(simd::select(simd::isNan(in.fragCoord.x), one, zero),
                            simd::select(simd::isNan(in.fragCoord.y), one, zero),
                            simd::select(simd::isNan(in.fragCoord.z), one, zero),
                            simd::select(simd::isNan(in.fragCoord.w), one, zero));
  }
};

// Such a shader sees NaN in every component and lane, on every path, lane width and thread count, for
// triangles, multisampled triangles, lines and points, also after draws whose shader read fragCoord
// (the fast path keeps its inputs between draws); and a shader that reads it still gets it after one
// that does not.
TEST(FragCoordDeclaration, AShaderThatDoesNotReadItSeesNaNEverywhere) {
  struct Setup {
    RenderPath path;
    int lanes, threads, samples;
    Topology topology;
  };
  const Setup setups[] = {
      {RenderPath::Reference, 4, 1, 1, Topology::TriangleList},
      {RenderPath::Fast, 4, 1, 1, Topology::TriangleList},
      {RenderPath::Fast, 8, 2, 1, Topology::TriangleList},
      {RenderPath::Fast, 16, 2, 1, Topology::TriangleList},
      {RenderPath::Fast, 16, 1, 4, Topology::TriangleList},
      {RenderPath::Reference, 4, 1, 4, Topology::TriangleList},
      {RenderPath::Fast, 16, 2, 1, Topology::LineList},
      {RenderPath::Fast, 16, 2, 1, Topology::PointList},
      {RenderPath::Fast, 16, 2, 4, Topology::PointList},
  };
  constexpr int kS = 40;
  for (const Setup& s : setups) {
    const std::string what = std::string(s.path == RenderPath::Fast ? "fast" : "reference") + " lanes " +
                             std::to_string(s.lanes) + " threads " + std::to_string(s.threads) + " samples " +
                             std::to_string(s.samples) + " topology " + std::to_string(int(s.topology));
    ColorTarget color(kS, kS, ColorFormat::RGBA8_UNorm, s.samples);
    DepthStencilTarget depth(kS, kS, DepthFormat::D32_Float, s.samples);
    Framebuffer fb{{&color}, &depth};
    PipelineState state;
    state.topology = s.topology;
    state.depth.testEnable = true;
    state.depth.compare = CompareOp::Always;
    state.raster.pointSize = 5.0f;
    Renderer r(s.threads);
    r.setPath(s.path);
    r.setLaneWidth(s.lanes);
    test::PassThroughVs<0> vs;
    FragCoordFs reads;
    UndeclaredFragCoordFs undeclared;
    std::vector<Vec4f> positions;
    if (s.topology == Topology::TriangleList) {
      positions = {{-1, -1, 0.25f, 1}, {1, -1, 0.25f, 1}, {1, 1, 0.25f, 1},
                   {-1, -1, 0.25f, 1}, {1, 1, 0.25f, 1},  {-1, 1, 0.25f, 1}};
    } else if (s.topology == Topology::LineList) {
      for (int k = 0; k < 8; ++k) {
        const float y = -0.9f + 0.25f * float(k);
        positions.push_back({-0.95f, y, 0.25f, 1}), positions.push_back({0.95f, y + 0.05f, 0.25f, 1});
      }
    } else {
      for (int k = 0; k < 16; ++k)
        positions.push_back({-0.8f + 0.1f * float(k), 0.7f - 0.09f * float(k), 0.25f, 1});
    }
    for (int round = 0; round < 2; ++round) {
      // The reading shader first, into a cleared target, so that the inputs hold real values; then the
      // one that does not read, whose every covered pixel must be (255, 255, 255, 255).
      color.clear({0, 0, 0, 0});
      depth.clear(1.0f);
      test::drawArrays(r, fb, state, bindShaders(vs, reads), positions);
      int written = 0;
      for (int y = 0; y < kS; ++y)
        for (int x = 0; x < kS; ++x) written += color.read(x, y).w != 0.0f;
      ASSERT_GT(written, 0) << what;
      color.clear({0, 0, 0, 0});
      test::drawArrays(r, fb, state, bindShaders(vs, undeclared), positions);
      int covered = 0;
      for (int y = 0; y < kS; ++y) {
        for (int x = 0; x < kS; ++x) {
          const Vec4f c = color.read(x, y);
          if (c.x == 0.0f && c.y == 0.0f && c.z == 0.0f && c.w == 0.0f) continue;
          ++covered;
          ASSERT_EQ(c, Vec4f(1.0f)) << what << " pixel " << x << "," << y;
        }
      }
      EXPECT_EQ(covered, written) << what;
    }
  }
}

// ---- FragmentOutput::depth on entry ---------------------------------------------------

// Red 1 where out.depth starts NaN, else green the depth it starts at.
struct DepthOnEntryFs {
  static constexpr bool kReadsFragCoord = false;
  template <class F> void operator()(const FragmentInput<F>&, FragmentOutput<F>& out) const {
    const F one(1.0f), zero(0.0f);
    const auto nan = simd::isNan(out.depth);
    out.colors[0] = Vec4<F>(simd::select(nan, one, zero), simd::select(nan, zero, out.depth), zero, one);
  }
};

// A draw that reads no depth (no depth or stencil test, kWritesDepth and kReadsFragCoord false) and has
// no varying to interpolate: the fast path's spans interpolate nothing, and on every path the shader's
// out.depth starts NaN. With the depth test on, it starts at the fragment's window depth everywhere.
TEST(DepthOnEntry, IsTheFragmentsWhereTheDrawReadsDepthElseNaNOnEveryPath) {
  struct Setup {
    RenderPath path;
    int lanes, threads, samples;
  };
  const Setup setups[] = {
      {RenderPath::Reference, 4, 1, 1}, {RenderPath::Fast, 8, 1, 1},      {RenderPath::Fast, 16, 2, 1},
      {RenderPath::Fast, 16, 1, 4},     {RenderPath::Reference, 4, 1, 4},
  };
  constexpr int kS = 40;
  for (const Setup& s : setups) {
    for (const bool depthTest : {false, true}) {
      const std::string what = std::string(s.path == RenderPath::Fast ? "fast" : "reference") + " lanes " +
                               std::to_string(s.lanes) + " samples " + std::to_string(s.samples) +
                               (depthTest ? " depth test" : " no depth test");
      ColorTarget color(kS, kS, ColorFormat::RGBA8_UNorm, s.samples);
      DepthStencilTarget depth(kS, kS, DepthFormat::D32_Float, s.samples);
      Framebuffer fb{{&color}, &depth};
      PipelineState state;
      state.depth.testEnable = depthTest;
      state.depth.compare = CompareOp::Always;
      Renderer r(s.threads);
      r.setPath(s.path);
      r.setLaneWidth(s.lanes);
      test::PassThroughVs<0> vs;
      DepthOnEntryFs fs;
      // Clip z 0.25: window depth (0.25 + 1) / 2 = 0.625 (OpenGL's default depth range).
      const std::vector<Vec4f> positions = {{-1, -1, 0.25f, 1}, {1, -1, 0.25f, 1}, {1, 1, 0.25f, 1},
                                            {-1, -1, 0.25f, 1}, {1, 1, 0.25f, 1},  {-1, 1, 0.25f, 1}};
      color.clear({0, 0, 0, 0});
      depth.clear(1.0f);
      test::drawArrays(r, fb, state, bindShaders(vs, fs), positions);
      for (int y = 0; y < kS; ++y) {
        for (int x = 0; x < kS; ++x) {
          const Vec4f c = color.read(x, y);
          ASSERT_EQ(c.w, 1.0f) << what << " pixel " << x << "," << y;
          if (depthTest) {
            ASSERT_EQ(c.x, 0.0f) << what << " pixel " << x << "," << y;
            ASSERT_NEAR(c.y, 0.625f, 0.5f / 255.0f) << what << " pixel " << x << "," << y;
          } else {
            ASSERT_EQ(c, Vec4f(1.0f, 0.0f, 0.0f, 1.0f)) << what << " pixel " << x << "," << y;
          }
        }
      }
    }
  }
}

// ---- derivatives -------------------------------------------------------------------

struct DerivativeFs {
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    const F v = in.varyings[0];
    out.colors[0] =
        Vec4<F>(in.dFdx(v), in.dFdy(v), v - (F(3.0f) * in.fragCoord.x + F(5.0f) * in.fragCoord.y), F(1.0f));
  }
};

TEST_P(InterpolationTest, DerivativesOfAVaryingLinearInWindowCoordinatesEqualItsGradient) {
  // v = 3 x + 5 y in the convention's window coordinates (OpenGL: y up), so dFdx = 3 and
  // dFdy = 5 in both conventions, and v - (3 fragCoord.x + 5 fragCoord.y) = 0.
  constexpr int kS = 64;
  const Convention c = GetParam();
  const Vec2d image[3] = {{-20, -20}, {150, -10}, {-10, 150}};
  std::vector<Vec4f> pos, vary;
  for (const auto& p : image) {
    const double windowY = c == Convention::OpenGL ? kS - p.y : p.y;
    pos.push_back(test::imageToClip(p.x, p.y, kS, kS));
    vary.push_back({float(3 * p.x + 5 * windowY), 0, 0, 0});
  }
  ColorTarget color(kS, kS, ColorFormat::RGBA32_Float);
  color.clear({0, 0, 0, 0});
  Framebuffer fb{{&color}, nullptr};
  PipelineState state;
  state.raster.convention = c;
  test::PassThroughVs<4> vs;
  DerivativeFs fs;
  Renderer r;
  test::drawTriangleList(r, fb, state, bindShaders(vs, fs), pos, {vary});
  for (int y = 0; y < kS; ++y)
    for (int x = 0; x < kS; ++x) {
      const Vec4f got = color.read(x, y);
      ASSERT_EQ(got.w, 1.0f) << "pixel " << x << "," << y << " not covered";
      // 2e-3: differences of interpolated values up to ~500 (float ulp 6e-5).
      ASSERT_NEAR(got.x, 3.0, 2e-3) << "dFdx at " << x << "," << y;
      ASSERT_NEAR(got.y, 5.0, 2e-3) << "dFdy at " << x << "," << y;
      ASSERT_NEAR(got.z, 0.0, 2e-3) << "v vs fragCoord at " << x << "," << y;
    }
}

INSTANTIATE_TEST_SUITE_P(Conventions, InterpolationTest,
                         ::testing::Values(Convention::OpenGL, Convention::Direct3D),
                         [](const ::testing::TestParamInfo<Convention>& info) {
                           return test::name(info.param);
                         });

}  // namespace
}  // namespace tessera
