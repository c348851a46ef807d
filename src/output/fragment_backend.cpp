#include "output/fragment_backend.hpp"

#include <algorithm>
#include <bit>
#include <limits>

#include <tessera/pipeline/unorm8_color.hpp>

#include "output/blend.hpp"
#include "output/depth_stencil.hpp"
#include "output/fragment_backend_spans.hpp"
#include "output/rgba8_quad.hpp"
#include "output/span_lanes.hpp"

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
                                 float minDepth, float maxDepth, PipelineStats& stats, bool fast)
    : fb_(fb),
      state_(state),
      shaders_(shaders),
      stats_(stats),
      minDepth_(minDepth),
      maxDepth_(maxDepth),
      fast_(fast) {
  earlyTests_ = !shaders.table->mayDiscard && !shaders.table->writesDepth;
  readsFragCoord_ = shaders.table->readsFragCoord;
  color0Unorm8_ = shaders.table->color0Unorm8;
  const DepthStencilTarget* ds = fb.depthStencil;
  stencilActive_ = ds && state.stencil.enable && hasStencil(ds->format());
  depthStencilActive_ = ds && (state.depth.testEnable || stencilActive_);
  readsDepth_ = depthStencilActive_ || shaders.table->writesDepth || readsFragCoord_;
  hierarchicalZ_ = fast && ds && state.depth.testEnable && !stencilActive_ && earlyTests_;
  colorTargets_ = std::min<int>(int(fb.colors.size()), shaders.table->colorOutputs);
  for (const ColorTarget* c : fb.colors) {
    if (c) samples_ = c->samples();
  }
  if (ds) samples_ = ds->samples();
  hierarchicalZ_ = hierarchicalZ_ && samples_ == 1;
  spans_ = fast && !stencilActive_ && samples_ == 1;
  clearedColors_ = colorTargets_;
  for (int t = 0; t < colorTargets_; ++t) {
    const ColorTarget* c = fb.colors[size_t(t)];
    if (c && c->format() != ColorFormat::RGBA8_UNorm) spans_ = false;
  }
  for (const ColorTarget* c : fb.colors) {
    if (c) width_ = c->width(), height_ = c->height();
  }
  if (ds) width_ = ds->width(), height_ = ds->height();
  // The fast path's draws start with their targets' pending clears taken by
  // the renderer (or applied), so these pointers settle nothing.
  for (int t = 0; t < int(fb.colors.size()); ++t) {
    ColorTarget* c = fb.colors[size_t(t)];
    if (c && c->format() == ColorFormat::RGBA8_UNorm) {
      targetColor_[t] = PixelWindow::of(reinterpret_cast<uint32_t*>(c->pixel(0, 0)), c->width());
      colorWindow_[t] = targetColor_[t];
    }
  }
  if (ds) depthWindow_ = targetDepth_ = PixelWindow::of(fb.depthStencil->depthRow(0), ds->width());
  if (spans_) resolveSpanTargets();
}

bool FragmentBackend::tileMemoryAllowed(int x0, int y0, int x1, int y1) const {
  if (!spans_ || (!tileColorSlots_ && !depthStencilActive_)) return false;
  for (int t = 0; t < int(fb_.colors.size()); ++t) {
    for (int u = t + 1; u < int(fb_.colors.size()); ++u) {
      if (fb_.colors[size_t(t)] && fb_.colors[size_t(t)] == fb_.colors[size_t(u)]) return false;
    }
  }
  // Quads start at even pixels: one is cut only by an odd edge of the targets.
  const bool cutRight = x1 == width_ && (width_ & 1), cutBottom = y1 == height_ && (height_ & 1);
  return x0 < x1 && y0 < y1 && !cutRight && !cutBottom;
}

void FragmentBackend::beginTileMemory(TileMemory& memory, int x0, int y0, int x1, int y1,
                                      const TileStart& start) {
  tileX0_ = x0, tileY0_ = y0, tileX1_ = x1, tileY1_ = y1;
  const int w = x1 - x0, h = y1 - y0;
  memory.reserve(std::popcount(tileColorSlots_) + 1);
  int plane = 0;
  for (uint32_t m = tileColorSlots_; m; m &= m - 1) {
    const int t = std::countr_zero(m);
    const PixelWindow local = memory.window(plane++, x0, y0);
    if (start.clearedColors & (1u << t)) {
      fillPixels(local, x0, y0, w, h, start.colorWords[t]);
    } else {
      copyPixels(targetColor_[t], local, x0, y0, w, h);
    }
    colorWindow_[t] = local;
  }
  if (depthStencilActive_) {
    const PixelWindow local = memory.window(plane, x0, y0);
    if (start.depthCleared) {
      fillPixels(local, x0, y0, w, h, start.depthWord);
    } else {
      copyPixels(targetDepth_, local, x0, y0, w, h);
    }
    depthWindow_ = local;
    tileDepthWritten_ = start.depthCleared || state_.depth.writeEnable;
  }
}

void FragmentBackend::endTileMemory() {
  const int w = tileX1_ - tileX0_, h = tileY1_ - tileY0_;
  for (uint32_t m = tileColorSlots_; m; m &= m - 1) {
    const int t = std::countr_zero(m);
    streamPixels(colorWindow_[t], targetColor_[t], tileX0_, tileY0_, w, h);
    colorWindow_[t] = targetColor_[t];
  }
  if (depthStencilActive_) {
    if (tileDepthWritten_) streamPixels(depthWindow_, targetDepth_, tileX0_, tileY0_, w, h);
    depthWindow_ = targetDepth_;
  }
  finishStreaming();
}

void FragmentBackend::resolveSpanTargets() {
  for (int t = 0; t < colorTargets_; ++t) {
    ColorTarget* target = fb_.colors[size_t(t)];
    const BlendTargetState& b = state_.blend.targets[size_t(t)];
    if (!target || b.writeMask == 0) continue;
    SpanTarget& s = spanTargets_[spanTargetCount_++];
    s.output = t;
    s.words = color0Unorm8_ && t == 0;
    tileColorSlots_ |= 1u << t;
    s.writeBytes = rgba8::channelBytes(b.writeMask);
    if (!b.enable) continue;
    auto sourceByAlpha = [](BlendFactor f) { return f == BlendFactor::SrcAlpha || f == BlendFactor::One; };
    const bool over = b.colorOp == BlendOp::Add && b.alphaOp == BlendOp::Add &&
                      b.dstColor == BlendFactor::OneMinusSrcAlpha &&
                      b.dstAlpha == BlendFactor::OneMinusSrcAlpha && sourceByAlpha(b.srcColor) &&
                      sourceByAlpha(b.srcAlpha);
    s.blend = over ? SpanTarget::Blend::Over : SpanTarget::Blend::General;
    s.overColorByAlpha = b.srcColor == BlendFactor::SrcAlpha;
    s.overAlphaByAlpha = b.srcAlpha == BlendFactor::SrcAlpha;
    s.src1 = readsFactor(b, isSrc1Factor);
    s.constant = readsFactor(b, isConstantFactor);
    if (s.src1) clearedColors_ = std::max(clearedColors_, 2);
  }
  wholeStore_ = spanTargetCount_ == 1 && spanTargets_[0].blend == SpanTarget::Blend::Off &&
                spanTargets_[0].writeBytes == ~0u;
  if (depthStencilActive_) {
    const DepthFormat f = fb_.depthStencil->format();
    spanDepthFloat_ = f == DepthFormat::D32_Float || f == DepthFormat::D32_Float_S8_UInt;
  }
}

bool FragmentBackend::testDepthStencil(int x, int y, float z, bool frontFacing, int sample) {
  if (!depthStencilActive_) return true;
  DepthStencilTarget& ds = *fb_.depthStencil;
  const StencilFaceState& face = frontFacing ? state_.stencil.front : state_.stencil.back;
  uint8_t* stencil = stencilActive_ ? ds.stencilRow(y, sample) + x : nullptr;
  if (stencil && !stencilTest(face, *stencil)) {
    *stencil = applyStencilOp(face.failOp, *stencil, face.reference, face.writeMask);
    ++stats_.stencilFailed;
    return false;
  }
  uint32_t* depth = ds.depthRow(y, sample) + x;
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
  if (state_.depth.testEnable && state_.depth.writeEnable) {
    *depth = incoming;
    if (tracking_) quadWrites_.add(incoming, x, y);
  }
  return true;
}

// testDepthStencil for the four lanes of a quad inside the target, without
// stencil: the same encoding and comparison per lane. Returns the lanes of
// `live` that pass.
uint32_t FragmentBackend::testDepthQuad(int qx, int qy, FragmentLanes z, uint32_t live) {
  DepthStencilTarget& ds = *fb_.depthStencil;
  uint32_t* const row0 = depthWindow_.at(qx, qy);
  uint32_t* const row1 = depthWindow_.at(qx, qy + 1);
  uint32_t* const p[4] = {row0, row0 + 1, row1, row1 + 1};
  uint32_t word[4];
  for (int i = 0; i < 4; ++i) word[i] = ds.encodeDepth(z[i]);
  uint32_t pass = 0;
  const CompareOp op = state_.depth.compare;
  for (int i = 0; i < 4; ++i) pass |= uint32_t(compare(op, word[i], *p[i])) << i;
  pass &= live;
  stats_.depthFailed += uint64_t(std::popcount(live & ~pass));
  if (state_.depth.writeEnable) {
    for (uint32_t m = pass; m; m &= m - 1) {
      const int i = std::countr_zero(m);
      *p[i] = word[i];
      if (tracking_) quadWrites_.add(word[i], qx + kLaneX[i], qy + kLaneY[i]);
    }
  }
  return pass;
}

void FragmentBackend::setFragCoord(int qx, int qy, FragmentInput<FragmentLanes>& in) const {
  in.convention = state_.raster.convention;
  if (!readsFragCoord_) return;
  const bool openGL = state_.raster.convention == Convention::OpenGL;
  for (int i = 0; i < 4; ++i) {
    in.fragCoord.x.set(i, float(qx + kLaneX[i]) + 0.5f);
    const float yImage = float(qy + kLaneY[i]) + 0.5f;
    in.fragCoord.y.set(i, openGL ? float(height_) - yImage : yImage);
  }
}

void FragmentBackend::shadeQuad(int qx, int qy, uint32_t coverage, FragmentInput<FragmentLanes>& in,
                                FragmentLanes z) {
  if (samples_ > 1) {
    // A pixel-centre coverage decision (lines, points) covers every sample.
    uint32_t masks[4];
    float sampleZ[4][kMaxSamples];
    for (int i = 0; i < 4; ++i) {
      masks[i] = (coverage >> i) & 1u ? (1u << samples_) - 1u : 0u;
      for (int s = 0; s < samples_; ++s) sampleZ[i][s] = z[i];
    }
    shadeQuadSamples(qx, qy, masks, in, z, sampleZ);
    return;
  }
  setFragCoord(qx, qy, in);
  z = simd::clamp(z, FragmentLanes(minDepth_), FragmentLanes(maxDepth_));

  // The quad's four pixels all lie in the targets (not at a right or bottom
  // edge of odd size): the fast path's whole-quad loads and stores may run.
  const bool quadFast = fast_ && qx + 1 < width_ && qy + 1 < height_;
  const bool depthOnly = depthStencilActive_ && !stencilActive_;
  auto test = [&](FragmentLanes depth, uint32_t lanes) {
    if (!depthStencilActive_) return lanes;
    if (quadFast && depthOnly) return testDepthQuad(qx, qy, depth, lanes);
    for (uint32_t m = lanes; m; m &= m - 1) {
      const int i = std::countr_zero(m);
      if (!testDepthStencil(qx + kLaneX[i], qy + kLaneY[i], depth[i], in.frontFacing)) lanes &= ~(1u << i);
    }
    return lanes;
  };

  uint32_t live = coverage;
  if (earlyTests_) {
    live = test(z, live);
    if (!live) return;
  }

  FragmentOutput<FragmentLanes> out;
  out.depth = readsDepth_ ? z : FragmentLanes(std::numeric_limits<float>::quiet_NaN());
  shaders_.table->fragment(shaders_.fragmentShader, in, out);
  if (shaders_.table->color0Unorm8) out.colors[0] = unpackUnorm8(out.color0Unorm8);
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
    live = test(fragDepth, live);
  }
  if (!live) return;
  stats_.fragmentsPassed += uint64_t(std::popcount(live));
  writeColors(qx, qy, live, out, quadFast);
}

void FragmentBackend::writeColorsRgba8(const PixelWindow& pixels, const BlendTargetState& b, int qx, int qy,
                                       uint32_t mask, const Vec4<FragmentLanes>& src,
                                       const Vec4<FragmentLanes>& src1) {
  uint8_t* const row0 = reinterpret_cast<uint8_t*>(pixels.at(qx, qy));
  uint8_t* const row1 = reinterpret_cast<uint8_t*>(pixels.at(qx, qy + 1));
  const rgba8::Words4 old = rgba8::loadQuad(row0, row1);
  Vec4<FragmentLanes> color = src;
  if (b.enable) {
    BlendSources<FragmentLanes> s;
    s.src = clamp01(src);
    s.src1 = clamp01(src1);
    const Vec4f& k = state_.blend.constant;
    s.constant = clamp01(Vec4<FragmentLanes>(k.x, k.y, k.z, k.w));
    s.dst = {span::channel<4>(old, 0), span::channel<4>(old, 1), span::channel<4>(old, 2),
             span::channel<4>(old, 3)};
    color = blend(b, s);
  }
  // Masked channels and lanes keep the stored bytes (what the reference path's
  // read-convert-write of them gives back).
  const rgba8::Words4 keep = ~(rgba8::laneWords(mask) & rgba8::channelBytes(b.writeMask));
  rgba8::storeQuad(row0, row1, (span::pack<4>(color) & ~keep) | (old & keep));
}

void FragmentBackend::writeColors(int qx, int qy, uint32_t mask, const FragmentOutput<FragmentLanes>& out,
                                  bool quadFast) {
  for (int t = 0; t < colorTargets_; ++t) {
    ColorTarget* target = fb_.colors[size_t(t)];
    if (!target) continue;
    const BlendTargetState& b = state_.blend.targets[size_t(t)];
    if (b.writeMask == 0) continue;
    if (quadFast && target->format() == ColorFormat::RGBA8_UNorm) {
      writeColorsRgba8(colorWindow_[t], b, qx, qy, mask, out.colors[size_t(t)], out.colors[1]);
      continue;
    }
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

template <int N>
void FragmentBackend::shadeSpan(int qx, int qy, uint32_t coverage, FragmentInput<Float<N>>& in, Float<N> z) {
  shadeSpans<N, 1>(SpanBatch<1>{{qx}, {qy}, {coverage}}, &in, &z);
}

template void FragmentBackend::shadeSpan<8>(int, int, uint32_t, FragmentInput<Float<8>>&, Float<8>);
template void FragmentBackend::shadeSpan<16>(int, int, uint32_t, FragmentInput<Float<16>>&, Float<16>);

}  // namespace tessera::output
