// View-frustum culling through the scene renderer (A5): exact counts on a 10,000-object grid, the
// hierarchy skipping whole subtrees, and images bit-identical to rendering without culling.
#include <gtest/gtest.h>

#include <tessera/scene/frustum.hpp>
#include <tessera/scene/render.hpp>

#include "scene_render_util.hpp"

namespace tessera {
namespace {

using test::Frame;

// 16 layers (z = 8, 6, ..., -22) of 25 x 25 cubes (x, y = -12..12) of half-size 0.25: 10,000 objects
// under a hierarchy root -> layer -> row -> cube.
scene::Scene makeGrid() {
  scene::Scene s;
  s.materials.push_back({});
  const int cube = test::addMesh(s, test::makeCube(0.25f, 0));
  const int root = s.addNode(scene::Node{});
  for (int k = 0; k < 16; ++k) {
    scene::Node layer;
    layer.translation = {0.0f, 0.0f, 8.0f - 2.0f * float(k)};
    const int l = s.addNode(layer, root);
    for (int y = -12; y <= 12; ++y) {
      scene::Node row;
      row.translation = {0.0f, float(y), 0.0f};
      const int r = s.addNode(row, l);
      for (int x = -12; x <= 12; ++x) test::addMeshNode(s, cube, {float(x), 0.0f, 0.0f}, r);
    }
  }
  scene::validate(s);
  return s;
}

// Orthographic from z = 10: x in [-8, 8] (aspect 2), y in [-4, 4], world z in [-10, 9]. A cube
// intersects when its centre is within 8.25 / 4.25 / the z range widened by 0.25: x in -8..8 (17),
// y in -4..4 (9), layers z = 8 .. -10 (10). Every box is at least 0.5 from a plane, so the count does not
// depend on rounding.
scene::RenderOptions gridOptions() {
  scene::RenderOptions o;
  o.lookAt = test::orthoFront(4.0f);
  o.shading = scene::ShadingMode::Phong;
  return o;
}
constexpr uint64_t kInsideGrid = 17 * 9 * 10;

TEST(SceneCulling, GridOfTenThousandDrawsExactlyTheObjectsInsideTheFrustum) {
  const scene::Scene s = makeGrid();
  const Frame f = test::renderFrame(s, gridOptions(), 256, 128, 2);
  EXPECT_EQ(f.stats.objectsVisited, 10000u);
  EXPECT_EQ(f.stats.objectsDrawn, kInsideGrid);
  EXPECT_EQ(f.stats.objectsCulled, 10000u - kInsideGrid);
  EXPECT_EQ(f.stats.trianglesSubmitted, kInsideGrid * 12);
  // Hierarchical: 6 of the 16 layers and, in the others, 16 of 25 rows are rejected whole, so far
  // fewer boxes are tested than there are objects.
  EXPECT_EQ(f.stats.subtreesCulled, 6u + 10u * 16u + 10u * 9u * 8u);
  EXPECT_EQ(f.stats.boundsTests, 1u + 16u + 10u * 25u + 10u * 9u * 25u);  // root, layers, rows, cubes
}

TEST(SceneCulling, ImageEqualsTheImageWithoutCulling) {
  const scene::Scene s = makeGrid();
  scene::RenderOptions o = gridOptions();
  const Frame culled = test::renderFrame(s, o, 256, 128, 2);
  o.frustumCulling = false;
  const Frame all = test::renderFrame(s, o, 256, 128, 2);
  EXPECT_EQ(all.stats.objectsDrawn, 10000u);
  EXPECT_EQ(all.stats.objectsCulled, 0u);
  EXPECT_TRUE(culled.color.toRGBA8() == all.color.toRGBA8());
  EXPECT_GT(all.stats.pipeline.primitivesRejected, culled.stats.pipeline.primitivesRejected);
}

TEST(SceneCulling, PerspectiveImageEqualsTheImageWithoutCulling) {
  const scene::Scene s = makeGrid();
  scene::RenderOptions o;
  scene::LookAtCamera c;
  c.eye = {3.0f, 2.0f, 12.0f};
  c.target = {-2.0f, 0.0f, -4.0f};
  c.yfov = 0.7f;
  o.lookAt = c;
  const Frame culled = test::renderFrame(s, o, 160, 90, 2);
  o.frustumCulling = false;
  const Frame all = test::renderFrame(s, o, 160, 90, 2);
  EXPECT_GT(culled.stats.objectsCulled, 4000u);
  EXPECT_GT(culled.stats.objectsDrawn, 100u);
  EXPECT_TRUE(culled.color.toRGBA8() == all.color.toRGBA8());
}

TEST(Frustum, ClassifiesBoxesAgainstAnOrthographicVolume) {
  const scene::ViewSetup v = scene::resolveCamera(scene::Scene{}, gridOptions(), 2.0f);
  const scene::Frustum f = scene::Frustum::fromMatrix(v.projection * v.view);
  const auto box = [](Vec3f lo, Vec3f hi) {
    scene::Aabb b;
    b.extend(lo);
    b.extend(hi);
    return b;
  };
  EXPECT_EQ(f.classify(box({-1, -1, -1}, {1, 1, 1})), scene::Containment::Inside);
  EXPECT_EQ(f.classify(box({7, -1, -1}, {9, 1, 1})), scene::Containment::Intersects);
  EXPECT_EQ(f.classify(box({8.5f, -1, -1}, {9, 1, 1})), scene::Containment::Outside);
  EXPECT_EQ(f.classify(box({-1, -1, 9.5f}, {1, 1, 11})), scene::Containment::Outside);  // behind near
  EXPECT_EQ(f.classify(box({-1, -1, -12}, {1, 1, -11})), scene::Containment::Outside);  // beyond far
  EXPECT_EQ(f.classify(scene::Aabb{}), scene::Containment::Outside);
}

}  // namespace
}  // namespace tessera
