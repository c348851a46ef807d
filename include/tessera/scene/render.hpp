// The scene renderer (A1, A2, A3, A5, A12, R1, R7, R8): draws a Scene (scene.hpp) through the pipeline
// (Renderer::draw) into an RGBA8 colour target holding sRGB-encoded values.
//
// One frame, in order:
//   1. world matrices of every node; per node the world-space bounds of its whole subtree;
//   2. the camera (resolveCamera): the file's camera N, an explicit look-at camera, or an automatic one
//      framing sceneBounds;
//   3. hierarchical view-frustum culling (Frustum, frustum.hpp): from each root, a subtree whose bounds
//      are outside one of the 6 planes is skipped whole, a subtree wholly inside is not tested further,
//      otherwise each primitive's world bounds are tested. Nothing of a culled primitive is converted or
//      drawn (its vertex buffers are only built when it is first drawn);
//   4. opaque and MASK primitives in traversal order, depth test and writes on; then BLEND primitives
//      sorted back to front by the view-space depth of their bounds' centre (stable, so ties keep
//      traversal order), depth test on, writes off, src-alpha / one-minus-src-alpha blending (on the
//      sRGB-encoded values the target holds, as a fixed-function pipeline without sRGB targets does);
//   5. per fragment: material -> lighting (ShadingMode; or a light map) -> exposure and tone map ->
//      fog -> linear to sRGB encoding, all in the fragment shader (the fog factor from the vertex
//      shader when RenderOptions::fogFrequency is PerVertex).
//
// Conventions: the scene's (glTF's): right-handed, +Y up, counter-clockwise front faces; a node whose
// world matrix has a negative determinant (a mirror) draws with clockwise front faces so culling and
// FragmentInput::frontFacing stay right. Normals go through the inverse transpose of the world
// matrix's 3x3; tangents through the 3x3 itself, their handedness w times the determinant's sign.
// Colours in RenderOptions are display (sRGB-encoded) values in [0, 1]; lights and materials linear.
//
// Lighting: the scene's KHR_lights_punctual lights (at most shading::kMaxLights - 1; the rest are
// ignored and counted in SceneRenderStats::lightsIgnored), or, when the scene has none, a default
// directional key light from above behind the camera's right shoulder. Always plus a hemisphere
// ambient light (RenderOptions::ambientSky / ambientGround). In the PBR model the hemisphere lights
// the diffuse lobe ((1 - metallic) baseColor) and, as a crude uniform environment, the specular lobe
// with its normal-incidence reflectance F0 = mix(0.04, baseColor, metallic), both times occlusion: no
// image-based lighting, so metals are not black. The default key light's intensity is pi times larger
// in PBR than in the classic model (which has no 1/pi), so a white Lambertian surface looks the same.
//
// Errors: tessera::Error (InvalidArgument) for a camera index out of range or a camera no node uses,
// a colour target that is not RGBA8_UNorm, targets of different sizes, a fog table without fog or
// not valid, maxAnisotropy outside [1, 16]; nothing is drawn then.
// Thread safety: one SceneRenderer per thread; the Scene must outlive it and not change.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <tessera/math/mat.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/pipeline/renderer.hpp>
#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/stats.hpp>
#include <tessera/scene/scene.hpp>
#include <tessera/shading/fog.hpp>
#include <tessera/shading/reflection.hpp>

namespace tessera::scene {

// How surfaces are lit. Flat, Gouraud and Phong use the classic fixed-function material
// (Material::classic: OBJ/MTL's own values, glTF's derived from metallic-roughness) lit per face, per
// vertex and per pixel; Pbr the glTF metallic-roughness BRDF per pixel. Auto: Pbr for scenes loaded
// from glTF (or built in code), Phong for OBJ and PLY files (whose materials are classic).
enum class ShadingMode : uint8_t { Auto, Flat, Gouraud, Phong, Pbr };
const char* toString(ShadingMode mode);

enum class ToneMap : uint8_t { Clamp, Reinhard, Aces };

enum class FogFrequency : uint8_t { PerPixel, PerVertex };
const char* toString(FogFrequency frequency);

// A camera placed by hand (A2): gluLookAt's eye, target and up; perspective with yfov, or
// orthographic with half-height orthoHalfHeight (the half-width follows the image's aspect).
// znear / zfar <= 0: chosen from the scene's bounds as the automatic camera does.
struct LookAtCamera {
  Vec3f eye{0.0f, 0.0f, 5.0f};
  Vec3f target{0.0f, 0.0f, 0.0f};
  Vec3f up{0.0f, 1.0f, 0.0f};
  float yfov = 0.8726646f;  // 50 degrees, radians
  bool orthographic = false;
  float orthoHalfHeight = 1.0f;
  float znear = 0.0f, zfar = 0.0f;
};

struct RenderOptions {
  // The file's camera by index into Scene::cameras (the first node reachable from the roots that
  // uses it places it); -1: `lookAt` when set, else the automatic camera. A file camera keeps its
  // yfov (ymag) but takes the image's aspect ratio, so the image is never stretched.
  int camera = -1;
  std::optional<LookAtCamera> lookAt;
  // The automatic camera: looks at the centre of sceneBounds from +Z, a little to the right and
  // above (direction (0.3, 0.35, 1)), far enough that the bounds' sphere fits the image; perspective
  // with yfov `autoFov` or, when `orthographic`, orthographic around that sphere.
  bool orthographic = false;
  float autoFov = 0.8726646f;  // 50 degrees

  ShadingMode shading = ShadingMode::Auto;
  shading::ReflectionModel reflection = shading::ReflectionModel::BlinnPhong;  // classic modes only

  bool sceneLights = true;                   // false: ignore the file's lights, use the default key light
  float lightIntensity = 1.0f;               // scales the default key light
  Vec3f ambientSky{0.25f, 0.26f, 0.30f};     // hemisphere ambient (linear), from +Y ...
  Vec3f ambientGround{0.10f, 0.09f, 0.08f};  // ... and from -Y

  // Fog (R7), off unless `fog` is set; its colour is a display (sRGB) colour. The factor is fog's law
  // (linear, exp, exp2) or, when `fogTable` is set, the table's entry linearly interpolated at the
  // distance (shading::FogTable: `size` factors at equal steps over [start, end], clamped beyond),
  // the distance being fog.distance's (eye-space |z| or range). fogFrequency: computed per pixel from
  // the interpolated position, or per vertex and the factor interpolated (cheaper, and coarse on
  // large triangles, as OpenGL's per-vertex fog).
  std::optional<shading::Fog> fog;
  std::optional<shading::FogTable> fogTable;  // needs `fog`; checked by FogTable::validate()
  FogFrequency fogFrequency = FogFrequency::PerPixel;
  Vec3f background{0.18f, 0.20f, 0.24f};  // display (sRGB) colour the target is cleared to
  float exposure = 1.0f;                  // linear scale before the tone map
  ToneMap toneMap = ToneMap::Clamp;

  // The anisotropy limit of every mip-mapped texture (glTF samplers have none: 1 = isotropic), in
  // [1, 16]; non-mipmapped textures stay isotropic.
  float maxAnisotropy = 1.0f;

  bool frustumCulling = true;  // false: every primitive is drawn (the pipeline clips what is outside)
  float pointSize = 0.0f;      // points and lines, pixels; 0: max(1, round(min(width, height) / 256))
};

// Per-frame counts. Objects are primitive instances (a primitive of a mesh used by a node).
struct SceneRenderStats {
  uint64_t nodesVisited = 0;    // nodes the traversal reached (not those inside culled subtrees)
  uint64_t subtreesCulled = 0;  // nodes whose whole subtree was outside the frustum
  uint64_t boundsTests = 0;     // box-frustum tests made (subtrees and objects)
  uint64_t objectsVisited = 0;  // every object of the active scene, culled or not
  uint64_t objectsCulled = 0;   // of those, outside the frustum (alone or with their subtree)
  uint64_t objectsDrawn = 0;    // opaqueDrawn + maskDrawn + blendDrawn
  uint64_t opaqueDrawn = 0, maskDrawn = 0, blendDrawn = 0;
  uint64_t objectsSkipped = 0;      // drawn neither way: no vertices, or a singular world matrix
  uint64_t trianglesSubmitted = 0;  // triangles of the drawn objects (Primitive::triangleCount)
  uint64_t linesSubmitted = 0, pointsSubmitted = 0;
  uint64_t lightsIgnored = 0;               // scene lights beyond the light list's capacity
  ShadingMode shading = ShadingMode::Auto;  // the mode used (Auto resolved)
  PipelineStats pipeline;                   // the frame's pipeline counters (the Renderer's, reset first)

  std::string toString() const;  // "name value" lines, scene counters then pipeline counters
};

// The camera a frame uses, in world space.
struct ViewSetup {
  Mat4f view;        // world -> view (right-handed, looking down -Z)
  Mat4f projection;  // view -> clip (OpenGL depth [-1, 1])
  Vec3f eye;         // camera position
  Vec3f forward;     // unit view direction
  bool orthographic = false;
};

// The camera of `options` for an image of aspect width / height (see RenderOptions::camera).
ViewSetup resolveCamera(const Scene& scene, const RenderOptions& options, float aspect);

// Draws frames of one scene, keeping the vertex buffers and textures it builds between frames.
class SceneRenderer {
 public:
  explicit SceneRenderer(const Scene& scene);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Clears `color` to options.background and `depth` to 1, then draws the frame. `color` must be
  // RGBA8_UNorm and the same size as `depth`. Resets renderer's statistics.
  SceneRenderStats render(const RenderOptions& options, ColorTarget& color, DepthStencilTarget& depth,
                          Renderer& renderer);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One frame of `scene` with a temporary SceneRenderer.
SceneRenderStats renderScene(const Scene& scene, const RenderOptions& options, ColorTarget& color,
                             DepthStencilTarget& depth, Renderer& renderer);

}  // namespace tessera::scene
