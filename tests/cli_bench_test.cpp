// `tessera bench` as a user runs it: the built binary (TESSERA_CLI_PATH), its JSON line, its PNG output
// and its exit codes.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/image/image.hpp>
#include <tessera/image/png.hpp>

#include "cli_test_util.hpp"

namespace {

struct RunResult {
  int exitCode = -1;
  std::string out;  // stdout only
};

RunResult run(const std::string& args) {
  const tessera::test::CliResult r = tessera::test::runCli(args);
  return {r.exitCode, r.output};
}

// The raw text of `"key":value` in a flat JSON object (a string keeps its quotes); "" when absent.
std::string field(const std::string& json, const std::string& key) {
  const std::string quoted = "\"" + key + "\":";
  const size_t at = json.find(quoted);
  if (at == std::string::npos) return "";
  const size_t start = at + quoted.size();
  size_t end = start;
  if (json[start] == '"') {
    end = json.find('"', start + 1);
    return end == std::string::npos ? "" : json.substr(start, end + 1 - start);
  }
  while (end < json.size() && json[end] != ',' && json[end] != '}') ++end;
  return json.substr(start, end - start);
}

TEST(CliBench, JsonLineHasGlpeersFields) {
  const RunResult r = run("bench W1 --frames 1 --warmup 0 --size 64x36 --threads 1 --json 2>/dev/null");
  ASSERT_EQ(r.exitCode, 0) << r.out;
  // One JSON object on one line, nothing else on stdout.
  ASSERT_FALSE(r.out.empty());
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << r.out;
  EXPECT_EQ(r.out.front(), '{');
  EXPECT_EQ(r.out[r.out.size() - 2], '}');
  EXPECT_EQ(field(r.out, "workload"), "\"W1\"");
  EXPECT_EQ(field(r.out, "name"), "\"overdraw-opaque\"");
  EXPECT_EQ(field(r.out, "unit"), "\"Mfrag/s\"");
  EXPECT_EQ(field(r.out, "frames"), "1");
  EXPECT_EQ(field(r.out, "warmup"), "0");
  EXPECT_EQ(field(r.out, "threads"), "1");
  EXPECT_EQ(field(r.out, "renderer"), "\"tessera\"");
  for (const char* key : {"median_ms", "min_ms", "max_ms", "throughput"}) {
    const std::string value = field(r.out, key);
    ASSERT_FALSE(value.empty()) << key << " missing in " << r.out;
    EXPECT_GT(std::strtod(value.c_str(), nullptr), 0.0) << key << " in " << r.out;
  }
  // One frame: median, min and max are that frame's time.
  EXPECT_EQ(field(r.out, "median_ms"), field(r.out, "min_ms"));
  EXPECT_EQ(field(r.out, "median_ms"), field(r.out, "max_ms"));
}

TEST(CliBench, TableLineAndThreadsRecorded) {
  const RunResult r = run("bench W2 --frames 2 --warmup 0 --size 32x18 --threads 2 --json 2>/dev/null");
  ASSERT_EQ(r.exitCode, 0) << r.out;
  EXPECT_EQ(field(r.out, "threads"), "2");
  EXPECT_EQ(field(r.out, "workload"), "\"W2\"");

  const RunResult table = run("bench W1 --frames 1 --warmup 0 --size 32x18 2>/dev/null");
  ASSERT_EQ(table.exitCode, 0) << table.out;
  EXPECT_NE(table.out.find("W1 overdraw-opaque   median "), std::string::npos) << table.out;
  EXPECT_NE(table.out.find(" Mfrag/s\n"), std::string::npos) << table.out;
}

TEST(CliBench, OutWritesTheLastFrame) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "tessera_cli_bench_test";
  std::filesystem::remove_all(dir);
  const RunResult r =
      run("bench W1 --frames 1 --warmup 0 --size 64x36 --json --out '" + dir.string() + "' 2>/dev/null");
  ASSERT_EQ(r.exitCode, 0) << r.out;
  const tessera::Image8 image = tessera::readPng((dir / "W1.png").string());
  ASSERT_EQ(image.width, 64);
  ASSERT_EQ(image.height, 36);
  tessera::Image8 expected(64, 36);
  expected.fill(0, 128, 255, 255);
  EXPECT_TRUE(image == expected);
  std::filesystem::remove_all(dir);
}

// --sphere sets W4's stacks x slices: the throughput divides by 2 * stacks * slices triangles, and bad
// shapes are refused before anything runs.
TEST(CliBench, SphereSetsW4sTriangleCount) {
  const RunResult r =
      run("bench W4 --sphere 8x16 --frames 1 --warmup 0 --size 64x36 --threads 1 --json 2>/dev/null");
  ASSERT_EQ(r.exitCode, 0) << r.out;
  const double ms = std::strtod(field(r.out, "median_ms").c_str(), nullptr);
  const double mtris = std::strtod(field(r.out, "throughput").c_str(), nullptr);
  ASSERT_GT(ms, 0.0) << r.out;
  EXPECT_NEAR(mtris * ms * 1000.0, 2.0 * 8 * 16, 0.01 * 2 * 8 * 16) << r.out;
  for (const char* bad : {"8", "0x16", "8x", "x16", "8x16x2", "-8x16", "4096x8192"}) {
    const RunResult refused = run(std::string("bench W4 --frames 1 --sphere ") + bad + " 2>&1");
    EXPECT_EQ(refused.exitCode, 2) << bad;
    EXPECT_NE(refused.out.find("--sphere"), std::string::npos) << bad << ": " << refused.out;
  }
}

// --tile-memory picks where the fast path renders a tile; the stats show it, and the image is the same.
TEST(CliBench, TileMemoryModesGiveTheSameImage) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "tessera_cli_tile_memory_test";
  std::filesystem::remove_all(dir);
  auto tiles = [](const std::string& stats) {
    const std::string key = "tiles_in_tile_memory ";
    const size_t at = stats.find(key);
    return at == std::string::npos ? -1L : std::strtol(stats.c_str() + at + key.size(), nullptr, 10);
  };
  std::vector<tessera::Image8> images;
  for (const char* mode : {"always", "never", "auto"}) {
    const std::string out = (dir / mode).string();
    const RunResult r =
        run(std::string("bench W2 --frames 1 --warmup 0 --size 192x128 --threads 2 --stats ") +
            "--tile-memory " + mode + " --out '" + out + "' 2>&1");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    const long n = tiles(r.out);
    if (std::string(mode) == "never") {
      EXPECT_EQ(n, 0) << r.out;
    } else {
      EXPECT_EQ(n, 6) << mode << ": " << r.out;  // 3 x 2 tiles, each under W2's 32 full-screen triangles
    }
    images.push_back(tessera::readPng(out + "/W2.png"));
  }
  EXPECT_TRUE(images[0] == images[1]);
  EXPECT_TRUE(images[0] == images[2]);
  std::filesystem::remove_all(dir);
  const RunResult bad = run("bench W2 --frames 1 --tile-memory sometimes 2>&1");
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.out.find("--tile-memory"), std::string::npos) << bad.out;
}

TEST(CliBench, UnknownOrMissingWorkloadsExit2) {
  EXPECT_EQ(run("bench W9 2>/dev/null").exitCode, 2);
  // W5 (shadow map + 4x MSAA) is not implemented yet; W3 is (its run is checked below).
  EXPECT_EQ(run("bench W3 --frames 1 --warmup 0 --size 64x36 2>/dev/null").exitCode, 0);
  EXPECT_EQ(run("bench W5 --frames 1 2>/dev/null").exitCode, 2);
  // A bad name anywhere in the list stops the run before anything is timed, so nothing is printed.
  const RunResult mixed = run("bench W1 W9 --frames 1 --size 8x8 --json 2>/dev/null");
  EXPECT_EQ(mixed.exitCode, 2);
  EXPECT_EQ(mixed.out, "");
  EXPECT_EQ(run("bench W1 --size 64 2>/dev/null").exitCode, 2);
  EXPECT_EQ(run("bench W1 --frames 0 2>/dev/null").exitCode, 2);
}

}  // namespace
