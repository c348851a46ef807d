// View-frustum planes and box tests for culling (A5).
//
// Frustum::fromMatrix(m) extracts the 6 planes of the clip volume -w <= x, y, z <= w of m (Gribb and
// Hartmann, "Fast Extraction of Viewing Frustum Planes from the World-View-Projection Matrix", 2001):
// row3 +- row0, row3 +- row1, row3 +- row2 of m, each a plane (a, b, c, d) with a p.x + b p.y + c p.z +
// d >= 0 inside. For m = projection * view they are in world space; with an infinite perspective
// projection the far plane is (0, 0, 0, 2 near), which rejects nothing. Planes are not normalised:
// only signs are tested.
//
// classify(box): Outside when the box's corner furthest along some plane's normal (the "p-vertex") is
// behind it; Inside when every box's nearest corner (the "n-vertex") is in front of every plane;
// Intersects otherwise. Conservative: a box that lies outside the frustum but not wholly behind any
// single plane (near the frustum's edges) is reported Intersects, never Outside; an empty box is
// Outside. Computed in double so a box touching a plane is classified by the exact sign.
#pragma once

#include <array>
#include <cstdint>

#include <tessera/math/mat.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/scene/scene.hpp>

namespace tessera::scene {

enum class Containment : uint8_t { Outside, Intersects, Inside };

struct Frustum {
  std::array<Vec4d, 6> planes;  // left, right, bottom, top, near, far

  static Frustum fromMatrix(const Mat4f& viewProjection);
  Containment classify(const Aabb& box) const;
};

}  // namespace tessera::scene
