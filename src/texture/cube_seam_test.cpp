// Seamless cube-map filtering (OpenGL 4.6 section 8.13.1, TEXTURE_CUBE_MAP_SEAMLESS; Vulkan cube edge
// handling): exactly on an edge a linear lookup is the mean of both faces' edge texels; it is
// continuous across each of the 12 edges, with the right orientation along every edge (a texture
// whose texels hold their own centre directions); at the 8 corners the missing texel is the mean of
// the three faces; mip levels and depth comparison take the same path; point sampling is unaffected.
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/texture/sample.hpp>
#include <tessera/texture/sampler.hpp>
#include <tessera/texture/texture.hpp>

namespace tessera {
namespace {

// Per-face constants, powers of two so every mean of two is exact.
constexpr std::array<float, 6> kFaceValues = {1, 2, 4, 8, 16, 32};

Texture constantFaces(int size, TextureFormat format = TextureFormat::R32_Float, int levels = 1,
                      const std::array<float, 6>& values = kFaceValues) {
  Texture t = Texture::makeCube(format, size, levels);
  for (int l = 0; l < t.levels(); ++l)
    for (int f = 0; f < 6; ++f)
      for (int y = 0; y < t.width(l); ++y)
        for (int x = 0; x < t.width(l); ++x)
          t.setTexel(l, x, y, f, {values[size_t(f)] * float(l + 1), 0.0f, 0.0f, 1.0f});
  return t;
}

// OpenGL table 8.19 in double, independent of sample.hpp: face and (s, t) of a direction.
struct FaceCoord {
  int face;
  double s, t;
};
FaceCoord faceOf(const Vec3d& r) {
  const double ax = std::fabs(r.x), ay = std::fabs(r.y), az = std::fabs(r.z);
  double sc, tc, ma;
  int face;
  if (az >= ax && az >= ay) {
    face = r.z >= 0 ? 4 : 5;
    sc = r.z >= 0 ? r.x : -r.x;
    tc = -r.y;
    ma = az;
  } else if (ay >= ax) {
    face = r.y >= 0 ? 2 : 3;
    sc = r.x;
    tc = r.y >= 0 ? r.z : -r.z;
    ma = ay;
  } else {
    face = r.x >= 0 ? 0 : 1;
    sc = r.x >= 0 ? -r.z : r.z;
    tc = -r.y;
    ma = ax;
  }
  return {face, (sc / ma + 1) / 2, (tc / ma + 1) / 2};
}
// The direction of a face point (s, t), the inverse of faceOf.
Vec3d directionOf(int face, double s, double t) {
  const double sc = 2 * s - 1, tc = 2 * t - 1;
  switch (face) {
    case 0: return {1, -tc, -sc};
    case 1: return {-1, -tc, sc};
    case 2: return {sc, 1, tc};
    case 3: return {sc, -1, -tc};
    case 4: return {sc, -tc, 1};
    default: return {-sc, -tc, -1};
  }
}
Vec3d unit(const Vec3d& v) { return v / std::sqrt(dot(v, v)); }

// Each texel holds the unit direction of its own centre, so a correct lookup returns nearly the
// normalised lookup direction everywhere, across edges included.
Texture directionFaces(int size) {
  Texture t = Texture::makeCube(TextureFormat::RGBA32_Float, size);
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const Vec3d d = unit(directionOf(f, (x + 0.5) / size, (y + 0.5) / size));
        t.setTexel(0, x, y, f, {float(d.x), float(d.y), float(d.z), 1.0f});
      }
  return t;
}

float sampleAt(const Texture& t, const Sampler& s, const Vec3d& r, float lod = 0.0f) {
  return sampleLevel(t, s, Vec3f(r), lod).x;
}

// The 12 edges: faces (a, b) meeting where r[axisA] = signA and r[axisB] = signB; c is the free axis.
struct Edge {
  int axisA, signA, axisB, signB;
};
std::vector<Edge> allEdges() {
  std::vector<Edge> edges;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
      for (int sa : {-1, 1})
        for (int sb : {-1, 1}) edges.push_back({a, sa, b, sb});
  return edges;
}
int faceIndex(int axis, int sign) { return 2 * axis + (sign < 0 ? 1 : 0); }
// A point on the edge at parameter c in (-1, 1) of the free axis, pushed by `into` towards face A
// (into > 0) or face B (into < 0).
Vec3d edgePoint(const Edge& e, double c, double into) {
  Vec3d r;
  const int free = 3 - e.axisA - e.axisB;
  r[e.axisA] = e.signA * (1.0 + std::max(into, 0.0));
  r[e.axisB] = e.signB * (1.0 + std::max(-into, 0.0));
  r[free] = c;
  return r;
}
std::string name(const Edge& e) {
  return "edge " + std::to_string(faceIndex(e.axisA, e.signA)) + "|" +
         std::to_string(faceIndex(e.axisB, e.signB));
}

TEST(CubeSeams, OnAnEdgeLinearIsTheMeanOfBothFaces) {
  const Texture t = constantFaces(4);
  const Sampler bilinear = Sampler::bilinear();
  for (const Edge& e : allEdges()) {
    const float a = kFaceValues[size_t(faceIndex(e.axisA, e.signA))];
    const float b = kFaceValues[size_t(faceIndex(e.axisB, e.signB))];
    for (double c : {-0.5, 0.0, 0.25, 0.5}) {
      EXPECT_EQ(sampleAt(t, bilinear, edgePoint(e, c, 0.0)), (a + b) / 2) << name(e) << " at " << c;
    }
  }
}

TEST(CubeSeams, ContinuousAcrossEveryEdge) {
  const Texture t = constantFaces(4);
  const Sampler bilinear = Sampler::bilinear();
  for (const Edge& e : allEdges()) {
    const float a = kFaceValues[size_t(faceIndex(e.axisA, e.signA))];
    const float b = kFaceValues[size_t(faceIndex(e.axisB, e.signB))];
    for (double c : {-0.6, 0.1, 0.7}) {
      // 1e-4 of the face width to either side: on face A, then on face B; each sees both faces.
      const float sideA = sampleAt(t, bilinear, edgePoint(e, c, 1e-4));
      const float sideB = sampleAt(t, bilinear, edgePoint(e, c, -1e-4));
      EXPECT_NEAR(sideA, sideB, 1e-3 * std::fabs(b - a)) << name(e);
      EXPECT_NEAR(sideA, (a + b) / 2, 1e-3 * std::fabs(b - a)) << name(e);
    }
  }
}

TEST(CubeSeams, EdgeTexelsComeFromTheRightPlaceAlongEachEdge) {
  // Bilinear interpolation of the texel-centre directions stays within O(1/n) of the true direction:
  // measured worst 0.0145 at n = 16, near the corners, where the neighbour's edge texel lies a little
  // away from where the face's plane, extended by one texel, would put it (every GPU's seamless filter
  // has this kink). A neighbour read with its edge reversed or transposed would be off by up to ~1.
  constexpr int kSize = 16;
  const Texture t = directionFaces(kSize);
  const Sampler bilinear = Sampler::bilinear();
  double worst = 0.0;
  for (const Edge& e : allEdges()) {
    for (double c : {-0.93, -0.6, -0.2, 0.3, 0.75, 0.9}) {
      for (double into : {-0.05, -1e-3, 0.0, 1e-3, 0.05}) {
        const Vec3d r = edgePoint(e, c, into);
        const Vec4f got = sampleLevel(t, bilinear, Vec3f(r), 0.0f);
        const Vec3d want = unit(r);
        const double err = std::sqrt(dot(Vec3d(got.xyz()) - want, Vec3d(got.xyz()) - want));
        worst = std::max(worst, err);
        EXPECT_LT(err, 0.025) << name(e) << " c " << c << " into " << into;
      }
    }
  }
  EXPECT_GT(worst, 0.0);
}

TEST(CubeSeams, CornersAverageTheThreeFaces) {
  const Texture t = constantFaces(4);
  const Sampler bilinear = Sampler::bilinear();
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) {
        const double mean = (kFaceValues[size_t(faceIndex(0, sx))] + kFaceValues[size_t(faceIndex(1, sy))] +
                             kFaceValues[size_t(faceIndex(2, sz))]) /
                            3.0;
        const std::string at = std::to_string(sx) + "," + std::to_string(sy) + "," + std::to_string(sz);
        EXPECT_NEAR(sampleAt(t, bilinear, {double(sx), double(sy), double(sz)}), mean, 1e-5) << at;
        // Just off the corner, still nearly the same (continuity at the corner).
        EXPECT_NEAR(sampleAt(t, bilinear, {sx * 1.0, sy * 0.9999, sz * 0.9998}), mean, 0.01) << at;
      }
  // Equal faces give exactly that value, corners included (OpenGL's one requirement on the corner).
  const Texture same = constantFaces(4, TextureFormat::R32_Float, 1, {0.3f, 0.3f, 0.3f, 0.3f, 0.3f, 0.3f});
  EXPECT_EQ(sampleAt(same, bilinear, {1, 1, 1}), 0.3f);
  EXPECT_EQ(sampleAt(same, bilinear, {-1, 1, -1}), 0.3f);
}

TEST(CubeSeams, EveryMipLevelIsSeamless) {
  // Level l holds (l + 1) * the face value; an edge lookup between levels 1 and 2 blends both levels'
  // two-face means. Level 3 is 1 x 1: each face one texel, the neighbours still found.
  const Texture t = constantFaces(8, TextureFormat::R32_Float, 0);
  ASSERT_EQ(t.levels(), 4);
  const Sampler trilinear = Sampler::trilinear(AddressMode::Repeat);
  const Edge e{0, 1, 2, 1};  // +X | +Z
  const double mean = (kFaceValues[0] + kFaceValues[4]) / 2.0;
  EXPECT_NEAR(sampleAt(t, trilinear, edgePoint(e, 0.3, 0.0), 1.25f), mean * (2 + 0.25), 1e-5);
  EXPECT_NEAR(sampleAt(t, trilinear, edgePoint(e, 0.3, 0.0), 2.0f), mean * 3, 1e-5);
  // At 1 x 1 the footprint at (1, 0.3, 1) (on +Z: s = 1, t = 0.35) reaches +X across s = 1 and +Y
  // across t = 0, and its fourth tap is the +X / +Y / +Z corner: rows (+Y, corner) and (+Z, +X),
  // blended 0.15 : 0.85.
  const double x = 4 * kFaceValues[0], y = 4 * kFaceValues[2], z = 4 * kFaceValues[4];
  const double corner = (x + y + z) / 3;
  EXPECT_NEAR(sampleAt(t, trilinear, edgePoint(e, 0.3, 0.0), 3.0f),
              0.15 * (y + corner) / 2 + 0.85 * (z + x) / 2, 1e-4);
  EXPECT_NEAR(sampleAt(t, trilinear, {1, 1, 1}, 3.0f),
              4.0 * (kFaceValues[0] + kFaceValues[2] + kFaceValues[4]) / 3, 1e-4);
}

TEST(CubeSeams, DepthComparisonAveragesTheCornerAfterComparing) {
  // Faces +X, +Y, +Z at depths 0.1, 0.5, 0.9; ref 0.6 passes LEQUAL only on +Z. Comparing first, the
  // corner tap is (0 + 0 + 1) / 3 and the lookup (0 + 0 + 1 + 1/3) / 4 = 1/3; averaging depths first
  // would give 0.25.
  Texture t = Texture::makeCube(TextureFormat::D32_Float, 4);
  const float depths[6] = {0.1f, 0.2f, 0.5f, 0.6f, 0.9f, 1.0f};
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) t.setTexel(0, x, y, f, {depths[f], 0, 0, 1});
  Sampler pcf = Sampler::bilinear();
  pcf.compareEnable = true;
  pcf.compareOp = CompareOp::LessOrEqual;
  EXPECT_NEAR(sampleCompareLevel(t, pcf, Vec3f(1, 1, 1), 0.6f, 0.0f), 1.0f / 3.0f, 1e-6);
  // On the +X | +Z edge: half the taps pass.
  EXPECT_EQ(sampleCompareLevel(t, pcf, Vec3f(1, 0.2f, 1), 0.6f, 0.0f), 0.5f);
}

TEST(CubeSeams, PointSamplingIsUnaffected) {
  // Nearest reads texel floor(s n) (clamped to the face) of the selected face, whatever the direction,
  // edges and corners included: checked against table 8.19 evaluated in double.
  constexpr int kSize = 8;
  Texture t = Texture::makeCube(TextureFormat::R32_Float, kSize);
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) t.setTexel(0, x, y, f, {float(f * 100 + y * kSize + x), 0, 0, 1});
  const Sampler nearest = Sampler::nearest(AddressMode::Repeat);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Vec3f> directions = {{1, 1, 1}, {1, 0, 1}, {-1, 1, 0}, {0, -1, -1}, {1, -1, -1}};
  for (int i = 0; i < 500; ++i) directions.push_back({u(rng), u(rng), u(rng)});
  for (const Vec3f& r : directions) {
    const FaceCoord fc = faceOf(Vec3d(r));
    const int x = std::clamp(int(std::floor(fc.s * kSize)), 0, kSize - 1);
    const int y = std::clamp(int(std::floor(fc.t * kSize)), 0, kSize - 1);
    // Directions within rounding of a texel boundary may go either way: skip those.
    const double fx = fc.s * kSize - std::floor(fc.s * kSize), fy = fc.t * kSize - std::floor(fc.t * kSize);
    if ((fx < 1e-5 || fx > 1 - 1e-5) && fc.s > 0 && fc.s < 1) continue;
    if ((fy < 1e-5 || fy > 1 - 1e-5) && fc.t > 0 && fc.t < 1) continue;
    EXPECT_EQ(sampleLevel(t, nearest, r, 0.0f).x, float(fc.face * 100 + y * kSize + x))
        << r.x << "," << r.y << "," << r.z;
  }
}

}  // namespace
}  // namespace tessera
