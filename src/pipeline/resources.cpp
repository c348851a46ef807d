#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include <tessera/core/error.hpp>
#include <tessera/pipeline/resources.hpp>

namespace tessera {

bool isValidSampleCount(int samples) {
  return samples == 1 || samples == 2 || samples == 4 || samples == 8 || samples == 16;
}

namespace {
// n copies of `word` from p: eight words per store (a clear's rows are
// tile-wide, 64 words; a plain loop of 32-bit stores is not vectorised at -O2).
void fillWords(uint32_t* p, size_t n, uint32_t word) {
  using Words8 [[gnu::vector_size(32)]] = uint32_t;
  const Words8 v = Words8{} + word;
  size_t i = 0;
  for (; i + 8 <= n; i += 8) std::memcpy(p + i, &v, sizeof(v));
  for (; i < n; ++i) p[i] = word;
}

void checkSamples(const char* what, int samples) {
  if (!isValidSampleCount(samples)) {
    throw Error(ErrorCode::InvalidArgument, std::string(what) + ": " + std::to_string(samples) +
                                                " samples per pixel (expected 1, 2, 4, 8 or 16)");
  }
}

void checkTargetSize(const char* what, int width, int height) {
  if (width < 1 || height < 1) {
    throw Error(ErrorCode::InvalidArgument, std::string(what) + ": size " + std::to_string(width) + "x" +
                                                std::to_string(height) +
                                                " is empty (width and height must be >= 1)");
  }
  if (width > kMaxTargetSize || height > kMaxTargetSize) {
    throw Error(ErrorCode::LimitExceeded, std::string(what) + ": size " + std::to_string(width) + "x" +
                                              std::to_string(height) + " exceeds the limit of " +
                                              std::to_string(kMaxTargetSize) + " per side");
  }
}

// Nearest 8-bit value of c clamped to [0, 1]: floor(255 c + 0.5), so 0.5 -> 128.
// NaN stores 0 (Direct3D's rule for float -> UNORM conversion).
uint8_t toUNorm8(float c) {
  if (!(c > 0.0f)) return 0;
  if (c >= 1.0f) return 255;
  return uint8_t(std::floor(c * 255.0f + 0.5f));
}
}  // namespace

ColorTarget::ColorTarget(int width, int height, ColorFormat format, int samples)
    : width_(width),
      height_(height),
      samples_(samples),
      format_(format),
      bytesPerPixel_(colorFormatSize(format)) {
  checkTargetSize("ColorTarget", width, height);
  checkSamples("ColorTarget", samples);
  if (colorFormatSize(format) == 0) {
    throw Error(ErrorCode::InvalidArgument,
                "ColorTarget: invalid format value " + std::to_string(int(format)));
  }
  data_.resize(size_t(width) * size_t(height) * colorFormatSize(format) * size_t(samples));
}

Vec4f ColorTarget::readSample(int x, int y, int sample) const {
  const std::byte* p = samplePixel(x, y, sample);
  switch (format_) {
    case ColorFormat::RGBA8_UNorm: {
      const auto* b = reinterpret_cast<const uint8_t*>(p);
      return {b[0] / 255.0f, b[1] / 255.0f, b[2] / 255.0f, b[3] / 255.0f};
    }
    case ColorFormat::RGBA32_Float: {
      float f[4];
      std::memcpy(f, p, 16);
      return {f[0], f[1], f[2], f[3]};
    }
    case ColorFormat::R32_Float: {
      float f;
      std::memcpy(&f, p, 4);
      return {f, 0.0f, 0.0f, 1.0f};
    }
  }
  return {};
}

namespace {
// c converted to `format` at p (clamped and rounded for UNorm).
void encodePixel(ColorFormat format, Vec4f c, std::byte* p) {
  switch (format) {
    case ColorFormat::RGBA8_UNorm: {
      const uint8_t b[4] = {toUNorm8(c.x), toUNorm8(c.y), toUNorm8(c.z), toUNorm8(c.w)};
      std::memcpy(p, b, 4);
      return;
    }
    case ColorFormat::RGBA32_Float: {
      const float f[4] = {c.x, c.y, c.z, c.w};
      std::memcpy(p, f, 16);
      return;
    }
    case ColorFormat::R32_Float: std::memcpy(p, &c.x, 4); return;
  }
}

}  // namespace

void ColorTarget::writeSample(int x, int y, int sample, Vec4f c) {
  encodePixel(format_, c, samplePixel(x, y, sample));
}

void ColorTarget::clear(Vec4f c) {
  clear_.markAll(width_, height_, [&] { encodePixel(format_, c, clearPixel_.data()); });
}

void ColorTarget::fillTile(size_t i) const {
  const detail::TileRect r = detail::tileRect(i, width_, height_);
  const size_t bpp = bytesPerPixel_;
  for (int s = 0; s < samples_; ++s) {
    for (int y = r.y0; y < r.y1; ++y) {
      std::byte* row = data_.data() + size_t(s) * planeBytes() + size_t(y) * rowPitch();
      if (bpp == 4) {
        uint32_t word;
        std::memcpy(&word, clearPixel_.data(), 4);
        fillWords(reinterpret_cast<uint32_t*>(row) + r.x0, size_t(r.x1 - r.x0), word);
      } else {
        for (int x = r.x0; x < r.x1; ++x) std::memcpy(row + size_t(x) * bpp, clearPixel_.data(), bpp);
      }
    }
  }
}

ColorTarget::ColorTarget(const ColorTarget& other)
    : width_(other.width_),
      height_(other.height_),
      samples_(other.samples_),
      format_(other.format_),
      bytesPerPixel_(other.bytesPerPixel_) {
  other.settle();
  data_ = other.data_;
}
ColorTarget::ColorTarget(ColorTarget&& other)
    : width_(other.width_),
      height_(other.height_),
      samples_(other.samples_),
      format_(other.format_),
      bytesPerPixel_(other.bytesPerPixel_) {
  other.settle();
  data_ = std::move(other.data_);
}
ColorTarget& ColorTarget::operator=(const ColorTarget& other) {
  if (this != &other) *this = ColorTarget(other);
  return *this;
}
ColorTarget& ColorTarget::operator=(ColorTarget&& other) {
  if (this == &other) return *this;
  other.settle();
  clear_.forget();
  width_ = other.width_;
  height_ = other.height_;
  samples_ = other.samples_;
  format_ = other.format_;
  bytesPerPixel_ = other.bytesPerPixel_;
  data_ = std::move(other.data_);
  return *this;
}

Vec4f ColorTarget::resolved(int x, int y) const {
  if (samples_ == 1) return read(x, y);
  // Summed in sample order and divided once: the same bits on every path.
  Vec4f sum{0.0f, 0.0f, 0.0f, 0.0f};
  if (format_ == ColorFormat::RGBA8_UNorm) {
    // readSample's conversion (byte / 255.0f) without its per-call dispatch.
    float c[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (int s = 0; s < samples_; ++s) {
      const auto* b = reinterpret_cast<const uint8_t*>(samplePixel(x, y, s));
      for (int k = 0; k < 4; ++k) c[k] += float(b[k]) / 255.0f;
    }
    const float n = float(samples_);
    return {c[0] / n, c[1] / n, c[2] / n, c[3] / n};
  }
  for (int s = 0; s < samples_; ++s) {
    const Vec4f c = readSample(x, y, s);
    sum = {sum.x + c.x, sum.y + c.y, sum.z + c.z, sum.w + c.w};
  }
  const float n = float(samples_);
  return {sum.x / n, sum.y / n, sum.z / n, sum.w / n};
}

void ColorTarget::resolveTo(ColorTarget& target) const {
  if (target.width_ != width_ || target.height_ != height_ || target.format_ != format_ ||
      target.samples_ != 1) {
    throw Error(ErrorCode::Mismatch,
                "ColorTarget::resolveTo: the target is " + std::to_string(target.width_) + "x" +
                    std::to_string(target.height_) + " with " + std::to_string(target.samples_) +
                    " samples, expected " + std::to_string(width_) + "x" + std::to_string(height_) +
                    " in the same format with 1 sample");
  }
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) target.write(x, y, resolved(x, y));
  }
}

std::vector<uint8_t> ColorTarget::toRGBA8() const {
  settle();
  std::vector<uint8_t> out(size_t(width_) * size_t(height_) * 4);
  if (format_ == ColorFormat::RGBA8_UNorm && samples_ == 1) {
    std::memcpy(out.data(), data_.data(), out.size());
    return out;
  }
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const Vec4f c = resolved(x, y);
      uint8_t* o = out.data() + (size_t(y) * size_t(width_) + size_t(x)) * 4;
      o[0] = toUNorm8(c.x);
      o[1] = toUNorm8(c.y);
      o[2] = toUNorm8(c.z);
      o[3] = toUNorm8(c.w);
    }
  }
  return out;
}

DepthStencilTarget::DepthStencilTarget(int width, int height, DepthFormat format, int samples)
    : width_(width), height_(height), samples_(samples), format_(format) {
  checkTargetSize("DepthStencilTarget", width, height);
  checkSamples("DepthStencilTarget", samples);
  if (depthBits(format) == 0) {
    throw Error(ErrorCode::InvalidArgument,
                "DepthStencilTarget: invalid format value " + std::to_string(int(format)));
  }
  depth_.resize(size_t(width) * size_t(height) * size_t(samples));
  if (hasStencil(format)) stencil_.resize(size_t(width) * size_t(height) * size_t(samples));
}

float DepthStencilTarget::decodeDepth(uint32_t stored) const {
  switch (format_) {
    case DepthFormat::D16_UNorm: return float(double(stored) / 65535.0);
    case DepthFormat::D24_UNorm_S8_UInt: return float(double(stored) / 16777215.0);
    case DepthFormat::D32_Float:
    case DepthFormat::D32_Float_S8_UInt: return std::bit_cast<float>(stored);
  }
  return 0.0f;
}

float DepthStencilTarget::depth(int x, int y, int sample) const {
  settle();
  return decodeDepth(depth_[(size_t(sample) * size_t(height_) + size_t(y)) * size_t(width_) + size_t(x)]);
}
uint8_t DepthStencilTarget::stencil(int x, int y, int sample) const {
  settle();
  return stencil_.empty()
             ? 0
             : stencil_[(size_t(sample) * size_t(height_) + size_t(y)) * size_t(width_) + size_t(x)];
}

void DepthStencilTarget::clear(float depth, uint8_t stencil) {
  clear_.markAll(width_, height_, [&] {
    clearWord_ = encodeDepth(depth);
    clearStencil_ = stencil;
  });
}
void DepthStencilTarget::clearDepth(float depth) {
  settle();  // the stencil half of a pending clear
  const uint32_t v = encodeDepth(depth);
  std::fill(depth_.begin(), depth_.end(), v);
}
void DepthStencilTarget::clearStencil(uint8_t stencil) {
  settle();
  std::fill(stencil_.begin(), stencil_.end(), stencil);
}

void DepthStencilTarget::fillTile(size_t i) const {
  const detail::TileRect r = detail::tileRect(i, width_, height_);
  for (int s = 0; s < samples_; ++s) {
    for (int y = r.y0; y < r.y1; ++y) {
      const size_t row = (size_t(s) * size_t(height_) + size_t(y)) * size_t(width_);
      fillWords(depth_.data() + row + r.x0, size_t(r.x1 - r.x0), clearWord_);
      if (!stencil_.empty()) std::memset(stencil_.data() + row + r.x0, clearStencil_, size_t(r.x1 - r.x0));
    }
  }
}

DepthStencilTarget::DepthStencilTarget(const DepthStencilTarget& other)
    : width_(other.width_), height_(other.height_), samples_(other.samples_), format_(other.format_) {
  other.settle();
  depth_ = other.depth_;
  stencil_ = other.stencil_;
}
DepthStencilTarget::DepthStencilTarget(DepthStencilTarget&& other)
    : width_(other.width_), height_(other.height_), samples_(other.samples_), format_(other.format_) {
  other.settle();
  depth_ = std::move(other.depth_);
  stencil_ = std::move(other.stencil_);
}
DepthStencilTarget& DepthStencilTarget::operator=(const DepthStencilTarget& other) {
  if (this != &other) *this = DepthStencilTarget(other);
  return *this;
}
DepthStencilTarget& DepthStencilTarget::operator=(DepthStencilTarget&& other) {
  if (this == &other) return *this;
  other.settle();
  clear_.forget();
  width_ = other.width_;
  height_ = other.height_;
  samples_ = other.samples_;
  format_ = other.format_;
  depth_ = std::move(other.depth_);
  stencil_ = std::move(other.stencil_);
  return *this;
}

}  // namespace tessera
