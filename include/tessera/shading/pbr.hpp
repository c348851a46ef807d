// The glTF 2.0 metallic-roughness BRDF (glTF 2.0 specification, Appendix B), lane-generic, and the
// direct-lighting loop over a LightList (lights.hpp).
//
//   PbrSurface<F>{baseColor, metallic, roughness}  per-lane material inputs (factors times textures)
//   F ggxDistribution(NdotH, alpha)                 D: Trowbridge-Reitz / GGX
//   F smithVisibility(NdotL, NdotV, HdotL, HdotV, alpha)  V: Smith joint, height-correlated, G / (4 |N.L|
//   |N.V|) F schlickWeight(VdotH)                          (1 - |V.H|)^5 Vec3<F>
//   metallicRoughnessBrdf(surface, N, V, L) f(V, L), the BRDF value (per steradian, without N . L) Vec3<F>
//   shadePbr(surface, lights, P, N, V, occlusion)  sum over lights of f * radiance * max(N.L, 0)
//
// Appendix B's structure, implemented as written (not the single-lobe approximation with
// c_diff = mix(baseColor, 0, metallic) that follows it; both agree at metallic 0 and 1):
//   alpha           = roughness^2
//   specular_brdf   = V * D (Heaviside(N.H) in D, Heaviside(H.L), Heaviside(H.V) in V)
//   diffuse_brdf    = baseColor / pi
//   metal_brdf      = conductor_fresnel(f0 = baseColor, specular_brdf)
//                   = specular_brdf * (baseColor + (1 - baseColor) * (1 - |V.H|)^5)
//   dielectric_brdf = fresnel_mix(ior = 1.5, diffuse_brdf, specular_brdf)
//                   = mix(diffuse_brdf, specular_brdf, f0 + (1 - f0) * (1 - |V.H|)^5), f0 = ((1 - ior) / (1 +
//                   ior))^2
//   material        = mix(dielectric_brdf, metal_brdf, metallic)
//   D = alpha^2 Heaviside(N.H) / (pi ((N.H)^2 (alpha^2 - 1) + 1)^2)
//   V = Heaviside(H.L) Heaviside(H.V) /
//       ((|N.L| + sqrt(alpha^2 + (1 - alpha^2) (N.L)^2)) (|N.V| + sqrt(alpha^2 + (1 - alpha^2) (N.V)^2)))
//
// Guards (documented departures, so every input gives a finite result): alpha is clamped to at least
// kMinPbrAlpha (a perfect mirror lit by a point light is a delta, D = 0/0 at N.H = 1); a lane where
// N . L <= 0 gets no light in shadePbr (f is finite there and multiplied by 0); a lane with L = -V
// (H = 0/0) gets no specular.
// metallic and roughness are clamped to [0, 1] as glTF requires of the texture-times-factor values.
//
// Ambient and hemisphere lights are not part of glTF: shadePbr lets them light the diffuse part,
// (1 - metallic) * baseColor * radiance * occlusion (no specular, no 1/pi: their radiance is taken as
// what a white Lambertian surface would reflect). Occlusion (glTF occlusionTexture) applies to them
// only, as the glTF spec says it affects indirect light; emission is added by the caller
// (applyEmissive). pi is the float nearest pi.
#pragma once

#include <numbers>

#include <tessera/math/functions.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/shading/lights.hpp>
#include <tessera/simd/lanes.hpp>

namespace tessera::shading {

constexpr float kPbrPi = std::numbers::pi_v<float>;
constexpr float kMinPbrAlpha = 1e-3f;  // alpha^2 >= 1e-6: D <= 3.2e5 at the peak
constexpr float kDefaultIor = 1.5f;    // glTF's dielectric, f0 = 0.04

template <class F> struct PbrSurface {
  Vec3<F> baseColor;  // linear RGB (sRGB texels decoded)
  F metallic;         // 0 dielectric .. 1 metal
  F roughness;        // perceptual; alpha = roughness^2
};

template <class F> F ggxDistribution(F NdotH, F alpha) {
  const F a2 = alpha * alpha;
  // (N.H)^2 (a2 - 1) + 1 regrouped as (1 - N.H)(1 + N.H) + (N.H)^2 a2: the same value, but without
  // the cancellation of the written form near the peak (N.H -> 1, where it leaves a2 with the rounding
  // error of a2 - 1, 4e-5 relative in D at alpha 0.04).
  const F t = (F(1.0f) - NdotH) * (F(1.0f) + NdotH) + NdotH * NdotH * a2;
  const F d = a2 / (F(kPbrPi) * t * t);
  return simd::select(NdotH > F(0.0f), d, F(0.0f));
}

template <class F> F smithVisibility(F NdotL, F NdotV, F HdotL, F HdotV, F alpha) {
  const F a2 = alpha * alpha;
  const F oneMinusA2 = F(1.0f) - a2;
  const F l = simd::abs(NdotL) + simd::sqrt(a2 + oneMinusA2 * (NdotL * NdotL));
  const F v = simd::abs(NdotV) + simd::sqrt(a2 + oneMinusA2 * (NdotV * NdotV));
  const F vis = F(1.0f) / (l * v);
  return simd::select(HdotL > F(0.0f), simd::select(HdotV > F(0.0f), vis, F(0.0f)), F(0.0f));
}

template <class F> F schlickWeight(F VdotH) {
  const F k = F(1.0f) - simd::abs(VdotH);
  const F k2 = k * k;
  return k2 * k2 * k;
}

// f0 + (1 - f0) w, per channel.
template <class F> Vec3<F> schlickFresnel(const Vec3<F>& f0, F w) { return f0 + (Vec3<F>(F(1.0f)) - f0) * w; }

template <class F>
Vec3<F> metallicRoughnessBrdf(const PbrSurface<F>& s, const Vec3<F>& N, const Vec3<F>& V, const Vec3<F>& L,
                              float ior = kDefaultIor) {
  const F metallic = simd::clamp(s.metallic, F(0.0f), F(1.0f));
  const F roughness = simd::clamp(s.roughness, F(0.0f), F(1.0f));
  const F alpha = simd::max(roughness * roughness, F(kMinPbrAlpha));
  const Vec3<F> H = normalize(L + V);
  const F NdotL = dot(N, L), NdotV = dot(N, V), NdotH = dot(N, H), HdotL = dot(H, L), HdotV = dot(H, V);
  // A NaN H (L = -V) fails every comparison below, so D, V and the specular lobe are 0 there.
  const F specular = smithVisibility(NdotL, NdotV, HdotL, HdotV, alpha) * ggxDistribution(NdotH, alpha);
  const F specularOk = simd::select(simd::isNan(specular), F(0.0f), specular);
  const F w = simd::select(simd::isNan(HdotV), F(0.0f), schlickWeight(HdotV));

  const Vec3<F> diffuse = s.baseColor * F(1.0f / kPbrPi);
  const Vec3<F> specularBrdf(specularOk);
  const float r = (1.0f - ior) / (1.0f + ior);
  const F dielectricFresnel = F(r * r) + (F(1.0f) - F(r * r)) * w;
  const Vec3<F> dielectric = mix(diffuse, specularBrdf, dielectricFresnel);
  const Vec3<F> metal = specularBrdf * schlickFresnel(s.baseColor, w);
  // (1 - m) a + m b rather than a + (b - a) m: metallic 1 is then exactly the metal lobe, 0 exactly the
  // dielectric one.
  return dielectric * (F(1.0f) - metallic) + metal * metallic;
}

template <class F>
Vec3<F> shadePbr(const PbrSurface<F>& s, const LightList& lights, const Vec3<F>& P, const Vec3<F>& N,
                 const Vec3<F>& V, F occlusion = F(1.0f)) {
  Vec3<F> colour(F(0.0f));
  const F diffuseWeight = F(1.0f) - simd::clamp(s.metallic, F(0.0f), F(1.0f));
  for (const Light& light : lights) {
    const LightSample<F> ls = evaluateLight(light, P, N);
    if (ls.ambient) {
      colour = colour + s.baseColor * ls.radiance * (diffuseWeight * occlusion);
      continue;
    }
    const F NdotL = dot(N, ls.direction);
    const Vec3<F> f = metallicRoughnessBrdf(s, N, V, ls.direction);
    const F lit = simd::select(NdotL > F(0.0f), NdotL, F(0.0f));
    colour = colour + f * ls.radiance * lit;
  }
  return colour;
}

// glTF occlusionTexture: 1 + strength * (occlusion - 1), the factor for indirect (ambient) light.
template <class F> F applyOcclusionStrength(F occlusion, float strength) {
  return F(1.0f) + F(strength) * (occlusion - F(1.0f));
}

// glTF emission: colour + emissiveFactor * emissiveTexture * strength (KHR_materials_emissive_strength).
template <class F>
Vec3<F> applyEmissive(const Vec3<F>& colour, const Vec3<F>& emissive, float strength = 1.0f) {
  return colour + emissive * F(strength);
}

}  // namespace tessera::shading
