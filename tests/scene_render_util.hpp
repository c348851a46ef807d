// Scenes built in code for the scene-renderer tests: quads and cubes as scene::Primitive, nodes that
// place them, pixel readers.
#pragma once

#include <cstdint>
#include <vector>

#include <tessera/pipeline/renderer.hpp>
#include <tessera/pipeline/resources.hpp>
#include <tessera/scene/render.hpp>
#include <tessera/scene/scene.hpp>

namespace tessera::test {

// A quad in the z = 0 plane from (-hx, -hy) to (hx, hy), normal +Z, counter-clockwise seen from +Z,
// uv (0, 0) at the top-left corner. `colors` (4 values, corners in the order (-,-) (+,-) (+,+) (-,+))
// become COLOR_0 when given.
inline scene::Primitive makeQuad(float hx, float hy, int material, const std::vector<Vec4f>& colors = {}) {
  scene::Primitive p;
  p.positions = {{-hx, -hy, 0.0f}, {hx, -hy, 0.0f}, {hx, hy, 0.0f}, {-hx, hy, 0.0f}};
  p.normals.assign(4, Vec3f{0.0f, 0.0f, 1.0f});
  p.texcoords[0] = {{0.0f, 1.0f}, {1.0f, 1.0f}, {1.0f, 0.0f}, {0.0f, 0.0f}};
  p.colors = colors;
  p.indices = {0, 1, 2, 0, 2, 3};
  p.material = material;
  p.computeBounds();
  return p;
}

// An axis-aligned cube of half-size h around the origin, 24 vertices with face normals.
inline scene::Primitive makeCube(float h, int material) {
  scene::Primitive p;
  const Vec3f axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int a = 0; a < 3; ++a) {
    for (float s : {1.0f, -1.0f}) {
      const Vec3f n = axes[a] * s, u = axes[(a + 1) % 3] * s, v = axes[(a + 2) % 3];
      const uint32_t base = uint32_t(p.positions.size());
      for (const auto& [du, dv] : {std::pair{-1.0f, -1.0f}, {1.0f, -1.0f}, {1.0f, 1.0f}, {-1.0f, 1.0f}}) {
        p.positions.push_back((n + u * du + v * dv) * h);
        p.normals.push_back(n);
      }
      // cross(u, v) = n for both signs (u flips with s), so (-,-) (+,-) (+,+) is counter-clockwise from
      // outside.
      p.indices.insert(p.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  }
  p.material = material;
  p.computeBounds();
  return p;
}

inline int addMesh(scene::Scene& s, scene::Primitive p) {
  scene::Mesh m;
  m.primitives.push_back(std::move(p));
  s.meshes.push_back(std::move(m));
  return int(s.meshes.size()) - 1;
}

inline int addMeshNode(scene::Scene& s, int mesh, Vec3f translation, int parent = -1) {
  scene::Node n;
  n.mesh = mesh;
  n.translation = translation;
  return s.addNode(n, parent);
}

// A material lit by nothing: classic emissive colour only (for exact colours in the classic modes).
inline scene::Material emissiveMaterial(Vec3f emissive, float opacity = 1.0f) {
  scene::Material m;
  m.classic.ambient = m.classic.diffuse = m.classic.specular = {0.0f, 0.0f, 0.0f};
  m.classic.emissive = emissive;
  m.classic.opacity = opacity;
  m.alphaMode = opacity < 1.0f ? scene::AlphaMode::Blend : scene::AlphaMode::Opaque;
  return m;
}

// An orthographic look-at camera from +Z (or -Z) at distance 10, half-height `half`.
inline scene::LookAtCamera orthoFront(float half, float z = 10.0f) {
  scene::LookAtCamera c;
  c.eye = {0.0f, 0.0f, z};
  c.target = {0.0f, 0.0f, 0.0f};
  c.orthographic = true;
  c.orthoHalfHeight = half;
  c.znear = 1.0f;
  c.zfar = 20.0f;
  return c;
}

struct Frame {
  ColorTarget color;
  DepthStencilTarget depth;
  scene::SceneRenderStats stats;
  Frame(int w, int h) : color(w, h, ColorFormat::RGBA8_UNorm), depth(w, h, DepthFormat::D32_Float) {}
  const uint8_t* at(int x, int y) const { return reinterpret_cast<const uint8_t*>(color.pixel(x, y)); }
};

inline Frame renderFrame(const scene::Scene& s, const scene::RenderOptions& o, int w, int h,
                         int threads = 1) {
  Frame f(w, h);
  Renderer renderer(threads);
  f.stats = scene::renderScene(s, o, f.color, f.depth, renderer);
  return f;
}

}  // namespace tessera::test
