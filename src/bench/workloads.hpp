// The benchmark workloads of shared/bench/WORKLOADS.md, drawn through the public API:
//   W1 overdraw-opaque  16 full-screen quads, nearest first, depth test LESS (depth rejection);
//   W2 overdraw-blend   the same quads back to front, blending SRC_ALPHA / ONE_MINUS_SRC_ALPHA (fill rate);
//   W3 texture-trilinear  floor and ceiling planes with the 1024^2 procedural texture, LINEAR_MIPMAP_LINEAR
//                       (texture filtering rate);
//   W4 triangles-1M     a 512 x 1024 UV sphere, back faces culled, per-pixel Blinn-Phong (geometry rate).
// W5 (4x MSAA, shadow map) needs features the renderer does not have yet.
//
// A workload builds everything that is not part of a frame (buffers, shaders, state, targets) when it is
// made, so that renderFrame() times exactly what WORKLOADS.md times: the clear and the draws.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <tessera/pipeline/renderer.hpp>
#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/stats.hpp>
#include <tessera/texture/texture.hpp>

namespace tessera::bench {

constexpr int kDefaultWidth = 1920;
constexpr int kDefaultHeight = 1080;
constexpr int kDefaultStacks = 512;   // W4
constexpr int kDefaultSlices = 1024;  // W4

// The clear colour of every workload, (0.1, 0.1, 0.15, 1): stored as (26, 26, 38, 255).
constexpr Vec4f kClearColor{0.1f, 0.1f, 0.15f, 1.0f};

struct WorkloadOptions {
  int width = kDefaultWidth;  // smaller targets let tests and micro-benchmarks run the same code quickly
  int height = kDefaultHeight;
  int stacks = kDefaultStacks;  // W4 only
  int slices = kDefaultSlices;  // W4 only
};

class Workload {
 public:
  virtual ~Workload() = default;
  Workload(const Workload&) = delete;
  Workload& operator=(const Workload&) = delete;

  const std::string& id() const { return id_; }      // "W1"
  const std::string& name() const { return name_; }  // "overdraw-opaque"

  // One whole frame: clear colour and depth, then every draw. Pipeline statistics are reset first, so
  // stats() describes the last frame.
  void renderFrame();

  // The work one frame does, in unit(): fragments for W1/W2 (16 per pixel), W3's 2,039,000 fragments
  // (scaled by the pixel count at other sizes), triangles submitted for W4.
  double workPerFrame() const { return workPerFrame_; }
  // The throughput unit glpeer reports for this workload ("Mfrag/s" or "Mtri/s"); work / 1e6 per second.
  const std::string& unit() const { return unit_; }

  // The frame's image (resolved, for a multisampled workload).
  const ColorTarget& color() const { return color_; }
  const DepthStencilTarget& depth() const { return depth_; }
  const PipelineStats& stats() const { return renderer_.stats(); }
  // Threads of the renderer (<= 0: TESSERA_THREADS, else the machine's); the image does not depend on it.
  void setThreads(int threads) { renderer_.setThreadCount(threads); }
  int threads() const { return renderer_.threadCount(); }
  // The renderer, for choosing its path and lane width (tests, bench options).
  Renderer& renderer() { return renderer_; }
  int width() const { return color_.width(); }
  int height() const { return color_.height(); }

 protected:
  // samples > 1: the draws go to multisampled targets, resolved into color() at the end of each frame.
  Workload(std::string id, std::string name, std::string unit, double workPerFrame, int width, int height,
           int samples = 1);
  // The draws of one frame, after the targets have been cleared.
  virtual void draw() = 0;

  Renderer renderer_;
  ColorTarget color_;
  DepthStencilTarget depth_;
  std::unique_ptr<ColorTarget> multisampleColor_;  // set when samples > 1
  Framebuffer framebuffer_;

 private:
  std::string id_, name_, unit_;
  double workPerFrame_;
};

// The workloads implemented here, in order ("W1", "W2", "W3", "W4").
std::vector<std::string> workloadIds();

// Makes workload `id` ("W1", "W2", "W3" or "W4"); nullptr for any other name. Throws tessera::Error for a
// size the targets refuse, or a sphere with fewer than 1 stack or slice.
std::unique_ptr<Workload> makeWorkload(std::string_view id, const WorkloadOptions& options = {});

std::unique_ptr<Workload> makeOverdrawOpaque(int width = kDefaultWidth, int height = kDefaultHeight);
std::unique_ptr<Workload> makeOverdrawBlend(int width = kDefaultWidth, int height = kDefaultHeight);
// W3 at any target size (the aspect follows the target, as W4's).
std::unique_ptr<Workload> makeTexturedPlanes(int width = kDefaultWidth, int height = kDefaultHeight);
// W3's texture (also W5's floor): 1024 x 1024 RGBA8, texel (x, y) = ((((x >> 3) ^ (y >> 3)) & 1) ? 230 : 40,
// (7x + 13y) & 255, (x ^ y) & 255, 255), row y = 0 the t = 0 row, and the full 11-level chain with
// (a + b + c + d) >> 2 per channel (MipmapFilter::TruncatingBox8).
Texture makeW3Texture();
// stacks >= 1 and slices >= 1 (else tessera::Error InvalidArgument); 2 * stacks * slices triangles.
std::unique_ptr<Workload> makeTriangles1M(int width = kDefaultWidth, int height = kDefaultHeight,
                                          int stacks = kDefaultStacks, int slices = kDefaultSlices);
// W4 drawn into 4x multisampled colour and depth targets and resolved (id "W4-MSAA4"; not in
// WORKLOADS.md, so llvmpipe has no figure for it).
std::unique_ptr<Workload> makeTriangles1MMsaa4(int width = kDefaultWidth, int height = kDefaultHeight,
                                               int stacks = kDefaultStacks, int slices = kDefaultSlices);

}  // namespace tessera::bench
