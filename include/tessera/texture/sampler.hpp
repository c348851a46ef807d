// Sampler objects: how a texture is filtered and addressed (OpenGL 4.6 sections 8.14-8.17 and 8.23,
// EXT_texture_filter_anisotropic; the field names are Vulkan's VkSamplerCreateInfo).
//
// Defaults are OpenGL's: minification NEAREST_MIPMAP_LINEAR (minFilter Nearest, mipFilter Linear),
// magnification LINEAR, REPEAT on every axis, LOD range [-1000, 1000], no bias, no anisotropy,
// border (0, 0, 0, 0), comparison off with LEQUAL.
#pragma once

#include <cstdint>

#include <tessera/math/vec.hpp>
#include <tessera/pipeline/state.hpp>

namespace tessera {

enum class Filter : uint8_t { Nearest, Linear };
// None samples level 0 only (OpenGL's NEAREST / LINEAR minification filters).
enum class MipFilter : uint8_t { None, Nearest, Linear };
// OpenGL 4.6 table 8.20. MirrorClampToEdge mirrors once about 0, then clamps: [-1, 1] -> [0, 1].
enum class AddressMode : uint8_t { Repeat, MirroredRepeat, ClampToEdge, ClampToBorder, MirrorClampToEdge };

constexpr float kMaxSamplerAnisotropy = 16.0f;
constexpr float kMaxLodBias =
    16.0f;  // |lodBias| limit, and the clamp of the total bias (GL MAX_TEXTURE_LOD_BIAS)

struct Sampler {
  Filter minFilter = Filter::Nearest;
  Filter magFilter = Filter::Linear;
  MipFilter mipFilter = MipFilter::Linear;
  // 1 = isotropic. Above 1, up to floor(maxAnisotropy) probes along the major axis (sample.hpp).
  float maxAnisotropy = 1.0f;
  float lodBias = 0.0f;  // added to every LOD, implicit or explicit (as Vulkan's mipLodBias)
  float minLod = -1000.0f;
  float maxLod = 1000.0f;
  AddressMode addressU = AddressMode::Repeat;
  AddressMode addressV = AddressMode::Repeat;
  AddressMode addressW = AddressMode::Repeat;
  Vec4f borderColor{0.0f, 0.0f, 0.0f, 0.0f};  // ClampToBorder, as the sampled value (linear)
  // Depth comparison (GL COMPARE_REF_TO_TEXTURE): required by sampleCompare, which returns per tap
  // 1 when `ref compareOp texel` holds, else 0, then filters those (Linear: 2x2 PCF).
  bool compareEnable = false;
  CompareOp compareOp = CompareOp::LessOrEqual;

  // Throws tessera::Error(InvalidArgument) naming the field: an enum out of range, maxAnisotropy
  // outside [1, 16] or NaN, |lodBias| > 16, a NaN LOD bound, or minLod > maxLod. Inline: every
  // lookup calls it, and the message is built only for an invalid sampler.
  void validate() const {
    if (!isValid()) throwInvalid();
  }
  // Every test evaluated and combined with `&` rather than `&&`: one branch per lookup, not one per field.
  bool isValid() const {
    auto address = [](AddressMode m) { return unsigned(m) <= unsigned(AddressMode::MirrorClampToEdge); };
    const bool enums = (unsigned(minFilter) <= unsigned(Filter::Linear)) &
                       (unsigned(magFilter) <= unsigned(Filter::Linear)) &
                       (unsigned(mipFilter) <= unsigned(MipFilter::Linear)) & address(addressU) &
                       address(addressV) & address(addressW) &
                       (unsigned(compareOp) <= unsigned(CompareOp::Always));
    const bool numbers = (maxAnisotropy >= 1.0f) & (maxAnisotropy <= kMaxSamplerAnisotropy) &
                         (lodBias >= -kMaxLodBias) & (lodBias <= kMaxLodBias) & (minLod <= maxLod);
    return enums & numbers;  // minLod <= maxLod is false when either is NaN
  }
  // The error for the first invalid field.
  [[noreturn]] void throwInvalid() const;

  // Common setups.
  static Sampler nearest(AddressMode mode = AddressMode::Repeat);   // no mipmaps, NEAREST
  static Sampler bilinear(AddressMode mode = AddressMode::Repeat);  // no mipmaps, LINEAR
  static Sampler trilinear(AddressMode mode = AddressMode::Repeat, float maxAnisotropy = 1.0f);
};

}  // namespace tessera
