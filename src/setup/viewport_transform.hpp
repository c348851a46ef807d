// Perspective divide and viewport transform (G7), into image space: x right,
// y down from the top row of the target, z the window depth.
#pragma once

#include <tessera/pipeline/state.hpp>

namespace tessera::setup {

struct WindowPosition {
  float x, y, z;  // image space, window depth
  float invW;     // 1 / clip w
};

struct ViewportTransform {
  float centerX = 0, centerY = 0;  // viewport centre in image space
  float halfWidth = 0, halfHeight = 0;
  float depthScale = 0, depthOffset = 0;  // zw = zd * depthScale + depthOffset
  float minDepth = 0, maxDepth = 1;       // the depth range, ordered

  // OpenGL: zw = zd (f - n) / 2 + (n + f) / 2; Direct3D: zw = zd (f - n) + n.
  // OpenGL's viewport y counts up from the bottom of a target of `targetHeight`
  // rows; both conventions' NDC y points up, image y down.
  ViewportTransform() = default;
  ViewportTransform(const Viewport& vp, Convention convention, int targetHeight);

  WindowPosition apply(const float* clip) const {
    WindowPosition p;
    apply(clip[0], clip[1], clip[2], clip[3], p.x, p.y, p.z, p.invW);
    return p;
  }
  // The same for any lane type F (float, or simd::Float<N> for N vertices
  // at once): the same operations, so the same bits in every lane.
  template <class F> void apply(F x, F y, F z, F w, F& wx, F& wy, F& wz, F& invW) const {
    invW = F(1.0f) / w;
    const F xd = x * invW, yd = y * invW, zd = z * invW;
    wx = xd * F(halfWidth) + F(centerX);
    wy = F(centerY) - yd * F(halfHeight);
    wz = zd * F(depthScale) + F(depthOffset);
  }
};

}  // namespace tessera::setup
