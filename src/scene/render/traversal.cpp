#include "scene/render/traversal.hpp"

#include <cstdint>
#include <utility>

namespace tessera::scene::render {
namespace {

// Per node of the active scene: the world box of its own primitives and of its whole subtree, and
// the number of objects in the subtree.
struct SubtreeInfo {
  std::vector<Aabb> bounds;
  std::vector<uint64_t> objects;
};

SubtreeInfo subtreeInfo(const Scene& scene, const std::vector<Mat4f>& world) {
  SubtreeInfo info;
  info.bounds.resize(scene.nodes.size());
  info.objects.assign(scene.nodes.size(), 0);
  // Pre-order list of the reachable nodes; walked backwards every child comes before its parent.
  std::vector<int> order, stack(scene.roots.rbegin(), scene.roots.rend());
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    order.push_back(n);
    const Node& node = scene.nodes[size_t(n)];
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
  }
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const size_t n = size_t(*it);
    const Node& node = scene.nodes[n];
    if (node.mesh >= 0) {
      for (const Primitive& p : scene.meshes[size_t(node.mesh)].primitives) {
        info.bounds[n].extend(p.bounds.transformed(world[n]));
        ++info.objects[n];
      }
    }
    for (int c : node.children) {
      info.bounds[n].extend(info.bounds[size_t(c)]);
      info.objects[n] += info.objects[size_t(c)];
    }
  }
  return info;
}

}  // namespace

std::vector<VisibleObject> collectVisible(const Scene& scene, const std::vector<Mat4f>& world,
                                          const Frustum* frustum, SceneRenderStats& stats) {
  const SubtreeInfo info = subtreeInfo(scene, world);
  for (int r : scene.roots) stats.objectsVisited += info.objects[size_t(r)];

  std::vector<VisibleObject> visible;
  // (node, wholly inside the frustum: no more tests below it)
  std::vector<std::pair<int, bool>> stack;
  for (auto it = scene.roots.rbegin(); it != scene.roots.rend(); ++it)
    stack.push_back({*it, frustum == nullptr});
  while (!stack.empty()) {
    auto [n, inside] = stack.back();
    stack.pop_back();
    ++stats.nodesVisited;
    const Node& node = scene.nodes[size_t(n)];
    if (info.objects[size_t(n)] == 0) continue;  // nothing to draw below: no test either
    const Mesh* mesh = node.mesh >= 0 ? &scene.meshes[size_t(node.mesh)] : nullptr;
    const size_t own = mesh ? mesh->primitives.size() : 0;
    // A leaf with one primitive: the subtree box is that primitive's box, one test decides both.
    const bool single = node.children.empty() && own == 1;
    if (!inside) {
      ++stats.boundsTests;
      const Containment c = frustum->classify(info.bounds[size_t(n)]);
      if (c == Containment::Outside) {
        ++stats.subtreesCulled;
        stats.objectsCulled += info.objects[size_t(n)];
        continue;
      }
      inside = c == Containment::Inside || single;
    }
    for (size_t i = 0; i < own; ++i) {
      const Aabb box = mesh->primitives[i].bounds.transformed(world[size_t(n)]);
      if (!inside) {
        ++stats.boundsTests;
        if (frustum->classify(box) == Containment::Outside) {
          ++stats.objectsCulled;
          continue;
        }
      }
      visible.push_back({n, node.mesh, int(i), box});
    }
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back({*it, inside});
  }
  return visible;
}

}  // namespace tessera::scene::render
