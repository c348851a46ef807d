// 8-bit RGBA images in memory, as read from and written to PNG files and
// compared by the diff tools. Layout: rows top to bottom, pixels left to right,
// 4 bytes per pixel in R, G, B, A order, no padding between rows, so pixel
// (x, y) starts at byte 4 * (y * width + x). Alpha is straight (not premultiplied).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tessera {

// Largest image the image library creates or reads: 32768 pixels per side and
// 2^28 pixels (1 GiB of RGBA) in all. Files above it are refused before any
// pixel memory is allocated, so a crafted header cannot exhaust memory.
constexpr int kMaxImageSide = 32768;
constexpr int64_t kMaxImagePixels = int64_t{1} << 28;

struct Image8 {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4 bytes, top row first

  Image8() = default;
  // A width x height image of transparent black. Throws tessera::Error
  // (InvalidArgument) for negative sizes, (LimitExceeded) above the limits.
  Image8(int width, int height);

  // The 4 bytes (R, G, B, A) of pixel (x, y); x in [0, width), y in [0, height).
  // Throws tessera::Error (OutOfRange) outside the image.
  uint8_t* at(int x, int y);
  const uint8_t* at(int x, int y) const;

  int64_t pixelCount() const { return int64_t{width} * height; }
  bool empty() const { return width == 0 || height == 0; }
  // Sets every pixel to (r, g, b, a).
  void fill(uint8_t r, uint8_t g, uint8_t b, uint8_t a = 255);

  friend bool operator==(const Image8&, const Image8&) = default;
};

// Throws tessera::Error unless width, height and rgba.size() describe a valid
// Image8 within the limits; `what` names the image in the message.
void checkImage(const Image8& image, const char* what);

}  // namespace tessera
