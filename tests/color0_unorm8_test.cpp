// FragmentOutput::color0Unorm8 (a shader declaring kColor0Unorm8) against colors[0]: a shader that writes
// sampleUnorm8's words gives the pixels of the same shader writing unpackUnorm8 of them as floats, and for
// isotropic RGBA8 lookups the pixels of the shader writing sample()'s floats, on the reference path and the
// fast path at every lane width. The states reach every way the back end takes colour 0: spans that store
// the words (blending off, whole and partial coverage, a write mask), blending in spans (over and general
// factors), quads (stencil), a multisampled target, a float target and a second target beside it.
#include <bit>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/tessera.hpp>
#include <tessera/texture/sample.hpp>

#include "render_test_util.hpp"

namespace tessera {
namespace {

enum class Output { Floats, FloatsOfWords, Words };

// Samples the texture at varyings 0, 1 and writes the texel as `kOutput` says; colour 1 is varyings 2, 3.
template <Output kOutput> struct TexelFs {
  static constexpr bool kColor0Unorm8 = kOutput == Output::Words;
  static constexpr int kColorOutputs = 2;
  static constexpr bool kReadsFragCoord = false;
  SampledTexture texture;
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    const Vec2<F> uv(in.varyings[0], in.varyings[1]);
    if constexpr (kOutput == Output::Floats) {
      out.colors[0] = sample(texture, uv, in);
    } else if constexpr (kOutput == Output::FloatsOfWords) {
      out.colors[0] = unpackUnorm8(sampleUnorm8(texture, uv, in));
    } else {
      out.color0Unorm8 = sampleUnorm8(texture, uv, in);
    }
    out.colors[1] = Vec4<F>(in.varyings[2], in.varyings[3], F(0.5f), F(1.0f));
  }
};

struct Scene {
  std::string name;
  ColorFormat format = ColorFormat::RGBA8_UNorm;
  int samples = 1;
  bool blend = false;
  std::optional<BlendTargetState> factors;  // else over: SrcAlpha, OneMinusSrcAlpha
  uint8_t writeMask = kWriteAll;
  bool stencil = false;
  bool secondTarget = false;
};

struct Path {
  RenderPath path;
  int lanes, threads;
};

// Random perspective triangles over a 96x64 target (odd spans at the edges, partial coverage), texture
// coordinates from -2 to 3 so that the level of detail crosses several levels.
std::vector<uint8_t> render(const Scene& s, const Path& p, const Texture& texture, const Sampler& sampler,
                            Output output) {
  constexpr int kWidth = 96, kHeight = 64;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> pos(-1.3f, 1.3f), w(0.4f, 3.0f), uv(-2.0f, 3.0f), unit(0.0f, 1.0f);
  std::vector<Vec4f> positions, varyings;
  for (int i = 0; i < 60; ++i) {
    for (int k = 0; k < 3; ++k) {
      const float vw = w(rng);
      positions.push_back({pos(rng) * vw, pos(rng) * vw, (unit(rng) * 2.0f - 1.0f) * vw, vw});
      varyings.push_back({uv(rng), uv(rng), unit(rng), unit(rng)});
    }
  }
  ColorTarget color(kWidth, kHeight, s.format, s.samples), second(kWidth, kHeight);
  DepthStencilTarget ds(kWidth, kHeight, s.stencil ? DepthFormat::D24_UNorm_S8_UInt : DepthFormat::D32_Float,
                        s.samples);
  color.clear({0.2f, 0.3f, 0.4f, 0.6f});
  second.clear({0.1f, 0.1f, 0.1f, 1.0f});
  ds.clear(1.0f, 0);
  PipelineState state;
  state.raster.cullMode = CullMode::None;
  state.depth.testEnable = true;
  state.depth.compare = CompareOp::Less;
  if (s.stencil) {
    state.stencil.enable = true;
    state.stencil.front.passOp = state.stencil.back.passOp = StencilOp::IncrementWrap;
  }
  for (BlendTargetState& b : state.blend.targets) {
    if (s.factors) {
      b = *s.factors;
    } else {
      b.srcColor = BlendFactor::SrcAlpha;
      b.dstColor = BlendFactor::OneMinusSrcAlpha;
      b.srcAlpha = BlendFactor::SrcAlpha;
      b.dstAlpha = BlendFactor::OneMinusSrcAlpha;
    }
    b.enable = s.blend;
    b.writeMask = s.writeMask;
  }
  state.blend.constant = {0.3f, 0.6f, 0.1f, 0.45f};

  Renderer renderer(p.threads);
  renderer.setPath(p.path);
  renderer.setLaneWidth(p.lanes);
  test::PassThroughVs<4> vs;
  const SampledTexture st(texture, sampler);
  const TexelFs<Output::Floats> floats{st};
  const TexelFs<Output::FloatsOfWords> floatsOfWords{st};
  const TexelFs<Output::Words> words{st};
  const ShaderSet shaders = output == Output::Floats          ? bindShaders(vs, floats)
                            : output == Output::FloatsOfWords ? bindShaders(vs, floatsOfWords)
                                                              : bindShaders(vs, words);
  const Framebuffer fb = s.secondTarget ? Framebuffer{{&color, &second}, &ds} : Framebuffer{{&color}, &ds};
  test::drawTriangleList(renderer, fb, state, shaders, positions, {varyings});

  std::vector<uint8_t> bytes;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      for (int sample = 0; sample < s.samples; ++sample) {
        const Vec4f v = s.samples > 1 ? color.readSample(x, y, sample) : color.read(x, y);
        for (const float c : {v.x, v.y, v.z, v.w}) {
          const uint32_t u = std::bit_cast<uint32_t>(c);
          bytes.insert(bytes.end(), {uint8_t(u), uint8_t(u >> 8), uint8_t(u >> 16), uint8_t(u >> 24)});
        }
      }
    }
  }
  if (s.secondTarget) {
    const std::vector<uint8_t> more = second.toRGBA8();
    bytes.insert(bytes.end(), more.begin(), more.end());
  }
  return bytes;
}

std::vector<Scene> scenes() {
  BlendTargetState additive;
  additive.srcColor = BlendFactor::ConstantColor;
  additive.dstColor = BlendFactor::One;
  additive.srcAlpha = BlendFactor::One;
  additive.dstAlpha = BlendFactor::OneMinusSrcAlpha;
  additive.colorOp = BlendOp::Add;
  additive.alphaOp = BlendOp::ReverseSubtract;
  std::vector<Scene> v(8);
  v[0].name = "blending off";
  v[1].name = "write mask R, B, A";
  v[1].writeMask = kWriteR | kWriteB | kWriteA;
  v[2].name = "over";
  v[2].blend = true;
  v[3].name = "general factors";
  v[3].blend = true;
  v[3].factors = additive;
  v[4].name = "stencil (quads)";
  v[4].blend = v[4].stencil = true;
  v[5].name = "4x multisampled";
  v[5].blend = true;
  v[5].samples = 4;
  v[6].name = "RGBA32F";
  v[6].blend = true;
  v[6].format = ColorFormat::RGBA32_Float;
  v[7].name = "second target";
  v[7].secondTarget = true;
  return v;
}

const Path kPaths[] = {{RenderPath::Reference, 4, 1},
                       {RenderPath::Fast, 4, 1},
                       {RenderPath::Fast, 8, 2},
                       {RenderPath::Fast, 16, 1},
                       {RenderPath::Fast, 16, 2}};

Texture noise(TextureFormat format, int width, int height) {
  Texture t = Texture::make2D(format, width, height, 0);
  std::mt19937 rng(3);
  std::span<uint8_t> bytes = t.levelData(0);
  for (auto& b : bytes) b = uint8_t(rng());
  t.generateMipmaps();
  return t;
}

TEST(Color0Unorm8, WordsGiveThePixelsOfTheirFloatsOnEveryPathAndState) {
  const Texture rgba = noise(TextureFormat::RGBA8_UNorm, 64, 32);
  const Texture srgb = noise(TextureFormat::SRGB8_A8, 32, 32);
  const Sampler samplers[] = {Sampler::trilinear(AddressMode::Repeat),
                              Sampler::bilinear(AddressMode::ClampToEdge),
                              Sampler::trilinear(AddressMode::MirroredRepeat, 4.0f)};
  for (const Scene& s : scenes()) {
    for (const Sampler& smp : samplers) {
      SCOPED_TRACE(s.name + ", maxAnisotropy " + std::to_string(smp.maxAnisotropy));
      // The declared meaning: colour 0 is unpackUnorm8 of the words.
      const std::vector<uint8_t> rgbaWords = render(s, kPaths[0], rgba, smp, Output::FloatsOfWords);
      const std::vector<uint8_t> srgbWords = render(s, kPaths[0], srgb, smp, Output::FloatsOfWords);
      const std::vector<uint8_t> rgbaFloats = render(s, kPaths[0], rgba, smp, Output::Floats);
      // Isotropic RGBA8 lookups are filtered as words: sample()'s floats are exactly their unpacked words.
      // Anisotropic probes are averaged in float, and sRGB texels filtered in float: their words are
      // rounded, which shows where floats are stored or blended.
      if (smp.maxAnisotropy < 2.0f) {
        EXPECT_TRUE(rgbaFloats == rgbaWords) << "isotropic RGBA8";
      }
      if (s.format == ColorFormat::RGBA32_Float) {
        EXPECT_NE(srgbWords, render(s, kPaths[0], srgb, smp, Output::Floats)) << "no sRGB texel rounded";
      }
      for (const Path& p : kPaths) {
        const std::string what = std::string(p.path == RenderPath::Fast ? "fast" : "reference") + ", lanes " +
                                 std::to_string(p.lanes) + ", threads " + std::to_string(p.threads);
        EXPECT_TRUE(render(s, p, rgba, smp, Output::Words) == rgbaWords) << "RGBA8 words, " << what;
        EXPECT_TRUE(render(s, p, rgba, smp, Output::Floats) == rgbaFloats) << "RGBA8 floats, " << what;
        EXPECT_TRUE(render(s, p, srgb, smp, Output::Words) == srgbWords) << "sRGB words, " << what;
      }
    }
  }
}

}  // namespace
}  // namespace tessera
