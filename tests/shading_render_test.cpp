// The shading library in real shaders through the public Renderer: a coarse sphere lit by a point light
// with a tight Blinn-Phong highlight, shaded at the three frequencies (Gouraud misses the highlight that
// falls between its vertices, Phong shading shows it, flat shading gives one colour per facet), the
// glTF metallic-roughness BRDF with tone mapping and sRGB output, and fog per vertex and per pixel.
// Images are written to the temp folder (tessera_shading_render_<pid>/) for inspection.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/shading/shading.hpp>
#include <tessera/tessera.hpp>

#include "demo/meshes.hpp"

namespace tessera {
namespace {

using namespace shading;
using demo::GpuMesh;
using demo::kNormalLocation;
using demo::kPositionLocation;
using demo::makeUvSphere;
using demo::Mesh;

constexpr int kSize = 160;
constexpr double kPi = std::numbers::pi;
const Vec3d kEye{0.0, 0.0, 4.0};

template <class F> Vec3<F> splat(const Vec3f& v) { return {F(v.x), F(v.y), F(v.z)}; }
template <class F> Vec4<F> opaque(const Vec3<F>& c) {
  return {simd::clamp(c.x, F(0.0f), F(1.0f)), simd::clamp(c.y, F(0.0f), F(1.0f)),
          simd::clamp(c.z, F(0.0f), F(1.0f)), F(1.0f)};
}

// Uniforms shared by the shaders of one draw.
struct Scene {
  Mat4f model = Mat4f::identity();
  Mat3f normalMatrix = Mat3f::identity();
  Mat4f viewProjection;
  Mat4f view;  // for eye-space fog
  Vec3f eye;
  LightList lights;
  Material material;
  PbrSurface<float> pbr{};
  Fog fog;
};

Mat4d viewMatrix() { return lookAt(kEye, Vec3d{0.0, 0.0, 0.0}, Vec3d{0.0, 1.0, 0.0}); }
Mat4d projectionMatrix() { return perspective(40.0 * kPi / 180.0, 1.0, 1.0, 40.0); }

// ---- shaders -------------------------------------------------------------------------------------------
// Gouraud: the fixed-function equation per vertex, the colour interpolated.
struct GouraudVS {
  static constexpr int kVaryingCount = 3;
  const Scene* s;
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    const Vec4<F> world = s->model * in.attributes[kPositionLocation];
    const Vec3<F> n = normalize(s->normalMatrix * in.attributes[kNormalLocation].xyz());
    out.position = s->viewProjection * world;
    const Vec3<F> v = normalize(splat<F>(s->eye) - world.xyz());
    storeVec3(out.varyings, 0,
              shadeFixedFunction(s->material, s->lights, kDefaultSceneAmbient, world.xyz(), n, v));
  }
};
struct ColourFS {
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    out.colors[0] = opaque(loadVec3(in.varyings, 0));
  }
};

// Phong shading (and flat, and PBR): world position in varyings 0-2, normal in 3-5, eye-space
// position in 6-8, a per-vertex fog factor in 9.
struct SurfaceVS {
  static constexpr int kVaryingCount = 10;
  const Scene* s;
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    const Vec4<F> world = s->model * in.attributes[kPositionLocation];
    out.position = s->viewProjection * world;
    const Vec4<F> eye = s->view * world;
    storeVec3(out.varyings, 0, world.xyz());
    storeVec3(out.varyings, 3, s->normalMatrix * in.attributes[kNormalLocation].xyz());
    storeVec3(out.varyings, 6, eye.xyz());
    out.varyings[9] = fogFactor(s->fog, eye.xyz());
  }
};

enum class Frequency { Phong, Flat };
template <Frequency kFrequency> struct FixedFunctionFS {
  const Scene* s;
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    const Vec3<F> p = loadVec3(in.varyings, 0);
    const Vec3<F> n = kFrequency == Frequency::Flat ? flatNormal(in, p) : normalize(loadVec3(in.varyings, 3));
    const Vec3<F> v = normalize(splat<F>(s->eye) - p);
    out.colors[0] = opaque(shadeFixedFunction(s->material, s->lights, kDefaultSceneAmbient, p, n, v));
  }
};

struct PbrFS {
  const Scene* s;
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    const Vec3<F> p = loadVec3(in.varyings, 0);
    const Vec3<F> n = normalize(loadVec3(in.varyings, 3));
    const Vec3<F> v = normalize(splat<F>(s->eye) - p);
    const PbrSurface<F> surface{splat<F>(s->pbr.baseColor), F(s->pbr.metallic), F(s->pbr.roughness)};
    const Vec3<F> c = shadePbr(surface, s->lights, p, n, v);
    out.colors[0] = opaque(linearToSrgb(toneMapAces(applyExposure(c, 0.9f))));
  }
};

template <bool kPerPixel> struct FoggedFS {
  const Scene* s;
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    const Vec3<F> p = loadVec3(in.varyings, 0);
    const Vec3<F> n = normalize(loadVec3(in.varyings, 3));
    const Vec3<F> v = normalize(splat<F>(s->eye) - p);
    const Vec3<F> lit = shadeFixedFunction(s->material, s->lights, kDefaultSceneAmbient, p, n, v);
    const F f = kPerPixel ? fogFactor(s->fog, loadVec3(in.varyings, 6)) : in.varyings[9];
    out.colors[0] = opaque(applyFog(lit, s->fog.color, f));
  }
};

// ---- drawing and reading -------------------------------------------------------------------------------
class ShadingRender : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("tessera_shading_render_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    scene_.view = Mat4f(viewMatrix());
    scene_.viewProjection = Mat4f(projectionMatrix() * viewMatrix());
    scene_.eye = Vec3f(kEye);
  }

  void clear() {
    color_.clear({0.0f, 0.0f, 0.0f, 1.0f});
    depth_.clear(1.0f);
  }
  template <class VS, class FS> void draw(const Mesh& mesh, const VS& vs, const FS& fs) {
    const GpuMesh gpu(mesh);
    PipelineState state;
    state.depth.testEnable = true;
    state.raster.cullMode = CullMode::Back;
    DrawArgs args;
    args.count = gpu.indexCount;
    args.indexed = true;
    renderer_.draw({{&color_}, &depth_}, state, gpu.inputs(), bindShaders(vs, fs), args);
  }
  // Writes the target as <name>.png in the test's temp folder and returns the pixels.
  std::vector<uint8_t> save(const std::string& name) {
    Image8 image(kSize, kSize);
    image.rgba = color_.toRGBA8();
    writePng((dir_ / (name + ".png")).string(), image);
    return image.rgba;
  }
  static const uint8_t* px(const std::vector<uint8_t>& rgba, int x, int y) {
    EXPECT_TRUE(x >= 0 && x < kSize && y >= 0 && y < kSize) << x << "," << y;
    x = std::clamp(x, 0, kSize - 1);
    y = std::clamp(y, 0, kSize - 1);
    return &rgba[size_t(4 * (y * kSize + x))];
  }

  std::filesystem::path dir_;
  Scene scene_;
  ColorTarget color_{kSize, kSize};
  DepthStencilTarget depth_{kSize, kSize};
  Renderer renderer_{1};
};

// Image-space pixel of world point p.
Vec2d project(const Vec3d& p) {
  const Vec4d c = projectionMatrix() * (viewMatrix() * Vec4d(p, 1.0));
  return {(c.x / c.w * 0.5 + 0.5) * kSize, (0.5 - c.y / c.w * 0.5) * kSize};
}

// The sphere point (polar angle theta from +y, azimuth phi from +x towards -z, as makeUvSphere) and a
// point light placed on its mirror ray, so that the Blinn-Phong peak (N = H) sits exactly there.
struct Highlight {
  Vec3d point, light;
};
Highlight highlightAt(double theta, double phi) {
  const Vec3d n{std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi)};
  const Vec3d v = normalize(kEye - n);
  const Vec3d l = n * (2.0 * dot(n, v)) - v;
  return {n, n + l * 3.0};
}

TEST_F(ShadingRender, PhongShadingShowsTheHighlightGouraudMisses) {
  // 12 x 6 cells: vertices every 30 degrees. The highlight is put at the centre of a cell (polar angle
  // 75, azimuth -75 degrees: facing the camera, up and to the right), as far from every vertex as it
  // can be, so per-vertex lighting cannot see it.
  const Mesh sphere = makeUvSphere(1.0f, 12, 6);
  const Highlight h = highlightAt(75.0 * kPi / 180.0, -75.0 * kPi / 180.0);
  scene_.lights.add(Light::makePoint(Vec3f(h.light), {1.0f, 1.0f, 1.0f}).withPolynomialAttenuation(1, 0, 0));
  scene_.material.ambient = {0.3f, 0.05f, 0.05f};
  scene_.material.diffuse = {0.55f, 0.08f, 0.08f};
  scene_.material.specular = {0.9f, 0.9f, 0.9f};
  scene_.material.shininess = 150.0f;
  const Vec2d expected = project(h.point);

  clear();
  draw(sphere, GouraudVS{&scene_}, ColourFS{});
  const auto gouraud = save("gouraud");
  clear();
  draw(sphere, SurfaceVS{&scene_}, FixedFunctionFS<Frequency::Phong>{&scene_});
  const auto phong = save("phong");
  clear();
  draw(sphere, SurfaceVS{&scene_}, FixedFunctionFS<Frequency::Flat>{&scene_});
  const auto flat = save("flat");

  // The highlight is white on a dark red surface: the green channel measures it.
  int bestX = 0, bestY = 0, best = -1;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (px(phong, x, y)[1] > best) best = px(phong, x, y)[1], bestX = x, bestY = y;
  EXPECT_GE(best, 230) << "Phong shading shows a bright highlight";
  EXPECT_LE(std::hypot(bestX + 0.5 - expected.x, bestY + 0.5 - expected.y), 4.0)
      << "Phong's brightest pixel " << bestX << "," << bestY << " is where N = H: " << expected.x << ","
      << expected.y;
  // Gouraud has only the vertices' (dim) specular there: at most a third of Phong's peak nearby.
  int gouraudNear = 0;
  for (int y = bestY - 3; y <= bestY + 3; ++y)
    for (int x = bestX - 3; x <= bestX + 3; ++x)
      gouraudNear = std::max(gouraudNear, int(px(gouraud, x, y)[1]));
  EXPECT_LE(gouraudNear, best / 3) << "Gouraud misses the highlight between the vertices";
  // Away from any highlight both agree on the diffuse colour (within the interpolation difference).
  const Vec2d side = project({-0.6, -0.3, std::sqrt(1 - 0.36 - 0.09)});
  EXPECT_NEAR(px(gouraud, int(side.x), int(side.y))[0], px(phong, int(side.x), int(side.y))[0], 24);

  // The flat image's brightest facet is the one holding the highlight point.
  int flatBest = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) flatBest = std::max(flatBest, int(px(flat, x, y)[1]));
  EXPECT_GT(px(flat, int(expected.x), int(expected.y))[1], flatBest * 3 / 4);
}

TEST_F(ShadingRender, FlatShadingGivesOneColourPerFacet) {
  // Lambert under a directional light depends on N alone: flat shading (the face normal from the
  // quad's position derivatives) then gives one colour per facet, to a rounding step, while Phong
  // shading grades smoothly across each.
  const Mesh sphere = makeUvSphere(1.0f, 12, 6);
  scene_.lights.add(Light::makeDirectional({-0.5f, -0.6f, -1.0f}, {1.0f, 1.0f, 1.0f}));
  scene_.material.model = ReflectionModel::Lambert;
  scene_.material.diffuse = {0.2f, 0.7f, 0.3f};
  clear();
  draw(sphere, SurfaceVS{&scene_}, FixedFunctionFS<Frequency::Flat>{&scene_});
  const auto flat = save("flat_lambert");
  clear();
  draw(sphere, SurfaceVS{&scene_}, FixedFunctionFS<Frequency::Phong>{&scene_});
  const auto phong = save("phong_lambert");
  const auto distinct = [](const std::vector<uint8_t>& rgba) {
    std::set<uint32_t> colours;
    for (size_t i = 0; i < rgba.size(); i += 4)
      colours.insert(rgba[i] | rgba[i + 1] << 8 | rgba[i + 2] << 16);
    return colours.size();
  };
  // 12 x 6 cells, two triangles each (one at the poles), about half of them facing the camera; each
  // facet may show its colour and one rounding neighbour.
  EXPECT_LE(distinct(flat), size_t(2 * 72));
  EXPECT_GT(distinct(phong), 3 * distinct(flat));
}

TEST_F(ShadingRender, MetallicRoughnessSpheresWithToneMapping) {
  const Mesh sphere = makeUvSphere(0.45f, 48, 24);
  scene_.lights.add(Light::makeDirectional({-0.4f, -0.5f, -1.0f}, {1.0f, 0.98f, 0.95f}, 1.5f));
  scene_.lights.add(Light::makePoint({2.0f, 1.5f, 2.5f}, {1.0f, 0.9f, 0.8f}, 6.0f, 20.0f));
  scene_.lights.add(Light::makeHemisphere({0, 1, 0}, {0.15f, 0.2f, 0.3f}, {0.05f, 0.04f, 0.03f}));
  const struct {
    Vec3f base;
    float metallic, roughness;
    double x;
  } spheres[] = {{{0.8f, 0.1f, 0.1f}, 0.0f, 0.6f, -1.0},
                 {{0.8f, 0.1f, 0.1f}, 0.0f, 0.15f, 0.0},
                 {{1.0f, 0.766f, 0.336f}, 1.0f, 0.45f, 1.0}};  // gold (glTF spec example)
  clear();
  for (const auto& s : spheres) {
    scene_.model = Mat4f(translate(Vec3d{s.x, 0.0, 0.0}));
    scene_.pbr = {s.base, s.metallic, s.roughness};
    draw(sphere, SurfaceVS{&scene_}, PbrFS{&scene_});
  }
  const auto image = save("pbr");
  // Gold reflects gold: red > green > blue at its centre. The dielectrics stay red.
  const Vec2d gold = project({1.0, 0.0, 0.45});
  const uint8_t* g = px(image, int(gold.x), int(gold.y));
  EXPECT_GT(g[0], g[1]);
  EXPECT_GT(g[1], g[2]);
  const Vec2d red = project({-1.0, 0.0, 0.45});
  const uint8_t* r = px(image, int(red.x), int(red.y));
  EXPECT_GT(r[0], 2 * r[1]);
  // The smooth dielectric's highlight is much brighter and whiter than the rough one's peak.
  const auto peakGreen = [&](double cx) {
    int m = 0;
    const Vec2d c = project({cx, 0.0, 0.0});
    for (int y = 0; y < kSize; ++y)
      for (int x = int(c.x) - 15; x <= int(c.x) + 15; ++x) m = std::max(m, int(px(image, x, y)[1]));
    return m;
  };
  EXPECT_GT(peakGreen(0.0), peakGreen(-1.0) + 40);
}

TEST_F(ShadingRender, FogPerVertexAndPerPixel) {
  const Mesh sphere = makeUvSphere(0.6f, 24, 12);
  scene_.lights.add(Light::makeDirectional({-0.3f, -0.6f, -1.0f}, {1, 1, 1}));
  scene_.material.diffuse = {0.2f, 0.5f, 0.9f};
  scene_.material.ambient = {0.2f, 0.5f, 0.9f};
  scene_.fog.mode = FogMode::Linear;
  scene_.fog.start = 3.0f;
  scene_.fog.end = 20.0f;
  scene_.fog.color = {0.8f, 0.75f, 0.7f};
  // Four spheres receding to the right, their fronts at eye distances 3.4 + 4 i (linear fog factors
  // 0.98, 0.74, 0.51, 0.27).
  const auto centre = [](int i) { return Vec3d{-0.6 + 0.9 * i, 0.0, -4.0 * i}; };
  const auto render = [&](auto fs, const char* name) {
    color_.clear({scene_.fog.color.x, scene_.fog.color.y, scene_.fog.color.z, 1.0f});
    depth_.clear(1.0f);
    for (int i = 0; i < 4; ++i) {
      scene_.model = Mat4f(translate(centre(i)));
      draw(sphere, SurfaceVS{&scene_}, fs);
    }
    return save(name);
  };
  const auto perPixel = render(FoggedFS<true>{&scene_}, "fog_linear_per_pixel");
  const auto perVertex = render(FoggedFS<false>{&scene_}, "fog_linear_per_vertex");
  // Each farther sphere's centre is closer to the fog colour.
  double previous = 1e9;
  for (int i = 0; i < 4; ++i) {
    const Vec2d c = project(centre(i) + Vec3d{0.0, 0.0, 0.6});
    const uint8_t* p = px(perPixel, int(c.x), int(c.y));
    const double d = std::fabs(p[0] - 204.0) + std::fabs(p[1] - 191.0) + std::fabs(p[2] - 178.0);
    EXPECT_LT(d, previous) << "sphere " << i;
    EXPECT_GT(d, 10.0) << "sphere " << i << " is still visible through the fog";
    previous = d;
  }
  // Linear fog of eye-space z is affine in position, so the interpolated per-vertex factor equals the
  // per-pixel one (perspective-correct interpolation is exact for affine functions) up to rounding.
  int worst = 0;
  for (size_t i = 0; i < perPixel.size(); ++i)
    worst = std::max(worst, std::abs(int(perPixel[i]) - int(perVertex[i])));
  EXPECT_LE(worst, 2);
  // Exp2 fog is not affine: per-vertex and per-pixel differ visibly on the big near sphere... but stay close.
  scene_.fog.mode = FogMode::Exp2;
  scene_.fog.density = 0.12f;
  const auto exp2Pixel = render(FoggedFS<true>{&scene_}, "fog_exp2_per_pixel");
  const auto exp2Vertex = render(FoggedFS<false>{&scene_}, "fog_exp2_per_vertex");
  int exp2Worst = 0;
  for (size_t i = 0; i < exp2Pixel.size(); ++i)
    exp2Worst = std::max(exp2Worst, std::abs(int(exp2Pixel[i]) - int(exp2Vertex[i])));
  EXPECT_GT(exp2Worst, 0);
  EXPECT_LT(exp2Worst, 40);
}

}  // namespace
}  // namespace tessera
