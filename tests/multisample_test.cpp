// Multisampling (R12, part): coverage at the standard sample positions with
// the top-left rule, depth and stencil per sample, the shader once per pixel,
// resolve by averaging; checked against sample positions evaluated here
// independently in double precision.
#include <array>
#include <string>

#include <gtest/gtest.h>

#include <tessera/tessera.hpp>

#include "render_test_util.hpp"

namespace tessera {
namespace {

using test::ConstantColorFs;
using test::imageToClip;
using test::PassThroughVs;

constexpr int kSampleCounts[] = {1, 2, 4, 8, 16};
constexpr int kSize = 32;

struct Targets {
  explicit Targets(int samples, DepthFormat depthFormat = DepthFormat::D24_UNorm_S8_UInt)
      : color(kSize, kSize, ColorFormat::RGBA8_UNorm, samples), depth(kSize, kSize, depthFormat, samples) {
    color.clear({0, 0, 0, 0});
    depth.clear(1.0f, 0);
  }
  Framebuffer fb() { return {{&color}, &depth}; }
  ColorTarget color;
  DepthStencilTarget depth;
};

// The image-space polygon x < edgeX (a rectangle split in two triangles, CCW as seen in OpenGL).
std::vector<Vec4f> leftOf(double edgeX, float z = 0.0f) {
  const Vec4f a = imageToClip(-4, -4, kSize, kSize, z), b = imageToClip(edgeX, -4, kSize, kSize, z);
  const Vec4f c = imageToClip(edgeX, kSize + 4, kSize, kSize, z),
              d = imageToClip(-4, kSize + 4, kSize, kSize, z);
  return {a, d, c, a, c, b};
}

// The resolved 8-bit value of n covered samples out of N of a white-on-black target.
int resolvedByte(int covered, int samples) {
  const float mean = float(covered) / float(samples);
  return int(std::floor(mean * 255.0f + 0.5f));
}

TEST(Multisample, StandardPositionsAreTheDirect3DAndVulkanPattern) {
  // Spot checks against the published tables (in 1/16 pixel from the centre).
  EXPECT_EQ(standardSamplePositions(2)[0].x, 4);
  EXPECT_EQ(standardSamplePositions(4)[1].x, 6);
  EXPECT_EQ(standardSamplePositions(4)[1].y, -2);
  EXPECT_EQ(standardSamplePositions(8)[7].x, 7);
  EXPECT_EQ(standardSamplePositions(8)[7].y, -7);
  EXPECT_EQ(standardSamplePositions(16)[15].x, -7);
  EXPECT_EQ(standardSamplePositions(16)[15].y, -8);
  EXPECT_TRUE(standardSamplePositions(3).empty());
  for (const int n : kSampleCounts) {
    // Distinct positions, inside the pixel.
    const auto p = standardSamplePositions(n);
    ASSERT_EQ(int(p.size()), n);
    for (int i = 0; i < n; ++i) {
      EXPECT_GE(p[size_t(i)].x, -8);
      EXPECT_LE(p[size_t(i)].x, 7);
      for (int j = 0; j < i; ++j)
        EXPECT_FALSE(p[size_t(i)].x == p[size_t(j)].x && p[size_t(i)].y == p[size_t(j)].y);
    }
  }
}

TEST(Multisample, EdgeCoverageIsTheFractionOfSamplesInside) {
  for (const int n : kSampleCounts) {
    SCOPED_TRACE(std::to_string(n) + " samples");
    for (const double edge : {10.5 + 1.0 / 32, 10.5 - 3.0 / 32, 10.5 + 5.0 / 32}) {
      Targets t(n);
      Renderer r(1);
      PassThroughVs<> vs;
      ConstantColorFs fs;
      Framebuffer fb = t.fb();
      test::drawTriangleList(r, fb, {}, bindShaders(vs, fs), leftOf(edge));
      const std::vector<uint8_t> image = t.color.toRGBA8();
      for (int x = 8; x < 13; ++x) {
        // Sample s of pixel x lies at x + 0.5 + dx/16: inside when left of the edge.
        int covered = 0;
        for (const SampleOffset& o : standardSamplePositions(n)) covered += (x + 0.5 + o.x / 16.0) < edge;
        EXPECT_EQ(int(image[size_t(5 * kSize + x) * 4]), resolvedByte(covered, n))
            << "x " << x << " edge " << edge;
      }
    }
  }
}

TEST(Multisample, DiagonalCoverageMatchesAnIndependentSampleTest) {
  // A thin sliver: per sample, inside iff on the inner side of both long edges (evaluated in double).
  for (const int n : {4, 8, 16}) {
    SCOPED_TRACE(std::to_string(n) + " samples");
    Targets t(n);
    Renderer r(1);
    PassThroughVs<> vs;
    ConstantColorFs fs;
    Framebuffer fb = t.fb();
    // Multiples of 1/256, so that snapping to the sub-pixel grid does not move them.
    const double ax = 589 / 256.0, ay = 795 / 256.0, bx = 7603 / 256.0, by = 7141 / 256.0, cx = 999 / 256.0,
                 cy = 1587 / 256.0;
    test::drawTriangleList(r, fb, {}, bindShaders(vs, fs),
                           {imageToClip(ax, ay, kSize, kSize), imageToClip(cx, cy, kSize, kSize),
                            imageToClip(bx, by, kSize, kSize)});
    auto side = [](double x0, double y0, double x1, double y1, double px, double py) {
      return (x1 - x0) * (py - y0) - (y1 - y0) * (px - x0);
    };
    const std::vector<uint8_t> image = t.color.toRGBA8();
    int partial = 0;
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        int covered = 0;
        bool tie = false;
        for (const SampleOffset& o : standardSamplePositions(n)) {
          const double px = x + 0.5 + o.x / 16.0, py = y + 0.5 + o.y / 16.0;
          const double e0 = side(ax, ay, bx, by, px, py), e1 = side(bx, by, cx, cy, px, py),
                       e2 = side(cx, cy, ax, ay, px, py);
          tie = tie || e0 == 0 || e1 == 0 || e2 == 0;  // the fill rule's case: SharedEdges* covers it
          covered += (e0 > 0 && e1 > 0 && e2 > 0) || (e0 < 0 && e1 < 0 && e2 < 0);
        }
        if (tie) continue;
        partial += covered > 0 && covered < n;
        EXPECT_EQ(int(image[size_t(y * kSize + x) * 4]), resolvedByte(covered, n)) << x << "," << y;
      }
    }
    EXPECT_GT(partial, 20);  // the test exercises partly covered pixels
  }
}

TEST(Multisample, SharedEdgesCoverEverySampleExactlyOnce) {
  // A fan of triangles around an off-grid centre, counted per sample in the stencil.
  for (const int n : {4, 16}) {
    Targets t(n);
    Renderer r(1);
    PassThroughVs<> vs;
    ConstantColorFs fs;
    PipelineState s;
    s.stencil.enable = true;
    s.stencil.front.passOp = s.stencil.back.passOp = StencilOp::IncrementWrap;
    std::vector<Vec4f> tris;
    const double cx = 13.37, cy = 17.71;
    const double ring[][2] = {{-3, -3}, {12.2, -3}, {35, -3}, {35, 14.6},
                              {35, 35}, {9.9, 35},  {-3, 35}, {-3, 20.1}};
    for (int i = 0; i < 8; ++i) {
      const auto& a = ring[i];
      const auto& b = ring[(i + 1) % 8];
      tris.push_back(imageToClip(cx, cy, kSize, kSize));
      tris.push_back(imageToClip(b[0], b[1], kSize, kSize));
      tris.push_back(imageToClip(a[0], a[1], kSize, kSize));
    }
    Framebuffer fb = t.fb();
    test::drawTriangleList(r, fb, s, bindShaders(vs, fs), tris);
    for (int sample = 0; sample < n; ++sample) {
      for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x)
          ASSERT_EQ(t.depth.stencil(x, y, sample), 1) << x << "," << y << " s" << sample;
      }
    }
  }
}

TEST(Multisample, DepthIsPerSampleSoDrawOrderDoesNotMatter) {
  // A near red half and a far green whole: the edge pixels mix by samples, whichever comes first.
  auto render = [](bool nearFirst) {
    Targets t(8);
    Renderer r(1);
    PassThroughVs<> vs;
    ConstantColorFs red{{1, 0, 0, 1}}, green{{0, 1, 0, 1}};
    PipelineState s;
    s.depth.testEnable = true;
    s.depth.compare = CompareOp::Less;
    Framebuffer fb = t.fb();
    const auto nearHalf = leftOf(16.5 + 1.0 / 32, -0.5f), farAll = leftOf(40, 0.5f);
    if (nearFirst) {
      test::drawTriangleList(r, fb, s, bindShaders(vs, red), nearHalf);
      test::drawTriangleList(r, fb, s, bindShaders(vs, green), farAll);
    } else {
      test::drawTriangleList(r, fb, s, bindShaders(vs, green), farAll);
      test::drawTriangleList(r, fb, s, bindShaders(vs, red), nearHalf);
    }
    return t.color.toRGBA8();
  };
  const auto a = render(true), b = render(false);
  EXPECT_TRUE(a == b);
  const uint8_t* edge = &a[size_t(5 * kSize + 16) * 4];
  // Pixel 16: samples at 16.5 + dx/16 < 16.53125 (dx <= 0) are red: 4 of 8.
  EXPECT_EQ(int(edge[0]), resolvedByte(4, 8));
  EXPECT_EQ(int(edge[1]), resolvedByte(4, 8));
}

TEST(Multisample, BlendingIsPerSample) {
  // Two 50% layers over black on a pixel whose samples the second covers only half of.
  Targets t(4);
  Renderer r(1);
  PassThroughVs<> vs;
  ConstantColorFs fs{{1, 1, 1, 0.5f}};
  PipelineState s;
  BlendTargetState& b = s.blend.targets[0];
  b.enable = true;
  b.srcColor = b.srcAlpha = BlendFactor::SrcAlpha;
  b.dstColor = b.dstAlpha = BlendFactor::OneMinusSrcAlpha;
  Framebuffer fb = t.fb();
  test::drawTriangleList(r, fb, s, bindShaders(vs, fs), leftOf(40));
  test::drawTriangleList(r, fb, s, bindShaders(vs, fs), leftOf(10.5 + 1.0 / 32));
  // Per sample: one layer stores round(0.5 * 255) = 128; two store round((0.5 + 0.5 * 128/255) * 255).
  auto store = [](float c) { return std::floor(c * 255.0f + 0.5f); };
  const float once = store(0.5f), twice = store(0.5f + 0.5f * (once / 255.0f));
  EXPECT_EQ(twice, 192.0f);
  // Pixel 10 has 2 of its 4 samples under both layers (x offsets -2, -6), the others under one.
  EXPECT_EQ(t.color.readSample(10, 5, 0).x, twice / 255.0f);
  EXPECT_EQ(t.color.readSample(10, 5, 1).x, once / 255.0f);
  EXPECT_EQ(int(t.color.toRGBA8()[size_t(5 * kSize + 10) * 4]),
            int(store((2 * (once / 255.0f) + 2 * (twice / 255.0f)) / 4.0f)));
  EXPECT_EQ(int(t.color.toRGBA8()[size_t(5 * kSize + 3) * 4]), 192);
}

TEST(Multisample, ShaderRunsOncePerPixel) {
  Targets t(16);
  Renderer r(1);
  PassThroughVs<> vs;
  ConstantColorFs fs;
  Framebuffer fb = t.fb();
  // One triangle over the whole target: 16 samples per pixel, one shader invocation.
  test::drawTriangleList(r, fb, {}, bindShaders(vs, fs),
                         {imageToClip(-4, -4, kSize, kSize), imageToClip(-4, 80, kSize, kSize),
                          imageToClip(80, -4, kSize, kSize)});
  EXPECT_EQ(r.stats().fragmentsShaded, uint64_t(kSize * kSize));
}

TEST(Multisample, LinesCoverEverySampleOfTheirPixels) {
  Targets t(4);
  Renderer r(1);
  PassThroughVs<> vs;
  ConstantColorFs fs;
  PipelineState s;
  s.topology = Topology::LineList;
  Framebuffer fb = t.fb();
  test::drawArrays(r, fb, s, bindShaders(vs, fs),
                   {imageToClip(2, 8.5, kSize, kSize), imageToClip(30, 8.5, kSize, kSize)});
  for (int sample = 0; sample < 4; ++sample) EXPECT_EQ(t.color.readSample(10, 8, sample).x, 1.0f);
  EXPECT_EQ(t.color.toRGBA8()[size_t(8 * kSize + 10) * 4], 255);
}

TEST(Multisample, ImageIsTheSameAtEveryThreadCountAndOnBothPaths) {
  auto render = [](int threads, RenderPath path) {
    Targets t(4, DepthFormat::D32_Float);
    Renderer r(threads);
    r.setPath(path);
    PassThroughVs<4> vs;
    test::VaryingColorFs fs;
    PipelineState s;
    s.depth.testEnable = true;
    std::vector<Vec4f> pos, col;
    uint32_t seed = 7;
    auto next = [&]() {
      seed = seed * 1664525u + 1013904223u;
      return float(seed >> 8) / float(1 << 24);
    };
    for (int i = 0; i < 600; ++i) {
      pos.push_back({next() * 2.4f - 1.2f, next() * 2.4f - 1.2f, next() * 2 - 1, 1});
      col.push_back({next(), next(), next(), 1});
    }
    Framebuffer fb = t.fb();
    test::drawTriangleList(r, fb, s, bindShaders(vs, fs), pos, {col});
    return std::make_pair(t.color.toRGBA8(), r.stats().toString());
  };
  const auto reference = render(1, RenderPath::Reference);
  for (const int threads : {1, 2, 3, 8}) {
    const auto f = render(threads, RenderPath::Fast);
    EXPECT_TRUE(f.first == reference.first) << threads << " threads";
  }
}

TEST(Multisample, BadSampleCountsAndMismatchesAreRefused) {
  EXPECT_THROW(ColorTarget(8, 8, ColorFormat::RGBA8_UNorm, 3), Error);
  EXPECT_THROW(DepthStencilTarget(8, 8, DepthFormat::D32_Float, 32), Error);
  ColorTarget c4(8, 8, ColorFormat::RGBA8_UNorm, 4);
  DepthStencilTarget d1(8, 8);
  Renderer r(1);
  PassThroughVs<> vs;
  ConstantColorFs fs;
  try {
    test::drawTriangleList(r, {{&c4}, &d1}, {}, bindShaders(vs, fs), leftOf(4));
    FAIL() << "expected a sample-count mismatch";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Mismatch);
    EXPECT_NE(std::string(e.what()).find("samples"), std::string::npos) << e.what();
  }
  ColorTarget wrong(8, 8, ColorFormat::RGBA8_UNorm, 2);
  EXPECT_THROW(c4.resolveTo(wrong), Error);
}

}  // namespace
}  // namespace tessera
