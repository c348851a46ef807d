// Multisampling (R12, part): the standard sample positions of Direct3D 11
// (D3D11_STANDARD_MULTISAMPLE_PATTERN) and Vulkan (the "standard sample
// locations"), which are the same. Offsets are in 1/16 pixel from the pixel
// centre, x right and y down as the image is seen; sample i of a pixel is
// stored in sample plane i of its targets.
#pragma once

#include <array>
#include <cstdint>
#include <span>

namespace tessera {

struct SampleOffset {
  int8_t x, y;  // 1/16 pixel from the centre, each in -8..7
};

namespace detail {
inline constexpr SampleOffset kSamples1[] = {{0, 0}};
inline constexpr SampleOffset kSamples2[] = {{4, 4}, {-4, -4}};
inline constexpr SampleOffset kSamples4[] = {{-2, -6}, {6, -2}, {-6, 2}, {2, 6}};
inline constexpr SampleOffset kSamples8[] = {{1, -3}, {-1, 3},  {5, 1}, {-3, -5},
                                             {-5, 5}, {-7, -1}, {3, 7}, {7, -7}};
inline constexpr SampleOffset kSamples16[] = {{1, 1},  {-1, -3}, {-3, 2}, {4, -1}, {-5, -2}, {2, 5},
                                              {5, 3},  {3, -5},  {-2, 6}, {0, -7}, {-4, -6}, {-6, 4},
                                              {-8, 0}, {7, -4},  {6, 7},  {-7, -8}};
}  // namespace detail

// The positions for 1, 2, 4, 8 or 16 samples; empty for any other count.
inline std::span<const SampleOffset> standardSamplePositions(int samples) {
  switch (samples) {
    case 1: return detail::kSamples1;
    case 2: return detail::kSamples2;
    case 4: return detail::kSamples4;
    case 8: return detail::kSamples8;
    case 16: return detail::kSamples16;
    default: return {};
  }
}

}  // namespace tessera
