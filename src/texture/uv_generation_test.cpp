// Planar, spherical, cylindrical and box UV projections, at known points.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/core/error.hpp>
#include <tessera/texture/uv_generation.hpp>

namespace tessera {
namespace {

constexpr float kTol = 1e-6f;

void expectUv(const Vec2f& uv, float u, float v, const char* what) {
  EXPECT_NEAR(uv.x, u, kTol) << what;
  EXPECT_NEAR(uv.y, v, kTol) << what;
}

TEST(UvGeneration, PlanarWithFrameScaleAndOffset) {
  expectUv(planarUv(Vec3f{0.25f, 0.75f, 9.0f}), 0.25f, 0.75f, "default: (x, y), z dropped");
  UvFrame f;
  f.origin = {1, 2, 3};
  f.xAxis = {0, 0, 1};  // u along world z
  f.yAxis = {1, 0, 0};  // v along world x
  f.zAxis = {0, 1, 0};
  f.scale = {0.5f, -1.0f};
  f.offset = {0.0f, 1.0f};  // v flipped: v' = 1 - v
  expectUv(planarUv(Vec3f{1.25f, 7.0f, 4.0f}, f), 0.5f, 0.75f, "rotated frame, flipped v");
}

TEST(UvGeneration, SphericalKnownPointsPolesAndSeam) {
  expectUv(sphericalUv(Vec3f{1, 0, 0}), 0.5f, 0.5f, "+x");
  expectUv(sphericalUv(Vec3f{0, 0, 2}), 0.75f, 0.5f, "+z");
  expectUv(sphericalUv(Vec3f{0, 0, -3}), 0.25f, 0.5f, "-z");
  expectUv(sphericalUv(Vec3f{0, 5, 0}), 0.5f, 1.0f, "+y pole: u = 0.5");
  expectUv(sphericalUv(Vec3f{0, -5, 0}), 0.5f, 0.0f, "-y pole");
  expectUv(sphericalUv(Vec3f{-0.0f, 1, -0.0f}), 0.5f, 1.0f, "pole with negative zeros");
  expectUv(sphericalUv(Vec3f{0, 0, 0}), 0.5f, 0.5f, "centre");
  // 45 degrees up: v = 0.5 + (pi/4) / pi = 0.75.
  expectUv(sphericalUv(Vec3f{1, 1, 0}), 0.5f, 0.75f, "45 degrees up");
  // The seam on -x: u = 1 from the +z side, u = 0 from the -z side, and exactly on it u = 1 (also for
  // z = -0, which the frame's dot product turns into +0).
  EXPECT_NEAR(sphericalUv(Vec3f{-1, 0, 0.0f}).x, 1.0f, kTol);
  EXPECT_NEAR(sphericalUv(Vec3f{-1, 0, -0.0f}).x, 1.0f, kTol);
  EXPECT_GT(sphericalUv(Vec3f{-1, 0, 1e-4f}).x, 0.9999f);
  EXPECT_LT(sphericalUv(Vec3f{-1, 0, -1e-4f}).x, 1e-4f);
  // Radius does not matter; a moved origin does.
  UvFrame f;
  f.origin = {10, 10, 10};
  expectUv(sphericalUv(Vec3f{10, 10, 12}, f), 0.75f, 0.5f, "moved origin");
}

TEST(UvGeneration, CylindricalKnownPoints) {
  expectUv(cylindricalUv(Vec3f{2, 0.3f, 0}), 0.5f, 0.3f, "+x");
  expectUv(cylindricalUv(Vec3f{0, -4, 1}), 0.75f, -4.0f, "+z");
  expectUv(cylindricalUv(Vec3f{0, 7, 0}), 0.5f, 7.0f, "on the axis: u = 0.5");
  EXPECT_NEAR(cylindricalUv(Vec3f{-1, 0, 1e-4f}).x, 1.0f, 1e-4f);
}

TEST(UvGeneration, BoxPicksTheFaceTheNormalPointsTo) {
  const Vec3f p{0.1f, 0.2f, 0.3f};
  expectUv(boxUv(p, Vec3f{2, 1, 0}), -0.3f, 0.2f, "+x face");
  expectUv(boxUv(p, Vec3f{-1, 0, 0.5f}), 0.3f, 0.2f, "-x face");
  expectUv(boxUv(p, Vec3f{0, 1, 0}), 0.1f, -0.3f, "+y face");
  expectUv(boxUv(p, Vec3f{0, -1, 0}), 0.1f, 0.3f, "-y face");
  expectUv(boxUv(p, Vec3f{0, 0, 1}), 0.1f, 0.2f, "+z face");
  expectUv(boxUv(p, Vec3f{0, 0, -1}), -0.1f, 0.2f, "-z face");
  expectUv(boxUv(p, Vec3f{1, 1, 1}), -0.3f, 0.2f, "ties go to x");
  expectUv(boxUv(p, Vec3f{0, 1, -1}), 0.1f, -0.3f, "then y");
}

TEST(UvGeneration, LanesGiveTheFloatBits) {
  std::vector<Vec3f> pts;
  for (int i = 0; i < 64; ++i)
    pts.push_back({std::sin(i * 0.7f) * 3, std::cos(i * 1.3f) * 2, (i % 9) - 4.0f});
  pts[5] = {0, 3, 0};
  pts[6] = {-1, 0, 0};
  pts[7] = {0, 0, 0};
  const auto bits = [](float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
  };
  for (size_t base = 0; base < pts.size(); base += 8) {
    Vec3<Float<8>> p, n;
    for (int k = 0; k < 8; ++k) {
      p.x.set(k, pts[base + k].x);
      p.y.set(k, pts[base + k].y);
      p.z.set(k, pts[base + k].z);
      n.x.set(k, pts[base + k].z);
      n.y.set(k, pts[base + k].x);
      n.z.set(k, pts[base + k].y);
    }
    for (UvProjection proj :
         {UvProjection::Planar, UvProjection::Spherical, UvProjection::Cylindrical, UvProjection::Box}) {
      const Vec2<Float<8>> uv = projectUv(proj, p, n);
      for (int k = 0; k < 8; ++k) {
        const Vec3f q = pts[base + k];
        const Vec2f s = projectUv(proj, q, Vec3f{q.z, q.x, q.y});
        ASSERT_EQ(bits(uv.x[k]), bits(s.x));
        ASSERT_EQ(bits(uv.y[k]), bits(s.y));
      }
    }
  }
}

TEST(UvGeneration, FillsArraysAndFitsFrames) {
  const std::vector<Vec3f> pos = {{0, 0, 0}, {2, 1, 0}, {1, 4, -1}};
  UvFrame f = fitUvFrame(UvProjection::Planar, pos);
  std::vector<Vec2f> uv = generateUvs(UvProjection::Planar, pos, f);
  ASSERT_EQ(uv.size(), 3u);
  expectUv(uv[0], 0.0f, 0.0f, "min corner");
  expectUv(uv[1], 0.5f, 0.25f, "scaled by the largest extent (4)");
  expectUv(uv[2], 0.25f, 1.0f, "top");
  f = fitUvFrame(UvProjection::Cylindrical, pos);
  uv = generateUvs(UvProjection::Cylindrical, pos, f);
  EXPECT_NEAR(uv[0].y, 0.0f, kTol);
  EXPECT_NEAR(uv[2].y, 1.0f, kTol);

  // Interleaved: position (3 floats), normal (3), uv (2) per vertex.
  struct Vertex {
    float p[3], n[3], uv[2];
  };
  std::vector<Vertex> verts = {{{0.1f, 0.2f, 0.3f}, {0, 0, -1}, {9, 9}}, {{1, 2, 3}, {0, 1, 0}, {9, 9}}};
  generateUvs(UvProjection::Box, verts.size(), &verts[0].p, sizeof(Vertex), &verts[0].n, sizeof(Vertex),
              &verts[0].uv, sizeof(Vertex));
  EXPECT_NEAR(verts[0].uv[0], -0.1f, kTol);
  EXPECT_NEAR(verts[0].uv[1], 0.2f, kTol);
  EXPECT_NEAR(verts[1].uv[0], 1.0f, kTol);
  EXPECT_NEAR(verts[1].uv[1], -3.0f, kTol);

  std::vector<Vec2f> wrong(2);
  EXPECT_THROW(generateUvs(UvProjection::Planar, pos, {}, wrong), Error);
  std::vector<Vec2f> right(3);
  EXPECT_THROW(generateUvs(UvProjection::Box, pos, {}, right), Error);
  EXPECT_THROW(generateUvs(UvProjection::Box, 1, &verts[0].p, 0, nullptr, 0, &verts[0].uv, 0), Error);
}

}  // namespace
}  // namespace tessera
