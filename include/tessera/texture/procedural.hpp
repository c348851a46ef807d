// Procedural textures (R5): Perlin gradient noise, fBm, turbulence, and marble, wood and cloud colour
// patterns, as lane-generic shader functions (templates over F = float or simd::Float<N>).
//
// Noise is Ken Perlin's "improved noise" (SIGGRAPH 2002, "Improving Noise", and his reference Java
// implementation ImprovedNoise): the integer lattice cell is hashed through his permutation table of 256
// entries (kPerlinPermutation, the standard one), each corner picks one of 12 edge gradients (16 hash
// cases, 4 repeated) and the corner contributions are blended with the quintic fade 6t^5 - 15t^4 + 10t^3,
// which makes the noise C2-continuous. Properties: 0 at every integer lattice point, period 256 along
// every axis, values in about [-1, 1] (the largest |noise3| over 300,000 random points is 0.96;
// procedural_test checks |noise| <= 1 on its samples). Perlin's Java gives noise(3.14, 42, 7) =
// 0.136919958784 in double; the float version here agrees to ~1e-6 (tested).
// noise2(x, y) is noise3(x, y, 0) with the 4 corners of the far z plane dropped (their weight is
// exactly 0 there), so the two are bit-identical on that plane.
//
// Determinism: only +, -, *, floor, select, integer and/or and table reads, plus sin from
// math/functions.hpp, in a fixed order, built with -ffp-contract=off: every lane of Float<N> gives the
// same bits as the float overload, at every width and on every CPU. Lattice coordinates are taken as
// floor(x) clamped to +-2^30 before the conversion to int (beyond 2^24 a float has no fraction anyway).
//
// Usage in a fragment shader (F = Float<4> there):
//     template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
//       const Vec3<F> p{in.varyings[0], in.varyings[1], in.varyings[2]};  // object-space position
//       out.colors[0] = marble(p, marbleParams);                            // marbleParams: a uniform
//     }
#pragma once

#include <array>
#include <cstdint>

#include <tessera/math/functions.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/simd/lanes.hpp>

namespace tessera {

// Ken Perlin's permutation of 0..255 (ImprovedNoise.java, "permutation").
inline constexpr std::array<uint8_t, 256> kPerlinPermutation = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225, 140, 36,  103, 30,
    69,  142, 8,   99,  37,  240, 21,  10,  23,  190, 6,   148, 247, 120, 234, 75,  0,   26,  197, 62,
    94,  252, 219, 203, 117, 35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174, 20,  125, 136,
    171, 168, 68,  175, 74,  165, 71,  134, 139, 48,  27,  166, 77,  146, 158, 231, 83,  111, 229, 122,
    60,  211, 133, 230, 220, 105, 92,  41,  55,  46,  245, 40,  244, 102, 143, 54,  65,  25,  63,  161,
    1,   216, 80,  73,  209, 76,  132, 187, 208, 89,  18,  169, 200, 196, 135, 130, 116, 188, 159, 86,
    164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250, 124, 123, 5,   202, 38,  147, 118, 126,
    255, 82,  85,  212, 207, 206, 59,  227, 47,  16,  58,  17,  182, 189, 28,  42,  223, 183, 170, 213,
    119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101, 155, 167, 43,  172, 9,   129, 22,  39,  253,
    19,  98,  108, 110, 79,  113, 224, 232, 178, 185, 112, 104, 218, 246, 97,  228, 251, 34,  242, 193,
    238, 210, 144, 12,  191, 179, 162, 241, 81,  51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,
    181, 199, 106, 157, 184, 84,  204, 176, 115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,
    222, 114, 67,  29,  24,  72,  243, 141, 128, 195, 78,  66,  215, 61,  156, 180};

namespace detail::noise {

using fn::sel;

// p[i & 255]: Perlin's doubled 512-entry table read with the index wrapped instead.
inline int32_t perm(int32_t i) { return kPerlinPermutation[static_cast<size_t>(i & 255)]; }
template <int N> simd::Int<N> perm(simd::Int<N> i) {
  simd::Int<N> r;
  for (int k = 0; k < N; ++k) r.set(k, kPerlinPermutation[static_cast<size_t>(i[k] & 255)]);
  return r;
}

// The lattice cell index, mod 256, and the fraction in [0, 1].
template <class F> void cell(F x, simd::IntOf<F>& index, F& frac) {
  const F f = simd::floor(x);
  index = fn::truncToInt(simd::min(simd::max(f, F(-1073741824.0f)), F(1073741824.0f))) & simd::IntOf<F>(255);
  frac = x - f;
}

template <class F> F fade(F t) { return t * t * t * (t * (t * F(6.0f) - F(15.0f)) + F(10.0f)); }

template <class F> F lerp(F t, F a, F b) { return a + t * (b - a); }

// Perlin's grad(): the dot product of (x, y, z) with gradient (hash & 15) of
// (1,1,0) (-1,1,0) (1,-1,0) (-1,-1,0) (1,0,1) (-1,0,1) (1,0,-1) (-1,0,-1)
// (0,1,1) (0,-1,1) (0,1,-1) (0,-1,-1) (1,1,0) (0,-1,1) (-1,1,0) (0,-1,-1).
template <class F> F grad(simd::IntOf<F> hash, F x, F y, F z) {
  using I = simd::IntOf<F>;
  const I h = hash & I(15);
  const F u = sel<F>(h < I(8), x, y);
  const F v = sel<F>(h < I(4), y, sel<F>(fn::mOr(h == I(12), h == I(14)), x, z));
  return sel<F>((h & I(1)) == I(0), u, -u) + sel<F>((h & I(2)) == I(0), v, -v);
}

}  // namespace detail::noise

// Improved Perlin noise at (x, y, z), in about [-1, 1]; 0 at integer points.
template <LaneFloat F> F noise3(F x, F y, F z) {
  using namespace detail::noise;
  using I = simd::IntOf<F>;
  I X, Y, Z;
  cell(x, X, x);
  cell(y, Y, y);
  cell(z, Z, z);
  const F u = fade(x), v = fade(y), w = fade(z);
  const I A = perm(X) + Y, AA = perm(A) + Z, AB = perm(A + I(1)) + Z;
  const I B = perm(X + I(1)) + Y, BA = perm(B) + Z, BB = perm(B + I(1)) + Z;
  const F one(1.0f);
  const F front = lerp(v, lerp(u, grad(perm(AA), x, y, z), grad(perm(BA), x - one, y, z)),
                       lerp(u, grad(perm(AB), x, y - one, z), grad(perm(BB), x - one, y - one, z)));
  const F back = lerp(
      v, lerp(u, grad(perm(AA + I(1)), x, y, z - one), grad(perm(BA + I(1)), x - one, y, z - one)),
      lerp(u, grad(perm(AB + I(1)), x, y - one, z - one), grad(perm(BB + I(1)), x - one, y - one, z - one)));
  return lerp(w, front, back);
}

// 2D noise: noise3(x, y, 0), bit for bit, from 4 corners instead of 8.
template <LaneFloat F> F noise2(F x, F y) {
  using namespace detail::noise;
  using I = simd::IntOf<F>;
  I X, Y;
  cell(x, X, x);
  cell(y, Y, y);
  const F u = fade(x), v = fade(y), zero(0.0f), one(1.0f);
  const I A = perm(X) + Y, B = perm(X + I(1)) + Y;
  // Z = 0: AA = p[A], AB = p[A + 1], BA = p[B], BB = p[B + 1].
  return lerp(v, lerp(u, grad(perm(perm(A)), x, y, zero), grad(perm(perm(B)), x - one, y, zero)),
              lerp(u, grad(perm(perm(A + I(1))), x, y - one, zero),
                   grad(perm(perm(B + I(1))), x - one, y - one, zero)));
}

template <LaneFloat F> F noise3(const Vec3<F>& p) { return noise3(p.x, p.y, p.z); }
template <LaneFloat F> F noise2(const Vec2<F>& p) { return noise2(p.x, p.y); }

// Fractal sums over octaves i = 0 .. octaves - 1 of amplitude gain^i at frequency lacunarity^i
// (amplitudes and frequencies are exact powers for the defaults 2 and 0.5):
//   fbm(p)        = sum gain^i noise(lacunarity^i p),    |fbm| <= fractalBound(octaves, gain) * max|noise|
//   turbulence(p) = sum gain^i |noise(lacunarity^i p)|,  0 <= turbulence <= fractalBound * max|noise|
// Perlin's turbulence (1985) with the absolute value giving the creases marble veins follow.
inline float fractalBound(int octaves, float gain = 0.5f) {
  float sum = 0.0f, amplitude = 1.0f;
  for (int i = 0; i < octaves; ++i) {
    sum += amplitude;
    amplitude *= gain;
  }
  return sum;
}

template <LaneFloat F> F fbm(const Vec3<F>& p, int octaves = 6, float lacunarity = 2.0f, float gain = 0.5f) {
  F sum(0.0f);
  float amplitude = 1.0f, frequency = 1.0f;
  for (int i = 0; i < octaves; ++i) {
    sum = sum + F(amplitude) * noise3(p.x * F(frequency), p.y * F(frequency), p.z * F(frequency));
    amplitude *= gain;
    frequency *= lacunarity;
  }
  return sum;
}

template <LaneFloat F> F fbm(const Vec2<F>& p, int octaves = 6, float lacunarity = 2.0f, float gain = 0.5f) {
  F sum(0.0f);
  float amplitude = 1.0f, frequency = 1.0f;
  for (int i = 0; i < octaves; ++i) {
    sum = sum + F(amplitude) * noise2(p.x * F(frequency), p.y * F(frequency));
    amplitude *= gain;
    frequency *= lacunarity;
  }
  return sum;
}

template <LaneFloat F>
F turbulence(const Vec3<F>& p, int octaves = 6, float lacunarity = 2.0f, float gain = 0.5f) {
  F sum(0.0f);
  float amplitude = 1.0f, frequency = 1.0f;
  for (int i = 0; i < octaves; ++i) {
    sum = sum + F(amplitude) * simd::abs(noise3(p.x * F(frequency), p.y * F(frequency), p.z * F(frequency)));
    amplitude *= gain;
    frequency *= lacunarity;
  }
  return sum;
}

// ---- colour patterns -----------------------------------------------------------------------------------
// Each maps a point (object or texture space) to an RGBA colour with channels in [0, 1]; the parameter
// structs are the uniforms.

namespace detail::noise {
template <class F> Vec3<F> mix3(const Vec3f& a, const Vec3f& b, F t) {
  return {F(a.x) + (F(b.x) - F(a.x)) * t, F(a.y) + (F(b.y) - F(a.y)) * t, F(a.z) + (F(b.z) - F(a.z)) * t};
}
template <class F> F saturate(F t) { return simd::min(simd::max(t, F(0.0f)), F(1.0f)); }
}  // namespace detail::noise

// Marble (Perlin 1985): bands of s = (1 + sin(frequency x + strength turbulence(scale p))) / 2 along x,
// from `vein` (t = 0, where the sine is -1) to `base` (t = 1), with t = 1 - (1 - s)^sharpness: an integer
// sharpness >= 1 thins the veins (1: the plain sine) with multiplications only, no pow().
struct MarbleParams {
  float frequency = 4.0f;  // radians of the band sine per unit along x
  float strength = 5.0f;   // turbulence amplitude in radians
  float scale = 2.0f;      // turbulence frequency
  int octaves = 5;
  int sharpness = 3;  // 1: plain sine; larger: thinner veins
  Vec3f base{0.93f, 0.91f, 0.86f};
  Vec3f vein{0.25f, 0.22f, 0.24f};
};

template <LaneFloat F> Vec4<F> marble(const Vec3<F>& p, const MarbleParams& m = {}) {
  using namespace detail::noise;
  const Vec3<F> q{p.x * F(m.scale), p.y * F(m.scale), p.z * F(m.scale)};
  const F s =
      (F(1.0f) + tessera::sin(p.x * F(m.frequency) + F(m.strength) * turbulence(q, m.octaves))) * F(0.5f);
  F inv = F(1.0f) - s, power(1.0f);
  for (int i = 0; i < m.sharpness; ++i) power = power * inv;
  const F t = saturate(F(1.0f) - power);
  return Vec4<F>(mix3(m.vein, m.base, t), F(1.0f));
}

// Wood: concentric rings around the y axis, r = |p.xz| * rings + strength * noise3(scale p), with the
// ring profile t = fract(r) squared toward `late` wood (dark, t near 1) from `early` wood (light).
struct WoodParams {
  float rings = 8.0f;      // rings per unit of radius
  float strength = 0.35f;  // noise displacement of the rings, in rings
  float scale = 3.0f;      // noise frequency
  Vec3f early{0.80f, 0.60f, 0.35f};
  Vec3f late{0.45f, 0.27f, 0.12f};
};

template <LaneFloat F> Vec4<F> wood(const Vec3<F>& p, const WoodParams& w = {}) {
  using namespace detail::noise;
  const F radius = simd::sqrt(p.x * p.x + p.z * p.z);
  const F n = noise3(p.x * F(w.scale), p.y * F(w.scale), p.z * F(w.scale));
  const F t = tessera::fract(radius * F(w.rings) + F(w.strength) * n);
  return Vec4<F>(mix3(w.early, w.late, t * t), F(1.0f));
}

// Clouds: density d = smoothstep(coverage, 1, 0.5 + 0.5 fbm(scale p) / fractalBound) over the sky colour;
// alpha is the density (for blending clouds over something else).
struct CloudParams {
  float scale = 1.5f;
  int octaves = 6;
  float coverage = 0.45f;  // density threshold: 0 overcast .. 1 clear
  Vec3f sky{0.35f, 0.55f, 0.90f};
  Vec3f cloud{1.0f, 1.0f, 1.0f};
};

template <LaneFloat F> Vec4<F> clouds(const Vec3<F>& p, const CloudParams& c = {}) {
  using namespace detail::noise;
  const Vec3<F> q{p.x * F(c.scale), p.y * F(c.scale), p.z * F(c.scale)};
  const F f = fbm(q, c.octaves) * F(1.0f / fractalBound(c.octaves));
  const F d = tessera::smoothstep(F(c.coverage), F(1.0f), F(0.5f) + F(0.5f) * f);
  return Vec4<F>(mix3(c.sky, c.cloud, d), d);
}

}  // namespace tessera
