// The glTF 2.0 metallic-roughness BRDF against an independent double-precision evaluation of the
// Appendix B formulas at several points, energy bounds (a white-furnace-style integral of f cos over
// the hemisphere), metals without diffuse, the light loop, occlusion and emission.
// Tolerance: 2e-5 relative (alpha^2 and the (N.H)^2 (alpha^2 - 1) + 1 term lose a few ulps each, and D
// squares that term).
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/shading/pbr.hpp>

#include "shading/shading_test_util.hpp"

namespace tessera::shading {
namespace {

using test::expectClose;
using test::expectClose3;
using test::toDouble;
using test::unitD;
using test::unitF;

constexpr double kPi = std::numbers::pi;

double heaviside(double x) { return x > 0 ? 1.0 : 0.0; }

// Appendix B, term by term, in double.
double dD(double nh, double alpha) {
  const double a2 = alpha * alpha, t = nh * nh * (a2 - 1) + 1;
  return a2 * heaviside(nh) / (kPi * t * t);
}
double vD(double nl, double nv, double hl, double hv, double alpha) {
  const double a2 = alpha * alpha;
  return heaviside(hl) * heaviside(hv) /
         ((std::fabs(nl) + std::sqrt(a2 + (1 - a2) * nl * nl)) *
          (std::fabs(nv) + std::sqrt(a2 + (1 - a2) * nv * nv)));
}
Vec3d brdfD(const Vec3d& base, double metallic, double roughness, const Vec3d& nIn, const Vec3d& vIn,
            const Vec3d& lIn) {
  const Vec3d n = unitD(nIn), v = unitD(vIn), l = unitD(lIn), h = unitD(l + v);
  const double alpha = roughness * roughness;
  const double spec = vD(dot(n, l), dot(n, v), dot(h, l), dot(h, v), alpha) * dD(dot(n, h), alpha);
  const double w = std::pow(1 - std::fabs(dot(v, h)), 5);
  Vec3d out;
  for (int c = 0; c < 3; ++c) {
    const double metal = spec * (base[c] + (1 - base[c]) * w);         // conductor_fresnel(baseColor, spec)
    const double fr = 0.04 + (1 - 0.04) * w;                           // fresnel_mix, ior 1.5
    const double dielectric = (base[c] / kPi) * (1 - fr) + spec * fr;  // mix(diffuse, spec, fr)
    out[c] = (1 - metallic) * dielectric + metallic * metal;
  }
  return out;
}

struct BrdfCase {
  Vec3d base;
  double metallic, roughness;
  Vec3d n, v, l;
};
const std::vector<BrdfCase> kBrdfCases = {
    {{0.8, 0.2, 0.1}, 0.0, 0.5, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}},
    {{0.8, 0.2, 0.1}, 0.0, 0.5, {0, 0, 1}, {0.5, 0, 1}, {-0.3, 0.2, 1}},
    {{0.9, 0.6, 0.2}, 1.0, 0.3, {0, 0, 1}, {0.7, 0, 0.7}, {-0.7, 0, 0.7}},  // mirror direction: lobe peak
    {{0.9, 0.6, 0.2}, 1.0, 0.3, {0, 0, 1}, {0.7, 0, 0.7}, {0.1, 0.6, 0.8}},
    {{0.5, 0.5, 0.5}, 0.5, 0.8, {0.2, 0.3, 1}, {0.9, 0.1, 0.3}, {-0.2, -0.5, 0.7}},  // grazing view
    {{0.1, 0.3, 0.9}, 0.25, 1.0, {0, 1, 0}, {0, 1, 0.2}, {0.9, 0.4, 0}},
    {{1.0, 1.0, 1.0}, 0.0, 0.2, {0, 0, 1}, {0.2, 0.1, 1}, {-0.2, -0.1, 1}},  // near the mirror, smooth
};

TEST(PbrBrdf, MatchesAppendixBInDouble) {
  for (size_t i = 0; i < kBrdfCases.size(); ++i) {
    const BrdfCase& c = kBrdfCases[i];
    const PbrSurface<float> s{Vec3f(c.base), float(c.metallic), float(c.roughness)};
    const Vec3f got = metallicRoughnessBrdf(s, unitF(c.n), unitF(c.v), unitF(c.l));
    expectClose3(got, brdfD(c.base, c.metallic, c.roughness, c.n, c.v, c.l), 2e-5, 1e-7,
                 "case " + std::to_string(i));
  }
}

TEST(PbrBrdf, TermsMatchTheirFormulas) {
  for (double alpha : {0.04, 0.25, 0.5, 1.0}) {
    for (double nh : {-0.2, 0.0, 0.3, 0.7, 0.95, 1.0}) {
      expectClose(ggxDistribution(float(nh), float(alpha)), dD(nh, alpha), 2e-5, 1e-7, "D");
    }
    for (double nl : {0.05, 0.5, 1.0}) {
      for (double nv : {0.01, 0.4, 0.9}) {
        expectClose(smithVisibility(float(nl), float(nv), 0.5f, 0.5f, float(alpha)),
                    vD(nl, nv, 0.5, 0.5, alpha), 1e-5, 0.0, "V");
      }
    }
  }
  EXPECT_EQ(smithVisibility(0.5f, 0.5f, -0.1f, 0.5f, 0.3f), 0.0f);  // Heaviside(H.L)
  for (double vh : {0.0, 0.25, 0.5, 0.9, 1.0}) {
    expectClose(schlickWeight(float(vh)), std::pow(1 - vh, 5), 1e-6, 1e-8, "Schlick");
  }
}

// The single-lobe form after Appendix B's definitions (c_diff = mix(base, 0, m), f0 = mix(0.04, base, m),
// f = (1 - F) c_diff / pi + F D V) is exact at metallic 0 and 1: an independent cross-check.
TEST(PbrBrdf, AgreesWithTheCombinedFormAtMetallicZeroAndOne) {
  for (const BrdfCase& c : kBrdfCases) {
    for (double m : {0.0, 1.0}) {
      const Vec3d n = unitD(c.n), v = unitD(c.v), l = unitD(c.l), h = unitD(l + v);
      const double alpha = c.roughness * c.roughness;
      const double dv = dD(dot(n, h), alpha) * vD(dot(n, l), dot(n, v), dot(h, l), dot(h, v), alpha);
      const double w = std::pow(1 - std::fabs(dot(v, h)), 5);
      Vec3d want;
      for (int k = 0; k < 3; ++k) {
        const double f0 = 0.04 * (1 - m) + c.base[k] * m;
        const double F = f0 + (1 - f0) * w;
        want[k] = (1 - F) * c.base[k] * (1 - m) / kPi + F * dv;
      }
      const PbrSurface<float> s{Vec3f(c.base), float(m), float(c.roughness)};
      expectClose3(metallicRoughnessBrdf(s, unitF(c.n), unitF(c.v), unitF(c.l)), want, 2e-5, 1e-7,
                   "combined");
    }
  }
}

TEST(PbrBrdf, MetalsHaveNoDiffuse) {
  // Light along the normal, view at 70 degrees, a fairly smooth surface: the specular lobe is ~0, so
  // a dielectric shows its diffuse term and a metal shows nothing.
  const Vec3f n{0, 0, 1}, l{0, 0, 1}, v = unitF({std::sin(1.22), 0.0, std::cos(1.22)});
  const Vec3f base{0.9f, 0.5f, 0.2f};
  const Vec3f dielectric = metallicRoughnessBrdf(PbrSurface<float>{base, 0.0f, 0.15f}, n, v, l);
  const Vec3f metal = metallicRoughnessBrdf(PbrSurface<float>{base, 1.0f, 0.15f}, n, v, l);
  EXPECT_GT(dielectric.x, 0.25f);  // ~(1 - F) 0.9 / pi
  EXPECT_LT(metal.x, 5e-3f * dielectric.x);
  // And exactly: metallic 1 is the conductor lobe, whatever the base colour does to a diffuse term.
  const Vec3f h = normalize(l + v);
  const float alpha = 0.15f * 0.15f;
  const float spec =
      smithVisibility(dot(n, l), dot(n, v), dot(h, l), dot(h, v), alpha) * ggxDistribution(dot(n, h), alpha);
  const Vec3f lobe = Vec3f(spec) * schlickFresnel(base, schlickWeight(dot(h, v)));
  EXPECT_EQ(metal, lobe);
}

// Directional albedo: the integral of f(v, l) cos(theta_l) over the hemisphere, midpoint rule in
// (cos theta, phi). An independent double-precision quadrature of the Appendix B formulas (not part of
// the suite) gives, for a white surface: dielectric 0.972 .. 1.014 (fresnel_mix weights the diffuse
// layer by 1 - F(V.H) per light direction, which is not exactly energy-conserving: +1.4% at roughness
// 0.4 seen at 57 degrees); metal 0.968 (roughness 0.4) down to 0.307 (roughness 1, normal view): single
// scattering GGX loses energy at high roughness (Kulla & Conty 2017). Black dielectric: 0.037 .. 0.051.
double albedo(const PbrSurface<float>& s, const Vec3f& v) {
  constexpr int kMu = 600, kPhi = 600;
  double sum = 0.0;
  for (int i = 0; i < kMu; ++i) {
    const double mu = (i + 0.5) / kMu, sinT = std::sqrt(1 - mu * mu);
    for (int j = 0; j < kPhi; ++j) {
      const double phi = 2 * kPi * (j + 0.5) / kPhi;
      const Vec3f l{float(sinT * std::cos(phi)), float(sinT * std::sin(phi)), float(mu)};
      sum += double(metallicRoughnessBrdf(s, Vec3f(0, 0, 1), v, l).x) * mu;
    }
  }
  return sum * (1.0 / kMu) * (2 * kPi / kPhi);
}

TEST(PbrBrdf, WhiteFurnaceEnergyBounds) {
  for (double theta : {0.0, 1.0}) {
    const Vec3f v{float(std::sin(theta)), 0.0f, float(std::cos(theta))};
    const std::string at = " at theta " + std::to_string(theta);
    double previousMetal = 1.0;
    for (float roughness : {0.4f, 0.7f, 1.0f}) {
      const double dielectric = albedo(PbrSurface<float>{Vec3f(1.0f), 0.0f, roughness}, v);
      const double metal = albedo(PbrSurface<float>{Vec3f(1.0f), 1.0f, roughness}, v);
      const std::string what = "roughness " + std::to_string(roughness) + at;
      EXPECT_GE(dielectric, 0.96) << what;
      EXPECT_LE(dielectric, 1.015) << what;  // the fresnel_mix excess above, no more
      EXPECT_LE(metal, 1.0) << what;         // a white metal never creates energy
      EXPECT_GE(metal, 0.3) << what;
      EXPECT_LT(metal, previousMetal) << what << ": rougher metals lose more to single scattering";
      previousMetal = metal;
    }
    EXPECT_GE(albedo(PbrSurface<float>{Vec3f(1.0f), 1.0f, 0.4f}, v), 0.93) << at;
    // A black dielectric reflects only its ~4% specular layer (more towards grazing).
    const double black = albedo(PbrSurface<float>{Vec3f(0.0f), 0.0f, 0.5f}, v);
    EXPECT_GT(black, 0.03) << at;
    EXPECT_LT(black, 0.06) << at;
  }
}

TEST(PbrBrdf, DegenerateInputsStayFinite) {
  const Vec3f n{0, 0, 1};
  // Roughness 0 at the mirror peak (D would be 0/0) and L = -V (H = 0/0).
  const Vec3f peak = metallicRoughnessBrdf(PbrSurface<float>{Vec3f(0.5f), 1.0f, 0.0f}, n, n, n);
  EXPECT_TRUE(std::isfinite(peak.x) && peak.x > 0.0f);
  const Vec3f opposite = metallicRoughnessBrdf(PbrSurface<float>{Vec3f(0.5f), 0.0f, 0.5f}, n,
                                               unitF({1, 0, 1}), unitF({-1, 0, -1}));
  EXPECT_TRUE(std::isfinite(opposite.x));
}

TEST(PbrShading, SumsLightsTimesCosineAndLightsAmbientDiffuseOnly) {
  LightList lights;
  lights.add(Light::makeDirectional({0.0f, 0.0f, -1.0f}, {1.0f, 0.9f, 0.8f}, 3.0f));
  lights.add(Light::makePoint({1.0f, 1.0f, 2.0f}, {0.5f, 0.5f, 1.0f}, 10.0f));
  lights.add(Light::makeDirectional({0.0f, 0.0f, 1.0f}, {5.0f, 5.0f, 5.0f}));  // from below: no effect
  lights.add(Light::makeAmbient({0.1f, 0.1f, 0.1f}));
  const PbrSurface<float> s{{0.7f, 0.4f, 0.2f}, 0.3f, 0.6f};
  const Vec3f p{0.0f, 0.0f, 0.0f}, n{0, 0, 1}, v = unitF({0.3, 0.2, 1});
  const float occlusion = 0.5f;
  const Vec3f got = shadePbr(s, lights, p, n, v, occlusion);
  Vec3d want =
      brdfD(toDouble(s.baseColor), 0.3, 0.6, toDouble(n), toDouble(v), {0, 0, 1}) * Vec3d(3.0, 2.7, 2.4);
  const Vec3d toPoint{1, 1, 2};
  const double d2 = dot(toPoint, toPoint);
  want = want + brdfD(toDouble(s.baseColor), 0.3, 0.6, toDouble(n), toDouble(v), toPoint) * Vec3d(5, 5, 10) *
                    (unitD(toPoint).z / d2);
  want = want + toDouble(s.baseColor) * (0.1 * (1 - 0.3) * occlusion);
  expectClose3(got, want, 3e-5, 1e-7, "two lights + ambient");
}

TEST(PbrShading, OcclusionStrengthAndEmission) {
  EXPECT_EQ(applyOcclusionStrength(0.25f, 1.0f), 0.25f);
  EXPECT_EQ(applyOcclusionStrength(0.25f, 0.0f), 1.0f);
  EXPECT_EQ(applyOcclusionStrength(0.25f, 0.5f), 0.625f);
  EXPECT_EQ(applyEmissive(Vec3f(0.1f, 0.2f, 0.3f), Vec3f(1.0f, 0.5f, 0.0f), 2.0f), Vec3f(2.1f, 1.2f, 0.3f));
}

}  // namespace
}  // namespace tessera::shading
