// Tangent-space normal mapping as glTF 2.0 defines it, lane-generic.
//
//   TangentFrame<F>{tangent, bitangent, normal}       an orthonormal frame (unit vectors)
//   tangentFrame(N, tangent)                          from a vertex tangent: xyz and w = +-1 handedness;
//                                                     T made orthogonal to N (Gram-Schmidt),
//                                                     B = cross(N, T) * sign(w) (glTF's bitangent)
//   tangentFrameFromDerivatives(in, N, P, uv)         per-pixel frame when the mesh has no tangents,
//                                                     from the 2x2 quad's derivatives of P and uv
//   decodeNormalTexel(rgb, scale)                     glTF normalTexture: normalize((rgb * 2 - 1) *
//                                                     (scale, scale, 1))
//   perturbNormal(frame, n)                           normalize(T n.x + B n.y + N n.z)
//
// Conventions (glTF): uv has its origin at the top-left of the image (this project's texture row 0 is
// t = 0, the first row of an image file, so the same), normal textures are +X right, +Y up, +Z out.
// So T points along increasing u and B along decreasing v (up the image). The derivative frame follows
// that: T = dP/du and the handedness sign makes B the side of -dP/dv, so mirrored uv islands come out
// right. dP/du and dP/dv are solved from [dP/dx; dP/dy] = [du/dx dv/dx; du/dy dv/dy] [dP/du; dP/dv]
// (both rows' y sign cancels, so the result does not depend on the draw's Convention); a quad whose uv
// Jacobian is singular (det 0) falls back to a frame around N built from a fixed axis.
// For double-sided materials seen from the back, flip N before building the frame (as glTF says).
#pragma once

#include <tessera/math/vec.hpp>
#include <tessera/pipeline/shader.hpp>
#include <tessera/simd/lanes.hpp>

namespace tessera::shading {

template <class F> struct TangentFrame { Vec3<F> tangent, bitangent, normal; };

namespace detail {
template <class F> Vec3<F> select3(simd::MaskOf<F> m, const Vec3<F>& a, const Vec3<F>& b) {
  return {simd::select(m, a.x, b.x), simd::select(m, a.y, b.y), simd::select(m, a.z, b.z)};
}
// A unit vector perpendicular to unit n: n x (1, 0, 0), or n x (0, 1, 0) when n is near the x axis.
template <class F> Vec3<F> anyPerpendicular(const Vec3<F>& n) {
  const auto nearX = simd::abs(n.x) > F(0.9f);
  const Vec3<F> axis =
      select3<F>(nearX, Vec3<F>(F(0.0f), F(1.0f), F(0.0f)), Vec3<F>(F(1.0f), F(0.0f), F(0.0f)));
  return normalize(cross(n, axis));
}
template <class F> Vec3<F> orthogonalised(const Vec3<F>& t, const Vec3<F>& n) { return t - n * dot(n, t); }
}  // namespace detail

template <class F> TangentFrame<F> tangentFrame(const Vec3<F>& N, const Vec4<F>& tangent) {
  const Vec3<F> n = normalize(N);
  const Vec3<F> t = normalize(detail::orthogonalised(tangent.xyz(), n));
  const F handedness = simd::select(tangent.w < F(0.0f), F(-1.0f), F(1.0f));
  return {t, cross(n, t) * handedness, n};
}

template <class F>
TangentFrame<F> tangentFrameFromDerivatives(const FragmentInput<F>& in, const Vec3<F>& N, const Vec3<F>& P,
                                            const Vec2<F>& uv) {
  const Vec3<F> n = normalize(N);
  const Vec3<F> dPdx{in.dFdx(P.x), in.dFdx(P.y), in.dFdx(P.z)};
  const Vec3<F> dPdy{in.dFdy(P.x), in.dFdy(P.y), in.dFdy(P.z)};
  const F dudx = in.dFdx(uv.x), dvdx = in.dFdx(uv.y), dudy = in.dFdy(uv.x), dvdy = in.dFdy(uv.y);
  const F det = dudx * dvdy - dvdx * dudy;
  // Only directions matter, so multiply by sign(det) instead of dividing by det.
  const F sign = simd::select(det < F(0.0f), F(-1.0f), F(1.0f));
  const Vec3<F> dPdu = (dPdx * dvdy - dPdy * dvdx) * sign;
  const Vec3<F> dPdv = (dPdy * dudx - dPdx * dudy) * sign;
  const Vec3<F> tRaw = detail::orthogonalised(dPdu, n);
  const auto degenerate = (simd::abs(det) == F(0.0f)) | !(dot(tRaw, tRaw) > F(0.0f));
  const Vec3<F> t = detail::select3<F>(degenerate, detail::anyPerpendicular(n), normalize(tRaw));
  const Vec3<F> b0 = cross(n, t);
  const F handedness = simd::select(dot(b0, dPdv) > F(0.0f), F(-1.0f), F(1.0f));
  return {t, b0 * handedness, n};
}

template <class F> Vec3<F> decodeNormalTexel(const Vec3<F>& rgb, float scale = 1.0f) {
  const F two(2.0f), one(1.0f);
  return normalize(
      Vec3<F>((rgb.x * two - one) * F(scale), (rgb.y * two - one) * F(scale), rgb.z * two - one));
}

template <class F> Vec3<F> perturbNormal(const TangentFrame<F>& frame, const Vec3<F>& n) {
  return normalize(frame.tangent * n.x + frame.bitangent * n.y + frame.normal * n.z);
}

}  // namespace tessera::shading
