// compareImages / diffHeatMap against values worked out by hand.
#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include <tessera/core/error.hpp>
#include <tessera/image/diff.hpp>

namespace tessera {
namespace {

void setPixel(Image8& img, int x, int y, uint8_t r, uint8_t g, uint8_t b, uint8_t a) {
  uint8_t* p = img.at(x, y);
  p[0] = r;
  p[1] = g;
  p[2] = b;
  p[3] = a;
}

TEST(CompareImages, IdenticalImagesHaveInfinitePsnrAndNoError) {
  Image8 a(5, 4);
  a.fill(10, 20, 30, 40);
  const ImageDiff d = compareImages(a, a);
  EXPECT_TRUE(std::isinf(d.psnr));
  EXPECT_GT(d.psnr, 0);
  EXPECT_EQ(d.maxError, 0);
  EXPECT_EQ(d.maxErrorPerChannel, (std::array<int, 4>{0, 0, 0, 0}));
  EXPECT_EQ(d.pixelsOverTolerance, 0);
  EXPECT_EQ(d.pixelCount, 20);
  EXPECT_TRUE(d.identical());
}

TEST(CompareImages, OneChannelOffByTenInTwoPixels) {
  // 8 samples, one differs by 10: MSE = 100 / 8 = 12.5, PSNR = 10 log10(65025 / 12.5) = 37.1617 dB.
  Image8 a(2, 1), b(2, 1);
  setPixel(b, 1, 0, 10, 0, 0, 0);
  const ImageDiff d = compareImages(a, b);
  EXPECT_NEAR(d.psnr, 37.16170347859854, 1e-9);
  EXPECT_EQ(d.maxError, 10);
  EXPECT_EQ(d.maxErrorPerChannel, (std::array<int, 4>{10, 0, 0, 0}));
  EXPECT_EQ(d.pixelsOverTolerance, 1);
  EXPECT_EQ(d.pixelCount, 2);
  EXPECT_DOUBLE_EQ(d.fractionOverTolerance(), 0.5);
  EXPECT_FALSE(d.identical());
  // Symmetric in a and b.
  EXPECT_DOUBLE_EQ(compareImages(b, a).psnr, d.psnr);
}

TEST(CompareImages, PsnrCountsAllFourChannelsIncludingAlpha) {
  // Differences 3 (R), 4 (G) in one pixel and 12 (A, downwards) in another of
  // four: MSE = (9 + 16 + 144) / 16, PSNR = 37.8931 dB.
  Image8 a(2, 2), b(2, 2);
  a.fill(100, 100, 100, 100);
  b.fill(100, 100, 100, 100);
  setPixel(b, 0, 0, 103, 96, 100, 100);
  setPixel(b, 1, 1, 100, 100, 100, 88);
  const ImageDiff d = compareImages(a, b, 3);
  EXPECT_NEAR(d.psnr, 37.89313638910161, 1e-9);
  EXPECT_EQ(d.maxError, 12);
  EXPECT_EQ(d.maxErrorPerChannel, (std::array<int, 4>{3, 4, 0, 12}));
  EXPECT_EQ(d.pixelsOverTolerance, 2);  // 4 > 3 and 12 > 3
}

TEST(CompareImages, ToleranceIsInclusive) {
  Image8 a(4, 1), b(4, 1);
  setPixel(b, 0, 0, 1, 0, 0, 0);
  setPixel(b, 1, 0, 0, 5, 0, 0);
  setPixel(b, 2, 0, 0, 0, 9, 0);
  EXPECT_EQ(compareImages(a, b, 0).pixelsOverTolerance, 3);
  EXPECT_EQ(compareImages(a, b, 1).pixelsOverTolerance, 2);
  EXPECT_EQ(compareImages(a, b, 5).pixelsOverTolerance, 1);
  EXPECT_EQ(compareImages(a, b, 9).pixelsOverTolerance, 0);
}

TEST(CompareImages, BlackVersusWhiteIsZeroDecibels) {
  Image8 a(3, 3), b(3, 3);
  a.fill(0, 0, 0, 0);
  b.fill(255, 255, 255, 255);
  const ImageDiff d = compareImages(a, b, 254);
  EXPECT_NEAR(d.psnr, 0.0, 1e-12);
  EXPECT_EQ(d.maxError, 255);
  EXPECT_EQ(d.pixelsOverTolerance, 9);
}

TEST(CompareImages, EmptyImagesAreIdentical) {
  const ImageDiff d = compareImages(Image8{}, Image8{});
  EXPECT_TRUE(std::isinf(d.psnr));
  EXPECT_EQ(d.pixelCount, 0);
  EXPECT_EQ(d.fractionOverTolerance(), 0.0);
}

TEST(CompareImages, SizeMismatchNamesBothSizes) {
  try {
    compareImages(Image8(2, 3), Image8(3, 2));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Mismatch);
    EXPECT_NE(std::string(e.what()).find("2x3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3x2"), std::string::npos) << e.what();
  }
}

TEST(CompareImages, ToleranceOutOfRangeIsRefused) {
  const Image8 a(1, 1);
  for (int tolerance : {-1, 256}) {
    try {
      compareImages(a, a, tolerance);
      FAIL() << tolerance;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    }
  }
}

TEST(CompareImages, InconsistentImageIsRefused) {
  Image8 a(2, 2), b(2, 2);
  b.rgba.resize(3);
  EXPECT_THROW(compareImages(a, b), Error);
}

TEST(HeatMap, BlackWhereEqualRampElsewhere) {
  Image8 a(4, 1), b(4, 1);
  a.fill(50, 50, 50, 255);
  b.fill(50, 50, 50, 255);
  setPixel(b, 1, 0, 51, 50, 50, 255);   // error 1
  setPixel(b, 2, 0, 50, 50, 250, 255);  // error 200 in blue
  setPixel(b, 3, 0, 50, 50, 50, 0);     // error 255 in alpha only
  const Image8 map = diffHeatMap(a, b);
  ASSERT_EQ(map.width, 4);
  ASSERT_EQ(map.height, 1);
  auto colour = [&](int x) {
    return std::array<uint8_t, 4>{map.at(x, 0)[0], map.at(x, 0)[1], map.at(x, 0)[2], map.at(x, 0)[3]};
  };
  EXPECT_EQ(colour(0), (std::array<uint8_t, 4>{0, 0, 0, 255}));
  EXPECT_EQ(colour(1), heatMapColour(1));
  EXPECT_EQ(colour(2), heatMapColour(200));
  EXPECT_EQ(colour(3), (std::array<uint8_t, 4>{255, 0, 0, 255}));
}

TEST(HeatMap, RampEndsAndVisibility) {
  EXPECT_EQ(heatMapColour(0), (std::array<uint8_t, 4>{0, 0, 0, 255}));
  EXPECT_EQ(heatMapColour(255), (std::array<uint8_t, 4>{255, 0, 0, 255}));
  EXPECT_EQ(heatMapColour(15), (std::array<uint8_t, 4>{0, 255, 0, 255}));  // log2(16) / 8 = 0.5: green
  // Error 1 is already bright (blue rising to cyan), never near-black.
  const auto one = heatMapColour(1);
  EXPECT_EQ(one[2], 255);
  EXPECT_GT(one[1], 100);
  EXPECT_EQ(one[0], 0);
  // Every error level is opaque and not black, and red never falls as the error grows.
  std::set<std::array<uint8_t, 4>> seen;
  int lastRed = 0;
  for (int e = 1; e <= 255; ++e) {
    const auto c = heatMapColour(e);
    EXPECT_EQ(c[3], 255);
    EXPECT_GT(c[0] + c[1] + c[2], 200) << e;
    EXPECT_GE(c[0], lastRed) << e;
    lastRed = c[0];
    seen.insert(c);
  }
  EXPECT_GT(seen.size(), 100u);  // a ramp, not a handful of bands
}

TEST(HeatMap, SizeMismatchThrows) { EXPECT_THROW(diffHeatMap(Image8(1, 1), Image8(1, 2)), Error); }

}  // namespace
}  // namespace tessera
