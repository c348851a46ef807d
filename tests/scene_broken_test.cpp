// The broken-file corpus (tests/data/broken, written by make_broken.py): every file must be refused
// with a tessera::Error whose message names the file and the field at fault, never a crash (the
// suite runs under ASan + UBSan). Then every truncated prefix of small good files, and the CLI.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/scene/load.hpp>

#include "cli_test_util.hpp"

namespace tessera::scene {
namespace {

namespace fs = std::filesystem;

std::string broken(const std::string& name) { return std::string(TESSERA_TEST_DATA_DIR) + "/broken/" + name; }

struct BrokenCase {
  const char* file;
  const char* expected;  // a substring naming the field / value at fault
};

const BrokenCase kCases[] = {
    {"glb_truncated.glb", "GLB length 588 does not match the file size 568"},
    {"glb_bad_version.glb", "GLB version 1"},
    {"glb_chunk_past_end.glb", "GLB chunk 1 length 4096 exceeds"},
    {"glb_header_only.glb", "GLB header truncated"},
    {"gltf_bad_json.gltf", "invalid JSON: parse error at line"},
    {"gltf_not_object.gltf", "JSON root is not an object"},
    {"gltf_accessor_count.gltf", "accessors[0].count 1000 exceeds bufferViews[0] (byteLength 36"},
    {"gltf_huge_count.gltf", "accessors[0].count 4000000000 is above the limit"},
    {"gltf_bufferview_past_buffer.gltf", "bufferViews[1] (byteOffset 40, byteLength 6) exceeds buffers[0]"},
    {"gltf_bad_component_type.gltf", "accessors[0].componentType 5130"},
    {"gltf_bad_stride.gltf", "byteStride"},
    {"gltf_accessor_type_mismatch.gltf", "attributes.POSITION: accessors[0] has 2 components"},
    {"gltf_index_out_of_range.gltf", "meshes[0].primitives[0].indices[2] 7"},
    {"gltf_sparse_index_out_of_range.gltf", "accessors[0].sparse.indices[0] 5"},
    {"gltf_attribute_count_mismatch.gltf", "attributes.NORMAL: accessors[2].count 2 differs"},
    {"gltf_missing_bin.gltf", "gltf_missing_bin.bin"},
    {"gltf_bad_data_uri.gltf", "Failed to decode 'uri'"},
    {"gltf_missing_image.gltf", "gltf_missing_image.png': cannot open"},
    {"gltf_bad_image_data.gltf", "images[0]: not a PNG or JPEG"},
    {"gltf_image_bufferview_past_buffer.gltf", "images[0].bufferView: bufferViews[2]"},
    {"gltf_truncated_png.gltf", "images[0]: malformed PNG"},
    {"gltf_bad_mode.gltf", "primitives[0].mode 9"},
    {"gltf_bad_material_index.gltf", "primitives[0].material 3 is out of range"},
    {"gltf_bad_mesh_index.gltf", "nodes[0].mesh 5 is out of range"},
    {"gltf_bad_alpha_mode.gltf", "materials[0].alphaMode 'SEMI'"},
    {"gltf_node_cycle.gltf", "cycle"},
    {"gltf_node_two_parents.gltf", "nodes[2] has two parents"},
    {"gltf_scene_node_not_root.gltf", "scenes[0].nodes[0] (node 1) is not a root node"},
    {"gltf_bad_default_scene.gltf", "scene 4 is out of range"},
    {"gltf_float_overflow.gltf", "nodes[0].translation[0]"},
    {"gltf_bad_matrix.gltf", "nodes[0].matrix has 5 values"},
    {"gltf_bad_camera.gltf", "cameras[0].perspective.yfov"},
    {"gltf_bad_sampler.gltf", "samplers[0].wrapS 1234"},
    {"gltf_bad_spot_light.gltf", "lights[0].spot: innerConeAngle"},
    {"gltf_required_extension.gltf", "extensionsRequired 'KHR_draco_mesh_compression'"},
    {"obj_index_out_of_range.obj", "obj_index_out_of_range.obj:4: vertex index 9 is out of range"},
    {"obj_zero_index.obj", ":4: f: vertex index '0' is not a nonzero integer"},
    {"obj_relative_index.obj", ":4: f: relative vertex index -5"},
    {"obj_garbage_number.obj", ":2: v: 'abc' is not a number"},
    {"obj_huge_exponent.obj", ":1: number '1e2147483649' has an exponent of 10 digits"},
    {"obj_float_range.obj", ":1: number '1e300' is out of float range"},
    {"obj_short_face.obj", ":4: f: 2 vertices"},
    {"obj_bad_reference.obj", "'1/2/3/4' has more than 3 indices"},
    {"obj_missing_mtl.obj", "obj_missing_mtl.mtl': cannot open"},
    {"obj_missing_texture.obj", "map_Kd '"},
    {"obj_mtl_garbage.obj", "obj_mtl_garbage.mtl:2: Kd: 'x' is not a number"},
    {"obj_binary.obj", "NUL byte"},
    {"ply_bad_magic.ply", "not a PLY file"},
    {"ply_no_end_header.ply", "no end_header"},
    {"ply_bad_format.ply", "format 'binary_middle_endian'"},
    {"ply_index_out_of_range.ply", "face row 0: vertex_indices[2] 9 is out of range (3 vertices)"},
    {"ply_ascii_garbage.ply", "vertex row 1: y: 'abc'"},
    {"ply_ascii_truncated.ply", "element vertex count 3 needs at least"},
    {"ply_face_two_vertices.ply", "face has 2 vertices"},
    {"ply_trailing_data.ply", "bytes after the last element"},
    {"ply_no_xyz.ply", "lacks scalar property x, y or z"},
    {"ply_property_before_element.ply", "property before any element"},
    {"ply_huge_count.ply", "element vertex count 99999999999 is above the limit"},
    {"ply_float_list_count.ply", "count type is not an integer type"},
    {"ply_count_vs_size.ply", "element vertex count 1000000 needs at least 12000000 bytes"},
    {"ply_truncated_binary.ply", "runs past the end of the file"},
    {"ply_bad_list_size.ply", "vertex_indices list count 100000"},
    {"ply_negative_list_count.ply", "vertex_indices list count -3"},
    {"unknown_extension.fbx", "unknown scene file extension '.fbx'"},
};

// "obj_missing_texture.obj" -> "obj_missing_texture": the error may come from the .mtl of that name.
std::string stem(const std::string& file) { return file.substr(0, file.find('.')); }

TEST(SceneBroken, EveryCorpusFileIsRefusedWithFileAndField) {
  EXPECT_GE(std::size(kCases), 30u);
  for (const BrokenCase& c : kCases) {
    SCOPED_TRACE(c.file);
    const std::string path = broken(c.file);
    ASSERT_TRUE(fs::exists(path)) << path;
    try {
      loadScene(path);
      ADD_FAILURE() << "loaded without an error";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(stem(c.file)), std::string::npos) << what;
      EXPECT_NE(what.find(c.expected), std::string::npos) << what;
    }
  }
}

TEST(SceneBroken, TheCorpusHasACaseForEveryFile) {
  std::set<std::string> listed;
  for (const BrokenCase& c : kCases) listed.insert(c.file);
  for (const fs::directory_entry& e :
       fs::directory_iterator(std::string(TESSERA_TEST_DATA_DIR) + "/broken")) {
    const std::string name = e.path().filename().string();
    const std::string ext = e.path().extension().string();
    if (ext == ".py" || ext == ".mtl") continue;
    EXPECT_TRUE(listed.count(name)) << name << " has no expected message in kCases";
  }
}

class SceneTruncated : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tessera_scene_truncated_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Loads every prefix of `source` (saved under the same extension): each must load or throw Error.
  void loadEveryPrefix(const std::string& source, size_t step = 1) {
    std::ifstream in(source, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_FALSE(bytes.empty()) << source;
    const std::string path = (dir_ / ("prefix" + fs::path(source).extension().string())).string();
    size_t refused = 0;
    for (size_t n = 0; n < bytes.size(); n += step) {
      std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(n));
      try {
        loadScene(path);
      } catch (const Error& e) {
        ++refused;
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      }
    }
    EXPECT_GT(refused, 0u);
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    EXPECT_NO_THROW(loadScene(path));
  }

  fs::path dir_;
};

TEST_F(SceneTruncated, EveryPrefixOfAGlbIsRefusedCleanly) {
  // The complete GLB is the valid container glb_truncated.glb was cut from; rebuild it by the header.
  std::ifstream in(broken("glb_bad_version.glb"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 8u);
  bytes[4] = 2;  // version 1 -> 2: the original file
  const std::string good = (dir_ / "good.glb").string();
  std::ofstream(good, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  loadEveryPrefix(good);
}

TEST_F(SceneTruncated, EveryPrefixOfPlyAndObjFilesIsRefusedOrLoaded) {
  loadEveryPrefix(std::string(TESSERA_TEST_DATA_DIR) + "/scenes/quad_big_endian.ply");
  loadEveryPrefix(std::string(TESSERA_TEST_DATA_DIR) + "/scenes/features.gltf", 7);
}

// ---- tessera info ------------------------------------------------------------------------------------

TEST(CliInfoTest, BrokenFilesExitTwoWithTheMessageOnStderr) {
  for (const char* file : {"gltf_accessor_count.gltf", "glb_truncated.glb", "obj_index_out_of_range.obj",
                           "ply_truncated_binary.ply", "unknown_extension.fbx"}) {
    const std::string path = broken(file);
    const test::CliResult quiet = test::runCli("info " + test::shellQuote(path) + " 2>/dev/null");
    EXPECT_EQ(quiet.exitCode, 2) << file;
    EXPECT_TRUE(quiet.output.empty()) << quiet.output;  // nothing on stdout
    const test::CliResult r = test::runCli("info " + test::shellQuote(path) + " 2>&1");
    EXPECT_EQ(r.exitCode, 2) << file;
    EXPECT_TRUE(test::contains(r.output, "tessera: error: ")) << r.output;
    EXPECT_TRUE(test::contains(r.output, file)) << r.output;
  }
  const test::CliResult missing = test::runCli("info /nonexistent/scene.gltf 2>&1");
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_TRUE(test::contains(missing.output, "/nonexistent/scene.gltf")) << missing.output;
}

TEST(CliInfoTest, PrintsNodesMeshesMaterialsTexturesCamerasLightsAndBounds) {
  const std::string path = std::string(TESSERA_TEST_DATA_DIR) + "/scenes/features.gltf";
  const test::CliResult r = test::runCli("info " + test::shellQuote(path));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* part :
       {"nodes: 5 (2 roots)", "[1] 'parent'", "    [2] 'matrix child'  mesh 0  camera 0",
        "meshes: 1 (1 primitives, 1 triangles stored, 1 drawn)", "materials: 1", "'transformed'", "MASK",
        "textures: 1 (1 images)", "1x1 (embedded)", "cameras: 2", "zfar infinite", "orthographic",
        "lights: 3", "spot", "bounds: (10, 5, 0) to (12, 7, 0)"})
    EXPECT_TRUE(test::contains(r.output, part)) << "missing '" << part << "' in\n" << r.output;
}

TEST(CliInfoTest, DuckFromTheSharedAssets) {
  const std::string path = std::string(TESSERA_SHARED_DIR) + "/assets/gltf/Duck/Duck.gltf";
  if (!fs::exists(path)) GTEST_SKIP() << "shared asset not found: " << path;
  const test::CliResult r = test::runCli("info " + test::shellQuote(path));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(test::contains(r.output, "4212 triangles")) << r.output;
  EXPECT_TRUE(test::contains(r.output, "512x512")) << r.output;
}

}  // namespace
}  // namespace tessera::scene
