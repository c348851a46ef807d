// Resources: buffers of vertex and index data, and render targets.
//
// Targets are stored row by row with row 0 at the top of the image ("image
// space": x right, y down). The OpenGL convention's window origin is the
// bottom-left corner; the renderer maps window y to image rows, so an image
// read back from a target is always top row first, as PNG files are.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <span>
#include <type_traits>
#include <vector>

#include <tessera/core/cache_line_allocator.hpp>
#include <tessera/core/limits.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/pipeline/formats.hpp>

namespace tessera {

class Renderer;

namespace detail {
// The tiles (kTileSize pixels square, row by row) of a target still to be
// written with a pending clear: 1 while the clear is not in the pixels.
struct PendingTiles {
  std::vector<uint8_t> pending;
  bool any() const {
    for (const uint8_t p : pending)
      if (p) return true;
    return false;
  }
};

// Fast clears (P6): a clear only records its value and marks every tile of
// the target. A draw on the tiled fast path writes the value into each tile it
// renders, just before it renders it (in cache, on the tile's worker, and
// without a depth scan for hierarchical Z); tiles no draw touches are written
// only when something reads the pixels: every accessor of a target settles
// what is pending first, so a pending clear is never observable. Checking is
// one atomic load; the lock lets concurrent readers of a const target settle
// it once. A copy starts with nothing pending (its owner settles first).
class PendingClear {
 public:
  PendingClear() = default;
  PendingClear(const PendingClear&) {}
  PendingClear& operator=(const PendingClear&) {
    forget();
    return *this;
  }

  bool pending() const { return pending_.load(std::memory_order_acquire); }
  // Marks every tile of a width x height target; record() stores the value.
  template <class Record> void markAll(int width, int height, Record&& record) {
    std::lock_guard lock(mutex_);
    record();
    const size_t tilesX = size_t(width + kTileSize - 1) / kTileSize;
    const size_t tilesY = size_t(height + kTileSize - 1) / kTileSize;
    tiles_.pending.assign(tilesX * tilesY, 1);
    pending_.store(true, std::memory_order_release);
  }
  // fill(i) for every pending tile i, once.
  template <class Fill> void settle(Fill&& fill) const {
    if (!pending()) return;
    std::lock_guard lock(mutex_);
    if (!pending_.load(std::memory_order_relaxed)) return;
    for (size_t i = 0; i < tiles_.pending.size(); ++i) {
      if (tiles_.pending[i]) fill(i);
    }
    tiles_.pending.clear();
    pending_.store(false, std::memory_order_release);
  }
  // Hands the pending tiles to a draw; nothing is pending until giveBack.
  PendingTiles take() {
    std::lock_guard lock(mutex_);
    PendingTiles taken;
    if (pending_.load(std::memory_order_relaxed)) std::swap(taken, tiles_);
    pending_.store(false, std::memory_order_release);
    return taken;
  }
  // Takes back what a draw left pending.
  void giveBack(PendingTiles&& tiles) {
    if (!tiles.any()) return;
    std::lock_guard lock(mutex_);
    tiles_ = std::move(tiles);
    pending_.store(true, std::memory_order_release);
  }
  void forget() {
    std::lock_guard lock(mutex_);
    tiles_.pending.clear();
    pending_.store(false, std::memory_order_release);
  }

 private:
  mutable std::mutex mutex_;
  mutable std::atomic<bool> pending_{false};
  mutable PendingTiles tiles_;  // under mutex_
};

// The pixel rectangle [x0, x1) x [y0, y1) of tile i of a width x height target.
struct TileRect {
  int x0, y0, x1, y1;
};
inline TileRect tileRect(size_t i, int width, int height) {
  const size_t tilesX = size_t(width + kTileSize - 1) / kTileSize;
  const int tx = int(i % tilesX), ty = int(i / tilesX);
  return {tx * kTileSize, ty * kTileSize, std::min(width, (tx + 1) * kTileSize),
          std::min(height, (ty + 1) * kTileSize)};
}
}  // namespace detail

// A block of bytes the application fills: vertex attributes or indices.
class Buffer {
 public:
  Buffer() = default;
  explicit Buffer(std::vector<std::byte> bytes) : bytes_(std::move(bytes)) {}
  // A copy of the elements of `data` (any trivially copyable type).
  template <class T> static Buffer fromSpan(std::span<const T> data) {
    static_assert(std::is_trivially_copyable_v<T>);
    std::vector<std::byte> bytes(data.size_bytes());
    if (!bytes.empty()) std::memcpy(bytes.data(), data.data(), data.size_bytes());
    return Buffer(std::move(bytes));
  }
  template <class T> static Buffer from(const std::vector<T>& data) {
    return fromSpan(std::span<const T>(data));
  }

  std::span<const std::byte> bytes() const { return bytes_; }
  std::span<std::byte> bytes() { return bytes_; }
  size_t size() const { return bytes_.size(); }

 private:
  std::vector<std::byte> bytes_;
};

enum class VertexRate : uint8_t { PerVertex, PerInstance };

struct VertexBinding {
  uint32_t stride = 0;  // bytes between consecutive elements; 0 = every element reads the same bytes
  VertexRate rate = VertexRate::PerVertex;
  uint32_t divisor = 1;  // PerInstance: advance every `divisor` instances (>= 1)
};

struct VertexAttribute {
  uint32_t location = 0;  // index into VertexInput::attributes of the vertex shader
  uint32_t binding = 0;   // which VertexBinding / buffer it reads
  VertexFormat format = VertexFormat::Float4;
  uint32_t offset = 0;  // bytes from the start of the element
};

// Where a draw's vertices come from: the layout and the buffers it reads.
struct VertexInputs {
  std::vector<VertexBinding> bindings;      // bindings[i] describes buffers[i]
  std::vector<const Buffer*> buffers;       // one per binding, non-null
  std::vector<VertexAttribute> attributes;  // at most kMaxVertexAttributes, distinct locations
  const Buffer* indexBuffer = nullptr;      // required for indexed draws
  IndexType indexType = IndexType::UInt32;
  uint64_t indexOffset = 0;  // bytes into indexBuffer where index 0 is
};

// Whether `samples` is a supported sample count: 1, 2, 4, 8 or 16.
bool isValidSampleCount(int samples);

// A colour render target. A multisampled target (samples > 1) keeps one
// image per sample ("sample planes", plane 0 first); pixel / read / write
// address sample 0, the *Sample accessors any sample.
class ColorTarget {
 public:
  // Throws Error(InvalidArgument / LimitExceeded) unless 1 <= width, height <= kMaxTargetSize and the
  // sample count is 1, 2, 4, 8 or 16.
  ColorTarget(int width, int height, ColorFormat format = ColorFormat::RGBA8_UNorm, int samples = 1);
  // Copies and moves carry the pixels with any pending clear applied.
  ColorTarget(const ColorTarget& other);
  ColorTarget(ColorTarget&& other);
  ColorTarget& operator=(const ColorTarget& other);
  ColorTarget& operator=(ColorTarget&& other);

  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }
  ColorFormat format() const { return format_; }
  uint32_t bytesPerPixel() const { return bytesPerPixel_; }
  size_t rowPitch() const { return size_t(width_) * bytesPerPixel(); }
  size_t planeBytes() const { return rowPitch() * size_t(height_); }

  std::byte* pixel(int x, int y) {
    settle();
    return data_.data() + size_t(y) * rowPitch() + size_t(x) * bytesPerPixel();
  }
  const std::byte* pixel(int x, int y) const {
    settle();
    return data_.data() + size_t(y) * rowPitch() + size_t(x) * bytesPerPixel();
  }
  std::byte* samplePixel(int x, int y, int sample) { return pixel(x, y) + size_t(sample) * planeBytes(); }
  const std::byte* samplePixel(int x, int y, int sample) const {
    return pixel(x, y) + size_t(sample) * planeBytes();
  }
  std::span<const std::byte> bytes() const {
    settle();
    return data_;
  }

  // The pixel at (x, y) of image space as floats (what blending reads).
  Vec4f read(int x, int y) const { return readSample(x, y, 0); }
  Vec4f readSample(int x, int y, int sample) const;
  // Stores `c` at (x, y), converting to the format (clamp and round for UNorm).
  void write(int x, int y, Vec4f c) { writeSample(x, y, 0, c); }
  void writeSample(int x, int y, int sample, Vec4f c);
  void clear(Vec4f c);  // every sample; a fast clear (see detail::PendingTiles)
  // The pixel's resolved colour: the mean of its samples' values as floats
  // (sample 0 itself for a single-sample target).
  Vec4f resolved(int x, int y) const;
  // Writes the resolved image into `target`: same size and format, one sample.
  void resolveTo(ColorTarget& target) const;

  // The whole (resolved) image as 8-bit RGBA, top row first (float formats clamped and rounded).
  std::vector<uint8_t> toRGBA8() const;

 private:
  friend class Renderer;  // applies pending clears tile by tile during a draw
  void settle() const {
    clear_.settle([this](size_t i) { fillTile(i); });
  }
  // Writes the clear value into tile i of every sample plane.
  void fillTile(size_t i) const;

  int width_, height_, samples_;
  ColorFormat format_;
  uint32_t bytesPerPixel_;  // colorFormatSize(format_), kept for the per-pixel address arithmetic
  // Mutable: a pending clear is logically in the pixels already, so const
  // accessors may write it there.
  mutable std::vector<std::byte, CacheLineAllocator<std::byte>> data_;
  std::array<std::byte, 16> clearPixel_{};  // the last clear's value, in the format
  detail::PendingClear clear_;
};

// A depth/stencil target. Depth is kept as 32-bit words (the format's fixed-point
// value, or the float's bits); stencil, where the format has it, in a separate
// 8-bit plane.
class DepthStencilTarget {
 public:
  // `samples`: 1, 2, 4, 8 or 16; a multisampled target keeps one plane per sample.
  DepthStencilTarget(int width, int height, DepthFormat format = DepthFormat::D32_Float, int samples = 1);
  // Copies and moves carry the values with any pending clear applied.
  DepthStencilTarget(const DepthStencilTarget& other);
  DepthStencilTarget(DepthStencilTarget&& other);
  DepthStencilTarget& operator=(const DepthStencilTarget& other);
  DepthStencilTarget& operator=(DepthStencilTarget&& other);

  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }
  DepthFormat format() const { return format_; }

  // Depth at (x, y) as a float in [0, 1].
  float depth(int x, int y, int sample = 0) const;
  uint8_t stencil(int x, int y, int sample = 0) const;
  uint32_t* depthRow(int y, int sample = 0) {
    settle();
    return depth_.data() + (size_t(sample) * size_t(height_) + size_t(y)) * size_t(width_);
  }
  uint8_t* stencilRow(int y, int sample = 0) {
    settle();
    return stencil_.empty()
               ? nullptr
               : stencil_.data() + (size_t(sample) * size_t(height_) + size_t(y)) * size_t(width_);
  }

  // Depth and stencil together: a fast clear (see detail::PendingTiles).
  void clear(float depth, uint8_t stencil = 0);
  void clearDepth(float depth);
  void clearStencil(uint8_t stencil);

  // The stored word for window depth z in [0, 1] (quantised for fixed point:
  // round(z (2^n - 1)), computed in double so that 24-bit values are exact).
  // Inline: the depth test calls it for every fragment.
  uint32_t encodeDepth(float z) const {
    if (!(z > 0.0f)) z = 0.0f;  // also maps NaN and -0 to +0
    if (z > 1.0f) z = 1.0f;
    switch (format_) {
      case DepthFormat::D16_UNorm: return uint32_t(double(z) * 65535.0 + 0.5);
      case DepthFormat::D24_UNorm_S8_UInt: return uint32_t(double(z) * 16777215.0 + 0.5);
      case DepthFormat::D32_Float:
      case DepthFormat::D32_Float_S8_UInt: break;
    }
    uint32_t bits;
    std::memcpy(&bits, &z, 4);
    return bits;
  }
  float decodeDepth(uint32_t stored) const;

 private:
  friend class Renderer;  // applies pending clears tile by tile during a draw
  void settle() const {
    clear_.settle([this](size_t i) { fillTile(i); });
  }
  void fillTile(size_t i) const;  // depth and stencil of tile i, every sample plane
  uint32_t clearWord() const { return clearWord_; }

  int width_, height_, samples_;
  DepthFormat format_;
  // Mutable: a pending clear is logically in the values already.
  mutable std::vector<uint32_t, CacheLineAllocator<uint32_t>> depth_;
  mutable std::vector<uint8_t> stencil_;
  uint32_t clearWord_ = 0;  // the last clear's depth word and stencil value
  uint8_t clearStencil_ = 0;
  detail::PendingClear clear_;
};

// What a draw renders into. All attachments must have the same size.
struct Framebuffer {
  std::vector<ColorTarget*> colors;  // at most kMaxColorTargets; entries may be null (unbound)
  DepthStencilTarget* depthStencil = nullptr;
};

}  // namespace tessera
