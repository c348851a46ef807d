// Hierarchical view-frustum culling (A5): which objects (primitive instances) of the active scene a
// frame draws, found before any of their vertices is touched.
#pragma once

#include <vector>

#include <tessera/math/mat.hpp>
#include <tessera/scene/frustum.hpp>
#include <tessera/scene/render.hpp>
#include <tessera/scene/scene.hpp>

namespace tessera::scene::render {

struct VisibleObject {
  int node = -1;
  int mesh = -1;
  int primitive = -1;
  Aabb bounds;  // world space (Aabb::transformed of the primitive's bounds)
};

// Walks the active scene depth first from its roots, in order (children in their order, a node's own
// primitives before its children). With a frustum, a node's subtree bounds (its primitives' world boxes
// and its descendants') are classified first: Outside skips the subtree, counting its objects as
// culled; Inside draws the subtree without further tests; Intersects tests each primitive and recurses.
// Without one (culling off) every object is visible. Fills the traversal counters of `stats`
// (nodesVisited, subtreesCulled, boundsTests, objectsVisited, objectsCulled).
std::vector<VisibleObject> collectVisible(const Scene& scene, const std::vector<Mat4f>& world,
                                          const Frustum* frustum, SceneRenderStats& stats);

}  // namespace tessera::scene::render
