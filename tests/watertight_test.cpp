// Watertightness: meshes whose triangles share edges cover every pixel centre
// inside their outline exactly once (no cracks, no double hits), whatever the
// convention and the winding, including edges and vertices exactly on pixel
// centres and triangles the guard band clips.
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/tessera.hpp>

#include "render_test_util.hpp"

namespace tessera {
namespace {

using test::snap;

constexpr int kSize = 256;  // power of two: image <-> clip coordinates are exact

// Deterministic pseudo-random numbers in [0, 1).
struct Lcg {
  uint64_t state;
  double next() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) * (1.0 / 9007199254740992.0);
  }
};

double onSubpixelGrid(double v) { return double(snap(v)) / kSubpixelOne; }
bool onPixelCentre(const Vec2d& p) {
  return (snap(p.x) & (kSubpixelOne - 1)) == kSubpixelOne / 2 &&
         (snap(p.y) & (kSubpixelOne - 1)) == kSubpixelOne / 2;
}
// Moves p off pixel centres by one sub-pixel step in x (outline vertices only: a
// centre exactly on an outline vertex would need the vertex rule in the oracle).
Vec2d offCentre(Vec2d p) {
  if (onPixelCentre(p)) p.x += 1.0 / kSubpixelOne;
  return p;
}

// A triangle mesh in image space (pixels, y down, on the 1/256 grid) with its
// outline, a simple closed loop of its boundary vertices.
struct Mesh {
  std::vector<Vec2d> vertices;
  std::vector<uint32_t> indices;  // triangles, all with positive image-space area (clockwise as seen)
  std::vector<Vec2d> outline;
};

double imageArea(const Vec2d& a, const Vec2d& b, const Vec2d& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

void addTriangle(Mesh& m, uint32_t a, uint32_t b, uint32_t c) {
  if (imageArea(m.vertices[a], m.vertices[b], m.vertices[c]) < 0) std::swap(b, c);
  m.indices.insert(m.indices.end(), {a, b, c});
}

// A (cells + 1)^2 grid of vertices with spacing 1.2 px, rotated by 0.37 rad and centred
// at (192, 102.4), so it crosses the top and right viewport edges and leaves the left
// part of the target uncovered; each vertex jittered by up to 0.1 px and every 13th one
// then moved onto the half-pixel lattice (so vertices and edges fall on pixel centres;
// no triangle has two such vertices, as 1, n - 1, n and n + 1 are not multiples of 13),
// each cell split along a pseudo-random diagonal.
Mesh makeGrid(int cells) {
  Mesh m;
  Lcg rng{12345};
  const double spacing = 1.2, angle = 0.37, c = std::cos(angle), s = std::sin(angle);
  const double half = 0.5 * cells * spacing;
  const int n = cells + 1;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = i * spacing - half + (rng.next() - 0.5) * 0.2;
      const double v = j * spacing - half + (rng.next() - 0.5) * 0.2;
      Vec2d p{kSize * 0.75 + c * u - s * v, kSize * 0.4 + s * u + c * v};
      const bool boundary = i == 0 || j == 0 || i == cells || j == cells;
      if (!boundary && (i + j * n) % 13 == 0) p = {std::round(p.x * 2) / 2, std::round(p.y * 2) / 2};
      p = {onSubpixelGrid(p.x), onSubpixelGrid(p.y)};
      if (boundary) p = offCentre(p);
      m.vertices.push_back(p);
    }
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const uint32_t a = j * n + i, b = a + 1, d = a + n, e = d + 1;
      if (rng.next() < 0.5) {
        addTriangle(m, a, b, e);
        addTriangle(m, a, e, d);
      } else {
        addTriangle(m, a, b, d);
        addTriangle(m, b, e, d);
      }
    }
  for (int i = 0; i < cells; ++i) m.outline.push_back(m.vertices[i]);              // top side
  for (int j = 0; j < cells; ++j) m.outline.push_back(m.vertices[j * n + cells]);  // right side
  for (int i = cells; i > 0; --i) m.outline.push_back(m.vertices[cells * n + i]);  // bottom side
  for (int j = cells; j > 0; --j) m.outline.push_back(m.vertices[j * n]);          // left side
  return m;
}

// A fan of `count` triangles around `centre` whose rim is `rim(t)`, t in [0, 1).
template <class Rim> Mesh makeFan(Vec2d centre, int count, Rim rim, bool rimOffCentre) {
  Mesh m;
  m.vertices.push_back(centre);
  for (int i = 0; i < count; ++i) {
    Vec2d p = rim(double(i) / count);
    p = {onSubpixelGrid(p.x), onSubpixelGrid(p.y)};
    if (rimOffCentre) p = offCentre(p);
    m.vertices.push_back(p);
    m.outline.push_back(p);
  }
  for (int i = 0; i < count; ++i) addTriangle(m, 0, 1 + i, 1 + (i + 1) % count);
  return m;
}

// Whether pixel (px, py)'s centre is inside the outline: non-zero winding number
// with exact integer arithmetic, and centres exactly on an outline edge counted
// when that edge is a top or left edge of the enclosed region (as seen).
bool insideOutline(const std::vector<int64_t>& xs, const std::vector<int64_t>& ys, int64_t sign, int px,
                   int py) {
  const int64_t sx = int64_t(px) * kSubpixelOne + kSubpixelOne / 2,
                sy = int64_t(py) * kSubpixelOne + kSubpixelOne / 2;
  int winding = 0;
  const size_t n = xs.size();
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    const int64_t ax = xs[i], ay = ys[i], bx = xs[j], by = ys[j];
    const int64_t e = (bx - ax) * (sy - ay) - (by - ay) * (sx - ax);
    if (e == 0 && std::min(ax, bx) <= sx && sx <= std::max(ax, bx) && std::min(ay, by) <= sy &&
        sy <= std::max(ay, by)) {
      // Oriented so the interior is on the E > 0 side: top = +x run, left = -y run.
      const int64_t dx = (bx - ax) * sign, dy = (by - ay) * sign;
      return (dy == 0 && dx > 0) || dy < 0;
    }
    if (ay <= sy) {
      if (by > sy && e > 0) ++winding;
    } else if (by <= sy && e < 0) {
      --winding;
    }
  }
  return winding != 0;
}

std::vector<uint8_t> outlineMask(const Mesh& m) {
  std::vector<int64_t> xs, ys;
  int64_t area2 = 0;
  for (const Vec2d& p : m.outline) {
    xs.push_back(snap(p.x));
    ys.push_back(snap(p.y));
  }
  for (size_t i = 0; i < xs.size(); ++i) {
    const size_t j = (i + 1) % xs.size();
    area2 += xs[i] * ys[j] - xs[j] * ys[i];
  }
  const int64_t sign = area2 > 0 ? 1 : -1;
  // Only rows/columns the outline's bounding box touches can be inside.
  std::vector<uint8_t> mask(size_t(kSize) * kSize);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) mask[size_t(y) * kSize + x] = insideOutline(xs, ys, sign, x, y) ? 1 : 0;
  return mask;
}

struct Case {
  Convention convention;
  bool reversed;  // triangles counter-clockwise as seen instead of clockwise
};

class WatertightTest : public ::testing::TestWithParam<Case> {
 protected:
  // Draws `m` with additive blending of 1/255 per fragment, back faces culled and the
  // front face chosen so every triangle is front-facing; returns the hit count per pixel.
  std::vector<uint8_t> hits(const Mesh& m, FrontFace* frontUsed = nullptr) {
    const Case c = GetParam();
    std::vector<Vec4f> positions;
    for (const Vec2d& v : m.vertices) positions.push_back(test::imageToClip(v.x, v.y, kSize, kSize));
    std::vector<uint32_t> indices = m.indices;
    if (c.reversed)
      for (size_t i = 0; i < indices.size(); i += 3) std::swap(indices[i + 1], indices[i + 2]);
    ColorTarget color(kSize, kSize);
    color.clear({0, 0, 0, 0});
    Framebuffer fb{{&color}, nullptr};
    PipelineState state;
    state.raster.convention = c.convention;
    state.raster.cullMode = CullMode::Back;
    state.raster.frontFace = c.reversed ? FrontFace::CounterClockwise : FrontFace::Clockwise;
    if (frontUsed) *frontUsed = state.raster.frontFace;
    auto& blend = state.blend.targets[0];
    blend.enable = true;
    blend.srcColor = blend.dstColor = blend.srcAlpha = blend.dstAlpha = BlendFactor::One;
    test::PassThroughVs<0> vs;
    test::ConstantColorFs fs{{1.0f / 255.0f, 0.0f, 0.0f, 1.0f / 255.0f}};
    Renderer renderer;
    test::drawIndexed(renderer, fb, state, bindShaders(vs, fs), positions, indices);
    std::vector<uint8_t> count(size_t(kSize) * kSize);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) count[size_t(y) * kSize + x] = test::red8(color, x, y);
    return count;
  }

  // Every pixel is hit exactly as often as the outline says: once inside, never outside.
  void expectExactlyOnceInside(const Mesh& m, const std::vector<uint8_t>& inside, int expectedInside) {
    const std::vector<uint8_t> got = hits(m);
    int covered = 0, doubles = 0, cracks = 0, outside = 0;
    std::string where;
    for (size_t i = 0; i < got.size(); ++i) {
      covered += got[i] != 0;
      const bool bad = got[i] > 1 || (inside[i] && got[i] == 0) || (!inside[i] && got[i] != 0);
      doubles += got[i] > 1;
      cracks += inside[i] && got[i] == 0;
      outside += !inside[i] && got[i] != 0;
      if (bad && where.size() < 300)
        where +=
            std::to_string(i % kSize) + "," + std::to_string(i / kSize) + "=" + std::to_string(got[i]) + " ";
    }
    EXPECT_EQ(doubles, 0) << "pixels hit more than once; first bad pixels (x,y=hits): " << where;
    EXPECT_EQ(cracks, 0) << "pixels inside the outline never hit; first bad pixels: " << where;
    EXPECT_EQ(outside, 0) << "pixels outside the outline hit; first bad pixels: " << where;
    EXPECT_EQ(covered, expectedInside);
  }
};

int countOf(const std::vector<uint8_t>& mask) {
  int n = 0;
  for (uint8_t v : mask) n += v;
  return n;
}

TEST_P(WatertightTest, JitteredRotatedGridCoversItsOutlineExactlyOnce) {
  static const Mesh grid = makeGrid(230);
  static const std::vector<uint8_t> inside = outlineMask(grid);
  ASSERT_GE(grid.indices.size() / 3, 100000u);
  for (size_t i = 0; i < grid.indices.size(); i += 3)  // the perturbation kept the mesh planar
    ASSERT_GT(imageArea(grid.vertices[grid.indices[i]], grid.vertices[grid.indices[i + 1]],
                        grid.vertices[grid.indices[i + 2]]),
              0.0);
  // The grid crosses all four viewport edges: its outline leaves pixels uncovered, but most are covered.
  const int n = countOf(inside);
  ASSERT_GT(n, kSize * kSize / 2);
  ASSERT_LT(n, kSize * kSize);
  expectExactlyOnceInside(grid, inside, n);
}

TEST_P(WatertightTest, EllipseFanAroundAPixelCentreCoversItsOutlineExactlyOnce) {
  // 20000 slivers sharing the vertex at the centre of pixel (128, 128); the rim crosses
  // the left and right viewport edges and stays within the guard band.
  static const Mesh fan = makeFan(
      {128.5, 128.5}, 20000,
      [](double t) {
        const double a = 2 * M_PI * t, r = 0.2;
        const double u = 200 * std::cos(a), v = 100 * std::sin(a);
        return Vec2d{128.5 + std::cos(r) * u - std::sin(r) * v, 128.5 + std::sin(r) * u + std::cos(r) * v};
      },
      true);
  static const std::vector<uint8_t> inside = outlineMask(fan);
  const int n = countOf(inside);
  ASSERT_GT(n, kSize * kSize / 3);
  ASSERT_LT(n, kSize * kSize);
  expectExactlyOnceInside(fan, inside, n);
}

TEST_P(WatertightTest, SquareRingFanWithSpokesThroughPixelCentresCoversTheViewportOnce) {
  // Rim on the square |x - 128.5| = 300 or |y - 128.5| = 300 in steps of 1/8 px: the
  // spokes run through many pixel centres; the rim is outside the viewport.
  static const Mesh fan = makeFan(
      {128.5, 128.5}, 19200,
      [](double t) {
        const double side = t * 4, f = side - std::floor(side), along = -300 + 600 * f;
        switch (int(side)) {
          case 0: return Vec2d{128.5 + along, 128.5 - 300};
          case 1: return Vec2d{128.5 + 300, 128.5 + along};
          case 2: return Vec2d{128.5 - along, 128.5 + 300};
          default: return Vec2d{128.5 - 300, 128.5 - along};
        }
      },
      false);
  expectExactlyOnceInside(fan, std::vector<uint8_t>(size_t(kSize) * kSize, 1), kSize * kSize);
}

TEST_P(WatertightTest, FanReachingFarBeyondTheGuardBandCoversTheViewportOnce) {
  // Rim radius 40000 px > kGuardBandPixels: every triangle goes through the clipper,
  // and the two triangles of each shared spoke must be cut at the same points.
  static const Mesh fan = makeFan(
      {60.25, 200.75}, 20000,
      [](double t) {
        const double a = 2 * M_PI * t;
        return Vec2d{60.25 + 40000 * std::cos(a), 200.75 + 40000 * std::sin(a)};
      },
      false);
  ASSERT_GT(40000, kGuardBandPixels);
  expectExactlyOnceInside(fan, std::vector<uint8_t>(size_t(kSize) * kSize, 1), kSize * kSize);
}

TEST_P(WatertightTest, CullingTheFrontFaceDrawsNothing) {
  // Guards the parameterisation above: the front face chosen there is the one the mesh
  // has as seen, so culling front faces instead removes every triangle.
  const Case c = GetParam();
  static const Mesh fan = makeFan(
      {128.5, 128.5}, 64,
      [](double t) {
        const double a = 2 * M_PI * t;
        return Vec2d{128.5 + 50 * std::cos(a), 128.5 + 50 * std::sin(a)};
      },
      true);
  std::vector<Vec4f> positions;
  for (const Vec2d& v : fan.vertices) positions.push_back(test::imageToClip(v.x, v.y, kSize, kSize));
  std::vector<uint32_t> indices = fan.indices;
  if (c.reversed)
    for (size_t i = 0; i < indices.size(); i += 3) std::swap(indices[i + 1], indices[i + 2]);
  ColorTarget color(kSize, kSize);
  color.clear({0, 0, 0, 0});
  Framebuffer fb{{&color}, nullptr};
  PipelineState state;
  state.raster.convention = c.convention;
  state.raster.cullMode = CullMode::Front;
  state.raster.frontFace = c.reversed ? FrontFace::CounterClockwise : FrontFace::Clockwise;
  test::PassThroughVs<0> vs;
  test::ConstantColorFs fs;
  Renderer renderer;
  test::drawIndexed(renderer, fb, state, bindShaders(vs, fs), positions, indices);
  EXPECT_EQ(test::countNonZeroRed(color), 0);
  EXPECT_EQ(renderer.stats().primitivesCulledFace, 64u);
}

INSTANTIATE_TEST_SUITE_P(ConventionsAndWindings, WatertightTest,
                         ::testing::Values(Case{Convention::OpenGL, false}, Case{Convention::OpenGL, true},
                                           Case{Convention::Direct3D, false},
                                           Case{Convention::Direct3D, true}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(test::name(info.param.convention)) +
                                  (info.param.reversed ? "CounterClockwise" : "Clockwise");
                         });

}  // namespace
}  // namespace tessera
