// The per-fragment stages on multisampled targets: the fragment shader once
// per pixel, depth/stencil, blending and the colour writes once per covered
// sample (OpenGL 4.6, 14.3.1 and 17.3; Vulkan "sample shading" off).
#include <algorithm>
#include <bit>
#include <limits>

#include <tessera/pipeline/unorm8_color.hpp>

#include "output/blend.hpp"
#include "output/fragment_backend.hpp"

namespace tessera::output {

namespace {
constexpr int kLaneX[4] = {0, 1, 0, 1};
constexpr int kLaneY[4] = {0, 0, 1, 1};

Vec4f clamp01(Vec4f c) {
  return {std::clamp(c.x, 0.0f, 1.0f), std::clamp(c.y, 0.0f, 1.0f), std::clamp(c.z, 0.0f, 1.0f),
          std::clamp(c.w, 0.0f, 1.0f)};
}
Vec4f laneOf(const Vec4<FragmentLanes>& v, int i) { return {v.x[i], v.y[i], v.z[i], v.w[i]}; }
}  // namespace

void FragmentBackend::shadeQuadSamples(int qx, int qy, const uint32_t sampleMasks[4],
                                       FragmentInput<FragmentLanes>& in, FragmentLanes zCentre,
                                       const float sampleZ[4][kMaxSamples]) {
  setFragCoord(qx, qy, in);
  uint32_t live[4];
  uint32_t pixels = 0;  // lanes with a covered sample
  for (int i = 0; i < 4; ++i) {
    live[i] = sampleMasks[i];
    if (live[i]) pixels |= 1u << i;
  }
  auto clampDepth = [&](float z) { return std::clamp(z, minDepth_, maxDepth_); };
  // Tests every live sample of every lane; `depth(i, s)` gives its depth.
  auto test = [&](auto&& depth) {
    for (int i = 0; i < 4; ++i) {
      for (uint32_t m = live[i]; m; m &= m - 1) {
        const int s = std::countr_zero(m);
        if (!testDepthStencil(qx + kLaneX[i], qy + kLaneY[i], depth(i, s), in.frontFacing, s))
          live[i] &= ~(1u << s);
      }
    }
  };
  auto livePixels = [&]() {
    uint32_t r = 0;
    for (int i = 0; i < 4; ++i) r |= live[i] ? 1u << i : 0u;
    return r;
  };

  // The pixel centre's depth feeds fragCoord.z (the shader's view of depth).
  zCentre = simd::clamp(zCentre, FragmentLanes(minDepth_), FragmentLanes(maxDepth_));
  if (readsFragCoord_) in.fragCoord.z = zCentre;
  if (earlyTests_) {
    test([&](int i, int s) { return clampDepth(sampleZ[i][s]); });
    pixels = livePixels();
    if (!pixels) return;
  }

  FragmentOutput<FragmentLanes> out;
  out.depth = readsDepth_ ? zCentre : FragmentLanes(std::numeric_limits<float>::quiet_NaN());
  shaders_.table->fragment(shaders_.fragmentShader, in, out);
  if (shaders_.table->color0Unorm8) out.colors[0] = unpackUnorm8(out.color0Unorm8);
  ++stats_.quadsShaded;
  stats_.fragmentsShaded += uint64_t(std::popcount(pixels));

  if (!earlyTests_) {
    const uint32_t killed = pixels & simd::bits(out.discarded);
    stats_.fragmentsDiscarded += uint64_t(std::popcount(killed));
    for (int i = 0; i < 4; ++i) {
      if (killed & (1u << i)) live[i] = 0;
    }
    const bool shaderDepth = shaders_.table->writesDepth;
    test([&](int i, int s) { return clampDepth(shaderDepth ? out.depth[i] : sampleZ[i][s]); });
    pixels = livePixels();
  }
  if (!pixels) return;
  stats_.fragmentsPassed += uint64_t(std::popcount(pixels));

  for (int t = 0; t < colorTargets_; ++t) {
    ColorTarget* target = fb_.colors[size_t(t)];
    if (!target) continue;
    const BlendTargetState& b = state_.blend.targets[size_t(t)];
    if (b.writeMask == 0) continue;
    const bool normalized = isNormalized(target->format());
    for (int i = 0; i < 4; ++i) {
      if (!live[i]) continue;
      const int x = qx + kLaneX[i], y = qy + kLaneY[i];
      const Vec4f src = laneOf(out.colors[size_t(t)], i);
      for (uint32_t m = live[i]; m; m &= m - 1) {
        const int s = std::countr_zero(m);
        Vec4f c = src;
        const Vec4f old = target->readSample(x, y, s);
        if (b.enable) {
          BlendSources<float> bs;
          bs.src = normalized ? clamp01(src) : src;
          const Vec4f src1 = laneOf(out.colors[1], i);
          bs.src1 = normalized ? clamp01(src1) : src1;
          bs.constant = normalized ? clamp01(state_.blend.constant) : state_.blend.constant;
          bs.dst = old;
          c = blend(b, bs);
        }
        if (!(b.writeMask & kWriteR)) c.x = old.x;
        if (!(b.writeMask & kWriteG)) c.y = old.y;
        if (!(b.writeMask & kWriteB)) c.z = old.z;
        if (!(b.writeMask & kWriteA)) c.w = old.w;
        target->writeSample(x, y, s, c);
      }
    }
  }
}

}  // namespace tessera::output
