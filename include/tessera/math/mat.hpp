// 3x3 and 4x4 matrices over T = float, double or simd::Float<N>, column-major like OpenGL / GLSL.
//
// Conventions:
//   - Storage is column-major: `col[c]` is column c, and m(row, c) == m.col[c][row]. A Mat4 laid out
//     in memory is the float[16] that glUniformMatrix4fv(..., GL_FALSE, ...) expects.
//   - Vectors are columns and matrices multiply on the left: p' = M p, and (A * B) p = A (B p), so in
//     A * B the transform B is applied first.
//   - Every product is summed in one fixed order, written out: M v = c0 x + c1 y + c2 z + c3 w, left to
//     right, and (A B).col[j] = A * B.col[j]. With -ffp-contract=off this makes a lane of
//     Mat4<float> * Vec4<Float<8>> the same bits as Mat4<float> * Vec4<float>.
//   - Scalar matrix times lane vector: shaders keep uniforms as Mat4f and transform lane vectors,
//     `Vec4<F> clip = mvp * Vec4<F>(pos, 1)`. operator*(const Mat4<float>&, const Vec4<Float<N>>&) (and
//     the Mat3 version) broadcasts each matrix element to all lanes; there is no separate transform().
//   - The default constructor gives the zero matrix; use identity() for the identity.
#pragma once

#include <tessera/math/vec.hpp>

namespace tessera {

template <class T> struct Mat4;

template <class T> struct Mat3 {
  Vec3<T> col[3];

  constexpr Mat3() : col{} {}
  constexpr Mat3(const Vec3<T>& c0, const Vec3<T>& c1, const Vec3<T>& c2) : col{c0, c1, c2} {}
  // Diagonal matrix d I.
  constexpr explicit Mat3(T d) : col{{d, T(0), T(0)}, {T(0), d, T(0)}, {T(0), T(0), d}} {}
  // Element-type conversion (e.g. Mat3f(Mat3d)): each element converted with T(u), i.e. rounded to
  // nearest for double -> float.
  template <class U>
  constexpr explicit Mat3(const Mat3<U>& o) : col{Vec3<T>(o.col[0]), Vec3<T>(o.col[1]), Vec3<T>(o.col[2])} {}
  // Upper-left 3x3 of a 4x4 (with element conversion when U != T).
  template <class U>
  constexpr explicit Mat3(const Mat4<U>& o)
      : col{Vec3<T>(o.col[0].xyz()), Vec3<T>(o.col[1].xyz()), Vec3<T>(o.col[2].xyz())} {}

  static constexpr Mat3 identity() { return Mat3(T(1)); }
  // The matrix with the given rows (reads like the written-out matrix).
  static constexpr Mat3 fromRows(const Vec3<T>& r0, const Vec3<T>& r1, const Vec3<T>& r2) {
    return Mat3({r0.x, r1.x, r2.x}, {r0.y, r1.y, r2.y}, {r0.z, r1.z, r2.z});
  }

  constexpr T& operator()(int row, int c) { return col[c][row]; }
  constexpr const T& operator()(int row, int c) const { return col[c][row]; }
  constexpr Vec3<T> row(int r) const { return {col[0][r], col[1][r], col[2][r]}; }
};

template <class T> struct Mat4 {
  Vec4<T> col[4];

  constexpr Mat4() : col{} {}
  constexpr Mat4(const Vec4<T>& c0, const Vec4<T>& c1, const Vec4<T>& c2, const Vec4<T>& c3)
      : col{c0, c1, c2, c3} {}
  // Diagonal matrix d I.
  constexpr explicit Mat4(T d)
      : col{{d, T(0), T(0), T(0)}, {T(0), d, T(0), T(0)}, {T(0), T(0), d, T(0)}, {T(0), T(0), T(0), d}} {}
  // Element-type conversion: `Mat4f m = Mat4f(mat4d)` (the project builds matrices in double and uses
  // them as float).
  template <class U>
  constexpr explicit Mat4(const Mat4<U>& o)
      : col{Vec4<T>(o.col[0]), Vec4<T>(o.col[1]), Vec4<T>(o.col[2]), Vec4<T>(o.col[3])} {}
  // Embeds a 3x3 as the upper-left block of an otherwise identity 4x4 (a linear map with no translation).
  constexpr explicit Mat4(const Mat3<T>& m)
      : col{{m.col[0], T(0)}, {m.col[1], T(0)}, {m.col[2], T(0)}, {T(0), T(0), T(0), T(1)}} {}

  static constexpr Mat4 identity() { return Mat4(T(1)); }
  static constexpr Mat4 fromRows(const Vec4<T>& r0, const Vec4<T>& r1, const Vec4<T>& r2, const Vec4<T>& r3) {
    return Mat4({r0.x, r1.x, r2.x, r3.x}, {r0.y, r1.y, r2.y, r3.y}, {r0.z, r1.z, r2.z, r3.z},
                {r0.w, r1.w, r2.w, r3.w});
  }

  constexpr T& operator()(int row, int c) { return col[c][row]; }
  constexpr const T& operator()(int row, int c) const { return col[c][row]; }
  constexpr Vec4<T> row(int r) const { return {col[0][r], col[1][r], col[2][r], col[3][r]}; }
};

using Mat3f = Mat3<float>;
using Mat4f = Mat4<float>;
using Mat3d = Mat3<double>;
using Mat4d = Mat4<double>;

// Upper-left 3x3 (same as the explicit constructor, reads better in expressions).
template <class T> constexpr Mat3<T> upperLeft(const Mat4<T>& m) { return Mat3<T>(m); }

// ---- comparison (exact, element-wise; for scalar T) ---------------------------------------------------
template <class T> constexpr bool operator==(const Mat3<T>& a, const Mat3<T>& b) {
  return a.col[0] == b.col[0] && a.col[1] == b.col[1] && a.col[2] == b.col[2];
}
template <class T> constexpr bool operator==(const Mat4<T>& a, const Mat4<T>& b) {
  return a.col[0] == b.col[0] && a.col[1] == b.col[1] && a.col[2] == b.col[2] && a.col[3] == b.col[3];
}

// ---- matrix * vector: r = c0 x + c1 y + c2 z (+ c3 w), left to right ----------------------------------
template <class T> constexpr Vec3<T> operator*(const Mat3<T>& m, const Vec3<T>& v) {
  return {m.col[0].x * v.x + m.col[1].x * v.y + m.col[2].x * v.z,
          m.col[0].y * v.x + m.col[1].y * v.y + m.col[2].y * v.z,
          m.col[0].z * v.x + m.col[1].z * v.y + m.col[2].z * v.z};
}
template <class T> constexpr Vec4<T> operator*(const Mat4<T>& m, const Vec4<T>& v) {
  return {m.col[0].x * v.x + m.col[1].x * v.y + m.col[2].x * v.z + m.col[3].x * v.w,
          m.col[0].y * v.x + m.col[1].y * v.y + m.col[2].y * v.z + m.col[3].y * v.w,
          m.col[0].z * v.x + m.col[1].z * v.y + m.col[2].z * v.z + m.col[3].z * v.w,
          m.col[0].w * v.x + m.col[1].w * v.y + m.col[2].w * v.z + m.col[3].w * v.w};
}
// Scalar (uniform) matrix times lane vector: each element is broadcast, the sums are in the same order
// as above, so lane i equals the Mat4f * Vec4f result for lane i's vector, bit for bit.
template <int N> Vec3<simd::Float<N>> operator*(const Mat3<float>& m, const Vec3<simd::Float<N>>& v) {
  using F = simd::Float<N>;
  return {F(m.col[0].x) * v.x + F(m.col[1].x) * v.y + F(m.col[2].x) * v.z,
          F(m.col[0].y) * v.x + F(m.col[1].y) * v.y + F(m.col[2].y) * v.z,
          F(m.col[0].z) * v.x + F(m.col[1].z) * v.y + F(m.col[2].z) * v.z};
}
template <int N> Vec4<simd::Float<N>> operator*(const Mat4<float>& m, const Vec4<simd::Float<N>>& v) {
  using F = simd::Float<N>;
  return {F(m.col[0].x) * v.x + F(m.col[1].x) * v.y + F(m.col[2].x) * v.z + F(m.col[3].x) * v.w,
          F(m.col[0].y) * v.x + F(m.col[1].y) * v.y + F(m.col[2].y) * v.z + F(m.col[3].y) * v.w,
          F(m.col[0].z) * v.x + F(m.col[1].z) * v.y + F(m.col[2].z) * v.z + F(m.col[3].z) * v.w,
          F(m.col[0].w) * v.x + F(m.col[1].w) * v.y + F(m.col[2].w) * v.z + F(m.col[3].w) * v.w};
}

// Affine helpers: a point (w = 1) and a direction (w = 0) through a 4x4, without the projective
// divide: exactly M * Vec4(p, 1) and M * Vec4(d, 0) with the w row dropped.
template <class M, class V> auto transformPoint(const Mat4<M>& m, const Vec3<V>& p) {
  return (m * Vec4<V>(p, V(1.0f))).xyz();
}
template <class M, class V> auto transformDirection(const Mat4<M>& m, const Vec3<V>& d) {
  return (m * Vec4<V>(d, V(0.0f))).xyz();
}

// ---- matrix * matrix: (A B).col[j] = A * B.col[j] ------------------------------------------------------
template <class T> constexpr Mat3<T> operator*(const Mat3<T>& a, const Mat3<T>& b) {
  return {a * b.col[0], a * b.col[1], a * b.col[2]};
}
template <class T> constexpr Mat4<T> operator*(const Mat4<T>& a, const Mat4<T>& b) {
  return {a * b.col[0], a * b.col[1], a * b.col[2], a * b.col[3]};
}
template <class T> constexpr Mat3<T>& operator*=(Mat3<T>& a, const Mat3<T>& b) { return a = a * b; }
template <class T> constexpr Mat4<T>& operator*=(Mat4<T>& a, const Mat4<T>& b) { return a = a * b; }

// ---- transpose
// ---------------------------------------------------------------------------------------------
template <class T> constexpr Mat3<T> transpose(const Mat3<T>& m) { return {m.row(0), m.row(1), m.row(2)}; }
template <class T> constexpr Mat4<T> transpose(const Mat4<T>& m) {
  return {m.row(0), m.row(1), m.row(2), m.row(3)};
}

// ---- determinant and inverse ---------------------------------------------------------------------------
// det = c0 . (c1 x c2) (the scalar triple product of the columns).
template <class T> constexpr T determinant(const Mat3<T>& m) {
  return dot(m.col[0], cross(m.col[1], m.col[2]));
}

// inverse(m) = adj(m) / det(m): the rows of the adjugate are c1 x c2, c2 x c0, c0 x c1. Never throws;
// a singular matrix (det = 0) gives inf / NaN elements, a nearly singular one large, inaccurate ones.
// Callers that can see singular matrices test determinant() first.
template <class T> constexpr Mat3<T> inverse(const Mat3<T>& m) {
  const Vec3<T> r0 = cross(m.col[1], m.col[2]);
  const Vec3<T> r1 = cross(m.col[2], m.col[0]);
  const Vec3<T> r2 = cross(m.col[0], m.col[1]);
  const T det = dot(m.col[0], r0);
  return Mat3<T>::fromRows(r0 / det, r1 / det, r2 / det);
}

namespace detail {
// The twelve 2x2 minors of the top two rows (s) and the bottom two rows (c) of a 4x4 (Laplace expansion
// by complementary minors, as in Eberly, "The Laplace Expansion Theorem"). det and the adjugate are
// both built from them, which is cheaper and no less accurate than 16 separate 3x3 cofactors.
template <class T> struct Minors4 {
  T s0, s1, s2, s3, s4, s5, c0, c1, c2, c3, c4, c5;
  constexpr explicit Minors4(const Mat4<T>& a) {
    s0 = a(0, 0) * a(1, 1) - a(1, 0) * a(0, 1);
    s1 = a(0, 0) * a(1, 2) - a(1, 0) * a(0, 2);
    s2 = a(0, 0) * a(1, 3) - a(1, 0) * a(0, 3);
    s3 = a(0, 1) * a(1, 2) - a(1, 1) * a(0, 2);
    s4 = a(0, 1) * a(1, 3) - a(1, 1) * a(0, 3);
    s5 = a(0, 2) * a(1, 3) - a(1, 2) * a(0, 3);
    c5 = a(2, 2) * a(3, 3) - a(3, 2) * a(2, 3);
    c4 = a(2, 1) * a(3, 3) - a(3, 1) * a(2, 3);
    c3 = a(2, 1) * a(3, 2) - a(3, 1) * a(2, 2);
    c2 = a(2, 0) * a(3, 3) - a(3, 0) * a(2, 3);
    c1 = a(2, 0) * a(3, 2) - a(3, 0) * a(2, 2);
    c0 = a(2, 0) * a(3, 1) - a(3, 0) * a(2, 1);
  }
  constexpr T det() const { return s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0; }
};
}  // namespace detail

template <class T> constexpr T determinant(const Mat4<T>& m) { return detail::Minors4<T>(m).det(); }

// inverse(m) = adj(m) / det(m) for a general 4x4 (not assumed affine), each element divided by det
// (rather than multiplied by 1 / det: one rounding fewer). Works for float, double and lane types.
// Never throws: a singular matrix gives inf / NaN elements (0 / 0 or x / 0), a nearly singular one
// large, inaccurate ones. Build in double (Mat4d) where accuracy matters and convert the result.
template <class T> constexpr Mat4<T> inverse(const Mat4<T>& a) {
  const detail::Minors4<T> k(a);
  const T det = k.det();
  const Vec4<T> r0{
      a(1, 1) * k.c5 - a(1, 2) * k.c4 + a(1, 3) * k.c3, -a(0, 1) * k.c5 + a(0, 2) * k.c4 - a(0, 3) * k.c3,
      a(3, 1) * k.s5 - a(3, 2) * k.s4 + a(3, 3) * k.s3, -a(2, 1) * k.s5 + a(2, 2) * k.s4 - a(2, 3) * k.s3};
  const Vec4<T> r1{
      -a(1, 0) * k.c5 + a(1, 2) * k.c2 - a(1, 3) * k.c1, a(0, 0) * k.c5 - a(0, 2) * k.c2 + a(0, 3) * k.c1,
      -a(3, 0) * k.s5 + a(3, 2) * k.s2 - a(3, 3) * k.s1, a(2, 0) * k.s5 - a(2, 2) * k.s2 + a(2, 3) * k.s1};
  const Vec4<T> r2{
      a(1, 0) * k.c4 - a(1, 1) * k.c2 + a(1, 3) * k.c0, -a(0, 0) * k.c4 + a(0, 1) * k.c2 - a(0, 3) * k.c0,
      a(3, 0) * k.s4 - a(3, 1) * k.s2 + a(3, 3) * k.s0, -a(2, 0) * k.s4 + a(2, 1) * k.s2 - a(2, 3) * k.s0};
  const Vec4<T> r3{
      -a(1, 0) * k.c3 + a(1, 1) * k.c1 - a(1, 2) * k.c0, a(0, 0) * k.c3 - a(0, 1) * k.c1 + a(0, 2) * k.c0,
      -a(3, 0) * k.s3 + a(3, 1) * k.s1 - a(3, 2) * k.s0, a(2, 0) * k.s3 - a(2, 1) * k.s1 + a(2, 2) * k.s0};
  return Mat4<T>::fromRows(r0 / det, r1 / det, r2 / det, r3 / det);
}

}  // namespace tessera
