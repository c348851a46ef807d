// Texture sampling from any shader stage, lane-generic: every function is a template over the
// coordinate type, whose lane type F is float or simd::Float<N> (N = 1, 4, 8, 16). Each lane is
// computed with the same IEEE single-precision operations whatever the width (address arithmetic is
// integer, texel loads are per lane), so a lane of Float<16> gives the same bits as a plain float.
//
// Coordinates by texture type: 1D takes F s; 2D takes Vec2<F> (s, t); 3D takes Vec3<F> (s, t, r);
// 2D arrays take Vec3<F> (s, t, layer), layer = clamp(floor(layer + 0.5), 0, layers - 1); cube maps
// take a direction Vec3<F> (rx, ry, rz). A coordinate type that does not fit the texture throws
// tessera::Error(InvalidArgument), as does an invalid sampler (Sampler::validate()). Every function below
// also takes a SampledTexture (sampled_texture.hpp) in place of (tex, smp): the pair checked once, the
// same bits.
//
//   sample(tex, smp, coords, in)             implicit LOD from the fragment quad's derivatives
//                                            (FragmentInput::dFdx / dFdy, coarse: one LOD per quad)
//   sampleUnorm8(tex, smp, coords, in)      sample's lookup as RGBA8 words, the bytes an RGBA8 target stores
//                                            (for FragmentOutput::color0Unorm8; F = Float<N> only)
//   sample / sampleGrad(tex, smp, coords, dPdx, dPdy)   explicit gradients of the coordinates
//   sampleLevel(tex, smp, coords, lod)       explicit LOD (the sampler's lodBias is still added)
//   sampleCompare[Grad|Level](tex, smp, coords, ref, ...)  depth comparison, see below
//   texelFetch(tex, icoords, level)          one texel, no filtering; out of range -> (0, 0, 0, 0)
//   textureSize(tex, level)                  (width, height, depth or layers) of a level
//
// Level of detail, OpenGL 4.6 section 8.14.1: with (u, v, w) = (s, t, r) * the level-0 size,
//   rho = max(sqrt(du/dx^2 + dv/dx^2 + dw/dx^2), sqrt(du/dy^2 + dv/dy^2 + dw/dy^2))  (max of lengths;
//   1D: max(|du/dx|, |du/dy|); w only for 3D), lambda = log2(rho) + clamp(lodBias, -16, 16), clamped
//   to [minLod, maxLod]; log2 is tessera::log2Float (deterministic, to float accuracy); without
//   anisotropy, log2(rho) is computed as log2(rho^2) / 2 (no square root; the last bits differ).
//   Magnification when lambda <= c, with
//   c = 0.5 when magFilter is Linear and minFilter is Nearest with mipmaps (section 8.16), else 0; then
//   level 0 with magFilter. Minification with minFilter, at the level(s) of section 8.14.3: mipFilter
//   None: level 0; Nearest: ceil(lambda + 0.5) - 1 clamped to [0, q]; Linear: floor(lambda) and the
//   next level, blended by fract(lambda), or level q alone once lambda >= q (q = levels - 1).
//   Anisotropic filtering (maxAnisotropy >= 2; EXT_texture_filter_anisotropic's reference): Px, Py
//   the two lengths above, N = min(ceil(Pmax / Pmin), floor(maxAnisotropy)) (1 when Pmax is 0 or
//   NaN), lambda from Pmax / N instead of rho, and the result the mean of N probes at
//   coords + d(coords)/d(major axis) * (i / (N + 1) - 1/2), i = 1..N, each a full (trilinear) lookup;
//   the major axis is x when Px > Py, else y.
// Filtering, section 8.14.2: Nearest takes texel floor(u); Linear takes i0 = floor(u - 0.5), i1 = i0 + 1
//   with weight alpha = frac(u - 0.5) in float, blended as lerp(a, b, alpha) = a + (b - a) * alpha,
//   first along s, then t, then r (so a constant texture gives exactly its value); mip levels are
//   blended by lerp with the fraction of lambda.
// RGBA8 in 8.8 fixed point (docs/adr/0012): lookups of RGBA8_UNorm and BC1/BC2/BC3_UNorm textures of type
//   1D, 2D or 2D array, with neither address mode ClampToBorder, filter the texel words as llvmpipe does
//   and Direct3D's 8 bits of sub-texel and mip-fraction precision allow: Linear takes
//   u' = round(s * 256 size) - 128 (the product clamped to +-2^30), i0 = u' >> 8 and the weight
//   w = u' & 255, and each lerp is per channel (a (256 - w) + b w + 128) >> 8, an 8-bit integer, along x
//   then y; the mip fraction is int(frac(lambda) * 256), blended the same way when it is not 0; the
//   result is c / 255 per channel. 3D, cube, border and sRGB lookups stay in float.
// Addressing (table 8.20), on integer texel coordinates per axis: Repeat, MirroredRepeat, ClampToEdge,
//   ClampToBorder (texels outside read borderColor), MirrorClampToEdge. Texel-space coordinates are
//   clamped to +-2^30 (NaN to -2^30) before floor and weights, so every input gives a defined result
//   and only NaN texels make a NaN.
// Block-compressed textures (BC1/BC2/BC3, format.hpp): every texel a lookup or texelFetch reads is
//   decoded alone from its 4x4 block (decodeBcTexel), so they sample exactly as the decompressed levels
//   stored as RGBA8_UNorm (SRGB8_A8 for the _SRGB formats) would.
// Cube maps, section 8.13 table 8.19: the major axis is the largest |r| component (ties prefer z, then
//   y, over x; a -0 component counts as positive), (s, t) = ((sc / |ma| + 1) / 2, (tc / |ma| + 1) / 2)
//   on face +X (-rz, -ry), -X (rz, -ry), +Y (rx, rz), -Y (rx, -rz), +Z (rx, -ry), -Z (-rx, -ry).
//   Derivatives of (s, t) come from those of the direction with the quotient rule on the fragment's own
//   face. Filtering is seamless (OpenGL 4.6 section 8.13.1 with TEXTURE_CUBE_MAP_SEAMLESS, and Vulkan's
//   cube edge handling): the sampler's address modes do not apply; a linear footprint that crosses a
//   face's edge reads the texels beyond it from the adjacent face (the edge mapping follows table 8.19,
//   computed exactly in integers, see cubeNeighbour), and at a cube corner, where only three faces meet,
//   the missing fourth texel is the mean of the three others (after depth comparison, for
//   sampleCompare). Point sampling clamps to the face. Every mip level and anisotropic probe is
//   filtered so; probes that leave the face by more than a texel read the one-texel ring around it.
// Depth comparison (section 8.23.1): the texture must have a depth format and the sampler
//   compareEnable; each tap becomes 1 if `ref compareOp texel` else 0 (ref clamped to [0, 1] for D16
//   and D24), then those are filtered: Linear = 2x2 percentage-closer filtering. Sampling a depth texture
//   without comparison returns (d, 0, 0, 1).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include <tessera/core/error.hpp>
#include <tessera/math/functions.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/pipeline/shader.hpp>
#include <tessera/pipeline/unorm8_color.hpp>
#include <tessera/simd/gather.hpp>
#include <tessera/simd/lanes.hpp>
#include <tessera/texture/format.hpp>
#include <tessera/texture/sampled_texture.hpp>
#include <tessera/texture/sampler.hpp>
#include <tessera/texture/texture.hpp>
#include <tessera/texture/unorm8_filter.hpp>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace tessera {

namespace detail::tex {

template <class F> using IntT = simd::IntOf<F>;
template <class F> using MaskT = simd::MaskOf<F>;
template <class F> inline constexpr int kLanes = simd::LaneTraits<F>::kLanes;

// ---- lanes -------------------------------------------------------------------------------------------
inline float get(float x, int) { return x; }
template <int N> float get(const simd::Float<N>& x, int i) { return x.v[i]; }
inline int32_t get(int32_t x, int) { return x; }
template <int N> int32_t get(const simd::Int<N>& x, int i) { return x.v[i]; }
inline void put(float& x, int, float v) { x = v; }
template <int N> void put(simd::Float<N>& x, int i, float v) { x.v[i] = v; }
inline void put(int32_t& x, int, int32_t v) { x = v; }
template <int N> void put(simd::Int<N>& x, int i, int32_t v) { x.v[i] = v; }

inline bool mAnd(bool a, bool b) { return a && b; }
inline bool mNot(bool a) { return !a; }
template <int N> simd::Mask<N> mAnd(simd::Mask<N> a, simd::Mask<N> b) { return a & b; }
template <int N> simd::Mask<N> mNot(simd::Mask<N> a) { return !a; }

inline int32_t truncate(float x) { return int32_t(x); }
template <int N> simd::Int<N> truncate(simd::Float<N> x) { return simd::toInt(x); }
inline float toFloat(int32_t x) { return float(x); }
template <int N> simd::Float<N> toFloat(simd::Int<N> x) { return simd::toFloat(x); }

// float -> int32 after clamping to [-2^30, 2^30] (NaN -> -2^30): defined for every input.
template <class F> [[gnu::always_inline]] inline IntT<F> toIntClamped(F x) {
  return truncate(simd::clamp(x, F(-1073741824.0f), F(1073741824.0f)));
}

template <class F> [[gnu::always_inline]] inline F lerp(F a, F b, F t) { return a + (b - a) * t; }
template <class F> [[gnu::always_inline]] inline Vec4<F> lerp(const Vec4<F>& a, const Vec4<F>& b, F t) {
  return {lerp(a.x, b.x, t), lerp(a.y, b.y, t), lerp(a.z, b.z, t), lerp(a.w, b.w, t)};
}
template <class F>
[[gnu::always_inline]] inline Vec4<F> select4(MaskT<F> m, const Vec4<F>& a, const Vec4<F>& b) {
  return {simd::select(m, a.x, b.x), simd::select(m, a.y, b.y), simd::select(m, a.z, b.z),
          simd::select(m, a.w, b.w)};
}
template <class F> Vec3<F> select3(MaskT<F> m, const Vec3<F>& a, const Vec3<F>& b) {
  return {simd::select(m, a.x, b.x), simd::select(m, a.y, b.y), simd::select(m, a.z, b.z)};
}

// ---- coordinate types ----------------------------------------------------------------------------------
template <class C> struct CoordTraits;
template <LaneFloat F> struct CoordTraits<F> {
  using Lane = F;
  static constexpr int kDims = 1;
  static Vec3<F> pad(const F& c) { return {c, F(0.0f), F(0.0f)}; }
};
template <LaneFloat F> struct CoordTraits<Vec2<F>> {
  using Lane = F;
  static constexpr int kDims = 2;
  static Vec3<F> pad(const Vec2<F>& c) { return {c.x, c.y, F(0.0f)}; }
};
template <LaneFloat F> struct CoordTraits<Vec3<F>> {
  using Lane = F;
  static constexpr int kDims = 3;
  static Vec3<F> pad(const Vec3<F>& c) { return c; }
};
template <class C>
concept Coord = requires {
  typename CoordTraits<C>::Lane;
};
template <class C> using LaneOf = typename CoordTraits<C>::Lane;

template <class F> Vec3<F> dFdx3(const FragmentInput<F>& in, const Vec3<F>& c, int dims) {
  return {in.dFdx(c.x), dims >= 2 ? in.dFdx(c.y) : F(0.0f), dims >= 3 ? in.dFdx(c.z) : F(0.0f)};
}
template <class F> Vec3<F> dFdy3(const FragmentInput<F>& in, const Vec3<F>& c, int dims) {
  return {in.dFdy(c.x), dims >= 2 ? in.dFdy(c.y) : F(0.0f), dims >= 3 ? in.dFdy(c.z) : F(0.0f)};
}

template <class I> struct FloatOfInt;
template <> struct FloatOfInt<int32_t> { using type = float; };
template <int N> struct FloatOfInt<simd::Int<N>> { using type = simd::Float<N>; };

// ---- addressing (OpenGL 4.6 table 8.20), per lane in integers; -1 means the border texel ------------------
inline int wrap(int c, int size, AddressMode mode) {
  switch (mode) {
    case AddressMode::Repeat:
      if ((size & (size - 1)) == 0) return c & (size - 1);
      c %= size;
      return c < 0 ? c + size : c;
    case AddressMode::MirroredRepeat: {
      const int period = 2 * size;
      int t = c % period;
      if (t < 0) t += period;
      return t < size ? t : period - 1 - t;
    }
    case AddressMode::ClampToEdge: return c < 0 ? 0 : (c >= size ? size - 1 : c);
    case AddressMode::ClampToBorder: return (c < 0 || c >= size) ? -1 : c;
    case AddressMode::MirrorClampToEdge: {
      const int m = c >= 0 ? c : -1 - c;
      return m >= size ? size - 1 : m;
    }
  }
  return 0;
}

// The taps of one filtered lookup: per lane the level, the layer, the first texel per axis and how many
// consecutive texels per axis (1 or 2). Tap k = (kz * ny + ky) * nx + kx.
template <class F> struct Taps {
  IntT<F> level, layer, x0, y0, z0;
  int nx = 1, ny = 1, nz = 1;
  bool cubeSeamless = false;  // a cube face's taps: those beyond an edge come from the adjacent face
};

// ---- RGBA8 on whole vectors ------------------------------------------------------------------------------
// What a lookup returns: the filtered texel as floats (sample and the other float forms), or as the RGBA8
// word an RGBA8 target stores for those floats (sampleUnorm8). The words of a lookup filtered on words
// (LookupPlan::rgba8Words) reach the second form unchanged: no conversion either way.
template <class F> struct FloatResult {
  using Type = Vec4<F>;
  [[gnu::always_inline]] static Type fromWords(const IntT<F>& words) { return unpackUnorm8(words); }
  [[gnu::always_inline]] static Type fromFloats(const Vec4<F>& v) { return v; }
};
template <class F> struct Unorm8Result {
  using Type = IntT<F>;
  [[gnu::always_inline]] static Type fromWords(const IntT<F>& words) { return words; }
  [[gnu::always_inline]] static Type fromFloats(const Vec4<F>& v) { return packUnorm8(v); }
};

using simd::gatherWords;

// The 32-bit words at base + 4 index[i] and base + 4 index[i] + 4 (the texel
// to the right of each), loaded as one 64-bit word per lane: half the
// elements of two gathers of words, the same bytes.
template <int N>
[[gnu::always_inline]] inline void gatherWordPairs(const uint8_t* base, simd::Int<N> index,
                                                   simd::Int<N>& left, simd::Int<N>& right) {
#if defined(__AVX512F__)
  if constexpr (N == 16) {
    using V8 = simd::detail::VectorOf<int32_t, 8>;
    using Q = simd::detail::VectorOf<int32_t, 16>;
    const __m512i zero = _mm512_setzero_si512();
    // Masked gathers: GCC 12 warns of the unmasked forms' undefined source.
    const Q a = Q(_mm512_mask_i32gather_epi64(
        zero, 0xff, __m256i(V8(__builtin_shufflevector(index.v, index.v, 0, 1, 2, 3, 4, 5, 6, 7))), base, 4));
    const Q b = Q(_mm512_mask_i32gather_epi64(
        zero, 0xff, __m256i(V8(__builtin_shufflevector(index.v, index.v, 8, 9, 10, 11, 12, 13, 14, 15))),
        base, 4));
    left = simd::Int<N>::fromVector(
        __builtin_shufflevector(a, b, 0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30));
    right = simd::Int<N>::fromVector(
        __builtin_shufflevector(a, b, 1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31));
    return;
  }
#endif
  left = gatherWords<N>(base, index);
  right = gatherWords<N>(base + 4, index);
}

// The four taps of a bilinear RGBA8 lookup as named words, not an array: the compiler keeps them in
// registers from the loads to the lerps, where an array indexed by tap would live in memory.
template <class F> struct BilinearWords {
  IntT<F> t00, t10, t01, t11;  // (x0, y0), (x0 + 1, y0), (x0, y0 + 1), (x0 + 1, y0 + 1)
};

// Texel addressing of one RGBA8 level for all lanes at once: the level's layer, its size and (for power-of-
// two sizes with repeat addressing, the common case) the wrap as a mask. Other address modes wrap per lane.
template <class F> struct Rgba8Level {
  const uint8_t* base;
  const TextureLevel* level;
  int pitch;  // texels per row
  bool repeatPow2;

  // A level's texel indices fit an int32: no texture holds more than kMaxTextureBytes, 4 per RGBA8 texel.
  static_assert(kMaxTextureBytes / 4 < (int64_t(1) << 31));
  [[gnu::always_inline]] void init(const Texture& tex, const Sampler& smp, int levelIndex, int layer) {
    const TextureLevel& l = tex.levelUnchecked(levelIndex);
    level = &l;
    base = tex.data() + l.offset + l.layerBytes * size_t(layer);
    pitch = int(l.rowBytes / 4);
    repeatPow2 = smp.addressU == AddressMode::Repeat && smp.addressV == AddressMode::Repeat && l.powerOfTwo;
  }
  // Whether wrapAxis takes whole vectors on both axes: repeat on power-of-two sizes, or clamp-to-edge.
  [[gnu::always_inline]] bool wrapsWholeVectors(const Sampler& smp) const {
    return repeatPow2 ||
           (smp.addressU == AddressMode::ClampToEdge && smp.addressV == AddressMode::ClampToEdge);
  }
  [[gnu::always_inline]] IntT<F> wrapAxis(const IntT<F>& c, int size, AddressMode mode) const {
    if (repeatPow2) return c & IntT<F>(size - 1);
    if (mode == AddressMode::ClampToEdge) return simd::min(simd::max(c, IntT<F>(0)), IntT<F>(size - 1));
    IntT<F> r;
    for (int i = 0; i < kLanes<F>; ++i) put(r, i, wrap(get(c, i), size, mode));
    return r;
  }
  [[gnu::always_inline]] IntT<F> wrapX(const IntT<F>& x, const Sampler& smp) const {
    return wrapAxis(x, level->width, smp.addressU);
  }
  [[gnu::always_inline]] IntT<F> wrapY(const IntT<F>& y, const Sampler& smp) const {
    return wrapAxis(y, level->height, smp.addressV);
  }
};

#if defined(__AVX512F__)
namespace quad_window {
using V = simd::Int<16>::Vec;
// The minimum over each quad's lanes (4k .. 4k + 3 lie in one 128-bit lane): swap neighbours, then pairs.
// (Masked forms with every lane set: GCC 12 warns of the unmasked forms' undefined source.)
[[gnu::always_inline]] inline V quadMin(V v) {
  const __m512i a = __m512i(v);
  const __m512i b =
      _mm512_mask_min_epi32(a, 0xffff, a, _mm512_mask_shuffle_epi32(a, 0xffff, a, _MM_PERM_CDAB));
  return V(_mm512_mask_min_epi32(b, 0xffff, b, _mm512_mask_shuffle_epi32(b, 0xffff, b, _MM_PERM_BADC)));
}
// The 4x4 texels from `first` (row r at first + r rowBytes) as one vector, element 4 r + c.
[[gnu::always_inline]] inline __m128i row(const uint8_t* first, size_t r, size_t rowBytes) {
  return _mm_loadu_si128(reinterpret_cast<const __m128i*>(first + r * rowBytes));
}
[[gnu::always_inline]] inline __m512i load(const uint8_t* first, size_t rowBytes) {
  const __m512i w =
      _mm512_inserti32x4(_mm512_castsi128_si512(row(first, 0, rowBytes)), row(first, 1, rowBytes), 1);
  return _mm512_inserti32x4(_mm512_inserti32x4(w, row(first, 2, rowBytes), 2), row(first, 3, rowBytes), 3);
}
// Element index[i] of lane i's quad's window (quads 0, 1 in w0, w1; 2, 3 in w2, w3; index includes the +16
// that selects the second of each pair).
[[gnu::always_inline]] inline simd::Int<16> pick(V index, __m512i w0, __m512i w1, __m512i w2, __m512i w3) {
  const __m512i low = _mm512_permutex2var_epi32(w0, __m512i(index), w1);
  const __m512i high = _mm512_permutex2var_epi32(w2, __m512i(index), w3);
  return simd::Int<16>::fromVector(V(_mm512_mask_blend_epi32(0xff00, low, high)));
}
}  // namespace quad_window

// The four taps of a bilinear RGBA8 lookup for 16 lanes (four 2x2 quads) without gathers: each quad's
// taps read from one 4x4 window of texels, loaded as four rows of 16 bytes, and picked out of the
// windows by permutes. The taps are the same words the gathers would load. A quad fits when its lanes'
// first texels lie within 2 of the quad's smallest on each axis (a footprint of up to about a texel per
// pixel at the level, which the level of detail makes the common case) and its window lies inside the
// level without wrapping (repeat on power-of-two sizes, or clamp-to-edge). Returns false, having
// loaded nothing, when some quad does not fit.
[[gnu::always_inline]] inline bool loadQuadWindows(const Rgba8Level<simd::Float<16>>& lv, const Sampler& smp,
                                                   const simd::Int<16>& x0, const simd::Int<16>& y0,
                                                   BilinearWords<simd::Float<16>>& words) {
  using quad_window::V;
  if (!lv.wrapsWholeVectors(smp)) return false;
  const int width = lv.level->width, height = lv.level->height;
  if (width < 4 || height < 4) return false;
  const V qx = quad_window::quadMin(x0.v), qy = quad_window::quadMin(y0.v);
  const V dx = x0.v - qx, dy = y0.v - qy;
  const __m512i two = _mm512_set1_epi32(2);
  // (kortest: one test of both masks, where `(a | b) != 0` moves each to a register first.)
  if (!_kortestz_mask16_u8(_mm512_cmpgt_epu32_mask(__m512i(dx), two),
                           _mm512_cmpgt_epu32_mask(__m512i(dy), two)))
    return false;
  const V ox = lv.repeatPow2 ? (qx & (width - 1)) : qx;
  const V oy = lv.repeatPow2 ? (qy & (height - 1)) : qy;
  // 0 <= origin and origin + 3 < size, as unsigned compares.
  if (!_kortestz_mask16_u8(_mm512_cmpge_epu32_mask(__m512i(ox), _mm512_set1_epi32(width - 3)),
                           _mm512_cmpge_epu32_mask(__m512i(oy), _mm512_set1_epi32(height - 3)))) {
    return false;
  }
  // With repeat on power-of-two sizes the pitch is the width, a power of two: a shift instead of a
  // multiply on the way to the loads.
  const V origin = (lv.repeatPow2 ? oy << std::countr_zero(unsigned(lv.pitch)) : oy * lv.pitch) + ox;
  const size_t rowBytes = size_t(lv.pitch) * 4;
  const uint8_t* base = lv.base;
  const __m512i w0 = quad_window::load(base + size_t(uint32_t(origin[0])) * 4, rowBytes);
  const __m512i w1 = quad_window::load(base + size_t(uint32_t(origin[4])) * 4, rowBytes);
  const __m512i w2 = quad_window::load(base + size_t(uint32_t(origin[8])) * 4, rowBytes);
  const __m512i w3 = quad_window::load(base + size_t(uint32_t(origin[12])) * 4, rowBytes);
  // Lane i's tap (kx, ky) is element (dy + ky) 4 + dx + kx of its quad's window.
  const V second{0, 0, 0, 0, 16, 16, 16, 16, 0, 0, 0, 0, 16, 16, 16, 16};
  const V index = (dy << 2) + dx + second;
  words.t00 = quad_window::pick(index, w0, w1, w2, w3);
  words.t10 = quad_window::pick(index + 1, w0, w1, w2, w3);
  words.t01 = quad_window::pick(index + 4, w0, w1, w2, w3);
  words.t11 = quad_window::pick(index + 5, w0, w1, w2, w3);
  return true;
}

namespace small_level {
using I = simd::Int<16>;
// Texels 16 j .. 16 j + 15 of the `texels` from `first` (none read beyond them: masked-off lanes are not
// accessed, whatever their address).
[[gnu::always_inline]] inline __m512i load(const uint8_t* first, int texels, int j) {
  const uint64_t valid = texels >= 64 ? ~uint64_t(0) : (uint64_t(1) << texels) - 1u;
  const auto address = reinterpret_cast<const void*>(reinterpret_cast<uintptr_t>(first) + 64u * unsigned(j));
  return _mm512_maskz_loadu_epi32(__mmask16(valid >> (16 * j)), address);
}
// Texel index[i] of a table of up to 32 (t0, t1) or 64 (t0 .. t3) texels.
[[gnu::always_inline]] inline I pick32(const I& index, __m512i t0, __m512i t1) {
  return I::fromVector(I::Vec(_mm512_permutex2var_epi32(t0, __m512i(index.v), t1)));
}
[[gnu::always_inline]] inline I pick64(const I& index, __m512i t0, __m512i t1, __m512i t2, __m512i t3) {
  const __m512i i = __m512i(index.v);
  const __mmask16 upper = _mm512_test_epi32_mask(i, _mm512_set1_epi32(32));
  return I::fromVector(I::Vec(_mm512_mask_blend_epi32(upper, _mm512_permutex2var_epi32(t0, i, t1),
                                                      _mm512_permutex2var_epi32(t2, i, t3))));
}
}  // namespace small_level

// The four taps of a bilinear RGBA8 lookup for 16 lanes in a level of at most 64 texels (the last levels
// of a mip chain, where a quad's 4x4 window crosses the level's edge more often than not): the whole
// level is loaded into two or four registers and each tap picked out by a permute on its texel index,
// the index the gathers use (wrapped x plus wrapped y times the pitch). For repeat on power-of-two sizes
// and clamp-to-edge, whose wraps take whole vectors; false, having loaded nothing, otherwise.
[[gnu::always_inline]] inline bool loadFromSmallLevel(const Rgba8Level<simd::Float<16>>& lv,
                                                      const Sampler& smp, const simd::Int<16>& x0,
                                                      const simd::Int<16>& y0,
                                                      BilinearWords<simd::Float<16>>& words) {
  using small_level::I;
  const int texels = lv.pitch * lv.level->height;
  if (texels > 64) return false;
  if (!lv.wrapsWholeVectors(smp)) return false;
  const I xa = lv.wrapX(x0, smp), xb = lv.wrapX(x0 + I(1), smp);
  const I rowA = lv.wrapY(y0, smp) * I(lv.pitch), rowB = lv.wrapY(y0 + I(1), smp) * I(lv.pitch);
  const __m512i t0 = small_level::load(lv.base, texels, 0), t1 = small_level::load(lv.base, texels, 1);
  if (texels <= 32) {
    words.t00 = small_level::pick32(rowA + xa, t0, t1);
    words.t10 = small_level::pick32(rowA + xb, t0, t1);
    words.t01 = small_level::pick32(rowB + xa, t0, t1);
    words.t11 = small_level::pick32(rowB + xb, t0, t1);
    return true;
  }
  const __m512i t2 = small_level::load(lv.base, texels, 2), t3 = small_level::load(lv.base, texels, 3);
  words.t00 = small_level::pick64(rowA + xa, t0, t1, t2, t3);
  words.t10 = small_level::pick64(rowA + xb, t0, t1, t2, t3);
  words.t01 = small_level::pick64(rowB + xa, t0, t1, t2, t3);
  words.t11 = small_level::pick64(rowB + xb, t0, t1, t2, t3);
  return true;
}
#endif

// The texel words of the taps of an RGBA8 lookup without a border (tap k = ky * nx + kx), wrapped by the
// sampler's address modes. With `lv` (every lane in its level and layer) the addresses are computed for
// all lanes at once and the taps gathered, a row's two taps as one 64-bit word where they are adjacent in
// memory in every lane; without it, lane by lane.
template <class F>
[[gnu::always_inline]] inline void loadRgba8Words(const Texture& tex, const Sampler& smp,
                                                  const IntT<F>& level, const IntT<F>& layer,
                                                  const IntT<F>& x0, const IntT<F>& y0, int nx, int ny,
                                                  const Rgba8Level<F>* lv, IntT<F>* words) {
  if constexpr (kLanes<F> >= 2) {
    if (lv != nullptr) {
      const IntT<F> xa = lv->wrapX(x0, smp);
      const IntT<F> xb = nx == 2 ? lv->wrapX(x0 + IntT<F>(1), smp) : xa;
      const bool adjacent = nx == 2 && simd::all(xb == xa + IntT<F>(1));
      for (int ky = 0; ky < ny; ++ky) {
        const IntT<F> row = lv->wrapY(y0 + IntT<F>(ky), smp) * IntT<F>(lv->pitch);
        IntT<F>* out = words + ky * nx;
        if (adjacent) {
          gatherWordPairs(lv->base, row + xa, out[0], out[1]);
        } else {
          out[0] = gatherWords(lv->base, row + xa);
          if (nx == 2) out[1] = gatherWords(lv->base, row + xb);
        }
      }
      return;
    }
  }
  // BC1/BC2/BC3 UNorm: each texel decoded alone from its block, as the RGBA8 word it decompresses to.
  const bool compressed = tex.compressed();
  const BcFormat bc = compressed ? bcFormatOf(tex.format()) : BcFormat::Bc1;
  for (int i = 0; i < kLanes<F>; ++i) {
    const TextureLevel& l = tex.levelUnchecked(get(level, i));
    const uint8_t* base = tex.data() + l.offset + l.layerBytes * size_t(get(layer, i));
    int xs[2], ys[2];
    for (int k = 0; k < nx; ++k) xs[k] = wrap(get(x0, i) + k, l.width, smp.addressU);
    for (int k = 0; k < ny; ++k) ys[k] = wrap(get(y0, i) + k, l.height, smp.addressV);
    for (int ky = 0; ky < ny; ++ky) {
      for (int kx = 0; kx < nx; ++kx) {
        const int x = xs[kx], y = ys[ky];
        uint32_t word;
        if (compressed) {
          const Rgba8 c = texel::decodeBlockTexelRgba8(bc, base, l.rowBytes, x, y);
          word = uint32_t(c[0]) | uint32_t(c[1]) << 8 | uint32_t(c[2]) << 16 | uint32_t(c[3]) << 24;
        } else {
          std::memcpy(&word, base + size_t(y) * l.rowBytes + size_t(x) * 4, 4);
        }
        put(words[ky * nx + kx], i, int32_t(word));
      }
    }
  }
}

// Texel (x, y) of slice z of one layer (base = the layer's first byte), all in range.
template <TextureFormat Fmt>
Vec4f loadTexel(const uint8_t* base, const TextureLevel& l, size_t bpp, int x, int y, int z) {
  if constexpr (isCompressedFormat(Fmt)) {
    // BC textures are 2D, cube or array (z is 0): decode only this texel of its block.
    return texel::decodeBlockTexel<Fmt>(base, l.rowBytes, x, y);
  } else {
    return texel::decode(Fmt, base + size_t(z) * l.sliceBytes + size_t(y) * l.rowBytes + size_t(x) * bpp);
  }
}

template <class F> void putTexel(Vec4<F>& out, int lane, const Vec4f& v) {
  put(out.x, lane, v.x);
  put(out.y, lane, v.y);
  put(out.z, lane, v.z);
  put(out.w, lane, v.w);
}

template <TextureFormat Fmt, class F>
void gatherAs(const Texture& tex, const Sampler& smp, const Taps<F>& t, Vec4<F>* out) {
  const uint8_t* data = tex.data();
  const size_t bpp = size_t(tex.formatInfo().bytesPerTexel);
  for (int i = 0; i < kLanes<F>; ++i) {
    const TextureLevel& l = tex.levelUnchecked(get(t.level, i));
    const uint8_t* base = data + l.offset + l.layerBytes * size_t(get(t.layer, i));
    int xs[2], ys[2], zs[2];
    for (int k = 0; k < t.nx; ++k) xs[k] = wrap(get(t.x0, i) + k, l.width, smp.addressU);
    for (int k = 0; k < t.ny; ++k) ys[k] = wrap(get(t.y0, i) + k, l.height, smp.addressV);
    for (int k = 0; k < t.nz; ++k) zs[k] = wrap(get(t.z0, i) + k, l.depth, smp.addressW);
    int tap = 0;
    for (int kz = 0; kz < t.nz; ++kz) {
      for (int ky = 0; ky < t.ny; ++ky) {
        for (int kx = 0; kx < t.nx; ++kx, ++tap) {
          const bool border = xs[kx] < 0 || ys[ky] < 0 || zs[kz] < 0;
          putTexel(out[tap], i,
                   border ? smp.borderColor : loadTexel<Fmt>(base, l, bpp, xs[kx], ys[ky], zs[kz]));
        }
      }
    }
  }
}

// ---- seamless cube-map taps (OpenGL 4.6 section 8.13.1, TEXTURE_CUBE_MAP_SEAMLESS; Vulkan's only mode) ----
// Table 8.19 as integer axes: face f has major axis `major` (r[major] = majorSign * |ma|) and
// sc = sSign * r[sAxis], tc = tSign * r[tAxis].
struct CubeFaceAxes {
  int major, majorSign, sAxis, sSign, tAxis, tSign;
};
inline constexpr CubeFaceAxes kCubeFaceAxes[6] = {
    {0, +1, 2, -1, 1, -1},  // +X: sc = -rz, tc = -ry
    {0, -1, 2, +1, 1, -1},  // -X: sc = +rz, tc = -ry
    {1, +1, 0, +1, 2, +1},  // +Y: sc = +rx, tc = +rz
    {1, -1, 0, +1, 2, -1},  // -Y: sc = +rx, tc = -rz
    {2, +1, 0, +1, 1, -1},  // +Z: sc = +rx, tc = -ry
    {2, -1, 0, -1, 1, -1},  // -Z: sc = -rx, tc = -ry
};

// The texel (face, x, y) of an n x n level that lies one texel beyond exactly one edge of its face
// (x or y in {-1, n}), moved to the face it lies on. Texel centres are points of an integer lattice in
// half-texel units: on face f, r[major] = majorSign * n, r[sAxis] = sSign * (2x + 1 - n) and
// r[tAxis] = tSign * (2y + 1 - n). A texel one beyond an edge has one component at +-(n + 1); folding
// it onto the cube (that component to +-n, the old major one to +-(n - 1)) gives the centre of the
// adjacent face's edge texel, which table 8.19 turns back into (face', x', y'). Exact in integers, and
// by construction the same face layout the direction lookup uses.
inline void cubeNeighbour(int& face, int& x, int& y, int n) {
  const CubeFaceAxes& a = kCubeFaceAxes[face];
  int r[3];
  r[a.major] = a.majorSign * n;
  r[a.sAxis] = a.sSign * (2 * x + 1 - n);
  r[a.tAxis] = a.tSign * (2 * y + 1 - n);
  const int k = (x < 0 || x >= n) ? a.sAxis : a.tAxis;  // the component that left the cube
  const int sign = r[k] < 0 ? -1 : 1;
  r[k] = sign * n;
  r[a.major] = a.majorSign * (n - 1);
  face = 2 * k + (sign < 0 ? 1 : 0);
  const CubeFaceAxes& b = kCubeFaceAxes[face];
  x = (b.sSign * r[b.sAxis] + n - 1) / 2;
  y = (b.tSign * r[b.tAxis] + n - 1) / 2;
}

// The taps of a cube lookup (t.layer is the face). Nearest (one tap): clamped to the face, as a point
// sample never needs a neighbour (s, t in [0, 1] reach texel n only at exactly 1). Linear (2 x 2):
// x0, y0 are first clamped to [-1, n - 1] (only anisotropic probes reach further, and they then read
// the one-texel ring), each tap beyond one edge is read from the adjacent face, and a tap beyond two
// edges (a cube corner, where only three faces meet) is reported in `corner` (its index 0..3, else -1)
// for the caller to replace by the mean of the other three once they are final (after depth
// comparison), as OpenGL recommends and Vulkan allows.
template <TextureFormat Fmt, class F>
void gatherCubeAs(const Texture& tex, const Taps<F>& t, Vec4<F>* out, IntT<F>* corner) {
  const uint8_t* data = tex.data();
  const size_t bpp = size_t(tex.formatInfo().bytesPerTexel);
  for (int i = 0; i < kLanes<F>; ++i) {
    const TextureLevel& l = tex.levelUnchecked(get(t.level, i));
    const int n = l.width;
    const int face0 = get(t.layer, i);
    const auto load = [&](int face, int x, int y) {
      return loadTexel<Fmt>(data + l.offset + l.layerBytes * size_t(face), l, bpp, x, y, 0);
    };
    if (t.nx == 1) {
      const int x = std::clamp(get(t.x0, i), 0, n - 1), y = std::clamp(get(t.y0, i), 0, n - 1);
      putTexel(out[0], i, load(face0, x, y));
      continue;
    }
    const int x0 = std::clamp(get(t.x0, i), -1, n - 1), y0 = std::clamp(get(t.y0, i), -1, n - 1);
    int cornerTap = -1;
    for (int tap = 0; tap < 4; ++tap) {
      int face = face0, x = x0 + (tap & 1), y = y0 + (tap >> 1);
      const bool outX = x < 0 || x >= n, outY = y < 0 || y >= n;
      if (outX && outY) {
        cornerTap = tap;
        putTexel(out[tap], i, Vec4f(0.0f));
        continue;
      }
      if (outX || outY) cubeNeighbour(face, x, y, n);
      putTexel(out[tap], i, load(face, x, y));
    }
    put(*corner, i, cornerTap);
  }
}

// The corner tap (see gatherCubeAs) as the mean of the other three: a + ((b - a) + (c - a)) / 3, which
// is exactly a when all three are equal (the one requirement OpenGL places on it).
template <class F> void fillCubeCorner(Vec4<F>* t, const IntT<F>& corner) {
  for (int k = 0; k < 4; ++k) {
    const MaskT<F> isCorner = corner == IntT<F>(k);
    if (!simd::any(isCorner)) continue;
    const Vec4<F>& a = t[k == 0 ? 1 : 0];
    const Vec4<F>& b = t[k <= 1 ? 2 : 1];
    const Vec4<F>& c = t[k == 3 ? 2 : 3];
    const F third(3.0f);
    const Vec4<F> mean{a.x + ((b.x - a.x) + (c.x - a.x)) / third, a.y + ((b.y - a.y) + (c.y - a.y)) / third,
                       a.z + ((b.z - a.z) + (c.z - a.z)) / third, a.w + ((b.w - a.w) + (c.w - a.w)) / third};
    t[k] = select4<F>(isCorner, mean, t[k]);
  }
}

// One switch per lookup picks a loop with the format's decoding inlined. Cube taps report a corner
// tap per lane in `corner` (gatherCubeAs).
template <class F>
void gather(const Texture& tex, const Sampler& smp, const Taps<F>& t, Vec4<F>* out, IntT<F>* corner) {
  switch (tex.format()) {
#define TESSERA_GATHER_CASE(FMT)                                                         \
  case TextureFormat::FMT:                                                               \
    if (t.cubeSeamless) return gatherCubeAs<TextureFormat::FMT, F>(tex, t, out, corner); \
    return gatherAs<TextureFormat::FMT, F>(tex, smp, t, out);
    TESSERA_GATHER_CASE(R8_UNorm)
    TESSERA_GATHER_CASE(RG8_UNorm)
    TESSERA_GATHER_CASE(RGBA8_UNorm)
    TESSERA_GATHER_CASE(SRGB8_A8)
    TESSERA_GATHER_CASE(R16_Float)
    TESSERA_GATHER_CASE(RGBA16_Float)
    TESSERA_GATHER_CASE(R32_Float)
    TESSERA_GATHER_CASE(RGBA32_Float)
    TESSERA_GATHER_CASE(D16_UNorm)
    TESSERA_GATHER_CASE(D24_UNorm)
    TESSERA_GATHER_CASE(D32_Float)
    TESSERA_GATHER_CASE(BC1_UNorm)
    TESSERA_GATHER_CASE(BC1_SRGB)
    TESSERA_GATHER_CASE(BC2_UNorm)
    TESSERA_GATHER_CASE(BC2_SRGB)
    TESSERA_GATHER_CASE(BC3_UNorm)
    TESSERA_GATHER_CASE(BC3_SRGB)
#undef TESSERA_GATHER_CASE
  }
}

// `ref op texel` as 1 or 0 (section 8.23.1).
template <class F> F compareTap(CompareOp op, F ref, F d) {
  const F one(1.0f), zero(0.0f);
  switch (op) {
    case CompareOp::Never: return zero;
    case CompareOp::Less: return simd::select(ref < d, one, zero);
    case CompareOp::Equal: return simd::select(ref == d, one, zero);
    case CompareOp::LessOrEqual: return simd::select(ref <= d, one, zero);
    case CompareOp::Greater: return simd::select(ref > d, one, zero);
    case CompareOp::NotEqual: return simd::select(ref != d, one, zero);
    case CompareOp::GreaterOrEqual: return simd::select(ref >= d, one, zero);
    case CompareOp::Always: return one;
  }
  return zero;
}

// Texel-space coordinates, clamped to +-2^30 so that infinities and NaN (-> -2^30) give finite weights
// and defined texel indices; beyond 2^23 every float is an integer anyway.
template <class F> [[gnu::always_inline]] inline F texelSpace(F x) {
  return simd::clamp(x, F(-1073741824.0f), F(1073741824.0f));
}

// The general lookup of sampleAtLambda (below): any format, filter, dimension and address mode, per-lane
// levels and layers, depth comparison.
template <class F>
Vec4<F> filterLevelTaps(const Texture& tex, const Sampler& smp, int dims, Filter filter, const Vec3<F>& p,
                        const IntT<F>& layer, const IntT<F>& level, const F* ref) {
  F w, h, d;
  for (int i = 0; i < kLanes<F>; ++i) {
    const TextureLevel& l = tex.levelUnchecked(get(level, i));
    put(w, i, float(l.width));
    put(h, i, float(l.height));
    put(d, i, float(l.depth));
  }
  Taps<F> taps;
  taps.level = level;
  taps.layer = layer;
  taps.y0 = IntT<F>(0);
  taps.z0 = IntT<F>(0);
  taps.cubeSeamless = tex.type() == TextureType::Cube;
  IntT<F> corner(-1);
  const F u = texelSpace(p.x * w);
  const F scaled[3] = {u, texelSpace(p.y * h), texelSpace(p.z * d)};
  if (filter == Filter::Nearest) {
    taps.x0 = toIntClamped(simd::floor(u));
    if (dims >= 2) taps.y0 = toIntClamped(simd::floor(scaled[1]));
    if (dims >= 3) taps.z0 = toIntClamped(simd::floor(scaled[2]));
    Vec4<F> t;
    gather(tex, smp, taps, &t, &corner);
    if (ref != nullptr) t.x = compareTap(smp.compareOp, *ref, t.x);
    return t;
  }
  // Linear: i0 = floor(u - 1/2), weight frac(u - 1/2), per axis.
  F weight[3] = {F(0.0f), F(0.0f), F(0.0f)};
  IntT<F>* first[3] = {&taps.x0, &taps.y0, &taps.z0};
  for (int a = 0; a < dims; ++a) {
    const F s = scaled[a] - F(0.5f);
    const F fl = simd::floor(s);
    weight[a] = s - fl;
    *first[a] = toIntClamped(fl);
  }
  taps.nx = 2;
  taps.ny = dims >= 2 ? 2 : 1;
  taps.nz = dims >= 3 ? 2 : 1;
  Vec4<F> t[8];
  gather(tex, smp, taps, t, &corner);
  const int count = taps.nx * taps.ny * taps.nz;
  if (ref != nullptr) {
    for (int k = 0; k < count; ++k) t[k].x = compareTap(smp.compareOp, *ref, t[k].x);
  }
  if (taps.cubeSeamless) fillCubeCorner(t, corner);
  if (dims == 1) return lerp(t[0], t[1], weight[0]);
  const Vec4<F> near = lerp(lerp(t[0], t[1], weight[0]), lerp(t[2], t[3], weight[0]), weight[1]);
  if (dims == 2) return near;
  const Vec4<F> far = lerp(lerp(t[4], t[5], weight[0]), lerp(t[6], t[7], weight[0]), weight[1]);
  return lerp(near, far, weight[2]);
}

// ---- RGBA8 lookups in 8.8 fixed point (docs/adr/0012) -----------------------------------------------------
// RGBA8 1D, 2D and 2D-array lookups without a border (LookupPlan::rgba8Words) are filtered on the packed
// texel words (unorm8_filter.hpp) and converted to float once, at the end; so are BC1/BC2/BC3 UNorm
// textures, whose texels decode to RGBA8 words, so that they sample exactly as their decompressed RGBA8
// levels.

// s * size in 8.8 fixed point less half a texel: round(s * size256) - 128 with size256 = 256 size, the
// product clamped to +-2^30 first (+-2^22 texels; NaN -> -2^30), so the texel index is `>> 8` and the
// weight `& 255`.
template <class F> [[gnu::always_inline]] inline IntT<F> fixedPointTexel(const F& s, const F& size256) {
  const F scaled = simd::clamp(s * size256, F(-1073741824.0f), F(1073741824.0f));
  return truncate(simd::roundEven(scaled)) - IntT<F>(128);
}

// One lookup in mip level `level` (per lane) as packed words: Nearest takes texel floor(u) as
// filterLevelTaps does; Linear takes i0 = u >> 8 and weight u & 255 per axis (fixedPointTexel), and
// blends the taps along x, then y (bilerpUnorm8). `lv` is given when every lane is in one level and layer;
// w256 and h256 are the level's size per lane times 256 (TextureLevel::width256, height256).
template <class F>
[[gnu::always_inline]] inline IntT<F> filterRgba8WordsIn(const Texture& tex, const Sampler& smp, int dims,
                                                         Filter filter, const Vec3<F>& p,
                                                         const IntT<F>& layer, const IntT<F>& level,
                                                         const F& w256, const F& h256,
                                                         const Rgba8Level<F>* lv) {
  if (filter == Filter::Nearest) {
    IntT<F> words[1];
    const F w = w256 * F(1.0f / 256.0f), h = h256 * F(1.0f / 256.0f);  // exact
    const IntT<F> x = toIntClamped(simd::floor(texelSpace(p.x * w)));
    const IntT<F> y = dims >= 2 ? toIntClamped(simd::floor(texelSpace(p.y * h))) : IntT<F>(0);
    loadRgba8Words(tex, smp, level, layer, x, y, 1, 1, lv, words);
    return words[0];
  }
  const IntT<F> u = fixedPointTexel(p.x, w256);
  const IntT<F> wx = u & IntT<F>(255);
  if (dims == 1) {
    IntT<F> words[2];
    loadRgba8Words(tex, smp, level, layer, u >> 8, IntT<F>(0), 2, 1, lv, words);
    return lerpUnorm8(words[0], words[1], wx);
  }
  const IntT<F> v = fixedPointTexel(p.y, h256);
  const IntT<F> wy = v & IntT<F>(255);
#if defined(__AVX512F__)
  if constexpr (kLanes<F> == 16) {
    BilinearWords<F> taps;
    if (lv != nullptr && (loadQuadWindows(*lv, smp, u >> 8, v >> 8, taps) ||
                          loadFromSmallLevel(*lv, smp, u >> 8, v >> 8, taps))) {
      return bilerpUnorm8(taps.t00, taps.t10, taps.t01, taps.t11, wx, wy);
    }
  }
#endif
  IntT<F> words[4];
  loadRgba8Words(tex, smp, level, layer, u >> 8, v >> 8, 2, 2, lv, words);
  return bilerpUnorm8(words[0], words[1], words[2], words[3], wx, wy);
}

template <class F>
[[gnu::always_inline]] inline IntT<F> filterRgba8Words(const Texture& tex, const Sampler& smp, int dims,
                                                       Filter filter, const Vec3<F>& p, const IntT<F>& layer,
                                                       const IntT<F>& level) {
  if constexpr (kLanes<F> >= 2) {
    // The common case: every lane in one level and layer, addressed on whole vectors.
    const int level0 = get(level, 0), layer0 = get(layer, 0);
    Rgba8Level<F> lv;
    if (tex.format() == TextureFormat::RGBA8_UNorm && simd::all(level == IntT<F>(level0)) &&
        simd::all(layer == IntT<F>(layer0))) {
      lv.init(tex, smp, level0, layer0);
      return filterRgba8WordsIn(tex, smp, dims, filter, p, layer, level, F(lv.level->width256),
                                F(lv.level->height256), &lv);
    }
  }
  F w256, h256;
  for (int i = 0; i < kLanes<F>; ++i) {
    const TextureLevel& l = tex.levelUnchecked(get(level, i));
    put(w256, i, l.width256);
    put(h256, i, l.height256);
  }
  return filterRgba8WordsIn<F>(tex, smp, dims, filter, p, layer, level, w256, h256, nullptr);
}

// ---- mip level selection ----------------------------------------------------------------------------
// What selectLevels blends: float texels of any format (the mip fraction as a float weight) ...
template <class F> struct FloatTexels {
  using Result = Vec4<F>;
  static F weight(const F& frac) { return frac; }
  static MaskT<F> blends(const F& weight) { return weight != F(0.0f); }
  static Result blend(const Result& a, const Result& b, const F& weight) { return lerp(a, b, weight); }
  static Result pick(MaskT<F> m, const Result& a, const Result& b) { return select4<F>(m, a, b); }
};
// ... or packed RGBA8 words, the mip fraction truncated to 8 bits (as llvmpipe does) and blended by
// lerpUnorm8.
template <class F> struct Rgba8Words {
  using Result = IntT<F>;
  static IntT<F> weight(const F& frac) { return truncate(frac * F(256.0f)) & IntT<F>(255); }
  static MaskT<F> blends(const IntT<F>& weight) { return mNot(weight == IntT<F>(0)); }
  static Result blend(const Result& a, const Result& b, const IntT<F>& weight) {
    return lerpUnorm8(a, b, weight);
  }
  static Result pick(MaskT<F> m, const Result& a, const Result& b) { return simd::select(m, a, b); }
};

// The lambda at or below which a lookup magnifies (section 8.14.3): 0.5 for a linear magnification
// filter over a nearest, mipmapped minification, else 0.
inline float magnificationLimit(const Sampler& smp) {
  const bool halfC =
      smp.magFilter == Filter::Linear && smp.minFilter == Filter::Nearest && smp.mipFilter != MipFilter::None;
  return halfC ? 0.5f : 0.0f;
}

// Magnification / minification and mip level selection (sections 8.14.3, 8.15, 8.16) at a final
// (biased, clamped) lambda per lane; filterAt(filter, level) is one lookup in a level per lane. Each path
// runs only when some lane needs it; a lane's result is the same whichever paths its neighbours needed.
template <class Lookup, class F, class FilterAt>
[[gnu::always_inline]] inline typename Lookup::Result selectLevels(const Texture& tex, const Sampler& smp,
                                                                   const F& lambda,
                                                                   const FilterAt& filterAt) {
  using Result = typename Lookup::Result;
  const int q = tex.levels() - 1;
  const MaskT<F> mag = lambda <= F(magnificationLimit(smp));
  const IntT<F> base(0);
  Result magnified{}, minified{};
  if (simd::any(mag)) magnified = filterAt(smp.magFilter, base);
  if (simd::all(mag)) return magnified;
  if (smp.mipFilter == MipFilter::None || q == 0) {
    minified = filterAt(smp.minFilter, base);
  } else if (smp.mipFilter == MipFilter::Nearest) {
    const F d = simd::clamp(simd::ceil(lambda + F(0.5f)) - F(1.0f), F(0.0f), F(float(q)));
    minified = filterAt(smp.minFilter, truncate(d));
  } else {
    const MaskT<F> top = lambda >= F(float(q));
    const F fl = simd::clamp(simd::floor(lambda), F(0.0f), F(float(q)));
    const F frac = simd::select(top, F(0.0f), lambda - fl);
    const IntT<F> d1 = truncate(simd::select(top, F(float(q)), fl));
    minified = filterAt(smp.minFilter, d1);
    const auto weight = Lookup::weight(frac);
    const MaskT<F> blend = Lookup::blends(weight);
    if (simd::any(mAnd(blend, mNot(mag)))) {  // magnified lanes discard `minified`
      const IntT<F> d2 = simd::min(d1 + IntT<F>(1), IntT<F>(q));
      const Result second = filterAt(smp.minFilter, d2);
      minified = Lookup::pick(blend, Lookup::blend(minified, second, weight), minified);
    }
  }
  return Lookup::pick(mag, magnified, minified);
}

// One lookup at a final lambda per lane, with `ref` a depth comparison: each tap's red channel becomes
// its comparison result before filtering.
// (Functors rather than lambdas: GCC 12 does not inline a lambda that it finds too large, and
// always_inline cannot be spelled on one.)
template <class F> struct Rgba8WordsAt {
  const Texture& tex;
  const Sampler& smp;
  int dims;
  const Vec3<F>& p;
  const IntT<F>& layer;
  [[gnu::always_inline]] IntT<F> operator()(Filter filter, const IntT<F>& level) const {
    return filterRgba8Words(tex, smp, dims, filter, p, layer, level);
  }
};
template <class F> struct FloatTexelsAt {
  const Texture& tex;
  const Sampler& smp;
  int dims;
  const Vec3<F>& p;
  const IntT<F>& layer;
  const F* ref;
  Vec4<F> operator()(Filter filter, const IntT<F>& level) const {
    return filterLevelTaps(tex, smp, dims, filter, p, layer, level, ref);
  }
};

// The common case of a mipmapped RGBA8 lookup on a vector, taken before selectLevels: every lane
// minifies (lambda above the magnification threshold and below q) between the same two levels (one
// floor(lambda)) of one layer. Both levels are then addressed on whole vectors and blended by the mip
// fraction without selectLevels' per-lane choices; the words are those selectLevels gives (lerpUnorm8
// with weight 0 is the first level's word, so no lane needs a select). False, having computed nothing
// that is kept, when a lane falls outside the case. `levelGuess`, when not negative, is the caller's
// guess of floor(lambda), known before lambda itself (sampleWithGradients): the loads then need not
// wait for lambda, and a wrong guess only sends the lookup to selectLevels. Only where the plan's
// levelPair holds (an RGBA8_UNorm texture with more than one level, mipFilter Linear).
template <class F>
[[gnu::always_inline]] inline bool filterRgba8WordsInLevelPair(const Texture& tex, const Sampler& smp,
                                                               int dims, const Vec3<F>& p,
                                                               const IntT<F>& layer, const F& lambda,
                                                               int levelGuess, IntT<F>& words) {
  const int q = tex.levels() - 1;
  const F fl = simd::floor(lambda);
  const float first = levelGuess >= 0 ? float(levelGuess) : get(fl, 0);
  const int layer0 = get(layer, 0);
  if (!simd::all(mAnd(lambda > F(magnificationLimit(smp)), lambda < F(float(q)))) ||
      !simd::all(fl == F(first)) || !simd::all(layer == IntT<F>(layer0))) {
    return false;
  }
  // The guess itself addresses the levels, not a conversion of it on the loads' path; without one,
  // lane 0's floor, converted only once the checks have put it in [0, q).
  const int d1 = levelGuess >= 0 ? levelGuess : int(first);
  Rgba8Level<F> lv1, lv2;
  lv1.init(tex, smp, d1, layer0);
  lv2.init(tex, smp, d1 + 1, layer0);
  const IntT<F> a = filterRgba8WordsIn(tex, smp, dims, smp.minFilter, p, layer, IntT<F>(d1),
                                       F(lv1.level->width256), F(lv1.level->height256), &lv1);
  const IntT<F> b = filterRgba8WordsIn(tex, smp, dims, smp.minFilter, p, layer, IntT<F>(d1 + 1),
                                       F(lv2.level->width256), F(lv2.level->height256), &lv2);
  words = lerpUnorm8(a, b, Rgba8Words<F>::weight(lambda - fl));
  return true;
}

template <class F, class R = FloatResult<F>>
typename R::Type sampleAtLambda(const Texture& tex, const Sampler& smp, const LookupPlan& plan, int dims,
                                const Vec3<F>& p, const IntT<F>& layer, const F& lambda, const F* ref,
                                int levelGuess = -1) {
  if (plan.rgba8Words && ref == nullptr) {
    if constexpr (kLanes<F> >= 2) {
      IntT<F> words;
      if (plan.levelPair &&
          filterRgba8WordsInLevelPair(tex, smp, dims, p, layer, lambda, levelGuess, words)) {
        return R::fromWords(words);
      }
    }
    return R::fromWords(
        selectLevels<Rgba8Words<F>>(tex, smp, lambda, Rgba8WordsAt<F>{tex, smp, dims, p, layer}));
  }
  return R::fromFloats(
      selectLevels<FloatTexels<F>>(tex, smp, lambda, FloatTexelsAt<F>{tex, smp, dims, p, layer, ref}));
}

template <class F> [[gnu::always_inline]] inline F finalLambda(const Sampler& smp, const F& lambdaBase) {
  const float bias = simd::clamp(smp.lodBias, -kMaxLodBias, kMaxLodBias);
  return simd::clamp(lambdaBase + F(bias), F(smp.minLod), F(smp.maxLod));
}

// A guess of floor(lambda) in the first lane from the exponent of its rho^2 (1D: rho) alone, a few scalar
// operations where log2Float takes a division and a polynomial: log2 lies in [e, e + 1), so without
// anisotropy floor(lambda) is floor(e / 2 + bias) unless rounding or the LOD clamps move it. Only a guess:
// filterRgba8WordsInLevelPair checks it against lambda. In [-1, 64] whatever the input.
inline int guessLevel(const Sampler& smp, float rho2, int dims) {
  uint32_t bits;
  std::memcpy(&bits, &rho2, sizeof bits);
  const float e = float(int((bits >> 23) & 0xffu) - 127);
  const float lambda = finalLambda(smp, dims == 1 ? e : 0.5f * e);
  return int(simd::clamp(std::floor(lambda), -1.0f, 64.0f));  // minss / maxss: no branches
}

// Implicit or gradient LOD (section 8.14.1), with EXT_texture_filter_anisotropic's probes.
template <class F, class R = FloatResult<F>>
[[gnu::always_inline]] inline typename R::Type sampleWithGradients(const Texture& tex, const Sampler& smp,
                                                                   const LookupPlan& plan, int dims,
                                                                   const Vec3<F>& p, const IntT<F>& layer,
                                                                   const Vec3<F>& dx, const Vec3<F>& dy,
                                                                   const F* ref) {
  const TextureLevel& l0 = tex.levelUnchecked(0);
  const F sw(float(l0.width)), sh(float(l0.height)), sd(float(l0.depth));
  const F ux = dx.x * sw, vx = dx.y * sh, wx = dx.z * sd;
  const F uy = dy.x * sw, vy = dy.y * sh, wy = dy.z * sd;
  // Squared lengths (1D: the lengths themselves).
  F px2, py2;
  if (dims == 1) {
    px2 = simd::abs(ux);
    py2 = simd::abs(uy);
  } else if (dims == 2) {
    px2 = ux * ux + vx * vx;
    py2 = uy * uy + vy * vy;
  } else {
    px2 = ux * ux + vx * vx + wx * wx;
    py2 = uy * uy + vy * vy + wy * wy;
  }
  const int maxProbes = int(smp.maxAnisotropy);  // floor; validated to [1, 16]
  if (maxProbes < 2 || dims == 1) {
    // log2(rho) as log2(rho^2) / 2: no square root on the level of detail's path (it differs from
    // log2(sqrt(rho^2)) only in the last bits, by the square root's rounding).
    const F rho2 = simd::max(px2, py2);
    const F lambda = dims == 1 ? log2Float(rho2) : F(0.5f) * log2Float(rho2);
    return sampleAtLambda<F, R>(tex, smp, plan, dims, p, layer, finalLambda(smp, lambda), ref,
                                guessLevel(smp, get(rho2, 0), dims));
  }
  const F px = simd::sqrt(px2), py = simd::sqrt(py2);
  const F pmax = simd::max(px, py), pmin = simd::min(px, py);
  const F n = simd::select(pmax > F(0.0f), simd::min(simd::ceil(pmax / pmin), F(float(maxProbes))), F(1.0f));
  const F lambda = finalLambda(smp, log2Float(pmax / n));
  const Vec3<F> axis = select3<F>(px > py, dx, dy);
  const F spacing = n + F(1.0f);
  Vec4<F> sum;
  for (int i = 1; i <= maxProbes; ++i) {
    const F fi = F(float(i));
    const MaskT<F> active = fi <= n;
    if (i > 1 && !simd::any(active)) break;
    const F offset = fi / spacing - F(0.5f);
    const Vec3<F> probe{p.x + axis.x * offset, p.y + axis.y * offset, p.z + axis.z * offset};
    const Vec4<F> s = sampleAtLambda(tex, smp, plan, dims, probe, layer, lambda, ref);
    sum = i == 1 ? s : select4<F>(active, sum + s, sum);
  }
  return R::fromFloats({sum.x / n, sum.y / n, sum.z / n, sum.w / n});
}

// Cube-map face selection (section 8.13, table 8.19) for direction r.
template <class F> struct CubeFace {
  MaskT<F> zMajor, yMajor, negative;
  IntT<F> face;
  F ma;  // the major component, signed

  explicit CubeFace(const Vec3<F>& r) {
    const F ax = simd::abs(r.x), ay = simd::abs(r.y), az = simd::abs(r.z);
    zMajor = mAnd(az >= ax, az >= ay);
    yMajor = mAnd(mNot(zMajor), ay >= ax);
    ma = simd::select(zMajor, r.z, simd::select(yMajor, r.y, r.x));
    negative = ma < F(0.0f);
    const IntT<F> axisBase = simd::select(zMajor, IntT<F>(4), simd::select(yMajor, IntT<F>(2), IntT<F>(0)));
    face = axisBase + simd::select(negative, IntT<F>(1), IntT<F>(0));
  }
  // (sc, tc, ma) of any vector under this face's table row (linear, so it also maps derivatives).
  F sc(const Vec3<F>& v) const {
    return simd::select(zMajor, simd::select(negative, -v.x, v.x),
                        simd::select(yMajor, v.x, simd::select(negative, v.z, -v.z)));
  }
  F tc(const Vec3<F>& v) const {
    return simd::select(zMajor, -v.y, simd::select(yMajor, simd::select(negative, -v.z, v.z), -v.y));
  }
  F major(const Vec3<F>& v) const { return simd::select(zMajor, v.z, simd::select(yMajor, v.y, v.x)); }
};

// d/dx of (c / |ma| + 1) / 2 = (dc |ma| - c d|ma|) / (2 ma^2).
template <class F> F cubeDerivative(F c, F dc, F absMa, F dAbsMa) {
  return (dc * absMa - c * dAbsMa) / (F(2.0f) * absMa * absMa);
}

[[noreturn, gnu::cold, gnu::noinline]] inline void throwCoordinates(TextureType type, int needed,
                                                                    int coordDims, const char* function) {
  throw Error(ErrorCode::InvalidArgument, std::string(function) + ": a " + toString(type) +
                                              " texture takes " + std::to_string(needed) +
                                              " coordinates, not " + std::to_string(coordDims));
}
// Inline, its message built out of line: every lookup checks, and a call would cost the caller's vector
// registers.
[[gnu::always_inline]] inline void checkCoordinates(const Texture& tex, int coordDims, const char* function) {
  const int needed = coordinateCount(tex.type());
  if (coordDims != needed) throwCoordinates(tex.type(), needed, coordDims, function);
}

// Everything the public functions share: coordinates per texture type, then LOD and filtering, for a
// valid sampler and the plan of (tex, sampler). Exactly one of (dx, dy) and lod is given; ref only for
// comparisons.
template <class F, class R = FloatResult<F>>
typename R::Type sampleImpl(const Texture& tex, const Sampler& sampler, const LookupPlan& plan, int coordDims,
                            const Vec3<F>& c, const Vec3<F>* dx, const Vec3<F>* dy, const F* lod,
                            const F* ref, const char* function) {
  if (coordDims != plan.coordDims) throwCoordinates(tex.type(), plan.coordDims, coordDims, function);
  F clampedRef;
  if (ref != nullptr) {
    if (!isDepthFormat(tex.format())) {
      throw Error(ErrorCode::InvalidArgument, std::string(function) + ": texture format " +
                                                  toString(tex.format()) + " is not a depth format");
    }
    if (!sampler.compareEnable) {
      throw Error(ErrorCode::InvalidArgument, std::string(function) + ": Sampler.compareEnable is false");
    }
    const bool fixedPoint = tex.format() != TextureFormat::D32_Float;
    clampedRef = fixedPoint ? simd::clamp(*ref, F(0.0f), F(1.0f)) : *ref;
    ref = &clampedRef;
  }
  const F zero(0.0f);
  Vec3<F> p = c, gx = dx ? *dx : Vec3<F>(zero), gy = dy ? *dy : Vec3<F>(zero);
  IntT<F> layer(0);
  int dims = 3;
  switch (tex.type()) {
    case TextureType::Tex1D: dims = 1; break;
    case TextureType::Tex2D: dims = 2; break;
    case TextureType::Tex3D: dims = 3; break;
    case TextureType::Tex2DArray: {
      dims = 2;
      const F l = simd::clamp(simd::floor(c.z + F(0.5f)), zero, F(float(tex.layers() - 1)));
      layer = truncate(l);
      p.z = gx.z = gy.z = zero;
      break;
    }
    case TextureType::Cube: {
      dims = 2;
      const CubeFace<F> face(c);
      layer = face.face;
      const F sc = face.sc(c), tc = face.tc(c), absMa = simd::abs(face.ma);
      p = {(sc / absMa + F(1.0f)) * F(0.5f), (tc / absMa + F(1.0f)) * F(0.5f), zero};
      if (dx != nullptr) {
        const F dAbsX = simd::select(face.negative, -face.major(*dx), face.major(*dx));
        const F dAbsY = simd::select(face.negative, -face.major(*dy), face.major(*dy));
        gx = {cubeDerivative(sc, face.sc(*dx), absMa, dAbsX), cubeDerivative(tc, face.tc(*dx), absMa, dAbsX),
              zero};
        gy = {cubeDerivative(sc, face.sc(*dy), absMa, dAbsY), cubeDerivative(tc, face.tc(*dy), absMa, dAbsY),
              zero};
      }
      break;  // the address modes do not apply: taps beyond a face's edge come from its neighbour
    }
  }
  if (lod != nullptr) {
    return sampleAtLambda<F, R>(tex, sampler, plan, dims, p, layer, finalLambda(sampler, *lod), ref);
  }
  return sampleWithGradients<F, R>(tex, sampler, plan, dims, p, layer, gx, gy, ref);
}

// The plan of a texture and a sampler given separately, after validating the sampler (every lookup).
inline LookupPlan checkedPlan(const Texture& tex, const Sampler& smp) {
  smp.validate();
  return planLookup(tex, smp);
}

// Implicit LOD: the coordinates' derivatives from the 2x2 quad (sample, sampleUnorm8).
template <class R, Coord C>
typename R::Type sampleImplicit(const Texture& tex, const Sampler& smp, const LookupPlan& plan,
                                const C& coords, const FragmentInput<LaneOf<C>>& in, const char* function) {
  using T = CoordTraits<C>;
  const auto c = T::pad(coords);
  const auto dx = dFdx3(in, c, T::kDims), dy = dFdy3(in, c, T::kDims);
  return sampleImpl<LaneOf<C>, R>(tex, smp, plan, T::kDims, c, &dx, &dy, nullptr, nullptr, function);
}

}  // namespace detail::tex

// ---- filtered sampling ---------------------------------------------------------------------------------
// Each function takes a texture and a sampler, validated at every call, or a SampledTexture, validated
// once (sampled_texture.hpp); the two give the same bits.

// Implicit LOD from the 2x2 quad (fragment shaders; F = Float<N>, N a multiple of 4).
template <detail::tex::Coord C>
Vec4<detail::tex::LaneOf<C>> sample(const SampledTexture& st, const C& coords,
                                    const FragmentInput<detail::tex::LaneOf<C>>& in) {
  using R = detail::tex::FloatResult<detail::tex::LaneOf<C>>;
  return detail::tex::sampleImplicit<R>(st.texture(), st.sampler(), st.plan(), coords, in, "sample");
}
template <detail::tex::Coord C>
Vec4<detail::tex::LaneOf<C>> sample(const Texture& tex, const Sampler& smp, const C& coords,
                                    const FragmentInput<detail::tex::LaneOf<C>>& in) {
  using R = detail::tex::FloatResult<detail::tex::LaneOf<C>>;
  return detail::tex::sampleImplicit<R>(tex, smp, detail::tex::checkedPlan(tex, smp), coords, in, "sample");
}

// sample()'s lookup as RGBA8 words, r in the low byte: the bytes an RGBA8 target stores for sample()'s
// floats, packUnorm8(sample(...)) bit for bit (pipeline/unorm8_color.hpp). Lookups filtered on texel words
// (RGBA8 and BC1-BC3 UNorm textures, LookupPlan::rgba8Words) give their words without converting them to
// float; the others convert sample()'s floats. For shaders that write FragmentOutput::color0Unorm8.
template <detail::tex::Coord C>
simd::IntOf<detail::tex::LaneOf<C>> sampleUnorm8(const SampledTexture& st, const C& coords,
                                                 const FragmentInput<detail::tex::LaneOf<C>>& in) {
  using R = detail::tex::Unorm8Result<detail::tex::LaneOf<C>>;
  return detail::tex::sampleImplicit<R>(st.texture(), st.sampler(), st.plan(), coords, in, "sampleUnorm8");
}
template <detail::tex::Coord C>
simd::IntOf<detail::tex::LaneOf<C>> sampleUnorm8(const Texture& tex, const Sampler& smp, const C& coords,
                                                 const FragmentInput<detail::tex::LaneOf<C>>& in) {
  using R = detail::tex::Unorm8Result<detail::tex::LaneOf<C>>;
  return detail::tex::sampleImplicit<R>(tex, smp, detail::tex::checkedPlan(tex, smp), coords, in,
                                        "sampleUnorm8");
}

// Explicit gradients of the coordinates along window x and y (GLSL textureGrad).
template <detail::tex::Coord C>
Vec4<detail::tex::LaneOf<C>> sampleGrad(const SampledTexture& st, const C& coords, const C& dPdx,
                                        const C& dPdy) {
  using T = detail::tex::CoordTraits<C>;
  const auto dx = T::pad(dPdx), dy = T::pad(dPdy);
  return detail::tex::sampleImpl<detail::tex::LaneOf<C>>(st.texture(), st.sampler(), st.plan(), T::kDims,
                                                         T::pad(coords), &dx, &dy, nullptr, nullptr,
                                                         "sampleGrad");
}
template <detail::tex::Coord C>
Vec4<detail::tex::LaneOf<C>> sampleGrad(const Texture& tex, const Sampler& smp, const C& coords,
                                        const C& dPdx, const C& dPdy) {
  using T = detail::tex::CoordTraits<C>;
  const auto dx = T::pad(dPdx), dy = T::pad(dPdy);
  return detail::tex::sampleImpl<detail::tex::LaneOf<C>>(tex, smp, detail::tex::checkedPlan(tex, smp),
                                                         T::kDims, T::pad(coords), &dx, &dy, nullptr, nullptr,
                                                         "sampleGrad");
}
template <detail::tex::Coord C>
Vec4<detail::tex::LaneOf<C>> sample(const SampledTexture& st, const C& coords, const C& dPdx, const C& dPdy) {
  return sampleGrad(st, coords, dPdx, dPdy);
}
template <detail::tex::Coord C>
Vec4<detail::tex::LaneOf<C>> sample(const Texture& tex, const Sampler& smp, const C& coords, const C& dPdx,
                                    const C& dPdy) {
  return sampleGrad(tex, smp, coords, dPdx, dPdy);
}

// Explicit LOD (GLSL textureLod): lambda = lod + lodBias, clamped to [minLod, maxLod].
template <detail::tex::Coord C>
Vec4<detail::tex::LaneOf<C>> sampleLevel(const SampledTexture& st, const C& coords,
                                         detail::tex::LaneOf<C> lod) {
  using T = detail::tex::CoordTraits<C>;
  return detail::tex::sampleImpl<detail::tex::LaneOf<C>>(st.texture(), st.sampler(), st.plan(), T::kDims,
                                                         T::pad(coords), nullptr, nullptr, &lod, nullptr,
                                                         "sampleLevel");
}
template <detail::tex::Coord C>
Vec4<detail::tex::LaneOf<C>> sampleLevel(const Texture& tex, const Sampler& smp, const C& coords,
                                         detail::tex::LaneOf<C> lod) {
  using T = detail::tex::CoordTraits<C>;
  return detail::tex::sampleImpl<detail::tex::LaneOf<C>>(tex, smp, detail::tex::checkedPlan(tex, smp),
                                                         T::kDims, T::pad(coords), nullptr, nullptr, &lod,
                                                         nullptr, "sampleLevel");
}

// ---- depth comparison: the filtered 0 / 1 results ------------------------------------------------------
template <detail::tex::Coord C>
detail::tex::LaneOf<C> sampleCompare(const SampledTexture& st, const C& coords, detail::tex::LaneOf<C> ref,
                                     const FragmentInput<detail::tex::LaneOf<C>>& in) {
  using T = detail::tex::CoordTraits<C>;
  const auto c = T::pad(coords);
  const auto dx = detail::tex::dFdx3(in, c, T::kDims), dy = detail::tex::dFdy3(in, c, T::kDims);
  return detail::tex::sampleImpl<detail::tex::LaneOf<C>>(st.texture(), st.sampler(), st.plan(), T::kDims, c,
                                                         &dx, &dy, nullptr, &ref, "sampleCompare")
      .x;
}
template <detail::tex::Coord C>
detail::tex::LaneOf<C> sampleCompare(const Texture& tex, const Sampler& smp, const C& coords,
                                     detail::tex::LaneOf<C> ref,
                                     const FragmentInput<detail::tex::LaneOf<C>>& in) {
  using T = detail::tex::CoordTraits<C>;
  const auto c = T::pad(coords);
  const auto dx = detail::tex::dFdx3(in, c, T::kDims), dy = detail::tex::dFdy3(in, c, T::kDims);
  return detail::tex::sampleImpl<detail::tex::LaneOf<C>>(tex, smp, detail::tex::checkedPlan(tex, smp),
                                                         T::kDims, c, &dx, &dy, nullptr, &ref,
                                                         "sampleCompare")
      .x;
}
template <detail::tex::Coord C>
detail::tex::LaneOf<C> sampleCompareGrad(const SampledTexture& st, const C& coords,
                                         detail::tex::LaneOf<C> ref, const C& dPdx, const C& dPdy) {
  using T = detail::tex::CoordTraits<C>;
  const auto dx = T::pad(dPdx), dy = T::pad(dPdy);
  return detail::tex::sampleImpl<detail::tex::LaneOf<C>>(st.texture(), st.sampler(), st.plan(), T::kDims,
                                                         T::pad(coords), &dx, &dy, nullptr, &ref,
                                                         "sampleCompareGrad")
      .x;
}
template <detail::tex::Coord C>
detail::tex::LaneOf<C> sampleCompareGrad(const Texture& tex, const Sampler& smp, const C& coords,
                                         detail::tex::LaneOf<C> ref, const C& dPdx, const C& dPdy) {
  using T = detail::tex::CoordTraits<C>;
  const auto dx = T::pad(dPdx), dy = T::pad(dPdy);
  return detail::tex::sampleImpl<detail::tex::LaneOf<C>>(tex, smp, detail::tex::checkedPlan(tex, smp),
                                                         T::kDims, T::pad(coords), &dx, &dy, nullptr, &ref,
                                                         "sampleCompareGrad")
      .x;
}
template <detail::tex::Coord C>
detail::tex::LaneOf<C> sampleCompareLevel(const SampledTexture& st, const C& coords,
                                          detail::tex::LaneOf<C> ref, detail::tex::LaneOf<C> lod) {
  using T = detail::tex::CoordTraits<C>;
  return detail::tex::sampleImpl<detail::tex::LaneOf<C>>(st.texture(), st.sampler(), st.plan(), T::kDims,
                                                         T::pad(coords), nullptr, nullptr, &lod, &ref,
                                                         "sampleCompareLevel")
      .x;
}
template <detail::tex::Coord C>
detail::tex::LaneOf<C> sampleCompareLevel(const Texture& tex, const Sampler& smp, const C& coords,
                                          detail::tex::LaneOf<C> ref, detail::tex::LaneOf<C> lod) {
  using T = detail::tex::CoordTraits<C>;
  return detail::tex::sampleImpl<detail::tex::LaneOf<C>>(tex, smp, detail::tex::checkedPlan(tex, smp),
                                                         T::kDims, T::pad(coords), nullptr, nullptr, &lod,
                                                         &ref, "sampleCompareLevel")
      .x;
}

// ---- unfiltered access
// ----------------------------------------------------------------------------------------- Texel (x, y, z)
// of `level` (z: 3D slice, array layer or cube face), decoded; (0, 0, 0, 0) in any lane whose level or
// coordinates are out of range. I is int32_t or simd::Int<N>; the result's lanes are float or simd::Float<N>.
namespace detail::tex {
template <class I>
Vec4<typename FloatOfInt<I>::type> fetch(const Texture& tex, const Vec3<I>& p, const I& level) {
  using F = typename FloatOfInt<I>::type;
  Vec4<F> out;
  for (int i = 0; i < kLanes<F>; ++i) {
    const int l = get(level, i);
    Vec4f v(0.0f);
    if (l >= 0 && l < tex.levels()) {
      const TextureLevel& lv = tex.levelUnchecked(l);
      const int x = get(p.x, i), y = get(p.y, i), z = get(p.z, i);
      const int zCount = tex.type() == TextureType::Tex3D ? lv.depth : tex.layers();
      if (x >= 0 && x < lv.width && y >= 0 && y < lv.height && z >= 0 && z < zCount) {
        if (tex.compressed()) {
          v = texel::decodeBlockTexel(tex.format(), tex.data() + lv.offset + size_t(z) * lv.sliceBytes,
                                      lv.rowBytes, x, y);
        } else {
          v = texel::decode(tex.format(), tex.data() + lv.offset + size_t(z) * lv.sliceBytes +
                                              size_t(y) * lv.rowBytes +
                                              size_t(x) * size_t(tex.formatInfo().bytesPerTexel));
        }
      }
    }
    put(out.x, i, v.x);
    put(out.y, i, v.y);
    put(out.z, i, v.z);
    put(out.w, i, v.w);
  }
  return out;
}
}  // namespace detail::tex

template <class I>
Vec4<typename detail::tex::FloatOfInt<I>::type> texelFetch(const Texture& tex, const Vec3<I>& p,
                                                           std::type_identity_t<I> level) {
  detail::tex::checkCoordinates(tex, 3, "texelFetch");
  return detail::tex::fetch(tex, p, level);
}
template <class I>
Vec4<typename detail::tex::FloatOfInt<I>::type> texelFetch(const Texture& tex, const Vec2<I>& p,
                                                           std::type_identity_t<I> level) {
  detail::tex::checkCoordinates(tex, 2, "texelFetch");
  return detail::tex::fetch(tex, Vec3<I>(p.x, p.y, I(0)), I(level));
}
template <class I>
requires std::same_as<I, int32_t> || std::same_as<I, simd::Int<1>> || std::same_as<I, simd::Int<4>> ||
    std::same_as<I, simd::Int<8>> || std::same_as<I, simd::Int<16>>
        Vec4<typename detail::tex::FloatOfInt<I>::type> texelFetch(const Texture& tex, I x,
                                                                   std::type_identity_t<I> level) {
  detail::tex::checkCoordinates(tex, 1, "texelFetch");
  return detail::tex::fetch(tex, Vec3<I>(x, I(0), I(0)), I(level));
}

// (width, height, z) of `level`: z is the depth of a 3D level, the layers of an array, 6 for a cube and
// 1 otherwise. Throws OutOfRange for a level outside [0, levels()).
inline Vec3<int> textureSize(const Texture& tex, int level = 0) {
  const TextureLevel& l = tex.level(level);
  return {l.width, l.height, tex.type() == TextureType::Tex3D ? l.depth : tex.layers()};
}

}  // namespace tessera
