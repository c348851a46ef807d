// Light sources for shaders: what arrives at a surface point from each light, lane-generic.
//
// A Light is a plain description (uniform data, one per light); evaluateLight(light, P, N) gives, for
// a surface point P with unit normal N (lanes of F = float or simd::Float<N>), the unit direction L
// from P towards the light and the incident radiance (colour * intensity * distance attenuation *
// cone factor). The reflection models (reflection.hpp, materials.hpp, pbr.hpp) turn that into
// outgoing colour. A LightList holds up to kMaxLights lights for one draw.
//
//   Light::makeAmbient(colour)                         constant light from everywhere
//   Light::makeDirectional(direction, colour)           a sun: `direction` is where the light travels
//   Light::makePoint(position, colour, intensity, range)  KHR_lights_punctual point light
//   Light::makeSpot(position, direction, inner, outer, colour, intensity, range)
//   Light::makeHemisphere(up, sky, ground)              sky / ground colour blended by N . up
//   Light::withPolynomialAttenuation(kc, kl, kq)        OpenGL's 1 / (kc + kl d + kq d^2) instead
//   Light::withSpotExponent(e)                           OpenGL's cos^e cone inside the outer angle
//   LightSample<F> evaluateLight(const Light&, const Vec3<F>& P, const Vec3<F>& N)
//
// Conventions: all positions and directions in one space of the caller's choosing (world or eye);
// directions need not be unit length (they are normalised here, in float). Colours are linear RGB.
// Units follow KHR_lights_punctual when its laws are used: intensity in candela (point, spot) or lux
// (directional), so the radiance returned is in those units times the colour.
//
// Distance attenuation at distance d from a point or spot light:
//   DistanceFalloff::Range (the default, KHR_lights_punctual): range > 0 and finite:
//     clamp(1 - (d / range)^4, 0, 1) / d^2 (the extension's recommended smooth window); range 0 or
//     +inf: 1 / d^2. d^2 is clamped to at least kMinLightDistanceSquared so that P at the light gives a
//     large finite value instead of infinity or NaN.
//   DistanceFalloff::Polynomial (OpenGL fixed function, section 2.14.1 of the 2.1 spec):
//     1 / (kc + kl d + kq d^2); the defaults (1, 0, 0) are no attenuation.
// Spot cones: cd = dot(axis, -L), the cosine between the spot's axis and the ray from the light to P.
//   ConeFalloff::Smooth (KHR_lights_punctual): scale = 1 / max(0.001, cos(inner) - cos(outer)),
//     offset = -cos(outer) * scale, factor = clamp(cd * scale + offset, 0, 1)^2: 1 inside the inner
//     cone, 0 outside the outer one, a smooth ramp between.
//   ConeFalloff::Exponent (OpenGL): cd^e inside the outer cone (GL_SPOT_CUTOFF), 0 outside; an outer
//     angle of exactly pi (GL's 180 degrees) means no cone at all (factor 1, as GL says).
// Ambient and hemisphere lights have no direction: LightSample::ambient is set, L is N, and their
// radiance is meant to light the diffuse (or ambient) colour only, without N . L and without specular.
// Hemisphere: colour = mix(ground, sky, 0.5 + 0.5 * dot(N, normalize(up))) * intensity.
//
// Determinism: per-lane IEEE single-precision operations only (sqrt, +, *, /, comparisons), cone
// cosines from tessera::cos(double) (fdlibm kernels, no libm), exponents through tessera::pow; so a
// lane gives the same bits at every width and on every CPU.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include <tessera/core/error.hpp>
#include <tessera/math/functions.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/simd/lanes.hpp>

namespace tessera::shading {

constexpr int kMaxLights = 16;  // capacity of a LightList
// d^2 floor of the inverse-square laws: a point exactly at a light gets 1e8 * intensity, not inf.
constexpr float kMinLightDistanceSquared = 1e-8f;

enum class LightType : uint8_t { Ambient, Directional, Point, Spot, Hemisphere };
enum class DistanceFalloff : uint8_t { Range, Polynomial };
enum class ConeFalloff : uint8_t { Smooth, Exponent };

struct Light {
  LightType type = LightType::Directional;
  Vec3f color{1.0f, 1.0f, 1.0f};  // linear RGB; Hemisphere: the sky colour
  float intensity = 1.0f;
  Vec3f position{0.0f, 0.0f, 0.0f};     // Point, Spot
  Vec3f direction{0.0f, 0.0f, -1.0f};   // Directional, Spot: where the light travels; Hemisphere: up
  Vec3f groundColor{0.0f, 0.0f, 0.0f};  // Hemisphere: the colour seen by normals pointing away from up

  DistanceFalloff falloff = DistanceFalloff::Range;
  float range = 0.0f;  // Range: 0 or +inf is pure inverse square
  float constantAttenuation = 1.0f, linearAttenuation = 0.0f, quadraticAttenuation = 0.0f;  // Polynomial

  ConeFalloff cone = ConeFalloff::Smooth;
  float innerConeAngle = 0.0f;                           // radians from the axis, Smooth only
  float outerConeAngle = float(std::numbers::pi / 4.0);  // radians from the axis
  float spotExponent = 0.0f;                             // Exponent only

  // Fixed-function extras (materials.hpp), ignored by the PBR model: the light's ambient colour a_cl
  // (scaled by attenuation and cone, not by intensity) and its specular colour s_cl as a factor of
  // color * intensity (white: the specular light is the diffuse light, OpenGL's light 0 default).
  Vec3f ambient{0.0f, 0.0f, 0.0f};
  Vec3f specular{1.0f, 1.0f, 1.0f};

  static Light makeAmbient(const Vec3f& color, float intensity = 1.0f) {
    Light l;
    l.type = LightType::Ambient;
    l.color = color;
    l.intensity = intensity;
    return l;
  }
  static Light makeDirectional(const Vec3f& direction, const Vec3f& color, float intensity = 1.0f) {
    Light l;
    l.type = LightType::Directional;
    l.direction = direction;
    l.color = color;
    l.intensity = intensity;
    return l;
  }
  static Light makePoint(const Vec3f& position, const Vec3f& color, float intensity = 1.0f,
                         float range = 0.0f) {
    Light l;
    l.type = LightType::Point;
    l.position = position;
    l.color = color;
    l.intensity = intensity;
    l.range = range;
    return l;
  }
  static Light makeSpot(const Vec3f& position, const Vec3f& direction, float innerConeAngle,
                        float outerConeAngle, const Vec3f& color, float intensity = 1.0f,
                        float range = 0.0f) {
    Light l = makePoint(position, color, intensity, range);
    l.type = LightType::Spot;
    l.direction = direction;
    l.innerConeAngle = innerConeAngle;
    l.outerConeAngle = outerConeAngle;
    return l;
  }
  static Light makeHemisphere(const Vec3f& up, const Vec3f& skyColor, const Vec3f& groundColor,
                              float intensity = 1.0f) {
    Light l;
    l.type = LightType::Hemisphere;
    l.direction = up;
    l.color = skyColor;
    l.groundColor = groundColor;
    l.intensity = intensity;
    return l;
  }
  Light withPolynomialAttenuation(float kc, float kl, float kq) const {
    Light l = *this;
    l.falloff = DistanceFalloff::Polynomial;
    l.constantAttenuation = kc;
    l.linearAttenuation = kl;
    l.quadraticAttenuation = kq;
    return l;
  }
  Light withSpotExponent(float exponent) const {
    Light l = *this;
    l.cone = ConeFalloff::Exponent;
    l.spotExponent = exponent;
    return l;
  }

  // Throws tessera::Error(InvalidArgument) naming the field: an enum out of range, a NaN anywhere, a
  // negative intensity, range or attenuation coefficient, all three coefficients zero, a zero
  // direction (directional, spot, hemisphere), cone angles outside 0 <= inner < outer <= pi/2 (Smooth;
  // Exponent: 0 <= outer <= pi/2 or outer == pi) or a negative spot exponent.
  void validate() const;
};

// What one light delivers at a point.
template <class F> struct LightSample {
  Vec3<F> direction;     // L: unit, from P towards the light (N for ambient kinds)
  Vec3<F> radiance;      // color * intensity * attenuation
  F attenuation;         // distance attenuation times cone factor (1 for directional, ambient, hemisphere)
  bool ambient = false;  // Ambient or Hemisphere: light the diffuse colour only, without N . L
};

// Up to kMaxLights lights, in the order added.
class LightList {
 public:
  LightList() = default;
  // Validates the light (Light::validate) and appends it; throws LimitExceeded when full.
  void add(const Light& light) {
    light.validate();
    if (count_ >= kMaxLights) {
      throw Error(ErrorCode::LimitExceeded,
                  "LightList::add: already " + std::to_string(kMaxLights) + " lights (kMaxLights)");
    }
    lights_[size_t(count_++)] = light;
  }
  void clear() { count_ = 0; }
  int size() const { return count_; }
  bool empty() const { return count_ == 0; }
  const Light& operator[](int i) const { return lights_[size_t(i)]; }
  const Light* begin() const { return lights_.data(); }
  const Light* end() const { return lights_.data() + count_; }

 private:
  std::array<Light, kMaxLights> lights_{};
  int count_ = 0;
};

// ---- attenuation laws, usable on their own ---------------------------------------------------------------

// KHR_lights_punctual: clamp(1 - (d/range)^4, 0, 1) / d^2, or 1 / d^2 for range 0 or +inf; from d^2.
template <class F> F rangeAttenuation(F distanceSquared, float range) {
  const F d2 = simd::max(distanceSquared, F(kMinLightDistanceSquared));
  const F inverseSquare = F(1.0f) / d2;
  if (!(range > 0.0f) || std::isinf(range)) return inverseSquare;
  const F ratio2 = distanceSquared / F(range * range);  // (d / range)^2
  const F window = simd::clamp(F(1.0f) - ratio2 * ratio2, F(0.0f), F(1.0f));
  return window * inverseSquare;
}

// OpenGL: 1 / (kc + kl d + kq d^2).
template <class F> F polynomialAttenuation(F distance, float kc, float kl, float kq) {
  return F(1.0f) / (F(kc) + F(kl) * distance + F(kq) * (distance * distance));
}

// KHR_lights_punctual's smooth cone from cd = cos(angle to the axis) and the cone cosines.
template <class F> F smoothSpotFactor(F cd, float cosInner, float cosOuter) {
  const float scale = 1.0f / simd::max(0.001f, cosInner - cosOuter);
  const float offset = -cosOuter * scale;
  const F a = simd::clamp(cd * F(scale) + F(offset), F(0.0f), F(1.0f));
  return a * a;
}

// OpenGL: cd^exponent where cd >= cos(cutoff), else 0.
template <class F> F exponentSpotFactor(F cd, float cosCutoff, float exponent) {
  const F inside = simd::select(cd >= F(cosCutoff), F(1.0f), F(0.0f));
  return inside * tessera::pow(simd::max(cd, F(0.0f)), F(exponent));
}

namespace detail {
template <class F> Vec3<F> splat(const Vec3f& v) { return {F(v.x), F(v.y), F(v.z)}; }
inline Vec3f unit(const Vec3f& v) { return v / length(v); }
inline float cosOf(float radians) { return float(tessera::cos(double(radians))); }

// Distance attenuation of a point or spot light from the squared distance.
template <class F> F distanceAttenuation(const Light& light, F distanceSquared) {
  if (light.falloff == DistanceFalloff::Range) return rangeAttenuation(distanceSquared, light.range);
  return polynomialAttenuation(simd::sqrt(distanceSquared), light.constantAttenuation,
                               light.linearAttenuation, light.quadraticAttenuation);
}

template <class F> F coneFactor(const Light& light, F cd) {
  if (light.cone == ConeFalloff::Smooth) {
    return smoothSpotFactor(cd, cosOf(light.innerConeAngle), cosOf(light.outerConeAngle));
  }
  if (light.outerConeAngle == float(std::numbers::pi)) return F(1.0f);  // GL: a cutoff of 180 is no cone
  return exponentSpotFactor(cd, cosOf(light.outerConeAngle), light.spotExponent);
}
}  // namespace detail

// The light's direction and radiance at P (normal N, unit; used by hemisphere lights and as L for the
// ambient kinds). See the header comment for every law.
template <class F> LightSample<F> evaluateLight(const Light& light, const Vec3<F>& P, const Vec3<F>& N) {
  using detail::splat;
  LightSample<F> s;
  const Vec3<F> color = splat<F>(light.color * light.intensity);
  switch (light.type) {
    case LightType::Ambient:
      s.direction = N;
      s.attenuation = F(1.0f);
      s.radiance = color;
      s.ambient = true;
      return s;
    case LightType::Hemisphere: {
      const F up = dot(N, splat<F>(detail::unit(light.direction)));
      const F t = F(0.5f) + F(0.5f) * up;
      s.direction = N;
      s.attenuation = F(1.0f);
      s.radiance = mix(splat<F>(light.groundColor * light.intensity), color, t);
      s.ambient = true;
      return s;
    }
    case LightType::Directional:
      s.direction = splat<F>(-detail::unit(light.direction));
      s.attenuation = F(1.0f);
      s.radiance = color;
      return s;
    case LightType::Point:
    case LightType::Spot: {
      const Vec3<F> toLight = splat<F>(light.position) - P;
      const F d2 = dot(toLight, toLight);
      // At the light itself L is the zero vector (no N . L), never NaN.
      s.direction = toLight / simd::sqrt(simd::max(d2, F(kMinLightDistanceSquared)));
      F att = detail::distanceAttenuation(light, d2);
      if (light.type == LightType::Spot) {
        const F cd = -dot(splat<F>(detail::unit(light.direction)), s.direction);
        att = att * detail::coneFactor(light, cd);
      }
      s.attenuation = att;
      s.radiance = color * att;
      return s;
    }
  }
  return s;
}

// ---- validation
// --------------------------------------------------------------------------------------------
inline void Light::validate() const {
  const auto fail = [](const std::string& what) {
    throw Error(ErrorCode::InvalidArgument, "Light: " + what);
  };
  const auto finite3 = [](const Vec3f& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  };
  if (uint8_t(type) > uint8_t(LightType::Hemisphere))
    fail("type " + std::to_string(int(type)) + " is not a LightType");
  if (uint8_t(falloff) > uint8_t(DistanceFalloff::Polynomial)) fail("falloff is not a DistanceFalloff");
  if (uint8_t(cone) > uint8_t(ConeFalloff::Exponent)) fail("cone is not a ConeFalloff");
  if (!finite3(color) || !finite3(groundColor) || !finite3(ambient) || !finite3(specular)) {
    fail("a colour (color, groundColor, ambient or specular) is not finite");
  }
  if (!(intensity >= 0.0f) || std::isinf(intensity))
    fail("intensity " + std::to_string(intensity) + " is not in [0, inf)");
  if (!finite3(position)) fail("position is not finite");
  if (!finite3(direction)) fail("direction is not finite");
  const bool directed =
      type == LightType::Directional || type == LightType::Spot || type == LightType::Hemisphere;
  if (directed && dot(direction, direction) == 0.0f) fail("direction is the zero vector");
  if (!(range >= 0.0f)) fail("range " + std::to_string(range) + " is negative or NaN");
  if (!(constantAttenuation >= 0.0f) || !(linearAttenuation >= 0.0f) || !(quadraticAttenuation >= 0.0f) ||
      std::isinf(constantAttenuation) || std::isinf(linearAttenuation) || std::isinf(quadraticAttenuation)) {
    fail("an attenuation coefficient is negative, infinite or NaN");
  }
  if (falloff == DistanceFalloff::Polynomial &&
      constantAttenuation + linearAttenuation + quadraticAttenuation == 0.0f) {
    fail("constantAttenuation, linearAttenuation and quadraticAttenuation are all zero");
  }
  if (type == LightType::Spot) {
    constexpr float kHalfPi = float(std::numbers::pi / 2.0), kPi = float(std::numbers::pi);
    if (cone == ConeFalloff::Smooth) {
      if (!(innerConeAngle >= 0.0f && innerConeAngle < outerConeAngle && outerConeAngle <= kHalfPi)) {
        fail("cone angles inner " + std::to_string(innerConeAngle) + ", outer " +
             std::to_string(outerConeAngle) + " are not 0 <= inner < outer <= pi/2");
      }
    } else {
      if (!((outerConeAngle >= 0.0f && outerConeAngle <= kHalfPi) || outerConeAngle == kPi)) {
        fail("outerConeAngle " + std::to_string(outerConeAngle) + " is not in [0, pi/2] or pi");
      }
      if (!(spotExponent >= 0.0f) || std::isinf(spotExponent))
        fail("spotExponent is negative, infinite or NaN");
    }
  }
}

}  // namespace tessera::shading
