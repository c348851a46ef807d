// SceneRenderer: one frame = traversal and culling, camera, lights, then the opaque and the sorted
// blended objects through Renderer::draw (the order is in render.hpp's header comment).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include <tessera/core/error.hpp>
#include <tessera/scene/frustum.hpp>
#include <tessera/scene/render.hpp>

#include "scene/render/draw_programs.hpp"
#include "scene/render/frame_setup.hpp"
#include "scene/render/gpu_primitive.hpp"
#include "scene/render/traversal.hpp"

namespace tessera::scene {

using render::DrawUniforms;
using render::FrameUniforms;
using render::GpuPrimitive;
using render::Program;
using render::VisibleObject;

struct SceneRenderer::Impl {
  explicit Impl(const Scene& s) : scene(s), textures(s) {}
  const Scene& scene;
  render::TextureCache textures;
  std::map<std::pair<int, int>, std::unique_ptr<GpuPrimitive>> primitives;  // (mesh, primitive)

  const GpuPrimitive& gpu(int mesh, int primitive) {
    std::unique_ptr<GpuPrimitive>& g = primitives[{mesh, primitive}];
    if (!g) {
      g = std::make_unique<GpuPrimitive>(
          render::makeGpuPrimitive(scene.meshes[size_t(mesh)].primitives[size_t(primitive)]));
    }
    return *g;
  }
};

namespace {

bool endsWithCaseless(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (size_t i = 0; i < suffix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i]) return false;
  }
  return true;
}

ShadingMode resolveShading(const Scene& scene, ShadingMode requested) {
  if (requested != ShadingMode::Auto) return requested;
  const bool classic =
      endsWithCaseless(scene.sourcePath, ".obj") || endsWithCaseless(scene.sourcePath, ".ply");
  return classic ? ShadingMode::Phong : ShadingMode::Pbr;
}

// Display (sRGB-encoded) colour to linear, the inverse of the encoding the shaders end with.
Vec3f displayToLinear(const Vec3f& c) { return shading::srgbToLinear(Vec3<float>(c.x, c.y, c.z)); }

struct PreparedDraw {
  const VisibleObject* object;
  const Material* material;
  float viewDepth;  // view-space z of the bounds' centre (negative in front of the camera)
};

}  // namespace

const char* toString(FogFrequency frequency) {
  return frequency == FogFrequency::PerVertex ? "vertex" : "pixel";
}

const char* toString(ShadingMode mode) {
  switch (mode) {
    case ShadingMode::Auto: return "auto";
    case ShadingMode::Flat: return "flat";
    case ShadingMode::Gouraud: return "gouraud";
    case ShadingMode::Phong: return "phong";
    case ShadingMode::Pbr: return "pbr";
  }
  return "?";
}

std::string SceneRenderStats::toString() const {
  std::string s;
  const auto line = [&s](const char* name, uint64_t v) {
    s += std::string(name) + " " + std::to_string(v) + "\n";
  };
  s += std::string("shading ") + scene::toString(shading) + "\n";
  line("nodes_visited", nodesVisited);
  line("subtrees_culled", subtreesCulled);
  line("bounds_tests", boundsTests);
  line("objects_visited", objectsVisited);
  line("objects_culled", objectsCulled);
  line("objects_drawn", objectsDrawn);
  line("objects_opaque", opaqueDrawn);
  line("objects_mask", maskDrawn);
  line("objects_blend", blendDrawn);
  line("objects_skipped", objectsSkipped);
  line("triangles_submitted", trianglesSubmitted);
  line("lines_submitted", linesSubmitted);
  line("points_submitted", pointsSubmitted);
  line("lights_ignored", lightsIgnored);
  return s + pipeline.toString();
}

SceneRenderer::SceneRenderer(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
SceneRenderer::~SceneRenderer() = default;

SceneRenderStats SceneRenderer::render(const RenderOptions& options, ColorTarget& color,
                                       DepthStencilTarget& depth, Renderer& renderer) {
  if (color.format() != ColorFormat::RGBA8_UNorm) {
    throw Error(ErrorCode::InvalidArgument, std::string("renderScene: the colour target is ") +
                                                tessera::toString(color.format()) + ", not RGBA8_UNorm");
  }
  if (color.width() != depth.width() || color.height() != depth.height()) {
    throw Error(ErrorCode::Mismatch, "renderScene: colour target " + std::to_string(color.width()) + "x" +
                                         std::to_string(color.height()) + " but depth target " +
                                         std::to_string(depth.width()) + "x" +
                                         std::to_string(depth.height()));
  }
  if (options.fogTable) {
    if (!options.fog) {
      throw Error(ErrorCode::InvalidArgument, "renderScene: RenderOptions::fogTable is set but fog is not");
    }
    options.fogTable->validate();
  }
  if (!(options.maxAnisotropy >= 1.0f && options.maxAnisotropy <= 16.0f)) {
    throw Error(ErrorCode::InvalidArgument,
                "renderScene: maxAnisotropy " + std::to_string(options.maxAnisotropy) + " is not in [1, 16]");
  }
  const Scene& scene = impl_->scene;
  SceneRenderStats stats;
  stats.shading = resolveShading(scene, options.shading);
  const bool pbr = stats.shading == ShadingMode::Pbr;

  // Camera, culling, lights: everything that can throw comes before the targets are touched.
  const std::vector<Mat4f> world = worldMatrices(scene);
  const ViewSetup view = resolveCamera(scene, options, float(color.width()) / float(color.height()));
  const Mat4f viewProjection = view.projection * view.view;
  const Frustum frustum = Frustum::fromMatrix(viewProjection);
  const std::vector<VisibleObject> visible =
      render::collectVisible(scene, world, options.frustumCulling ? &frustum : nullptr, stats);

  FrameUniforms frame;
  frame.viewProjection = viewProjection;
  frame.view = view.view;
  frame.eye = view.eye;
  frame.forward = view.forward;
  frame.orthographic = view.orthographic;
  frame.exposure = options.exposure;
  frame.toneMap = options.toneMap;
  if (options.fog) {
    frame.fogEnabled = true;
    frame.fog = *options.fog;
    frame.fog.color = displayToLinear(options.fog->color);
    frame.fogPerVertex = options.fogFrequency == FogFrequency::PerVertex;
    if (options.fogTable) frame.fogTable = &*options.fogTable;
  }
  impl_->textures.setMaxAnisotropy(options.maxAnisotropy);
  render::setLights(frame, scene, world, options, view, pbr, stats);

  // Opaque and MASK objects in traversal order; BLEND ones back to front afterwards.
  std::vector<PreparedDraw> opaque, blended;
  for (const VisibleObject& o : visible) {
    const Primitive& p = scene.meshes[size_t(o.mesh)].primitives[size_t(o.primitive)];
    const Material& m = scene.materialOf(p);
    const Vec3f c = o.bounds.center();
    const float z = (view.view * Vec4f(c, 1.0f)).z;
    (m.alphaMode == AlphaMode::Blend ? blended : opaque).push_back({&o, &m, z});
  }
  std::stable_sort(blended.begin(), blended.end(),
                   [](const PreparedDraw& a, const PreparedDraw& b) { return a.viewDepth < b.viewDepth; });

  const Vec3f bg = options.background;
  color.clear({bg.x, bg.y, bg.z, 1.0f});
  depth.clear(1.0f);
  Framebuffer fb;
  fb.colors = {&color};
  fb.depthStencil = &depth;
  renderer.resetStats();

  const float autoSize = std::max(1.0f, std::round(float(std::min(color.width(), color.height())) / 256.0f));
  const float pointSize = options.pointSize > 0.0f ? options.pointSize : autoSize;

  const auto drawOne = [&](const PreparedDraw& d, bool blend) {
    const VisibleObject& o = *d.object;
    const Primitive& p = scene.meshes[size_t(o.mesh)].primitives[size_t(o.primitive)];
    const Mat4f& model = world[size_t(o.node)];
    const Mat3f linear(model);
    const float det = determinant(linear);
    if (p.vertexCount() == 0 || p.elementCount() == 0 || !(std::abs(det) > 0.0f) || !std::isfinite(det)) {
      ++stats.objectsSkipped;
      return;
    }
    const GpuPrimitive& gpu = impl_->gpu(o.mesh, o.primitive);
    const Material& m = *d.material;

    DrawUniforms u;
    u.model = model;
    u.normalMatrix = transpose(inverse(linear));
    u.tangentMatrix = linear;
    u.tangentSign = det < 0.0f ? -1.0f : 1.0f;
    u.hasTangents = gpu.hasNormals && gpu.hasTangents;
    render::setMaterial(u, m, impl_->textures, options.reflection);
    u.unlit = !gpu.triangles && !gpu.hasNormals;
    u.flatNormals = gpu.triangles && (!gpu.hasNormals || stats.shading == ShadingMode::Flat);

    Program program = Program::Classic;
    if (pbr) program = Program::Pbr;
    // A light-mapped surface has no lighting to do per vertex: its light is a texture, per pixel.
    if (stats.shading == ShadingMode::Gouraud && gpu.hasNormals && !u.lightMap.texture)
      program = Program::Gouraud;

    PipelineState state;
    state.topology = gpu.topology;
    state.raster.cullMode = gpu.triangles && !m.doubleSided ? CullMode::Back : CullMode::None;
    state.raster.frontFace = det < 0.0f ? FrontFace::Clockwise : FrontFace::CounterClockwise;
    state.raster.pointSize = pointSize;
    state.raster.lineWidth = pointSize;
    state.depth.testEnable = true;
    state.depth.writeEnable = !blend;
    state.depth.compare = CompareOp::Less;
    if (blend) {
      BlendTargetState& b = state.blend.targets[0];
      b.enable = true;
      b.srcColor = BlendFactor::SrcAlpha;
      b.dstColor = BlendFactor::OneMinusSrcAlpha;
      b.srcAlpha = BlendFactor::One;  // keeps alpha 1 over the opaque background
      b.dstAlpha = BlendFactor::OneMinusSrcAlpha;
    }
    const bool discard = m.alphaMode == AlphaMode::Mask;
    render::drawObject(program, renderer, fb, state, gpu, frame, u, discard);

    ++stats.objectsDrawn;
    ++(blend ? stats.blendDrawn : discard ? stats.maskDrawn : stats.opaqueDrawn);
    if (gpu.triangles)
      stats.trianglesSubmitted += p.triangleCount();
    else if (p.topology == scene::Topology::Points)
      stats.pointsSubmitted += p.primitiveCount();
    else
      stats.linesSubmitted += p.primitiveCount();
  };
  for (const PreparedDraw& d : opaque) drawOne(d, false);
  for (const PreparedDraw& d : blended) drawOne(d, true);
  stats.pipeline = renderer.stats();
  return stats;
}

SceneRenderStats renderScene(const Scene& scene, const RenderOptions& options, ColorTarget& color,
                             DepthStencilTarget& depth, Renderer& renderer) {
  SceneRenderer r(scene);
  return r.render(options, color, depth, renderer);
}

}  // namespace tessera::scene
