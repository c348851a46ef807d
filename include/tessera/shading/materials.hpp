// The classic fixed-function material and lighting equation (OpenGL 2.1 spec, section 2.14.1),
// lane-generic, for a vertex shader (Gouraud) or a fragment shader (per-pixel Phong shading).
//
//   Material                       ambient, diffuse, specular, emissive colours, shininess, alpha,
//                                  and the ReflectionModel (Lambert, Phong, Blinn-Phong)
//   MaterialLanes<F>               the same with per-lane colours (textured or per-vertex materials);
//                                  MaterialLanes<F>::from(material) broadcasts one
//   Vec3<F> shadeFixedFunction(material, lights, sceneAmbient, P, N, V)
//                                  the lit colour (not clamped; alpha is the material's)
//
// The equation, summed over the LightList (lights.hpp), with N the unit normal, V the unit vector to
// the eye (the caller passes (0, 0, 1) in eye space for GL's non-local viewer), and per light i the
// LightSample's L_i and attenuation att_i (distance law times cone factor):
//   colour = e_m + a_m * a_scene
//          + sum_i att_i * (a_m * a_li + d_m * d_li * max(N . L_i, 0) + s_m * s_li * spec_i)
//   spec_i = specularTerm(model, N, L_i, V, shininess) (reflection.hpp; 0 for Lambert)
// where d_li = color_i * intensity_i and s_li = specular_i * color_i * intensity_i, a_li the light's
// ambient colour. Ambient and hemisphere lights add a_m times their radiance (they are GL's scene
// ambient made a light; a hemisphere gives a normal-dependent one).
// Two-sided lighting: flip N for back faces before calling (frequency.hpp, twoSidedNormal).
//
// The shading frequency is the caller's: call this in the vertex shader and interpolate the colour
// (Gouraud), or interpolate N and P and call it per fragment (Phong shading); frequency.hpp has the
// helpers and tests/shading_render_test.cpp shows both.
#pragma once

#include <tessera/math/vec.hpp>
#include <tessera/shading/lights.hpp>
#include <tessera/shading/reflection.hpp>
#include <tessera/simd/lanes.hpp>

namespace tessera::shading {

// OpenGL's material defaults (ambient 0.2, diffuse 0.8, no specular, no emission, shininess 0), with
// Blinn-Phong as GL evaluates it.
struct Material {
  Vec3f ambient{0.2f, 0.2f, 0.2f};
  Vec3f diffuse{0.8f, 0.8f, 0.8f};
  Vec3f specular{0.0f, 0.0f, 0.0f};
  Vec3f emissive{0.0f, 0.0f, 0.0f};
  float shininess = 0.0f;  // >= 0 (GL allows [0, 128]; any exponent works here)
  float alpha = 1.0f;      // GL takes alpha from the diffuse colour's
  ReflectionModel model = ReflectionModel::BlinnPhong;
};

// GL_LIGHT_MODEL_AMBIENT's default, the scene ambient a_scene.
inline constexpr Vec3f kDefaultSceneAmbient{0.2f, 0.2f, 0.2f};

template <class F> struct MaterialLanes {
  Vec3<F> ambient, diffuse, specular, emissive;
  F shininess;
  ReflectionModel model = ReflectionModel::BlinnPhong;

  static MaterialLanes from(const Material& m) {
    using detail::splat;
    return {splat<F>(m.ambient),  splat<F>(m.diffuse), splat<F>(m.specular),
            splat<F>(m.emissive), F(m.shininess),      m.model};
  }
};

template <class F>
Vec3<F> shadeFixedFunction(const MaterialLanes<F>& m, const LightList& lights, const Vec3f& sceneAmbient,
                           const Vec3<F>& P, const Vec3<F>& N, const Vec3<F>& V) {
  using detail::splat;
  Vec3<F> colour = m.emissive + m.ambient * splat<F>(sceneAmbient);
  for (const Light& light : lights) {
    const LightSample<F> s = evaluateLight(light, P, N);
    if (s.ambient) {
      colour = colour + m.ambient * s.radiance;
      continue;
    }
    const Vec3<F> lightColour = splat<F>(light.color * light.intensity);
    const Vec3<F> ambientTerm = m.ambient * splat<F>(light.ambient);
    const Vec3<F> diffuseTerm = m.diffuse * lightColour * lambert(N, s.direction);
    Vec3<F> sum = ambientTerm + diffuseTerm;
    if (m.model != ReflectionModel::Lambert) {
      const F spec = specularTerm(m.model, N, s.direction, V, m.shininess);
      sum = sum + m.specular * splat<F>(light.specular) * lightColour * spec;
    }
    colour = colour + sum * s.attenuation;
  }
  return colour;
}

template <class F>
Vec3<F> shadeFixedFunction(const Material& m, const LightList& lights, const Vec3f& sceneAmbient,
                           const Vec3<F>& P, const Vec3<F>& N, const Vec3<F>& V) {
  return shadeFixedFunction(MaterialLanes<F>::from(m), lights, sceneAmbient, P, N, V);
}

}  // namespace tessera::shading
