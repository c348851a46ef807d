// `tessera info SCENE`: loads a glTF, OBJ or PLY file (tessera/scene/load.hpp) and prints what it
// holds: the node tree, meshes with primitive and triangle counts, materials, textures with their
// image sizes, cameras, lights, the world-space bounds and what the loader ignored. Exit codes: 0
// loaded, 2 the file could not be loaded (the message, naming the file, goes to stderr via main()).
#include <cstdio>
#include <memory>
#include <string>

#include <tessera/scene/load.hpp>

#include "tools/tessera/commands.hpp"

namespace tessera::cli {
namespace {

using namespace tessera::scene;

std::string label(const std::string& name) { return name.empty() ? "(unnamed)" : "'" + name + "'"; }

void printNode(const Scene& s, int index, int depth) {
  const Node& n = s.nodes[size_t(index)];
  std::printf("  %*s[%d] %s", 2 * depth, "", index, label(n.name).c_str());
  if (n.mesh >= 0) std::printf("  mesh %d", n.mesh);
  if (n.camera >= 0) std::printf("  camera %d", n.camera);
  if (n.light >= 0) std::printf("  light %d", n.light);
  if (n.matrix) std::printf("  (matrix)");
  std::printf("\n");
  for (int child : n.children) printNode(s, child, depth + 1);
}

std::string number(float v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", double(v));
  return text;
}

std::string textureText(const TextureRef& ref) {
  if (!ref.valid()) return "";
  std::string t = "texture " + std::to_string(ref.texture);
  if (ref.texCoord) t += " (TEXCOORD_" + std::to_string(ref.texCoord) + ")";
  if (ref.transform) t += " (transformed)";
  return t;
}

int runInfo(const std::string& path) {
  const Scene s = loadScene(path);
  std::printf("scene: %s%s\n", path.c_str(),
              s.activeScene >= 0
                  ? (" (scene " + std::to_string(s.activeScene) + " of " + std::to_string(s.scenes.size()) +
                     (s.name.empty() ? "" : ", " + label(s.name)) + ")")
                        .c_str()
                  : "");

  std::printf("nodes: %zu (%zu roots)\n", s.nodes.size(), s.roots.size());
  for (int root : s.roots) printNode(s, root, 0);

  size_t triangles = 0, primitives = 0;
  for (const Mesh& m : s.meshes) {
    triangles += m.triangleCount();
    primitives += m.primitives.size();
  }
  std::printf("meshes: %zu (%zu primitives, %zu triangles stored, %zu drawn)\n", s.meshes.size(), primitives,
              triangles, drawnTriangleCount(s));
  for (size_t i = 0; i < s.meshes.size(); ++i) {
    const Mesh& m = s.meshes[i];
    std::printf("  [%zu] %s: %zu primitives, %zu triangles\n", i, label(m.name).c_str(), m.primitives.size(),
                m.triangleCount());
    for (const Primitive& p : m.primitives) {
      std::printf("      %s: %zu vertices, %s, %zu %s, material %d", toString(p.topology), p.vertexCount(),
                  p.indices.empty() ? "not indexed" : (std::to_string(p.indices.size()) + " indices").c_str(),
                  p.primitiveCount(), p.triangleCount() ? "triangles" : "primitives", p.material);
      std::printf("%s%s%s%s%s\n", p.normals.empty() ? "" : ", normals",
                  p.tangents.empty() ? "" : ", tangents", p.texcoords[0].empty() ? "" : ", uv0",
                  p.texcoords[1].empty() ? "" : ", uv1", p.colors.empty() ? "" : ", colors");
    }
  }

  std::printf("materials: %zu\n", s.materials.size());
  for (size_t i = 0; i < s.materials.size(); ++i) {
    const Material& m = s.materials[i];
    std::printf("  [%zu] %s: base (%.3g %.3g %.3g %.3g) %s, metallic %.3g, roughness %.3g, %s%s", i,
                label(m.name).c_str(), m.baseColorFactor.x, m.baseColorFactor.y, m.baseColorFactor.z,
                m.baseColorFactor.w, textureText(m.baseColorTexture).c_str(), m.metallicFactor,
                m.roughnessFactor, toString(m.alphaMode), m.doubleSided ? ", double-sided" : "");
    if (m.normalTexture.valid()) std::printf(", normal map %s", textureText(m.normalTexture).c_str());
    if (m.lightMapTexture.valid()) std::printf(", light map %s", textureText(m.lightMapTexture).c_str());
    std::printf("\n");
  }

  std::printf("textures: %zu (%zu images)\n", s.textures.size(), s.images.size());
  for (size_t i = 0; i < s.textures.size(); ++i) {
    const SceneTexture& t = s.textures[i];
    const SceneImage& img = s.images[size_t(t.image)];
    std::printf(
        "  [%zu] image %d %s: %dx%d%s%s\n", i, t.image, label(img.name.empty() ? img.uri : img.name).c_str(),
        img.pixels.width, img.pixels.height, img.uri.empty() ? " (embedded)" : "",
        t.sampler.wrapS == AddressMode::Repeat && t.sampler.wrapT == AddressMode::Repeat ? ""
                                                                                         : " (not repeat)");
  }

  std::printf("cameras: %zu\n", s.cameras.size());
  for (size_t i = 0; i < s.cameras.size(); ++i) {
    const Camera& c = s.cameras[i];
    if (c.type == CameraType::Perspective)
      std::printf("  [%zu] %s: perspective, yfov %.4g rad, aspect %s, znear %.4g, zfar %s\n", i,
                  label(c.name).c_str(), c.yfov, c.aspectRatio ? number(*c.aspectRatio).c_str() : "viewport",
                  c.znear, c.zfar ? number(*c.zfar).c_str() : "infinite");
    else
      std::printf("  [%zu] %s: orthographic, xmag %.4g, ymag %.4g, znear %.4g, zfar %.4g\n", i,
                  label(c.name).c_str(), c.xmag, c.ymag, c.znear, *c.zfar);
  }

  std::printf("lights: %zu\n", s.lights.size());
  for (size_t i = 0; i < s.lights.size(); ++i) {
    const Light& l = s.lights[i];
    std::printf("  [%zu] %s: %s, colour (%.3g %.3g %.3g), intensity %.4g\n", i, label(l.name).c_str(),
                toString(l.type), l.color.x, l.color.y, l.color.z, l.intensity);
  }

  const Aabb b = sceneBounds(s);
  if (b.empty())
    std::printf("bounds: empty\n");
  else
    std::printf("bounds: (%.6g, %.6g, %.6g) to (%.6g, %.6g, %.6g)\n", b.min.x, b.min.y, b.min.z, b.max.x,
                b.max.y, b.max.z);
  for (const std::string& w : s.warnings) std::printf("note: %s\n", w.c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace

void addInfoCommand(CLI::App& app, int& exitCode) {
  auto path = std::make_shared<std::string>();
  CLI::App* info =
      app.add_subcommand("info", "Load a scene (.gltf, .glb, .obj, .ply) and describe its contents");
  info->add_option("scene", *path, "Scene file")->required();
  info->callback([path, &exitCode] { exitCode = runInfo(*path); });
}

}  // namespace tessera::cli
