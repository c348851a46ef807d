// Quaternions for rotations, Quat<T> with T = float or double (scalar code: slerp and fromMat3 branch).
//
// Conventions:
//   - q = w + x i + y j + z k, stored {x, y, z, w}; the default value is the identity {0, 0, 0, 1}.
//   - fromAxisAngle(axis, a) rotates by a radians about axis with the right-hand rule, the same rotation
//     as rotate(a, axis) in transform.hpp: toMat3(fromAxisAngle(axis, a)) == the upper 3x3 of it.
//   - Products are Hamilton products, and a * b means "b first, then a", like matrices:
//     rotate(a * b, v) == rotate(a, rotate(b, v)) and toMat3(a * b) == toMat3(a) * toMat3(b).
//   - rotate(), toMat3() and toMat4() assume a unit quaternion (they do not renormalize).
//   - sin / cos / atan2 are the deterministic ones from functions.hpp for float and double alike.
#pragma once

#include <tessera/math/functions.hpp>
#include <tessera/math/mat.hpp>

namespace tessera {

template <class T> struct Quat {
  T x{}, y{}, z{}, w{T(1)};

  constexpr Quat() = default;
  constexpr Quat(T x_, T y_, T z_, T w_) : x(x_), y(y_), z(z_), w(w_) {}
  constexpr Quat(const Vec3<T>& v, T w_) : x(v.x), y(v.y), z(v.z), w(w_) {}
  template <class U> constexpr explicit Quat(const Quat<U>& o) : x(T(o.x)), y(T(o.y)), z(T(o.z)), w(T(o.w)) {}

  static constexpr Quat identity() { return {T(0), T(0), T(0), T(1)}; }
  constexpr Vec3<T> xyz() const { return {x, y, z}; }
};

using Quatf = Quat<float>;
using Quatd = Quat<double>;

template <class T> constexpr bool operator==(const Quat<T>& a, const Quat<T>& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w;
}
template <class T> constexpr Quat<T> operator+(const Quat<T>& a, const Quat<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w};
}
template <class T> constexpr Quat<T> operator-(const Quat<T>& a, const Quat<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w};
}
template <class T> constexpr Quat<T> operator-(const Quat<T>& a) { return {-a.x, -a.y, -a.z, -a.w}; }
template <class T> constexpr Quat<T> operator*(const Quat<T>& a, T s) {
  return {a.x * s, a.y * s, a.z * s, a.w * s};
}
template <class T> constexpr Quat<T> operator*(T s, const Quat<T>& a) { return a * s; }

// Hamilton product: (a * b) applies b first, then a (see the header comment).
template <class T> constexpr Quat<T> operator*(const Quat<T>& a, const Quat<T>& b) {
  return {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,  //
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,  //
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,  //
          a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}

template <class T> constexpr T dot(const Quat<T>& a, const Quat<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}
template <class T> T length(const Quat<T>& q) { return detail::vsqrt(dot(q, q)); }
// q / |q|. A zero quaternion gives NaNs.
template <class T> Quat<T> normalize(const Quat<T>& q) {
  const T len = length(q);
  return {q.x / len, q.y / len, q.z / len, q.w / len};
}
template <class T> constexpr Quat<T> conjugate(const Quat<T>& q) { return {-q.x, -q.y, -q.z, q.w}; }
// conjugate / |q|^2: the inverse for any nonzero q (for a unit q, equal to the conjugate up to rounding).
template <class T> constexpr Quat<T> inverse(const Quat<T>& q) {
  const T n = dot(q, q);
  return {-q.x / n, -q.y / n, -q.z / n, q.w / n};
}

// Rotation by `radians` about `axis` (normalized here; a zero axis gives NaN): {axis sin(a/2), cos(a/2)}.
template <class T> Quat<T> fromAxisAngle(const Vec3<T>& axis, T radians) {
  const Vec3<T> a = normalize(axis);
  const T half = radians / T(2);
  const T s = sin(half);
  return {a * s, cos(half)};
}

// v rotated by the unit quaternion q: v + w t + u x t with u = q.xyz, t = 2 (u x v) (the expanded
// q v q*, 15 multiplies instead of two quaternion products).
template <class T> Vec3<T> rotate(const Quat<T>& q, const Vec3<T>& v) {
  const Vec3<T> u = q.xyz();
  const Vec3<T> t = cross(u, v) * T(2);
  return v + t * q.w + cross(u, t);
}

// Rotation matrix of the unit quaternion q.
template <class T> Mat3<T> toMat3(const Quat<T>& q) {
  const T xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const T xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  const T wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  return Mat3<T>::fromRows({T(1) - T(2) * (yy + zz), T(2) * (xy - wz), T(2) * (xz + wy)},
                           {T(2) * (xy + wz), T(1) - T(2) * (xx + zz), T(2) * (yz - wx)},
                           {T(2) * (xz - wy), T(2) * (yz + wx), T(1) - T(2) * (xx + yy)});
}
template <class T> Mat4<T> toMat4(const Quat<T>& q) { return Mat4<T>(toMat3(q)); }

// The unit quaternion of a rotation matrix (orthonormal, det +1; otherwise the result is the rotation
// "nearest" only in a loose sense). Shepperd's method: take the square root of the largest of
// 1 + trace, 1 + 2 m00 - trace, ... so the divisor is never small. The result has an arbitrary sign
// (q and -q are the same rotation); it is normalized before returning.
template <class T> Quat<T> fromMat3(const Mat3<T>& m) {
  const T m00 = m(0, 0), m11 = m(1, 1), m22 = m(2, 2);
  const T trace = m00 + m11 + m22;
  Quat<T> q;
  if (trace > m00 && trace > m11 && trace > m22) {
    const T s = detail::vsqrt(T(1) + trace) * T(2);  // s = 4 w
    q = {(m(2, 1) - m(1, 2)) / s, (m(0, 2) - m(2, 0)) / s, (m(1, 0) - m(0, 1)) / s, s / T(4)};
  } else if (m00 >= m11 && m00 >= m22) {
    const T s = detail::vsqrt(T(1) + m00 - m11 - m22) * T(2);  // s = 4 x
    q = {s / T(4), (m(0, 1) + m(1, 0)) / s, (m(0, 2) + m(2, 0)) / s, (m(2, 1) - m(1, 2)) / s};
  } else if (m11 >= m22) {
    const T s = detail::vsqrt(T(1) + m11 - m00 - m22) * T(2);  // s = 4 y
    q = {(m(0, 1) + m(1, 0)) / s, s / T(4), (m(1, 2) + m(2, 1)) / s, (m(0, 2) - m(2, 0)) / s};
  } else {
    const T s = detail::vsqrt(T(1) + m22 - m00 - m11) * T(2);  // s = 4 z
    q = {(m(0, 2) + m(2, 0)) / s, (m(1, 2) + m(2, 1)) / s, s / T(4), (m(1, 0) - m(0, 1)) / s};
  }
  return normalize(q);
}

// Normalized linear interpolation, normalize(a + (b - a) t), along the shorter arc (b is negated when
// a . b < 0). Cheap; its angular speed is not constant.
template <class T> Quat<T> nlerp(const Quat<T>& a, Quat<T> b, T t) {
  if (dot(a, b) < T(0)) b = -b;
  return normalize(a + (b - a) * t);
}

// Spherical linear interpolation of unit quaternions along the shorter arc (b is negated when
// a . b < 0), at constant angular speed: slerp(a, b, 0) = a, slerp(a, b, 1) = b (or -b, the same
// rotation). The angle between them is theta = 2 atan2(|a - b|, |a + b|), well conditioned even where
// acos(a . b) is not. When a . b > 0.9995 (theta < ~1.8 degrees) the sin(theta) divisor loses
// precision and it falls back to nlerp, which is then within ~1e-7 of the exact arc.
template <class T> Quat<T> slerp(const Quat<T>& a, Quat<T> b, T t) {
  T d = dot(a, b);
  if (d < T(0)) {
    b = -b;
    d = -d;
  }
  if (d > T(0.9995)) return normalize(a + (b - a) * t);
  const T theta = T(2) * atan2(length(a - b), length(a + b));
  const T s = sin(theta);
  const T wa = sin((T(1) - t) * theta) / s;
  const T wb = sin(t * theta) / s;
  return a * wa + b * wb;
}

}  // namespace tessera
