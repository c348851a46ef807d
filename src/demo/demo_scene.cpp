#include "demo/demo_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

#include <tessera/math/functions.hpp>
#include <tessera/math/mat.hpp>
#include <tessera/math/transform.hpp>
#include <tessera/pipeline/renderer.hpp>
#include <tessera/shading/tonemap.hpp>

#include "demo/meshes.hpp"

namespace tessera::demo {
namespace {

constexpr double kPi = std::numbers::pi;

// ---- the scene, in world units (metres), y up, the floor at y = 0 ------------------------------------

// The camera sits low (0.85) over the floor, pitched ~10 degrees down; the floor reaches the image's
// bottom edge (at 1.3 m) and, behind the camera, crosses the near plane, where the pipeline clips it.
constexpr Vec3d kEye{0.4, 0.85, 6.4};
constexpr Vec3d kTarget{-0.1, -0.45, -1.0};
constexpr double kFovY = 45.0 * kPi / 180.0;
constexpr float kNear = 0.1f;
constexpr float kFar = 250.0f;

constexpr float kFloorHalfSize = 100.0f;     // far beyond the fog, so its edge never shows
constexpr float kFloorTextureMetres = 2.0f;  // the tile texture covers 2 x 2 m: 2 x 2 tiles of 1 m

// The horizon: fog and background are one colour (display values), so the floor fades into the sky.
constexpr Vec3f kHaze{0.74f, 0.81f, 0.90f};
constexpr float kFogDensity = 0.018f;

// ---- textures, built once in code --------------------------------------------------------------------

// A 32-bit integer hash (Chris Wellons' lowbias32) of a texel position and a seed, in [0, 1).
float hash01(uint32_t x, uint32_t y, uint32_t seed) {
  uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u ^ seed * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return float(h >> 8) * (1.0f / 16777216.0f);
}

// Smooth value noise over cells of `cell` texels, wrapping every `period` cells (so it tiles).
float valueNoise(int x, int y, int cell, int period, uint32_t seed) {
  const int cx = x / cell, cy = y / cell;
  const float fx = float(x % cell) / float(cell), fy = float(y % cell) / float(cell);
  const auto at = [&](int i, int j) { return hash01(uint32_t(i % period), uint32_t(j % period), seed); };
  const float sx = fx * fx * (3.0f - 2.0f * fx), sy = fy * fy * (3.0f - 2.0f * fy);
  const float top = at(cx, cy) + (at(cx + 1, cy) - at(cx, cy)) * sx;
  const float bottom = at(cx, cy + 1) + (at(cx + 1, cy + 1) - at(cx, cy + 1)) * sx;
  return top + (bottom - top) * sy;
}

float smoothStep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

uint8_t toByte(float v) { return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

// An image of `width` x `height` texels whose linear colour is texel(x, y), stored sRGB-encoded (base
// colour textures) or as it is (data: the light map).
template <class Texel>
scene::SceneImage makeImage(const char* name, int width, int height, bool srgb, Texel texel) {
  scene::SceneImage image{name, "", Image8(width, height)};
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      Vec3f c = texel(x, y);
      if (srgb) c = shading::linearToSrgb(c);
      uint8_t* p = &image.pixels.rgba[(size_t(y) * size_t(width) + size_t(x)) * 4];
      p[0] = toByte(c.x);
      p[1] = toByte(c.y);
      p[2] = toByte(c.z);
      p[3] = 255;
    }
  }
  return image;
}

// The floor: 256 x 256 texels, 2 x 2 stone tiles (light and dark) with grout lines, a mottled surface
// and per-texel grain.
scene::SceneImage makeFloorImage() {
  constexpr int kSize = 256, kTile = kSize / 2, kGrout = 3;
  const Vec3f light{0.46f, 0.44f, 0.41f}, dark{0.15f, 0.15f, 0.16f}, grout{0.30f, 0.29f, 0.27f};
  return makeImage("floor tiles", kSize, kSize, true, [&](int x, int y) {
    const int lx = x % kTile, ly = y % kTile;
    const bool isDark = ((x / kTile) + (y / kTile)) % 2 == 1;
    const bool isGrout = lx < kGrout || ly < kGrout || lx >= kTile - kGrout || ly >= kTile - kGrout;
    const float mottle =
        valueNoise(x, y, 16, kSize / 16, 1u) * 0.6f + valueNoise(x, y, 4, kSize / 4, 2u) * 0.4f;
    const float grain = hash01(uint32_t(x), uint32_t(y), 3u) - 0.5f;
    const float shade = 0.84f + 0.30f * mottle + 0.10f * grain;
    return (isGrout ? grout : (isDark ? dark : light)) * shade;
  });
}

// Bricks for the light-mapped wall: 128 x 128 texels, 4 courses of 2 bricks (64 x 32 texels), every
// other course offset by half a brick, each brick its own shade, light mortar between.
scene::SceneImage makeBrickImage() {
  constexpr int kSize = 128, kBrickW = 64, kBrickH = 32, kMortar = 3;
  const Vec3f brick{0.50f, 0.19f, 0.11f}, mortar{0.52f, 0.50f, 0.46f};
  return makeImage("bricks", kSize, kSize, true, [&](int x, int y) {
    const int course = y / kBrickH, by = y % kBrickH;
    const int shifted = (course % 2 == 1) ? kBrickW / 2 : 0;
    const int sx = (x + shifted) % kSize, bx = sx % kBrickW;
    const bool isMortar = by < kMortar || bx < kMortar;
    const float grain = hash01(uint32_t(x), uint32_t(y), 5u) - 0.5f;
    const float own = hash01(uint32_t(sx / kBrickW), uint32_t(course), 6u);
    const float shade = isMortar ? 1.0f + 0.08f * grain : 0.78f + 0.40f * own + 0.16f * grain;
    return (isMortar ? mortar : brick) * shade;
  });
}

// The wall's baked light map over its front face (u right, t = row up the wall from its foot), stored at
// half intensity for the factor 2 (0.5 = the bricks as they are): dim ambient, a soft warm spot of
// lamplight at kLightMapSpot, and a shadow that deepens towards the right and at the foot of the wall.
constexpr float kLightMapSpotU = 0.30f, kLightMapSpotV = 0.58f;
constexpr float kLightMapDarkU = 0.88f, kLightMapDarkV = 0.30f;
scene::SceneImage makeLightMapImage() {
  constexpr int kW = 64, kH = 32;
  return makeImage("wall light map", kW, kH, false, [&](int x, int y) {
    const float u = (float(x) + 0.5f) / float(kW), v = (float(y) + 0.5f) / float(kH);
    // The spot: an ellipse (the face is twice as wide as tall), full inside 0.04, gone by 0.30.
    const float du = u - kLightMapSpotU, dv = (v - kLightMapSpotV) * 0.5f;
    const float spot = 1.0f - smoothStep(0.04f, 0.30f, std::sqrt(du * du + dv * dv));
    const float shadow =
        (1.0f - 0.75f * smoothStep(0.45f, 1.0f, u)) * (0.55f + 0.45f * smoothStep(0.0f, 0.35f, v));
    const float ambient = 0.22f * shadow;
    const Vec3f lamp{0.95f, 0.80f, 0.55f};
    const Vec3f c =
        Vec3f{ambient, ambient * 1.02f, ambient * 1.1f} + lamp * (spot * spot * (0.35f + 0.65f * shadow));
    return Vec3f{std::min(c.x, 1.0f), std::min(c.y, 1.0f), std::min(c.z, 1.0f)};
  });
}

struct DemoImages {
  scene::SceneImage floor = makeFloorImage();
  scene::SceneImage brick = makeBrickImage();
  scene::SceneImage lightMap = makeLightMapImage();
};

// Built on first use, then shared (the initialisation is thread-safe, the images read-only).
const DemoImages& demoImages() {
  static const DemoImages images;
  return images;
}

// ---- building the scene -------------------------------------------------------------------------------

Mat4d placed(const Vec3d& position, double yawDegrees, double pitchDegrees = 0.0) {
  return translate(position) * rotateY(yawDegrees * kPi / 180.0) * rotateX(pitchDegrees * kPi / 180.0);
}

// The node matrix that puts a camera or light at `eye` looking (shining) along its local -Z at `target`.
Mat4f aimed(const Vec3d& eye, const Vec3d& target) {
  return Mat4f(inverse(lookAt(eye, target, Vec3d{0.0, 1.0, 0.0})));
}

// Named positions, shared with demoProbes().
constexpr Vec3d kRedSphere{-1.2, 0.75, 0.3};
constexpr double kRedRadius = 0.75;
constexpr Vec3d kBlueBox{-2.4, 0.6, -1.6};
constexpr Vec3d kGlassSphere{-0.1, 0.5, 2.9};
constexpr double kGlassRadius = 0.5;
constexpr Vec3d kPointLight{1.0, 1.7, 2.3};
// The light-mapped brick wall at the back left, turned towards the camera.
constexpr Vec3d kWallCentre{-5.0, 0.9, -3.2};
constexpr Vec3d kWallHalf{1.6, 0.9, 0.12};
constexpr double kWallYaw = 27.0;
Mat4d wallModel() { return placed(kWallCentre, kWallYaw) * scale(kWallHalf); }
// A point on the wall's front face at light-map uv (u, v).
Vec3d wallPoint(double u, double v) {
  return transformPoint(wallModel(), Vec3d{2.0 * u - 1.0, 2.0 * v - 1.0, 1.0});
}

// A demo mesh as a scene primitive: positions, normals and its uv as TEXCOORD_0 scaled by uvScale;
// TEXCOORD_1 the uv as it is when `secondUv`.
scene::Primitive toPrimitive(const Mesh& mesh, Vec2f uvScale = {1.0f, 1.0f}, bool secondUv = false) {
  scene::Primitive p;
  for (const MeshVertex& v : mesh.vertices) {
    p.positions.push_back(v.position);
    p.normals.push_back(v.normal);
    p.texcoords[0].push_back({v.uv.x * uvScale.x, v.uv.y * uvScale.y});
    if (secondUv) p.texcoords[1].push_back(v.uv);
  }
  p.indices = mesh.indices;
  p.computeBounds();
  return p;
}

scene::Material pbr(const char* name, Vec3f base, float roughness, float metallic = 0.0f,
                    float alpha = 1.0f) {
  scene::Material m;
  m.name = name;
  m.baseColorFactor = {base.x, base.y, base.z, alpha};
  m.metallicFactor = metallic;
  m.roughnessFactor = roughness;
  if (alpha < 1.0f) m.alphaMode = scene::AlphaMode::Blend;
  scene::deriveClassicFromPbr(m);  // so that --shading flat / gouraud / phong draw it too
  return m;
}

// One object: its material, a mesh of one primitive using it, and a root node placing it.
void addObject(scene::Scene& s, const char* name, scene::Primitive primitive, const Mat4d& model,
               scene::Material material) {
  primitive.material = int(s.materials.size());
  s.materials.push_back(std::move(material));
  scene::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(std::move(primitive));
  scene::Node node;
  node.name = name;
  node.mesh = int(s.meshes.size());
  node.matrix = Mat4f(model);
  s.meshes.push_back(std::move(mesh));
  s.addNode(std::move(node));
}

// A texture of image `image` (an index into s.images) with glTF's default sampler (LINEAR,
// LINEAR_MIPMAP_LINEAR) but for the given minification and wrapping.
int addTexture(scene::Scene& s, const char* name, int image, AddressMode wrap, bool mipmaps = true) {
  scene::SceneTexture t;
  t.name = name;
  t.image = image;
  t.sampler.wrapS = t.sampler.wrapT = wrap;
  if (!mipmaps) t.sampler.mipFilter = MipFilter::None;  // glTF minFilter LINEAR
  s.textures.push_back(t);
  return int(s.textures.size()) - 1;
}

void addLight(scene::Scene& s, scene::Light light, const Mat4f& placement) {
  scene::Node node;
  node.name = light.name;
  node.light = int(s.lights.size());
  node.matrix = placement;
  s.lights.push_back(std::move(light));
  s.addNode(std::move(node));
}

}  // namespace

scene::Scene makeDemoScene(const DemoSceneParts& parts) {
  const DemoImages& images = demoImages();
  scene::Scene s;
  s.name = "tessera demo";
  s.images = {images.floor, images.brick, images.lightMap};
  const int floorTexture = addTexture(s, "floor", 0, AddressMode::Repeat, parts.mipmaps);
  const int brickTexture = addTexture(s, "bricks", 1, AddressMode::Repeat);
  const int lightMapTexture = addTexture(s, "wall light map", 2, AddressMode::ClampToEdge);

  scene::Camera camera;
  camera.name = "demo camera";
  camera.yfov = float(kFovY);
  camera.znear = kNear;
  camera.zfar = kFar;
  s.cameras.push_back(camera);
  scene::Node cameraNode;
  cameraNode.name = "camera";
  cameraNode.camera = 0;
  cameraNode.matrix = aimed(kEye, kTarget);
  s.addNode(cameraNode);

  const Vec3d towardsSun = normalize(Vec3d{-0.7, 0.55, -0.45});
  scene::Light sun;
  sun.name = "sun";
  sun.type = scene::LightType::Directional;
  sun.color = {1.0f, 0.91f, 0.77f};
  sun.intensity = 4.1f;  // lux; the PBR diffuse lobe divides by pi
  addLight(s, sun, aimed(Vec3d{}, -towardsSun));
  scene::Light lamp;
  lamp.name = "lamp";
  lamp.type = scene::LightType::Point;
  lamp.color = {1.0f, 0.70f, 0.38f};
  lamp.intensity = 5.0f;  // candela
  lamp.range = 9.0f;
  addLight(s, lamp, Mat4f(translate(kPointLight)));

  // The floor: texture coordinates in world metres / kFloorTextureMetres, so the tiles repeat; the LOD
  // and the anisotropic probes come from the quad's derivatives.
  {
    scene::Primitive floor = toPrimitive(
        makePlane(2.0f * kFloorHalfSize, 2.0f * kFloorHalfSize, 8, 8),
        Vec2f{2.0f * kFloorHalfSize / kFloorTextureMetres, 2.0f * kFloorHalfSize / kFloorTextureMetres});
    scene::Material m = pbr("floor", {1.0f, 1.0f, 1.0f}, 0.7f);
    m.baseColorTexture.texture = floorTexture;
    scene::deriveClassicFromPbr(m);
    addObject(s, "floor", std::move(floor), Mat4d::identity(), std::move(m));
  }
  {
    // Bricks of 0.32 x 0.15 m: the texture (2 x 4 bricks) repeats 5 times across and 3 times up on
    // TEXCOORD_0; the light map covers each face once on TEXCOORD_1.
    scene::Material m = pbr("light-mapped bricks", {1.0f, 1.0f, 1.0f}, 0.9f);
    m.baseColorTexture.texture = brickTexture;
    scene::deriveClassicFromPbr(m);
    if (parts.lightMap) {
      m.lightMapTexture.texture = lightMapTexture;
      m.lightMapTexture.texCoord = 1;
      m.lightMapFactor = {2.0f, 2.0f, 2.0f};
    }
    addObject(s, "wall", toPrimitive(makeBox({1.0f, 1.0f, 1.0f}), {5.0f, 3.0f}, true), wallModel(),
              std::move(m));
  }

  const Mesh sphere = makeUvSphere(1.0f, 48, 24), cube = makeBox({1.0f, 1.0f, 1.0f});
  const Mesh torus = makeTorus(0.55f, 0.2f, 64, 24);
  const auto ball = [&](const char* name, const Vec3d& centre, double radius, scene::Material m) {
    addObject(s, name, toPrimitive(sphere), translate(centre) * scale(radius), std::move(m));
  };
  const auto box = [&](const char* name, const Vec3d& centre, const Vec3d& half, double yaw,
                       scene::Material m) {
    addObject(s, name, toPrimitive(cube), placed(centre, yaw) * scale(half), std::move(m));
  };
  // The blue box stands behind the red sphere but is drawn after it: it only looks right with the
  // depth test.
  ball("red sphere", kRedSphere, kRedRadius, pbr("red", {0.85f, 0.04f, 0.03f}, 0.3f));
  box("blue box", kBlueBox, {0.6, 0.6, 0.6}, 28.0, pbr("blue", {0.10f, 0.20f, 0.50f}, 0.5f));
  addObject(s, "gold torus", toPrimitive(torus), placed({1.3, 0.76, -0.8}, -35.0, 90.0),
            pbr("gold", {1.0f, 0.71f, 0.29f}, 0.3f, 0.7f));
  ball("green sphere", {2.4, 0.42, 0.6}, 0.42, pbr("green", {0.10f, 0.45f, 0.18f}, 0.4f));
  box("pillar", {3.3, 1.2, -3.6}, {0.45, 1.2, 0.45}, 18.0, pbr("stone", {0.70f, 0.66f, 0.58f}, 0.7f));
  ball("purple sphere", {-4.2, 1.1, -7.0}, 1.1, pbr("purple", {0.35f, 0.12f, 0.45f}, 0.45f));
  box("small box", {0.55, 0.18, 1.0}, {0.32, 0.18, 0.32}, -12.0, pbr("pale", {0.75f, 0.72f, 0.68f}, 0.6f));
  // A small torus lying flat in the foreground, and a shiny ball beside it.
  addObject(s, "teal ring", toPrimitive(torus),
            translate(Vec3d{0.95, 0.09, 4.15}) * rotateY(0.4) * scale(0.45),
            pbr("teal", {0.05f, 0.45f, 0.50f}, 0.3f));
  ball("orange ball", {-0.9, 0.25, 4.3}, 0.25, pbr("orange", {0.85f, 0.40f, 0.05f}, 0.35f));
  {
    scene::Material bulb = pbr("bulb", {0.0f, 0.0f, 0.0f}, 1.0f);
    bulb.emissiveFactor = {1.0f, 0.85f, 0.6f};
    scene::deriveClassicFromPbr(bulb);
    addObject(s, "bulb", toPrimitive(makeUvSphere(1.0f, 12, 6)), translate(kPointLight) * scale(0.07),
              std::move(bulb));
  }

  if (parts.translucent) {
    ball("glass sphere", kGlassSphere, kGlassRadius, pbr("glass", {0.45f, 0.75f, 0.95f}, 0.05f, 0.0f, 0.35f));
    // Clear of the floor: no z-fighting under blending.
    box("amber pane", {1.75, 0.57, 1.3}, {0.6, 0.55, 0.04}, -24.0,
        pbr("amber", {1.0f, 0.45f, 0.08f}, 0.2f, 0.0f, 0.5f));
    box("violet cube", {-0.2, 0.52, -2.4}, {0.5, 0.5, 0.5}, 45.0,
        pbr("violet", {0.55f, 0.25f, 0.85f}, 0.3f, 0.0f, 0.45f));
  }
  return s;
}

scene::RenderOptions demoRenderOptions() {
  scene::RenderOptions o;
  o.camera = 0;
  shading::Fog fog;
  fog.mode = shading::FogMode::Exp;
  fog.density = kFogDensity;
  fog.distance = shading::FogDistance::Range;
  fog.color = kHaze;
  o.fog = fog;
  o.background = kHaze;
  o.ambientSky = {0.16f, 0.20f, 0.30f};
  o.ambientGround = {0.07f, 0.06f, 0.05f};
  o.maxAnisotropy = 16.0f;
  return o;
}

scene::SceneRenderStats renderDemoScene(ColorTarget& color, DepthStencilTarget& depth,
                                        const DemoSceneParts& parts) {
  const scene::Scene s = makeDemoScene(parts);
  Renderer renderer;
  return scene::renderScene(s, demoRenderOptions(), color, depth, renderer);
}

DemoProbes demoProbes(int width, int height) {
  const scene::ViewSetup camera =
      scene::resolveCamera(makeDemoScene(), demoRenderOptions(), float(width) / float(height));
  const Mat4d viewProjection = Mat4d(camera.projection) * Mat4d(camera.view);
  // Image-space pixel where world point p projects (OpenGL viewport over the whole target, y flipped).
  const auto at = [&](const Vec3d& p) {
    const Vec4d clip = viewProjection * Vec4d(p, 1.0);
    const double x = (clip.x / clip.w * 0.5 + 0.5) * double(width);
    const double y = (0.5 - clip.y / clip.w * 0.5) * double(height);
    return Vec2i{int(std::floor(x)), int(std::floor(y))};
  };
  // A sphere's outline on screen: centre and (vertical) radius in pixels.
  struct Disc {
    double x, y, r;
    Vec2i point(double dx, double dy) const {
      return {int(std::floor(x + dx * r)), int(std::floor(y + dy * r))};
    }
  };
  const auto disc = [&](const Vec3d& centre, double radius) {
    const Vec2i c = at(centre), top = at(centre + Vec3d{0.0, radius, 0.0});
    return Disc{double(c.x), double(c.y), double(c.y - top.y)};
  };
  const auto towards = [](const Disc& from, double x, double y) {
    const double dx = x - from.x, dy = y - from.y, len = std::sqrt(dx * dx + dy * dy);
    return Vec2<double>{dx / len, dy / len};
  };

  DemoProbes probes;
  probes.sky = {int(0.12 * width), int(0.08 * height)};  // left of the bulb, above the purple sphere
  probes.floor = at(Vec3d{0.9, 0.0, 2.6});

  const Disc red = disc(kRedSphere, kRedRadius), glass = disc(kGlassSphere, kGlassRadius);
  const Vec2i blueBox = at(kBlueBox);
  // The red sphere on the side away from the glass; and towards the blue box behind it (also clear of
  // the glass, which sits to the lower right).
  const Vec2<double> awayFromGlass = towards(glass, red.x, red.y);
  probes.opaqueSphere = red.point(0.6 * awayFromGlass.x, 0.6 * awayFromGlass.y);
  const Vec2<double> toBox = towards(red, blueBox.x, blueBox.y);
  probes.occludedByNear = red.point(0.7 * toBox.x, 0.7 * toBox.y);
  // The glass towards the red sphere (inside both outlines), and its lower part, where only the floor
  // is behind it.
  probes.glassOverOpaque = glass.point(0.6 * awayFromGlass.x, 0.6 * awayFromGlass.y);
  probes.glassOverFloor = glass.point(-0.1, 0.6);

  // Floor bands clear of every object: far (16 to 40 m out, right of the green sphere) and near
  // (between the orange ball and the teal ring).
  const int farTop = at(Vec3d{9.0, 0.0, -40.0}).y, farBottom = at(Vec3d{9.0, 0.0, -16.0}).y;
  probes.farFloorMin = {int(0.86 * width), farTop + 1};
  probes.farFloorMax = {int(0.98 * width), farBottom};
  probes.nearFloorMin = {int(0.40 * width), int(0.78 * height)};
  probes.nearFloorMax = {int(0.58 * width), int(0.86 * height)};
  probes.lightMapBright = at(wallPoint(kLightMapSpotU, kLightMapSpotV));
  probes.lightMapDark = at(wallPoint(kLightMapDarkU, kLightMapDarkV));
  return probes;
}

}  // namespace tessera::demo
