#include "setup/triangle_cull.hpp"

#include <random>

#include <gtest/gtest.h>

#include "setup/triangle_setup.hpp"

namespace tessera::setup {
namespace {

constexpr int kLanes = 16;

// Triangles that put every decision of the front of setup on its edge: tiny
// ones around pixel centres (a bounding box that just holds or just misses a
// centre), degenerate ones (repeated or collinear vertices), large ones
// leaving the scissor, and perspective ones (w from 0.25 to 4).
struct Triangle {
  float v[3][4];
};

Triangle randomTriangle(std::mt19937& rng, const ViewportTransform& vp) {
  std::uniform_int_distribution<int> kind(0, 3), pixel(-4, 40), sub(0, 511);
  std::uniform_real_distribution<float> wide(-1.5f, 1.5f), depth(-1.0f, 1.0f), w(0.25f, 4.0f);
  Triangle t{};
  const int k = kind(rng);
  for (int i = 0; i < 3; ++i) {
    float x, y;
    if (k == 0 || k == 1) {
      // Image position (pixel + sub / 512, ...) back to NDC: near a centre, on the 1/512 grid.
      const float px = float(pixel(rng)) + float(sub(rng)) / 512.0f;
      const float py = float(pixel(rng)) + float(sub(rng)) / 512.0f;
      x = (px - vp.centerX) / vp.halfWidth;
      y = (vp.centerY - py) / vp.halfHeight;
      if (k == 1 && i == 2) {
        // Collinear with the first two, or a repeat of one of them.
        x = t.v[0][0] + (t.v[1][0] - t.v[0][0]) * float(sub(rng) % 3);
        y = t.v[0][1] + (t.v[1][1] - t.v[0][1]) * float(sub(rng) % 3);
      }
    } else {
      x = wide(rng), y = wide(rng);
    }
    const float cw = k == 3 ? w(rng) : 1.0f;
    t.v[i][0] = x * cw, t.v[i][1] = y * cw, t.v[i][2] = depth(rng) * cw, t.v[i][3] = cw;
  }
  return t;
}

TEST(TriangleCull, SixteenLanesDecideEveryTriangleAsSetupDoes) {
  std::mt19937 rng(20261215);
  int checked = 0, culled[3] = {};
  for (const CullMode cull : {CullMode::None, CullMode::Back, CullMode::Front, CullMode::FrontAndBack}) {
    for (const FrontFace front : {FrontFace::CounterClockwise, FrontFace::Clockwise}) {
      for (const int samples : {1, 4}) {
        for (const bool scissored : {false, true}) {
          TriangleSetupContext ctx;
          ctx.viewport = ViewportTransform(Viewport{0, 0, 36, 28, 0, 1}, Convention::OpenGL, 30);
          ctx.scissor = scissored ? PixelRect{3, 5, 30, 21} : PixelRect{0, 0, 36, 30};
          ctx.cullMode = cull;
          ctx.frontFace = front;
          ctx.samples = samples;
          for (int group = 0; group < 64; ++group) {
            Triangle tris[kLanes];
            ClipTriangles<kLanes> lanes;
            for (int g = 0; g < kLanes; ++g) {
              tris[g] = randomTriangle(rng, ctx.viewport);
              for (int i = 0; i < 3; ++i) {
                lanes.x[i].set(g, tris[g].v[i][0]), lanes.y[i].set(g, tris[g].v[i][1]);
                lanes.z[i].set(g, tris[g].v[i][2]), lanes.w[i].set(g, tris[g].v[i][3]);
              }
            }
            const SnappedTriangles<kLanes> s = snapTriangles(ctx, lanes);
            for (int g = 0; g < kLanes; ++g) {
              const float* v[3] = {tris[g].v[0], tris[g].v[1], tris[g].v[2]};
              TriangleSetup t;
              const SetupResult expected = setupTriangle(ctx, v, t);
              ASSERT_EQ(SetupResult(s.result[g]), expected) << "group " << group << " lane " << g;
              ++culled[int(expected)];
              ++checked;
              // The snapped vertices are toFixed of the window positions.
              for (int i = 0; i < 3; ++i) {
                const WindowPosition p = ctx.viewport.apply(v[i]);
                ASSERT_EQ(s.x[i][g], toFixed(p.x));
                ASSERT_EQ(s.y[i][g], toFixed(p.y));
              }
              if (expected != SetupResult::Ok) continue;
              EXPECT_EQ(s.frontFacing[g], t.frontFacing);
              EXPECT_EQ(s.x0[g], t.bounds.x0);
              EXPECT_EQ(s.y0[g], t.bounds.y0);
              EXPECT_EQ(s.x1[g], t.bounds.x1);
              EXPECT_EQ(s.y1[g], t.bounds.y1);
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 4 * 2 * 2 * 2 * 64 * kLanes);
  // Every outcome occurs often, so that each comparison above was made.
  for (const int n : culled) EXPECT_GT(n, checked / 20);
}

// The bounds keep exactly the pixels whose centre the bounding box holds:
// a box that starts 1/256 past a centre misses it; one that starts on it, or
// before it, holds it.
TEST(TriangleCull, BoundsHoldAPixelCentreExactlyWhenTheBoxReachesIt) {
  TriangleSetupContext ctx;
  ctx.viewport = ViewportTransform(Viewport{0, 0, 16, 16, 0, 1}, Convention::Direct3D, 16);
  ctx.scissor = PixelRect{0, 0, 16, 16};
  auto clipAt = [&](float px, float py, ClipTriangles<1>& c, int i) {
    c.x[i] = (px - 8.0f) / 8.0f, c.y[i] = (8.0f - py) / 8.0f, c.z[i] = 0.5f, c.w[i] = 1.0f;
  };
  // A thin triangle from x = 2.5 + d to x = 3.25, y around 4.5.
  for (const float d : {-1.0f / 256, 0.0f, 1.0f / 256}) {
    ClipTriangles<1> c;
    clipAt(2.5f + d, 4.0f, c, 0);
    clipAt(3.25f, 4.0f, c, 1);
    clipAt(2.5f + d, 5.0f, c, 2);
    const SnappedTriangles<1> s = snapTriangles(ctx, c);
    EXPECT_EQ(s.x0[0], d > 0 ? 3 : 2) << d;
    EXPECT_EQ(s.x1[0], 3) << d;
    EXPECT_EQ(SetupResult(s.result[0]), d > 0 ? SetupResult::CulledArea : SetupResult::Ok) << d;
  }
}

// A triangle whose bounds hold at most 2x2 pixel centres is culled exactly
// when it covers none of them by the rasterizer's test (TriangleSetup::covers,
// on the triangle completeSetup would give); larger bounds are kept.
TEST(TriangleCull, SmallBoundsAreCulledExactlyWhenTheTriangleCoversNoneOfTheirCentres) {
  std::mt19937 rng(20261225);
  TriangleSetupContext ctx;
  ctx.viewport = ViewportTransform(Viewport{0, 0, 36, 28, 0, 1}, Convention::OpenGL, 30);
  ctx.scissor = PixelRect{0, 0, 36, 30};
  // Vertices within a pixel or two of a point near a centre, on the 1/256 grid, some on the centres.
  std::uniform_int_distribution<int> pixel(2, 30), offset(-384, 384), snap(0, 3);
  int culledSmall = 0, keptSmall = 0, large = 0;
  for (int n = 0; n < 20000; ++n) {
    ClipTriangles<1> c;
    float v[3][4];
    const int cx = pixel(rng), cy = pixel(rng);
    for (int i = 0; i < 3; ++i) {
      int ox = offset(rng), oy = offset(rng);
      if (snap(rng) == 0) ox = ox / 256 * 256, oy = oy / 256 * 256;  // exactly on a centre's row or column
      const float px = float(cx) + 0.5f + float(ox) / 256.0f, py = float(cy) + 0.5f + float(oy) / 256.0f;
      v[i][0] = (px - ctx.viewport.centerX) / ctx.viewport.halfWidth;
      v[i][1] = (ctx.viewport.centerY - py) / ctx.viewport.halfHeight;
      v[i][2] = 0.0f, v[i][3] = 1.0f;
      c.x[i] = v[i][0], c.y[i] = v[i][1], c.z[i] = v[i][2], c.w[i] = v[i][3];
    }
    const SnappedTriangles<1> s = snapTriangles(ctx, c);
    const PixelRect r{s.x0[0], s.y0[0], s.x1[0], s.y1[0]};
    const int64_t area2 = (int64_t(s.x[1][0]) - s.x[0][0]) * (int64_t(s.y[2][0]) - s.y[0][0]) -
                          (int64_t(s.x[2][0]) - s.x[0][0]) * (int64_t(s.y[1][0]) - s.y[0][0]);
    if (area2 == 0 || r.x0 >= r.x1 || r.y0 >= r.y1) {
      EXPECT_EQ(SetupResult(s.result[0]), SetupResult::CulledArea);
      continue;
    }
    const float* vp[3] = {v[0], v[1], v[2]};
    TriangleSetup t;
    completeSetup(ctx, vp, snappedLane(s, 0), t);
    bool covered = false;
    for (int y = r.y0; y < r.y1; ++y) {
      for (int x = r.x0; x < r.x1; ++x) {
        int64_t e[3];
        for (int i = 0; i < 3; ++i)
          e[i] = t.edge(i, int64_t(x) * kSubpixelOne + kSubpixelOne / 2,
                        int64_t(y) * kSubpixelOne + kSubpixelOne / 2);
        covered = covered || t.covers(e);
      }
    }
    const bool small = r.x1 - r.x0 <= 2 && r.y1 - r.y0 <= 2;
    const SetupResult want = small && !covered ? SetupResult::CulledArea : SetupResult::Ok;
    ASSERT_EQ(SetupResult(s.result[0]), want)
        << "triangle " << n << ", bounds " << r.x0 << "," << r.y0 << " - " << r.x1 << "," << r.y1
        << (covered ? ", covered" : ", not covered");
    if (!small) {
      ++large;
    } else {
      ++(covered ? keptSmall : culledSmall);
    }
  }
  // Each case occurs often.
  EXPECT_GT(culledSmall, 1000);
  EXPECT_GT(keptSmall, 1000);
  EXPECT_GT(large, 1000);
}

}  // namespace
}  // namespace tessera::setup
