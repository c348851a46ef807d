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
    const float invW = 1.0f / clip[3];
    const float xd = clip[0] * invW, yd = clip[1] * invW, zd = clip[2] * invW;
    return {xd * halfWidth + centerX, centerY - yd * halfHeight, zd * depthScale + depthOffset, invW};
  }
};

}  // namespace tessera::setup
