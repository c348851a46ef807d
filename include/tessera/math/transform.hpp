// Transform builders: translation, scale, rotation, shear, view (lookAt) and projection matrices.
//
// Conventions (the OpenGL / GLU ones unless a name ends in LH):
//   - Column vectors, p' = M p; M = A * B applies B first (see mat.hpp). Angles are in radians.
//   - Right-handed spaces; rotations are counter-clockwise when looking down the axis toward the origin
//     (the right-hand rule), exactly as glRotate.
//   - View space (lookAt): the eye at the origin looking down -Z, +Y up, +X right, as gluLookAt.
//     The LH variants (lookAtLH, perspectiveLH, orthoLH) use a left-handed view space looking down +Z
//     (Direct3D's D3DXMatrix*LH); the rest of the pipeline is unchanged.
//   - Clip space: x, y in [-w, w]; z in [-w, w] for ClipDepth::MinusOneToOne (OpenGL) or in [0, w] for
//     ClipDepth::ZeroToOne (Direct3D / Vulkan / glClipControl(GL_ZERO_TO_ONE)). Near maps to -1 or 0,
//     far to +1. NDC y is up; flipping to image rows (y down) is the viewport's job, not the projection's.
//   - Everything is templated on the element type. The project rule: build in double and use as float,
//     `Mat4f mvp = Mat4f(perspective(...) * lookAt(...) * model)`, so that chains of builders do not
//     accumulate float rounding. The sin / cos used for T = double are the deterministic ones from
//     functions.hpp (fdlibm kernels in plain double arithmetic), so built matrices are the same bits on
//     every CPU; for T = float they are the lane functions.
//   - Default depth ranges: MinusOneToOne for the right-handed (OpenGL) builders, ZeroToOne for the LH
//     (Direct3D) ones, matching each API's native convention. Pass the ClipDepth explicitly to mix.
//   - Degenerate input (zero axis, eye == center, up parallel to the view direction, near == far,
//     zero-width frustum) gives inf / NaN elements; nothing throws.
#pragma once

#include <tessera/math/functions.hpp>
#include <tessera/math/mat.hpp>

namespace tessera {

// Depth range of clip space (see the header comment).
enum class ClipDepth { MinusOneToOne, ZeroToOne };

// ---- affine builders -------------------------------------------------------------------------------------
template <class T> constexpr Mat4<T> translate(const Vec3<T>& t) {
  Mat4<T> m = Mat4<T>::identity();
  m.col[3] = Vec4<T>(t, T(1));
  return m;
}

// Non-uniform scale; negative factors mirror (scale({-1, 1, 1}) reflects x, determinant < 0).
template <class T> constexpr Mat4<T> scale(const Vec3<T>& s) {
  Mat4<T> m = Mat4<T>::identity();
  m(0, 0) = s.x;
  m(1, 1) = s.y;
  m(2, 2) = s.z;
  return m;
}
// Uniform scale.
template <class T> constexpr Mat4<T> scale(T s) { return scale(Vec3<T>(s)); }

// Rotations about the coordinate axes (right-hand rule: rotateZ(pi/2) takes +X to +Y).
template <class T> Mat4<T> rotateX(T radians) {
  const T c = cos(radians), s = sin(radians);
  return Mat4<T>::fromRows({T(1), T(0), T(0), T(0)}, {T(0), c, -s, T(0)}, {T(0), s, c, T(0)},
                           {T(0), T(0), T(0), T(1)});
}
template <class T> Mat4<T> rotateY(T radians) {
  const T c = cos(radians), s = sin(radians);
  return Mat4<T>::fromRows({c, T(0), s, T(0)}, {T(0), T(1), T(0), T(0)}, {-s, T(0), c, T(0)},
                           {T(0), T(0), T(0), T(1)});
}
template <class T> Mat4<T> rotateZ(T radians) {
  const T c = cos(radians), s = sin(radians);
  return Mat4<T>::fromRows({c, -s, T(0), T(0)}, {s, c, T(0), T(0)}, {T(0), T(0), T(1), T(0)},
                           {T(0), T(0), T(0), T(1)});
}

// Rotation by `radians` about `axis` through the origin, exactly glRotate's matrix (the axis is
// normalized first, as glRotate does; a zero axis gives NaN).
template <class T> Mat4<T> rotate(T radians, const Vec3<T>& axis) {
  const Vec3<T> a = normalize(axis);
  const T c = cos(radians), s = sin(radians), k = T(1) - c;
  const T x = a.x, y = a.y, z = a.z;
  return Mat4<T>::fromRows({x * x * k + c, x * y * k - z * s, x * z * k + y * s, T(0)},
                           {y * x * k + z * s, y * y * k + c, y * z * k - x * s, T(0)},
                           {x * z * k - y * s, y * z * k + x * s, z * z * k + c, T(0)},
                           {T(0), T(0), T(0), T(1)});
}

// Shear: each coordinate gains multiples of the other two. `ab` is how much coordinate a moves per unit
// of coordinate b:
//   x' = x + xy y + xz z,   y' = yx x + y + yz z,   z' = zx x + zy y + z.
template <class T> constexpr Mat4<T> shear(T xy, T xz, T yx, T yz, T zx, T zy) {
  return Mat4<T>::fromRows({T(1), xy, xz, T(0)}, {yx, T(1), yz, T(0)}, {zx, zy, T(1), T(0)},
                           {T(0), T(0), T(0), T(1)});
}

// ---- view ------------------------------------------------------------------------------------------------
// gluLookAt: f = normalize(center - eye), s = normalize(f x up), u = s x f; rows s, u, -f, then the
// translation by -eye. The eye maps to the origin, center onto the -Z axis, up into the +Y half of the
// YZ plane.
template <class T> Mat4<T> lookAt(const Vec3<T>& eye, const Vec3<T>& center, const Vec3<T>& up) {
  const Vec3<T> f = normalize(center - eye);
  const Vec3<T> s = normalize(cross(f, up));
  const Vec3<T> u = cross(s, f);
  return Mat4<T>::fromRows({s.x, s.y, s.z, -dot(s, eye)}, {u.x, u.y, u.z, -dot(u, eye)},
                           {-f.x, -f.y, -f.z, dot(f, eye)}, {T(0), T(0), T(0), T(1)});
}

// Left-handed lookAt (D3DXMatrixLookAtLH, transposed to column vectors): z = normalize(center - eye),
// x = normalize(up x z), y = z x x; center maps onto the +Z axis, up into +Y.
template <class T> Mat4<T> lookAtLH(const Vec3<T>& eye, const Vec3<T>& center, const Vec3<T>& up) {
  const Vec3<T> z = normalize(center - eye);
  const Vec3<T> x = normalize(cross(up, z));
  const Vec3<T> y = cross(z, x);
  return Mat4<T>::fromRows({x.x, x.y, x.z, -dot(x, eye)}, {y.x, y.y, y.z, -dot(y, eye)},
                           {z.x, z.y, z.z, -dot(z, eye)}, {T(0), T(0), T(0), T(1)});
}

// ---- projection (right-handed view space, looking down -Z)
// ------------------------------------------------- glFrustum: the view-space box x in [l, r], y in [b, t] at
// depth -n, with planes at -n and -f (0 < n < f). MinusOneToOne: z_ndc = -1 at -n, +1 at -f (glFrustum's
// matrix). ZeroToOne: 0 at -n, 1 at -f.
template <class T> Mat4<T> frustum(T l, T r, T b, T t, T n, T f, ClipDepth depth = ClipDepth::MinusOneToOne) {
  Mat4<T> m;
  m(0, 0) = T(2) * n / (r - l);
  m(0, 2) = (r + l) / (r - l);
  m(1, 1) = T(2) * n / (t - b);
  m(1, 2) = (t + b) / (t - b);
  if (depth == ClipDepth::MinusOneToOne) {
    m(2, 2) = -(f + n) / (f - n);
    m(2, 3) = -(T(2) * f * n) / (f - n);
  } else {
    m(2, 2) = -f / (f - n);
    m(2, 3) = -(f * n) / (f - n);
  }
  m(3, 2) = T(-1);
  return m;
}

// gluPerspective: vertical field of view fovy (radians), aspect = width / height, 0 < near < far.
// f = cot(fovy / 2) = cos(fovy / 2) / sin(fovy / 2) (as GLU computes it). Depth as frustum.
template <class T>
Mat4<T> perspective(T fovyRadians, T aspect, T near, T far, ClipDepth depth = ClipDepth::MinusOneToOne) {
  const T half = fovyRadians / T(2);
  const T f = cos(half) / sin(half);
  Mat4<T> m;
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  if (depth == ClipDepth::MinusOneToOne) {
    m(2, 2) = (far + near) / (near - far);
    m(2, 3) = (T(2) * far * near) / (near - far);
  } else {
    m(2, 2) = far / (near - far);
    m(2, 3) = (far * near) / (near - far);
  }
  m(3, 2) = T(-1);
  return m;
}

// glOrtho: the view-space box x in [l, r], y in [b, t], z in [-n, -f] (n, f are distances along -Z and
// may be negative). MinusOneToOne: z_ndc = -1 at -n, +1 at -f. ZeroToOne: 0 at -n, 1 at -f.
template <class T> Mat4<T> ortho(T l, T r, T b, T t, T n, T f, ClipDepth depth = ClipDepth::MinusOneToOne) {
  Mat4<T> m = Mat4<T>::identity();
  m(0, 0) = T(2) / (r - l);
  m(0, 3) = -(r + l) / (r - l);
  m(1, 1) = T(2) / (t - b);
  m(1, 3) = -(t + b) / (t - b);
  if (depth == ClipDepth::MinusOneToOne) {
    m(2, 2) = T(-2) / (f - n);
    m(2, 3) = -(f + n) / (f - n);
  } else {
    m(2, 2) = T(-1) / (f - n);
    m(2, 3) = -n / (f - n);
  }
  return m;
}

// ---- projection (left-handed view space, looking down +Z)
// -------------------------------------------------- D3DXMatrixPerspectiveFovLH for ZeroToOne (z_ndc = 0 at
// +near, 1 at +far, w = +z_view); the [-1, 1] variant maps +near to -1 and +far to +1.
template <class T>
Mat4<T> perspectiveLH(T fovyRadians, T aspect, T near, T far, ClipDepth depth = ClipDepth::ZeroToOne) {
  const T half = fovyRadians / T(2);
  const T f = cos(half) / sin(half);
  Mat4<T> m;
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  if (depth == ClipDepth::MinusOneToOne) {
    m(2, 2) = (far + near) / (far - near);
    m(2, 3) = -(T(2) * far * near) / (far - near);
  } else {
    m(2, 2) = far / (far - near);
    m(2, 3) = -(far * near) / (far - near);
  }
  m(3, 2) = T(1);
  return m;
}

// D3DXMatrixOrthoOffCenterLH for ZeroToOne (z_ndc = 0 at +n, 1 at +f); [-1, 1] maps +n to -1, +f to +1.
template <class T> Mat4<T> orthoLH(T l, T r, T b, T t, T n, T f, ClipDepth depth = ClipDepth::ZeroToOne) {
  Mat4<T> m = Mat4<T>::identity();
  m(0, 0) = T(2) / (r - l);
  m(0, 3) = -(r + l) / (r - l);
  m(1, 1) = T(2) / (t - b);
  m(1, 3) = -(t + b) / (t - b);
  if (depth == ClipDepth::MinusOneToOne) {
    m(2, 2) = T(2) / (f - n);
    m(2, 3) = -(f + n) / (f - n);
  } else {
    m(2, 2) = T(1) / (f - n);
    m(2, 3) = -n / (f - n);
  }
  return m;
}

// ---- normals ---------------------------------------------------------------------------------------------
// The matrix that transforms normals: inverse transpose of the upper-left 3x3, so that for a tangent t
// and normal n with n . t = 0, (N n) . (M t) = 0 under any invertible M (non-uniform scale included).
// Lengths are not preserved (renormalize transformed normals). A singular 3x3 gives inf / NaN.
template <class T> Mat3<T> normalMatrix(const Mat4<T>& m) { return transpose(inverse(Mat3<T>(m))); }

}  // namespace tessera
