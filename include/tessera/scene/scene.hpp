// The scene data model of the application stage (A1): a node hierarchy with meshes, materials,
// textures, cameras and lights, as loaded from glTF 2.0, OBJ/MTL or PLY files (load.hpp) or built in
// code. Plain data with value semantics: every object lives in one vector of Scene and refers to
// others by index (int, -1 = none), as glTF does, so a Scene copies, compares and moves as a value and
// a renderer can walk it without pointers.
//
// Conventions (glTF 2.0's, whatever the file format):
//   - Right-handed, +Y up, metres when the file says so (OBJ and PLY have no unit). Matrices are Mat4f,
//     column-major, acting on column vectors: world = parentWorld * local.
//   - A node's local transform is its matrix when `matrix` is set, else T * R * S (translation, unit
//     quaternion rotation, scale), glTF 2.0 section 3.5.3.
//   - A camera looks down its node's local -Z with +Y up (glTF 3.10); a directional or spot light
//     shines down its node's local -Z (KHR_lights_punctual).
//   - Texture coordinates: (0, 0) is the top-left corner of the image, t grows downwards, i.e. t = 0 is
//     row 0 of SceneImage::pixels and of the Texture makeTexture() builds from it. The OBJ and PLY
//     loaders flip v (t = 1 - v) so their files, written with v up, follow the same rule.
//   - Front faces are counter-clockwise (glTF 3.7.2.1); Material::doubleSided disables culling.
//   - Colours are linear RGB(A) floats, except the texels of base-colour and emissive textures, which
//     are sRGB-encoded (makeTexture(..., srgb = true) decodes them on sampling).
//
// Validity: validate() lists the invariants (every index in range, a tree without cycles, per-vertex
// arrays of equal length, indices below the vertex count). The loaders return only valid scenes; code
// that builds a scene by hand can call validate() to check it. The functions below that walk the
// hierarchy (worldMatrices, sceneBounds) throw tessera::Error on an invalid hierarchy rather than loop.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <tessera/image/image.hpp>
#include <tessera/math/mat.hpp>
#include <tessera/math/quat.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/texture/sampler.hpp>
#include <tessera/texture/texture.hpp>

namespace tessera::scene {

// An axis-aligned box. The default value is empty (min = +inf, max = -inf), so extending it by the
// first point makes it that point.
struct Aabb {
  Vec3f min{std::numeric_limits<float>::infinity()};
  Vec3f max{-std::numeric_limits<float>::infinity()};

  bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
  void extend(const Vec3f& p);
  void extend(const Aabb& box);
  Vec3f center() const;  // (min + max) / 2; meaningless when empty()
  Vec3f size() const;    // max - min; meaningless when empty()
  // The box around the 8 corners of this box transformed by m (empty stays empty): conservative,
  // as large as the exact bounds of the transformed contents or larger.
  Aabb transformed(const Mat4f& m) const;
  friend bool operator==(const Aabb&, const Aabb&) = default;
};

// ---------------------------------------------------------------------------------------------------
// Geometry

// glTF 2.0 primitive modes 0..6, with their numbers.
enum class Topology : uint8_t {
  Points = 0,
  Lines = 1,
  LineLoop = 2,
  LineStrip = 3,
  Triangles = 4,
  TriangleStrip = 5,
  TriangleFan = 6,
};
const char* toString(Topology topology);

// One draw: a vertex array (structure of arrays: positions plus optional attributes of the same
// length, each either empty or positions.size() long) and optional 32-bit indices into it.
struct Primitive {
  Topology topology = Topology::Triangles;
  std::vector<Vec3f> positions;                 // 12 bytes per vertex; object space
  std::vector<Vec3f> normals;                   // unit length, or empty
  std::vector<Vec4f> tangents;                  // xyz unit, w = +-1 the bitangent sign (glTF), or empty
  std::array<std::vector<Vec2f>, 2> texcoords;  // TEXCOORD_0 / TEXCOORD_1, each empty or per vertex
  std::vector<Vec4f> colors;                    // linear RGBA (COLOR_0; RGB files get A = 1), or empty
  std::vector<uint32_t> indices;                // empty = non-indexed: vertices 0, 1, 2, ... in order
  int material = -1;                            // into Scene::materials; -1 = the default Material{}
  Aabb bounds;                                  // of `positions` (every vertex, referenced or not)

  size_t vertexCount() const { return positions.size(); }
  // Vertices the draw walks: indices.size() when indexed, else vertexCount().
  size_t elementCount() const { return indices.empty() ? positions.size() : indices.size(); }
  // Triangles drawn (0 for points and lines): n / 3 for lists, n - 2 for strips and fans (n >= 3).
  size_t triangleCount() const;
  // Points, lines or triangles drawn, by the topology's rule (a loop of n >= 2 vertices has n lines).
  size_t primitiveCount() const;
  // Sets `bounds` from `positions`.
  void computeBounds();
};

struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
  size_t triangleCount() const;  // over every primitive
};

// ---------------------------------------------------------------------------------------------------
// Textures and materials

// How a texture is filtered and wrapped, as a glTF sampler gives it (magFilter, minFilter with its
// mipmap part, wrapS, wrapT). A glTF sampler that leaves a filter undefined gets LINEAR, and minification
// LINEAR_MIPMAP_LINEAR (glTF lets the implementation choose; these are what viewers do).
struct SceneSampler {
  Filter magFilter = Filter::Linear;
  Filter minFilter = Filter::Linear;
  MipFilter mipFilter = MipFilter::Linear;  // None: the glTF NEAREST / LINEAR minification filters
  AddressMode wrapS = AddressMode::Repeat;
  AddressMode wrapT = AddressMode::Repeat;

  // The tessera::Sampler with these fields (anisotropy and the LOD range left at their defaults).
  Sampler toSampler() const;
  friend bool operator==(const SceneSampler&, const SceneSampler&) = default;
};

// A decoded image: 8-bit RGBA, top row first (image.hpp). `uri` is the file it came from, resolved
// against the scene file's folder, or empty when it was embedded (data URI or GLB buffer view).
struct SceneImage {
  std::string name;
  std::string uri;
  Image8 pixels;
};

// A texture: an image and how to sample it (glTF's texture object).
struct SceneTexture {
  std::string name;
  int image = -1;  // into Scene::images
  SceneSampler sampler;
};

// KHR_texture_transform: uv' = T(offset) * R(rotation) * S(scale) * uv, rotation in radians
// counter-clockwise in UV space (the extension's words; with t down the image that is R = rows [c s; -s c],
// see matrix() in scene.cpp), applied to (u, v, 1).
struct TextureTransform {
  Vec2f offset{0.0f, 0.0f};
  float rotation = 0.0f;
  Vec2f scale{1.0f, 1.0f};

  Mat3f matrix() const;  // the 3x3 above, acting on (u, v, 1)
  friend bool operator==(const TextureTransform&, const TextureTransform&) = default;
};

// A material's use of a texture: which texture, which texcoord set, and an optional transform. The
// extension's own texCoord override, when present, has already replaced `texCoord`.
struct TextureRef {
  int texture = -1;  // into Scene::textures; -1 = no texture
  int texCoord = 0;  // 0 or 1: Primitive::texcoords[texCoord]
  std::optional<TextureTransform> transform;

  bool valid() const { return texture >= 0; }
  friend bool operator==(const TextureRef&, const TextureRef&) = default;
};

enum class AlphaMode : uint8_t { Opaque, Mask, Blend };
const char* toString(AlphaMode mode);

// The classic (fixed-function, OpenGL 1.x / MTL) description of a surface. OBJ/MTL fill it from the
// file (Ka Kd Ks Ns Ke, d or 1 - Tr, map_Kd, map_d, map_bump/bump); glTF gets values derived from the
// metallic-roughness model (deriveClassicFromPbr), so a fixed-function renderer can draw any scene.
struct ClassicMaterial {
  Vec3f ambient{0.2f, 0.2f, 0.2f};  // OpenGL's default material
  Vec3f diffuse{0.8f, 0.8f, 0.8f};
  Vec3f specular{0.0f, 0.0f, 0.0f};
  float shininess = 0.0f;  // Blinn-Phong exponent, [0, 1024]
  Vec3f emissive{0.0f, 0.0f, 0.0f};
  float opacity = 1.0f;         // MTL d; 1 = opaque
  TextureRef diffuseTexture;    // map_Kd (sRGB colour)
  TextureRef opacityTexture;    // map_d: a scalar map, opacity = the image's red channel (MTL's rule for
                                // a grey image; grey PNGs decode with R = G = B)
  TextureRef bumpTexture;       // map_bump: a height map, not a normal map
  float bumpMultiplier = 1.0f;  // map_bump -bm
  int illuminationModel = 2;    // MTL illum (2 = Blinn-Phong with specular)
};

// glTF 2.0 material (section 3.9, metallic-roughness) plus the classic fields. The defaults are
// glTF's default material: white, metallic 1, roughness 1, opaque, single-sided.
struct Material {
  std::string name;
  Vec4f baseColorFactor{1.0f, 1.0f, 1.0f, 1.0f};  // linear RGBA
  TextureRef baseColorTexture;                    // sRGB RGBA, multiplied with the factor
  float metallicFactor = 1.0f;
  float roughnessFactor = 1.0f;
  TextureRef metallicRoughnessTexture;  // linear: roughness in G, metalness in B
  TextureRef normalTexture;             // tangent-space normal map, linear RGB
  float normalScale = 1.0f;
  TextureRef occlusionTexture;  // linear: occlusion in R
  float occlusionStrength = 1.0f;
  TextureRef emissiveTexture;  // sRGB RGB, multiplied with the factor
  Vec3f emissiveFactor{0.0f, 0.0f, 0.0f};
  // A baked light map (not in glTF 2.0 core, which has no light maps; built in code): linear RGB
  // irradiance, by convention on TEXCOORD_1 (glTF's second set, as for occlusion), times
  // lightMapFactor (2 = the fixed-function "modulate 2x" of a map stored at half intensity). When set,
  // it is the surface's whole light: the renderer draws the diffuse colour (PBR: the base colour;
  // classic: the diffuse colour, each with its texture and vertex colour) x light map x factor +
  // emissive, and ignores the lights and the ambient, which the map has baked in.
  TextureRef lightMapTexture;
  Vec3f lightMapFactor{1.0f, 1.0f, 1.0f};
  AlphaMode alphaMode = AlphaMode::Opaque;
  float alphaCutoff = 0.5f;  // Mask only: alpha >= cutoff is opaque, else discarded
  bool doubleSided = false;
  ClassicMaterial classic;
};

// Fills m.classic from the metallic-roughness fields: diffuse = base * (1 - metallic); specular =
// mix(0.04, base, metallic) (the dielectric F0 of glTF Appendix B); shininess = 2 / a^2 - 2 with
// a = roughness^2 (the Blinn-Phong exponent of the same lobe width, Walter et al. 2007), clamped to
// [0, 1024]; ambient = diffuse; emissive = emissiveFactor; opacity = base alpha; the base-colour
// texture becomes the diffuse texture.
void deriveClassicFromPbr(Material& m);
// The reverse, for OBJ/MTL: base = (Kd, d), metallic 0, roughness = sqrt(sqrt(2 / (Ns + 2))) (the
// inverse of the mapping above), emissive = Ke, base texture = map_Kd; alpha mode Blend when d < 1,
// else Mask (cutoff 0.5) when map_d is given (a cut-out), else Opaque.
void derivePbrFromClassic(Material& m);

// ---------------------------------------------------------------------------------------------------
// Cameras and lights (attached to nodes)

enum class CameraType : uint8_t { Perspective, Orthographic };

// glTF 2.0 section 3.10. Perspective: yfov (radians, > 0), aspectRatio (width / height; unset = the
// viewport's), znear > 0, zfar > znear or unset = an infinite projection. Orthographic: xmag and ymag
// (half the width and height of the view volume, nonzero), zfar > znear >= 0.
struct Camera {
  std::string name;
  CameraType type = CameraType::Perspective;
  float yfov = 0.8f;
  std::optional<float> aspectRatio;
  float znear = 0.1f;
  std::optional<float> zfar;  // Perspective: unset = infinite. Orthographic: always set.
  float xmag = 1.0f, ymag = 1.0f;

  // The projection matrix (OpenGL clip conventions, depth in [-1, 1]); `viewportAspect` is used when
  // aspectRatio is unset. An infinite perspective is the limit zfar -> inf of perspective().
  Mat4f projection(float viewportAspect) const;
};

enum class LightType : uint8_t { Directional, Point, Spot };
const char* toString(LightType type);

// KHR_lights_punctual: intensity in candela (point, spot) or lux (directional); range: unset =
// infinite (point and spot only); cone angles in radians, 0 <= inner < outer <= pi / 2.
struct Light {
  std::string name;
  LightType type = LightType::Point;
  Vec3f color{1.0f, 1.0f, 1.0f};  // linear RGB
  float intensity = 1.0f;
  std::optional<float> range;
  float innerConeAngle = 0.0f;
  float outerConeAngle = 0.78539816f;  // pi / 4, the extension's default
};

// ---------------------------------------------------------------------------------------------------
// Nodes and the scene

struct Node {
  std::string name;
  int parent = -1;            // -1 for a root (or a node outside the hierarchy)
  std::vector<int> children;  // each child's `parent` is this node
  // The local transform: `matrix` when set, else translate(translation) * R(rotation) * scale(scale).
  Vec3f translation{0.0f, 0.0f, 0.0f};
  Quatf rotation;  // unit quaternion {x, y, z, w}; identity by default
  Vec3f scale{1.0f, 1.0f, 1.0f};
  std::optional<Mat4f> matrix;
  int mesh = -1;    // into Scene::meshes
  int camera = -1;  // into Scene::cameras
  int light = -1;   // into Scene::lights

  Mat4f localMatrix() const;
};

// One of a glTF file's scenes: a name and its root nodes (nodes are shared between scenes).
struct SceneRoots {
  std::string name;
  std::vector<int> roots;
};

struct Scene {
  std::string name;
  std::string sourcePath;  // the file it was loaded from, empty when built in code
  std::vector<Node> nodes;
  std::vector<int> roots;  // root nodes of the active scene: what is drawn
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<SceneTexture> textures;
  std::vector<SceneImage> images;
  std::vector<Camera> cameras;
  std::vector<Light> lights;
  // Every scene of a glTF file and the one `roots` holds (glTF "scene", else 0). OBJ and PLY files
  // and scenes built in code have none.
  std::vector<SceneRoots> scenes;
  int activeScene = -1;
  // What a loader ignored or replaced, one line each (e.g. "animations ignored: 2 (static pose
  // loaded)", "usemtl light: no such material, default material used").
  std::vector<std::string> warnings;

  // Appends `node` as a child of `parent` (or as a root when parent is -1, added to `roots`), setting
  // its parent and the parent's children; returns its index. Throws InvalidArgument for a parent out of
  // range or a node whose `parent` / `children` are already set.
  int addNode(Node node, int parent = -1);
  // The material a primitive uses: materials[p.material], or the default Material{} for -1.
  const Material& materialOf(const Primitive& p) const;
};

// Throws tessera::Error (InvalidArgument / OutOfRange / Mismatch), naming the object and field, unless
// the scene satisfies: every index (roots, children, parent, mesh, camera, light, material, texture,
// image, texCoord 0..1) is in range; parent and children agree; every node has at most one parent and
// the hierarchy has no cycle; roots are nodes without a parent; per-vertex arrays are empty or
// positions.size() long; every index is < positions.size(); positions are finite.
void validate(const Scene& scene);

// World matrix of every node (indexed as Scene::nodes): world = parent world * local, from each
// parentless node down. Throws InvalidArgument for a cycle or a parent out of range.
std::vector<Mat4f> worldMatrices(const Scene& scene);

// World-space bounds of what the active scene draws: the union, over nodes reachable from `roots`
// with a mesh, of each primitive's bounds transformed by the node's world matrix (Aabb::transformed,
// so conservative). Empty when nothing is drawn.
Aabb sceneBounds(const Scene& scene);

// Triangles the active scene draws (each mesh counted once per node that instances it).
size_t drawnTriangleCount(const Scene& scene);

// A 2D texture of `image` with a full mip chain (box-filtered), format SRGB8_A8 when `srgb` (base
// colour, emissive, map_Kd) else RGBA8_UNorm. Row 0 is t = 0 (see the header comment).
Texture makeTexture(const SceneImage& image, bool srgb, bool mipmaps = true);

}  // namespace tessera::scene
