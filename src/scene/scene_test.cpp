// The scene data model: world matrices of a hierarchy, bounds, counts, validation, the texture
// transform and camera matrices, the PBR <-> classic material mappings.
#include <cmath>

#include <gtest/gtest.h>

#include <tessera/math/transform.hpp>
#include <tessera/scene/scene.hpp>

#include "error_test_util.hpp"

namespace tessera::scene {
namespace {

constexpr float kPi = 3.14159265358979f;

void expectNear(const Vec3f& a, const Vec3f& b, float eps = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}

Primitive unitTriangle() {
  Primitive p;
  p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  p.computeBounds();
  return p;
}

TEST(SceneModel, WorldMatrixIsParentTimesLocalDownTheHierarchy) {
  Scene s;
  Node root;
  root.translation = {1, 0, 0};
  const int r = s.addNode(root);
  Node child;
  child.rotation = fromAxisAngle(Vec3f(0, 0, 1), kPi / 2);  // +X -> +Y
  const int c = s.addNode(child, r);
  Node leaf;
  leaf.translation = {2, 0, 0};
  leaf.scale = {3, 3, 3};
  const int l = s.addNode(leaf, c);
  const std::vector<Mat4f> world = worldMatrices(s);
  ASSERT_EQ(world.size(), 3u);
  expectNear(transformPoint(world[size_t(l)], Vec3f(0, 0, 0)), {1, 2, 0});
  // The leaf's scale applies before its translation: local (1, 0, 0) -> (3 + 2, 0, 0) -> rotated (0, 5, 0).
  expectNear(transformPoint(world[size_t(l)], Vec3f(1, 0, 0)), {1, 5, 0});
  EXPECT_EQ(s.roots, std::vector<int>{r});
  EXPECT_EQ(s.nodes[size_t(c)].parent, r);
  EXPECT_EQ(s.nodes[size_t(r)].children, std::vector<int>{c});
}

TEST(SceneModel, MatrixOverridesTranslationRotationScale) {
  Node n;
  n.translation = {5, 5, 5};
  n.matrix = translate(Vec3f(0, 0, 7));
  expectNear(transformPoint(n.localMatrix(), Vec3f(0, 0, 0)), {0, 0, 7});
}

TEST(SceneModel, CyclesAndInconsistentParentsAreRefused) {
  Scene s;
  s.nodes.resize(2);
  s.nodes[0].parent = 1;
  s.nodes[0].children = {1};
  s.nodes[1].parent = 0;
  s.nodes[1].children = {0};
  test::expectError([&] { worldMatrices(s); }, ErrorCode::InvalidArgument, "cycle");
  Scene t;
  t.nodes.resize(2);
  t.nodes[0].children = {1};  // node 1 does not name node 0 as its parent
  test::expectError([&] { validate(t); }, ErrorCode::InvalidArgument, "nodes[1]");
}

TEST(SceneModel, SceneBoundsCoverEveryInstanceInWorldSpace) {
  Scene s;
  Mesh m;
  m.primitives.push_back(unitTriangle());
  s.meshes.push_back(m);
  Node a;
  a.mesh = 0;
  a.translation = {-10, 0, 0};
  Node b;
  b.mesh = 0;
  b.scale = {2, 2, 2};
  b.translation = {10, 0, 0};
  s.addNode(a);
  s.addNode(b);
  const Aabb box = sceneBounds(s);
  expectNear(box.min, {-10, 0, 0});
  expectNear(box.max, {12, 2, 0});
  EXPECT_EQ(drawnTriangleCount(s), 2u);
  // Nodes outside the roots are not drawn.
  s.roots = {0};
  expectNear(sceneBounds(s).max, {-9, 1, 0});
  s.roots.clear();
  EXPECT_TRUE(sceneBounds(s).empty());
}

TEST(SceneModel, RotatedBoxBoundsAreConservative) {
  Aabb box;
  box.extend(Vec3f(-1, -1, -1));
  box.extend(Vec3f(1, 1, 1));
  const Aabb r = box.transformed(rotateZ(kPi / 4));
  EXPECT_NEAR(r.max.x, std::sqrt(2.0f), 1e-5f);
  EXPECT_NEAR(r.max.z, 1.0f, 1e-6f);
}

TEST(SceneModel, TriangleAndPrimitiveCountsFollowTheTopology) {
  Primitive p;
  p.positions.resize(7);
  const struct {
    Topology t;
    size_t triangles, primitives;
  } cases[] = {{Topology::Points, 0, 7},     {Topology::Lines, 0, 3},     {Topology::LineLoop, 0, 7},
               {Topology::LineStrip, 0, 6},  {Topology::Triangles, 2, 2}, {Topology::TriangleStrip, 5, 5},
               {Topology::TriangleFan, 5, 5}};
  for (const auto& c : cases) {
    p.topology = c.t;
    EXPECT_EQ(p.triangleCount(), c.triangles) << toString(c.t);
    EXPECT_EQ(p.primitiveCount(), c.primitives) << toString(c.t);
  }
  p.indices = {0, 1, 2, 2, 1, 3};
  p.topology = Topology::Triangles;
  EXPECT_EQ(p.triangleCount(), 2u);
}

TEST(SceneModel, ValidateNamesTheBadField) {
  Scene s;
  Mesh m;
  m.primitives.push_back(unitTriangle());
  m.primitives[0].indices = {0, 1, 3};
  s.meshes.push_back(m);
  test::expectError([&] { validate(s); }, ErrorCode::OutOfRange, {"meshes[0].primitives[0].indices[2]", "3"});
  s.meshes[0].primitives[0].indices.clear();
  s.meshes[0].primitives[0].normals.resize(2);
  test::expectError([&] { validate(s); }, ErrorCode::Mismatch, "meshes[0].primitives[0].normals");
  s.meshes[0].primitives[0].normals.clear();
  s.meshes[0].primitives[0].material = 0;
  test::expectError([&] { validate(s); }, ErrorCode::OutOfRange, "material");
  s.meshes[0].primitives[0].material = -1;
  Node n;
  n.mesh = 4;
  s.addNode(n);
  test::expectError([&] { validate(s); }, ErrorCode::OutOfRange, "nodes[0].mesh");
  test::expectError([&] { s.addNode(Node{}, 9); }, ErrorCode::OutOfRange, "parent");
}

TEST(SceneModel, TextureTransformFollowsTheExtensionsMatrix) {
  TextureTransform t;
  t.rotation = kPi / 2;
  const Mat3f m = t.matrix();
  // Rows [c s; -s c] (scene.cpp says why): (1, 0) -> (0, -1).
  const Vec3f r = m * Vec3f(1, 0, 1);
  EXPECT_NEAR(r.x, 0.0f, 1e-6f);
  EXPECT_NEAR(r.y, -1.0f, 1e-6f);
  // The extension's example: offset (0, 1), rotation pi/2, scale 0.5 maps the unit square onto the
  // lower-left quadrant u in [0, 0.5], v in [0.5, 1].
  t = {{0.0f, 1.0f}, kPi / 2, {0.5f, 0.5f}};
  for (const Vec3f uv : {Vec3f(0, 0, 1), Vec3f(1, 0, 1), Vec3f(0, 1, 1), Vec3f(1, 1, 1)}) {
    const Vec3f q = t.matrix() * uv;
    EXPECT_GE(q.x, -1e-6f);
    EXPECT_LE(q.x, 0.5f + 1e-6f);
    EXPECT_GE(q.y, 0.5f - 1e-6f);
    EXPECT_LE(q.y, 1.0f + 1e-6f);
  }
  t = {{0.5f, 0.25f}, 0.0f, {2.0f, 4.0f}};
  expectNear(t.matrix() * Vec3f(1, 1, 1), {2.5f, 4.25f, 1.0f});
}

TEST(SceneModel, InfinitePerspectiveIsTheLimitOfTheFiniteOne) {
  Camera c;
  c.yfov = 1.0f;
  c.znear = 0.5f;
  const Mat4f inf = c.projection(2.0f);
  c.zfar = 1e7f;
  const Mat4f far = c.projection(2.0f);
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) EXPECT_NEAR(inf(row, col), far(row, col), 1e-4f) << row << "," << col;
  // A point at -znear maps to NDC z = -1.
  const Vec4f p = inf * Vec4f(0, 0, -0.5f, 1);
  EXPECT_NEAR(p.z / p.w, -1.0f, 1e-6f);
}

TEST(SceneModel, ClassicAndPbrMappingsAreInverse) {
  Material m;
  m.classic.diffuse = {0.5f, 0.25f, 1.0f};
  m.classic.shininess = 50.0f;
  m.classic.opacity = 1.0f;
  derivePbrFromClassic(m);
  EXPECT_EQ(m.metallicFactor, 0.0f);
  EXPECT_EQ(m.alphaMode, AlphaMode::Opaque);
  const float roughness = m.roughnessFactor;
  deriveClassicFromPbr(m);
  EXPECT_NEAR(m.classic.shininess, 50.0f, 1e-2f);
  EXPECT_NEAR(m.classic.diffuse.y, 0.25f, 1e-6f);
  EXPECT_NEAR(m.classic.specular.x, 0.04f, 1e-6f);
  EXPECT_GT(roughness, 0.0f);
  // glTF's default material is a rough metal: black diffuse, white specular.
  Scene s;
  const Material& d = s.materialOf(Primitive{});
  EXPECT_EQ(d.metallicFactor, 1.0f);
  expectNear(d.classic.diffuse, {0, 0, 0});
  expectNear(d.classic.specular, {1, 1, 1});
}

TEST(SceneModel, MakeTextureUploadsTheImageWithMipmaps) {
  SceneImage image;
  image.name = "grey";
  image.pixels = Image8(4, 2);
  image.pixels.fill(10, 20, 30, 255);
  const Texture t = makeTexture(image, true);
  EXPECT_EQ(t.format(), TextureFormat::SRGB8_A8);
  EXPECT_EQ(t.levels(), 3);
  EXPECT_EQ(t.width(2), 1);
  SceneImage empty;
  empty.name = "empty";
  test::expectError([&] { makeTexture(empty, false); }, ErrorCode::InvalidArgument, "empty");
}

}  // namespace
}  // namespace tessera::scene
