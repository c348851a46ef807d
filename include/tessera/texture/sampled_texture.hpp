// A texture and a sampler checked together once: the combined image sampler of Vulkan's descriptors, or an
// OpenGL texture unit at draw time. A shader that samples the same pair at every invocation holds one and
// passes it to sample / sampleGrad / sampleLevel / sampleCompare* (sample.hpp) instead of the two objects:
// the sampler's fields are then validated, and what the lookup's path depends on (the texture's type and
// format, the filters and address modes) decided, when it is made, not at every lookup of every lane
// group. The lookups give the same bits either way: both forms decide with planLookup and share the rest.
//
// It copies the sampler, so later changes to the caller's Sampler do not affect it, and refers to the
// texture, which must outlive it (its texels may still be uploaded in between; its type, format and
// levels cannot change).
#pragma once

#include <tessera/texture/sampler.hpp>
#include <tessera/texture/texture.hpp>

namespace tessera {

namespace detail::tex {

// The coordinates a texture type takes: 1 (1D), 2 (2D) or 3 (3D, 2D arrays: s, t, layer; cube maps: a
// direction).
inline int coordinateCount(TextureType type) {
  return type == TextureType::Tex1D ? 1 : (type == TextureType::Tex2D ? 2 : 3);
}

// What a lookup decides from the texture and the sampler alone, before it looks at a coordinate.
struct LookupPlan {
  int coordDims = 2;  // coordinateCount of the texture's type
  // RGBA8_UNorm and BC1/BC2/BC3_UNorm lookups of 1D, 2D and 2D-array textures with no ClampToBorder
  // axis are filtered on packed texel words in 8.8 fixed point (sample.hpp, docs/adr/0012), unless they
  // compare depth.
  bool rgba8Words = false;
  // RGBA8_UNorm with mipFilter Linear and more than one level: the path for vectors whose lanes all
  // blend the same two levels may apply (filterRgba8WordsInLevelPair).
  bool levelPair = false;
};

inline LookupPlan planLookup(const Texture& tex, const Sampler& smp) {
  LookupPlan plan;
  const TextureType type = tex.type();
  plan.coordDims = coordinateCount(type);
  const TextureFormat f = tex.format();
  const bool words = f == TextureFormat::RGBA8_UNorm || f == TextureFormat::BC1_UNorm ||
                     f == TextureFormat::BC2_UNorm || f == TextureFormat::BC3_UNorm;
  const bool filterDims =
      type == TextureType::Tex1D || type == TextureType::Tex2D || type == TextureType::Tex2DArray;
  plan.rgba8Words = words && filterDims && smp.addressU != AddressMode::ClampToBorder &&
                    (type == TextureType::Tex1D || smp.addressV != AddressMode::ClampToBorder);
  plan.levelPair = f == TextureFormat::RGBA8_UNorm && smp.mipFilter == MipFilter::Linear && tex.levels() > 1;
  return plan;
}

}  // namespace detail::tex

class SampledTexture {
 public:
  // Throws tessera::Error(InvalidArgument) naming the field, as Sampler::validate does.
  SampledTexture(const Texture& texture, const Sampler& sampler)
      : texture_(&texture), sampler_(sampler), plan_(detail::tex::planLookup(texture, sampler)) {
    sampler_.validate();
  }

  const Texture& texture() const { return *texture_; }
  const Sampler& sampler() const { return sampler_; }
  const detail::tex::LookupPlan& plan() const { return plan_; }

 private:
  const Texture* texture_;
  Sampler sampler_;
  detail::tex::LookupPlan plan_;
};

}  // namespace tessera
