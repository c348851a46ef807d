// Lights: every light type and attenuation law against its formula evaluated in double at chosen
// points, spot cones inside / outside / at the edges, hemisphere blending, validation and capacity.
// Tolerance: 2e-6 relative (a few float roundings; the cone cosines and tessera::pow add ~1e-6).
#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include <tessera/shading/lights.hpp>

#include "error_test_util.hpp"
#include "shading/shading_test_util.hpp"

namespace tessera::shading {
namespace {

using tessera::test::expectError;
using test::expectClose;
using test::expectClose3;
using test::toDouble;

constexpr double kPi = std::numbers::pi;
constexpr double kRel = 2e-6;

LightSample<float> at(const Light& l, const Vec3f& p, const Vec3f& n = {0.0f, 1.0f, 0.0f}) {
  return evaluateLight(l, p, n);
}

TEST(LightAttenuation, RangeWindowMatchesKhrFormula) {
  for (double range : {1.0, 2.5, 10.0, 100.0}) {
    for (double d : {0.05, 0.3, 0.7, 1.0, 2.0, 5.0, 9.5, 30.0, 150.0}) {
      const double ratio = d / range;
      const double want = std::clamp(1.0 - ratio * ratio * ratio * ratio, 0.0, 1.0) / (d * d);
      const float got = rangeAttenuation(float(d * d), float(range));
      // Near d = range, 1 - x^4 cancels: the float error is ~1e-7 absolute in the window, over d^2.
      expectClose(got, want, kRel, 4e-7 / (d * d),
                  "range " + std::to_string(range) + " d " + std::to_string(d));
      if (d >= range) {
        EXPECT_EQ(got, 0.0f) << "beyond the range the window is exactly 0";
      }
    }
  }
}

TEST(LightAttenuation, RangeZeroOrInfiniteIsInverseSquare) {
  for (float range : {0.0f, std::numeric_limits<float>::infinity()}) {
    for (double d : {0.01, 0.5, 1.0, 3.0, 1000.0}) {
      expectClose(rangeAttenuation(float(d * d), range), 1.0 / (d * d), kRel, 0.0, "inverse square");
    }
  }
  // At the light: finite, 1 / kMinLightDistanceSquared.
  EXPECT_EQ(rangeAttenuation(0.0f, 0.0f), 1.0f / kMinLightDistanceSquared);
  EXPECT_EQ(rangeAttenuation(0.0f, 5.0f), 1.0f / kMinLightDistanceSquared);
}

TEST(LightAttenuation, PolynomialMatchesOpenGLFormula) {
  const double k[][3] = {{1, 0, 0}, {1, 0.5, 0}, {0.2, 0.1, 0.05}, {0, 0, 1}, {2, 0.7, 0.3}};
  for (const auto& c : k) {
    for (double d : {0.25, 1.0, 3.0, 17.0}) {
      const double want = 1.0 / (c[0] + c[1] * d + c[2] * d * d);
      expectClose(polynomialAttenuation(float(d), float(c[0]), float(c[1]), float(c[2])), want, kRel, 0.0,
                  "polynomial");
    }
  }
  EXPECT_EQ(polynomialAttenuation(12.0f, 1.0f, 0.0f, 0.0f), 1.0f);  // GL's default: no attenuation
}

TEST(LightTypes, DirectionalComesFromOppositeItsDirection) {
  const Light l = Light::makeDirectional({1.0f, -2.0f, 0.5f}, {0.9f, 0.8f, 0.7f}, 3.0f);
  const LightSample<float> s = at(l, {5.0f, 6.0f, 7.0f});
  expectClose3(s.direction, test::unitD({-1.0, 2.0, -0.5}), kRel, 1e-7, "L");
  expectClose3(s.radiance, {2.7, 2.4, 2.1}, kRel, 0.0, "radiance");
  EXPECT_EQ(s.attenuation, 1.0f);
  EXPECT_FALSE(s.ambient);
}

TEST(LightTypes, PointLightDirectionAndInverseSquareRadiance) {
  const Vec3f light{1.0f, 4.0f, -2.0f};
  const Light l = Light::makePoint(light, {1.0f, 0.5f, 0.25f}, 20.0f);
  for (const Vec3f p : {Vec3f{0, 0, 0}, Vec3f{3, 1, 2}, Vec3f{-5, 10, 0.5f}}) {
    const Vec3d toLight = toDouble(light) - toDouble(p);
    const double d2 = dot(toLight, toLight);
    const LightSample<float> s = at(l, p);
    expectClose3(s.direction, test::unitD(toLight), kRel, 1e-7, "L");
    expectClose(s.attenuation, 1.0 / d2, kRel, 0.0, "attenuation");
    expectClose3(s.radiance, Vec3d{20.0, 10.0, 5.0} / d2, kRel, 0.0, "radiance");
  }
  // With a range: the smooth window; beyond it, nothing.
  const Light ranged = Light::makePoint(light, {1, 1, 1}, 1.0f, 5.0f);
  const double d = 3.0, ratio = d / 5.0;
  expectClose(at(ranged, light - Vec3f{0, 3, 0}).attenuation, (1 - std::pow(ratio, 4)) / (d * d), kRel, 1e-8,
              "ranged");
  EXPECT_EQ(at(ranged, light - Vec3f{0, 6, 0}).attenuation, 0.0f);
  // At the light itself: L is zero, nothing is NaN.
  const LightSample<float> onLight = at(l, light);
  EXPECT_EQ(onLight.direction, Vec3f(0.0f));
  EXPECT_TRUE(std::isfinite(onLight.radiance.x));
}

TEST(LightTypes, PointLightWithPolynomialAttenuation) {
  const Light l = Light::makePoint({0, 0, 0}, {1, 1, 1}).withPolynomialAttenuation(1.0f, 0.25f, 0.125f);
  const double d = std::sqrt(1.0 + 4.0 + 4.0);  // (1, 2, 2): d = 3
  expectClose(at(l, {1, 2, 2}).attenuation, 1.0 / (1.0 + 0.25 * d + 0.125 * d * d), kRel, 0.0, "polynomial");
}

// A point at `angle` radians from the spot's axis, `distance` from the light.
Vec3f onCone(const Light& l, double angle, double distance) {
  const Vec3d axis = test::unitD(toDouble(l.direction));
  const Vec3d other = std::fabs(axis.z) > 0.9 ? Vec3d{1.0, 0.0, 0.0} : Vec3d{0.0, 0.0, 1.0};
  const Vec3d side = test::unitD(cross(axis, other));
  return Vec3f(toDouble(l.position) + (axis * std::cos(angle) + side * std::sin(angle)) * distance);
}

TEST(LightSpot, SmoothConeInsideOutsideAndBetween) {
  const double inner = 0.3, outer = 0.6;
  const Light l = Light::makeSpot({1, 2, 3}, {0, -1, 0.2f}, float(inner), float(outer), {1, 1, 1}, 1.0f);
  const double cosI = std::cos(inner), cosO = std::cos(outer);
  const auto cone = [&](double angle) {
    const Vec3f p = onCone(l, angle, 2.0);
    const Vec3d toP = toDouble(p) - toDouble(l.position);
    return at(l, p).attenuation * float(dot(toP, toP));  // the cone factor alone
  };
  EXPECT_NEAR(cone(0.0), 1.0, 1e-6);           // on the axis
  EXPECT_NEAR(cone(inner - 0.01), 1.0, 1e-6);  // inside the inner cone
  EXPECT_NEAR(cone(inner), 1.0, 1e-4);         // at the inner edge (rounding of the positions)
  EXPECT_NEAR(cone(outer), 0.0, 1e-4);         // at the outer edge
  EXPECT_EQ(at(l, onCone(l, outer + 0.01, 2.0)).attenuation, 0.0f);  // outside: exactly dark
  EXPECT_EQ(at(l, onCone(l, 2.0, 2.0)).attenuation, 0.0f);           // behind the light
  for (double angle : {0.35, 0.45, 0.55}) {
    const double a = std::clamp((std::cos(angle) - cosO) / (cosI - cosO), 0.0, 1.0);
    expectClose(cone(angle), a * a, 1e-5, 2e-6, "between the cones at " + std::to_string(angle));
  }
  // The factor falls monotonically from the inner to the outer edge.
  float previous = 2.0f;
  for (double angle = inner; angle <= outer; angle += 0.01) {
    const float c = cone(angle);
    EXPECT_LE(c, previous);
    previous = c;
  }
}

TEST(LightSpot, SmoothFactorFormula) {
  // KHR_lights_punctual's scale / offset form, with its 0.001 floor on the cosine difference.
  const float cosI = 0.9f, cosO = 0.8f;
  for (float cd : {0.75f, 0.8f, 0.82f, 0.85f, 0.88f, 0.9f, 0.95f}) {
    const double scale = 1.0 / std::max(0.001, double(cosI) - double(cosO));
    const double a = std::clamp(double(cd) * scale - double(cosO) * scale, 0.0, 1.0);
    expectClose(smoothSpotFactor(cd, cosI, cosO), a * a, 1e-5, 1e-6, "cd " + std::to_string(cd));
  }
  // Inner == outer (allowed by the formula): a hard edge over a 0.001 cosine ramp.
  EXPECT_EQ(smoothSpotFactor(0.95f, 0.9f, 0.9f), 1.0f);
  EXPECT_EQ(smoothSpotFactor(0.85f, 0.9f, 0.9f), 0.0f);
}

TEST(LightSpot, OpenGLExponentCone) {
  const Light l =
      Light::makeSpot({0, 0, 0}, {0, 0, -1}, 0.0f, float(kPi / 6), {1, 1, 1}).withSpotExponent(8.0f);
  for (double angle : {0.0, 0.2, 0.4, 0.5}) {
    const Vec3f p = onCone(l, angle, 1.0);
    expectClose(at(l, p).attenuation, std::pow(std::cos(angle), 8.0), 1e-5, 1e-7, "cos^8");
  }
  EXPECT_EQ(at(l, onCone(l, kPi / 6 + 0.01, 1.0)).attenuation, 0.0f);  // outside the cutoff
  // GL's 180-degree cutoff: no cone at all, even behind.
  Light wide = l;
  wide.outerConeAngle = float(kPi);
  EXPECT_EQ(at(wide, {0, 0, 1}).attenuation, 1.0f);
}

TEST(LightTypes, HemisphereBlendsSkyAndGroundByNormal) {
  const Vec3f sky{0.2f, 0.4f, 0.8f}, ground{0.3f, 0.2f, 0.1f};
  const Light l = Light::makeHemisphere({0, 2, 0}, sky, ground, 2.0f);
  const Vec3f p{1, 2, 3};
  EXPECT_TRUE(at(l, p).ambient);
  expectClose3(at(l, p, {0, 1, 0}).radiance, toDouble(sky) * 2.0, kRel, 0.0, "up: sky");
  expectClose3(at(l, p, {0, -1, 0}).radiance, toDouble(ground) * 2.0, kRel, 1e-7, "down: ground");
  expectClose3(at(l, p, {1, 0, 0}).radiance, (toDouble(sky) + toDouble(ground)), kRel, 1e-7,
               "sideways: mean");
  const Vec3d n = test::unitD({0.0, 0.6, 0.8});
  const double t = 0.5 + 0.5 * n.y;
  expectClose3(at(l, p, Vec3f(n)).radiance, (toDouble(ground) + (toDouble(sky) - toDouble(ground)) * t) * 2.0,
               kRel, 1e-7, "tilted");
}

TEST(LightTypes, AmbientIsConstantAndDirectionless) {
  const Light l = Light::makeAmbient({0.1f, 0.2f, 0.3f}, 2.0f);
  const LightSample<float> s = at(l, {4, 5, 6}, {0, 0, 1});
  EXPECT_TRUE(s.ambient);
  EXPECT_EQ(s.direction, Vec3f(0, 0, 1));
  expectClose3(s.radiance, {0.2, 0.4, 0.6}, kRel, 0.0, "ambient");
}

TEST(LightList, HoldsUpToSixteenLightsAndValidates) {
  LightList list;
  for (int i = 0; i < kMaxLights; ++i) list.add(Light::makeAmbient({0.1f, 0.1f, 0.1f}));
  EXPECT_EQ(list.size(), kMaxLights);
  expectError(
      [&] {
        list.add(Light::makeAmbient({0.1f, 0.1f, 0.1f}));
      },
      ErrorCode::LimitExceeded, "kMaxLights");
  list.clear();
  EXPECT_TRUE(list.empty());
  expectError(
      [&] {
        list.add(Light::makeDirectional({0, 0, 0}, {1, 1, 1}));
      },
      ErrorCode::InvalidArgument, "zero vector");
  expectError(
      [&] {
        list.add(Light::makePoint({0, 0, 0}, {1, 1, 1}, -1.0f));
      },
      ErrorCode::InvalidArgument, "intensity");
  expectError(
      [&] {
        list.add(Light::makePoint({0, 0, 0}, {1, 1, 1}, 1.0f, -2.0f));
      },
      ErrorCode::InvalidArgument, "range");
  expectError(
      [&] {
        list.add(Light::makeSpot({0, 0, 0}, {0, 0, -1}, 0.5f, 0.4f, {1, 1, 1}));
      },
      ErrorCode::InvalidArgument, "cone angles");
  expectError(
      [&] {
        list.add(Light::makePoint({0, 0, 0}, {1, 1, 1}).withPolynomialAttenuation(0, 0, 0));
      },
      ErrorCode::InvalidArgument, "all zero");
  expectError(
      [&] {
        list.add(Light::makePoint({0, std::nanf(""), 0}, {1, 1, 1}));
      },
      ErrorCode::InvalidArgument, "position");
  EXPECT_TRUE(list.empty());
}

}  // namespace
}  // namespace tessera::shading
