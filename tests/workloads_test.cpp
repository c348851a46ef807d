// The benchmark workloads against the llvmpipe reference images (tests/data/peer/, copied from
// shared/peer/reference/): W1 and W2 must match every pixel, W4 within PSNR 40 dB plus the centre-pixel
// check of WORKLOADS.md. One full-size frame per workload: the reference path takes seconds for W4.
#include "bench/workloads.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/core/error.hpp>
#include <tessera/image/diff.hpp>
#include <tessera/image/image.hpp>
#include <tessera/image/png.hpp>

namespace tessera::bench {
namespace {

Image8 imageOf(const Workload& workload) {
  Image8 image;
  image.width = workload.width();
  image.height = workload.height();
  image.rgba = workload.color().toRGBA8();
  return image;
}

Image8 reference(const std::string& id) {
  return readPng(std::string(TESSERA_TEST_DATA_DIR) + "/peer/" + id + ".png");
}

// The first few pixels that differ from `expected`, for a failure message that says where and what.
std::string firstDifferences(const Image8& got, const Image8& expected, int tolerance = 0, int limit = 8) {
  std::string out;
  int shown = 0;
  for (int y = 0; y < got.height && shown < limit; ++y) {
    for (int x = 0; x < got.width && shown < limit; ++x) {
      const uint8_t* g = got.at(x, y);
      const uint8_t* e = expected.at(x, y);
      bool differs = false;
      for (int c = 0; c < 4; ++c) differs |= std::abs(int(g[c]) - int(e[c])) > tolerance;
      if (!differs) continue;
      out += "  (" + std::to_string(x) + ", " + std::to_string(y) + ") got (" + std::to_string(g[0]) + ", " +
             std::to_string(g[1]) + ", " + std::to_string(g[2]) + ", " + std::to_string(g[3]) +
             ") expected (" + std::to_string(e[0]) + ", " + std::to_string(e[1]) + ", " +
             std::to_string(e[2]) + ", " + std::to_string(e[3]) + ")\n";
      ++shown;
    }
  }
  return out;
}

void expectEveryPixel(const Image8& image, uint8_t r, uint8_t g, uint8_t b, uint8_t a) {
  Image8 expected(image.width, image.height);
  expected.fill(r, g, b, a);
  const ImageDiff diff = compareImages(image, expected, 0);
  EXPECT_TRUE(diff.identical()) << diff.pixelsOverTolerance << " pixels differ, e.g.\n"
                                << firstDifferences(image, expected);
}

TEST(Workloads, IdsAndWorkCounts) {
  EXPECT_EQ(workloadIds(), (std::vector<std::string>{"W1", "W2", "W4"}));
  EXPECT_EQ(makeWorkload("W3"), nullptr);
  EXPECT_EQ(makeWorkload("W5"), nullptr);
  EXPECT_EQ(makeWorkload("w1"), nullptr);

  const auto w1 = makeWorkload("W1", {64, 36});
  ASSERT_NE(w1, nullptr);
  EXPECT_EQ(w1->id(), "W1");
  EXPECT_EQ(w1->name(), "overdraw-opaque");
  EXPECT_EQ(w1->unit(), "Mfrag/s");
  EXPECT_EQ(w1->workPerFrame(), 16.0 * 64 * 36);
  EXPECT_EQ(w1->width(), 64);
  EXPECT_EQ(w1->height(), 36);

  const auto w2 = makeWorkload("W2", {64, 36});
  EXPECT_EQ(w2->name(), "overdraw-blend");
  EXPECT_EQ(w2->workPerFrame(), 16.0 * 64 * 36);

  const auto w4 = makeWorkload("W4", {64, 36, 8, 16});
  EXPECT_EQ(w4->name(), "triangles-1M");
  EXPECT_EQ(w4->unit(), "Mtri/s");
  EXPECT_EQ(w4->workPerFrame(), 2.0 * 8 * 16);

  EXPECT_THROW(makeTriangles1M(64, 36, 0, 16), Error);
  EXPECT_THROW(makeOverdrawOpaque(0, 36), Error);
}

// The small versions check the same pixel values in a fraction of the time, so that a failure of the
// full-size tests below can be told apart from a size-dependent one.
TEST(Workloads, SmallOverdrawImages) {
  const auto w1 = makeOverdrawOpaque(64, 36);
  w1->renderFrame();
  expectEveryPixel(imageOf(*w1), 0, 128, 255, 255);
  const auto w2 = makeOverdrawBlend(64, 36);
  w2->renderFrame();
  expectEveryPixel(imageOf(*w2), 44, 126, 209, 65);
  // Rendering again gives the same frame: every frame starts with a clear.
  w2->renderFrame();
  expectEveryPixel(imageOf(*w2), 44, 126, 209, 65);
}

TEST(Workloads, W1MatchesLlvmpipeExactly) {
  const auto workload = makeOverdrawOpaque();
  workload->renderFrame();
  const Image8 got = imageOf(*workload);
  const Image8 expected = reference("W1");
  const ImageDiff diff = compareImages(got, expected, 0);
  EXPECT_TRUE(diff.identical()) << diff.pixelsOverTolerance << " pixels differ, max error " << diff.maxError
                                << ", e.g.\n"
                                << firstDifferences(got, expected);
  // Quad 0 is nearest and drawn first: all of it passes, all of the 15 others fail the depth test.
  const PipelineStats& stats = workload->stats();
  EXPECT_EQ(stats.fragmentsPassed, 1920u * 1080u);
  EXPECT_EQ(stats.depthFailed, 15u * 1920u * 1080u);
  EXPECT_EQ(stats.primitivesAssembled, 32u);
}

TEST(Workloads, W2MatchesLlvmpipeExactly) {
  const auto workload = makeOverdrawBlend();
  workload->renderFrame();
  const Image8 got = imageOf(*workload);
  const Image8 expected = reference("W2");
  const ImageDiff diff = compareImages(got, expected, 0);
  EXPECT_TRUE(diff.identical()) << diff.pixelsOverTolerance << " pixels differ, max error " << diff.maxError
                                << ", e.g.\n"
                                << firstDifferences(got, expected);
  EXPECT_EQ(workload->stats().fragmentsPassed, 16u * 1920u * 1080u);
}

TEST(Workloads, W4MatchesLlvmpipeWithinPsnr40) {
  const auto workload = makeTriangles1M();
  workload->renderFrame();
  const Image8 got = imageOf(*workload);
  const Image8 expected = reference("W4");
  // Sub-pixel differences at the silhouette and the last bits of the shading (llvmpipe's pow and
  // normalize are its own) may differ; PSNR 40 dB allows an RMS error of 2.55 over the image.
  const ImageDiff diff = compareImages(got, expected, 1);
  EXPECT_GE(diff.psnr, 40.0) << "max error " << diff.maxError << ", " << diff.pixelsOverTolerance
                             << " pixels differ by more than 1, e.g.\n"
                             << firstDifferences(got, expected, 1);
  std::printf("W4 vs llvmpipe: PSNR %.2f dB, max error %d, %lld pixels off by more than 1\n", diff.psnr,
              diff.maxError, static_cast<long long>(diff.pixelsOverTolerance));

  // WORKLOADS.md's check: the four pixels around the image centre are within 1 of the analytic value.
  constexpr double kCentre[3] = {129.3, 50.3, 34.5};
  for (int y : {539, 540}) {
    for (int x : {959, 960}) {
      const uint8_t* p = got.at(x, y);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(double(p[c]), kCentre[c], 1.0) << "pixel (" << x << ", " << y << ") channel " << c;
      }
      EXPECT_EQ(p[3], 255) << "pixel (" << x << ", " << y << ")";
    }
  }

  const PipelineStats& stats = workload->stats();
  EXPECT_EQ(stats.primitivesAssembled, 1048576u);
  // llvmpipe's occlusion query counts 343,520 (WORKLOADS.md); the same snapping and fill rule give the
  // same silhouette, so only a handful of edge pixels may go the other way.
  EXPECT_NEAR(double(stats.fragmentsPassed), 343520.0, 343.0);
}

}  // namespace
}  // namespace tessera::bench
