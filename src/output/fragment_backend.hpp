// The back end of the pipeline for one 2x2 quad at a time: early or late
// depth/stencil testing, the fragment shader, blending and the colour writes
// (the "output merger").
//
// Early testing is used when the shader neither discards nor writes depth, as
// then the result is the same as testing after shading (OpenGL 4.6, 14.9.4).
#pragma once

#include <cstdint>

#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/shader.hpp>
#include <tessera/pipeline/state.hpp>
#include <tessera/pipeline/stats.hpp>

namespace tessera::output {

class FragmentBackend {
 public:
  FragmentBackend(const Framebuffer& fb, const PipelineState& state, const ShaderSet& shaders, float minDepth,
                  float maxDepth, PipelineStats& stats);

  // Shades the quad whose top-left pixel is (qx, qy) in image space. Bits 0..3
  // of `coverage` are the covered lanes (quad lane order); `in` holds the
  // interpolated inputs of all four lanes (helpers included) except fragCoord
  // x/y, which this fills; `z` is the window depth per lane.
  void shadeQuad(int qx, int qy, uint32_t coverage, FragmentInput<FragmentLanes>& in, FragmentLanes z);

  int height() const { return height_; }

 private:
  bool testDepthStencil(int x, int y, float z, bool frontFacing);
  void writeColors(int qx, int qy, uint32_t mask, const FragmentOutput<FragmentLanes>& out);

  const Framebuffer& fb_;
  const PipelineState& state_;
  const ShaderSet& shaders_;
  PipelineStats& stats_;
  float minDepth_, maxDepth_;
  int height_ = 0;
  bool earlyTests_ = true;
  bool depthStencilActive_ = false;
  bool stencilActive_ = false;
  int colorTargets_ = 0;
};

}  // namespace tessera::output
