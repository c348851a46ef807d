#include "output/fragment_backend.hpp"

#include <algorithm>
#include <bit>

#include "output/blend.hpp"
#include "output/depth_stencil.hpp"

namespace tessera::output {

namespace {
// Quad lane -> pixel offset (lanes.hpp: (0,0), (1,0), (0,1), (1,1)).
constexpr int kLaneX[4] = {0, 1, 0, 1};
constexpr int kLaneY[4] = {0, 0, 1, 1};

Vec4<FragmentLanes> clamp01(const Vec4<FragmentLanes>& c) {
  const FragmentLanes zero(0.0f), one(1.0f);
  return {simd::clamp(c.x, zero, one), simd::clamp(c.y, zero, one), simd::clamp(c.z, zero, one),
          simd::clamp(c.w, zero, one)};
}
}  // namespace

FragmentBackend::FragmentBackend(const Framebuffer& fb, const PipelineState& state, const ShaderSet& shaders,
                                 float minDepth, float maxDepth, PipelineStats& stats)
    : fb_(fb), state_(state), shaders_(shaders), stats_(stats), minDepth_(minDepth), maxDepth_(maxDepth) {
  earlyTests_ = !shaders.table->mayDiscard && !shaders.table->writesDepth;
  const DepthStencilTarget* ds = fb.depthStencil;
  stencilActive_ = ds && state.stencil.enable && hasStencil(ds->format());
  depthStencilActive_ = ds && (state.depth.testEnable || stencilActive_);
  colorTargets_ = std::min<int>(int(fb.colors.size()), shaders.table->colorOutputs);
  for (const ColorTarget* c : fb.colors) {
    if (c) height_ = c->height();
  }
  if (ds) height_ = ds->height();
}

bool FragmentBackend::testDepthStencil(int x, int y, float z, bool frontFacing) {
  if (!depthStencilActive_) return true;
  DepthStencilTarget& ds = *fb_.depthStencil;
  const StencilFaceState& face = frontFacing ? state_.stencil.front : state_.stencil.back;
  uint8_t* stencil = stencilActive_ ? ds.stencilRow(y) + x : nullptr;
  if (stencil && !stencilTest(face, *stencil)) {
    *stencil = applyStencilOp(face.failOp, *stencil, face.reference, face.writeMask);
    ++stats_.stencilFailed;
    return false;
  }
  uint32_t* depth = ds.depthRow(y) + x;
  const uint32_t incoming = ds.encodeDepth(z);
  if (state_.depth.testEnable) {
    // Float depths are non-negative here (clamped to [0, 1]), so comparing the
    // bits as integers orders them as floats; fixed point compares directly.
    if (!compare(state_.depth.compare, incoming, *depth)) {
      if (stencil) *stencil = applyStencilOp(face.depthFailOp, *stencil, face.reference, face.writeMask);
      ++stats_.depthFailed;
      return false;
    }
  }
  if (stencil) *stencil = applyStencilOp(face.passOp, *stencil, face.reference, face.writeMask);
  if (state_.depth.testEnable && state_.depth.writeEnable) *depth = incoming;
  return true;
}

void FragmentBackend::shadeQuad(int qx, int qy, uint32_t coverage, FragmentInput<FragmentLanes>& in,
                                FragmentLanes z) {
  const bool openGL = state_.raster.convention == Convention::OpenGL;
  for (int i = 0; i < 4; ++i) {
    in.fragCoord.x.set(i, float(qx + kLaneX[i]) + 0.5f);
    const float yImage = float(qy + kLaneY[i]) + 0.5f;
    in.fragCoord.y.set(i, openGL ? float(height_) - yImage : yImage);
  }
  in.convention = state_.raster.convention;
  z = simd::clamp(z, FragmentLanes(minDepth_), FragmentLanes(maxDepth_));

  uint32_t live = coverage;
  if (earlyTests_) {
    for (uint32_t m = live; m; m &= m - 1) {
      const int i = std::countr_zero(m);
      if (!testDepthStencil(qx + kLaneX[i], qy + kLaneY[i], z[i], in.frontFacing)) live &= ~(1u << i);
    }
    if (!live) return;
  }

  FragmentOutput<FragmentLanes> out;
  out.depth = z;
  shaders_.table->fragment(shaders_.fragmentShader, in, out);
  ++stats_.quadsShaded;
  stats_.fragmentsShaded += uint64_t(std::popcount(live));

  if (!earlyTests_) {
    const uint32_t killed = live & simd::bits(out.discarded);
    stats_.fragmentsDiscarded += uint64_t(std::popcount(killed));
    live &= ~killed;
    const FragmentLanes fragDepth =
        shaders_.table->writesDepth
            ? simd::clamp(out.depth, FragmentLanes(minDepth_), FragmentLanes(maxDepth_))
            : z;
    for (uint32_t m = live; m; m &= m - 1) {
      const int i = std::countr_zero(m);
      if (!testDepthStencil(qx + kLaneX[i], qy + kLaneY[i], fragDepth[i], in.frontFacing)) live &= ~(1u << i);
    }
  }
  if (!live) return;
  stats_.fragmentsPassed += uint64_t(std::popcount(live));
  writeColors(qx, qy, live, out);
}

void FragmentBackend::writeColors(int qx, int qy, uint32_t mask, const FragmentOutput<FragmentLanes>& out) {
  for (int t = 0; t < colorTargets_; ++t) {
    ColorTarget* target = fb_.colors[size_t(t)];
    if (!target) continue;
    const BlendTargetState& b = state_.blend.targets[size_t(t)];
    if (b.writeMask == 0) continue;
    const bool normalized = isNormalized(target->format());
    Vec4<FragmentLanes> color = out.colors[size_t(t)];
    if (b.enable) {
      BlendSources<FragmentLanes> s;
      s.src = normalized ? clamp01(color) : color;
      s.src1 = normalized ? clamp01(out.colors[1]) : out.colors[1];
      const Vec4f& k = state_.blend.constant;
      s.constant = Vec4<FragmentLanes>(k.x, k.y, k.z, k.w);
      if (normalized) s.constant = clamp01(s.constant);
      for (int i = 0; i < 4; ++i) {
        // Helper and dead lanes read a pixel inside the target so that no lane
        // reads out of bounds; their results are not stored.
        const int x = std::min(qx + kLaneX[i], target->width() - 1),
                  y = std::min(qy + kLaneY[i], target->height() - 1);
        const Vec4f d = target->read(x, y);
        s.dst.x.set(i, d.x);
        s.dst.y.set(i, d.y);
        s.dst.z.set(i, d.z);
        s.dst.w.set(i, d.w);
      }
      color = blend(b, s);
    }
    for (uint32_t m = mask; m; m &= m - 1) {
      const int i = std::countr_zero(m);
      const int x = qx + kLaneX[i], y = qy + kLaneY[i];
      Vec4f c{color.x[i], color.y[i], color.z[i], color.w[i]};
      if (b.writeMask != kWriteAll) {
        const Vec4f old = target->read(x, y);
        if (!(b.writeMask & kWriteR)) c.x = old.x;
        if (!(b.writeMask & kWriteG)) c.y = old.y;
        if (!(b.writeMask & kWriteB)) c.z = old.z;
        if (!(b.writeMask & kWriteA)) c.w = old.w;
      }
      target->write(x, y, c);
    }
  }
}

}  // namespace tessera::output
