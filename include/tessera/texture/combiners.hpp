// Texture combiners (R3): the colour operations of the fixed-function multitexture stages (Direct3D 7-9
// D3DTEXTUREOP, OpenGL 1.3 GL_COMBINE / ARB_texture_env_combine), as lane-generic functions on Vec4<F>
// (F = float or simd::Float<N>) for fragment shaders. Each function combines all four channels alike;
// a stage that treats colour and alpha differently combines twice and takes .xyz from one, .w from the
// other.
//
// Clamping: inputs are expected in [0, 1], and every result is clamped to [0, 1] per channel, as the
// fixed-function pipelines did (their registers were 8-bit-ish UNorm; D3D9's docs say each stage's result
// saturates, GL's combine spec clamps after the scale). NaN clamps to 0 (min/max are comparisons,
// lanes.hpp). The formulas, a and b the two arguments (D3D's Arg1 and Arg2, GL's Arg0 and Arg1):
//   modulate          a b                 D3DTOP_MODULATE, GL MODULATE
//   modulate2x        2 a b               D3DTOP_MODULATE2X, GL MODULATE with RGB_SCALE 2
//   modulate4x        4 a b               D3DTOP_MODULATE4X, RGB_SCALE 4
//   add               a + b               D3DTOP_ADD, GL ADD
//   addSigned         a + b - 0.5         D3DTOP_ADDSIGNED, GL ADD_SIGNED
//   addSigned2x       2 (a + b - 0.5)     D3DTOP_ADDSIGNED2X
//   addSmooth         a + b - a b         D3DTOP_ADDSMOOTH (= a + b (1 - a), a screen blend)
//   subtract          a - b               D3DTOP_SUBTRACT, GL SUBTRACT
//   lerp(a, b, t)     a t + b (1 - t)     D3DTOP_LERP / GL INTERPOLATE with Arg2 = t, per channel
//   blendByAlpha(a, b, alpha)             a alpha + b (1 - alpha), alpha a scalar lane value:
//     blendFirstAlpha(a, b)   alpha = a.w   D3DTOP_BLENDTEXTUREALPHA when a is the texture
//     blendSecondAlpha(a, b)  alpha = b.w   D3DTOP_BLENDDIFFUSEALPHA when b is the diffuse colour
//     blendCurrentAlpha(a, b, current)  alpha = current.w  D3DTOP_BLENDCURRENTALPHA
//   multiplyAdd(a, b, c)  a + b c         D3DTOP_MULTIPLYADD
//   dot3(a, b)        4 ((a.r - .5)(b.r - .5) + (a.g - .5)(b.g - .5) + (a.b - .5)(b.b - .5)) in all four
//                     channels              D3DTOP_DOTPRODUCT3, GL DOT3_RGBA (bump mapping)
// Every formula is evaluated in the order written (no fused multiply-add), so lanes give float's bits.
//
// Classic uses (in namespace tessera::combine; base = the diffuse texture, lit = the vertex colour):
//   light map:    modulate2x(base, lightMap)  -- base * lightmap * 2: a light map stored at half
//                 intensity (0.5 = unlit "white") can brighten up to 2x as well as darken (Quake 3).
//   gloss map:    add(modulate(base, lit), modulate(specular, Vec4<F>(gloss.w)))  -- the gloss
//                 texture's alpha scales the specular term per texel, wet or polished patches shine.
//   detail map:   addSigned(base, detail) or modulate2x(base, detail)  -- a tiled high-frequency
//                 texture centred on 0.5 adds or scales fine grain without changing the mean colour.
//   decal:        blendFirstAlpha(decal, base)  -- the decal where its alpha is 1, the base elsewhere.
#pragma once

#include <tessera/math/functions.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/simd/lanes.hpp>

// In their own namespace: names like add, subtract and lerp are too common to claim in tessera itself.
namespace tessera::combine {

template <LaneFloat F> F saturate(F x) { return simd::min(simd::max(x, F(0.0f)), F(1.0f)); }
template <LaneFloat F> Vec4<F> saturate(const Vec4<F>& v) {
  return {saturate(v.x), saturate(v.y), saturate(v.z), saturate(v.w)};
}

template <LaneFloat F> Vec4<F> modulate(const Vec4<F>& a, const Vec4<F>& b) { return saturate(a * b); }
template <LaneFloat F> Vec4<F> modulate2x(const Vec4<F>& a, const Vec4<F>& b) {
  return saturate(a * b * F(2.0f));
}
template <LaneFloat F> Vec4<F> modulate4x(const Vec4<F>& a, const Vec4<F>& b) {
  return saturate(a * b * F(4.0f));
}
template <LaneFloat F> Vec4<F> add(const Vec4<F>& a, const Vec4<F>& b) { return saturate(a + b); }
template <LaneFloat F> Vec4<F> addSigned(const Vec4<F>& a, const Vec4<F>& b) {
  return saturate(a + b - Vec4<F>(F(0.5f)));
}
template <LaneFloat F> Vec4<F> addSigned2x(const Vec4<F>& a, const Vec4<F>& b) {
  return saturate((a + b - Vec4<F>(F(0.5f))) * F(2.0f));
}
template <LaneFloat F> Vec4<F> addSmooth(const Vec4<F>& a, const Vec4<F>& b) {
  return saturate(a + b - a * b);
}
template <LaneFloat F> Vec4<F> subtract(const Vec4<F>& a, const Vec4<F>& b) { return saturate(a - b); }
template <LaneFloat F> Vec4<F> lerp(const Vec4<F>& a, const Vec4<F>& b, const Vec4<F>& t) {
  return saturate(a * t + b * (Vec4<F>(F(1.0f)) - t));
}
template <LaneFloat F> Vec4<F> blendByAlpha(const Vec4<F>& a, const Vec4<F>& b, F alpha) {
  return saturate(a * alpha + b * (F(1.0f) - alpha));
}
template <LaneFloat F> Vec4<F> blendFirstAlpha(const Vec4<F>& a, const Vec4<F>& b) {
  return blendByAlpha(a, b, a.w);
}
template <LaneFloat F> Vec4<F> blendSecondAlpha(const Vec4<F>& a, const Vec4<F>& b) {
  return blendByAlpha(a, b, b.w);
}
template <LaneFloat F> Vec4<F> blendCurrentAlpha(const Vec4<F>& a, const Vec4<F>& b, const Vec4<F>& current) {
  return blendByAlpha(a, b, current.w);
}
template <LaneFloat F> Vec4<F> multiplyAdd(const Vec4<F>& a, const Vec4<F>& b, const Vec4<F>& c) {
  return saturate(a + b * c);
}
template <LaneFloat F> Vec4<F> dot3(const Vec4<F>& a, const Vec4<F>& b) {
  const F h(0.5f);
  const F d = F(4.0f) * ((a.x - h) * (b.x - h) + (a.y - h) * (b.y - h) + (a.z - h) * (b.z - h));
  const F s = saturate(d);
  return {s, s, s, s};
}

}  // namespace tessera::combine
