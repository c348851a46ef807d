// The four RGBA8 pixels of a 2x2 quad moved between a target and lanes as
// whole vectors: two 8-byte rows in, one float lane per pixel and channel
// out, and back. The conversions are ColorTarget::read / write per lane
// (byte / 255.0f; clamp and round to nearest), with the same operations, so
// the same bits.
#pragma once

#include <cstdint>
#include <cstring>

#include <tessera/math/vec.hpp>
#include <tessera/pipeline/shader.hpp>

namespace tessera::output {

namespace rgba8 {
using Bytes16 = uint8_t __attribute__((vector_size(16)));
using Bytes4 = uint8_t __attribute__((vector_size(4)));
using Words4 = uint32_t __attribute__((vector_size(16)));
using Ints4 = int32_t __attribute__((vector_size(16)));
using Floats4 = float __attribute__((vector_size(16)));

// Pixels (0,0) (1,0) from row0 and (0,1) (1,1) from row1: quad lane order.
inline Words4 loadQuad(const uint8_t* row0, const uint8_t* row1) {
  Words4 w;
  std::memcpy(&w, row0, 8);
  std::memcpy(reinterpret_cast<uint8_t*>(&w) + 8, row1, 8);
  return w;
}
inline void storeQuad(uint8_t* row0, uint8_t* row1, Words4 w) {
  std::memcpy(row0, &w, 8);
  std::memcpy(row1, reinterpret_cast<const uint8_t*>(&w) + 8, 8);
}

// Channel c (0 = r .. 3 = a) of the four pixels as floats in [0, 1].
inline FragmentLanes channel(Words4 w, int c) {
  const Words4 bytes = (w >> uint32_t(8 * c)) & 0xffu;
  const Floats4 f = __builtin_convertvector(reinterpret_cast<const Ints4&>(bytes), Floats4);
  return FragmentLanes::fromVector(f / Floats4{255.0f, 255.0f, 255.0f, 255.0f});
}

// ColorTarget's float -> UNorm8 rule per lane: 0 for NaN and c <= 0, 255
// from 1 up, else floor(255 c + 0.5) (truncation is floor there: positive).
inline Words4 toUNorm8(FragmentLanes c) {
  const FragmentLanes scaled = c * FragmentLanes(255.0f) + FragmentLanes(0.5f);
  const FragmentLanes v = simd::select(c > FragmentLanes(0.0f),
                                       simd::select(c >= FragmentLanes(1.0f), FragmentLanes(255.0f), scaled),
                                       FragmentLanes(0.0f));
  return Words4(__builtin_convertvector(v.v, Ints4));
}

inline Words4 pack(const Vec4<FragmentLanes>& c) {
  return toUNorm8(c.x) | (toUNorm8(c.y) << 8u) | (toUNorm8(c.z) << 16u) | (toUNorm8(c.w) << 24u);
}

// Bytes of the channels in a ColorWriteBits mask, e.g. kWriteR | kWriteA -> 0xff0000ff.
inline uint32_t channelBytes(uint32_t writeMask) {
  uint32_t m = 0;
  for (int c = 0; c < 4; ++c) {
    if (writeMask & (1u << c)) m |= 0xffu << (8 * c);
  }
  return m;
}

// All-ones words for the lanes set in `lanes` (bits 0..3).
inline Words4 laneWords(uint32_t lanes) {
  return Words4{lanes & 1u ? ~0u : 0u, lanes & 2u ? ~0u : 0u, lanes & 4u ? ~0u : 0u, lanes & 8u ? ~0u : 0u};
}
}  // namespace rgba8

}  // namespace tessera::output
