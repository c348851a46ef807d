#include "scene/render/frame_setup.hpp"

namespace tessera::scene::render {

TextureSlot TextureCache::slot(const TextureRef& ref, bool srgb) {
  TextureSlot s;
  if (!ref.valid()) return s;
  const SceneTexture& st = scene_.textures[size_t(ref.texture)];
  if (st.image < 0) return s;
  std::unique_ptr<Texture>& tex = textures_[{ref.texture, srgb}];
  if (!tex) tex = std::make_unique<Texture>(makeTexture(scene_.images[size_t(st.image)], srgb));
  Sampler sampler = st.sampler.toSampler();
  if (sampler.mipFilter != MipFilter::None) sampler.maxAnisotropy = maxAnisotropy_;
  s.texture.emplace(*tex, sampler);
  s.texCoord = ref.texCoord;
  if (ref.transform) {
    s.transformed = true;
    s.transform = ref.transform->matrix();
  }
  return s;
}

void setMaterial(DrawUniforms& d, const Material& m, TextureCache& textures, shading::ReflectionModel model) {
  d.baseColorFactor = m.baseColorFactor;
  d.metallic = m.metallicFactor;
  d.roughness = m.roughnessFactor;
  d.normalScale = m.normalScale;
  d.occlusionStrength = m.occlusionStrength;
  d.emissiveFactor = m.emissiveFactor;
  d.baseColor = textures.slot(m.baseColorTexture, true);
  d.metallicRoughness = textures.slot(m.metallicRoughnessTexture, false);
  d.normal = textures.slot(m.normalTexture, false);
  d.occlusion = textures.slot(m.occlusionTexture, false);
  d.emissive = textures.slot(m.emissiveTexture, true);
  d.lightMap = textures.slot(m.lightMapTexture, false);
  d.lightMapFactor = m.lightMapFactor;
  d.doubleSided = m.doubleSided;
  d.alphaCutoff = m.alphaCutoff;
  d.blend = m.alphaMode == AlphaMode::Blend;

  const ClassicMaterial& c = m.classic;
  d.classic.ambient = c.ambient;
  d.classic.diffuse = c.diffuse;
  d.classic.specular = c.specular;
  d.classic.emissive = c.emissive;
  d.classic.shininess = c.shininess;
  d.classic.alpha = c.opacity;
  // MTL illum 0 and 1 have no specular term.
  d.classic.model = c.illuminationModel < 2 ? shading::ReflectionModel::Lambert : model;
  d.diffuse = textures.slot(c.diffuseTexture, true);
  d.opacity = textures.slot(c.opacityTexture, false);
}

}  // namespace tessera::scene::render
