// Lighting, fog, alpha and cameras through the scene renderer: pixels of small scenes built in code
// against the formulas they implement.
#include <algorithm>
#include <cmath>
#include <span>
#include <string>

#include <gtest/gtest.h>

#include <tessera/core/error.hpp>
#include <tessera/math/transform.hpp>
#include <tessera/scene/render.hpp>
#include <tessera/shading/tonemap.hpp>

#include "scene_render_util.hpp"

namespace tessera {
namespace {

using test::Frame;

// The 8-bit value the shaders' encoding gives a linear value (in double, to compare within 1).
int encoded(double linear) {
  const double c = std::clamp(linear, 0.0, 1.0);
  const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
  return int(std::lround(s * 255.0));
}

// A white Lambertian plane (classic diffuse 1, nothing else) of 8 x 8 at z = 0 seen from +Z by an
// orthographic camera of half-height 2 on a 128 x 128 image: pixel (px, py) is world
// ((px + 0.5) / 32 - 2, 2 - (py + 0.5) / 32, 0).
scene::Scene litPlane() {
  scene::Scene s;
  scene::Material m;
  m.classic.ambient = m.classic.specular = m.classic.emissive = {0.0f, 0.0f, 0.0f};
  m.classic.diffuse = {1.0f, 1.0f, 1.0f};
  s.materials.push_back(m);
  test::addMeshNode(s, test::addMesh(s, test::makeQuad(4.0f, 4.0f, 0)), {0.0f, 0.0f, 0.0f});
  return s;
}

scene::RenderOptions unlitAmbient(scene::ShadingMode mode) {
  scene::RenderOptions o;
  o.lookAt = test::orthoFront(2.0f);
  o.shading = mode;
  o.ambientSky = o.ambientGround = {0.0f, 0.0f, 0.0f};
  o.background = {0.0f, 0.0f, 0.0f};
  return o;
}

TEST(SceneLighting, PointLightFollowsTheInverseSquareLawAtChosenPixels) {
  scene::Scene s = litPlane();
  scene::Light bulb;
  bulb.type = scene::LightType::Point;
  bulb.intensity = 2.0f;
  s.lights.push_back(bulb);
  scene::Node holder;
  holder.light = 0;
  holder.translation = {0.5f, -0.25f, 1.5f};
  s.addNode(holder);
  const Frame f = test::renderFrame(s, unlitAmbient(scene::ShadingMode::Phong), 128, 128);
  for (const auto& [px, py] : {std::pair{80, 72}, {64, 64}, {100, 20}, {10, 110}, {30, 60}}) {
    const double x = (px + 0.5) / 32.0 - 2.0 - 0.5, y = 2.0 - (py + 0.5) / 32.0 + 0.25, z = 1.5;
    const double d2 = x * x + y * y + z * z;
    const double expected = 2.0 / d2 * (z / std::sqrt(d2));  // intensity / d^2 * cos(theta)
    EXPECT_NEAR(f.at(px, py)[0], encoded(expected), 1) << px << "," << py << " linear " << expected;
    EXPECT_EQ(f.at(px, py)[0], f.at(px, py)[1]);
  }
}

TEST(SceneLighting, SpotLightConeCutsOffOutsideTheOuterAngle) {
  scene::Scene s = litPlane();
  scene::Light spot;
  spot.type = scene::LightType::Spot;
  spot.intensity = 4.0f;
  spot.innerConeAngle = 0.2f;
  spot.outerConeAngle = 0.4f;
  s.lights.push_back(spot);
  scene::Node holder;
  holder.light = 0;
  holder.translation = {0.0f, 0.0f, 2.0f};  // shines down its -Z: at the plane
  s.addNode(holder);
  const Frame f = test::renderFrame(s, unlitAmbient(scene::ShadingMode::Phong), 128, 128);
  // Inside the inner cone (centre) the law is the point light's; beyond tan(0.4) * 2 = 0.85 it is dark.
  EXPECT_NEAR(f.at(64, 64)[0], encoded(4.0 / 4.0 * 1.0), 2);
  EXPECT_EQ(f.at(64 + 32, 64)[0], 0);  // 1 unit from the axis
}

// A coarse sphere (8 segments, 4 rings: vertex normals 45 degrees apart) with a tight highlight.
scene::Primitive coarseSphere() {
  scene::Primitive p;
  const int seg = 8, rings = 4;
  for (int r = 0; r <= rings; ++r) {
    const double phi = M_PI * r / rings;
    for (int i = 0; i <= seg; ++i) {
      const double th = 2.0 * M_PI * i / seg + 0.3;
      const Vec3f n{float(std::sin(phi) * std::cos(th)), float(std::cos(phi)),
                    float(std::sin(phi) * std::sin(th))};
      p.positions.push_back(n);
      p.normals.push_back(n);
    }
  }
  for (int r = 0; r < rings; ++r)
    for (int i = 0; i < seg; ++i) {
      const uint32_t a = uint32_t(r * (seg + 1) + i), b = a + uint32_t(seg + 1);
      p.indices.insert(p.indices.end(), {a, a + 1, b, a + 1, b + 1, b});
    }
  p.computeBounds();
  return p;
}

TEST(SceneLighting, PhongShadingShowsTheHighlightGouraudMisses) {
  scene::Scene s;
  scene::Material m;
  m.classic.ambient = {0.05f, 0.05f, 0.05f};
  m.classic.diffuse = {0.3f, 0.1f, 0.1f};
  m.classic.specular = {1.0f, 1.0f, 1.0f};
  m.classic.shininess = 80.0f;
  s.materials.push_back(m);
  scene::Primitive sphere = coarseSphere();
  sphere.material = 0;
  test::addMeshNode(s, test::addMesh(s, sphere), {0.0f, 0.0f, 0.0f});
  const auto brightest = [&](scene::ShadingMode mode) {
    scene::RenderOptions o;
    o.shading = mode;
    const Frame f = test::renderFrame(s, o, 96, 96);
    int best = 0;
    for (int y = 0; y < 96; ++y)
      for (int x = 0; x < 96; ++x) best = std::max(best, int(f.at(x, y)[1]));  // green: the highlight
    return best;
  };
  const int phong = brightest(scene::ShadingMode::Phong), gouraud = brightest(scene::ShadingMode::Gouraud);
  EXPECT_GT(phong, 220) << "gouraud " << gouraud;
  EXPECT_LT(gouraud, phong - 40) << "phong " << phong << " gouraud " << gouraud;
}

TEST(SceneLighting, FlatShadingGivesOneColourPerFace) {
  scene::Scene s = litPlane();
  const Frame f = test::renderFrame(s, unlitAmbient(scene::ShadingMode::Flat), 128, 128);
  const Frame g = test::renderFrame(s, unlitAmbient(scene::ShadingMode::Phong), 128, 128);
  // A directional key light on a plane: flat and Phong agree (one normal), and every pixel is equal.
  EXPECT_GT(f.at(64, 64)[0], 100);
  EXPECT_NEAR(f.at(5, 5)[0], f.at(120, 120)[0], 1);
  EXPECT_NEAR(f.at(64, 64)[0], g.at(64, 64)[0], 1);
}

TEST(SceneFog, ExponentialFogMixesTowardsTheFogColourByItsFactor) {
  scene::Scene s;
  s.materials.push_back(test::emissiveMaterial({0.5f, 0.5f, 0.5f}));
  test::addMeshNode(s, test::addMesh(s, test::makeQuad(4.0f, 4.0f, 0)), {0.0f, 0.0f, 0.0f});
  scene::RenderOptions o = unlitAmbient(scene::ShadingMode::Phong);
  const Frame clear = test::renderFrame(s, o, 64, 64);
  EXPECT_EQ(clear.at(32, 32)[0], encoded(0.5));
  shading::Fog fog;
  fog.mode = shading::FogMode::Exp;
  fog.density = 0.1f;
  fog.color = {1.0f, 0.0f, 0.0f};  // display colour: linear (1, 0, 0) too
  o.fog = fog;
  const Frame foggy = test::renderFrame(s, o, 64, 64);
  const double f = std::exp(-0.1 * 10.0);  // eye z distance 10
  EXPECT_NEAR(foggy.at(32, 32)[0], encoded(0.5 * f + (1.0 - f)), 1);
  EXPECT_NEAR(foggy.at(32, 32)[1], encoded(0.5 * f), 1);
}

// Exp range fog (density 0.1, red) over a grey emissive quad of 40 x 40 (two triangles) seen head-on from
// 10 away: per pixel, the factor follows the distance to each pixel's point; per vertex, it is the
// corners' factor (all four are sqrt(20^2 + 20^2 + 10^2) = 30 away) interpolated, so the same
// everywhere, and much foggier in the middle than per pixel.
TEST(SceneFog, PerVertexFogInterpolatesTheCornersFactorsAcrossALargeTriangle) {
  scene::Scene s;
  s.materials.push_back(test::emissiveMaterial({0.5f, 0.5f, 0.5f}));
  test::addMeshNode(s, test::addMesh(s, test::makeQuad(20.0f, 20.0f, 0)), {0.0f, 0.0f, 0.0f});
  scene::RenderOptions o = unlitAmbient(scene::ShadingMode::Phong);
  shading::Fog fog;
  fog.mode = shading::FogMode::Exp;
  fog.density = 0.1f;
  fog.distance = shading::FogDistance::Range;
  fog.color = {1.0f, 0.0f, 0.0f};
  o.fog = fog;
  const Frame perPixel = test::renderFrame(s, o, 128, 128);
  o.fogFrequency = scene::FogFrequency::PerVertex;
  const Frame perVertex = test::renderFrame(s, o, 128, 128);
  const double corner = std::exp(-0.1 * 30.0);
  for (const auto& [px, py] : {std::pair{64, 64}, {10, 10}, {100, 30}, {127, 127}, {40, 90}}) {
    const double x = (px + 0.5) / 32.0 - 2.0, y = 2.0 - (py + 0.5) / 32.0;
    const double f = std::exp(-0.1 * std::sqrt(x * x + y * y + 100.0));
    EXPECT_NEAR(perPixel.at(px, py)[0], encoded(0.5 * f + (1.0 - f)), 1) << px << "," << py;
    EXPECT_NEAR(perPixel.at(px, py)[1], encoded(0.5 * f), 1) << px << "," << py;
    EXPECT_NEAR(perVertex.at(px, py)[0], encoded(0.5 * corner + (1.0 - corner)), 1) << px << "," << py;
    EXPECT_NEAR(perVertex.at(px, py)[1], encoded(0.5 * corner), 1) << px << "," << py;
  }
  EXPECT_GT(perPixel.at(64, 64)[1], perVertex.at(64, 64)[1] + 60);
}

// Linear eye-z fog is affine in the position, so per vertex (no vertex beyond the fog's ends) it is the
// per-pixel fog to rounding, on a quad tilted 60 degrees so that the distance changes over it.
TEST(SceneFog, PerVertexLinearFogMatchesPerPixelWhereTheLawIsAffine) {
  scene::Scene s;
  s.materials.push_back(test::emissiveMaterial({0.2f, 0.6f, 0.9f}));
  scene::Node n;
  n.mesh = test::addMesh(s, test::makeQuad(20.0f, 5.0f, 0));
  n.matrix = Mat4f(rotateX(1.0471975511965976));  // z from -4.33 to 4.33: eye z 5.67 .. 14.33
  s.addNode(n);
  scene::RenderOptions o = unlitAmbient(scene::ShadingMode::Phong);
  shading::Fog fog;
  fog.mode = shading::FogMode::Linear;
  fog.start = 0.0f;
  fog.end = 20.0f;
  fog.color = {1.0f, 1.0f, 1.0f};
  o.fog = fog;
  const Frame perPixel = test::renderFrame(s, o, 64, 64);
  o.fogFrequency = scene::FogFrequency::PerVertex;
  const Frame perVertex = test::renderFrame(s, o, 64, 64);
  int checked = 0;
  for (int y = 0; y < 64; y += 3) {
    for (int x = 0; x < 64; x += 3) {
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(perVertex.at(x, y)[c], perPixel.at(x, y)[c], 1) << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 400);
  EXPECT_GT(perPixel.at(32, 61)[0], perPixel.at(32, 2)[0] + 20);  // the far edge (bottom) is foggier
}

// Table fog: four small quads at eye distances 3, 8.75, 17 and 30 under a table of 5 entries over
// [5, 25]; each pixel gets the entries interpolated at its distance (clamped beyond the ends), and the
// fog's own law (exp, dense) is not used.
TEST(SceneFog, TableFogInterpolatesItsEntriesAtChosenDistances) {
  const double distances[4] = {3.0, 8.75, 17.0, 30.0};
  const float entries[5] = {1.0f, 0.9f, 0.6f, 0.2f, 0.05f};
  const auto expected = [&](double d) {
    const double x = std::clamp((d - 5.0) / 20.0, 0.0, 1.0) * 4.0;
    const int i = std::min(int(std::floor(x)), 3);
    return entries[i] + (entries[i + 1] - entries[i]) * (x - i);
  };
  scene::Scene s;
  s.materials.push_back(test::emissiveMaterial({0.5f, 0.5f, 0.5f}));
  const int quad = test::addMesh(s, test::makeQuad(0.4f, 0.4f, 0));
  for (int i = 0; i < 4; ++i)
    test::addMeshNode(s, quad, {-1.5f + float(i), 0.0f, float(10.0 - distances[i])});
  scene::RenderOptions o = unlitAmbient(scene::ShadingMode::Phong);
  o.lookAt = test::orthoFront(2.0f);
  o.lookAt->zfar = 40.0f;
  o.lookAt->znear = 0.5f;
  shading::Fog fog;
  fog.mode = shading::FogMode::Exp;
  fog.density = 5.0f;
  fog.color = {1.0f, 0.0f, 0.0f};
  o.fog = fog;
  o.fogTable = shading::FogTable::fromEntries(entries, 5.0f, 25.0f);
  for (scene::FogFrequency frequency : {scene::FogFrequency::PerPixel, scene::FogFrequency::PerVertex}) {
    o.fogFrequency = frequency;
    const Frame f = test::renderFrame(s, o, 128, 128);
    for (int i = 0; i < 4; ++i) {
      const double factor = expected(distances[i]);
      const int px = 16 + 32 * i;  // the quad's centre: x = -1.5 + i
      EXPECT_NEAR(f.at(px, 64)[0], encoded(0.5 * factor + (1.0 - factor)), 1)
          << i << " " << toString(frequency);
      EXPECT_NEAR(f.at(px, 64)[1], encoded(0.5 * factor), 1) << i << " " << toString(frequency);
    }
  }
}

TEST(SceneFog, BadFogTablesAndAnisotropyAreRefusedBeforeDrawing) {
  scene::Scene s;
  s.materials.push_back(test::emissiveMaterial({0.5f, 0.5f, 0.5f}));
  test::addMeshNode(s, test::addMesh(s, test::makeQuad(1.0f, 1.0f, 0)), {0.0f, 0.0f, 0.0f});
  const float entries[3] = {1.0f, 0.5f, 0.0f};
  const float bad[2] = {1.0f, 1.5f};
  EXPECT_THROW(shading::FogTable::fromEntries(std::span<const float>(entries, 1), 0.0f, 1.0f), Error);
  EXPECT_THROW(shading::FogTable::fromEntries(bad, 0.0f, 1.0f), Error);
  EXPECT_THROW(shading::FogTable::fromEntries(entries, 2.0f, 1.0f), Error);
  const auto refused = [&](const scene::RenderOptions& o, const std::string& words) {
    Frame f(8, 8);
    f.color.clear({0.25f, 0.25f, 0.25f, 1.0f});
    Renderer renderer(1);
    try {
      scene::renderScene(s, o, f.color, f.depth, renderer);
      ADD_FAILURE() << "not refused: " << words;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    EXPECT_EQ(f.at(4, 4)[0], 64) << "drew before refusing";
  };
  scene::RenderOptions o = unlitAmbient(scene::ShadingMode::Phong);
  o.fogTable = shading::FogTable::fromEntries(entries, 0.0f, 1.0f);
  refused(o, "fogTable is set but fog is not");
  o.fog = shading::Fog{};
  o.fogTable->entries[1] = -0.5f;
  refused(o, "entry 1");
  o.fogTable.reset();
  o.maxAnisotropy = 0.5f;
  refused(o, "maxAnisotropy");
}

// A light-mapped quad: base colour factor x the light map's texel (TEXCOORD_1, nearest) x the factor,
// whatever the lights and the shading mode (Gouraud draws it per pixel like Phong).
TEST(SceneLightMap, LightMapAloneLightsTheSurface) {
  scene::Scene s;
  scene::SceneImage map{"map", "", Image8(2, 1)};
  map.pixels.rgba = {51, 102, 204, 255, 204, 51, 102, 255};  // linear 0.2, 0.4, 0.8 | 0.8, 0.2, 0.4
  s.images.push_back(map);
  scene::SceneTexture t;
  t.image = 0;
  t.sampler.magFilter = t.sampler.minFilter = Filter::Nearest;
  t.sampler.mipFilter = MipFilter::None;
  s.textures.push_back(t);
  scene::Material m;
  m.baseColorFactor = {0.5f, 0.8f, 1.0f, 1.0f};
  m.metallicFactor = 0.0f;
  scene::deriveClassicFromPbr(m);
  m.lightMapTexture.texture = 0;
  m.lightMapTexture.texCoord = 1;
  m.lightMapFactor = {2.0f, 2.0f, 2.0f};
  s.materials.push_back(m);
  scene::Primitive quad = test::makeQuad(2.0f, 2.0f, 0);
  quad.texcoords[1] = quad.texcoords[0];
  quad.texcoords[0].assign(4, Vec2f{0.0f, 0.0f});  // only TEXCOORD_1 spans the map
  test::addMeshNode(s, test::addMesh(s, quad), {0.0f, 0.0f, 0.0f});
  EXPECT_NO_THROW(scene::validate(s));
  const double base[3] = {0.5, 0.8, 1.0};
  const double left[3] = {0.2, 0.4, 0.8}, right[3] = {0.8, 0.2, 0.4};
  for (scene::ShadingMode mode :
       {scene::ShadingMode::Pbr, scene::ShadingMode::Phong, scene::ShadingMode::Gouraud}) {
    for (float intensity : {0.0f, 3.0f}) {
      scene::RenderOptions o;
      o.lookAt = test::orthoFront(2.0f);
      o.shading = mode;
      o.lightIntensity = intensity;
      const Frame f = test::renderFrame(s, o, 64, 64);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(f.at(16, 32)[c], encoded(base[c] * left[c] * 2.0), 1) << toString(mode) << " " << c;
        EXPECT_NEAR(f.at(48, 32)[c], encoded(base[c] * right[c] * 2.0), 1) << toString(mode) << " " << c;
      }
    }
  }
}

TEST(SceneAlpha, MaskCutOutsWriteNoDepthSoWhatIsBehindShowsThrough) {
  scene::Scene s;
  scene::Material cut = test::emissiveMaterial({0.0f, 1.0f, 0.0f});
  cut.alphaMode = scene::AlphaMode::Mask;
  cut.alphaCutoff = 0.5f;
  s.materials.push_back(cut);
  s.materials.push_back(test::emissiveMaterial({1.0f, 0.0f, 0.0f}));
  // The front quad is drawn first; its vertex alpha runs 0 (left) .. 1 (right).
  const std::vector<Vec4f> alpha = {{1, 1, 1, 0}, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 0}};
  test::addMeshNode(s, test::addMesh(s, test::makeQuad(2.0f, 2.0f, 0, alpha)), {0.0f, 0.0f, 1.0f});
  test::addMeshNode(s, test::addMesh(s, test::makeQuad(2.0f, 2.0f, 1)), {0.0f, 0.0f, 0.0f});
  const Frame f = test::renderFrame(s, unlitAmbient(scene::ShadingMode::Phong), 64, 64);
  EXPECT_EQ(f.stats.maskDrawn, 1u);
  const uint8_t* left = f.at(16, 32);   // alpha 0.25: discarded, the red quad behind
  const uint8_t* right = f.at(48, 32);  // alpha 0.75: the green cut-out
  EXPECT_EQ(left[0], 255);
  EXPECT_EQ(left[1], 0);
  EXPECT_EQ(right[0], 0);
  EXPECT_EQ(right[1], 255);
}

TEST(SceneAlpha, BlendedObjectsAreSortedBackToFront) {
  scene::Scene s;
  s.materials.push_back(test::emissiveMaterial({0.0f, 1.0f, 0.0f}, 0.5f));  // near, green
  s.materials.push_back(test::emissiveMaterial({1.0f, 0.0f, 0.0f}, 0.5f));  // far, red
  // Traversal order is near first: only sorting draws the far one first.
  test::addMeshNode(s, test::addMesh(s, test::makeQuad(2.0f, 2.0f, 0)), {0.0f, 0.0f, 1.0f});
  test::addMeshNode(s, test::addMesh(s, test::makeQuad(2.0f, 2.0f, 1)), {0.0f, 0.0f, -1.0f});
  const Frame f = test::renderFrame(s, unlitAmbient(scene::ShadingMode::Phong), 64, 64);
  EXPECT_EQ(f.stats.blendDrawn, 2u);
  // Over black: red at 0.5, then green at 0.5 over that: R = 0.25, G = 0.5 (encoded values blend).
  EXPECT_NEAR(f.at(32, 32)[0], 64, 1);
  EXPECT_NEAR(f.at(32, 32)[1], 128, 1);
  EXPECT_EQ(f.at(32, 32)[3], 255);
}

TEST(SceneAlpha, DoubleSidedBackFacesAreLitLikeFrontFaces) {
  scene::Scene s = litPlane();
  const Frame front = test::renderFrame(s, unlitAmbient(scene::ShadingMode::Phong), 64, 64);
  scene::RenderOptions back = unlitAmbient(scene::ShadingMode::Phong);
  back.lookAt = test::orthoFront(2.0f, -10.0f);
  const Frame culled = test::renderFrame(s, back, 64, 64);
  EXPECT_EQ(culled.at(32, 32)[0], 0);  // single-sided: the back face is culled
  s.materials[0].doubleSided = true;
  const Frame twoSided = test::renderFrame(s, back, 64, 64);
  EXPECT_GT(front.at(32, 32)[0], 100);
  EXPECT_NEAR(twoSided.at(32, 32)[0], front.at(32, 32)[0], 1);  // the flipped normal faces the light
  EXPECT_EQ(twoSided.stats.pipeline.primitivesCulledFace, 0u);
}

TEST(SceneGeometry, MirroredNodesKeepTheirOutsideFacing) {
  scene::Scene s;
  s.materials.push_back({});
  const int cube = test::addMesh(s, test::makeCube(1.0f, 0));
  scene::Node n;
  n.mesh = cube;
  n.scale = {-1.0f, 1.0f, 1.0f};  // determinant < 0
  s.addNode(n);
  scene::RenderOptions o;
  o.background = {0.0f, 0.0f, 0.0f};
  const Frame mirrored = test::renderFrame(s, o, 64, 64);
  s.nodes[0].scale = {1.0f, 1.0f, 1.0f};
  const Frame plain = test::renderFrame(s, o, 64, 64);
  // A symmetric cube: the same pixels are covered, and the front faces (not the inside) are drawn.
  EXPECT_EQ(mirrored.stats.pipeline.primitivesCulledFace, plain.stats.pipeline.primitivesCulledFace);
  EXPECT_EQ(mirrored.stats.pipeline.fragmentsPassed, plain.stats.pipeline.fragmentsPassed);
}

TEST(SceneGeometry, LineLoopsAndPointsAreDrawn) {
  scene::Scene s;
  s.materials.push_back(test::emissiveMaterial({1.0f, 1.0f, 1.0f}));
  scene::Primitive loop;
  loop.topology = scene::Topology::LineLoop;
  loop.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  loop.computeBounds();
  loop.material = 0;
  test::addMeshNode(s, test::addMesh(s, loop), {0.0f, 0.0f, 0.0f});
  scene::Primitive points = loop;
  points.topology = scene::Topology::Points;
  test::addMeshNode(s, test::addMesh(s, points), {0.0f, 0.0f, 0.5f});
  scene::RenderOptions o = unlitAmbient(scene::ShadingMode::Pbr);
  const Frame f = test::renderFrame(s, o, 64, 64);
  EXPECT_EQ(f.stats.linesSubmitted, 4u);
  EXPECT_EQ(f.stats.pointsSubmitted, 4u);
  EXPECT_GT(f.stats.pipeline.fragmentsPassed, 100u);
}

TEST(SceneCamera, FileCameraIsPlacedByItsNode) {
  scene::Scene s;
  s.materials.push_back(test::emissiveMaterial({1.0f, 1.0f, 1.0f}));
  test::addMeshNode(s, test::addMesh(s, test::makeQuad(1.0f, 1.0f, 0)), {0.0f, 0.0f, 0.0f});
  scene::Camera cam;
  cam.yfov = 0.5f;
  cam.znear = 0.1f;
  cam.zfar = 100.0f;
  s.cameras.push_back(cam);
  scene::Node holder;
  holder.camera = 0;
  holder.translation = {3.0f, 0.0f, 10.0f};  // looking down -Z: the quad is left of the centre
  s.addNode(holder);
  scene::RenderOptions o = unlitAmbient(scene::ShadingMode::Phong);
  o.camera = 0;
  const Frame f = test::renderFrame(s, o, 64, 64);
  // x = -3 at distance 10 with tan(0.25) = 0.255: NDC -1.17, off screen; the quad's right edge x = -2 is
  // at NDC -0.78, pixel 7.
  EXPECT_EQ(f.at(2, 32)[0], 255);
  EXPECT_EQ(f.at(32, 32)[0], 0);
  o.camera = 1;
  Frame g(8, 8);
  Renderer renderer(1);
  EXPECT_THROW(scene::renderScene(s, o, g.color, g.depth, renderer), Error);
}

TEST(SceneCamera, AutomaticCameraFramesTheBounds) {
  scene::Scene s;
  s.materials.push_back(test::emissiveMaterial({1.0f, 1.0f, 1.0f}));
  scene::Node n;
  n.mesh = test::addMesh(s, test::makeCube(1.0f, 0));
  n.translation = {100.0f, -50.0f, 20.0f};
  n.scale = {30.0f, 30.0f, 30.0f};
  s.addNode(n);
  scene::RenderOptions o = unlitAmbient(scene::ShadingMode::Phong);
  o.lookAt.reset();
  for (bool ortho : {false, true}) {
    o.orthographic = ortho;
    const Frame f = test::renderFrame(s, o, 96, 64);
    int covered = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 96; ++x) covered += f.at(x, y)[0] == 255;
    // All of it is inside (no border pixel covered) and it fills a good part of the image.
    for (int x = 0; x < 96; ++x) EXPECT_EQ(f.at(x, 0)[0], 0);
    EXPECT_GT(covered, 96 * 64 / 8) << (ortho ? "ortho" : "perspective");
  }
}

}  // namespace
}  // namespace tessera
