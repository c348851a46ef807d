// The classic reflection terms at chosen N, L, V, and the fixed-function lighting equation summed over
// several lights, against the formulas evaluated in double. Tolerance 1e-5 relative: tessera::pow is
// within 1e-6 relative, but x^s magnifies the error of x (a few float ulps) by s.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/shading/materials.hpp>
#include <tessera/shading/reflection.hpp>

#include "shading/shading_test_util.hpp"

namespace tessera::shading {
namespace {

using test::expectClose;
using test::toDouble;
using test::unitD;
using test::unitF;

struct Case {
  Vec3d n, l, v;
  double shininess;
};
const std::vector<Case> kCases = {
    {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, 10},   // everything along the normal: full
    {{0, 0, 1}, {1, 0, 1}, {-1, 0, 1}, 32},  // mirror configuration: R = V, H = N
    {{0, 0, 1}, {1, 0, 1}, {0, 0, 1}, 8},    // 45 degrees off
    {{0, 1, 1}, {0.3, 0.9, 0.2}, {-0.5, 0.2, 1}, 64},
    {{0.2, -0.4, 1}, {0.7, 0.1, 0.5}, {0.1, 0.6, 0.8}, 5},
    {{0, 0, 1}, {1, 0, -0.2}, {0, 0, 1}, 16},    // light below the horizon: nothing
    {{0, 0, 1}, {1, 0, 0.3}, {-1, 0, -0.5}, 0},  // shininess 0: the lobe is 1 where lit
};

double lambertD(const Case& c) { return std::max(dot(unitD(c.n), unitD(c.l)), 0.0); }
double phongD(const Case& c) {
  const Vec3d n = unitD(c.n), l = unitD(c.l), v = unitD(c.v);
  if (dot(n, l) <= 0) return 0.0;
  const Vec3d r = n * (2.0 * dot(n, l)) - l;
  return std::pow(std::max(dot(r, v), 0.0), c.shininess);
}
double blinnD(const Case& c) {
  const Vec3d n = unitD(c.n), l = unitD(c.l), v = unitD(c.v);
  if (dot(n, l) <= 0) return 0.0;
  return std::pow(std::max(dot(n, unitD(l + v)), 0.0), c.shininess);
}

TEST(Reflection, LambertPhongAndBlinnPhongAtChosenVectors) {
  for (size_t i = 0; i < kCases.size(); ++i) {
    const Case& c = kCases[i];
    const Vec3f n = unitF(c.n), l = unitF(c.l), v = unitF(c.v);
    const float s = float(c.shininess);
    const std::string at = "case " + std::to_string(i);
    expectClose(lambert(n, l), lambertD(c), 1e-6, 1e-7, at + " lambert");
    expectClose(phong(n, l, v, s), phongD(c), 1e-5, 1e-7, at + " phong");
    expectClose(blinnPhong(n, l, v, s), blinnD(c), 1e-5, 1e-7, at + " blinn-phong");
    EXPECT_EQ(specularTerm(ReflectionModel::Lambert, n, l, v, s), 0.0f);
    EXPECT_EQ(specularTerm(ReflectionModel::Phong, n, l, v, s), phong(n, l, v, s));
    EXPECT_EQ(specularTerm(ReflectionModel::BlinnPhong, n, l, v, s), blinnPhong(n, l, v, s));
  }
  // The mirror case is exactly the peak of both lobes; Phong's lobe is narrower than Blinn's elsewhere.
  EXPECT_NEAR(phong(unitF(kCases[1].n), unitF(kCases[1].l), unitF(kCases[1].v), 32.0f), 1.0f, 1e-5);
  EXPECT_LT(phong(unitF(kCases[2].n), unitF(kCases[2].l), unitF(kCases[2].v), 8.0f),
            blinnPhong(unitF(kCases[2].n), unitF(kCases[2].l), unitF(kCases[2].v), 8.0f));
  // L = -V: H is 0/0; no highlight and no NaN.
  EXPECT_EQ(blinnPhong(Vec3f(0, 0, 1), unitF({1, 0, 1}), unitF({-1, 0, -1}), 4.0f), 0.0f);
}

// The OpenGL 2.1 section 2.14.1 sum, evaluated in double.
Vec3d fixedFunctionD(const Material& m, const Vec3d& sceneAmbient, const std::vector<Light>& lights,
                     const Vec3d& p, const Vec3d& nIn, const Vec3d& vIn) {
  const Vec3d n = unitD(nIn), v = unitD(vIn);
  Vec3d c = toDouble(m.emissive) + toDouble(m.ambient) * sceneAmbient;
  for (const Light& light : lights) {
    const Vec3d colour = toDouble(light.color) * double(light.intensity);
    if (light.type == LightType::Ambient) {
      c = c + toDouble(m.ambient) * colour;
      continue;
    }
    Vec3d l;
    double att = 1.0;
    if (light.type == LightType::Directional) {
      l = unitD(-toDouble(light.direction));
    } else {
      const Vec3d toLight = toDouble(light.position) - p;
      const double d = std::sqrt(dot(toLight, toLight));
      l = toLight / d;
      att = 1.0 /
            (light.constantAttenuation + light.linearAttenuation * d + light.quadraticAttenuation * d * d);
      if (light.type == LightType::Spot) {
        const double cd = -dot(unitD(toDouble(light.direction)), l);
        att *= cd >= std::cos(double(light.outerConeAngle)) ? std::pow(cd, light.spotExponent) : 0.0;
      }
    }
    const double nl = dot(n, l);
    double spec = 0.0;
    if (nl > 0 && m.model != ReflectionModel::Lambert) {
      const double lobe =
          m.model == ReflectionModel::Phong ? dot(n * (2.0 * nl) - l, v) : dot(n, unitD(l + v));
      spec = std::pow(std::max(lobe, 0.0), m.shininess);
    }
    c = c +
        (toDouble(m.ambient) * toDouble(light.ambient) + toDouble(m.diffuse) * colour * std::max(nl, 0.0) +
         toDouble(m.specular) * toDouble(light.specular) * colour * spec) *
            att;
  }
  return c;
}

TEST(FixedFunction, SumsTheOpenGLEquationOverLights) {
  Material m;
  m.ambient = {0.3f, 0.2f, 0.1f};
  m.diffuse = {0.7f, 0.5f, 0.3f};
  m.specular = {0.9f, 0.9f, 0.8f};
  m.emissive = {0.05f, 0.0f, 0.02f};
  m.shininess = 24.0f;
  std::vector<Light> lights = {
      Light::makeDirectional({-0.3f, -1.0f, -0.4f}, {0.9f, 0.85f, 0.8f}),
      Light::makePoint({2.0f, 3.0f, 4.0f}, {0.5f, 0.6f, 1.0f}, 2.0f)
          .withPolynomialAttenuation(1.0f, 0.1f, 0.02f),
      Light::makeSpot({-1.0f, 4.0f, 1.0f}, {0.2f, -1.0f, -0.1f}, 0.0f, 0.8f, {1.0f, 0.9f, 0.6f})
          .withPolynomialAttenuation(0.5f, 0.0f, 0.05f)
          .withSpotExponent(4.0f),
      Light::makeAmbient({0.05f, 0.05f, 0.08f}),
  };
  lights[0].ambient = {0.1f, 0.1f, 0.1f};
  lights[1].specular = {0.5f, 1.0f, 1.0f};
  LightList list;
  for (const Light& l : lights) list.add(l);
  const Vec3d sceneAmbient = toDouble(kDefaultSceneAmbient);
  const Vec3d points[][3] = {{{0, 0, 0}, {0, 1, 0}, {0.2, 1, 0.9}},
                             {{0.5, 0.2, 1}, {0.3, 0.8, 0.5}, {0, 0.4, 1}},
                             {{-0.4, 0.1, 0.3}, {-0.5, 0.7, 0.2}, {0.6, 0.5, 0.6}},
                             {{0, 0, 0}, {0, -1, 0}, {0, 1, 1}}};  // facing away from every light
  for (ReflectionModel model :
       {ReflectionModel::Lambert, ReflectionModel::Phong, ReflectionModel::BlinnPhong}) {
    m.model = model;
    for (const auto& pnv : points) {
      const Vec3f got =
          shadeFixedFunction(m, list, kDefaultSceneAmbient, Vec3f(pnv[0]), unitF(pnv[1]), unitF(pnv[2]));
      const Vec3d want = fixedFunctionD(m, sceneAmbient, lights, pnv[0], pnv[1], pnv[2]);
      test::expectClose3(got, want, 2e-5, 1e-6, "model " + std::to_string(int(model)));
    }
  }
  // A lit point gets more than emission and ambient alone; the unlit one exactly those.
  const Vec3f unlit =
      shadeFixedFunction(m, list, kDefaultSceneAmbient, Vec3f(0, 0, 0), Vec3f(0, -1, 0), unitF({0, 1, 1}));
  const Vec3d base = toDouble(m.emissive) + toDouble(m.ambient) * (sceneAmbient + Vec3d(0.05, 0.05, 0.08)) +
                     toDouble(m.ambient) * Vec3d(0.1, 0.1, 0.1);
  test::expectClose3(unlit, base, 1e-6, 1e-7, "unlit");
}

TEST(FixedFunction, PerLaneMaterialsMatchTheUniformOne) {
  Material m;
  m.specular = {0.5f, 0.5f, 0.5f};
  m.shininess = 12.0f;
  LightList list;
  list.add(Light::makePoint({1.0f, 2.0f, 3.0f}, {1, 1, 1}, 5.0f));
  const Vec3f p{0.1f, 0.2f, 0.3f}, n = unitF({0.1, 1, 0.2}), v = unitF({0, 0.5, 1});
  const Vec3f uniform = shadeFixedFunction(m, list, kDefaultSceneAmbient, p, n, v);
  const MaterialLanes<float> lanes = MaterialLanes<float>::from(m);
  EXPECT_EQ(shadeFixedFunction(lanes, list, kDefaultSceneAmbient, p, n, v), uniform);
}

}  // namespace
}  // namespace tessera::shading
