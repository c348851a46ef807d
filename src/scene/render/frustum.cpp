#include <tessera/scene/frustum.hpp>

namespace tessera::scene {

Frustum Frustum::fromMatrix(const Mat4f& viewProjection) {
  const Mat4d m(viewProjection);
  const Vec4d r0 = m.row(0), r1 = m.row(1), r2 = m.row(2), r3 = m.row(3);
  Frustum f;
  f.planes = {r3 + r0, r3 - r0, r3 + r1, r3 - r1, r3 + r2, r3 - r2};
  return f;
}

Containment Frustum::classify(const Aabb& box) const {
  if (box.empty()) return Containment::Outside;
  const Vec3d lo(box.min), hi(box.max);
  bool inside = true;
  for (const Vec4d& p : planes) {
    // p-vertex: the corner furthest along the plane's normal; n-vertex: the nearest.
    const double px = p.x >= 0.0 ? hi.x : lo.x, py = p.y >= 0.0 ? hi.y : lo.y, pz = p.z >= 0.0 ? hi.z : lo.z;
    const double nx = p.x >= 0.0 ? lo.x : hi.x, ny = p.y >= 0.0 ? lo.y : hi.y, nz = p.z >= 0.0 ? lo.z : hi.z;
    if (p.x * px + p.y * py + p.z * pz + p.w < 0.0) return Containment::Outside;
    if (p.x * nx + p.y * ny + p.z * nz + p.w < 0.0) inside = false;
  }
  return inside ? Containment::Inside : Containment::Intersects;
}

}  // namespace tessera::scene
