// Fixed inputs shared by the stage micro-benchmarks (src/*/*_bench.cpp): a deterministic random
// generator, clip-space vertices placed at image positions, random small triangles, and a fast-path
// FragmentBackend over small targets. Everything here is seeded and uses only integer and basic float
// arithmetic, so every run (and every machine) feeds the stages the same triangles.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <tessera/core/limits.hpp>
#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/shader.hpp>
#include <tessera/pipeline/state.hpp>
#include <tessera/pipeline/stats.hpp>

#include "output/fragment_backend.hpp"
#include "raster/rasterizer.hpp"
#include "setup/triangle_setup.hpp"

namespace tessera::bench {

// splitmix64: the same sequence on every platform and standard library (the std distributions are
// implementation-defined).
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [lo, hi), from 24 random bits.
  float uniform(float lo, float hi) { return lo + (hi - lo) * (float(next() >> 40) * 0x1p-24f); }

 private:
  uint64_t state_;
};

// One vertex in the ClipVertex layout that setup reads: clip position, then varyings.
struct BenchVertex {
  std::array<float, 4 + kMaxVaryings> f{};
};

struct BenchTriangle {
  BenchVertex v[3];
  std::array<const float*, 3> pointers() const { return {v[0].f.data(), v[1].f.data(), v[2].f.data()}; }
};

// The OpenGL-convention transform of a full-target viewport, depth range [0, 1].
inline setup::ViewportTransform fullViewport(int width, int height) {
  return setup::ViewportTransform(Viewport{0, 0, float(width), float(height), 0, 1}, Convention::OpenGL,
                                  height);
}

// The clip-space vertex that fullViewport(width, height) maps to image position (x, y) (y down) and
// window depth z, with clip w = `w`; varying k is set to (k + 1) / 8 so that interpolation has work.
inline BenchVertex vertexAt(float x, float y, float z, float w, int width, int height, int varyings) {
  const float xd = 2.0f * x / float(width) - 1.0f, yd = 1.0f - 2.0f * y / float(height), zd = 2.0f * z - 1.0f;
  BenchVertex v;
  v.f[0] = xd * w;
  v.f[1] = yd * w;
  v.f[2] = zd * w;
  v.f[3] = w;
  for (int k = 0; k < varyings; ++k) v.f[size_t(4 + k)] = float(k + 1) * 0.125f;
  return v;
}

// `count` random triangles whose vertices lie within `size` pixels of a centre uniform in
// [x0, x1) x [y0, y1), at window depth `z`, with clip w in [1, maxW) per vertex (1: no perspective).
// Both windings occur about equally often; triangles of less than size^2 / 8 pixels are drawn again, so
// that every one covers pixels.
inline std::vector<BenchTriangle> randomTriangles(Rng& rng, int count, float size, float x0, float y0,
                                                  float x1, float y1, int width, int height, int varyings,
                                                  float z = 0.5f, float maxW = 1.0f) {
  std::vector<BenchTriangle> out;
  out.reserve(size_t(count));
  while (int(out.size()) < count) {
    const float cx = rng.uniform(x0, x1), cy = rng.uniform(y0, y1);
    float px[3], py[3];
    for (int i = 0; i < 3; ++i) {
      px[i] = cx + rng.uniform(-size, size);
      py[i] = cy + rng.uniform(-size, size);
    }
    const float area2 = (px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]);
    if (std::fabs(area2) < size * size / 4.0f) continue;
    BenchTriangle t;
    for (int i = 0; i < 3; ++i) {
      const float w = maxW > 1.0f ? rng.uniform(1.0f, maxW) : 1.0f;
      t.v[i] = vertexAt(px[i], py[i], z, w, width, height, varyings);
    }
    out.push_back(t);
  }
  return out;
}

inline setup::TriangleSetupContext setupContext(int width, int height, int varyings) {
  setup::TriangleSetupContext ctx;
  ctx.viewport = fullViewport(width, height);
  ctx.scissor = setup::PixelRect{0, 0, width, height};
  ctx.varyingCount = varyings;
  return ctx;
}

// ---- shaders and the back end -----------------------------------------------------------------------

// Passes attribute 0 through as the position: the cheapest vertex shader.
struct PositionVertexShader {
  static constexpr int kVaryingCount = 0;
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    out.position = in.attributes[0];
  }
};

// Writes nothing: with no colour outputs the back end stores no colour, so what is left of a fragment's
// cost is rasterization, interpolation and the depth test.
struct NullFragmentShader {
  static constexpr int kColorOutputs = 0;
  template <class F> void operator()(const FragmentInput<F>&, FragmentOutput<F>&) const {}
};

inline const ShaderSet& nullShaders() {
  static const PositionVertexShader vs;
  static const NullFragmentShader fs;
  static const ShaderSet set = bindShaders(vs, fs);
  return set;
}

// Smooth interpolation of `varyings` floats (the flat values point at zeros; no mode reads them).
inline raster::InterpolationInfo smoothInterpolation(int varyings) {
  static const std::array<Interpolation, kMaxVaryings> modes{};
  static const std::array<float, kMaxVaryings> flat{};
  raster::InterpolationInfo info;
  info.varyingCount = varyings;
  info.modes = modes.data();
  info.flat = flat.data();
  return info;
}

// A fast-path FragmentBackend with the null fragment shader over a width x height D32_Float depth
// target (or none), cleared to `clearDepth`; the depth test uses `compare` and writes when it passes.
class BackendFixture {
 public:
  BackendFixture(int width, int height, bool depthTest, CompareOp compare = CompareOp::Less,
                 float clearDepth = 1.0f) {
    if (depthTest) {
      depth_.emplace(width, height, DepthFormat::D32_Float);
      depth_->clear(clearDepth);
      fb_.depthStencil = &*depth_;
      state_.depth.testEnable = true;
      state_.depth.compare = compare;
    } else {
      // The back end takes its size from a target; one is needed even with nothing to write.
      color_.emplace(width, height, ColorFormat::RGBA8_UNorm);
      fb_.colors = {&*color_};
    }
    backend_ =
        std::make_unique<output::FragmentBackend>(fb_, state_, nullShaders(), 0.0f, 1.0f, stats_, true);
  }
  BackendFixture(const BackendFixture&) = delete;
  BackendFixture& operator=(const BackendFixture&) = delete;

  output::FragmentBackend& backend() { return *backend_; }
  PipelineStats& stats() { return stats_; }
  DepthStencilTarget* depth() { return depth_ ? &*depth_ : nullptr; }

 private:
  std::optional<ColorTarget> color_;
  std::optional<DepthStencilTarget> depth_;
  Framebuffer fb_;
  PipelineState state_;
  PipelineStats stats_;
  std::unique_ptr<output::FragmentBackend> backend_;
};

}  // namespace tessera::bench
