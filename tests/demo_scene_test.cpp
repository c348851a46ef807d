// The demo meshes (closed, outward counter-clockwise, unit normals) and the demo scene, a scene::Scene
// drawn by the scene renderer: deterministic, and each feature it shows (depth test, blending with depth
// writes off, the floor reaching the image's bottom edge through near-plane clipping, the background,
// the mip-mapped floor texture, the light-mapped wall) visible at known pixels, so that a regression
// changes a checked value.
#include "demo/demo_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include <tessera/core/error.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/pipeline/resources.hpp>
#include <tessera/scene/render.hpp>
#include <tessera/scene/scene.hpp>

#include "demo/meshes.hpp"

namespace tessera::demo {
namespace {

// ---- meshes ---------------------------------------------------------------------------------------------

// Every triangle's geometric normal (counter-clockwise) agrees with its vertex normals, and points away
// from `centre` for convex meshes; indices in range; normals unit length.
void expectOutwardCounterClockwise(const Mesh& mesh, const std::string& name, bool convex) {
  ASSERT_FALSE(mesh.indices.empty()) << name;
  ASSERT_EQ(mesh.indices.size() % 3, 0u) << name;
  for (const MeshVertex& v : mesh.vertices) {
    EXPECT_NEAR(length(v.normal), 1.0f, 1e-5f) << name;
  }
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    const uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
    ASSERT_LT(i0, mesh.vertices.size()) << name;
    ASSERT_LT(i1, mesh.vertices.size()) << name;
    ASSERT_LT(i2, mesh.vertices.size()) << name;
    const MeshVertex &a = mesh.vertices[i0], &b = mesh.vertices[i1], &c = mesh.vertices[i2];
    const Vec3f geometric = cross(b.position - a.position, c.position - a.position);
    ASSERT_GT(length(geometric), 0.0f) << name << ": degenerate triangle " << t / 3;
    const Vec3f vertexNormals = a.normal + b.normal + c.normal;
    EXPECT_GT(dot(geometric, vertexNormals), 0.0f) << name << ": triangle " << t / 3 << " is clockwise";
    if (convex) {
      const Vec3f centroid = (a.position + b.position + c.position) / 3.0f;
      EXPECT_GT(dot(geometric, centroid), 0.0f) << name << ": triangle " << t / 3 << " faces inwards";
    }
  }
}

TEST(DemoMeshes, SphereIsOutwardCounterClockwiseWithoutPoleSlivers) {
  const Mesh sphere = makeUvSphere(2.0f, 16, 8);
  expectOutwardCounterClockwise(sphere, "sphere", true);
  // 16 x 8 cells, less one triangle per cell in the two pole rings.
  EXPECT_EQ(sphere.triangleCount(), 16u * 8u * 2u - 2u * 16u);
  for (const MeshVertex& v : sphere.vertices) EXPECT_NEAR(length(v.position), 2.0f, 1e-5f);
}

TEST(DemoMeshes, BoxIsOutwardCounterClockwise) {
  const Mesh box = makeBox({1.0f, 2.0f, 3.0f});
  expectOutwardCounterClockwise(box, "box", true);
  EXPECT_EQ(box.vertices.size(), 24u);
  EXPECT_EQ(box.triangleCount(), 12u);
}

TEST(DemoMeshes, PlaneFacesUp) {
  const Mesh plane = makePlane(4.0f, 2.0f, 4, 2);
  expectOutwardCounterClockwise(plane, "plane", false);
  EXPECT_EQ(plane.triangleCount(), 16u);
  for (size_t t = 0; t < plane.indices.size(); t += 3) {
    const Vec3f a = plane.vertices[plane.indices[t]].position,
                b = plane.vertices[plane.indices[t + 1]].position,
                c = plane.vertices[plane.indices[t + 2]].position;
    EXPECT_GT(cross(b - a, c - a).y, 0.0f);
  }
}

TEST(DemoMeshes, TorusIsOutwardCounterClockwise) {
  const Mesh torus = makeTorus(1.0f, 0.25f, 24, 12);
  expectOutwardCounterClockwise(torus, "torus", false);
  EXPECT_EQ(torus.triangleCount(), 24u * 12u * 2u);
  // Outward from the tube: the normal points away from the tube's centre circle.
  for (const MeshVertex& v : torus.vertices) {
    const float r = std::sqrt(v.position.x * v.position.x + v.position.z * v.position.z);
    const Vec3f tubeCentre{v.position.x / r, 0.0f, v.position.z / r};
    EXPECT_GT(dot(v.position - tubeCentre, v.normal), 0.0f);
  }
}

TEST(DemoMeshes, RejectsTooFewSegments) {
  EXPECT_THROW(makeUvSphere(1.0f, 2, 8), Error);
  EXPECT_THROW(makeTorus(1.0f, 0.2f, 3, 2), Error);
  EXPECT_THROW(makePlane(1.0f, 1.0f, 0, 1), Error);
}

// ---- the scene -------------------------------------------------------------------------------------------

constexpr int kWidth = 320;
constexpr int kHeight = 180;

struct Rendered {
  ColorTarget color{kWidth, kHeight};
  DepthStencilTarget depth{kWidth, kHeight};
  scene::SceneRenderStats stats;

  explicit Rendered(const DemoSceneParts& parts = {}) { stats = renderDemoScene(color, depth, parts); }

  std::array<int, 4> rgba(Vec2i p) const {
    const auto* px = reinterpret_cast<const uint8_t*>(color.pixel(p.x, p.y));
    return {px[0], px[1], px[2], px[3]};
  }
  double luma(Vec2i p) const {
    const auto c = rgba(p);
    return 0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2];
  }
};

int distance(const std::array<int, 4>& a, const std::array<int, 4>& b) {
  int d = 0;
  for (int i = 0; i < 3; ++i) d = std::max(d, std::abs(a[size_t(i)] - b[size_t(i)]));
  return d;
}

std::string show(const std::array<int, 4>& c) {
  return "(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + ", " +
         std::to_string(c[3]) + ")";
}

class DemoSceneTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    full_ = new Rendered();
    opaqueOnly_ = new Rendered(DemoSceneParts{.translucent = false});
  }
  static void TearDownTestSuite() {
    delete full_;
    delete opaqueOnly_;
  }
  static Rendered* full_;
  static Rendered* opaqueOnly_;
  const DemoProbes probes_ = demoProbes(kWidth, kHeight);
};
Rendered* DemoSceneTest::full_ = nullptr;
Rendered* DemoSceneTest::opaqueOnly_ = nullptr;

TEST(DemoScene, IsAValidSceneWithACameraLightsAndTextures) {
  const scene::Scene s = makeDemoScene();
  EXPECT_NO_THROW(scene::validate(s));
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(demoRenderOptions().camera, 0);
  EXPECT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.textures.size(), 3u);
  int lightMapped = 0, blended = 0;
  for (const scene::Material& m : s.materials) {
    if (m.lightMapTexture.valid()) {
      ++lightMapped;
      EXPECT_EQ(m.lightMapTexture.texCoord, 1);
    }
    blended += m.alphaMode == scene::AlphaMode::Blend;
  }
  EXPECT_EQ(lightMapped, 1);
  EXPECT_EQ(blended, 3);
  EXPECT_EQ(makeDemoScene(DemoSceneParts{.translucent = false}).meshes.size(), s.meshes.size() - 3);
}

TEST_F(DemoSceneTest, RendersTheSameBitsTwice) {
  const Rendered again;
  ASSERT_EQ(again.color.bytes().size(), full_->color.bytes().size());
  EXPECT_TRUE(
      std::equal(again.color.bytes().begin(), again.color.bytes().end(), full_->color.bytes().begin()));
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x)
      ASSERT_EQ(again.depth.depth(x, y), full_->depth.depth(x, y)) << x << ", " << y;
  }
}

TEST_F(DemoSceneTest, IsOpaqueAndRichInColour) {
  std::set<uint32_t> colours;
  const auto bytes = full_->color.toRGBA8();
  for (size_t i = 0; i < bytes.size(); i += 4) {
    ASSERT_EQ(bytes[i + 3], 255) << "pixel " << i / 4 << " is not opaque";
    colours.insert(uint32_t(bytes[i]) << 16 | uint32_t(bytes[i + 1]) << 8 | bytes[i + 2]);
  }
  EXPECT_GT(colours.size(), 2000u);
}

// Above the horizon nothing is drawn: the background, the fog's colour, with no depth.
TEST_F(DemoSceneTest, SkyIsTheHazeColourAndHasNoDepth) {
  const auto sky = full_->rgba(probes_.sky);
  const Vec3f haze = demoRenderOptions().background;
  EXPECT_EQ(demoRenderOptions().fog->color, haze);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(sky[size_t(i)], haze[i] * 255.0f, 0.5f) << show(sky);
  EXPECT_GT(sky[2], sky[0] + 20) << show(sky);
  EXPECT_EQ(full_->depth.depth(probes_.sky.x, probes_.sky.y), 1.0f);
}

TEST_F(DemoSceneTest, OpaqueSphereIsRedAndInFrontOfTheFloor) {
  const auto red = full_->rgba(probes_.opaqueSphere);
  EXPECT_GT(red[0], red[1] + 35) << show(red);
  EXPECT_GT(red[0], red[2] + 35) << show(red);
  EXPECT_LT(full_->depth.depth(probes_.opaqueSphere.x, probes_.opaqueSphere.y), 1.0f);
}

// The blue box is drawn after the red sphere in front of it: only the depth test keeps it hidden.
TEST_F(DemoSceneTest, DepthTestKeepsTheNearerSphereInFront) {
  const auto c = full_->rgba(probes_.occludedByNear);
  EXPECT_GT(c[0], c[2] + 12) << "expected the red sphere, got " << show(c);
  EXPECT_GT(c[0], c[1] + 12) << "expected the red sphere, got " << show(c);
}

// The glass sphere blends over what is behind it: it changes the pixel, lets the background's colour
// through (red behind it in one place, the floor in another), and writes no depth.
TEST_F(DemoSceneTest, TranslucentGlassBlendsWithoutWritingDepth) {
  EXPECT_EQ(full_->stats.blendDrawn, 3u);
  EXPECT_EQ(opaqueOnly_->stats.blendDrawn, 0u);
  for (const Vec2i p : {probes_.glassOverOpaque, probes_.glassOverFloor}) {
    const auto with = full_->rgba(p), without = opaqueOnly_->rgba(p);
    EXPECT_GT(distance(with, without), 8)
        << "glass adds nothing at " << p.x << ", " << p.y << ": " << show(with);
    EXPECT_EQ(full_->depth.depth(p.x, p.y), opaqueOnly_->depth.depth(p.x, p.y)) << "glass wrote depth";
  }
  const auto overRed = full_->rgba(probes_.glassOverOpaque), overFloor = full_->rgba(probes_.glassOverFloor);
  EXPECT_GT(overRed[0] - overRed[2], overFloor[0] - overFloor[2] + 12)
      << "red does not show through the glass: " << show(overRed) << " vs " << show(overFloor);
}

// The floor reaches the bottom edge of the image: every pixel of the bottom rows is the grey floor,
// receding upwards (depth grows row by row), lit, with the tiles' texture. The floor extends behind the
// camera, so the near plane clips it. (The old demo's camera had a 1.7 m near plane that cut the floor
// open there, leaving a red hatched band across the bottom ~10% of the image.)
TEST_F(DemoSceneTest, FloorReachesTheBottomEdge) {
  for (int y = kHeight - 8; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const auto c = full_->rgba({x, y});
      ASSERT_LT(std::abs(c[0] - c[2]), 30) << "not the grey floor at " << x << ", " << y << ": " << show(c);
      ASSERT_GT(c[1], 40) << "unlit at " << x << ", " << y << ": " << show(c);
      ASSERT_LT(full_->depth.depth(x, y), full_->depth.depth(x, y - 1)) << x << ", " << y;
    }
  }
  const auto floor = full_->rgba(probes_.floor);
  EXPECT_LT(std::abs(floor[0] - floor[2]), 60) << "the floor should be grey: " << show(floor);
  EXPECT_GT(full_->stats.pipeline.primitivesClipped, 0u);
}

// Variance of the pixels' luminance (0.3 R + 0.59 G + 0.11 B, display bytes) over [min, max).
double lumaVariance(const Rendered& r, Vec2i min, Vec2i max) {
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (int y = min.y; y < max.y; ++y) {
    for (int x = min.x; x < max.x; ++x) {
      const double l = r.luma({x, y});
      sum += l;
      sum2 += l * l;
      ++n;
    }
  }
  EXPECT_GT(n, 20) << "band too small";
  const double mean = sum / n;
  return sum2 / n - mean * mean;
}

// The floor is a mip-mapped tile texture sampled trilinearly with anisotropy: far away, where many
// texels fall in a pixel, it is smooth, while the same band sampled from level 0 alone (the glTF
// minification filter LINEAR) aliases into noise; close by, the tiles' detail shows.
TEST_F(DemoSceneTest, DistantFloorIsFilteredNotAliased) {
  ASSERT_LT(probes_.farFloorMin.y + 2, probes_.farFloorMax.y);
  const Rendered unfiltered(DemoSceneParts{.translucent = false, .mipmaps = false});
  const double far = lumaVariance(*opaqueOnly_, probes_.farFloorMin, probes_.farFloorMax);
  const double farAliased = lumaVariance(unfiltered, probes_.farFloorMin, probes_.farFloorMax);
  const double near = lumaVariance(*opaqueOnly_, probes_.nearFloorMin, probes_.nearFloorMax);
  EXPECT_LT(far * 4.0, farAliased) << "far floor variance " << far << " filtered, " << farAliased
                                   << " from level 0 only";
  EXPECT_LT(far * 4.0, near) << "far floor variance " << far << ", near floor " << near;
  EXPECT_GT(near, 40.0) << "the near floor shows no texture";
}

// The brick wall's light is its baked light map (TEXCOORD_1, factor 2): the lamp's spot is much
// brighter than the shadowed end; without the light map the same bricks are lit by the scene's lights
// alone and the two places look alike.
TEST_F(DemoSceneTest, LightMappedWallShowsItsLightMap) {
  const auto luma3x3 = [](const Rendered& r, Vec2i p) {
    double sum = 0.0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) sum += r.luma({p.x + dx, p.y + dy});
    return sum / 9.0;
  };
  const double bright = luma3x3(*full_, probes_.lightMapBright), dark = luma3x3(*full_, probes_.lightMapDark);
  EXPECT_GT(bright, dark + 50.0) << "spot " << bright << ", shadow " << dark;
  const Rendered unmapped(DemoSceneParts{.translucent = false, .lightMap = false});
  const double plainBright = luma3x3(unmapped, probes_.lightMapBright),
               plainDark = luma3x3(unmapped, probes_.lightMapDark);
  EXPECT_LT(std::abs(plainBright - plainDark), 25.0) << "spot " << plainBright << ", shadow " << plainDark;
  // On the wall, in front of the sky: depth was written at both.
  EXPECT_LT(full_->depth.depth(probes_.lightMapBright.x, probes_.lightMapBright.y), 1.0f);
  EXPECT_LT(full_->depth.depth(probes_.lightMapDark.x, probes_.lightMapDark.y), 1.0f);
  // Warm lamplight: red above blue in the spot.
  const auto spot = full_->rgba(probes_.lightMapBright);
  EXPECT_GT(spot[0], spot[2] + 20) << show(spot);
}

TEST_F(DemoSceneTest, ReportsStatistics) {
  const scene::SceneRenderStats& s = full_->stats;
  EXPECT_EQ(s.shading, scene::ShadingMode::Pbr);
  EXPECT_EQ(s.objectsVisited, makeDemoScene().meshes.size());
  EXPECT_EQ(s.objectsDrawn, s.objectsVisited);
  EXPECT_GT(s.pipeline.verticesShaded, 1000u);
  EXPECT_GT(s.pipeline.fragmentsShaded, uint64_t(kWidth) * kHeight / 2);  // the floor covers half
  EXPECT_GT(s.pipeline.depthFailed, 0u);
  EXPECT_GT(s.pipeline.primitivesCulledFace, 0u);
}

TEST(DemoScene, RejectsMismatchedTargets) {
  ColorTarget color(64, 32);
  DepthStencilTarget depth(32, 32);
  EXPECT_THROW(renderDemoScene(color, depth), Error);
}

}  // namespace
}  // namespace tessera::demo
