// Building the shaders' uniforms from the scene: textures (made once, with mip chains), materials and
// lights.
#pragma once

#include <map>
#include <memory>
#include <utility>
#include <vector>

#include <tessera/scene/render.hpp>
#include <tessera/scene/scene.hpp>
#include <tessera/texture/texture.hpp>

#include "scene/render/shaders.hpp"

namespace tessera::scene::render {

// Textures of a scene, made on first use: one per (texture, sRGB or linear), since glTF lets one
// image serve as colour (sRGB) and as data (linear).
class TextureCache {
 public:
  explicit TextureCache(const Scene& scene) : scene_(scene) {}
  // The slot for `ref` (an empty slot when ref is not valid or its texture has no image); a mip-mapped
  // sampler gets the anisotropy limit last set (RenderOptions::maxAnisotropy, validated by the caller).
  TextureSlot slot(const TextureRef& ref, bool srgb);
  void setMaxAnisotropy(float maxAnisotropy) { maxAnisotropy_ = maxAnisotropy; }

 private:
  const Scene& scene_;
  float maxAnisotropy_ = 1.0f;
  std::map<std::pair<int, bool>, std::unique_ptr<Texture>> textures_;
};

// The material part of `d` (factors, textures, classic fields, alpha) from `m`.
void setMaterial(DrawUniforms& d, const Material& m, TextureCache& textures, shading::ReflectionModel model);

// The frame's lights (see render.hpp): the scene's KHR lights placed by their nodes' world matrices, or
// the default key light, plus the hemisphere ambient. Counts lights that did not fit in
// stats.lightsIgnored.
void setLights(FrameUniforms& frame, const Scene& scene, const std::vector<Mat4f>& world,
               const RenderOptions& options, const ViewSetup& view, bool pbr, SceneRenderStats& stats);

}  // namespace tessera::scene::render
