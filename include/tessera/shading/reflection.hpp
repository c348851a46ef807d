// The classic reflection terms, lane-generic: Lambert's diffuse cosine and the Phong and Blinn-Phong
// specular lobes, for unit vectors N (normal), L (towards the light) and V (towards the eye).
//
//   F lambert(N, L)                         max(N . L, 0)
//   F phong(N, L, V, shininess)             f * max(R . V, 0)^shininess, R = reflect(-L, N) = 2 (N . L) N - L
//   F blinnPhong(N, L, V, shininess)        f * max(N . H, 0)^shininess, H = normalize(L + V)
//   F specularTerm(model, N, L, V, shin.)   0 for Lambert, else one of the two above
//
// f is OpenGL's f_i (2.1 spec, section 2.14.1): 1 where N . L > 0, else 0, so a surface facing away
// from the light gets no highlight even when the lobe would reach round. x^0 is 1 (tessera::pow), as
// GL's (n . h)^0 with the default shininess 0. These are not energy-normalised (the fixed-function
// model is not); pbr.hpp has the physically based BRDF.
//
// Determinism: the powers are tessera::pow (deterministic, <= 1e-6 relative); the rest is
// element-wise float, so a lane gives the same bits at every width.
#pragma once

#include <cstdint>

#include <tessera/math/functions.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/simd/lanes.hpp>

namespace tessera::shading {

enum class ReflectionModel : uint8_t {
  Lambert,     // diffuse only
  Phong,       // (R . V)^shininess
  BlinnPhong,  // (N . H)^shininess, OpenGL fixed function's choice
};

template <class F> F lambert(const Vec3<F>& N, const Vec3<F>& L) { return simd::max(dot(N, L), F(0.0f)); }

// 1 where the light is in front of the surface (N . L > 0), else 0.
template <class F> F facing(const Vec3<F>& N, const Vec3<F>& L) {
  return simd::select(dot(N, L) > F(0.0f), F(1.0f), F(0.0f));
}

template <class F> F phong(const Vec3<F>& N, const Vec3<F>& L, const Vec3<F>& V, F shininess) {
  const Vec3<F> R = reflect(-L, N);
  return facing(N, L) * tessera::pow(simd::max(dot(R, V), F(0.0f)), shininess);
}

template <class F> F blinnPhong(const Vec3<F>& N, const Vec3<F>& L, const Vec3<F>& V, F shininess) {
  const Vec3<F> H = normalize(L + V);
  // L = -V makes H 0/0 = NaN: max(NaN, 0) is 0 (simd::max is a comparison), so that lane gets no lobe.
  return facing(N, L) * tessera::pow(simd::max(dot(N, H), F(0.0f)), shininess);
}

template <class F>
F specularTerm(ReflectionModel model, const Vec3<F>& N, const Vec3<F>& L, const Vec3<F>& V, F shininess) {
  switch (model) {
    case ReflectionModel::Lambert: return F(0.0f);
    case ReflectionModel::Phong: return phong(N, L, V, shininess);
    case ReflectionModel::BlinnPhong: return blinnPhong(N, L, V, shininess);
  }
  return F(0.0f);
}

}  // namespace tessera::shading
