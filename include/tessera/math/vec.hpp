// Small vectors over a scalar or lane type T (float, double, simd::Float<N>).
// Arithmetic is component-wise and written out in a fixed order, so a lane of
// Vec3<Float<8>> computes the same bits as a Vec3<float>.
#pragma once

#include <tessera/simd/lanes.hpp>

namespace tessera {

template <class T> struct Vec2 {
  T x{}, y{};
  constexpr Vec2() = default;
  constexpr Vec2(T x_, T y_) : x(x_), y(y_) {}
  constexpr explicit Vec2(T s) : x(s), y(s) {}
  template <class U> constexpr explicit Vec2(const Vec2<U>& o) : x(T(o.x)), y(T(o.y)) {}
  constexpr T& operator[](int i) { return i == 0 ? x : y; }
  constexpr const T& operator[](int i) const { return i == 0 ? x : y; }
};

template <class T> struct Vec3 {
  T x{}, y{}, z{};
  constexpr Vec3() = default;
  constexpr Vec3(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}
  constexpr explicit Vec3(T s) : x(s), y(s), z(s) {}
  constexpr Vec3(const Vec2<T>& v, T z_) : x(v.x), y(v.y), z(z_) {}
  template <class U> constexpr explicit Vec3(const Vec3<U>& o) : x(T(o.x)), y(T(o.y)), z(T(o.z)) {}
  constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr const T& operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr Vec2<T> xy() const { return {x, y}; }
};

template <class T> struct Vec4 {
  T x{}, y{}, z{}, w{};
  constexpr Vec4() = default;
  constexpr Vec4(T x_, T y_, T z_, T w_) : x(x_), y(y_), z(z_), w(w_) {}
  constexpr explicit Vec4(T s) : x(s), y(s), z(s), w(s) {}
  constexpr Vec4(const Vec3<T>& v, T w_) : x(v.x), y(v.y), z(v.z), w(w_) {}
  template <class U> constexpr explicit Vec4(const Vec4<U>& o) : x(T(o.x)), y(T(o.y)), z(T(o.z)), w(T(o.w)) {}
  constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w)); }
  constexpr const T& operator[](int i) const { return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w)); }
  constexpr Vec3<T> xyz() const { return {x, y, z}; }
  constexpr Vec2<T> xy() const { return {x, y}; }
};

using Vec2f = Vec2<float>;
using Vec3f = Vec3<float>;
using Vec4f = Vec4<float>;
using Vec2d = Vec2<double>;
using Vec3d = Vec3<double>;
using Vec4d = Vec4<double>;
using Vec2i = Vec2<int>;

// ---- component-wise operators ----------------------------------------------
#define TESSERA_VEC_OPS(V, APPLY)                                                                \
  template <class T> constexpr V<T> operator+(const V<T>& a, const V<T>& b) { return APPLY(+); } \
  template <class T> constexpr V<T> operator-(const V<T>& a, const V<T>& b) { return APPLY(-); } \
  template <class T> constexpr V<T> operator*(const V<T>& a, const V<T>& b) { return APPLY(*); } \
  template <class T> constexpr V<T> operator/(const V<T>& a, const V<T>& b) { return APPLY(/); } \
  template <class T> constexpr V<T> operator*(const V<T>& a, T s) { return a * V<T>(s); }        \
  template <class T> constexpr V<T> operator*(T s, const V<T>& a) { return V<T>(s) * a; }        \
  template <class T> constexpr V<T> operator/(const V<T>& a, T s) { return a / V<T>(s); }        \
  template <class T> constexpr V<T>& operator+=(V<T>& a, const V<T>& b) { return a = a + b; }    \
  template <class T> constexpr V<T>& operator-=(V<T>& a, const V<T>& b) { return a = a - b; }    \
  template <class T> constexpr V<T>& operator*=(V<T>& a, const V<T>& b) { return a = a * b; }    \
  template <class T> constexpr V<T>& operator*=(V<T>& a, T s) { return a = a * s; }

#define TESSERA_APPLY2(op) \
  { a.x op b.x, a.y op b.y }
#define TESSERA_APPLY3(op) \
  { a.x op b.x, a.y op b.y, a.z op b.z }
#define TESSERA_APPLY4(op) \
  { a.x op b.x, a.y op b.y, a.z op b.z, a.w op b.w }
TESSERA_VEC_OPS(Vec2, TESSERA_APPLY2)
TESSERA_VEC_OPS(Vec3, TESSERA_APPLY3)
TESSERA_VEC_OPS(Vec4, TESSERA_APPLY4)
#undef TESSERA_APPLY2
#undef TESSERA_APPLY3
#undef TESSERA_APPLY4
#undef TESSERA_VEC_OPS

template <class T> constexpr Vec2<T> operator-(const Vec2<T>& a) { return {-a.x, -a.y}; }
template <class T> constexpr Vec3<T> operator-(const Vec3<T>& a) { return {-a.x, -a.y, -a.z}; }
template <class T> constexpr Vec4<T> operator-(const Vec4<T>& a) { return {-a.x, -a.y, -a.z, -a.w}; }

template <class T> constexpr bool operator==(const Vec2<T>& a, const Vec2<T>& b) {
  return a.x == b.x && a.y == b.y;
}
template <class T> constexpr bool operator==(const Vec3<T>& a, const Vec3<T>& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}
template <class T> constexpr bool operator==(const Vec4<T>& a, const Vec4<T>& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w;
}

// ---- geometric functions (left-to-right sums, no fusing) -------------------
template <class T> constexpr T dot(const Vec2<T>& a, const Vec2<T>& b) { return a.x * b.x + a.y * b.y; }
template <class T> constexpr T dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T> constexpr T dot(const Vec4<T>& a, const Vec4<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}
template <class T> constexpr Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

namespace detail {
template <class T> T vsqrt(T x) { return simd::sqrt(x); }
inline double vsqrt(double x) { return std::sqrt(x); }
}  // namespace detail

template <class V> auto length(const V& v) { return detail::vsqrt(dot(v, v)); }
// normalize(v) = v / length(v). A zero vector gives NaNs, as in GLSL.
template <class V> V normalize(const V& v) {
  const auto len = length(v);
  return v / len;
}
template <class T> constexpr Vec3<T> reflect(const Vec3<T>& i, const Vec3<T>& n) {
  return i - n * (T(2) * dot(n, i));
}

template <class T> Vec2<T> vmin(const Vec2<T>& a, const Vec2<T>& b) {
  using simd::min;
  return {min(a.x, b.x), min(a.y, b.y)};
}
template <class T> Vec3<T> vmin(const Vec3<T>& a, const Vec3<T>& b) {
  using simd::min;
  return {min(a.x, b.x), min(a.y, b.y), min(a.z, b.z)};
}
template <class T> Vec3<T> vmax(const Vec3<T>& a, const Vec3<T>& b) {
  using simd::max;
  return {max(a.x, b.x), max(a.y, b.y), max(a.z, b.z)};
}
template <class T> Vec4<T> vmin(const Vec4<T>& a, const Vec4<T>& b) {
  using simd::min;
  return {min(a.x, b.x), min(a.y, b.y), min(a.z, b.z), min(a.w, b.w)};
}
template <class T> Vec4<T> vmax(const Vec4<T>& a, const Vec4<T>& b) {
  using simd::max;
  return {max(a.x, b.x), max(a.y, b.y), max(a.z, b.z), max(a.w, b.w)};
}
// mix(a, b, t) = a + (b - a) t, GLSL's linear interpolation.
template <class V, class T> V mix(const V& a, const V& b, T t) { return a + (b - a) * t; }

}  // namespace tessera
