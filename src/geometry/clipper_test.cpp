#include "geometry/clipper.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace tessera::geometry {
namespace {

ClipPlanes planesWithOneVarying() {
  ClipPlanes cp;
  cp.floatCount = 6;  // position, one varying, point size
  cp.clipDistanceOffset = 5;
  return cp;
}

ClipVertex vertex(float x, float y, float z, float w, float varying) {
  ClipVertex v{};
  v.f[0] = x;
  v.f[1] = y;
  v.f[2] = z;
  v.f[3] = w;
  v.f[4] = varying;
  return v;
}

TEST(Clipper, OutcodesFlagEachFrustumPlane) {
  const ClipPlanes cp = planesWithOneVarying();
  EXPECT_EQ(cp.outsideCode(vertex(0, 0, 0, 1, 0).f), 0u);
  EXPECT_EQ(cp.outsideCode(vertex(-2, 0, 0, 1, 0).f), 1u << 0);
  EXPECT_EQ(cp.outsideCode(vertex(2, 0, 0, 1, 0).f), 1u << 1);
  EXPECT_EQ(cp.outsideCode(vertex(0, -2, 0, 1, 0).f), 1u << 2);
  EXPECT_EQ(cp.outsideCode(vertex(0, 2, 0, 1, 0).f), 1u << 3);
  EXPECT_EQ(cp.outsideCode(vertex(0, 0, -2, 1, 0).f), 1u << 4);
  EXPECT_EQ(cp.outsideCode(vertex(0, 0, 2, 1, 0).f), 1u << 5);
  // NaN is outside every plane it takes part in.
  EXPECT_NE(cp.outsideCode(vertex(NAN, 0, 0, 1, 0).f), 0u);
}

TEST(Clipper, GuardBandLeavesViewportCrossingsUnclipped) {
  ClipPlanes cp = planesWithOneVarying();
  cp.guardX = cp.guardY = 8;
  EXPECT_NE(cp.outsideCode(vertex(3, 0, 0, 1, 0).f), 0u);
  EXPECT_EQ(cp.clipCode(vertex(3, 0, 0, 1, 0).f), 0u);
  EXPECT_NE(cp.clipCode(vertex(9, 0, 0, 1, 0).f), 0u);
}

TEST(Clipper, NearPlaneCutInterpolatesEveryFloat) {
  const ClipPlanes cp = planesWithOneVarying();
  // One vertex behind the eye (w < 0): z + w goes from 1 (a) to -3 (b).
  ClipVertex poly[kMaxClippedVertices] = {vertex(0, 0, 0, 1, 10), vertex(0, 0, -2, -1, 30),
                                          vertex(0.5f, 0, 0, 1, 20)};
  ClipVertex scratch[kMaxClippedVertices];
  const int n = clipPolygon(cp, 1u << 4, poly, 3, scratch);
  ASSERT_EQ(n, 4);
  for (int i = 0; i < n; ++i) EXPECT_GE(poly[i].f[2] + poly[i].f[3], -1e-6f) << i;
  // The cut on edge a-b is at t = 1 / (1 + 3) = 0.25: varying 10 + 0.25 * 20.
  EXPECT_FLOAT_EQ(poly[1].f[4], 15.0f);
  EXPECT_FLOAT_EQ(poly[1].f[3], 0.5f);
}

TEST(Clipper, SharedEdgeIsCutAtTheSamePointInBothDirections) {
  const ClipPlanes cp = planesWithOneVarying();
  const ClipVertex a = vertex(0.3f, 0.1f, 0.2f, 1, 1), b = vertex(0.7f, -0.2f, -5.0f, 0.6f, 7);
  ClipVertex p1[kMaxClippedVertices] = {a, b, vertex(0, 1, 0, 1, 0)};
  ClipVertex p2[kMaxClippedVertices] = {b, a, vertex(0, -1, 0, 1, 0)};
  ClipVertex scratch[kMaxClippedVertices];
  const int n1 = clipPolygon(cp, 1u << 4, p1, 3, scratch);
  const int n2 = clipPolygon(cp, 1u << 4, p2, 3, scratch);
  ASSERT_EQ(n1, 4);
  ASSERT_EQ(n2, 4);
  // p1: a, cut(a,b), cut(b,c), c; p2: cut(b,a), a, c', cut(c',b).
  for (int k = 0; k < 6; ++k) EXPECT_EQ(p1[1].f[k], p2[0].f[k]) << k;
}

TEST(Clipper, TriangleOutsideOnePlaneIsRemovedAndLinesAreCut) {
  const ClipPlanes cp = planesWithOneVarying();
  ClipVertex poly[kMaxClippedVertices] = {vertex(0, 0, 3, 1, 0), vertex(1, 0, 4, 1, 0),
                                          vertex(0, 1, 5, 1, 0)};
  ClipVertex scratch[kMaxClippedVertices];
  EXPECT_EQ(clipPolygon(cp, 1u << 5, poly, 3, scratch), 0);

  ClipVertex a = vertex(-3, 0, 0, 1, 0), b = vertex(1, 0, 0, 1, 4);
  ClipPlanes guard = cp;
  guard.guardX = 1;
  ASSERT_TRUE(clipLine(guard, 1u << 0, a, b));
  EXPECT_FLOAT_EQ(a.f[0], -1.0f);
  EXPECT_FLOAT_EQ(a.f[4], 2.0f);
}

TEST(Clipper, UserClipDistancesClipLikePlanes) {
  ClipPlanes cp = planesWithOneVarying();
  cp.userMask = 1;
  cp.floatCount = 7;
  cp.clipDistanceOffset = 5;
  ClipVertex a = vertex(0, 0, 0, 1, 0), b = vertex(1, 0, 0, 1, 0);
  a.f[5] = 1.0f;
  b.f[5] = -3.0f;
  EXPECT_EQ(cp.clipCode(b.f), 1u << 6);
  ASSERT_TRUE(clipLine(cp, 1u << 6, a, b));
  EXPECT_FLOAT_EQ(b.f[0], 0.25f);
  EXPECT_FLOAT_EQ(b.f[5], 0.0f);
}

}  // namespace
}  // namespace tessera::geometry
