// The four RGBA8 pixels of a 2x2 quad moved between a target and lanes as
// whole vectors: two 8-byte rows in and out. The per-lane conversions are
// span::channel / span::pack at N = 4 (output/span_lanes.hpp), the same
// operations as ColorTarget::read / write, so the same bits.
#pragma once

#include <cstdint>
#include <cstring>

#include <tessera/simd/lanes.hpp>

namespace tessera::output {

namespace rgba8 {
using Words4 = simd::detail::VectorOf<uint32_t, 4>;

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
