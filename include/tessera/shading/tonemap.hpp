// From scene-linear radiance to display values, lane-generic: exposure, tone curves, sRGB encoding.
//
//   float exposureFromEv100(ev100)      1 / (1.2 * 2^ev100): the photometric exposure of a camera at
//                                       EV100 (Lagarde & de Rousiers, "Moving Frostbite to PBR", 2014);
//                                       ev100 = 0 is 1 / 1.2. Scalar, computed once per frame.
//   Vec3<F> applyExposure(c, exposure)  c * exposure
//   Vec3<F> toneMapReinhard(c)          c / (1 + c) per channel
//   Vec3<F> toneMapAces(c)              Narkowicz's fit of the ACES RRT+ODT (2015):
//                                       clamp(c (2.51 c + 0.03) / (c (2.43 c + 0.59) + 0.14), 0, 1)
//   F / Vec3<F> linearToSrgb(c)         the sRGB OETF (IEC 61966-2-1) on clamp(c, 0, 1):
//                                       12.92 c for c <= 0.0031308, else 1.055 c^(1/2.4) - 0.055
//   F / Vec3<F> srgbToLinear(c)         its inverse: c / 12.92 for c <= 0.04045, else ((c + 0.055)
//   / 1.055)^2.4
//
// The colour targets store what the shader writes (RGBA8 UNorm quantises [0, 1]), so a shader that
// lights in linear space ends with linearToSrgb(toneMap(applyExposure(c, e))). Powers are tessera::pow
// (deterministic, <= 1e-6 relative), so the bits are the same at every lane width and on every CPU.
// NaN channels come out as 0 (the clamps are comparisons).
#pragma once

#include <tessera/math/functions.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/simd/lanes.hpp>

namespace tessera::shading {

inline float exposureFromEv100(float ev100) { return 1.0f / (1.2f * tessera::exp2(ev100)); }

template <class F> Vec3<F> applyExposure(const Vec3<F>& c, float exposure) { return c * F(exposure); }

template <class F> Vec3<F> toneMapReinhard(const Vec3<F>& c) {
  const F one(1.0f);
  return {c.x / (one + c.x), c.y / (one + c.y), c.z / (one + c.z)};
}

namespace detail {
template <class F> F aces(F x) {
  const F v = (x * (F(2.51f) * x + F(0.03f))) / (x * (F(2.43f) * x + F(0.59f)) + F(0.14f));
  return simd::clamp(v, F(0.0f), F(1.0f));
}
}  // namespace detail

template <class F> Vec3<F> toneMapAces(const Vec3<F>& c) {
  return {detail::aces(c.x), detail::aces(c.y), detail::aces(c.z)};
}

template <class F> F linearToSrgb(F c) {
  const F x = simd::clamp(c, F(0.0f), F(1.0f));  // NaN -> 0: clamp = min(max(NaN, 0), 1)
  const F curve = F(1.055f) * tessera::pow(x, F(1.0f / 2.4f)) - F(0.055f);
  return simd::select(x <= F(0.0031308f), x * F(12.92f), curve);
}
template <class F> Vec3<F> linearToSrgb(const Vec3<F>& c) {
  return {linearToSrgb(c.x), linearToSrgb(c.y), linearToSrgb(c.z)};
}

template <class F> F srgbToLinear(F c) {
  const F x = simd::clamp(c, F(0.0f), F(1.0f));
  const F curve = tessera::pow((x + F(0.055f)) / F(1.055f), F(2.4f));
  return simd::select(x <= F(0.04045f), x / F(12.92f), curve);
}
template <class F> Vec3<F> srgbToLinear(const Vec3<F>& c) {
  return {srgbToLinear(c.x), srgbToLinear(c.y), srgbToLinear(c.z)};
}

}  // namespace tessera::shading
