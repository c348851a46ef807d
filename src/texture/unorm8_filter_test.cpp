// The packed RGBA8 lerps of unorm8_filter.hpp against the rule they implement, for every pair of
// channel values and every weight, at every lane width (the widths with a rounding high multiply and
// the plain int32 form compute it differently).
#include <cstdint>

#include <gtest/gtest.h>

#include <tessera/texture/unorm8_filter.hpp>

namespace tessera::detail::tex {
namespace {

int lerp8(int a, int b, int w) { return (a * (256 - w) + b * w + 128) >> 8; }

// lerpUnorm8 on N lanes: for each a, calls whose lane l, channel c blends a with b = (b0 + l + 64 c) & 255
// cover every b in every channel. Mismatches are counted (a plain compare per channel keeps the 2^26
// checks per width quick under the sanitizers) and the first is reported.
template <int N> void checkEveryValue() {
  using I = simd::Int<N>;
  long mismatches = 0;
  for (int a = 0; a < 256; ++a) {
    for (int b0 = 0; b0 < 256; b0 += N) {
      I wordA, wordB;
      for (int l = 0; l < N; ++l) {
        uint32_t wb = 0;
        for (int c = 0; c < 4; ++c) wb |= uint32_t((b0 + l + 64 * c) & 255) << (8 * c);
        wordA.set(l, int32_t(uint32_t(a) * 0x01010101u));
        wordB.set(l, int32_t(wb));
      }
      for (int w = 0; w < 256; ++w) {
        const I got = lerpUnorm8(wordA, wordB, I(w));
        for (int l = 0; l < N; ++l) {
          for (int c = 0; c < 4; ++c) {
            const int b = (b0 + l + 64 * c) & 255;
            const int channel = int((uint32_t(got[l]) >> (8 * c)) & 255);
            if (channel != lerp8(a, b, w) && mismatches++ == 0) {
              ADD_FAILURE() << "N " << N << " a " << a << " b " << b << " w " << w << ": " << channel
                            << " instead of " << lerp8(a, b, w);
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(mismatches, 0) << "N " << N;
}

TEST(Unorm8Filter, LerpMatchesTheRuleForEveryValueAndWeight) {
  checkEveryValue<16>();
  checkEveryValue<8>();
  checkEveryValue<4>();
}

TEST(Unorm8Filter, ScalarLerpMatchesTheRuleForEveryValueAndWeight) {
  long mismatches = 0;
  for (int a = 0; a < 256; ++a) {
    for (int b = 0; b < 256; ++b) {
      // Channels b, 255 - b, b ^ 0x55 and b ^ 0xaa against a in every channel.
      const int bs[4] = {b, 255 - b, b ^ 0x55, b ^ 0xaa};
      const int32_t wa = int32_t(uint32_t(a) * 0x01010101u);
      const int32_t wb =
          int32_t(uint32_t(bs[0]) | uint32_t(bs[1]) << 8 | uint32_t(bs[2]) << 16 | uint32_t(bs[3]) << 24);
      for (int w = 0; w < 256; ++w) {
        const uint32_t got = uint32_t(lerpUnorm8(wa, wb, int32_t(w)));
        for (int c = 0; c < 4; ++c) mismatches += int((got >> (8 * c)) & 255) != lerp8(a, bs[c], w);
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
}

// A bilinear blend rounds after each of its three lerps (along x, along x, then y).
TEST(Unorm8Filter, BilerpIsThreeRoundedLerps) {
  using I = simd::Int<16>;
  uint32_t state = 12345;
  const auto next = [&] { return state = state * 1664525u + 1013904223u; };
  for (int round = 0; round < 4096; ++round) {
    I t[4], wx, wy;
    for (int l = 0; l < 16; ++l) {
      for (I& word : t) word.set(l, int32_t(next()));
      wx.set(l, int32_t(next() >> 24));
      wy.set(l, int32_t(next() >> 24));
    }
    const I got = bilerpUnorm8(t[0], t[1], t[2], t[3], wx, wy);
    for (int l = 0; l < 16; ++l) {
      for (int c = 0; c < 4; ++c) {
        const auto ch = [&](const I& v) { return int((uint32_t(v[l]) >> (8 * c)) & 255); };
        const int top = lerp8(ch(t[0]), ch(t[1]), wx[l]), bottom = lerp8(ch(t[2]), ch(t[3]), wx[l]);
        ASSERT_EQ(ch(got), lerp8(top, bottom, wy[l]));
      }
    }
  }
}

}  // namespace
}  // namespace tessera::detail::tex
