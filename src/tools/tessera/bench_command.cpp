// `tessera bench`: times the benchmark workloads of shared/bench/WORKLOADS.md and prints them in the
// layout of the llvmpipe harness glpeer (table or --json), so that bench/compare can put the two side by
// side.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <tessera/core/limits.hpp>
#include <tessera/image/image.hpp>
#include <tessera/image/png.hpp>

#include "bench/workloads.hpp"
#include "tools/tessera/commands.hpp"

namespace tessera::cli {
namespace {

constexpr const char* kRendererName = "tessera";

struct BenchOptions {
  std::vector<std::string> workloads;
  int threads = 0;  // 0: TESSERA_THREADS, else the machine's hardware threads
  int frames = 20;
  int warmup = 3;
  std::string outDir;
  bool json = false;
  bool stats = false;
  std::string size;
  std::string sphere;               // W4's "STACKSxSLICES"; empty: WORKLOADS.md's 512x1024
  std::string path;                 // "fast" / "reference"; empty: the renderer's default (TESSERA_PATH)
  int lanes = 0;                    // 4, 8, 16; 0: the renderer's default (TESSERA_LANES)
  std::string tileMemory = "auto";  // "auto" / "always" / "never" (Renderer::setTileMemory)
};

// Frame times in milliseconds; the median of an even count is the mean of the middle two, as glpeer's.
struct FrameTimes {
  std::vector<double> ms;
  double median() const {
    std::vector<double> s = ms;
    std::sort(s.begin(), s.end());
    const size_t n = s.size();
    return n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
  }
  double min() const { return *std::min_element(ms.begin(), ms.end()); }
  double max() const { return *std::max_element(ms.begin(), ms.end()); }
};

// "WxH" with both sides in [1, maxSide]; false for anything else.
bool parseSize(const std::string& text, int& width, int& height, int maxSide = kMaxTargetSize) {
  const size_t x = text.find('x');
  if (x == std::string::npos || x == 0 || x + 1 == text.size()) return false;
  const auto side = [maxSide](const std::string& digits, int& out) {
    if (digits.empty() || digits.size() > 5) return false;
    for (char c : digits)
      if (c < '0' || c > '9') return false;
    out = std::stoi(digits);
    return out >= 1 && out <= maxSide;
  };
  return side(text.substr(0, x), width) && side(text.substr(x + 1), height);
}

// Why a workload of WORKLOADS.md is not available here, or "" when the name is not one of them.
const char* missingReason(const std::string& id) {
  if (id == "W5") return "needs a shadow map and 4x MSAA, not implemented yet (issue 3)";
  return "";
}

int runBench(BenchOptions options) {
  bench::WorkloadOptions sizes;
  if (!options.size.empty() && !parseSize(options.size, sizes.width, sizes.height)) {
    std::fprintf(stderr, "tessera bench: --size takes WxH with sides 1..%d, not '%s'\n", kMaxTargetSize,
                 options.size.c_str());
    return 2;
  }
  // 2 * stacks * slices triangles: 256x512 is 256k, 512x1024 1M, 1024x2048 4M.
  constexpr int kMaxSphereSide = 16384;
  if (!options.sphere.empty() && (!parseSize(options.sphere, sizes.stacks, sizes.slices, kMaxSphereSide) ||
                                  int64_t{sizes.stacks} * sizes.slices > (int64_t{1} << 24))) {
    std::fprintf(
        stderr,
        "tessera bench: --sphere takes STACKSxSLICES with sides 1..%d and at most 2^24 cells, not '%s'\n",
        kMaxSphereSide, options.sphere.c_str());
    return 2;
  }
  std::vector<std::string> ids = options.workloads.empty() ? bench::workloadIds() : options.workloads;
  // Every name is checked before anything runs, so that a typo does not cost a minute of benchmarking.
  const std::vector<std::string> known = bench::workloadIds();
  for (const std::string& id : ids) {
    if (std::find(known.begin(), known.end(), id) != known.end()) continue;
    const std::string reason = missingReason(id);
    if (!reason.empty()) {
      std::fprintf(stderr, "tessera bench: %s %s\n", id.c_str(), reason.c_str());
    } else {
      std::fprintf(stderr, "tessera bench: unknown workload '%s' (known: W1 W2 W3 W4)\n", id.c_str());
    }
    return 2;
  }
  if (options.threads <= 0) options.threads = defaultThreadCount();
  if (!options.outDir.empty()) std::filesystem::create_directories(options.outDir);

  // The header goes where glpeer's renderer lines go: stdout for the table, stderr with --json, so that
  // --json output is one JSON object per line and nothing else.
  std::FILE* info = options.json ? stderr : stdout;
  {
    Renderer probe(1);
    const bool reference =
        options.path.empty() ? probe.path() == RenderPath::Reference : options.path == "reference";
    const int lanes = options.lanes ? options.lanes : probe.laneWidth();
    std::fprintf(
        info,
        "renderer: %s; path: %s; lanes: %d; threads: %d; target: %dx%d RGBA8 + D32F; frames: %d warm-up + "
        "%d timed\n",
        kRendererName, reference ? "reference" : "fast", lanes, options.threads, sizes.width, sizes.height,
        options.warmup, options.frames);
  }
  std::fflush(info);

  for (const std::string& id : ids) {
    std::unique_ptr<bench::Workload> workload = bench::makeWorkload(id, sizes);  // setup: not timed
    workload->setThreads(options.threads);
    if (!options.path.empty())
      workload->renderer().setPath(options.path == "reference" ? RenderPath::Reference : RenderPath::Fast);
    if (options.lanes) workload->renderer().setLaneWidth(options.lanes);
    workload->renderer().setTileMemory(options.tileMemory == "always"  ? TileMemoryMode::Always
                                       : options.tileMemory == "never" ? TileMemoryMode::Never
                                                                       : TileMemoryMode::Auto);
    for (int i = 0; i < options.warmup; ++i) workload->renderFrame();
    FrameTimes times;
    for (int i = 0; i < options.frames; ++i) {
      // Draws are synchronous: when renderFrame returns, every pixel of the frame is written.
      const auto t0 = std::chrono::steady_clock::now();
      workload->renderFrame();
      const auto t1 = std::chrono::steady_clock::now();
      times.ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    const double median = times.median();
    const double throughput = workload->workPerFrame() / (median * 1e-3) / 1e6;  // both units are M*/s
    if (options.json) {
      std::printf(
          "{\"workload\":\"%s\",\"name\":\"%s\",\"median_ms\":%.4f,\"min_ms\":%.4f,\"max_ms\":%.4f,"
          "\"throughput\":%.4f,\"unit\":\"%s\",\"frames\":%d,\"warmup\":%d,\"threads\":%d,"
          "\"renderer\":\"%s\"}\n",
          workload->id().c_str(), workload->name().c_str(), median, times.min(), times.max(), throughput,
          workload->unit().c_str(), options.frames, options.warmup, options.threads, kRendererName);
    } else {
      const std::string label = workload->id() + " " + workload->name();
      std::printf("%-20s median %8.3f ms  min %8.3f  max %8.3f  %10.2f %s\n", label.c_str(), median,
                  times.min(), times.max(), throughput, workload->unit().c_str());
    }
    std::fflush(stdout);
    if (options.stats) {
      std::fprintf(info, "%s pipeline statistics of the last frame:\n%s", workload->id().c_str(),
                   workload->stats().toString().c_str());
      std::fflush(info);
    }
    if (!options.outDir.empty()) {
      Image8 image;
      image.width = workload->width();
      image.height = workload->height();
      image.rgba = workload->color().toRGBA8();
      writePng((std::filesystem::path(options.outDir) / (workload->id() + ".png")).string(), image);
    }
  }
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, int& exitCode) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Time the benchmark workloads of WORKLOADS.md (W1 W2 W3 W4), in glpeer's output layout");
  cmd->add_option("workloads", options->workloads, "Workloads to run (default: W1 W2 W3 W4)");
  cmd->add_option("--threads", options->threads,
                  "Rendering threads (default: TESSERA_THREADS, else the machine's hardware threads)")
      ->check(CLI::Range(0, 256));
  cmd->add_option("--frames", options->frames, "Timed frames per workload")->check(CLI::Range(1, 100000));
  cmd->add_option("--warmup", options->warmup, "Untimed warm-up frames per workload")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--out", options->outDir, "Write the last frame of each workload as DIR/W<n>.png");
  cmd->add_flag("--json", options->json, "One JSON object per workload per line on stdout, nothing else");
  cmd->add_flag("--stats", options->stats,
                "Print the pipeline statistics of each workload's last frame (stderr with --json)");
  cmd->add_option("--size", options->size, "Target size WxH (default 1920x1080; W4 keeps its sphere)");
  cmd->add_option("--sphere", options->sphere,
                  "W4's sphere as STACKSxSLICES, 2 triangles per cell (default 512x1024: 1M triangles)");
  cmd->add_option("--path", options->path, "Renderer path: fast (default) or reference (TESSERA_PATH)")
      ->check(CLI::IsMember({"fast", "reference"}));
  cmd->add_option("--lanes", options->lanes,
                  "Fast-path lane width: 4, 8 or 16 (default TESSERA_LANES, else 16 in an AVX-512 build and "
                  "8 otherwise)")
      ->check(CLI::IsMember({4, 8, 16}));
  cmd->add_option("--tile-memory", options->tileMemory,
                  "Where the fast path renders a tile: auto (default), always in tile memory, or never (in "
                  "place); the image is the same")
      ->check(CLI::IsMember({"auto", "always", "never"}));
  cmd->callback([options, &exitCode] { exitCode = runBench(*options); });
}

}  // namespace tessera::cli
