// `tessera diff`, run as a program: exit codes 0 (within thresholds),
// 1 (a threshold exceeded, and which), 2 (bad input), and what it prints.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include <tessera/image/image.hpp>
#include <tessera/image/png.hpp>

#include "cli_test_util.hpp"

namespace tessera {
namespace {

namespace fs = std::filesystem;

using test::contains;
using test::shellQuote;
using RunResult = test::CliResult;

// Runs `tessera <args>`, capturing stdout and stderr together.
RunResult run(const std::string& args) { return test::runCli(args + " 2>&1"); }

class CliDiffTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ =
        fs::temp_directory_path() / ("tessera_cli_diff_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // a: 2x1 grey; b: the same with one channel of one pixel off by 10.
    // PSNR = 10 log10(65025 / (100 / 8)) = 37.16 dB; max error 10 (R); 1 of 2 pixels differs.
    Image8 a(2, 1);
    a.fill(100, 100, 100, 255);
    Image8 b = a;
    b.at(1, 0)[0] = 110;
    writePng(path("a.png"), a);
    writePng(path("a_copy.png"), a);
    writePng(path("b.png"), b);
    writePng(path("small.png"), Image8(1, 1));
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string diffArgs(const std::string& a, const std::string& b, const std::string& options = "") const {
    return "diff " + shellQuote(path(a)) + " " + shellQuote(path(b)) + (options.empty() ? "" : " " + options);
  }

  fs::path dir_;
};

TEST_F(CliDiffTest, IdenticalImagesExitZero) {
  const RunResult r = run(diffArgs("a.png", "a_copy.png", "--min-psnr 60 --max-error 0"));
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "PSNR: identical")) << r.output;
  EXPECT_TRUE(contains(r.output, "max error: 0 (R 0, G 0, B 0, A 0)")) << r.output;
  EXPECT_TRUE(contains(r.output, "0 of 2")) << r.output;
  EXPECT_TRUE(contains(r.output, "result: pass")) << r.output;
}

TEST_F(CliDiffTest, ReportsPsnrMaxErrorAndPixelsWithoutThresholds) {
  const RunResult r = run(diffArgs("a.png", "b.png"));
  EXPECT_EQ(r.exitCode, 0) << r.output;  // nothing to exceed
  EXPECT_TRUE(contains(r.output, "PSNR: 37.16 dB")) << r.output;
  EXPECT_TRUE(contains(r.output, "max error: 10 (R 10, G 0, B 0, A 0)")) << r.output;
  EXPECT_TRUE(contains(r.output, "pixels over tolerance 0: 1 of 2 (50.0000%)")) << r.output;
}

TEST_F(CliDiffTest, MinPsnr) {
  RunResult r = run(diffArgs("a.png", "b.png", "--min-psnr 40"));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "FAIL: PSNR 37.16 dB is below --min-psnr 40")) << r.output;
  EXPECT_TRUE(contains(r.output, "result: fail")) << r.output;
  r = run(diffArgs("a.png", "b.png", "--min-psnr 37"));
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_FALSE(contains(r.output, "FAIL")) << r.output;
}

TEST_F(CliDiffTest, MaxError) {
  RunResult r = run(diffArgs("a.png", "b.png", "--max-error 9"));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "FAIL: max error 10 is above --max-error 9")) << r.output;
  r = run(diffArgs("a.png", "b.png", "--max-error 10"));
  EXPECT_EQ(r.exitCode, 0) << r.output;
}

TEST_F(CliDiffTest, ToleranceAndMaxFraction) {
  RunResult r = run(diffArgs("a.png", "b.png", "--tolerance 9 --max-fraction 0.25"));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "FAIL: 50.0000% of pixels over tolerance 9 is above --max-fraction 0.25"))
      << r.output;
  r = run(diffArgs("a.png", "b.png", "--tolerance 9 --max-fraction 0.5"));
  EXPECT_EQ(r.exitCode, 0) << r.output;
  r = run(diffArgs("a.png", "b.png", "--tolerance 10 --max-fraction 0"));
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "pixels over tolerance 10: 0 of 2")) << r.output;
}

TEST_F(CliDiffTest, EveryExceededThresholdIsPrinted) {
  const RunResult r = run(diffArgs("a.png", "b.png", "--min-psnr 50 --max-error 1 --max-fraction 0.1"));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "--min-psnr")) << r.output;
  EXPECT_TRUE(contains(r.output, "--max-error")) << r.output;
  EXPECT_TRUE(contains(r.output, "--max-fraction")) << r.output;
}

TEST_F(CliDiffTest, HeatMapIsWritten) {
  const RunResult r = run(diffArgs("a.png", "b.png", "--heatmap " + shellQuote(path("heat.png"))));
  EXPECT_EQ(r.exitCode, 0) << r.output;
  const Image8 heat = readPng(path("heat.png"));
  ASSERT_EQ(heat.width, 2);
  ASSERT_EQ(heat.height, 1);
  EXPECT_EQ(heat.at(0, 0)[0] + heat.at(0, 0)[1] + heat.at(0, 0)[2], 0);  // equal pixel: black
  EXPECT_GT(heat.at(1, 0)[0] + heat.at(1, 0)[1] + heat.at(1, 0)[2], 0);  // differing pixel: coloured
}

TEST_F(CliDiffTest, MissingFileExitsTwoNamingIt) {
  const RunResult r = run(diffArgs("a.png", "absent.png"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_TRUE(contains(r.output, path("absent.png"))) << r.output;
}

TEST_F(CliDiffTest, CorruptFileExitsTwo) {
  std::ofstream(path("bad.png"), std::ios::binary) << "\x89PNG\r\n\x1a\nnot really";
  const RunResult r = run(diffArgs("bad.png", "a.png"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_TRUE(contains(r.output, path("bad.png"))) << r.output;
}

TEST_F(CliDiffTest, SizeMismatchExitsTwoWithBothSizes) {
  const RunResult r = run(diffArgs("a.png", "small.png"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "2x1")) << r.output;
  EXPECT_TRUE(contains(r.output, "1x1")) << r.output;
}

TEST_F(CliDiffTest, BadOptionValuesExitTwo) {
  EXPECT_EQ(run(diffArgs("a.png", "b.png", "--max-error 300")).exitCode, 2);
  EXPECT_EQ(run(diffArgs("a.png", "b.png", "--max-fraction 1.5")).exitCode, 2);
  EXPECT_EQ(run(diffArgs("a.png", "b.png", "--min-psnr lots")).exitCode, 2);
  EXPECT_EQ(run("diff " + shellQuote(path("a.png"))).exitCode, 2);  // second image missing
}

}  // namespace
}  // namespace tessera
