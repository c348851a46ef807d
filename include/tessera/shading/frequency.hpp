// Shading frequencies: the small pieces a shader needs to light per face (flat), per vertex (Gouraud)
// or per pixel (Phong shading) with the same lighting function (materials.hpp, pbr.hpp).
//
//   Flat:    the face normal from the 2x2 quad's screen derivatives of the interpolated position,
//            Vec3<F> flatNormal(in, P) (fragment shaders, F = Float<4k>); or a normal varying declared
//            Interpolation::Flat (the provoking vertex's), which needs no derivative.
//   Gouraud: light in the vertex shader, storeVec3(out.varyings, k, colour); read it back in the
//            fragment shader with loadVec3(in.varyings, k). The highlight is only as sharp as the mesh.
//   Phong:   pass P and N as varyings; per fragment normalize(loadVec3(in.varyings, kN)) and light.
//   twoSidedNormal(N, in.frontFacing) flips N on back faces (GL's two-sided lighting).
//
// flatNormal's orientation: cross(dP/dx, dP/dy) with y up the window (the derivative taken in the
// OpenGL convention's window axes whatever the draw's convention), which points towards the viewer in
// a right-handed space (x right, y up, z towards the eye, as lookAt/perspective build); a left-handed
// space gets the opposite sign. Because position derivatives always lie in the triangle's plane, the
// result is the plane's normal (to rounding) even though P is interpolated perspective-correctly; it
// is one value per quad (coarse derivatives). It is normalised, so a degenerate quad gives NaN.
#pragma once

#include <array>
#include <cstddef>

#include <tessera/math/vec.hpp>
#include <tessera/pipeline/shader.hpp>
#include <tessera/simd/lanes.hpp>

namespace tessera::shading {

template <class F> Vec3<F> flatNormal(const FragmentInput<F>& in, const Vec3<F>& P) {
  const Vec3<F> dx{in.dFdx(P.x), in.dFdx(P.y), in.dFdx(P.z)};
  Vec3<F> dy{in.dFdy(P.x), in.dFdy(P.y), in.dFdy(P.z)};
  if (in.convention == Convention::Direct3D) dy = -dy;  // FragmentInput::dFdy is y down there
  return normalize(cross(dx, dy));
}

template <class F> Vec3<F> twoSidedNormal(const Vec3<F>& N, bool frontFacing) { return frontFacing ? N : -N; }

// Varyings k, k+1, k+2 as a vector (colours, normals, positions between the stages).
template <class F, size_t K> void storeVec3(std::array<F, K>& varyings, int k, const Vec3<F>& v) {
  varyings[size_t(k)] = v.x;
  varyings[size_t(k) + 1] = v.y;
  varyings[size_t(k) + 2] = v.z;
}
template <class F, size_t K> Vec3<F> loadVec3(const std::array<F, K>& varyings, int k) {
  return {varyings[size_t(k)], varyings[size_t(k) + 1], varyings[size_t(k) + 2]};
}

}  // namespace tessera::shading
