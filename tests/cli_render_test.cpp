// `tessera render`, run as a program: it writes a readable PNG of the requested size (1280x720 demo.png
// by default), exits 2 and writes nothing for a bad --size, a bad option or a broken scene file, renders glTF
// / OBJ scenes, and --stats prints counters.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include <tessera/image/image.hpp>
#include <tessera/image/png.hpp>

#include "cli_test_util.hpp"

namespace tessera {
namespace {

namespace fs = std::filesystem;

using test::contains;
using RunResult = test::CliResult;

std::string quote(const std::string& s) { return test::shellQuote(s); }

// Runs `tessera <args>` in `dir`, capturing stdout and stderr together.
RunResult run(const fs::path& dir, const std::string& args) {
  return test::runCli(args + " 2>&1", dir.string());
}

class CliRenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ =
        fs::temp_directory_path() / ("tessera_cli_render_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  bool folderIsEmpty() const { return fs::is_empty(dir_); }

  fs::path dir_;
};

TEST_F(CliRenderTest, WritesTheDemoAtTheRequestedSize) {
  const RunResult r = run(dir_, "render -o " + quote(path("scene.png")) + " --size 200x120");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Image8 image = readPng(path("scene.png"));
  EXPECT_EQ(image.width, 200);
  EXPECT_EQ(image.height, 120);
  EXPECT_TRUE(contains(r.output, "scene.png")) << r.output;
}

TEST_F(CliRenderTest, DefaultsToDemoPngAt1280x720) {
  const RunResult r = run(dir_, "render");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Image8 image = readPng(path("demo.png"));
  EXPECT_EQ(image.width, 1280);
  EXPECT_EQ(image.height, 720);
}

TEST_F(CliRenderTest, SameArgumentsGiveTheSameFile) {
  ASSERT_EQ(run(dir_, "render --output a.png --size 96x54").exitCode, 0);
  ASSERT_EQ(run(dir_, "render --output b.png --size 96x54").exitCode, 0);
  EXPECT_EQ(readPng(path("a.png")), readPng(path("b.png")));
}

TEST_F(CliRenderTest, StatsPrintsPipelineCounters) {
  const RunResult r = run(dir_, "render -o s.png --size 64x36 --stats");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "vertices_shaded ")) << r.output;
  EXPECT_TRUE(contains(r.output, "fragments_shaded ")) << r.output;
  EXPECT_TRUE(contains(r.output, "primitives_clipped ")) << r.output;
}

TEST_F(CliRenderTest, BadSizeExitsTwoNamingTheValueAndWritesNothing) {
  for (const std::string size :
       {"0x0", "abc", "100000x10", "640x", "x480", "-5x10", "12x34x56", "16385x16"}) {
    const RunResult r = run(dir_, "render -o out.png --size=" + quote(size));  // = keeps "-5x10" a value
    EXPECT_EQ(r.exitCode, 2) << "--size '" << size << "': " << r.output;
    EXPECT_TRUE(contains(r.output, "'" + size + "'")) << "--size '" << size << "': " << r.output;
    EXPECT_TRUE(folderIsEmpty()) << "--size '" << size << "' wrote a file";
  }
  // An empty value is refused by the option parser itself, still with exit code 2.
  EXPECT_EQ(run(dir_, "render -o out.png --size=").exitCode, 2);
  EXPECT_TRUE(folderIsEmpty());
}

TEST_F(CliRenderTest, LargestSideIsAccepted) {
  const RunResult r = run(dir_, "render -o tall.png --size 1x16384");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Image8 image = readPng(path("tall.png"));
  EXPECT_EQ(image.width, 1);
  EXPECT_EQ(image.height, 16384);
}

std::string sceneData(const std::string& name) { return std::string(TESSERA_TEST_DATA_DIR) + "/" + name; }

TEST_F(CliRenderTest, RendersAGltfFileAtTheRequestedSize) {
  const RunResult r =
      run(dir_, "render " + quote(sceneData("scenes/features.gltf")) + " -o out.png --size 80x60 --stats");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Image8 image = readPng(path("out.png"));
  EXPECT_EQ(image.width, 80);
  EXPECT_EQ(image.height, 60);
  EXPECT_TRUE(contains(r.output, "objects_drawn 1")) << r.output;
  EXPECT_TRUE(contains(r.output, "objects_culled 0")) << r.output;
  EXPECT_TRUE(contains(r.output, "triangles_submitted 1")) << r.output;
  EXPECT_TRUE(contains(r.output, "frame_seconds ")) << r.output;
  EXPECT_TRUE(contains(r.output, "fragments_shaded ")) << r.output;
}

TEST_F(CliRenderTest, DefaultOutputIsTheSceneNameAndOptionsAreAccepted) {
  const RunResult r = run(dir_, "render " + quote(sceneData("scenes/polygons.obj")) +
                                    " --size 40x30 --shading gouraud --fog exp2:0.3 --fog-color ff8000"
                                    " --background 0.1,0.2,0.3 --threads 1 --camera 0 2>&1");
  // polygons.obj has no camera: --camera 0 is refused, naming the option and the count.
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--camera 0")) << r.output;
  EXPECT_TRUE(folderIsEmpty());
  const RunResult ok =
      run(dir_, "render " + quote(sceneData("scenes/polygons.obj")) +
                    " --size 40x30 --shading flat --fog linear:1:20:range --background 1a2b3c");
  ASSERT_EQ(ok.exitCode, 0) << ok.output;
  const Image8 image = readPng(path("polygons.png"));
  EXPECT_EQ(image.rgba[0], 0x1a);  // the top-left corner is background
  EXPECT_EQ(image.rgba[1], 0x2b);
  EXPECT_EQ(image.rgba[2], 0x3c);
}

TEST_F(CliRenderTest, FileCameraAndLookAtCameraRender) {
  const std::string scene = quote(sceneData("scenes/features.gltf"));
  EXPECT_EQ(run(dir_, "render " + scene + " -o a.png --size 32x32 --camera 1").exitCode, 0);
  EXPECT_EQ(
      run(dir_, "render " + scene + " -o b.png --size 32x32 --eye 11,6,5 --target 11,6,0 --ortho").exitCode,
      0);
  const RunResult r = run(dir_, "render " + scene + " -o c.png --size 32x32 --camera 2");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "has 2 camera(s)")) << r.output;
}

TEST_F(CliRenderTest, BadSceneOptionsExitTwoNamingTheValueAndWriteNothing) {
  const std::string scene = quote(sceneData("scenes/features.gltf"));
  for (const std::string args :
       {"--shading=toon", "--fog=linear:5:1", "--fog=exp:-1", "--fog=fog", "--fog=exp:0.1 --fog-color=red",
        "--background=1,2,3", "--background=#12345", "--tonemap=filmic", "--eye=1,2,3",
        "--eye=1,2 --target=0,0,0", "--exposure=0"}) {
    const RunResult r = run(dir_, "render " + scene + " -o out.png --size 16x16 " + args);
    EXPECT_EQ(r.exitCode, 2) << args << ": " << r.output;
    EXPECT_TRUE(contains(r.output, "invalid --")) << args << ": " << r.output;
    EXPECT_TRUE(folderIsEmpty()) << args << " wrote a file";
  }
}

// Table fog and per-vertex fog: each bad value exits 2 with a message naming the option and the value.
TEST_F(CliRenderTest, BadFogTablesAndFrequenciesExitTwoNamingOptionAndValue) {
  const std::string scene = quote(sceneData("scenes/features.gltf"));
  for (const auto& [args, message] : std::initializer_list<std::pair<std::string, std::string>>{
           {"--fog=table:0:10:", "invalid --fog 'table:0:10:'"},
           {"--fog=table:0:10:1", "invalid --fog 'table:0:10:1'"},
           {"--fog=table:0:10:1,1.5", "invalid --fog 'table:0:10:1,1.5'"},
           {"--fog=table:10:0:1,0", "invalid --fog 'table:10:0:1,0'"},
           {"--fog=table:0:10:1,x:range", "invalid --fog 'table:0:10:1,x:range'"},
           {"--fog=table:0:10", "invalid --fog 'table:0:10'"},
           {"--fog=exp:0.1 --fog-frequency=sometimes",
            "invalid --fog-frequency 'sometimes': expected pixel or vertex"},
           {"--fog-frequency=vertex", "invalid --fog-frequency 'vertex': expected --fog as well"},
       }) {
    const RunResult r = run(dir_, "render " + scene + " -o out.png --size 16x16 " + args);
    EXPECT_EQ(r.exitCode, 2) << args << ": " << r.output;
    EXPECT_TRUE(contains(r.output, message)) << args << ": " << r.output;
    EXPECT_TRUE(folderIsEmpty()) << args << " wrote a file";
  }
  std::string many = "--fog=table:0:10:1";
  for (int i = 0; i < 256; ++i) many += ",0";  // 257 entries
  EXPECT_EQ(run(dir_, "render " + scene + " -o out.png --size 16x16 " + many).exitCode, 2);
  EXPECT_TRUE(folderIsEmpty());
}

// The demo takes the same options as a file: its fog is replaced by --fog (a red table fog per vertex
// here), its camera is the scene's camera 0 and there is no camera 1.
TEST_F(CliRenderTest, DemoTakesTheSceneOptions) {
  ASSERT_EQ(run(dir_, "render -o plain.png --size 64x36").exitCode, 0);
  const RunResult r = run(dir_,
                          "render -o red.png --size 64x36 --fog table:0:4:1,0.5,0:range --fog-color ff0000 "
                          "--fog-frequency vertex --stats");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "demo scene")) << r.output;
  EXPECT_TRUE(contains(r.output, "objects_drawn 15")) << r.output;
  const Image8 plain = readPng(path("plain.png")), red = readPng(path("red.png"));
  // The floor below the horizon on the right is far beyond 4 m: all fog, pure red.
  const size_t middle = (size_t(13) * 64 + 60) * 4;
  EXPECT_EQ(red.rgba[middle], 255);
  EXPECT_EQ(red.rgba[middle + 1], 0);
  EXPECT_NE(plain.rgba[middle + 1], 0);
  const RunResult noCamera = run(dir_, "render -o c.png --size 16x16 --camera 1");
  EXPECT_EQ(noCamera.exitCode, 2) << noCamera.output;
  EXPECT_TRUE(contains(noCamera.output, "invalid --camera 1: the demo scene has 1 camera(s)"))
      << noCamera.output;
}

TEST_F(CliRenderTest, MissingOrBrokenSceneFilesExitTwoNamingTheFile) {
  for (const std::string& file : {path("missing.gltf"), sceneData("broken/gltf_bad_json.gltf"),
                                  sceneData("broken/glb_truncated.glb"), path("notes.txt")}) {
    const RunResult r = run(dir_, "render " + quote(file) + " -o out.png --size 16x16");
    EXPECT_EQ(r.exitCode, 2) << file << ": " << r.output;
    EXPECT_TRUE(contains(r.output, fs::path(file).filename().string())) << file << ": " << r.output;
    EXPECT_FALSE(fs::exists(path("out.png"))) << file;
  }
}

TEST_F(CliRenderTest, UnwritableOutputExitsTwo) {
  const RunResult r = run(dir_, "render -o " + quote(path("missing/folder/out.png")) + " --size 32x18");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_TRUE(folderIsEmpty());
}

}  // namespace
}  // namespace tessera
