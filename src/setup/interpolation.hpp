// Attribute interpolation (S2) from edge-function values, over any lane type:
// the one implementation of the arithmetic that every path shares.
//
// With l_i = E_i (the edge opposite vertex i) at a pixel centre, the screen-
// space barycentrics are l_i / area2. Perspective-correct varyings weight by
// 1/w: a = sum(l_i a_i / w_i) / sum(l_i / w_i). Depth and 1/w are linear in
// screen space.
#pragma once

#include <cstdint>

#include <tessera/pipeline/shader.hpp>

#include "setup/triangle_setup.hpp"

namespace tessera::setup {

// The window depth where the edges opposite vertices 1 and 2 have the values
// l1, l2: the same operations interpolateTriangle applies per lane (used for
// the depths of multisample positions).
inline float depthAt(const TriangleSetup& t, float l1, float l2) {
  const float b1 = l1 * t.invArea, b2 = l2 * t.invArea;
  return t.z[0] + b1 * (t.z[1] - t.z[0]) + b2 * (t.z[2] - t.z[0]) + t.depthBias;
}

// A draw's varyings grouped by interpolation mode, once per draw, so that a
// pixel's interpolation runs no switch over modes.
struct VaryingGroups {
  uint8_t smooth[kMaxVaryings], linear[kMaxVaryings], flat[kMaxVaryings];
  int smoothCount = 0, linearCount = 0, flatCount = 0;

  VaryingGroups(int varyingCount, const Interpolation* modes) {
    for (int k = 0; k < varyingCount; ++k) {
      switch (modes[k]) {
        case Interpolation::Smooth: smooth[smoothCount++] = uint8_t(k); break;
        case Interpolation::NoPerspective: linear[linearCount++] = uint8_t(k); break;
        case Interpolation::Flat: flat[flatCount++] = uint8_t(k); break;
      }
    }
  }
};

// interpolateTriangle split at the triangle: the flat varyings, which are
// the same at every pixel, are written once per input, and a pixel's step
// computes the rest. Per lane the operations are interpolateTriangle's.
class TriangleInterpolator {
 public:
  // The depth steps from vertex 0 are taken once here, not per pixel: the same float subtractions.
  // fragCoord: whether to write fragCoord.z and w (the shader reads fragCoord).
  TriangleInterpolator(const TriangleSetup& t, const VaryingGroups& groups, bool fragCoord)
      : t_(t), g_(groups), dz1_(t.z[1] - t.z[0]), dz2_(t.z[2] - t.z[0]), fragCoord_(fragCoord) {}

  // The flat varyings: the provoking vertex's values.
  template <class F> void writeFlat(const float* flat, FragmentInput<F>& in) const {
    for (int j = 0; j < g_.flatCount; ++j) in.varyings[g_.flat[j]] = F(flat[g_.flat[j]]);
  }

  // Whether operator() writes a varying (one is smooth or linear).
  bool interpolatesVaryings() const { return g_.smoothCount + g_.linearCount > 0; }

  // Every other input at the lanes whose edge values are l.
  template <class F> void operator()(const F l[3], FragmentInput<F>& in, F& z) const {
    const TriangleSetup& t = t_;
    const F invArea(t.invArea);
    const F p0 = l[0] * F(t.invW[0]), p1 = l[1] * F(t.invW[1]), p2 = l[2] * F(t.invW[2]);
    const F sum = p0 + p1 + p2;
    // The division only where a perspective-correct varying needs it (it is
    // the costliest operation here); its value is the same either way.
    if (g_.smoothCount) {
      const F invSum = F(1.0f) / sum;
      for (int j = 0; j < g_.smoothCount; ++j) {
        const int k = g_.smooth[j];
        const F a0(t.varyings[k][0]), a1(t.varyings[k][1]), a2(t.varyings[k][2]);
        in.varyings[k] = (p0 * a0 + p1 * a1 + p2 * a2) * invSum;
      }
    }
    const F b0 = l[0] * invArea, b1 = l[1] * invArea, b2 = l[2] * invArea;
    for (int j = 0; j < g_.linearCount; ++j) {
      const int k = g_.linear[j];
      const F a0(t.varyings[k][0]), a1(t.varyings[k][1]), a2(t.varyings[k][2]);
      in.varyings[k] = b0 * a0 + b1 * a1 + b2 * a2;
    }
    // Relative to vertex 0, so that a triangle of constant depth gets exactly
    // that depth (the three weights do not sum to exactly 1 in float).
    z = F(t.z[0]) + b1 * F(dz1_) + b2 * F(dz2_) + F(t.depthBias);  // = depthAt per lane
    if (fragCoord_) {
      in.fragCoord.z = z;
      in.fragCoord.w = sum * invArea;
    }
  }

 private:
  const TriangleSetup& t_;
  const VaryingGroups& g_;
  float dz1_, dz2_;  // z[1] - z[0], z[2] - z[0]
  bool fragCoord_;
};

// The interpolated inputs, window depth and (where `fragCoord`) fragCoord.z/w of
// the lanes whose edge values are l, all at once (the reference path, one quad
// at a time).
template <class F>
void interpolateTriangle(const TriangleSetup& t, const F l[3], int varyingCount, const Interpolation* modes,
                         const float* flat, bool fragCoord, FragmentInput<F>& in, F& z) {
  const VaryingGroups groups(varyingCount, modes);
  const TriangleInterpolator interpolator(t, groups, fragCoord);
  interpolator.writeFlat(flat, in);
  interpolator(l, in, z);
}

}  // namespace tessera::setup
