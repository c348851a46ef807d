// Width independence: every shading function gives the same bits per lane for float, Float<1>,
// Float<4>, Float<8> and Float<16> (quad-derivative functions: Float<4>, <8>, <16>), over random
// inputs plus zeros, ones and tiny values.
#include <array>

#include <gtest/gtest.h>

#include <tessera/shading/shading.hpp>

#include "shading/shading_test_util.hpp"

namespace tessera::shading {
namespace {

using test::expectSameBitsAtEveryWidth;
using test::kWidthInputs;

template <class F> using In = std::array<F, kWidthInputs>;

template <class F> Vec3<F> unit3(F x, F y, F z) { return normalize(Vec3<F>(x, y, z + F(1.5f))); }

LightList someLights() {
  LightList l;
  l.add(Light::makeDirectional({0.3f, -1.0f, -0.2f}, {1.0f, 0.9f, 0.8f}, 2.0f));
  l.add(Light::makePoint({1.0f, 2.0f, 1.5f}, {0.5f, 0.7f, 1.0f}, 8.0f, 6.0f));
  l.add(Light::makePoint({-1.0f, 1.0f, 0.5f}, {1, 1, 1}).withPolynomialAttenuation(1.0f, 0.2f, 0.1f));
  l.add(Light::makeSpot({0.0f, 3.0f, 0.0f}, {0.0f, -1.0f, 0.1f}, 0.2f, 0.7f, {1.0f, 0.8f, 0.5f}, 20.0f));
  l.add(Light::makeSpot({0.5f, 2.0f, 2.0f}, {0.0f, -1.0f, -1.0f}, 0.0f, 0.9f, {1, 1, 1})
            .withSpotExponent(6.0f));
  l.add(Light::makeHemisphere({0, 1, 0}, {0.2f, 0.3f, 0.5f}, {0.1f, 0.08f, 0.05f}));
  l.add(Light::makeAmbient({0.02f, 0.02f, 0.02f}));
  return l;
}

TEST(ShadingWidth, LightsAndFixedFunctionAreWidthIndependent) {
  const LightList lights = someLights();
  Material m;
  m.specular = {0.6f, 0.6f, 0.6f};
  m.emissive = {0.01f, 0.0f, 0.0f};
  expectSameBitsAtEveryWidth("lights", [&]<class F>(const In<F>& a) {
    const Vec3<F> p(a[0] * F(2.0f), a[1] * F(2.0f), a[2] * F(2.0f)), n = unit3(a[3], a[4], a[5]);
    std::array<F, 4 * kMaxLights> out{};
    for (int i = 0; i < lights.size(); ++i) {
      const LightSample<F> s = evaluateLight(lights[i], p, n);
      out[size_t(4 * i)] = s.direction.x;
      out[size_t(4 * i + 1)] = s.direction.z;
      out[size_t(4 * i + 2)] = s.radiance.y;
      out[size_t(4 * i + 3)] = s.attenuation;
    }
    return out;
  });
  for (ReflectionModel model :
       {ReflectionModel::Lambert, ReflectionModel::Phong, ReflectionModel::BlinnPhong}) {
    m.model = model;
    m.shininess = model == ReflectionModel::Phong ? 7.5f : 40.0f;
    expectSameBitsAtEveryWidth("fixed function", [&]<class F>(const In<F>& a) {
      const Vec3<F> p(a[0], a[1], a[2]), n = unit3(a[3], a[4], a[5]), v = unit3(a[6], a[7], a[8]);
      const Vec3<F> c = shadeFixedFunction(m, lights, kDefaultSceneAmbient, p, n, v);
      return std::array<F, 5>{c.x, c.y, c.z, phong(n, v, unit3(a[9], a[10], a[11]), F(9.0f)),
                              blinnPhong(n, v, unit3(a[9], a[10], a[11]), a[9] * F(60.0f) + F(60.0f))};
    });
  }
}

TEST(ShadingWidth, PbrNormalMappingAndToneMapAreWidthIndependent) {
  const LightList lights = someLights();
  expectSameBitsAtEveryWidth("pbr", [&]<class F>(const In<F>& a) {
    const PbrSurface<F> s{Vec3<F>(a[9] * F(0.5f) + F(0.5f), F(0.5f), a[10] * a[10]),
                          a[11] * F(0.6f) + F(0.5f), a[0] * F(0.7f) + F(0.5f)};
    const Vec3<F> p(a[0], a[1], a[2]), n = unit3(a[3], a[4], a[5]), v = unit3(a[6], a[7], a[8]);
    const Vec3<F> c = shadePbr(s, lights, p, n, v, a[1] * F(0.5f) + F(0.5f));
    const Vec3<F> f = metallicRoughnessBrdf(s, n, v, unit3(a[2], a[0], a[4]));
    const Vec3<F> mapped = linearToSrgb(toneMapAces(applyExposure(c, 0.8f)));
    const Vec3<F> decoded = srgbToLinear(toneMapReinhard(c));
    const TangentFrame<F> frame = tangentFrame(n, Vec4<F>(a[6], a[7], a[8], a[9]));
    const Vec3<F> bumped = perturbNormal(
        frame, decodeNormalTexel(Vec3<F>(a[10], a[11], a[1]) * F(0.5f) + Vec3<F>(F(0.5f)), 0.8f));
    return std::array<F, 12>{c.x,      c.y,       c.z,      f.x,      f.z,      mapped.x,
                             mapped.y, decoded.z, bumped.x, bumped.y, bumped.z, frame.bitangent.x};
  });
}

TEST(ShadingWidth, FogIsWidthIndependent) {
  Fog exp;
  exp.density = 0.3f;
  Fog exp2 = exp;
  exp2.mode = FogMode::Exp2;
  exp2.distance = FogDistance::Range;
  Fog linear;
  linear.mode = FogMode::Linear;
  linear.start = 0.5f;
  linear.end = 9.0f;
  const FogTable table = FogTable::fromFog(exp2, 33, 0.0f, 10.0f);
  expectSameBitsAtEveryWidth("fog", [&]<class F>(const In<F>& a) {
    const Vec3<F> eye(a[0] * F(5.0f), a[1] * F(5.0f), a[2] * F(10.0f));
    const F d = fogDistance(eye, FogDistance::Range);
    const Vec3<F> fogged = applyFog(Vec3<F>(a[3], a[4], a[5]), Vec3f(0.5f, 0.6f, 0.7f), fogFactor(exp, eye));
    return std::array<F, 5>{fogFactor(exp2, eye), fogFactor(linear, eye), fogFactor(table, d), fogged.x,
                            fogged.z};
  });
}

TEST(ShadingWidth, QuadDerivativeHelpersAreWidthIndependent) {
  expectSameBitsAtEveryWidth<false>("quad helpers", []<class F>(const In<F>& a) {
    if constexpr (simd::LaneTraits<F>::kLanes % 4 != 0) {
      return std::array<F, 6>{};
    } else {
      FragmentInput<F> in{};
      const Vec3<F> p(a[0], a[1], a[2]), n = unit3(a[3], a[4], a[5]);
      const Vec2<F> uv(a[6], a[7]);
      const Vec3<F> flat = flatNormal(in, p);
      const TangentFrame<F> f = tangentFrameFromDerivatives(in, n, p, uv);
      return std::array<F, 6>{flat.x, flat.y, f.tangent.x, f.tangent.z, f.bitangent.y, f.normal.x};
    }
  });
}

}  // namespace
}  // namespace tessera::shading
