// Fog (features R7): OpenGL / Direct3D fixed-function fog as shader functions, lane-generic.
//
//   Fog{mode, start, end, density, color, distance}   the fog state
//   F fogDistance(eyePosition, FogDistance)           EyeZ: |z_eye| (OpenGL's usual fog coordinate,
//                                                     D3D's default); Range: |eyePosition| (D3D's
//                                                     "range-based" fog, no change as the view turns)
//   F fogFactor(fog, d)                               f in [0, 1], 1 = no fog:
//       Linear  (end - d) / (end - start)
//       Exp     exp(-density d)        = exp2(-density d log2(e))
//       Exp2    exp(-(density d)^2)    = exp2(-(density d)^2 log2(e))
//   F fogFactor(fog, eyePosition)                     fogFactor(fog, fogDistance(eyePosition, fog.distance))
//   FogTable                                          D3D-style table fog: `size` factors sampled at
//                                                     equal steps of d over [start, end], linearly
//                                                     interpolated between entries, clamped beyond;
//                                                     fromFog samples a law, fromEntries takes the
//                                                     application's own factors
//   Vec3<F> / Vec4<F> applyFog(colour, fogColour, f)  C = f Ci + (1 - f) Cf (OpenGL 2.1 section 3.10),
//                                                     i.e. mix(fogColour, colour, f); alpha untouched
//
// Per-vertex fog: compute fogFactor in the vertex shader and pass f as a varying (the linear law then
// interpolates exactly; the exponential ones approximate between vertices, as in OpenGL's fog
// coordinate mode); per-pixel fog: interpolate the eye-space position and compute f in the fragment
// shader. The exponentials are tessera::exp2 (deterministic); f is clamped to [0, 1], and a NaN
// distance gives f = 0 (full fog) rather than a NaN colour. Linear with end == start is a step: 1 for
// d < start, 0 beyond (GL leaves it undefined).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>

#include <tessera/core/error.hpp>
#include <tessera/math/functions.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/simd/lanes.hpp>

namespace tessera::shading {

enum class FogMode : uint8_t { Linear, Exp, Exp2 };
enum class FogDistance : uint8_t { EyeZ, Range };

constexpr int kMaxFogTableSize = 256;  // D3D9's table fog has 256 entries per the original hardware
constexpr float kLog2E = 1.4426950408889634f;

struct Fog {
  FogMode mode = FogMode::Exp;  // OpenGL's default mode, density 1, start 0, end 1
  float start = 0.0f, end = 1.0f;
  float density = 1.0f;
  Vec3f color{0.0f, 0.0f, 0.0f};
  FogDistance distance = FogDistance::EyeZ;
};

template <class F> F fogDistance(const Vec3<F>& eyePosition, FogDistance mode) {
  return mode == FogDistance::EyeZ ? simd::abs(eyePosition.z) : length(eyePosition);
}

template <class F> F fogFactor(const Fog& fog, F d) {
  F f;
  switch (fog.mode) {
    case FogMode::Linear: {
      const float span = fog.end - fog.start;
      f = span != 0.0f ? (F(fog.end) - d) / F(span) : simd::select(d < F(fog.start), F(1.0f), F(0.0f));
      break;
    }
    case FogMode::Exp: f = tessera::exp2(-(F(fog.density) * d) * F(kLog2E)); break;
    case FogMode::Exp2: {
      const F x = F(fog.density) * d;
      f = tessera::exp2(-(x * x) * F(kLog2E));
      break;
    }
    default: f = F(1.0f); break;
  }
  return simd::clamp(f, F(0.0f), F(1.0f));  // NaN -> 0
}

template <class F> F fogFactor(const Fog& fog, const Vec3<F>& eyePosition) {
  return fogFactor(fog, fogDistance(eyePosition, fog.distance));
}

// Table fog: entry i holds f at d_i = start + (end - start) i / (size - 1); lookups interpolate.
struct FogTable {
  std::array<float, kMaxFogTableSize> entries{};
  int size = 0;
  float start = 0.0f, end = 1.0f;

  // Samples fogFactor(fog, d_i) at `size` points over [start, end] (fog's own start and end are only
  // used by its Linear law). Throws InvalidArgument for size outside [2, kMaxFogTableSize] or
  // !(start < end).
  static FogTable fromFog(const Fog& fog, int size, float start, float end) {
    FogTable t;
    t.size = size;
    t.start = start;
    t.end = end;
    t.validate();
    for (int i = 0; i < size; ++i) {
      const float d = start + (end - start) * (float(i) / float(size - 1));
      t.entries[size_t(i)] = fogFactor(fog, d);
    }
    return t;
  }
  // A table of the given factors (OpenGL / D3D table fog as the application writes it), entry i at
  // d_i over [start, end]. Throws InvalidArgument as fromFog does, and for an entry outside [0, 1].
  static FogTable fromEntries(std::span<const float> factors, float start, float end) {
    FogTable t;
    if (factors.size() > size_t(kMaxFogTableSize)) {
      throw Error(ErrorCode::InvalidArgument, "FogTable: " + std::to_string(factors.size()) +
                                                  " entries, more than " + std::to_string(kMaxFogTableSize));
    }
    t.size = int(factors.size());
    t.start = start;
    t.end = end;
    std::copy(factors.begin(), factors.end(), t.entries.begin());
    t.validate();
    return t;
  }
  // Throws InvalidArgument unless 2 <= size <= kMaxFogTableSize, start < end and every used entry is
  // in [0, 1] (NaN included).
  void validate() const {
    if (size < 2 || size > kMaxFogTableSize) {
      throw Error(ErrorCode::InvalidArgument, "FogTable: size " + std::to_string(size) + " is not in [2, " +
                                                  std::to_string(kMaxFogTableSize) + "]");
    }
    if (!(start < end)) {
      throw Error(ErrorCode::InvalidArgument,
                  "FogTable: start " + std::to_string(start) + " is not below end " + std::to_string(end));
    }
    for (int i = 0; i < size; ++i) {
      const float f = entries[size_t(i)];
      if (!(f >= 0.0f && f <= 1.0f)) {
        throw Error(ErrorCode::InvalidArgument,
                    "FogTable: entry " + std::to_string(i) + " is " + std::to_string(f) + ", not in [0, 1]");
      }
    }
  }
};

// The table's factor at distance d: x = clamp((d - start) / (end - start), 0, 1) * (size - 1),
// i = floor(x), lerp(entries[i], entries[i + 1], x - i) (entry size - 1 alone at the far end).
// Unchecked: the table must be valid (fromFog makes valid tables).
template <class F> F fogFactor(const FogTable& table, F d) {
  const F last(float(table.size - 1));
  const F x = simd::clamp((d - F(table.start)) / F(table.end - table.start), F(0.0f), F(1.0f)) * last;
  const F i0 = simd::min(simd::floor(x), last - F(1.0f));
  const F w = x - i0;
  F a, b;
  for (int lane = 0; lane < simd::LaneTraits<F>::kLanes; ++lane) {
    float xi;
    if constexpr (std::is_same_v<F, float>) {
      xi = i0;
    } else {
      xi = i0[lane];
    }
    const size_t i = size_t(xi);
    if constexpr (std::is_same_v<F, float>) {
      a = table.entries[i];
      b = table.entries[i + 1];
    } else {
      a.set(lane, table.entries[i]);
      b.set(lane, table.entries[i + 1]);
    }
  }
  return a + (b - a) * w;
}

template <class F> Vec3<F> applyFog(const Vec3<F>& colour, const Vec3f& fogColour, F f) {
  // f Ci + (1 - f) Cf as GL writes it, so f = 1 and f = 0 give exactly the colour and the fog colour.
  const F g = F(1.0f) - f;
  return {colour.x * f + F(fogColour.x) * g, colour.y * f + F(fogColour.y) * g,
          colour.z * f + F(fogColour.z) * g};
}
template <class F> Vec4<F> applyFog(const Vec4<F>& colour, const Vec3f& fogColour, F f) {
  return Vec4<F>(applyFog(colour.xyz(), fogColour, f), colour.w);
}

}  // namespace tessera::shading
