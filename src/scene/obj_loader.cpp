// Wavefront OBJ + MTL into a Scene, through tinyobjloader (docs/adr/0007) after the strict scan of
// obj_scan.hpp. One root node and mesh per OBJ object/group, one primitive per material used in it
// (triangles fanned from each polygon: (0, i, i + 1)), plus line and point primitives for l and p.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <tuple>

#include <tiny_obj_loader.h>

#include <tessera/core/error.hpp>
#include <tessera/scene/load.hpp>

#include "scene/load_util.hpp"
#include "scene/obj_scan.hpp"

namespace tessera::scene {
namespace {

using detail::fail;

std::string readText(const std::string& path, const std::string& what) {
  const std::vector<uint8_t> bytes = detail::readFileBytes(path, kMaxSceneFileBytes, what);
  return std::string(bytes.begin(), bytes.end());
}

// Hands tinyobjloader the .mtl files, resolved (separators, letter case) against the OBJ's folder and
// scanned first; a missing one is an error here (tinyobjloader only warns).
class MtlReader : public tinyobj::MaterialReader {
 public:
  MtlReader(std::string objFile, std::string dir) : objFile_(std::move(objFile)), dir_(std::move(dir)) {}
  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* matMap, std::string* warn, std::string* err) override {
    const std::string path = detail::resolveRelativePath(dir_, name);
    const std::string text = readText(path, objFile_ + ": mtllib");
    detail::scanMtl(path, text);
    std::istringstream stream(text);
    tinyobj::LoadMtl(matMap, materials, &stream, warn, err);
    mtlFiles.push_back(path);
    return true;
  }
  std::vector<std::string> mtlFiles;

 private:
  std::string objFile_, dir_;
};

std::string tidy(std::string message) {
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  return message;
}

class ObjConverter {
 public:
  ObjConverter(const std::string& file, const tinyobj::attrib_t& attrib,
               const std::vector<tinyobj::shape_t>& shapes, const std::vector<tinyobj::material_t>& materials,
               const std::string& mtlFile, bool hasColors)
      : file_(file),
        mtlFile_(mtlFile),
        dir_(detail::directoryOf(file)),
        attrib_(attrib),
        shapes_(shapes),
        materials_(materials),
        hasColors_(hasColors) {}

  Scene convert() {
    scene_.sourcePath = file_;
    convertMaterials();
    smoothNormals();
    for (size_t s = 0; s < shapes_.size(); ++s) convertShape(shapes_[s]);
    return std::move(scene_);
  }

 private:
  size_t positionCount() const { return attrib_.vertices.size() / 3; }

  int texture(const std::string& name, const tinyobj::texture_option_t& options, const std::string& field) {
    const std::string path = detail::resolveRelativePath(detail::directoryOf(mtlFile_), name);
    const int image = images_.imageFor(scene_, path, mtlFile_ + ": " + field);
    const bool clamp = options.clamp;
    const auto key = std::make_pair(image, clamp);
    if (const auto it = textureOf_.find(key); it != textureOf_.end()) return it->second;
    SceneTexture t;
    t.name = scene_.images[size_t(image)].name;
    t.image = image;
    if (clamp) t.sampler.wrapS = t.sampler.wrapT = AddressMode::ClampToEdge;
    const int index = int(scene_.textures.size());
    scene_.textures.push_back(t);
    textureOf_.emplace(key, index);
    return index;
  }

  TextureRef ref(const std::string& name, const tinyobj::texture_option_t& options,
                 const std::string& field) {
    TextureRef r;
    if (!name.empty()) r.texture = texture(name, options, field);
    return r;
  }

  void convertMaterials() {
    for (const tinyobj::material_t& src : materials_) {
      Material m;
      m.name = src.name;
      ClassicMaterial& c = m.classic;
      c.ambient = {src.ambient[0], src.ambient[1], src.ambient[2]};
      c.diffuse = {src.diffuse[0], src.diffuse[1], src.diffuse[2]};
      c.specular = {src.specular[0], src.specular[1], src.specular[2]};
      c.emissive = {src.emission[0], src.emission[1], src.emission[2]};
      c.shininess = std::clamp(src.shininess, 0.0f, 1024.0f);
      c.opacity =
          std::clamp(src.dissolve, 0.0f, 1.0f);  // tinyobjloader applies Tr as 1 - Tr when d is absent
      c.illuminationModel = src.illum;
      const std::string field = "newmtl " + src.name;
      c.diffuseTexture = ref(src.diffuse_texname, src.diffuse_texopt, field + " map_Kd");
      c.opacityTexture = ref(src.alpha_texname, src.alpha_texopt, field + " map_d");
      c.bumpTexture = ref(src.bump_texname, src.bump_texopt, field + " map_bump");
      c.bumpMultiplier = src.bump_texopt.bump_multiplier;
      m.normalTexture = ref(src.normal_texname, src.normal_texopt, field + " norm");
      derivePbrFromClassic(m);
      m.emissiveTexture = ref(src.emissive_texname, src.emissive_texopt, field + " map_Ke");
      scene_.materials.push_back(std::move(m));
    }
  }

  // The default material of faces without a (defined) material: MTL's defaults, made once.
  int defaultMaterial() {
    if (defaultMaterial_ < 0) {
      Material m;
      m.name = "default";
      m.classic.specular = {0.0f, 0.0f, 0.0f};
      derivePbrFromClassic(m);
      defaultMaterial_ = int(scene_.materials.size());
      scene_.materials.push_back(std::move(m));
    }
    return defaultMaterial_;
  }

  // Area-weighted normals per OBJ position (not per output vertex, so UV seams do not crease them),
  // for the corners that have no vn.
  void smoothNormals() {
    smooth_.assign(positionCount(), Vec3f(0.0f));
    const auto pos = [&](int i) {
      return Vec3f(attrib_.vertices[size_t(3 * i)], attrib_.vertices[size_t(3 * i + 1)],
                   attrib_.vertices[size_t(3 * i + 2)]);
    };
    for (const tinyobj::shape_t& shape : shapes_) {
      size_t offset = 0;
      for (unsigned char corners : shape.mesh.num_face_vertices) {
        const tinyobj::index_t* f = shape.mesh.indices.data() + offset;
        for (size_t k = 1; k + 1 < corners; ++k) {
          const Vec3f a = pos(f[0].vertex_index), b = pos(f[k].vertex_index), c = pos(f[k + 1].vertex_index);
          const Vec3f n = cross(b - a, c - a);
          smooth_[size_t(f[0].vertex_index)] += n;
          smooth_[size_t(f[k].vertex_index)] += n;
          smooth_[size_t(f[k + 1].vertex_index)] += n;
        }
        offset += corners;
      }
    }
    for (Vec3f& n : smooth_) {
      const float len = std::sqrt(dot(n, n));
      n = (len > 0.0f && std::isfinite(len)) ? n * (1.0f / len) : Vec3f(0.0f, 0.0f, 1.0f);
    }
  }

  // Builds primitives with deduplicated (v, vt, vn) corners.
  struct Builder {
    Primitive p;
    std::map<std::tuple<int, int, int>, uint32_t> corner;
    bool anyTexcoord = false;
  };

  uint32_t vertex(Builder& b, const tinyobj::index_t& i) {
    const auto key = std::make_tuple(i.vertex_index, i.texcoord_index, i.normal_index);
    if (const auto it = b.corner.find(key); it != b.corner.end()) return it->second;
    const uint32_t index = uint32_t(b.p.positions.size());
    const size_t v = size_t(i.vertex_index);
    b.p.positions.push_back(
        {attrib_.vertices[3 * v], attrib_.vertices[3 * v + 1], attrib_.vertices[3 * v + 2]});
    if (i.normal_index >= 0) {
      const size_t n = size_t(i.normal_index);
      b.p.normals.push_back({attrib_.normals[3 * n], attrib_.normals[3 * n + 1], attrib_.normals[3 * n + 2]});
    } else {
      b.p.normals.push_back(smooth_[v]);
    }
    Vec2f uv{0.0f, 0.0f};
    if (i.texcoord_index >= 0) {
      const size_t t = size_t(i.texcoord_index);
      uv = {attrib_.texcoords[2 * t], 1.0f - attrib_.texcoords[2 * t + 1]};  // v up -> t down (scene.hpp)
      b.anyTexcoord = true;
    }
    b.p.texcoords[0].push_back(uv);
    if (hasColors_ && attrib_.colors.size() == attrib_.vertices.size())
      b.p.colors.push_back(
          {attrib_.colors[3 * v], attrib_.colors[3 * v + 1], attrib_.colors[3 * v + 2], 1.0f});
    b.corner.emplace(key, index);
    return index;
  }

  void checkCorner(const tinyobj::index_t& i) const {
    // The scan proved the references in range; tinyobjloader's output is checked again before use.
    if (i.vertex_index < 0 || size_t(i.vertex_index) >= positionCount() ||
        (i.normal_index >= 0 && size_t(i.normal_index) >= attrib_.normals.size() / 3) ||
        (i.texcoord_index >= 0 && size_t(i.texcoord_index) >= attrib_.texcoords.size() / 2) ||
        i.normal_index < -1 || i.texcoord_index < -1)
      fail(ErrorCode::Format, file_,
           "vertex reference (" + std::to_string(i.vertex_index) + ", " + std::to_string(i.texcoord_index) +
               ", " + std::to_string(i.normal_index) + ") out of range after parsing");
  }

  int materialIndex(int id) {
    if (id >= 0 && size_t(id) < materials_.size()) return id;
    return defaultMaterial();
  }

  void finish(Builder& b, Mesh& mesh) {
    if (b.p.positions.empty()) return;
    if (!b.anyTexcoord) b.p.texcoords[0].clear();
    b.p.computeBounds();
    mesh.primitives.push_back(std::move(b.p));
  }

  void convertShape(const tinyobj::shape_t& shape) {
    Mesh mesh;
    mesh.name = shape.name;
    std::map<int, Builder> byMaterial;  // material index -> triangles
    size_t offset = 0;
    for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const size_t corners = shape.mesh.num_face_vertices[f];
      if (offset + corners > shape.mesh.indices.size())
        fail(ErrorCode::Format, file_, "face list inconsistent after parsing");
      const tinyobj::index_t* c = shape.mesh.indices.data() + offset;
      for (size_t k = 0; k < corners; ++k) checkCorner(c[k]);
      const int id = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
      Builder& b = byMaterial[materialIndex(id)];
      b.p.material = materialIndex(id);
      for (size_t k = 1; k + 1 < corners; ++k) {  // the fan (0, k, k + 1)
        const uint32_t i0 = vertex(b, c[0]), i1 = vertex(b, c[k]), i2 = vertex(b, c[k + 1]);
        b.p.indices.insert(b.p.indices.end(), {i0, i1, i2});
      }
      offset += corners;
    }
    for (auto& [material, builder] : byMaterial) finish(builder, mesh);

    // Polylines become line lists; points a point list.
    Builder lines, points;
    lines.p.topology = Topology::Lines;
    points.p.topology = Topology::Points;
    lines.p.material = points.p.material = defaultMaterial_ >= 0 ? defaultMaterial_ : -1;
    size_t lo = 0;
    for (int n : shape.lines.num_line_vertices) {
      if (n < 0 || lo + size_t(n) > shape.lines.indices.size())
        fail(ErrorCode::Format, file_, "line list inconsistent after parsing");
      for (int k = 0; k + 1 < n; ++k) {
        checkCorner(shape.lines.indices[lo + size_t(k)]);
        checkCorner(shape.lines.indices[lo + size_t(k) + 1]);
        lines.p.indices.push_back(vertex(lines, shape.lines.indices[lo + size_t(k)]));
        lines.p.indices.push_back(vertex(lines, shape.lines.indices[lo + size_t(k) + 1]));
      }
      lo += size_t(n);
    }
    for (const tinyobj::index_t& i : shape.points.indices) {
      checkCorner(i);
      points.p.indices.push_back(vertex(points, i));
    }
    if (lines.p.material < 0 && !lines.p.positions.empty()) lines.p.material = defaultMaterial();
    if (points.p.material < 0 && !points.p.positions.empty()) points.p.material = defaultMaterial();
    finish(lines, mesh);
    finish(points, mesh);
    if (mesh.primitives.empty()) return;

    Node node;
    node.name = shape.name;
    node.mesh = int(scene_.meshes.size());
    scene_.meshes.push_back(std::move(mesh));
    scene_.addNode(std::move(node));
  }

  std::string file_, mtlFile_, dir_;
  const tinyobj::attrib_t& attrib_;
  const std::vector<tinyobj::shape_t>& shapes_;
  const std::vector<tinyobj::material_t>& materials_;
  bool hasColors_;
  Scene scene_;
  detail::ImageCache images_;
  std::map<std::pair<int, bool>, int> textureOf_;
  std::vector<Vec3f> smooth_;
  int defaultMaterial_ = -1;
};

}  // namespace

Scene loadObj(const std::string& path) {
  const std::string text = readText(path, "");
  const detail::ObjScan scan = detail::scanObj(path, text);
  if (scan.positions > size_t(kMaxSceneElements) || scan.faceCorners > size_t(kMaxSceneElements))
    throw Error(ErrorCode::LimitExceeded, path + ": " + std::to_string(scan.positions) + " vertices and " +
                                              std::to_string(scan.faceCorners) +
                                              " face corners exceed the limit of " +
                                              std::to_string(kMaxSceneElements));
  // A missing .mtl is an error (tinyobjloader would only warn): resolved here so the message names it.
  for (const std::string& name : scan.mtllibs) {
    const std::string resolved = detail::resolveRelativePath(detail::directoryOf(path), name);
    (void)detail::readFileBytes(resolved, kMaxSceneFileBytes, path + ": mtllib");
  }

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  MtlReader reader(path, detail::directoryOf(path));
  std::istringstream stream(text);
  const bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &stream, &reader,
                                   /*triangulate=*/false, /*default_vcols_fallback=*/false);
  if (!ok) fail(ErrorCode::Format, path, "OBJ: " + tidy(err.empty() ? "parse failed" : err));
  if (attrib.vertices.size() / 3 != scan.positions)
    fail(ErrorCode::Format, path,
         "OBJ: " + std::to_string(attrib.vertices.size() / 3) + " vertices parsed, " +
             std::to_string(scan.positions) + " v lines");

  const std::string mtlFile = reader.mtlFiles.empty() ? path : reader.mtlFiles.front();
  Scene scene = ObjConverter(path, attrib, shapes, materials, mtlFile, scan.vertexColors).convert();
  std::istringstream warnings(warn);
  for (std::string line; std::getline(warnings, line);)
    if (!line.empty()) scene.warnings.push_back(line);
  validate(scene);
  return scene;
}

}  // namespace tessera::scene
