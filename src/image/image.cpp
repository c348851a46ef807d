#include <string>

#include <tessera/core/error.hpp>
#include <tessera/image/image.hpp>

namespace tessera {
namespace {

void checkSize(int width, int height, const char* what) {
  if (width < 0 || height < 0) {
    throw Error(ErrorCode::InvalidArgument, std::string(what) + ": negative size " + std::to_string(width) +
                                                "x" + std::to_string(height));
  }
  if (width > kMaxImageSide || height > kMaxImageSide || int64_t{width} * height > kMaxImagePixels) {
    throw Error(ErrorCode::LimitExceeded, std::string(what) + ": size " + std::to_string(width) + "x" +
                                              std::to_string(height) + " is above the limit of " +
                                              std::to_string(kMaxImageSide) + " pixels per side and " +
                                              std::to_string(kMaxImagePixels) + " pixels");
  }
}

}  // namespace

Image8::Image8(int width_, int height_) {
  checkSize(width_, height_, "Image8");
  width = width_;
  height = height_;
  rgba.assign(static_cast<size_t>(pixelCount()) * 4, 0);
}

uint8_t* Image8::at(int x, int y) { return const_cast<uint8_t*>(static_cast<const Image8&>(*this).at(x, y)); }

const uint8_t* Image8::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) {
    throw Error(ErrorCode::OutOfRange, "Image8::at(" + std::to_string(x) + ", " + std::to_string(y) +
                                           ") outside a " + std::to_string(width) + "x" +
                                           std::to_string(height) + " image");
  }
  return rgba.data() + (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 4;
}

void Image8::fill(uint8_t r, uint8_t g, uint8_t b, uint8_t a) {
  for (size_t i = 0; i + 3 < rgba.size(); i += 4) {
    rgba[i] = r;
    rgba[i + 1] = g;
    rgba[i + 2] = b;
    rgba[i + 3] = a;
  }
}

void checkImage(const Image8& image, const char* what) {
  checkSize(image.width, image.height, what);
  const size_t expected = static_cast<size_t>(image.pixelCount()) * 4;
  if (image.rgba.size() != expected) {
    throw Error(ErrorCode::Mismatch, std::string(what) + ": " + std::to_string(image.width) + "x" +
                                         std::to_string(image.height) + " image holds " +
                                         std::to_string(image.rgba.size()) + " bytes, expected " +
                                         std::to_string(expected));
  }
}

}  // namespace tessera
