// `tessera diff A.png B.png`: compares two images and checks them against
// thresholds, for golden-image tests and by hand. Exit codes: 0 within every
// given threshold, 1 some threshold exceeded (each one is printed), 2 bad
// input (unreadable file, size mismatch, bad option), reported by main().
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <tessera/core/error.hpp>
#include <tessera/image/diff.hpp>
#include <tessera/image/png.hpp>

#include "tools/tessera/commands.hpp"

namespace tessera::cli {
namespace {

struct DiffOptions {
  std::string pathA, pathB, heatMapPath;
  double minPsnr = 0;
  int maxError = 0;
  int tolerance = 0;
  double maxFraction = 0;
  CLI::Option* minPsnrOption = nullptr;
  CLI::Option* maxErrorOption = nullptr;
  CLI::Option* maxFractionOption = nullptr;
  CLI::Option* heatMapOption = nullptr;
};

std::string formatPsnr(double psnr) {
  if (std::isinf(psnr)) return "identical";
  char text[64];
  std::snprintf(text, sizeof text, "%.2f dB", psnr);
  return text;
}

int runDiff(const DiffOptions& o) {
  const Image8 a = readPng(o.pathA);
  const Image8 b = readPng(o.pathB);
  if (a.width != b.width || a.height != b.height) {
    throw Error(ErrorCode::Mismatch, "image sizes differ: " + o.pathA + " is " + std::to_string(a.width) +
                                         "x" + std::to_string(a.height) + ", " + o.pathB + " is " +
                                         std::to_string(b.width) + "x" + std::to_string(b.height));
  }
  const ImageDiff d = compareImages(a, b, o.tolerance);

  std::printf("%s vs %s (%dx%d)\n", o.pathA.c_str(), o.pathB.c_str(), a.width, a.height);
  std::printf("PSNR: %s\n", formatPsnr(d.psnr).c_str());
  std::printf("max error: %d (R %d, G %d, B %d, A %d)\n", d.maxError, d.maxErrorPerChannel[0],
              d.maxErrorPerChannel[1], d.maxErrorPerChannel[2], d.maxErrorPerChannel[3]);
  std::printf("pixels over tolerance %d: %lld of %lld (%.4f%%)\n", o.tolerance,
              static_cast<long long>(d.pixelsOverTolerance), static_cast<long long>(d.pixelCount),
              100.0 * d.fractionOverTolerance());
  if (o.heatMapOption->count() > 0) {
    writePng(o.heatMapPath, diffHeatMap(a, b));
    std::printf("heat map: %s\n", o.heatMapPath.c_str());
  }

  std::vector<std::string> failures;
  char line[256];
  if (o.minPsnrOption->count() > 0 && d.psnr < o.minPsnr) {
    std::snprintf(line, sizeof line, "PSNR %.2f dB is below --min-psnr %g", d.psnr, o.minPsnr);
    failures.emplace_back(line);
  }
  if (o.maxErrorOption->count() > 0 && d.maxError > o.maxError) {
    std::snprintf(line, sizeof line, "max error %d is above --max-error %d", d.maxError, o.maxError);
    failures.emplace_back(line);
  }
  if (o.maxFractionOption->count() > 0 && d.fractionOverTolerance() > o.maxFraction) {
    std::snprintf(line, sizeof line, "%.4f%% of pixels over tolerance %d is above --max-fraction %g (%g%%)",
                  100.0 * d.fractionOverTolerance(), o.tolerance, o.maxFraction, 100.0 * o.maxFraction);
    failures.emplace_back(line);
  }
  for (const std::string& failure : failures) std::printf("FAIL: %s\n", failure.c_str());
  std::printf("result: %s\n", failures.empty() ? "pass" : "fail");
  std::fflush(stdout);
  return failures.empty() ? 0 : 1;
}

}  // namespace

void addDiffCommand(CLI::App& app, int& exitCode) {
  // Options live as long as the App's callbacks, which may run after this returns.
  auto o = std::make_shared<DiffOptions>();
  CLI::App* diff =
      app.add_subcommand("diff", "Compare two PNG images (PSNR, max error, pixels over tolerance)");
  diff->add_option("a", o->pathA, "First image (PNG)")->required();
  diff->add_option("b", o->pathB, "Second image (PNG)")->required();
  o->minPsnrOption =
      diff->add_option("--min-psnr", o->minPsnr, "Fail (exit 1) when PSNR is below DB")->type_name("DB");
  o->maxErrorOption = diff->add_option("--max-error", o->maxError,
                                       "Fail when any channel of any pixel differs by more than N (0-255)")
                          ->type_name("N")
                          ->check(CLI::Range(0, 255));
  diff->add_option("--tolerance", o->tolerance,
                   "Per-channel difference a pixel may have without counting as over (0-255, default 0)")
      ->type_name("N")
      ->check(CLI::Range(0, 255));
  o->maxFractionOption =
      diff->add_option("--max-fraction", o->maxFraction,
                       "Fail when more than this fraction (0-1) of pixels is over --tolerance")
          ->type_name("F")
          ->check(CLI::Range(0.0, 1.0));
  o->heatMapOption = diff->add_option("--heatmap", o->heatMapPath,
                                      "Write a heat map of the differences (black where equal) to this PNG")
                         ->type_name("OUT.png");
  diff->callback([o, &exitCode] { exitCode = runDiff(*o); });
}

}  // namespace tessera::cli
