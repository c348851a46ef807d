#include <string>

#include <tessera/core/error.hpp>
#include <tessera/texture/sampler.hpp>

namespace tessera {

namespace {
[[noreturn]] void invalid(const std::string& message) {
  throw Error(ErrorCode::InvalidArgument, "Sampler: " + message);
}
void checkAddress(const char* field, AddressMode mode) {
  if (unsigned(mode) > unsigned(AddressMode::MirrorClampToEdge)) {
    invalid(std::string(field) + " " + std::to_string(int(mode)) + " is not an AddressMode");
  }
}
}  // namespace

void Sampler::throwInvalid() const {
  if (unsigned(minFilter) > unsigned(Filter::Linear))
    invalid("minFilter " + std::to_string(int(minFilter)) + " is not a Filter");
  if (unsigned(magFilter) > unsigned(Filter::Linear))
    invalid("magFilter " + std::to_string(int(magFilter)) + " is not a Filter");
  if (unsigned(mipFilter) > unsigned(MipFilter::Linear)) {
    invalid("mipFilter " + std::to_string(int(mipFilter)) + " is not a MipFilter");
  }
  checkAddress("addressU", addressU);
  checkAddress("addressV", addressV);
  checkAddress("addressW", addressW);
  if (unsigned(compareOp) > unsigned(CompareOp::Always)) {
    invalid("compareOp " + std::to_string(int(compareOp)) + " is not a CompareOp");
  }
  if (!(maxAnisotropy >= 1.0f && maxAnisotropy <= kMaxSamplerAnisotropy)) {
    invalid("maxAnisotropy " + std::to_string(maxAnisotropy) + " must be in [1, 16]");
  }
  if (!(lodBias >= -kMaxLodBias && lodBias <= kMaxLodBias)) {
    invalid("lodBias " + std::to_string(lodBias) + " must be in [-16, 16]");
  }
  if (minLod != minLod) invalid("minLod is NaN");
  if (maxLod != maxLod) invalid("maxLod is NaN");
  if (minLod > maxLod) invalid("minLod " + std::to_string(minLod) + " > maxLod " + std::to_string(maxLod));
  invalid("no field is invalid (isValid and throwInvalid disagree)");
}

Sampler Sampler::nearest(AddressMode mode) {
  Sampler s;
  s.minFilter = s.magFilter = Filter::Nearest;
  s.mipFilter = MipFilter::None;
  s.addressU = s.addressV = s.addressW = mode;
  return s;
}

Sampler Sampler::bilinear(AddressMode mode) {
  Sampler s;
  s.minFilter = s.magFilter = Filter::Linear;
  s.mipFilter = MipFilter::None;
  s.addressU = s.addressV = s.addressW = mode;
  return s;
}

Sampler Sampler::trilinear(AddressMode mode, float maxAnisotropy) {
  Sampler s;
  s.minFilter = s.magFilter = Filter::Linear;
  s.mipFilter = MipFilter::Linear;
  s.addressU = s.addressV = s.addressW = mode;
  s.maxAnisotropy = maxAnisotropy;
  return s;
}

}  // namespace tessera
