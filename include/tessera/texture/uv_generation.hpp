// Texture coordinates for meshes without them (R5): planar, spherical, cylindrical and box (per-normal
// planar) projections, lane-generic (F = float or simd::Float<N>) so a vertex shader can compute them,
// and generateUvs() to fill a UV array for a vertex array once, on the CPU.
//
// Every projection works in a UvFrame: a point p becomes local coordinates
//     l = (dot(p - origin, xAxis), dot(p - origin, yAxis), dot(p - origin, zAxis))
// (the axes are used as given; pass an orthonormal set for undistorted results), yAxis being the "up"
// axis (the pole axis of the sphere, the axis of the cylinder). The projection gives (u, v), then
// uv = (u, v) * scale + offset.
//
// Conventions (identical for all projections): v grows along +yAxis, as OpenGL's t. Textures are stored
// with row 0 at t = 0 (texture.hpp), and images are read top row first (readPng/readJpeg), so an image
// uploaded as read appears upside down unless v is flipped: scale.y = -1, offset.y = 1 gives v' = 1 - v.
//   planar:      (u, v) = (l.x, l.y): a parallel projection along -zAxis.
//   spherical:   azimuth phi = atan2(l.z, l.x) in [-pi, pi], elevation theta = asin(l.y / |l|):
//                u = 0.5 + phi / (2 pi), v = 0.5 + theta / pi. Known points: +x -> (0.5, 0.5),
//                +z -> (0.75, 0.5), -z -> (0.25, 0.5), +y pole -> v = 1, -y pole -> v = 0.
//                Seam: the half-plane l.x < 0, l.z = 0 (-x), where u jumps from 1 (l.z > 0 approaching)
//                to 0 (l.z < 0). Points exactly on it get u = 1: the frame's dot products make l.z = +0
//                (a sum with a +0 term is +0), and atan2(+0, x < 0) = +pi. Poles and the axis: where
//                l.x = l.z = 0 the azimuth is undefined and u = 0.5; at l = 0 both are 0.5.
//   cylindrical: u as spherical (same seam, u = 0.5 on the axis), v = l.y (height along the axis).
//   box:         planar onto the frame plane most facing the normal n (in local axes, the largest of
//                |n.x|, |n.y|, |n.z|; ties go to x, then y), oriented so that each face reads unmirrored
//                from outside: +x (-l.z, l.y), -x (l.z, l.y), +y (l.x, -l.z), -y (l.x, l.z),
//                +z (l.x, l.y), -z (-l.x, l.y).
// A mesh whose triangles straddle the spherical or cylindrical seam gets u running back across the whole
// texture on those triangles; fixing that needs duplicated seam vertices, which these functions (one
// vertex at a time) do not make.
// Determinism: atan2 and asin come from math/functions.hpp, so a lane gives the same bits as float.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include <tessera/core/error.hpp>
#include <tessera/math/functions.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/simd/lanes.hpp>

namespace tessera {

struct UvFrame {
  Vec3f origin{0.0f, 0.0f, 0.0f};
  Vec3f xAxis{1.0f, 0.0f, 0.0f};
  Vec3f yAxis{0.0f, 1.0f, 0.0f};  // up: the sphere's poles, the cylinder's axis
  Vec3f zAxis{0.0f, 0.0f, 1.0f};
  Vec2f scale{1.0f, 1.0f};
  Vec2f offset{0.0f, 0.0f};
};

enum class UvProjection : uint8_t { Planar, Spherical, Cylindrical, Box };

namespace detail::uv {

using fn::sel;
constexpr float kInvTwoPi = 0.15915494309189535f, kInvPi = 0.3183098861837907f;

template <class F> Vec3<F> local(const Vec3<F>& p, const UvFrame& f) {
  const Vec3<F> d{p.x - F(f.origin.x), p.y - F(f.origin.y), p.z - F(f.origin.z)};
  const auto axis = [](const Vec3f& a) { return Vec3<F>{F(a.x), F(a.y), F(a.z)}; };
  return {dot(d, axis(f.xAxis)), dot(d, axis(f.yAxis)), dot(d, axis(f.zAxis))};
}

template <class F> Vec2<F> finish(F u, F v, const UvFrame& f) {
  return {u * F(f.scale.x) + F(f.offset.x), v * F(f.scale.y) + F(f.offset.y)};
}

// u = 0.5 + atan2(z, x) / 2pi, and 0.5 on the axis.
template <class F> F azimuthU(const Vec3<F>& l) {
  const F u = F(0.5f) + tessera::atan2(l.z, l.x) * F(kInvTwoPi);
  return sel<F>(fn::mAnd(l.x == F(0.0f), l.z == F(0.0f)), F(0.5f), u);
}

}  // namespace detail::uv

template <LaneFloat F> Vec2<F> planarUv(const Vec3<F>& p, const UvFrame& frame = {}) {
  const Vec3<F> l = detail::uv::local(p, frame);
  return detail::uv::finish(l.x, l.y, frame);
}

template <LaneFloat F> Vec2<F> sphericalUv(const Vec3<F>& p, const UvFrame& frame = {}) {
  using namespace detail::uv;
  const Vec3<F> l = local(p, frame);
  const F r = simd::sqrt(dot(l, l));
  const F s = sel<F>(r == F(0.0f), F(0.0f), simd::min(simd::max(l.y / r, F(-1.0f)), F(1.0f)));
  return finish(azimuthU(l), F(0.5f) + tessera::asin(s) * F(kInvPi), frame);
}

template <LaneFloat F> Vec2<F> cylindricalUv(const Vec3<F>& p, const UvFrame& frame = {}) {
  using namespace detail::uv;
  const Vec3<F> l = local(p, frame);
  return finish(azimuthU(l), l.y, frame);
}

// Box mapping: `n` is the vertex normal (any length; in world space, projected onto the frame's axes).
template <LaneFloat F> Vec2<F> boxUv(const Vec3<F>& p, const Vec3<F>& n, const UvFrame& frame = {}) {
  using namespace detail::uv;
  const Vec3<F> l = local(p, frame);
  const Vec3f zero{0.0f, 0.0f, 0.0f};
  UvFrame axes;  // the normal in local axes: the same dot products, without the origin
  axes.origin = zero;
  axes.xAxis = frame.xAxis;
  axes.yAxis = frame.yAxis;
  axes.zAxis = frame.zAxis;
  const Vec3<F> m = local(n, axes);
  const F ax = simd::abs(m.x), ay = simd::abs(m.y), az = simd::abs(m.z);
  const auto useX = detail::fn::mAnd(ax >= ay, ax >= az);
  const auto useY = detail::fn::mAnd(detail::fn::mNot(useX), ay >= az);
  const F zero1(0.0f);
  const F ux = sel<F>(m.x >= zero1, -l.z, l.z), uy = l.x, uz = sel<F>(m.z >= zero1, l.x, -l.x);
  const F vx = l.y, vy = sel<F>(m.y >= zero1, -l.z, l.z), vz = l.y;
  const F u = sel<F>(useX, ux, sel<F>(useY, uy, uz));
  const F v = sel<F>(useX, vx, sel<F>(useY, vy, vz));
  return finish(u, v, frame);
}

template <LaneFloat F>
Vec2<F> projectUv(UvProjection projection, const Vec3<F>& p, const Vec3<F>& n, const UvFrame& frame = {}) {
  switch (projection) {
    case UvProjection::Planar: return planarUv(p, frame);
    case UvProjection::Spherical: return sphericalUv(p, frame);
    case UvProjection::Cylindrical: return cylindricalUv(p, frame);
    case UvProjection::Box: return boxUv(p, n, frame);
  }
  return planarUv(p, frame);
}

// A frame for `positions` that maps their bounding box onto [0, 1]: origin at the box's centre (min
// corner for Planar/Box), axes x/y/z, and scale/offset so that planar and box u, v and cylindrical v
// cover [0, 1] over the box's x and y extents (a zero extent keeps scale 1). Spherical and cylindrical
// u need no fitting. Empty input gives the default frame.
inline UvFrame fitUvFrame(UvProjection projection, std::span<const Vec3f> positions) {
  UvFrame f;
  if (positions.empty()) return f;
  Vec3f lo = positions[0], hi = positions[0];
  for (const Vec3f& p : positions) {
    lo = vmin(lo, p);
    hi = vmax(hi, p);
  }
  const Vec3f size = hi - lo;
  const bool planar = projection == UvProjection::Planar || projection == UvProjection::Box;
  f.origin = planar ? lo : Vec3f{(lo.x + hi.x) * 0.5f, (lo.y + hi.y) * 0.5f, (lo.z + hi.z) * 0.5f};
  const float big = std::max(size.x, std::max(size.y, size.z));
  if (planar) {
    // One scale for both axes (no stretching), from the largest extent.
    const float s = big > 0.0f ? 1.0f / big : 1.0f;
    f.scale = {s, s};
  } else if (projection == UvProjection::Cylindrical) {
    f.scale.y = size.y > 0.0f ? 1.0f / size.y : 1.0f;
    f.offset.y = 0.5f;  // l.y in [-size/2, size/2] -> [0, 1]
  }
  return f;
}

// Fills out[i] with the projection of positions[i] (and normals[i] for Box, which needs one normal per
// position; the other projections ignore `normals`, which may be empty). Throws tessera::Error
// (Mismatch) when the sizes differ.
inline void generateUvs(UvProjection projection, std::span<const Vec3f> positions,
                        std::span<const Vec3f> normals, std::span<Vec2f> out, const UvFrame& frame = {}) {
  if (out.size() != positions.size()) {
    throw Error(ErrorCode::Mismatch, "generateUvs: " + std::to_string(out.size()) + " UVs for " +
                                         std::to_string(positions.size()) + " positions");
  }
  if (projection == UvProjection::Box && normals.size() != positions.size()) {
    throw Error(ErrorCode::Mismatch, "generateUvs: box projection needs one normal per position, got " +
                                         std::to_string(normals.size()) + " for " +
                                         std::to_string(positions.size()));
  }
  for (size_t i = 0; i < positions.size(); ++i) {
    const Vec3f n = projection == UvProjection::Box ? normals[i] : Vec3f{0.0f, 0.0f, 1.0f};
    out[i] = projectUv(projection, positions[i], n, frame);
  }
}

inline std::vector<Vec2f> generateUvs(UvProjection projection, std::span<const Vec3f> positions,
                                      const UvFrame& frame = {}, std::span<const Vec3f> normals = {}) {
  std::vector<Vec2f> out(positions.size());
  generateUvs(projection, positions, normals, out, frame);
  return out;
}

// Interleaved vertex arrays: vertex i's position is 3 floats at positions + i * positionStride bytes
// (normals likewise, may be null unless Box), and its UV is written as 2 floats at
// uvs + i * uvStride bytes (e.g. into the same interleaved buffer).
inline void generateUvs(UvProjection projection, size_t count, const void* positions, size_t positionStride,
                        const void* normals, size_t normalStride, void* uvs, size_t uvStride,
                        const UvFrame& frame = {}) {
  if (count == 0) return;
  if (!positions || !uvs || (projection == UvProjection::Box && !normals)) {
    throw Error(ErrorCode::InvalidArgument, "generateUvs: null position, normal or UV array");
  }
  for (size_t i = 0; i < count; ++i) {
    float p[3], n[3] = {0.0f, 0.0f, 1.0f};
    std::memcpy(p, static_cast<const uint8_t*>(positions) + i * positionStride, sizeof p);
    if (projection == UvProjection::Box)
      std::memcpy(n, static_cast<const uint8_t*>(normals) + i * normalStride, sizeof n);
    const Vec2f uv = projectUv(projection, Vec3f{p[0], p[1], p[2]}, Vec3f{n[0], n[1], n[2]}, frame);
    const float o[2] = {uv.x, uv.y};
    std::memcpy(static_cast<uint8_t*>(uvs) + i * uvStride, o, sizeof o);
  }
}

}  // namespace tessera
