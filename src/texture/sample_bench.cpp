// Micro-benchmark of filtered sampling: sampleGrad on 16 lanes (four 2x2 quads side by side, as the fast
// path's spans run a fragment shader) from W3's texture, 1024 x 1024 RGBA8 with its 11 levels, repeat
// addressing. Each span's texels are the footprint of 16 pixels 1/scale texels apart, so the level of
// detail is log2(scale): 0.5 magnifies, 1.3 and 2.7 are trilinear between two levels.
//
// Arguments: scale x 10, and the walk: 0 keeps every span in one 32 x 8 texel area (the texels stay in
// L1: the sampler's arithmetic alone), 1 walks spans along the rows of the texture as a floor's rows
// of pixels do (each new row of spans 2 / scale texel rows further), so caches behave as in W3.
// Items: samples (lanes).
#include <vector>

#include <benchmark/benchmark.h>

#include <tessera/texture/sample.hpp>

#include "bench/workloads.hpp"

namespace tessera::bench {
namespace {

constexpr int kLanes = 16;
constexpr int kSpans = 4096;

void BM_SampleTrilinear16(benchmark::State& state) {
  using F = Float<kLanes>;
  const float scale = float(state.range(0)) / 10.0f;
  const bool walk = state.range(1) != 0;
  const Texture texture = makeW3Texture();
  Sampler sampler;
  sampler.minFilter = Filter::Linear;
  sampler.magFilter = Filter::Linear;
  sampler.mipFilter = MipFilter::Linear;
  const float step = scale / 1024.0f;  // one pixel in texture coordinates
  // Lane 4q + i: quad q's pixel (i & 1, i >> 1).
  F laneX, laneY;
  for (int l = 0; l < kLanes; ++l)
    laneX.set(l, float(2 * (l / 4) + (l & 1))), laneY.set(l, float((l >> 1) & 1));
  std::vector<Vec2<float>> origins(kSpans);
  for (int k = 0; k < kSpans; ++k) {
    // 240 spans (1920 pixels) to a row of them, as in a 1080p frame.
    origins[size_t(k)] = walk ? Vec2<float>{float(k % 240) * 8.0f * step, float(k / 240) * 2.0f * step}
                              : Vec2<float>{float(k % 4) * 8.0f * step, 0.0f};
  }
  const Vec2<F> dx(F(step), F(0.0f)), dy(F(0.0f), F(step));
  F sum(0.0f);
  for (auto _ : state) {
    for (const Vec2<float>& o : origins) {
      const Vec2<F> uv(F(o.x) + laneX * F(step), F(o.y) + laneY * F(step));
      const Vec4<F> c = sampleGrad(texture, sampler, uv, dx, dy);
      sum = sum + c.x + c.y + c.z + c.w;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kSpans * kLanes);
}
BENCHMARK(BM_SampleTrilinear16)
    ->ArgNames({"scale10", "walk"})
    ->Args({5, 0})
    ->Args({13, 0})
    ->Args({13, 1})
    ->Args({27, 0})
    ->Args({27, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tessera::bench
