// The scene data model: transforms, bounds, validation and the material mappings of scene.hpp.
#include <algorithm>
#include <cmath>
#include <string>

#include <tessera/core/error.hpp>
#include <tessera/math/functions.hpp>
#include <tessera/math/transform.hpp>
#include <tessera/scene/scene.hpp>

namespace tessera::scene {
namespace {

std::string indexed(const char* array, size_t i) {
  return std::string(array) + "[" + std::to_string(i) + "]";
}

[[noreturn]] void fail(ErrorCode code, const std::string& message) { throw Error(code, "scene: " + message); }

void checkIndex(int index, size_t count, const std::string& field, bool allowNone = true) {
  if ((index == -1 && allowNone) || (index >= 0 && size_t(index) < count)) return;
  fail(ErrorCode::OutOfRange,
       field + " " + std::to_string(index) + " is out of range (" + std::to_string(count) + " available)");
}

void checkTextureRef(const TextureRef& ref, const Scene& scene, const std::string& field) {
  checkIndex(ref.texture, scene.textures.size(), field + ".texture");
  if (ref.valid() && (ref.texCoord < 0 || ref.texCoord > 1))
    fail(ErrorCode::InvalidArgument, field + ".texCoord " + std::to_string(ref.texCoord) + " is not 0 or 1");
}

template <class T>
void checkAttribute(const std::vector<T>& values, size_t vertices, const std::string& field) {
  if (!values.empty() && values.size() != vertices)
    fail(ErrorCode::Mismatch, field + " has " + std::to_string(values.size()) + " values for " +
                                  std::to_string(vertices) + " positions");
}

void checkPrimitive(const Primitive& p, const Scene& scene, const std::string& where) {
  if (uint8_t(p.topology) > 6)
    fail(ErrorCode::InvalidArgument, where + ".topology " + std::to_string(int(p.topology)) + " is invalid");
  const size_t n = p.positions.size();
  checkAttribute(p.normals, n, where + ".normals");
  checkAttribute(p.tangents, n, where + ".tangents");
  checkAttribute(p.texcoords[0], n, where + ".texcoords[0]");
  checkAttribute(p.texcoords[1], n, where + ".texcoords[1]");
  checkAttribute(p.colors, n, where + ".colors");
  for (size_t i = 0; i < n; ++i) {
    const Vec3f& v = p.positions[i];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      fail(ErrorCode::InvalidArgument, where + ".positions[" + std::to_string(i) + "] is not finite");
  }
  for (size_t i = 0; i < p.indices.size(); ++i) {
    if (p.indices[i] >= n)
      fail(ErrorCode::OutOfRange, where + ".indices[" + std::to_string(i) + "] " +
                                      std::to_string(p.indices[i]) + " is not below the vertex count " +
                                      std::to_string(n));
  }
  checkIndex(p.material, scene.materials.size(), where + ".material");
}

// Order in which parents come before children, from every parentless node; throws on a cycle (a node
// reached twice, or nodes never reached because every one of them has a parent).
std::vector<int> topologicalOrder(const Scene& scene) {
  const size_t count = scene.nodes.size();
  std::vector<int> order;
  order.reserve(count);
  std::vector<uint8_t> seen(count, 0);
  for (size_t i = 0; i < count; ++i) {
    const int parent = scene.nodes[i].parent;
    checkIndex(parent, count, indexed("nodes", i) + ".parent");
    if (parent != -1) continue;
    order.push_back(int(i));
    seen[i] = 1;
    // Breadth-first over the subtree; `order` doubles as the queue.
    for (size_t head = order.size() - 1; head < order.size(); ++head) {
      const Node& node = scene.nodes[size_t(order[head])];
      for (int child : node.children) {
        checkIndex(child, count, indexed("nodes", size_t(order[head])) + ".children", false);
        if (seen[size_t(child)] || scene.nodes[size_t(child)].parent != order[head])
          fail(ErrorCode::InvalidArgument, indexed("nodes", size_t(child)) + " is a child of nodes[" +
                                               std::to_string(order[head]) + "] but its parent is " +
                                               std::to_string(scene.nodes[size_t(child)].parent) +
                                               (seen[size_t(child)] ? " (reached twice)" : ""));
        seen[size_t(child)] = 1;
        order.push_back(child);
      }
    }
  }
  if (order.size() != count) {
    const size_t missing = size_t(std::find(seen.begin(), seen.end(), 0) - seen.begin());
    fail(ErrorCode::InvalidArgument,
         indexed("nodes", missing) + " is in a cycle of the hierarchy (or its parent does not list it)");
  }
  return order;
}

}  // namespace

const char* toString(Topology topology) {
  switch (topology) {
    case Topology::Points: return "points";
    case Topology::Lines: return "lines";
    case Topology::LineLoop: return "line loop";
    case Topology::LineStrip: return "line strip";
    case Topology::Triangles: return "triangles";
    case Topology::TriangleStrip: return "triangle strip";
    case Topology::TriangleFan: return "triangle fan";
  }
  return "invalid topology";
}

const char* toString(AlphaMode mode) {
  switch (mode) {
    case AlphaMode::Opaque: return "OPAQUE";
    case AlphaMode::Mask: return "MASK";
    case AlphaMode::Blend: return "BLEND";
  }
  return "invalid alpha mode";
}

const char* toString(LightType type) {
  switch (type) {
    case LightType::Directional: return "directional";
    case LightType::Point: return "point";
    case LightType::Spot: return "spot";
  }
  return "invalid light type";
}

// ---- Aabb -------------------------------------------------------------------------------------------------

void Aabb::extend(const Vec3f& p) {
  min = {std::min(min.x, p.x), std::min(min.y, p.y), std::min(min.z, p.z)};
  max = {std::max(max.x, p.x), std::max(max.y, p.y), std::max(max.z, p.z)};
}

void Aabb::extend(const Aabb& box) {
  if (box.empty()) return;
  extend(box.min);
  extend(box.max);
}

Vec3f Aabb::center() const { return (min + max) * 0.5f; }
Vec3f Aabb::size() const { return max - min; }

Aabb Aabb::transformed(const Mat4f& m) const {
  Aabb out;
  if (empty()) return out;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3f p{(corner & 1) ? max.x : min.x, (corner & 2) ? max.y : min.y, (corner & 4) ? max.z : min.z};
    out.extend(transformPoint(m, p));
  }
  return out;
}

// ---- geometry ---------------------------------------------------------------------------------------------

size_t Primitive::triangleCount() const {
  const size_t n = elementCount();
  switch (topology) {
    case Topology::Triangles: return n / 3;
    case Topology::TriangleStrip:
    case Topology::TriangleFan: return n >= 3 ? n - 2 : 0;
    default: return 0;
  }
}

size_t Primitive::primitiveCount() const {
  const size_t n = elementCount();
  switch (topology) {
    case Topology::Points: return n;
    case Topology::Lines: return n / 2;
    case Topology::LineLoop: return n >= 2 ? n : 0;
    case Topology::LineStrip: return n >= 2 ? n - 1 : 0;
    default: return triangleCount();
  }
}

void Primitive::computeBounds() {
  bounds = Aabb{};
  for (const Vec3f& p : positions) bounds.extend(p);
}

size_t Mesh::triangleCount() const {
  size_t total = 0;
  for (const Primitive& p : primitives) total += p.triangleCount();
  return total;
}

// ---- samplers, texture transforms, textures ---------------------------------------------------------------

Sampler SceneSampler::toSampler() const {
  Sampler s;
  s.magFilter = magFilter;
  s.minFilter = minFilter;
  s.mipFilter = mipFilter;
  s.addressU = wrapS;
  s.addressV = wrapT;
  s.addressW = wrapT;
  return s;
}

Mat3f TextureTransform::matrix() const {
  const float c = tessera::cos(rotation), s = tessera::sin(rotation);
  // Rows [c s; -s c]: what the extension's example (offset (0, 1), rotation pi/2, scale 0.5 selects the
  // lower-left quadrant "rotated clockwise") and the TextureTransformTest sample model (the arrow must
  // hit the green marker, not the red "opposite direction" one) require, and what viewers implement.
  // Read as column-major the extension's GLSL mat3(c, s, 0, -s, c, 0, 0, 0, 1) would be the transpose,
  // which sends (0, 1)-offset uvs outside [0, 1] in its own example.
  return Mat3f::fromRows({c * scale.x, s * scale.y, offset.x},   //
                         {-s * scale.x, c * scale.y, offset.y},  //
                         {0.0f, 0.0f, 1.0f});
}

Texture makeTexture(const SceneImage& image, bool srgb, bool mipmaps) {
  checkImage(image.pixels, image.uri.empty() ? image.name.c_str() : image.uri.c_str());
  if (image.pixels.empty())
    throw Error(ErrorCode::InvalidArgument, "makeTexture: image '" + image.name + "' is empty");
  const int levels = mipmaps ? 0 : 1;
  Texture texture = Texture::make2D(srgb ? TextureFormat::SRGB8_A8 : TextureFormat::RGBA8_UNorm,
                                    image.pixels.width, image.pixels.height, levels);
  texture.upload(0, image.pixels.rgba.data(), image.pixels.rgba.size());
  if (texture.levels() > 1) texture.generateMipmaps();
  return texture;
}

// ---- materials --------------------------------------------------------------------------------------------

void deriveClassicFromPbr(Material& m) {
  const Vec3f base{m.baseColorFactor.x, m.baseColorFactor.y, m.baseColorFactor.z};
  const float metal = std::clamp(m.metallicFactor, 0.0f, 1.0f);
  const float rough = std::clamp(m.roughnessFactor, 0.0f, 1.0f);
  ClassicMaterial& c = m.classic;
  c.diffuse = base * (1.0f - metal);
  c.ambient = c.diffuse;
  c.specular = Vec3f(0.04f) * (1.0f - metal) + base * metal;
  const float a = rough * rough;
  // a -> 0 is a mirror; the clamp keeps the exponent finite.
  c.shininess = a > 0.0f ? std::clamp(2.0f / (a * a) - 2.0f, 0.0f, 1024.0f) : 1024.0f;
  c.emissive = m.emissiveFactor;
  c.opacity = m.baseColorFactor.w;
  c.diffuseTexture = m.baseColorTexture;
  c.illuminationModel = 2;
}

void derivePbrFromClassic(Material& m) {
  const ClassicMaterial& c = m.classic;
  m.baseColorFactor = {c.diffuse.x, c.diffuse.y, c.diffuse.z, c.opacity};
  m.baseColorTexture = c.diffuseTexture;
  m.metallicFactor = 0.0f;
  // Inverse of shininess = 2 / a^2 - 2, a = roughness^2.
  const float a = std::sqrt(2.0f / (std::max(c.shininess, 0.0f) + 2.0f));
  m.roughnessFactor = std::clamp(std::sqrt(a), 0.0f, 1.0f);
  m.emissiveFactor = c.emissive;
  // A map_d with d = 1 is a cut-out (leaves, fences: Lost Empire's 14 materials), not a translucency.
  m.alphaMode =
      c.opacity < 1.0f ? AlphaMode::Blend : (c.opacityTexture.valid() ? AlphaMode::Mask : AlphaMode::Opaque);
  m.alphaCutoff = 0.5f;
}

// ---- cameras ----------------------------------------------------------------------------------------------

Mat4f Camera::projection(float viewportAspect) const {
  if (type == CameraType::Orthographic) {
    const float f = zfar.value_or(znear + 1.0f);
    return ortho(-xmag, xmag, -ymag, ymag, znear, f);
  }
  const float aspect = aspectRatio.value_or(viewportAspect);
  if (zfar) return perspective(yfov, aspect, znear, *zfar);
  // glTF 3.10.3 infinite projection: the limit of the -1..1 perspective matrix as zfar -> inf.
  const float half = yfov / 2.0f;
  const float f = tessera::cos(half) / tessera::sin(half);
  Mat4f m;
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = -1.0f;
  m(2, 3) = -2.0f * znear;
  m(3, 2) = -1.0f;
  return m;
}

// ---- nodes and the scene ----------------------------------------------------------------------------------

Mat4f Node::localMatrix() const {
  if (matrix) return *matrix;
  return translate(translation) * toMat4(rotation) * tessera::scale(scale);
}

int Scene::addNode(Node node, int parent) {
  checkIndex(parent, nodes.size(), "addNode parent");
  if (node.parent != -1 || !node.children.empty())
    fail(ErrorCode::InvalidArgument,
         "addNode: the new node's parent and children must be unset (add children "
         "after their parent)");
  const int index = int(nodes.size());
  node.parent = parent;
  nodes.push_back(std::move(node));
  if (parent == -1)
    roots.push_back(index);
  else
    nodes[size_t(parent)].children.push_back(index);
  return index;
}

const Material& Scene::materialOf(const Primitive& p) const {
  static const Material kDefault = [] {
    Material m;
    m.name = "default";
    deriveClassicFromPbr(m);
    return m;
  }();
  if (p.material >= 0 && size_t(p.material) < materials.size()) return materials[size_t(p.material)];
  return kDefault;
}

void validate(const Scene& scene) {
  topologicalOrder(scene);  // parents, children, cycles
  for (size_t i = 0; i < scene.roots.size(); ++i) {
    const int r = scene.roots[i];
    checkIndex(r, scene.nodes.size(), indexed("roots", i), false);
    if (scene.nodes[size_t(r)].parent != -1)
      fail(ErrorCode::InvalidArgument,
           indexed("roots", i) + " (node " + std::to_string(r) + ") has a parent");
  }
  for (size_t i = 0; i < scene.nodes.size(); ++i) {
    const Node& n = scene.nodes[i];
    checkIndex(n.mesh, scene.meshes.size(), indexed("nodes", i) + ".mesh");
    checkIndex(n.camera, scene.cameras.size(), indexed("nodes", i) + ".camera");
    checkIndex(n.light, scene.lights.size(), indexed("nodes", i) + ".light");
  }
  for (size_t m = 0; m < scene.meshes.size(); ++m)
    for (size_t p = 0; p < scene.meshes[m].primitives.size(); ++p)
      checkPrimitive(scene.meshes[m].primitives[p], scene, indexed("meshes", m) + indexed(".primitives", p));
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    const std::string w = indexed("materials", i);
    checkTextureRef(m.baseColorTexture, scene, w + ".baseColorTexture");
    checkTextureRef(m.metallicRoughnessTexture, scene, w + ".metallicRoughnessTexture");
    checkTextureRef(m.normalTexture, scene, w + ".normalTexture");
    checkTextureRef(m.occlusionTexture, scene, w + ".occlusionTexture");
    checkTextureRef(m.emissiveTexture, scene, w + ".emissiveTexture");
    checkTextureRef(m.lightMapTexture, scene, w + ".lightMapTexture");
    checkTextureRef(m.classic.diffuseTexture, scene, w + ".classic.diffuseTexture");
    checkTextureRef(m.classic.opacityTexture, scene, w + ".classic.opacityTexture");
    checkTextureRef(m.classic.bumpTexture, scene, w + ".classic.bumpTexture");
  }
  for (size_t i = 0; i < scene.textures.size(); ++i)
    checkIndex(scene.textures[i].image, scene.images.size(), indexed("textures", i) + ".image", false);
}

std::vector<Mat4f> worldMatrices(const Scene& scene) {
  std::vector<Mat4f> world(scene.nodes.size(), Mat4f::identity());
  for (int i : topologicalOrder(scene)) {
    const Node& node = scene.nodes[size_t(i)];
    world[size_t(i)] =
        node.parent == -1 ? node.localMatrix() : world[size_t(node.parent)] * node.localMatrix();
  }
  return world;
}

namespace {

// Calls fn(node, worldMatrix) for every node reachable from the active scene's roots.
template <class Fn> void forEachDrawnNode(const Scene& scene, Fn&& fn) {
  const std::vector<Mat4f> world = worldMatrices(scene);  // also proves the hierarchy is a forest
  std::vector<int> stack;
  for (size_t i = 0; i < scene.roots.size(); ++i) {
    checkIndex(scene.roots[i], scene.nodes.size(), indexed("roots", i), false);
    stack.push_back(scene.roots[i]);
  }
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const Node& node = scene.nodes[size_t(i)];
    fn(node, world[size_t(i)]);
    stack.insert(stack.end(), node.children.begin(), node.children.end());
  }
}

}  // namespace

Aabb sceneBounds(const Scene& scene) {
  Aabb bounds;
  forEachDrawnNode(scene, [&](const Node& node, const Mat4f& world) {
    if (node.mesh < 0 || size_t(node.mesh) >= scene.meshes.size()) return;
    for (const Primitive& p : scene.meshes[size_t(node.mesh)].primitives)
      bounds.extend(p.bounds.transformed(world));
  });
  return bounds;
}

size_t drawnTriangleCount(const Scene& scene) {
  size_t total = 0;
  forEachDrawnNode(scene, [&](const Node& node, const Mat4f&) {
    if (node.mesh >= 0 && size_t(node.mesh) < scene.meshes.size())
      total += scene.meshes[size_t(node.mesh)].triangleCount();
  });
  return total;
}

}  // namespace tessera::scene
