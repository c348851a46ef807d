// `tessera render`, run as a program: it writes a readable PNG of the requested size (1280x720 demo.png
// by default), exits 2 and writes nothing for a bad --size or a scene file, and --stats prints counters.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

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

TEST_F(CliRenderTest, SceneFilesAreNotSupportedYet) {
  const RunResult r = run(dir_, "render scene.gltf -o out.png");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "scene files are not supported yet (issue 5)")) << r.output;
  EXPECT_TRUE(folderIsEmpty());
}

TEST_F(CliRenderTest, UnwritableOutputExitsTwo) {
  const RunResult r = run(dir_, "render -o " + quote(path("missing/folder/out.png")) + " --size 32x18");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_TRUE(folderIsEmpty());
}

}  // namespace
}  // namespace tessera
