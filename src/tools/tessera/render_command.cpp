// `tessera render`: renders a scene (for now only the built-in demo) to a PNG file.
//
//   tessera render [scene] [-o/--output PATH] [--size WxH] [--stats]
//
// Exit codes: 0 written; 2 bad arguments, an unsupported scene file, or an error
// while rendering or writing (nothing is written then: writePng is atomic).
#include <cstdio>
#include <memory>
#include <string>

#include <tessera/core/error.hpp>
#include <tessera/core/limits.hpp>
#include <tessera/image/image.hpp>
#include <tessera/image/png.hpp>
#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/stats.hpp>

#include "demo/demo_scene.hpp"
#include "tools/tessera/commands.hpp"

namespace tessera::cli {
namespace {

struct RenderOptions {
  std::string scene;
  std::string output = "demo.png";
  std::string size = "1280x720";
  bool stats = false;
};

// One side of --size: decimal digits only (no sign, spaces or suffix), 1..kMaxTargetSize.
bool parseSide(const std::string& text, int& side) {
  if (text.empty() || text.size() > 6) return false;
  int value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    value = value * 10 + (c - '0');
  }
  if (value < 1 || value > kMaxTargetSize) return false;
  side = value;
  return true;
}

// "WxH" -> width, height; false for anything else, including sizes outside 1..kMaxTargetSize.
bool parseSize(const std::string& text, int& width, int& height) {
  const size_t x = text.find_first_of("xX");
  if (x == std::string::npos) return false;
  return parseSide(text.substr(0, x), width) && parseSide(text.substr(x + 1), height);
}

int runRender(const RenderOptions& options) {
  if (!options.scene.empty()) {
    std::fprintf(stderr, "tessera: error: cannot render '%s': scene files are not supported yet (issue 5)\n",
                 options.scene.c_str());
    return 2;
  }
  int width = 0, height = 0;
  if (!parseSize(options.size, width, height)) {
    std::fprintf(stderr,
                 "tessera: error: invalid --size '%s': expected WxH with W and H in 1..%d, e.g. 1280x720\n",
                 options.size.c_str(), kMaxTargetSize);
    return 2;
  }
  try {
    ColorTarget color(width, height, ColorFormat::RGBA8_UNorm);
    DepthStencilTarget depth(width, height, DepthFormat::D32_Float);
    PipelineStats stats;
    demo::renderDemoScene(color, depth, &stats);

    Image8 image;
    image.width = width;
    image.height = height;
    image.rgba = color.toRGBA8();
    writePng(options.output, image);
    std::printf("wrote %s (%dx%d, demo scene)\n", options.output.c_str(), width, height);
    if (options.stats) std::printf("%s", stats.toString().c_str());
  } catch (const Error& e) {
    std::fprintf(stderr, "tessera: error: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace

void addRenderCommand(CLI::App& app, int& exitCode) {
  // The options live as long as the callback that reads them (CLI11 keeps both).
  auto options = std::make_shared<RenderOptions>();
  CLI::App* render =
      app.add_subcommand("render", "Render a scene (default: the built-in demo scene) to a PNG file");
  render->add_option("scene", options->scene, "Scene file to render (not supported yet, issue 5)");
  render->add_option("-o,--output", options->output, "PNG file to write")->capture_default_str();
  render->add_option("--size", options->size, "Image size as WxH")->capture_default_str();
  render->add_flag("--stats", options->stats, "Print the pipeline statistics of the frame");
  render->callback([options, &exitCode] { exitCode = runRender(*options); });
}

}  // namespace tessera::cli
