// The scene renderer's shaders and their uniforms. Every pixel path uses the deterministic lane
// functions (shading/*.hpp, tessera::pow / exp2), so an image is the same bits at every lane width.
//
// Varyings of SceneVs (PBR and the classic per-pixel modes), 19 floats:
//   0-2 world position, 3-5 world normal, 6-9 world tangent (xyz, w = handedness), 10-11 uv0,
//   12-13 uv1, 14-17 vertex colour, 18 the per-vertex fog factor (1 unless fog is per vertex).
// Varyings of GouraudVs, 21 floats:
//   0-2 world position, 3-4 uv0, 5-6 uv1, 7 alpha, 8-10 / 11-13 front primary / secondary colour,
//   14-16 / 17-19 back primary / secondary (two-sided lighting of double-sided materials), 20 the
//   per-vertex fog factor.
#pragma once

#include <optional>

#include <tessera/math/mat.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/pipeline/shader.hpp>
#include <tessera/scene/render.hpp>
#include <tessera/shading/fog.hpp>
#include <tessera/shading/frequency.hpp>
#include <tessera/shading/lights.hpp>
#include <tessera/shading/materials.hpp>
#include <tessera/shading/normal_mapping.hpp>
#include <tessera/shading/pbr.hpp>
#include <tessera/shading/tonemap.hpp>
#include <tessera/texture/sample.hpp>
#include <tessera/texture/sampled_texture.hpp>
#include <tessera/texture/sampler.hpp>
#include <tessera/texture/texture.hpp>

#include "scene/render/gpu_primitive.hpp"

namespace tessera::scene::render {

// A material's texture as the shaders sample it.
struct TextureSlot {
  // The texture with its sampler, checked once for the draw; empty: no texture (the factor alone).
  std::optional<SampledTexture> texture;
  int texCoord = 0;          // 0 or 1
  bool transformed = false;  // KHR_texture_transform
  Mat3f transform = Mat3f::identity();
};

// What every draw of a frame shares.
struct FrameUniforms {
  Mat4f viewProjection;
  Mat4f view;
  Vec3f eye;
  Vec3f forward;
  bool orthographic = false;
  shading::LightList punctual;  // PBR: directional, point and spot lights
  shading::LightList classic;   // the classic model: the same plus the hemisphere light
  shading::Light hemisphere;
  float exposure = 1.0f;
  ToneMap toneMap = ToneMap::Clamp;
  bool fogEnabled = false;
  bool fogPerVertex = false;                    // the factor from the vertex shader's varying, else per pixel
  shading::Fog fog;                             // colour linear
  const shading::FogTable* fogTable = nullptr;  // null: fog's law
};

// What one draw (an object) uses.
struct DrawUniforms {
  Mat4f model;
  Mat3f normalMatrix;        // inverse transpose of model's 3x3
  Mat3f tangentMatrix;       // model's 3x3
  float tangentSign = 1.0f;  // sign of the determinant: mirrors flip the bitangent
  bool flatNormals = false;  // face normals from derivatives (Flat mode, or no vertex normals)
  bool unlit = false;        // points and lines without normals: the material colour alone
  bool hasTangents = false;
  bool doubleSided = false;
  float alphaCutoff = 0.5f;
  bool blend = false;  // write the material's alpha (BLEND); otherwise alpha 1

  // glTF metallic-roughness.
  Vec4f baseColorFactor{1.0f, 1.0f, 1.0f, 1.0f};
  float metallic = 1.0f, roughness = 1.0f;
  float normalScale = 1.0f, occlusionStrength = 1.0f;
  Vec3f emissiveFactor{0.0f, 0.0f, 0.0f};
  TextureSlot baseColor, metallicRoughness, normal, occlusion, emissive;

  // Classic (fixed-function); its textures are `diffuse` and `opacity`, `emissive` above modulates
  // its emissive colour when the scene came from glTF.
  shading::Material classic;
  TextureSlot diffuse, opacity;

  // Material::lightMapTexture: when set, the surface's whole light (both models).
  TextureSlot lightMap;
  Vec3f lightMapFactor{1.0f, 1.0f, 1.0f};
};

template <class F> Vec3<F> splat3(const Vec3f& v) { return {F(v.x), F(v.y), F(v.z)}; }
template <class F> Vec4<F> splat4(const Vec4f& v) { return {F(v.x), F(v.y), F(v.z), F(v.w)}; }

template <class F>
Vec4<F> sampleSlot(const TextureSlot& slot, const Vec2<F>& uv0, const Vec2<F>& uv1,
                   const FragmentInput<F>& in) {
  Vec2<F> uv = slot.texCoord == 1 ? uv1 : uv0;
  if (slot.transformed) uv = (slot.transform * Vec3<F>(uv.x, uv.y, F(1.0f))).xy();
  return sample(*slot.texture, uv, in);
}

// The fog factor at world position P: the table's or fog's law, at fog.distance's distance.
template <class F> F fogFactorAt(const FrameUniforms& fr, const Vec3<F>& P) {
  const F d = shading::fogDistance((fr.view * Vec4<F>(P, F(1.0f))).xyz(), fr.fog.distance);
  return fr.fogTable ? shading::fogFactor(*fr.fogTable, d) : shading::fogFactor(fr.fog, d);
}

// The fog varying a vertex shader writes: the factor when fog is per vertex, else 1 (unused).
template <class F> F vertexFog(const FrameUniforms& fr, const Vec3<F>& P) {
  return fr.fogEnabled && fr.fogPerVertex ? fogFactorAt(fr, P) : F(1.0f);
}

// Exposure, tone map, fog (on the display-linear colour: per pixel at P, or the interpolated
// per-vertex factor `vertexFogFactor`), then the sRGB encoding.
template <class F>
Vec3<F> toDisplay(const FrameUniforms& fr, Vec3<F> c, const Vec3<F>& P, F vertexFogFactor) {
  c = shading::applyExposure(c, fr.exposure);
  if (fr.toneMap == ToneMap::Reinhard) c = shading::toneMapReinhard(c);
  if (fr.toneMap == ToneMap::Aces) c = shading::toneMapAces(c);
  if (fr.fogEnabled) {
    // Interpolation keeps a per-vertex factor within its vertices' [0, 1] range but for rounding.
    const F f = fr.fogPerVertex ? simd::clamp(vertexFogFactor, F(0.0f), F(1.0f)) : fogFactorAt(fr, P);
    c = shading::applyFog(c, fr.fog.color, f);
  }
  return shading::linearToSrgb(c);
}

// A light-mapped surface's colour: its diffuse colour lit by the baked map alone (Material::lightMap*).
template <class F>
Vec3<F> bakedLight(const DrawUniforms& d, const Vec3<F>& diffuse, const Vec2<F>& uv0, const Vec2<F>& uv1,
                   const FragmentInput<F>& in) {
  return diffuse * sampleSlot(d.lightMap, uv0, uv1, in).xyz() * splat3<F>(d.lightMapFactor);
}

template <class F> Vec3<F> viewVector(const FrameUniforms& fr, const Vec3<F>& P) {
  if (fr.orthographic) return -splat3<F>(fr.forward);
  return normalize(splat3<F>(fr.eye) - P);
}

// The surface normal on the triangle's front side (before the back-face flip): the face normal
// (flatNormal points towards the viewer, so it is negated on back faces) or the interpolated one.
template <class F> Vec3<F> frontNormal(const DrawUniforms& d, const FragmentInput<F>& in, const Vec3<F>& P) {
  if (d.flatNormals) {
    const Vec3<F> n = shading::flatNormal(in, P);
    return in.frontFacing ? n : -n;
  }
  return normalize(shading::loadVec3(in.varyings, 3));
}

// ---- vertex shaders -----------------------------------------------------------------------------------

struct SceneVs {
  static constexpr int kVaryingCount = 19;
  const FrameUniforms* frame;
  const DrawUniforms* draw;

  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    const DrawUniforms& d = *draw;
    const Vec4<F> world = d.model * in.attributes[kPositionLocation];
    out.position = frame->viewProjection * world;
    const Vec3<F> n = d.normalMatrix * in.attributes[kNormalLocation].xyz();
    const Vec4<F> t = in.attributes[kTangentLocation];
    const Vec3<F> tw = d.tangentMatrix * t.xyz();
    shading::storeVec3(out.varyings, 0, world.xyz());
    shading::storeVec3(out.varyings, 3, n);
    shading::storeVec3(out.varyings, 6, tw);
    out.varyings[9] = t.w * F(d.tangentSign);
    for (int i = 0; i < 2; ++i) {
      out.varyings[size_t(10 + i)] = in.attributes[kUv0Location][i];
      out.varyings[size_t(12 + i)] = in.attributes[kUv1Location][i];
    }
    for (int i = 0; i < 4; ++i) out.varyings[size_t(14 + i)] = in.attributes[kColorLocation][i];
    out.varyings[18] = vertexFog(*frame, world.xyz());
  }
};

// What the per-pixel programs read of SceneVs's varyings: the world position, both texcoord sets and
// the vertex colour.
template <class F> struct SceneVaryings {
  Vec3<F> P;
  Vec2<F> uv0, uv1;
  Vec4<F> vc;
  explicit SceneVaryings(const FragmentInput<F>& in)
      : P(shading::loadVec3(in.varyings, 0)),
        uv0(in.varyings[10], in.varyings[11]),
        uv1(in.varyings[12], in.varyings[13]),
        vc(in.varyings[14], in.varyings[15], in.varyings[16], in.varyings[17]) {}
};

// Per-vertex fixed-function lighting: GL's primary (emissive + ambient + diffuse) and secondary
// (specular) colours, for both sides when the material is double-sided.
struct GouraudVs {
  static constexpr int kVaryingCount = 21;
  const FrameUniforms* frame;
  const DrawUniforms* draw;

  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    const DrawUniforms& d = *draw;
    const Vec4<F> world = d.model * in.attributes[kPositionLocation];
    out.position = frame->viewProjection * world;
    const Vec3<F> P = world.xyz();
    const Vec4<F> vc = in.attributes[kColorLocation];
    shading::storeVec3(out.varyings, 0, P);
    for (int i = 0; i < 2; ++i) {
      out.varyings[size_t(3 + i)] = in.attributes[kUv0Location][i];
      out.varyings[size_t(5 + i)] = in.attributes[kUv1Location][i];
    }
    out.varyings[7] = vc.w * F(d.classic.alpha);
    out.varyings[20] = vertexFog(*frame, P);
    const Vec3<F> N = normalize(d.normalMatrix * in.attributes[kNormalLocation].xyz());
    const Vec3<F> V = viewVector(*frame, P);
    const Vec3<F> colour = vc.xyz();
    shading::MaterialLanes<F> m = shading::MaterialLanes<F>::from(d.classic);
    m.ambient = m.ambient * colour;
    m.diffuse = m.diffuse * colour;
    const shading::MaterialLanes<F> noSpecular{m.ambient,  m.diffuse,   Vec3<F>(F(0.0f)),
                                               m.emissive, m.shininess, shading::ReflectionModel::Lambert};
    const shading::MaterialLanes<F> specularOnly{Vec3<F>(F(0.0f)), Vec3<F>(F(0.0f)), m.specular,
                                                 Vec3<F>(F(0.0f)), m.shininess,      m.model};
    const Vec3f none{0.0f, 0.0f, 0.0f};
    for (int side = 0; side < (d.doubleSided ? 2 : 1); ++side) {
      const Vec3<F> n = side == 0 ? N : -N;
      shading::storeVec3(out.varyings, 8 + 6 * side,
                         shading::shadeFixedFunction(noSpecular, frame->classic, none, P, n, V));
      shading::storeVec3(out.varyings, 11 + 6 * side,
                         shading::shadeFixedFunction(specularOnly, frame->classic, none, P, n, V));
    }
  }
};

// ---- fragment shaders ---------------------------------------------------------------------------------
// None reads fragCoord (kReadsFragCoord): the pipeline need not compute it.

// The glTF metallic-roughness material per pixel. kDiscard: alphaMode MASK.
template <bool kDiscard> struct PbrFs {
  static constexpr bool kMayDiscard = kDiscard;
  static constexpr bool kReadsFragCoord = false;
  const FrameUniforms* frame;
  const DrawUniforms* draw;

  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    const DrawUniforms& d = *draw;
    const FrameUniforms& fr = *frame;
    const SceneVaryings<F> v(in);
    const Vec3<F>& P = v.P;
    const Vec2<F>& uv0 = v.uv0;
    const Vec2<F>& uv1 = v.uv1;
    const Vec4<F>& vc = v.vc;
    Vec4<F> base = splat4<F>(d.baseColorFactor) * vc;
    if (d.baseColor.texture) base = base * sampleSlot(d.baseColor, uv0, uv1, in);
    if constexpr (kDiscard) out.discard(base.w < F(d.alphaCutoff));

    Vec3<F> colour = base.xyz();
    if (d.lightMap.texture) {
      colour = bakedLight(d, base.xyz(), uv0, uv1, in);
    } else if (!d.unlit) {
      F metallic(d.metallic), roughness(d.roughness);
      if (d.metallicRoughness.texture) {
        const Vec4<F> mr = sampleSlot(d.metallicRoughness, uv0, uv1, in);
        roughness = roughness * mr.y;
        metallic = metallic * mr.z;
      }
      metallic = simd::clamp(metallic, F(0.0f), F(1.0f));
      Vec3<F> N = frontNormal(d, in, P);
      if (d.normal.texture) {
        const Vec2<F> nuv = d.normal.texCoord == 1 ? uv1 : uv0;
        const shading::TangentFrame<F> tbn =
            d.hasTangents && !d.flatNormals
                ? shading::tangentFrame(N, Vec4<F>(shading::loadVec3(in.varyings, 6), in.varyings[9]))
                : shading::tangentFrameFromDerivatives(in, N, P, nuv);
        const Vec3<F> texel = sampleSlot(d.normal, uv0, uv1, in).xyz();
        N = shading::perturbNormal(tbn, shading::decodeNormalTexel(texel, d.normalScale));
      }
      if (!in.frontFacing) N = -N;
      const Vec3<F> V = viewVector(fr, P);
      F occlusion(1.0f);
      if (d.occlusion.texture) {
        occlusion =
            shading::applyOcclusionStrength(sampleSlot(d.occlusion, uv0, uv1, in).x, d.occlusionStrength);
      }
      const shading::PbrSurface<F> surface{base.xyz(), metallic, roughness};
      colour = shading::shadePbr(surface, fr.punctual, P, N, V);
      // The hemisphere as a uniform environment: diffuse lobe plus specular at its F0 (header comment).
      const Vec3<F> ambient = shading::evaluateLight(fr.hemisphere, P, N).radiance * occlusion;
      const Vec3<F> f0 = mix(Vec3<F>(F(0.04f)), base.xyz(), metallic);
      colour = colour + ambient * (base.xyz() * (F(1.0f) - metallic) + f0);
    }
    Vec3<F> emissive = splat3<F>(d.emissiveFactor);
    if (d.emissive.texture) emissive = emissive * sampleSlot(d.emissive, uv0, uv1, in).xyz();
    colour = shading::applyEmissive(colour, emissive);
    out.colors[0] = Vec4<F>(toDisplay(fr, colour, P, in.varyings[18]), d.blend ? base.w : F(1.0f));
  }
};

// The classic material's colours and alpha at a pixel: diffuse texture (GL_MODULATE), vertex colour
// (GL_COLOR_MATERIAL on ambient and diffuse), opacity map.
template <class F> struct ClassicSurface {
  Vec3<F> texture;  // modulates ambient and diffuse
  Vec3<F> emissive;
  F alpha;
};
template <class F>
ClassicSurface<F> classicSurface(const DrawUniforms& d, const FragmentInput<F>& in, const Vec2<F>& uv0,
                                 const Vec2<F>& uv1, F alpha) {
  ClassicSurface<F> s{Vec3<F>(F(1.0f)), splat3<F>(d.classic.emissive), alpha};
  if (d.diffuse.texture) {
    const Vec4<F> t = sampleSlot(d.diffuse, uv0, uv1, in);
    s.texture = t.xyz();
    s.alpha = s.alpha * t.w;
  }
  if (d.opacity.texture) s.alpha = s.alpha * sampleSlot(d.opacity, uv0, uv1, in).x;
  if (d.emissive.texture) s.emissive = s.emissive * sampleSlot(d.emissive, uv0, uv1, in).xyz();
  return s;
}

// The fixed-function model per pixel: Phong shading (interpolated normals) or flat (face normals).
template <bool kDiscard> struct ClassicFs {
  static constexpr bool kMayDiscard = kDiscard;
  static constexpr bool kReadsFragCoord = false;
  const FrameUniforms* frame;
  const DrawUniforms* draw;

  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    const DrawUniforms& d = *draw;
    const FrameUniforms& fr = *frame;
    const SceneVaryings<F> v(in);
    const Vec3<F>& P = v.P;
    const Vec2<F>& uv0 = v.uv0;
    const Vec2<F>& uv1 = v.uv1;
    const Vec4<F>& vc = v.vc;
    const ClassicSurface<F> s = classicSurface(d, in, uv0, uv1, vc.w * F(d.classic.alpha));
    if constexpr (kDiscard) out.discard(s.alpha < F(d.alphaCutoff));
    shading::MaterialLanes<F> m = shading::MaterialLanes<F>::from(d.classic);
    m.ambient = m.ambient * vc.xyz() * s.texture;
    m.diffuse = m.diffuse * vc.xyz() * s.texture;
    m.emissive = s.emissive;
    Vec3<F> colour = m.diffuse + m.emissive;
    if (d.lightMap.texture) {
      colour = bakedLight(d, m.diffuse, uv0, uv1, in) + m.emissive;
    } else if (!d.unlit) {
      Vec3<F> N = frontNormal(d, in, P);
      if (!in.frontFacing) N = -N;
      colour = shading::shadeFixedFunction(m, fr.classic, Vec3f{0.0f, 0.0f, 0.0f}, P, N, viewVector(fr, P));
    }
    out.colors[0] = Vec4<F>(toDisplay(fr, colour, P, in.varyings[18]), d.blend ? s.alpha : F(1.0f));
  }
};

// Gouraud: the vertex shader's colours, the texture modulating the primary one (GL_MODULATE with
// GL_SEPARATE_SPECULAR_COLOR).
template <bool kDiscard> struct GouraudFs {
  static constexpr bool kMayDiscard = kDiscard;
  static constexpr bool kReadsFragCoord = false;
  const FrameUniforms* frame;
  const DrawUniforms* draw;

  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    const DrawUniforms& d = *draw;
    const Vec3<F> P = shading::loadVec3(in.varyings, 0);
    const Vec2<F> uv0(in.varyings[3], in.varyings[4]), uv1(in.varyings[5], in.varyings[6]);
    const ClassicSurface<F> s = classicSurface(d, in, uv0, uv1, in.varyings[7]);
    if constexpr (kDiscard) out.discard(s.alpha < F(d.alphaCutoff));
    const int k = in.frontFacing ? 8 : 14;
    const Vec3<F> primary = shading::loadVec3(in.varyings, k),
                  secondary = shading::loadVec3(in.varyings, k + 3);
    // The vertex shader added the untextured emissive colour; swap in the textured one.
    const Vec3<F> colour = (primary - splat3<F>(d.classic.emissive)) * s.texture + s.emissive + secondary;
    out.colors[0] = Vec4<F>(toDisplay(*frame, colour, P, in.varyings[20]), d.blend ? s.alpha : F(1.0f));
  }
};

}  // namespace tessera::scene::render
