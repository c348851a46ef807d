#include "setup/viewport_transform.hpp"

#include <algorithm>

namespace tessera::setup {

ViewportTransform::ViewportTransform(const Viewport& vp, Convention convention, int targetHeight) {
  halfWidth = vp.width * 0.5f;
  halfHeight = vp.height * 0.5f;
  centerX = vp.x + halfWidth;
  const float top = convention == Convention::OpenGL ? float(targetHeight) - (vp.y + vp.height) : vp.y;
  centerY = top + halfHeight;
  if (convention == Convention::OpenGL) {
    depthScale = (vp.maxDepth - vp.minDepth) * 0.5f;
    depthOffset = (vp.minDepth + vp.maxDepth) * 0.5f;
  } else {
    depthScale = vp.maxDepth - vp.minDepth;
    depthOffset = vp.minDepth;
  }
  minDepth = std::min(vp.minDepth, vp.maxDepth);
  maxDepth = std::max(vp.minDepth, vp.maxDepth);
}

}  // namespace tessera::setup
