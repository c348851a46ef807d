// Loading real assets (../shared/assets, see its README for the counts checked here) and the small
// hand-written scenes of tests/data/scenes.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include <tessera/scene/load.hpp>

#include "error_test_util.hpp"

namespace tessera::scene {
namespace {

namespace fs = std::filesystem;

std::string asset(const std::string& relative) {
  return std::string(TESSERA_SHARED_DIR) + "/assets/" + relative;
}
std::string testScene(const std::string& name) {
  return std::string(TESSERA_TEST_DATA_DIR) + "/scenes/" + name;
}

#define REQUIRE_ASSET(path)                                                      \
  do {                                                                           \
    if (!fs::exists(path)) GTEST_SKIP() << "shared asset not found: " << (path); \
  } while (0)

size_t storedTriangles(const Scene& s) {
  size_t n = 0;
  for (const Mesh& m : s.meshes) n += m.triangleCount();
  return n;
}

TEST(SceneLoad, DuckHas4212TrianglesACameraAndItsTexture) {
  const std::string path = asset("gltf/Duck/Duck.gltf");
  REQUIRE_ASSET(path);
  const Scene s = loadScene(path);
  EXPECT_EQ(storedTriangles(s), 4212u);
  EXPECT_EQ(drawnTriangleCount(s), 4212u);
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.cameras[0].type, CameraType::Perspective);
  ASSERT_EQ(s.images.size(), 1u);
  EXPECT_EQ(s.images[0].pixels.width, 512);
  EXPECT_EQ(s.images[0].pixels.height, 512);
  const Primitive& p = s.meshes[0].primitives[0];
  EXPECT_EQ(p.normals.size(), p.positions.size());
  EXPECT_EQ(p.texcoords[0].size(), p.positions.size());
  EXPECT_FALSE(sceneBounds(s).empty());
}

TEST(SceneLoad, InterleavedBoxReadsThroughTheByteStride) {
  const std::string path = asset("gltf/BoxInterleaved/BoxInterleaved.gltf");
  REQUIRE_ASSET(path);
  const Scene s = loadScene(path);
  EXPECT_EQ(storedTriangles(s), 12u);
  const Primitive& p = s.meshes[0].primitives[0];
  ASSERT_EQ(p.normals.size(), 24u);
  for (const Vec3f& n : p.normals) EXPECT_NEAR(dot(n, n), 1.0f, 1e-5f);  // interleaving mixed up: not unit
  const Aabb b = sceneBounds(s);
  EXPECT_NEAR(b.size().x, 1.0f, 1e-5f);
  EXPECT_NEAR(b.size().y, 1.0f, 1e-5f);
}

TEST(SceneLoad, SparseAccessorSubstitutesItsValues) {
  const std::string path = asset("gltf/SimpleSparseAccessor/SimpleSparseAccessor.gltf");
  REQUIRE_ASSET(path);
  const Scene s = loadScene(path);
  const Primitive& p = s.meshes[0].primitives[0];
  ASSERT_EQ(p.positions.size(), 14u);
  // The sparse indices 8, 10, 12 get (1, 2, 0), (3, 3, 0), (5, 4, 0) (the file's sparse values).
  EXPECT_EQ(p.positions[8], Vec3f(1, 2, 0));
  EXPECT_EQ(p.positions[10], Vec3f(3, 3, 0));
  EXPECT_EQ(p.positions[12], Vec3f(5, 4, 0));
  EXPECT_EQ(p.bounds.max, Vec3f(6, 4, 0));
}

// The geometry is the same bits in the three containers. The image is not: the .glb and embedded
// variants (from the assimp test models) carry a 211x211 logo, the separate-files one a 256x256 PNG,
// so the two embedded ones are compared with each other.
TEST(SceneLoad, BoxTexturedIsTheSameAsGltfGlbAndEmbedded) {
  const std::string files[3] = {asset("gltf/BoxTextured/BoxTextured.gltf"),
                                asset("gltf/BoxTextured-glb/BoxTextured.glb"),
                                asset("gltf/BoxTextured-embedded/BoxTextured.gltf")};
  for (const std::string& f : files) REQUIRE_ASSET(f);
  const Scene a = loadScene(files[0]);
  ASSERT_EQ(a.images.size(), 1u);
  EXPECT_EQ(a.textures[0].sampler.mipFilter, MipFilter::Linear);
  EXPECT_EQ(a.textures[0].sampler.wrapS, AddressMode::Repeat);
  for (int i = 1; i < 3; ++i) {
    const Scene b = loadScene(files[i]);
    SCOPED_TRACE(files[i]);
    ASSERT_EQ(b.meshes.size(), a.meshes.size());
    const Primitive& pa = a.meshes[0].primitives[0];
    const Primitive& pb = b.meshes[0].primitives[0];
    EXPECT_EQ(pb.positions, pa.positions);
    EXPECT_EQ(pb.normals, pa.normals);
    EXPECT_EQ(pb.texcoords[0], pa.texcoords[0]);
    EXPECT_EQ(pb.indices, pa.indices);
    ASSERT_EQ(b.images.size(), 1u);
    EXPECT_EQ(b.images[0].pixels.width, 211);
    EXPECT_TRUE(b.images[0].uri.empty());  // embedded
    EXPECT_EQ(b.textures[0].sampler, a.textures[0].sampler);
    EXPECT_EQ(worldMatrices(b), worldMatrices(a));
  }
  EXPECT_EQ(loadScene(files[1]).images[0].pixels, loadScene(files[2]).images[0].pixels);
}

TEST(SceneLoad, PrimitiveModesAndIndexTypes) {
  const struct {
    int file;
    Topology topology;
    size_t indices;  // 0 = not indexed
  } cases[] = {
      {0, Topology::Points, 0},       {1, Topology::Lines, 0},         {2, Topology::LineLoop, 0},
      {3, Topology::LineStrip, 0},    {4, Topology::TriangleStrip, 0}, {5, Topology::TriangleFan, 0},
      {6, Topology::Triangles, 0},    {7, Topology::Points, 1024},     {8, Topology::Lines, 8},
      {9, Topology::LineLoop, 4},     {10, Topology::LineStrip, 5},    {11, Topology::TriangleStrip, 4},
      {12, Topology::TriangleFan, 4}, {13, Topology::Triangles, 6},    {14, Topology::Triangles, 6},
      {15, Topology::Triangles, 6}};
  for (const auto& c : cases) {
    char name[64];
    std::snprintf(name, sizeof name, "gltf/Mesh_PrimitiveMode/Mesh_PrimitiveMode_%02d.gltf", c.file);
    const std::string path = asset(name);
    REQUIRE_ASSET(path);
    const Scene s = loadScene(path);
    SCOPED_TRACE(path);
    ASSERT_EQ(s.meshes.size(), 1u);
    const Primitive& p = s.meshes[0].primitives[0];
    EXPECT_EQ(p.topology, c.topology);
    EXPECT_EQ(p.indices.size(), c.indices);
    if (c.file >= 13) {
      EXPECT_EQ(p.indices, (std::vector<uint32_t>{1, 0, 3, 1, 3, 2}));  // int, byte, short
    }
  }
}

TEST(SceneLoad, CamerasFileHasAPerspectiveAndAnOrthographicCamera) {
  const std::string path = asset("gltf/Cameras/Cameras.gltf");
  REQUIRE_ASSET(path);
  const Scene s = loadScene(path);
  ASSERT_EQ(s.cameras.size(), 2u);
  EXPECT_EQ(s.cameras[0].type, CameraType::Perspective);
  EXPECT_EQ(s.cameras[1].type, CameraType::Orthographic);
  int attached = 0;
  for (const Node& n : s.nodes) attached += n.camera >= 0;
  EXPECT_EQ(attached, 2);
}

TEST(SceneLoad, InstancedMeshesAreDrawnOncePerNode) {
  const std::string truck = asset("gltf/CesiumMilkTruck/CesiumMilkTruck.gltf");
  const std::string simple = asset("gltf/SimpleMeshes/SimpleMeshes.gltf");
  REQUIRE_ASSET(truck);
  REQUIRE_ASSET(simple);
  const Scene t = loadScene(truck);
  EXPECT_EQ(storedTriangles(t), 2856u);
  EXPECT_EQ(drawnTriangleCount(t), 3624u);
  EXPECT_EQ(drawnTriangleCount(loadScene(simple)), 2u);
}

TEST(SceneLoad, TextureSettingsTransformsUvSetsAndAlphaModes) {
  const std::string transform = asset("gltf/TextureTransformTest/TextureTransformTest.gltf");
  const std::string multiUv = asset("gltf/MultiUVTest/MultiUVTest.gltf");
  const std::string alpha = asset("gltf/AlphaBlendModeTest/AlphaBlendModeTest.gltf");
  const std::string wrap = asset("gltf/TextureSettingsTest/TextureSettingsTest.gltf");
  REQUIRE_ASSET(transform);
  REQUIRE_ASSET(multiUv);
  REQUIRE_ASSET(alpha);
  REQUIRE_ASSET(wrap);
  const Scene t = loadScene(transform);
  bool sawRotation = false;
  for (const Material& m : t.materials)
    if (m.name == "Rotation") {
      ASSERT_TRUE(m.baseColorTexture.transform.has_value());
      EXPECT_NEAR(m.baseColorTexture.transform->rotation, 0.3926990f, 1e-6f);
      sawRotation = true;
    }
  EXPECT_TRUE(sawRotation);
  const Scene u = loadScene(multiUv);
  bool usesSet1 = false;
  for (const Material& m : u.materials)
    usesSet1 |= m.emissiveTexture.texCoord == 1 || m.baseColorTexture.texCoord == 1;
  EXPECT_TRUE(usesSet1);
  EXPECT_FALSE(u.meshes[0].primitives[0].texcoords[1].empty());
  const Scene a = loadScene(alpha);
  int masks = 0, blends = 0;
  for (const Material& m : a.materials) {
    masks += m.alphaMode == AlphaMode::Mask;
    blends += m.alphaMode == AlphaMode::Blend;
  }
  EXPECT_GE(masks, 3);
  EXPECT_GE(blends, 1);
  const Scene w = loadScene(wrap);
  bool clamp = false, mirror = false;
  for (const SceneTexture& tex : w.textures) {
    clamp |= tex.sampler.wrapS == AddressMode::ClampToEdge || tex.sampler.wrapT == AddressMode::ClampToEdge;
    mirror |=
        tex.sampler.wrapS == AddressMode::MirroredRepeat || tex.sampler.wrapT == AddressMode::MirroredRepeat;
  }
  EXPECT_TRUE(clamp);
  EXPECT_TRUE(mirror);
}

TEST(SceneLoad, SkinsMorphsAndAnimationsLoadTheStaticPose) {
  for (const char* name : {"gltf/CesiumMan/CesiumMan.gltf", "gltf/AnimatedMorphCube/AnimatedMorphCube.gltf",
                           "gltf/BoxAnimated/BoxAnimated.gltf", "gltf/RiggedFigure/RiggedFigure.gltf"}) {
    const std::string path = asset(name);
    REQUIRE_ASSET(path);
    const Scene s = loadScene(path);
    EXPECT_FALSE(s.warnings.empty()) << path;
    EXPECT_GT(drawnTriangleCount(s), 0u) << path;
  }
}

TEST(SceneLoad, OrientationTestMatrixAndTrsNodes) {
  const std::string path = asset("gltf/OrientationTest/OrientationTest.gltf");
  REQUIRE_ASSET(path);
  const Scene s = loadScene(path);
  EXPECT_EQ(storedTriangles(s), 524u);
  int matrices = 0, rotations = 0;
  for (const Node& n : s.nodes) {
    matrices += n.matrix.has_value();
    rotations += !(n.rotation == Quatf::identity());
  }
  EXPECT_GT(matrices, 0);
  EXPECT_GT(rotations, 0);
}

TEST(SceneLoad, BunnyPlyHas69451TrianglesAndComputedNormals) {
  const std::string path = asset("ply/stanford_bunny/bun_zipper.ply");
  REQUIRE_ASSET(path);
  const Scene s = loadScene(path);
  const Primitive& p = s.meshes[0].primitives[0];
  EXPECT_EQ(p.positions.size(), 35947u);
  EXPECT_EQ(p.triangleCount(), 69451u);
  ASSERT_EQ(p.normals.size(), p.positions.size());
  EXPECT_NEAR(dot(p.normals[100], p.normals[100]), 1.0f, 1e-5f);
  EXPECT_LT(p.bounds.size().y, 0.2f);  // ~0.15 units tall
}

TEST(SceneLoad, PlyVariantsNormalsUvsColoursAndBinary) {
  const std::string wuson = asset("ply/assimp/Wuson.ply"), cube = asset("ply/assimp/cube_binary.ply");
  const std::string quads = asset("ply/assimp/cube_uv.ply"), color = asset("ply/assimp/float-color.ply");
  for (const std::string& f : {wuson, cube, quads, color}) REQUIRE_ASSET(f);
  const Primitive w = loadScene(wuson).meshes[0].primitives[0];
  EXPECT_EQ(w.triangleCount(), 3732u);
  EXPECT_EQ(w.positions.size(), 11184u);
  EXPECT_EQ(w.texcoords[0].size(), w.positions.size());
  EXPECT_EQ(loadScene(cube).meshes[0].primitives[0].triangleCount(), 12u);
  EXPECT_EQ(loadScene(quads).meshes[0].primitives[0].triangleCount(), 12u);
  const Primitive c = loadScene(color).meshes[0].primitives[0];
  ASSERT_EQ(c.colors.size(), c.positions.size());
  EXPECT_EQ(c.triangleCount(), 1u);
}

TEST(SceneLoad, ObjSpiderResolvesWindowsTexturePaths) {
  const std::string path = asset("obj/spider/spider.obj");
  REQUIRE_ASSET(path);
  const Scene s = loadScene(path);
  EXPECT_EQ(storedTriangles(s), 1368u);
  EXPECT_EQ(s.images.size(), 5u);
  for (const SceneImage& i : s.images) EXPECT_FALSE(i.pixels.empty()) << i.uri;
}

TEST(SceneLoad, ObjTeapotGetsSmoothUnitNormals) {
  const std::string path = asset("obj/teapot_mcguire/teapot.obj");
  REQUIRE_ASSET(path);
  const Scene s = loadScene(path);
  EXPECT_EQ(storedTriangles(s), 15704u);
  for (const Mesh& m : s.meshes)
    for (const Primitive& p : m.primitives) {
      ASSERT_EQ(p.normals.size(), p.positions.size());
      for (const Vec3f& n : p.normals) ASSERT_NEAR(dot(n, n), 1.0f, 1e-4f);
    }
}

TEST(SceneLoad, ObjUndefinedMaterialUsesTheDefaultMaterial) {
  const std::string path = asset("obj/cornell_box/CornellBox-Glossy.obj");
  REQUIRE_ASSET(path);
  const Scene s = loadScene(path);
  EXPECT_EQ(storedTriangles(s), 1112u);
  bool warned = false;
  for (const std::string& w : s.warnings) warned |= w.find("light") != std::string::npos;
  EXPECT_TRUE(warned);
  bool usesDefault = false;
  for (const Mesh& m : s.meshes)
    for (const Primitive& p : m.primitives) usesDefault |= s.materialOf(p).name == "default";
  EXPECT_TRUE(usesDefault);
}

TEST(SceneLoad, LostEmpireNegativeIndicesAndCutOutMaterials) {
  const std::string path = asset("scenes/lost_empire/lost_empire.obj");
  REQUIRE_ASSET(path);
  const Scene s = loadScene(path);
  EXPECT_EQ(storedTriangles(s), 224998u);
  int cutOuts = 0;
  for (const Material& m : s.materials)
    cutOuts += m.classic.opacityTexture.valid() && m.alphaMode == AlphaMode::Mask;
  EXPECT_EQ(cutOuts, 14);
  EXPECT_EQ(s.images.size(), 3u);  // 45 materials share three atlas images
}

TEST(SceneLoad, SponzaTextureNamesMatchInAnyLetterCase) {
  const std::string path = asset("scenes/sponza_dabrovic/sponza.obj");
  REQUIRE_ASSET(path);
  const Scene s = loadScene(path);
  EXPECT_EQ(storedTriangles(s), 66450u);
  EXPECT_GT(s.images.size(), 10u);
}

// ---- the hand-written scenes of tests/data/scenes ----------------------------------------------------

TEST(SceneLoad, LightsCamerasScenesAndTextureTransform) {
  const Scene s = loadScene(testScene("features.gltf"));
  EXPECT_EQ(s.activeScene, 1);
  ASSERT_EQ(s.scenes.size(), 2u);
  EXPECT_EQ(s.roots, (std::vector<int>{1, 4}));
  ASSERT_EQ(s.lights.size(), 3u);
  EXPECT_EQ(s.lights[0].type, LightType::Directional);
  EXPECT_EQ(s.lights[0].color, Vec3f(1, 0.9f, 0.8f));
  EXPECT_EQ(s.lights[1].range, 10.0f);
  EXPECT_FALSE(s.lights[2].range.has_value());
  EXPECT_FLOAT_EQ(s.lights[2].outerConeAngle, 0.6f);
  EXPECT_EQ(s.nodes[4].light, 1);
  ASSERT_EQ(s.cameras.size(), 2u);
  EXPECT_FALSE(s.cameras[0].zfar.has_value());
  EXPECT_FALSE(s.cameras[0].aspectRatio.has_value());
  EXPECT_EQ(s.cameras[1].xmag, 2.0f);
  const Material& m = s.materials[0];
  EXPECT_EQ(m.alphaMode, AlphaMode::Mask);
  EXPECT_FLOAT_EQ(m.alphaCutoff, 0.3f);
  EXPECT_TRUE(m.doubleSided);
  EXPECT_EQ(m.baseColorTexture.texCoord, 1);  // the extension's override
  ASSERT_TRUE(m.baseColorTexture.transform);
  EXPECT_EQ(m.baseColorTexture.transform->scale, Vec2f(2, 3));
  const SceneSampler& smp = s.textures[0].sampler;
  EXPECT_EQ(smp.magFilter, Filter::Nearest);
  EXPECT_EQ(smp.minFilter, Filter::Nearest);
  EXPECT_EQ(smp.mipFilter, MipFilter::Nearest);
  EXPECT_EQ(smp.wrapS, AddressMode::ClampToEdge);
  EXPECT_EQ(smp.wrapT, AddressMode::MirroredRepeat);
  const Primitive& p = s.meshes[0].primitives[0];
  ASSERT_EQ(p.colors.size(), 3u);
  EXPECT_NEAR(p.colors[1].w, 128.0f / 255.0f, 1e-6f);  // normalized uchar
  const Aabb b = sceneBounds(s);  // parent translate (10,0,0) * matrix (scale 2, translate (0,5,0))
  EXPECT_EQ(b.min, Vec3f(10, 5, 0));
  EXPECT_EQ(b.max, Vec3f(12, 7, 0));
}

TEST(SceneLoad, BigEndianPlySkipsUnknownPropertiesBySize) {
  const Scene s = loadScene(testScene("quad_big_endian.ply"));
  const Primitive& p = s.meshes[0].primitives[0];
  ASSERT_EQ(p.positions.size(), 4u);
  EXPECT_EQ(p.positions[2], Vec3f(1, 1, 0));
  EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_NEAR(p.colors[0].y, 128.0f / 255.0f, 1e-6f);
  EXPECT_EQ(p.texcoords[0][2], Vec2f(1, 0));  // v = 1 -> t = 0
}

TEST(SceneLoad, ObjPolygonsAreFannedAndTexturesFoundInAnyCase) {
  const Scene s = loadScene(testScene("polygons.obj"));
  ASSERT_EQ(s.meshes.size(), 2u);
  EXPECT_EQ(s.meshes[0].primitives[0].indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(s.meshes[1].triangleCount(), 3u);
  ASSERT_EQ(s.images.size(), 1u);
  EXPECT_EQ(s.images[0].pixels.width, 1);
  const Material& m = s.materialOf(s.meshes[0].primitives[0]);
  EXPECT_EQ(m.classic.diffuse, Vec3f(0.5f, 0.6f, 0.7f));
  EXPECT_EQ(m.classic.shininess, 50.0f);
  EXPECT_EQ(m.alphaMode, AlphaMode::Blend);
  EXPECT_EQ(m.baseColorTexture.texture, 0);
  EXPECT_EQ(s.materialOf(s.meshes[1].primitives[0]).name, "default");
  // v up in the file -> t = 1 - v.
  EXPECT_EQ(s.meshes[0].primitives[0].texcoords[0][0], Vec2f(0, 1));
}

TEST(SceneLoad, UnknownExtensionAndMissingFileAreClearErrors) {
  test::expectError([] { loadScene("model.fbx"); }, ErrorCode::InvalidArgument, {"model.fbx", ".fbx"});
  test::expectError([] { loadScene("/nonexistent/x.gltf"); }, ErrorCode::Io, "/nonexistent/x.gltf");
  test::expectError([] { loadScene("/nonexistent/x.ply"); }, ErrorCode::Io, "/nonexistent/x.ply");
}

}  // namespace
}  // namespace tessera::scene
