#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include <tessera/core/error.hpp>
#include <tessera/image/diff.hpp>

namespace tessera {
namespace {

void checkSameSize(const Image8& a, const Image8& b, const char* what) {
  checkImage(a, what);
  checkImage(b, what);
  if (a.width != b.width || a.height != b.height) {
    throw Error(ErrorCode::Mismatch, std::string(what) + ": image sizes differ: " + std::to_string(a.width) +
                                         "x" + std::to_string(a.height) + " vs " + std::to_string(b.width) +
                                         "x" + std::to_string(b.height));
  }
}

}  // namespace

ImageDiff compareImages(const Image8& a, const Image8& b, int tolerance) {
  checkSameSize(a, b, "compareImages");
  if (tolerance < 0 || tolerance > 255) {
    throw Error(ErrorCode::InvalidArgument,
                "compareImages: tolerance " + std::to_string(tolerance) + " outside [0, 255]");
  }
  ImageDiff diff;
  diff.pixelCount = a.pixelCount();
  // Exact: at most 2^28 pixels * 4 channels * 255^2 < 2^46 fits an int64.
  int64_t sumSquares = 0;
  const size_t bytes = a.rgba.size();
  for (size_t i = 0; i < bytes; i += 4) {
    int pixelMax = 0;
    for (size_t c = 0; c < 4; ++c) {
      const int d = std::abs(int{a.rgba[i + c]} - int{b.rgba[i + c]});
      sumSquares += d * d;
      pixelMax = std::max(pixelMax, d);
      diff.maxErrorPerChannel[c] = std::max(diff.maxErrorPerChannel[c], d);
    }
    if (pixelMax > tolerance) ++diff.pixelsOverTolerance;
    diff.maxError = std::max(diff.maxError, pixelMax);
  }
  if (sumSquares == 0) {
    diff.psnr = std::numeric_limits<double>::infinity();
  } else {
    const double mse = static_cast<double>(sumSquares) / static_cast<double>(bytes);
    diff.psnr = 10.0 * std::log10(255.0 * 255.0 / mse);
  }
  return diff;
}

std::array<uint8_t, 4> heatMapColour(int error) {
  if (error <= 0) return {0, 0, 0, 255};
  error = std::min(error, 255);
  // t in (0, 1]: 1 -> 0.125, 15 -> 0.5, 255 -> 1. Four linear segments between the stops.
  const double t = std::log2(1.0 + error) / 8.0;
  static constexpr uint8_t kStops[5][3] = {
      {0, 0, 255}, {0, 255, 255}, {0, 255, 0}, {255, 255, 0}, {255, 0, 0}};
  const double pos = t * 4.0;
  const int segment = std::min(static_cast<int>(pos), 3);
  const double f = pos - segment;
  std::array<uint8_t, 4> colour{0, 0, 0, 255};
  for (int c = 0; c < 3; ++c) {
    const double v = kStops[segment][c] + (kStops[segment + 1][c] - kStops[segment][c]) * f;
    colour[static_cast<size_t>(c)] = static_cast<uint8_t>(std::lround(v));
  }
  return colour;
}

Image8 diffHeatMap(const Image8& a, const Image8& b) {
  checkSameSize(a, b, "diffHeatMap");
  std::array<std::array<uint8_t, 4>, 256> ramp;
  for (int e = 0; e < 256; ++e) ramp[static_cast<size_t>(e)] = heatMapColour(e);
  Image8 map(a.width, a.height);
  for (size_t i = 0; i < a.rgba.size(); i += 4) {
    int pixelMax = 0;
    for (size_t c = 0; c < 4; ++c)
      pixelMax = std::max(pixelMax, std::abs(int{a.rgba[i + c]} - int{b.rgba[i + c]}));
    std::copy_n(ramp[static_cast<size_t>(pixelMax)].data(), 4, map.rgba.data() + i);
  }
  return map;
}

}  // namespace tessera
