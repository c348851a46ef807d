// The benchmark workloads against the llvmpipe reference images (tests/data/peer/, copied from
// shared/peer/reference/): W1 and W2 must match every pixel, W3 and W4 within PSNR 40 dB plus W3's
// tolerance and horizon band and W4's centre-pixel check of WORKLOADS.md. One full-size frame per workload:
// the reference path takes seconds for W4.
#include "bench/workloads.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/core/error.hpp>
#include <tessera/image/diff.hpp>
#include <tessera/image/image.hpp>
#include <tessera/image/png.hpp>
#include <tessera/texture/texture.hpp>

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
  EXPECT_EQ(workloadIds(), (std::vector<std::string>{"W1", "W2", "W3", "W4", "W4-MSAA4"}));
  const auto msaa = makeWorkload("W4-MSAA4", {64, 36, 8, 16});
  ASSERT_NE(msaa, nullptr);
  EXPECT_EQ(msaa->name(), "triangles-1M-msaa4");
  EXPECT_EQ(msaa->color().samples(), 1);  // the resolved image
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

  const auto w3 = makeWorkload("W3", {64, 36});
  ASSERT_NE(w3, nullptr);
  EXPECT_EQ(w3->id(), "W3");
  EXPECT_EQ(w3->name(), "texture-trilinear");
  EXPECT_EQ(w3->unit(), "Mfrag/s");
  EXPECT_DOUBLE_EQ(w3->workPerFrame(), 2039000.0 * (64.0 * 36.0) / (1920.0 * 1080.0));
  EXPECT_DOUBLE_EQ(makeTexturedPlanes()->workPerFrame(), 2039000.0);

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

// W3's texture and mip chain are WORKLOADS.md's formulas, bit for bit.
TEST(Workloads, W3TextureAndMipChain) {
  const Texture texture = makeW3Texture();
  ASSERT_EQ(texture.levels(), 11);
  EXPECT_EQ(texture.width(10), 1);
  const std::span<const uint8_t> l0 = texture.levelData(0);
  for (int y : {0, 7, 8, 513, 1023}) {
    for (int x : {0, 9, 100, 1023}) {
      const uint8_t* p = &l0[(size_t(y) * 1024 + size_t(x)) * 4];
      EXPECT_EQ(p[0], (((x >> 3) ^ (y >> 3)) & 1) ? 230 : 40);
      EXPECT_EQ(p[1], (x * 7 + y * 13) & 255);
      EXPECT_EQ(p[2], (x ^ y) & 255);
      EXPECT_EQ(p[3], 255);
    }
  }
  for (int level = 1; level < 11; ++level) {
    const std::span<const uint8_t> a = texture.levelData(level - 1), b = texture.levelData(level);
    const int s = texture.width(level - 1), d = texture.width(level);
    for (int y = 0; y < d; y += 7) {
      for (int x = 0; x < d; x += 5) {
        for (int c = 0; c < 4; ++c) {
          const auto at = [&](int i, int j) { return int(a[(size_t(j) * s + size_t(i)) * 4 + c]); };
          const int sum =
              at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1);
          ASSERT_EQ(int(b[(size_t(y) * d + size_t(x)) * 4 + c]), sum >> 2) << level << " " << x << " " << y;
        }
      }
    }
  }
}

TEST(Workloads, W3MatchesLlvmpipe) {
  const auto workload = makeTexturedPlanes();
  workload->renderFrame();
  const Image8 got = imageOf(*workload);
  const Image8 expected = reference("W3");
  // llvmpipe filters RGBA8 with 8-bit fixed-point weights and one LOD per quad, tessera with float
  // weights (and also one LOD per quad, from coarse derivatives); shared/peer/README.md says an exact
  // trilinear matched llvmpipe within 3 per channel. Allowed: 3 per channel, exceeded by at most 0.5 %
  // of the pixels (measured: 0.24 %), none beyond 8 (measured: 6), PSNR >= 40 dB (measured: 51.5).
  constexpr int kTolerance = 3;
  const ImageDiff diff = compareImages(got, expected, kTolerance);
  std::printf("W3 vs llvmpipe: PSNR %.2f dB, max error %d, %lld pixels (%.3f %%) off by more than %d\n",
              diff.psnr, diff.maxError, static_cast<long long>(diff.pixelsOverTolerance),
              100.0 * diff.fractionOverTolerance(), kTolerance);
  EXPECT_GE(diff.psnr, 40.0);
  EXPECT_LE(diff.fractionOverTolerance(), 0.005) << "e.g.\n" << firstDifferences(got, expected, kTolerance);
  EXPECT_LE(diff.maxError, 8);

  // The horizon band of clear colour (26, 26, 38, 255) where the far plane clips both planes: rows
  // 531-548 across the whole image; rows 530 and 549 only in the outermost 10 columns on each side
  // (the planes' sides x = +-100); rows 529 and 550 nowhere.
  const auto isClear = [&](int x, int y) {
    const uint8_t* p = got.at(x, y);
    return p[0] == 26 && p[1] == 26 && p[2] == 38 && p[3] == 255;
  };
  const auto clearCount = [&](int y, int x0, int x1) {
    int n = 0;
    for (int x = x0; x < x1; ++x) n += isClear(x, y) ? 1 : 0;
    return n;
  };
  for (int y = 531; y <= 548; ++y) EXPECT_EQ(clearCount(y, 0, 1920), 1920) << "row " << y;
  for (int y : {530, 549}) {
    EXPECT_EQ(clearCount(y, 0, 10), 10) << "row " << y;
    EXPECT_EQ(clearCount(y, 1910, 1920), 10) << "row " << y;
    EXPECT_EQ(clearCount(y, 10, 1910), 0) << "row " << y;
  }
  for (int y : {529, 550}) EXPECT_EQ(clearCount(y, 0, 1920), 0) << "row " << y;

  // WORKLOADS.md: 2,039,000 fragments (llvmpipe's occlusion query), no overdraw.
  const PipelineStats& stats = workload->stats();
  EXPECT_NEAR(double(stats.fragmentsPassed), 2039000.0, 200.0);
  EXPECT_EQ(stats.depthFailed, 0u);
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
