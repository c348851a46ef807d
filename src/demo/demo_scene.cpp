#include "demo/demo_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <tessera/core/error.hpp>
#include <tessera/math/functions.hpp>
#include <tessera/math/mat.hpp>
#include <tessera/math/transform.hpp>
#include <tessera/pipeline/renderer.hpp>
#include <tessera/pipeline/shader.hpp>
#include <tessera/pipeline/state.hpp>
#include <tessera/texture/combiners.hpp>
#include <tessera/texture/sample.hpp>
#include <tessera/texture/sampler.hpp>
#include <tessera/texture/texture.hpp>

#include "demo/meshes.hpp"

namespace tessera::demo {
namespace {

constexpr double kPi = std::numbers::pi;

// ---- the scene, in world units (metres), y up, the slab's top at y = 0 ----------------------------------

// The camera sits low (0.85) over the slab, pitched ~10 degrees down, with a deep near plane (1.7): the
// near rectangle's bottom edge lies below y = 0, so the near plane cuts the slab inside the view and
// the bottom ~10% of the image shows the cut (demoProbes() computes the row).
constexpr Vec3d kEye{0.4, 0.85, 6.4};
constexpr Vec3d kTarget{-0.1, -0.45, -1.0};
constexpr double kFovY = 45.0 * kPi / 180.0;
constexpr double kNear = 1.7;
constexpr double kFar = 250.0;

constexpr float kSlabHalfSize = 100.0f;  // far beyond the fog, so its edge never shows
constexpr float kSlabThickness = 0.5f;

// Tiled: the slab, its top textured with the mip-mapped tile texture (world-space uv), its back faces
// hatched. LightMapped: diffuse light from a baked light map times a base texture, no dynamic lights.
enum class Pattern : int { Plain, Tiled, LightMapped, Emissive };

constexpr float kFloorTextureMetres = 2.0f;  // the tile texture covers 2 x 2 m: 2 x 2 tiles of 1 m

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

// The floor: 256 x 256 sRGB texels, 2 x 2 stone tiles (light and dark, as the old checker) with grout
// lines, a mottled surface and per-texel grain; the full mip chain, box-filtered in linear light.
Texture makeFloorTexture() {
  constexpr int kSize = 256, kTile = kSize / 2, kGrout = 3;
  Texture tex = Texture::make2D(TextureFormat::SRGB8_A8, kSize, kSize, 0);
  const Vec3f light{0.46f, 0.44f, 0.41f}, dark{0.15f, 0.15f, 0.16f}, grout{0.30f, 0.29f, 0.27f};
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const int lx = x % kTile, ly = y % kTile;
      const bool isDark = ((x / kTile) + (y / kTile)) % 2 == 1;
      const bool isGrout = lx < kGrout || ly < kGrout || lx >= kTile - kGrout || ly >= kTile - kGrout;
      const float mottle =
          valueNoise(x, y, 16, kSize / 16, 1u) * 0.6f + valueNoise(x, y, 4, kSize / 4, 2u) * 0.4f;
      const float grain = hash01(uint32_t(x), uint32_t(y), 3u) - 0.5f;
      const float shade = 0.84f + 0.30f * mottle + 0.10f * grain;
      const Vec3f c = (isGrout ? grout : (isDark ? dark : light)) * shade;
      tex.setTexel(0, x, y, 0, {c.x, c.y, c.z, 1.0f});
    }
  }
  tex.generateMipmaps();
  return tex;
}

// Bricks for the light-mapped wall: 128 x 128 sRGB texels, 4 courses of 2 bricks (64 x 32 texels),
// every other course offset by half a brick, each brick its own shade, light mortar between.
Texture makeBrickTexture() {
  constexpr int kSize = 128, kBrickW = 64, kBrickH = 32, kMortar = 3;
  Texture tex = Texture::make2D(TextureFormat::SRGB8_A8, kSize, kSize, 0);
  const Vec3f brick{0.50f, 0.19f, 0.11f}, mortar{0.52f, 0.50f, 0.46f};
  for (int y = 0; y < kSize; ++y) {
    const int course = y / kBrickH, by = y % kBrickH;
    const int shifted = (course % 2 == 1) ? kBrickW / 2 : 0;
    for (int x = 0; x < kSize; ++x) {
      const int sx = (x + shifted) % kSize, bx = sx % kBrickW;
      const bool isMortar = by < kMortar || bx < kMortar;
      const float grain = hash01(uint32_t(x), uint32_t(y), 5u) - 0.5f;
      const float own = hash01(uint32_t(sx / kBrickW), uint32_t(course), 6u);
      const float shade = isMortar ? 1.0f + 0.08f * grain : 0.78f + 0.40f * own + 0.16f * grain;
      const Vec3f c = (isMortar ? mortar : brick) * shade;
      tex.setTexel(0, x, y, 0, {c.x, c.y, c.z, 1.0f});
    }
  }
  tex.generateMipmaps();
  return tex;
}

// The wall's baked light map over its front face (u right, v up), stored at half intensity for
// combine::modulate2x (0.5 = the base texture as it is): dim ambient, a soft warm spot of lamplight at
// kLightMapSpot, and a shadow that deepens towards the right and at the foot of the wall.
constexpr float kLightMapSpotU = 0.30f, kLightMapSpotV = 0.58f;
constexpr float kLightMapDarkU = 0.88f, kLightMapDarkV = 0.30f;
Texture makeLightMap() {
  constexpr int kW = 64, kH = 32;
  Texture tex = Texture::make2D(TextureFormat::RGBA8_UNorm, kW, kH, 0);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const float u = (float(x) + 0.5f) / float(kW), v = (float(y) + 0.5f) / float(kH);
      // The spot: an ellipse (the face is twice as wide as tall), full inside 0.05, gone by 0.30.
      const float du = (u - kLightMapSpotU) * 1.0f, dv = (v - kLightMapSpotV) * 0.5f;
      const float d = std::sqrt(du * du + dv * dv);
      const float spot = 1.0f - smoothStep(0.04f, 0.30f, d);
      const float shadow =
          (1.0f - 0.75f * smoothStep(0.45f, 1.0f, u)) * (0.55f + 0.45f * smoothStep(0.0f, 0.35f, v));
      const float ambient = 0.22f * shadow;
      const Vec3f lamp{0.95f, 0.80f, 0.55f};
      const Vec3f c =
          Vec3f{ambient, ambient * 1.02f, ambient * 1.1f} + lamp * (spot * spot * (0.35f + 0.65f * shadow));
      tex.setTexel(0, x, y, 0, {std::min(c.x, 1.0f), std::min(c.y, 1.0f), std::min(c.z, 1.0f), 1.0f});
    }
  }
  tex.generateMipmaps();
  return tex;
}

struct DemoTextures {
  Texture floor = makeFloorTexture();
  Texture brick = makeBrickTexture();
  Texture lightMap = makeLightMap();
};

// Built on first use, then shared (the initialisation is thread-safe, the textures read-only).
const DemoTextures& demoTextures() {
  static const DemoTextures textures;
  return textures;
}

struct Object {
  const Mesh* mesh;
  Mat4d model;
  Vec3f albedo;  // linear
  float specular = 0.4f;
  int shininess = 48;  // Blinn-Phong exponent
  float alpha = 1.0f;  // < 1: translucent, drawn in the blended pass
  Pattern pattern = Pattern::Plain;
  Vec3d centre{};           // for sorting and shadow casting
  float castRadius = 0.0f;  // > 0: casts a soft sun shadow and contact occlusion as a sphere of this radius
  const Texture* texture = nullptr;   // Tiled: the tiles; LightMapped: the base texture
  const Texture* lightMap = nullptr;  // LightMapped
  Vec2f uvScale{1.0f, 1.0f};          // LightMapped: the base texture's repeats over the mesh uv
};

// Shadow and occlusion casters: spheres standing in for the opaque objects (the torus as a ring of them).
constexpr int kMaxCasters = 32;
struct Caster {
  Vec3f centre;
  float radius;
  int owner;  // the object it stands for; an object does not shadow itself
};

// Uniforms every lit draw shares.
struct Lighting {
  Vec3f eye;
  Vec3f sunDirection;  // towards the sun, unit
  Vec3f sunColour;
  Vec3f pointPosition;
  Vec3f pointColour;
  Vec3f skyAmbient, groundAmbient;
  Vec3f fogColour;
  float fogDensity;
  std::array<Caster, kMaxCasters> casters;
  int casterCount = 0;
};

// Display encoding: sqrt (gamma 2) rather than the sRGB curve, since sqrt is one correctly rounded
// operation and so bit-identical at every lane width. Values are clamped to [0, 1] first.
template <class F> Vec3<F> encode(const Vec3<F>& c) {
  return {simd::sqrt(simd::clamp(c.x, F(0.0f), F(1.0f))), simd::sqrt(simd::clamp(c.y, F(0.0f), F(1.0f))),
          simd::sqrt(simd::clamp(c.z, F(0.0f), F(1.0f)))};
}

template <class F> Vec3<F> splat(const Vec3f& v) { return Vec3<F>(F(v.x), F(v.y), F(v.z)); }

// x^n for a whole n >= 0 by repeated squaring: the classic Blinn-Phong exponent, a handful of exact-order
// multiplies instead of log2 and exp2 per pixel.
template <class F> F powInt(F x, int n) {
  F result(1.0f);
  for (; n > 0; n >>= 1) {
    if (n & 1) result = result * x;
    x = x * x;
  }
  return result;
}

// ---- shaders -----------------------------------------------------------------------------------------

// Mesh vertex shader: world position (varyings 0-2), world normal (3-5) and uv (6-7).
struct MeshVS {
  static constexpr int kVaryingCount = 8;
  Mat4f model;
  Mat3f normal;  // inverse transpose of model's 3x3
  Mat4f viewProjection;

  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    const Vec4<F> world = model * in.attributes[kPositionLocation];
    out.position = viewProjection * world;
    const Vec3<F> n = normal * in.attributes[kNormalLocation].xyz();
    out.varyings[0] = world.x;
    out.varyings[1] = world.y;
    out.varyings[2] = world.z;
    out.varyings[3] = n.x;
    out.varyings[4] = n.y;
    out.varyings[5] = n.z;
    out.varyings[6] = in.attributes[kUvLocation].x;
    out.varyings[7] = in.attributes[kUvLocation].y;
  }
};

// Per-pixel Blinn-Phong with a sun and a point light, hemisphere ambient, sphere-caster shadows and
// occlusion, exponential fog. Back faces flip the normal (two-sided lighting) except on the tiled
// slab, whose back faces are only ever seen where the near plane has cut it open: they are drawn as a
// hatched cross-section, as in an engineering drawing.
struct LitFS {
  const Lighting* lighting;
  Vec3f albedo;
  float specular;
  int shininess;
  float alpha;
  Pattern pattern;
  int self;  // index of the object, to skip its own casters
  const Texture* texture;
  const Texture* lightMap;
  Vec2f uvScale;
  const Sampler* sampler;  // for both textures
  const Sampler* lightMapSampler;

  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    const Lighting& l = *lighting;
    const Vec3<F> p(in.varyings[0], in.varyings[1], in.varyings[2]);
    if (pattern == Pattern::Emissive) {
      out.colors[0] = Vec4<F>(encode(splat<F>(albedo)), F(1.0f));
      return;
    }
    if (pattern == Pattern::Tiled && !in.frontFacing) {
      // 45-degree hatching in window pixels: period 12, a third of it dark.
      const F h = fract((in.fragCoord.x + in.fragCoord.y) * F(1.0f / 12.0f));
      const F t = simd::select(h < F(0.33f), F(1.0f), F(0.0f));
      const Vec3<F> cut = mix(splat<F>({0.55f, 0.16f, 0.10f}), splat<F>({0.16f, 0.03f, 0.02f}), t);
      out.colors[0] = Vec4<F>(encode(cut), F(1.0f));
      return;
    }
    if (pattern == Pattern::LightMapped) {
      // Fixed-function style: base texture x light map x 2, the light map holding all the diffuse light.
      const Vec2<F> uv(in.varyings[6], in.varyings[7]);
      const Vec4<F> base = sample(*texture, *sampler, Vec2<F>(uv.x * F(uvScale.x), uv.y * F(uvScale.y)), in);
      const Vec4<F> light = sample(*lightMap, *lightMapSampler, uv, in);
      Vec3<F> colour = combine::modulate2x(base, light).xyz();
      const F fog = exp(-F(l.fogDensity) * length(splat<F>(l.eye) - p));
      colour = mix(splat<F>(l.fogColour), colour, fog);
      out.colors[0] = Vec4<F>(encode(colour), F(1.0f));
      return;
    }
    Vec3<F> n = normalize(Vec3<F>(in.varyings[3], in.varyings[4], in.varyings[5]));
    if (!in.frontFacing) n = -n;
    const Vec3<F> toEye = splat<F>(l.eye) - p;
    const F eyeDistance = length(toEye);
    const Vec3<F> v = toEye / eyeDistance;

    Vec3<F> base = splat<F>(albedo);
    if (pattern == Pattern::Tiled) {
      // World-space uv: the mip level (and, at grazing angles, the anisotropic probes along the long
      // axis of the pixel's footprint) come from the quad's derivatives, so the distant floor is
      // filtered instead of aliasing.
      const F scaleUv(1.0f / kFloorTextureMetres);
      base = sample(*texture, *sampler, Vec2<F>(p.x * scaleUv, p.z * scaleUv), in).xyz();
    }

    // Casters: soft sun shadow (the penumbra widens with distance from the caster) and an analytic
    // sphere occlusion term for the ambient light (Quilez: cos(theta) r^2 / d^2).
    const Vec3<F> sun = splat<F>(l.sunDirection);
    F shadow(1.0f), occlusion(0.0f);
    for (int i = 0; i < l.casterCount; ++i) {
      const Caster& c = l.casters[size_t(i)];
      if (c.owner == self) continue;
      const Vec3<F> oc = splat<F>(c.centre) - p;
      const F t = dot(oc, sun);
      const F d2 = dot(oc, oc);
      const F perpendicular = simd::sqrt(simd::max(d2 - t * t, F(0.0f)));
      const F width = F(0.03f) + F(0.09f) * simd::max(t, F(0.0f));
      const F lit = smoothstep(F(c.radius) - width, F(c.radius) + width, perpendicular);
      shadow = shadow * simd::select(t > F(0.0f), lit, F(1.0f));
      const F d = simd::sqrt(d2);
      const F facing = simd::max(dot(n, oc) / d, F(0.0f));
      occlusion = occlusion + facing * F(c.radius * c.radius) / d2;
    }
    const F ambientVisibility = simd::clamp(F(1.0f) - occlusion, F(0.0f), F(1.0f));

    // Sun.
    const F sunDiffuse = simd::max(dot(n, sun), F(0.0f));
    const Vec3<F> sunHalf = normalize(sun + v);
    const F lightFacing = simd::select(sunDiffuse > F(0.0f), F(1.0f), F(0.0f));
    const F sunSpecular = powInt(simd::max(dot(n, sunHalf), F(0.0f)), shininess) * lightFacing;

    // Point light, inverse-square with a soft core so it stays finite near the bulb.
    const Vec3<F> toPoint = splat<F>(l.pointPosition) - p;
    const F pointD2 = dot(toPoint, toPoint);
    const Vec3<F> pointDir = toPoint / simd::sqrt(pointD2);
    const F attenuation = F(1.0f) / (F(1.0f) + F(0.5f) * pointD2);
    const F pointDiffuse = simd::max(dot(n, pointDir), F(0.0f));
    const Vec3<F> pointHalf = normalize(pointDir + v);
    const F pointFacing = simd::select(pointDiffuse > F(0.0f), F(1.0f), F(0.0f));
    const F pointSpecular = powInt(simd::max(dot(n, pointHalf), F(0.0f)), shininess) * pointFacing;

    // Hemisphere ambient: sky colour from above, light bounced off the floor from below.
    const F up = F(0.5f) + F(0.5f) * n.y;
    const Vec3<F> ambient = mix(splat<F>(l.groundAmbient), splat<F>(l.skyAmbient), up) * ambientVisibility;

    const Vec3<F> sunLight = splat<F>(l.sunColour) * (shadow * sunDiffuse);
    const Vec3<F> pointLight = splat<F>(l.pointColour) * (attenuation * pointDiffuse);
    Vec3<F> colour = base * (ambient + sunLight + pointLight);
    colour = colour + splat<F>(l.sunColour) * (F(specular) * sunSpecular * shadow) +
             splat<F>(l.pointColour) * (F(specular) * pointSpecular * attenuation);

    F a(alpha);
    if (alpha < 1.0f) {
      // Glass-like: more opaque at grazing angles (Schlick's Fresnel term), and highlights stay bright.
      const F k = F(1.0f) - simd::abs(dot(n, v));
      const F k2 = k * k;
      a = a + (F(1.0f) - a) * (k2 * k2 * k);
      a = simd::max(a, simd::min(F(specular) * sunSpecular * shadow, F(1.0f)));
    }

    // Exponential fog towards the horizon colour, so the far slab melts into the sky.
    const F fog = exp(-F(l.fogDensity) * eyeDistance);
    colour = mix(splat<F>(l.fogColour), colour, fog);
    out.colors[0] = Vec4<F>(encode(colour), a);
  }
};

// Sky: a full-screen triangle, drawn first without the depth test. Varyings 0-1: NDC x, y, from which the
// fragment shader rebuilds the view ray.
struct SkyVS {
  static constexpr int kVaryingCount = 2;
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    const Vec4<F> p = in.attributes[0];
    out.position = Vec4<F>(p.x, p.y, F(0.0f), F(1.0f));  // depth is unused: the sky draws without the test
    out.varyings[0] = p.x;
    out.varyings[1] = p.y;
  }
};

struct SkyFS {
  Vec3f forward, right,
      up;  // camera basis, right and up scaled by the half-extents of the view at distance 1
  Vec3f sunDirection;
  Vec3f horizon, zenith, sunColour;

  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    const Vec3<F> ray =
        normalize(splat<F>(forward) + splat<F>(right) * in.varyings[0] + splat<F>(up) * in.varyings[1]);
    const F elevation = simd::max(ray.y, F(0.0f));
    // sqrt bends the gradient so that the pale band hugs the horizon; the view reaches only ~15 degrees
    // up, so the ramp is steepened to show the deep blue there.
    const F t = simd::min(simd::sqrt(elevation) * F(1.6f), F(1.0f));
    Vec3<F> c = mix(splat<F>(horizon), splat<F>(zenith), t);
    const F s = simd::max(dot(ray, splat<F>(sunDirection)), F(0.0f));
    const F glow = powInt(s, 24) * F(0.35f) + powInt(s, 600) * F(2.0f);
    c = c + splat<F>(sunColour) * glow;
    out.colors[0] = Vec4<F>(encode(c), F(1.0f));
  }
};

// ---- the frame -----------------------------------------------------------------------------------------

struct Camera {
  Mat4d view, projection;
  Mat4f viewProjection;
  double aspect;
};

Camera makeCamera(int width, int height) {
  Camera c;
  c.aspect = double(width) / double(height);
  c.view = lookAt(kEye, kTarget, Vec3d{0.0, 1.0, 0.0});
  c.projection = perspective(kFovY, c.aspect, kNear, kFar);
  c.viewProjection = Mat4f(c.projection * c.view);
  return c;
}

// Image-space pixel where world point p projects (OpenGL viewport over the whole target, y flipped).
Vec2i project(const Camera& camera, int width, int height, const Vec3d& p) {
  const Vec4d clip = camera.projection * (camera.view * Vec4d(p, 1.0));
  const double x = (clip.x / clip.w * 0.5 + 0.5) * double(width);
  const double y = (0.5 - clip.y / clip.w * 0.5) * double(height);
  return {int(std::floor(x)), int(std::floor(y))};
}

Mat4d placed(const Vec3d& position, double yawDegrees, double pitchDegrees = 0.0) {
  return translate(position) * rotateY(yawDegrees * kPi / 180.0) * rotateX(pitchDegrees * kPi / 180.0);
}

// All meshes and objects of the scene. Built once per frame; cheap next to rendering.
struct Scene {
  Mesh sphere = makeUvSphere(1.0f, 48, 24);
  Mesh bulb = makeUvSphere(1.0f, 12, 6);
  Mesh cube = makeBox({1.0f, 1.0f, 1.0f});
  Mesh torus = makeTorus(0.55f, 0.2f, 64, 24);
  Mesh slab = makeBox({kSlabHalfSize, 0.5f * kSlabThickness, kSlabHalfSize});
  Sampler floorSampler = Sampler::trilinear(AddressMode::Repeat, 16.0f);
  Sampler lightMapSampler = Sampler::trilinear(AddressMode::ClampToEdge, 4.0f);
  std::vector<Object> opaque, translucent;
  Lighting lighting;
};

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

Object sphereObject(const Mesh& mesh, const Vec3d& centre, double radius, Vec3f albedo) {
  Object o{&mesh, translate(centre) * scale(radius), albedo};
  o.centre = centre;
  o.castRadius = float(radius);
  return o;
}

Object boxObject(const Mesh& mesh, const Vec3d& centre, const Vec3d& half, double yawDegrees, Vec3f albedo) {
  Object o{&mesh, placed(centre, yawDegrees) * scale(half), albedo};
  o.centre = centre;
  o.castRadius = float(std::min({half.x, half.y, half.z}) * 1.1);
  return o;
}

void buildScene(Scene& s, const DemoSceneParts& parts) {
  const DemoTextures& textures = demoTextures();
  if (!parts.mipmaps) {
    s.floorSampler = Sampler::bilinear(AddressMode::Repeat);
    s.lightMapSampler = Sampler::bilinear(AddressMode::ClampToEdge);
  }
  // Opaque objects. The blue box stands behind the red sphere but is drawn after it, so it only looks
  // right with the depth test.
  Object slab{&s.slab, translate(Vec3d{0.0, -0.5 * kSlabThickness, 0.0}), {1, 1, 1}, 0.25f, 24};
  slab.pattern = Pattern::Tiled;
  slab.texture = &textures.floor;
  s.opaque.push_back(slab);
  {
    // Bricks of 0.32 x 0.15 m: the texture (2 x 4 bricks) repeats 5 times across and 3 times up.
    Object wall{&s.cube, wallModel(), {1, 1, 1}};
    wall.pattern = Pattern::LightMapped;
    wall.texture = &textures.brick;
    wall.lightMap = &textures.lightMap;
    wall.uvScale = {5.0f, 3.0f};
    wall.centre = kWallCentre;
    s.opaque.push_back(wall);
  }
  {
    Object red = sphereObject(s.sphere, kRedSphere, kRedRadius, {0.85f, 0.04f, 0.03f});
    red.specular = 0.6f;
    red.shininess = 64;
    s.opaque.push_back(red);
  }
  s.opaque.push_back(boxObject(s.cube, kBlueBox, {0.6, 0.6, 0.6}, 28.0, {0.10f, 0.20f, 0.50f}));
  {
    const Vec3d centre{1.3, 0.76, -0.8};
    Object gold{&s.torus, placed(centre, -35.0, 90.0), {0.85f, 0.55f, 0.12f}, 0.9f, 96};
    gold.centre = centre;
    s.opaque.push_back(gold);
  }
  s.opaque.push_back(sphereObject(s.sphere, {2.4, 0.42, 0.6}, 0.42, {0.10f, 0.45f, 0.18f}));
  s.opaque.push_back(boxObject(s.cube, {3.3, 1.2, -3.6}, {0.45, 1.2, 0.45}, 18.0, {0.70f, 0.66f, 0.58f}));
  s.opaque.push_back(sphereObject(s.sphere, {-4.2, 1.1, -7.0}, 1.1, {0.35f, 0.12f, 0.45f}));
  s.opaque.push_back(boxObject(s.cube, {0.55, 0.18, 1.0}, {0.32, 0.18, 0.32}, -12.0, {0.75f, 0.72f, 0.68f}));
  {
    // A small torus lying flat in the foreground, and a shiny ball beside it.
    const Vec3d centre{0.95, 0.09, 4.15};
    Object ring{&s.torus, translate(centre) * rotateY(0.4) * scale(0.45), {0.05f, 0.45f, 0.50f}, 0.7f, 64};
    ring.centre = centre;
    s.opaque.push_back(ring);
  }
  s.opaque.push_back(sphereObject(s.sphere, {-0.9, 0.25, 4.3}, 0.25, {0.85f, 0.40f, 0.05f}));
  {
    Object bulb{&s.bulb, translate(kPointLight) * scale(0.07), {1.0f, 0.85f, 0.6f}};
    bulb.pattern = Pattern::Emissive;
    s.opaque.push_back(bulb);
  }

  // Translucent objects, sorted back to front in renderDemoScene.
  {
    Object glass = sphereObject(s.sphere, kGlassSphere, kGlassRadius, {0.45f, 0.75f, 0.95f});
    glass.alpha = 0.28f;
    glass.specular = 1.0f;
    glass.shininess = 128;
    glass.castRadius = 0.0f;
    s.translucent.push_back(glass);
  }
  {
    const Vec3d centre{1.75, 0.57, 1.3};  // clear of the floor: no z-fighting under blending
    Object pane{
        &s.cube, placed(centre, -24.0) * scale(Vec3d{0.6, 0.55, 0.04}), {1.0f, 0.45f, 0.08f}, 0.5f, 64};
    pane.alpha = 0.5f;
    pane.centre = centre;
    s.translucent.push_back(pane);
  }
  {
    const Vec3d centre{-0.2, 0.52, -2.4};
    Object violet{&s.cube, placed(centre, 45.0) * scale(0.5), {0.55f, 0.25f, 0.85f}, 0.5f, 64};
    violet.alpha = 0.45f;
    violet.centre = centre;
    s.translucent.push_back(violet);
  }

  Lighting& l = s.lighting;
  l.eye = Vec3f(kEye);
  l.sunDirection = Vec3f(normalize(Vec3d{-0.7, 0.55, -0.45}));
  l.sunColour = {1.30f, 1.18f, 1.00f};
  l.pointPosition = Vec3f(kPointLight);
  l.pointColour = {1.7f, 1.2f, 0.65f};
  l.skyAmbient = {0.16f, 0.20f, 0.30f};
  l.groundAmbient = {0.07f, 0.06f, 0.05f};
  l.fogColour = {0.66f, 0.72f, 0.80f};
  l.fogDensity = 0.018f;
  for (size_t i = 0; i < s.opaque.size(); ++i) {
    const Object& o = s.opaque[i];
    if (o.castRadius > 0.0f && l.casterCount < kMaxCasters) {
      l.casters[size_t(l.casterCount++)] = {Vec3f(o.centre), o.castRadius, int(i)};
    }
    if (o.mesh == &s.torus) {
      // The ring as eight spheres of the tube radius, placed along the torus' own circle.
      for (int k = 0; k < 8 && l.casterCount < kMaxCasters; ++k) {
        const double a = 2.0 * kPi * k / 8.0;
        const Vec3d local{0.55 * tessera::cos(a), 0.0, -0.55 * tessera::sin(a)};
        const Vec3d world = transformPoint(o.model, local);
        const double tube =
            length(transformPoint(o.model, Vec3d{0.0, 0.2, 0.0}) - transformPoint(o.model, Vec3d{}));
        l.casters[size_t(l.casterCount++)] = {Vec3f(world), float(tube), int(i)};
      }
    }
  }
}

void drawObject(Renderer& renderer, const Framebuffer& fb, const PipelineState& state, const Camera& camera,
                const Scene& scene, const Object& o, int self) {
  const GpuMesh gpu(*o.mesh);
  MeshVS vs{Mat4f(o.model), Mat3f(normalMatrix(o.model)), camera.viewProjection};
  LitFS fs{&scene.lighting,
           o.albedo,
           o.specular,
           o.shininess,
           o.alpha,
           o.pattern,
           self,
           o.texture,
           o.lightMap,
           o.uvScale,
           &scene.floorSampler,
           &scene.lightMapSampler};
  DrawArgs args;
  args.count = gpu.indexCount;
  args.indexed = true;
  renderer.draw(fb, state, gpu.inputs(), bindShaders(vs, fs), args);
}

}  // namespace

void renderDemoScene(ColorTarget& color, DepthStencilTarget& depth, PipelineStats* stats) {
  renderDemoScene(color, depth, DemoSceneParts{}, stats);
}

void renderDemoScene(ColorTarget& color, DepthStencilTarget& depth, const DemoSceneParts& parts,
                     PipelineStats* stats) {
  if (color.width() != depth.width() || color.height() != depth.height()) {
    throw Error(ErrorCode::Mismatch, "demo scene: colour target is " + std::to_string(color.width()) + "x" +
                                         std::to_string(color.height()) + " but depth target is " +
                                         std::to_string(depth.width()) + "x" +
                                         std::to_string(depth.height()));
  }
  const Camera camera = makeCamera(color.width(), color.height());
  Scene scene;
  buildScene(scene, parts);
  const Lighting& lighting = scene.lighting;

  color.clear({0.45f, 0.55f, 0.70f, 1.0f});
  depth.clear(1.0f);
  Framebuffer fb;
  fb.colors = {&color};
  fb.depthStencil = &depth;
  Renderer renderer;

  if (parts.sky) {
    // Depth test off: the sky only sets the background; it writes no depth.
    PipelineState state;
    const std::vector<Vec2f> corners = {{-1.0f, -1.0f}, {3.0f, -1.0f}, {-1.0f, 3.0f}};
    const Buffer buffer = Buffer::from(corners);
    VertexInputs in;
    in.bindings = {VertexBinding{sizeof(Vec2f)}};
    in.buffers = {&buffer};
    in.attributes = {{0, 0, VertexFormat::Float2, 0}};
    const double tanHalf = tessera::sin(0.5 * kFovY) / tessera::cos(0.5 * kFovY);
    const Vec3d forward = normalize(kTarget - kEye);
    const Vec3d right = normalize(cross(forward, Vec3d{0.0, 1.0, 0.0}));
    const Vec3d up = cross(right, forward);
    SkyVS vs;
    SkyFS fs{Vec3f(forward),      Vec3f(right * (tanHalf * camera.aspect)),
             Vec3f(up * tanHalf), lighting.sunDirection,
             lighting.fogColour,  {0.16f, 0.33f, 0.70f},
             {1.0f, 0.85f, 0.6f}};
    DrawArgs args;
    args.count = 3;
    renderer.draw(fb, state, in, bindShaders(vs, fs), args);
  }

  if (parts.opaque) {
    PipelineState state;
    state.depth.testEnable = true;
    state.depth.writeEnable = true;
    state.depth.compare = CompareOp::Less;
    for (size_t i = 0; i < scene.opaque.size(); ++i) {
      const Object& o = scene.opaque[i];
      // The slab is drawn two-sided so that its inside shows where the near plane cuts it.
      state.raster.cullMode = o.pattern == Pattern::Tiled ? CullMode::None : CullMode::Back;
      drawObject(renderer, fb, state, camera, scene, o, int(i));
    }
  }

  if (parts.translucent) {
    // Back to front by the distance of each object's centre from the eye; then each object's far side
    // (front faces culled) before its near side, which orders a convex object's own layers.
    std::vector<const Object*> order;
    for (const Object& o : scene.translucent) order.push_back(&o);
    std::stable_sort(order.begin(), order.end(), [](const Object* a, const Object* b) {
      return length(a->centre - kEye) > length(b->centre - kEye);
    });
    PipelineState state;
    state.depth.testEnable = true;
    state.depth.writeEnable = false;
    state.depth.compare = CompareOp::Less;
    BlendTargetState& blend = state.blend.targets[0];
    blend.enable = true;
    blend.srcColor = BlendFactor::SrcAlpha;
    blend.dstColor = BlendFactor::OneMinusSrcAlpha;
    blend.srcAlpha = BlendFactor::One;  // keeps the target's alpha at 1 over opaque pixels
    blend.dstAlpha = BlendFactor::OneMinusSrcAlpha;
    for (const Object* o : order) {
      for (CullMode cull : {CullMode::Front, CullMode::Back}) {
        state.raster.cullMode = cull;
        drawObject(renderer, fb, state, camera, scene, *o, -1);
      }
    }
  }

  if (stats) *stats = renderer.stats();
}

DemoProbes demoProbes(int width, int height) {
  const Camera camera = makeCamera(width, height);
  const auto at = [&](const Vec3d& p) { return project(camera, width, height, p); };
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
  // Where the floor plane y = 0 meets the near plane, in NDC y: points kEye + n f + s n tan(fov/2) u.
  const Vec3d forward = normalize(kTarget - kEye);
  const Vec3d right = normalize(cross(forward, Vec3d{0.0, 1.0, 0.0}));
  const Vec3d up = cross(right, forward);
  const double tanHalf = tessera::sin(0.5 * kFovY) / tessera::cos(0.5 * kFovY);
  const double cutNdcY = -(kEye.y + kNear * forward.y) / (kNear * tanHalf * up.y);
  const double cutRow = (0.5 - 0.5 * cutNdcY) * double(height);
  probes.nearCut = {width / 2, int(std::floor(0.5 * (cutRow + double(height))))};

  const Disc red = disc(kRedSphere, kRedRadius), glass = disc(kGlassSphere, kGlassRadius);
  const Vec2i box = at(kBlueBox);
  // The red sphere on the side away from the glass; and towards the blue box behind it (also clear of
  // the glass, which sits to the lower right).
  const Vec2<double> awayFromGlass = towards(glass, red.x, red.y);
  probes.opaqueSphere = red.point(0.6 * awayFromGlass.x, 0.6 * awayFromGlass.y);
  const Vec2<double> toBox = towards(red, box.x, box.y);
  probes.occludedByNear = red.point(0.7 * toBox.x, 0.7 * toBox.y);
  // The glass towards the red sphere (inside both outlines), and its lower part, where only the slab
  // is behind it.
  probes.glassOverOpaque = glass.point(0.6 * awayFromGlass.x, 0.6 * awayFromGlass.y);
  probes.glassOverFloor = glass.point(-0.1, 0.6);

  // Floor bands clear of every object: far (16 to 40 m out, right of the green sphere) and near
  // (between the orange ball's shadow and the teal ring, above the cut).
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
