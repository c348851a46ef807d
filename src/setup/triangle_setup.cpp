#include "setup/triangle_setup.hpp"

#include <algorithm>
#include <cmath>

#include "setup/triangle_cull.hpp"

namespace tessera::setup {

int64_t toFixed(float v) { return int64_t(std::nearbyint(v * float(kSubpixelOne))); }

namespace {
// The polygon offset of Direct3D / OpenGL: slope * max(|dz/dx|, |dz/dy|) + constant * r.
float polygonOffset(const TriangleSetupContext& ctx, const TriangleSetup& t) {
  if (ctx.biasConstant == 0.0f && ctx.biasSlope == 0.0f) return 0.0f;
  const double a = double(t.area2);
  const double dx1 = double(t.x[1] - t.x[0]), dy1 = double(t.y[1] - t.y[0]);
  const double dx2 = double(t.x[2] - t.x[0]), dy2 = double(t.y[2] - t.y[0]);
  const double dz1 = double(t.z[1]) - t.z[0], dz2 = double(t.z[2]) - t.z[0];
  // Gradients per pixel: the fixed-point coordinates are in 1/256 pixel.
  const double dzdx = (dz1 * dy2 - dz2 * dy1) / a * kSubpixelOne;
  const double dzdy = (dz2 * dx1 - dz1 * dx2) / a * kSubpixelOne;
  const double m = std::max(std::fabs(dzdx), std::fabs(dzdy));
  double r;
  if (ctx.floatDepth) {
    // 2^(e - 23), e the exponent of the largest |z| of the triangle.
    const double zmax =
        std::max({std::fabs(double(t.z[0])), std::fabs(double(t.z[1])), std::fabs(double(t.z[2]))});
    int e = 0;
    std::frexp(zmax, &e);  // zmax = f 2^e with f in [0.5, 1)
    r = zmax > 0.0 ? std::ldexp(1.0, e - 1 - 23) : std::ldexp(1.0, -149);
  } else {
    r = std::ldexp(1.0, -ctx.depthBits);
  }
  double o = m * ctx.biasSlope + r * ctx.biasConstant;
  if (ctx.biasClamp > 0.0f) o = std::min(o, double(ctx.biasClamp));
  if (ctx.biasClamp < 0.0f) o = std::max(o, double(ctx.biasClamp));
  return float(o);
}
}  // namespace

SetupResult setupTriangle(const TriangleSetupContext& ctx, const float* const v[3], TriangleSetup& t) {
  ClipTriangles<1> clip;
  for (int i = 0; i < 3; ++i) {
    clip.x[i] = v[i][0], clip.y[i] = v[i][1], clip.z[i] = v[i][2], clip.w[i] = v[i][3];
  }
  const SnappedTriangles<1> s = snapTriangles(ctx, clip);
  const auto result = SetupResult(s.result[0]);
  if (result != SetupResult::Ok) return result;
  completeSetup(ctx, v, snappedLane(s, 0), t);
  return SetupResult::Ok;
}

void completeSetup(const TriangleSetupContext& ctx, const float* const v[3], const SnappedTriangle& s,
                   TriangleSetup& t) {
  int64_t x[3], y[3];
  for (int i = 0; i < 3; ++i) x[i] = s.x[i], y[i] = s.y[i];
  const int64_t area2 = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
  const bool counterClockwise = s.counterClockwise;
  t.frontFacing = s.frontFacing;
  t.bounds = s.bounds;

  // Reorder to area2 > 0 by swapping vertices 1 and 2.
  const int order[3] = {0, counterClockwise ? 2 : 1, counterClockwise ? 1 : 2};
  for (int i = 0; i < 3; ++i) {
    const int o = order[i];
    t.x[i] = x[o];
    t.y[i] = y[o];
    t.z[i] = s.z[o];
    t.invW[i] = s.invW[o];
  }
  // A varying's three values at a time (a loop per vertex over the varyings wrote one float per pass).
  const float* const src[3] = {v[order[0]] + 4, v[order[1]] + 4, v[order[2]] + 4};
  for (int k = 0; k < ctx.varyingCount; ++k) t.varyings[size_t(k)] = {src[0][k], src[1][k], src[2][k]};
  t.area2 = counterClockwise ? -area2 : area2;
  t.invArea = 1.0f / float(t.area2);
  for (int i = 0; i < 3; ++i) {
    const int a = i == 2 ? 0 : i + 1, b = i == 0 ? 2 : (i == 1 ? 0 : 1);
    const int64_t dy = t.y[b] - t.y[a], dx = t.x[b] - t.x[a];
    t.topLeft[i] = dy < 0 || (dy == 0 && dx > 0);
  }

  t.depthBias = polygonOffset(ctx, t);
}

}  // namespace tessera::setup
