// The RGBA8 conversions per lane (unorm8Byte, packUnorm8 and unorm8Channel of
// pipeline/unorm8_color.hpp, as span::pack and span::channel give them to the
// fast path) against the reference path's, ColorTarget::write and read:
// the same bytes and floats for every input class (NaN, infinities, signed
// zeros, subnormals, the rounding ties k + 0.5 over 255 and their
// neighbours, and a sweep over all float bit patterns), and the D32F depth
// words against DepthStencilTarget::encodeDepth.
#include "output/span_lanes.hpp"

#include <bit>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace tessera::output {
namespace {

// The floats to convert: special values, the neighbourhood of every rounding
// tie, and one bit pattern in 4093 of all 2^32.
std::vector<float> conversionInputs() {
  std::vector<float> v = {0.0f,
                          -0.0f,
                          1.0f,
                          -1.0f,
                          std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity(),
                          std::numeric_limits<float>::quiet_NaN(),
                          -std::numeric_limits<float>::quiet_NaN(),
                          std::numeric_limits<float>::denorm_min(),
                          -std::numeric_limits<float>::denorm_min(),
                          std::numeric_limits<float>::min(),
                          std::numeric_limits<float>::max(),
                          std::numeric_limits<float>::lowest()};
  for (int k = 0; k <= 255; ++k) {
    float x = (float(k) + 0.5f) / 255.0f;
    for (int i = 0; i < 8; ++i) x = std::nextafter(x, 0.0f);
    for (int i = 0; i < 17; ++i, x = std::nextafter(x, 2.0f)) v.push_back(x);
  }
  for (uint64_t bits = 0; bits <= 0xffffffffu; bits += 4093)
    v.push_back(std::bit_cast<float>(uint32_t(bits)));
  return v;
}

uint8_t referenceByte(float c) {
  ColorTarget target(1, 1);
  target.write(0, 0, {c, c, c, c});
  return uint8_t(target.pixel(0, 0)[0]);
}

template <int N> void expectBytesOfTheReference(const std::vector<float>& inputs) {
  for (size_t i = 0; i < inputs.size(); i += N) {
    Float<N> c;
    for (int k = 0; k < N; ++k) c.set(k, inputs[std::min(i + size_t(k), inputs.size() - 1)]);
    const simd::Int<N> bytes = unorm8Byte<N>(c);
    for (int k = 0; k < N; ++k) {
      const float x = c[k];
      ASSERT_EQ(uint32_t(bytes[k]), referenceByte(x))
          << "N = " << N << ", c = " << x << " (bits 0x" << std::hex << std::bit_cast<uint32_t>(x) << ")";
    }
  }
}

TEST(SpanLanes, Unorm8ByteGivesColorTargetWritesBytesForEveryInputClass) {
  const std::vector<float> inputs = conversionInputs();
  expectBytesOfTheReference<4>(inputs);
  expectBytesOfTheReference<8>(inputs);
  expectBytesOfTheReference<16>(inputs);
}

// Without its clamp, for the values it is given: [0, 1 + 2^-22] (the "over"
// blend's results). Every rounding tie's neighbourhood of the test inputs, the
// floats next to 1, and every 1021st bit pattern below 1.
TEST(SpanLanes, Unorm8ByteInRangeGivesUnorm8BytesBytesForItsRange) {
  std::vector<float> inputs;
  for (const float x : conversionInputs()) {
    if (x >= 0.0f && x <= 1.0f + 0x1p-22f) inputs.push_back(x);
  }
  for (float x = 1.0f - 0x1p-20f; x <= 1.0f + 0x1p-22f; x = std::nextafter(x, 2.0f)) inputs.push_back(x);
  for (uint32_t bits = 0; bits < std::bit_cast<uint32_t>(1.0f); bits += 1021)
    inputs.push_back(std::bit_cast<float>(bits));
  for (size_t i = 0; i < inputs.size(); i += 16) {
    Float<16> c;
    for (int k = 0; k < 16; ++k) c.set(k, inputs[std::min(i + size_t(k), inputs.size() - 1)]);
    const simd::Int<16> fast = unorm8ByteInRange<16>(c), clamped = unorm8Byte<16>(c);
    for (int k = 0; k < 16; ++k) {
      ASSERT_EQ(fast[k], clamped[k]) << "c = " << c[k] << " (bits 0x" << std::hex
                                     << std::bit_cast<uint32_t>(c[k]) << ")";
    }
  }
  Vec4<Float<16>> four;
  four.x = four.y = four.z = four.w = Float<16>(1.0f + 0x1p-22f);
  EXPECT_EQ(span::packInRange<16>(four)[0], 0xffffffffu);
}

// What FragmentOutput::color0Unorm8 relies on: a word read as floats and stored again is the same word,
// for every byte value in every channel and at every width.
template <int N> void expectWordsSurviveUnpackAndPack() {
  for (int first = 0; first < 256; first += N) {
    simd::Int<N> w;
    for (int k = 0; k < N; ++k) {
      const uint32_t b = uint32_t(first + k);
      w.set(k, int32_t(b | ((255u - b) << 8) | (((b * 7u) & 255u) << 16) | (((b * 13u) & 255u) << 24)));
    }
    const simd::Int<N> back = packUnorm8<N>(unpackUnorm8<N>(w));
    for (int k = 0; k < N; ++k) ASSERT_EQ(back[k], w[k]) << "N = " << N << ", byte " << first + k;
  }
}

TEST(SpanLanes, UnpackThenPackGivesEveryRgba8WordBack) {
  expectWordsSurviveUnpackAndPack<4>();
  expectWordsSurviveUnpackAndPack<8>();
  expectWordsSurviveUnpackAndPack<16>();
}

TEST(SpanLanes, PackPutsEachChannelInItsByteAndChannelReadsItBackAsColorTargetRead) {
  ColorTarget target(16, 16);
  Vec4<Float<16>> c;
  for (int k = 0; k < 16; ++k) {
    c.x.set(k, float(k) / 15.0f);
    c.y.set(k, 1.0f - float(k) / 15.0f);
    c.z.set(k, float(k % 4) / 3.0f);
    c.w.set(k, 0.5f);
  }
  const span::WordsOf<16> words = span::pack<16>(c);
  for (int k = 0; k < 16; ++k) {
    target.write(k, 0, {c.x[k], c.y[k], c.z[k], c.w[k]});
    uint32_t stored;
    std::memcpy(&stored, target.pixel(k, 0), 4);
    EXPECT_EQ(words[k], stored) << "lane " << k;
  }
  // Every byte value, in every channel, reads back as ColorTarget::read's float.
  for (int v = 0; v < 256; v += 16) {
    span::WordsOf<16> w;
    for (int k = 0; k < 16; ++k) {
      const uint32_t b = uint32_t(v + k);
      w[k] = b | (b << 8) | (b << 16) | (b << 24);
      std::memcpy(target.pixel(k, 1), &w[k], 4);
    }
    for (int channel = 0; channel < 4; ++channel) {
      const Float<16> f = span::channel<16>(w, channel);
      for (int k = 0; k < 16; ++k) {
        const Vec4f r = target.read(k, 1);
        const float expected = channel == 0 ? r.x : channel == 1 ? r.y : channel == 2 ? r.z : r.w;
        EXPECT_EQ(std::bit_cast<uint32_t>(f[k]), std::bit_cast<uint32_t>(expected))
            << "byte " << v + k << ", channel " << channel;
      }
    }
  }
}

// The spans' D32F depth words are DepthStencilTarget::encodeDepth's: the
// clamp to [0, 1] (NaN and -0 to +0), then the float's bits.
template <int N> void expectDepthWordsOfTheTarget(const std::vector<float>& inputs) {
  const DepthStencilTarget ds(1, 1, DepthFormat::D32_Float);
  for (size_t i = 0; i < inputs.size(); i += N) {
    Float<N> z;
    for (int k = 0; k < N; ++k) z.set(k, inputs[std::min(i + size_t(k), inputs.size() - 1)]);
    const typename span::Lanes<N>::Words words = span::floatDepthWords<N>(z);
    for (int k = 0; k < N; ++k) {
      ASSERT_EQ(words[k], ds.encodeDepth(z[k])) << "N = " << N << ", z = " << z[k] << " (bits 0x" << std::hex
                                                << std::bit_cast<uint32_t>(z[k]) << ")";
    }
  }
}

TEST(SpanLanes, FloatDepthWordsAreTheTargetsEncoding) {
  const std::vector<float> inputs = conversionInputs();
  expectDepthWordsOfTheTarget<8>(inputs);
  expectDepthWordsOfTheTarget<16>(inputs);
}

}  // namespace
}  // namespace tessera::output
