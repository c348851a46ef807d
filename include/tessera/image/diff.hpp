// Comparing two images: PSNR, largest per-channel error, pixels over a
// tolerance, and a heat map of where they differ. Used by golden-image tests
// and by `tessera diff`.
#pragma once

#include <array>
#include <cstdint>

#include <tessera/image/image.hpp>

namespace tessera {

struct ImageDiff {
  // Peak signal-to-noise ratio in dB over all four channels: 10 log10(255^2 / MSE),
  // MSE the mean of the squared 8-bit differences of every channel of every
  // pixel. +infinity when the images are identical (and for empty images).
  double psnr = 0;
  int maxError = 0;                         // largest |a - b| of any channel, 0..255
  std::array<int, 4> maxErrorPerChannel{};  // largest |a - b| of R, G, B, A
  int64_t pixelsOverTolerance = 0;          // pixels with some channel |a - b| > tolerance
  int64_t pixelCount = 0;                   // width * height

  bool identical() const { return maxError == 0; }
  double fractionOverTolerance() const {
    return pixelCount == 0 ? 0.0 : static_cast<double>(pixelsOverTolerance) / static_cast<double>(pixelCount);
  }
};

// Compares `a` with `b`, which must be the same size (else tessera::Error
// Mismatch naming both sizes). `tolerance` in [0, 255] (else InvalidArgument):
// a pixel counts as over it when any channel differs by more than `tolerance`.
ImageDiff compareImages(const Image8& a, const Image8& b, int tolerance = 0);

// A same-sized opaque image: black where a and b are equal, elsewhere
// heatMapColour(largest channel error of that pixel). Sizes must match as above.
Image8 diffHeatMap(const Image8& a, const Image8& b);

// The heat-map colour of an error in [0, 255]: black for 0; otherwise a ramp
// blue -> cyan -> green -> yellow -> red over log2(1 + error) / 8, so that an
// error of 1 is already clearly visible and 255 is pure red. Alpha is 255.
std::array<uint8_t, 4> heatMapColour(int error);

}  // namespace tessera
