// `tessera render`: renders a scene file (glTF, GLB, OBJ, PLY) or, without one, the built-in demo scene
// to a PNG file.
//
//   tessera render [scene] [-o/--output PATH] [--size WxH] [--camera N] [--eye X,Y,Z --target X,Y,Z]
//                  [--ortho] [--shading flat|gouraud|phong|pbr] [--fog MODE[:range]] [--fog-color C]
//                  [--fog-frequency pixel|vertex] [--background C] [--exposure E]
//                  [--tonemap clamp|reinhard|aces] [--no-cull] [--threads N] [--stats]
//
// The demo is a scene built in code (demo/demo_scene.hpp), drawn by the same scene renderer as a file:
// its own options (camera 0, fog, background, ambient, anisotropy) are the defaults the command-line
// options override.
//
// Exit codes: 0 written; 2 bad arguments, a scene file that cannot be loaded, or an error while
// rendering or writing. Every option value is checked before the scene is loaded, and nothing is
// written on an error (writePng is atomic).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <tessera/core/error.hpp>
#include <tessera/core/limits.hpp>
#include <tessera/image/image.hpp>
#include <tessera/image/png.hpp>
#include <tessera/pipeline/renderer.hpp>
#include <tessera/pipeline/resources.hpp>
#include <tessera/scene/load.hpp>
#include <tessera/scene/render.hpp>

#include "demo/demo_scene.hpp"
#include "tools/tessera/commands.hpp"
#include "tools/tessera/render_args.hpp"

namespace tessera::cli {
namespace {

struct RenderCommandOptions {
  std::string scene;
  std::string output;  // default: demo.png, or the scene file's stem + ".png"
  std::string size = "1280x720";
  int camera = -1;
  std::string eye, target;
  bool ortho = false;
  std::string shading = "auto";
  std::string fog, fogColour = "0.7,0.75,0.8", fogFrequency, background;
  float exposure = 1.0f;
  std::string toneMap = "clamp";
  bool noCull = false;
  int threads = 0;
  bool stats = false;
};

int fail(const std::string& message) {
  std::fprintf(stderr, "tessera: error: %s\n", message.c_str());
  return 2;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Image8 toImage(const ColorTarget& color) {
  Image8 image;
  image.width = color.width();
  image.height = color.height();
  image.rgba = color.toRGBA8();
  return image;
}

// Every option given into scene::RenderOptions (which holds the scene's defaults: the demo's, or
// RenderOptions{} for a file); false (with the message printed) on a bad one.
bool toRenderOptions(const RenderCommandOptions& o, scene::RenderOptions& r, int& code) {
  const auto bad = [&code](const std::string& option, const std::string& value, const std::string& expected) {
    code = fail("invalid " + option + " '" + value + "': expected " + expected);
    return false;
  };
  if (!parseShading(o.shading, r.shading))
    return bad("--shading", o.shading, "flat, gouraud, phong, pbr or auto");
  if (!o.background.empty() && !parseColour(o.background, r.background))
    return bad("--background", o.background, "R,G,B with each in [0, 1], or hex RRGGBB");
  if (!o.fog.empty()) {
    shading::Fog fog;
    std::optional<shading::FogTable> table;
    if (!parseFog(o.fog, fog, table))
      return bad("--fog", o.fog,
                 "linear:START:END (0 <= START < END), exp:DENSITY or exp2:DENSITY (> 0), or "
                 "table:START:END:F0,F1,... (2 to " +
                     std::to_string(shading::kMaxFogTableSize) +
                     " factors in [0, 1]), optionally followed by :range");
    if (!parseColour(o.fogColour, fog.color))
      return bad("--fog-color", o.fogColour, "R,G,B with each in [0, 1], or hex RRGGBB");
    r.fog = fog;
    r.fogTable = table;
  }
  if (!o.fogFrequency.empty()) {
    if (!parseFogFrequency(o.fogFrequency, r.fogFrequency))
      return bad("--fog-frequency", o.fogFrequency, "pixel or vertex");
    if (!r.fog) return bad("--fog-frequency", o.fogFrequency, "--fog as well (this scene has no fog)");
  }
  if (!(o.exposure > 0.0f)) return bad("--exposure", std::to_string(o.exposure), "a number > 0");
  r.exposure = o.exposure;
  if (o.toneMap == "clamp")
    r.toneMap = scene::ToneMap::Clamp;
  else if (o.toneMap == "reinhard")
    r.toneMap = scene::ToneMap::Reinhard;
  else if (o.toneMap == "aces")
    r.toneMap = scene::ToneMap::Aces;
  else
    return bad("--tonemap", o.toneMap, "clamp, reinhard or aces");
  if (!o.eye.empty() || !o.target.empty()) {
    scene::LookAtCamera c;
    if (o.eye.empty() || !parseVec3(o.eye, c.eye)) return bad("--eye", o.eye, "X,Y,Z (with --target)");
    if (o.target.empty() || !parseVec3(o.target, c.target))
      return bad("--target", o.target, "X,Y,Z (with --eye)");
    if (c.eye == c.target) return bad("--target", o.target, "a point other than --eye");
    c.orthographic = o.ortho;
    c.orthoHalfHeight = length(c.target - c.eye) * 0.5f;
    r.lookAt = c;
  }
  r.orthographic = o.ortho;
  // --camera wins over --eye / --target, which win over the scene's default camera.
  if (o.camera >= 0 || r.lookAt) r.camera = o.camera;
  r.frustumCulling = !o.noCull;
  return true;
}

// Renders `scene` (loaded from o.scene, or the demo when o.scene is empty) and writes the PNG.
int renderLoaded(const RenderCommandOptions& o, const scene::Scene& scene,
                 const scene::RenderOptions& options, int width, int height, double loadSeconds) {
  const std::string label = o.scene.empty() ? "the demo scene" : o.scene;
  if (options.camera >= 0 && size_t(options.camera) >= scene.cameras.size()) {
    return fail("invalid --camera " + std::to_string(options.camera) + ": " + label + " has " +
                std::to_string(scene.cameras.size()) + " camera(s)" +
                (scene.cameras.empty() ? "" : ", numbered 0.." + std::to_string(scene.cameras.size() - 1)));
  }
  ColorTarget color(width, height, ColorFormat::RGBA8_UNorm);
  DepthStencilTarget depth(width, height, DepthFormat::D32_Float);
  Renderer renderer(o.threads);
  scene::SceneRenderer sceneRenderer(scene);
  const auto frameStart = std::chrono::steady_clock::now();
  const scene::SceneRenderStats stats = sceneRenderer.render(options, color, depth, renderer);
  const double frameSeconds = secondsSince(frameStart);

  std::string output = o.output;
  if (output.empty())
    output = o.scene.empty() ? "demo.png" : std::filesystem::path(o.scene).stem().string() + ".png";
  writePng(output, toImage(color));
  std::printf("wrote %s (%dx%d, %s, %llu of %llu objects drawn)\n", output.c_str(), width, height,
              o.scene.empty() ? "demo scene" : o.scene.c_str(),
              static_cast<unsigned long long>(stats.objectsDrawn),
              static_cast<unsigned long long>(stats.objectsVisited));
  if (o.stats) {
    std::printf("load_seconds %.4f\nframe_seconds %.4f\nthreads %d\n", loadSeconds, frameSeconds,
                renderer.threadCount());
    std::printf("%s", stats.toString().c_str());
  }
  for (const std::string& w : scene.warnings)
    std::fprintf(stderr, "tessera: warning: %s: %s\n", label.c_str(), w.c_str());
  return 0;
}

int runRender(const RenderCommandOptions& o) {
  int width = 0, height = 0;
  if (!parseSize(o.size, width, height)) {
    return fail("invalid --size '" + o.size + "': expected WxH with W and H in 1.." +
                std::to_string(kMaxTargetSize) + ", e.g. 1280x720");
  }
  scene::RenderOptions options = o.scene.empty() ? demo::demoRenderOptions() : scene::RenderOptions{};
  int code = 0;
  if (!toRenderOptions(o, options, code)) return code;
  try {
    const auto loadStart = std::chrono::steady_clock::now();
    const scene::Scene scene = o.scene.empty() ? demo::makeDemoScene() : scene::loadScene(o.scene);
    return renderLoaded(o, scene, options, width, height, secondsSince(loadStart));
  } catch (const Error& e) {
    return fail(e.what());
  }
}

}  // namespace

void addRenderCommand(CLI::App& app, int& exitCode) {
  // The options live as long as the callback that reads them (CLI11 keeps both).
  auto o = std::make_shared<RenderCommandOptions>();
  CLI::App* render = app.add_subcommand(
      "render", "Render a scene file (glTF, GLB, OBJ, PLY; default: the built-in demo scene) to a PNG file");
  render->add_option("scene", o->scene, "Scene file to render (.gltf, .glb, .obj, .ply)");
  render->add_option("-o,--output", o->output,
                     "PNG file to write (default: demo.png, or SCENE's name + .png)");
  render->add_option("--size", o->size, "Image size as WxH")->capture_default_str();
  render
      ->add_option("--camera", o->camera, "Use the scene file's camera N (0-based; default: frame the scene)")
      ->check(CLI::NonNegativeNumber);
  render->add_option("--eye", o->eye, "Look-at camera position X,Y,Z (with --target)");
  render->add_option("--target", o->target, "Look-at camera target X,Y,Z (with --eye)");
  render->add_flag("--ortho", o->ortho, "Orthographic projection for the automatic or look-at camera");
  render->add_option("--shading", o->shading, "flat, gouraud, phong (classic materials) or pbr (glTF BRDF)")
      ->capture_default_str();
  render->add_option(
      "--fog", o->fog,
      "Fog: linear:START:END, exp:DENSITY, exp2:DENSITY or table:START:END:F0,F1,... [:range]");
  render->add_option("--fog-color", o->fogColour, "Fog colour R,G,B in [0, 1] or hex RRGGBB")
      ->capture_default_str();
  render->add_option("--fog-frequency", o->fogFrequency,
                     "Fog factor per pixel (default) or per vertex, interpolated (needs --fog)");
  render->add_option("--background", o->background, "Background colour R,G,B in [0, 1] or hex RRGGBB");
  render->add_option("--exposure", o->exposure, "Linear exposure factor before the tone map")
      ->capture_default_str();
  render->add_option("--tonemap", o->toneMap, "Tone map: clamp, reinhard or aces")->capture_default_str();
  render->add_flag("--no-cull", o->noCull, "Draw every object (no view-frustum culling)");
  render->add_option("--threads", o->threads, "Render threads (default: TESSERA_THREADS or all cores)")
      ->check(CLI::Range(0, 256));
  render->add_flag("--stats", o->stats, "Print scene and pipeline statistics and load / frame times");
  render->callback([o, &exitCode] { exitCode = runRender(*o); });
}

}  // namespace tessera::cli
