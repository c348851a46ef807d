#include "bench/workloads.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <tessera/core/error.hpp>
#include <tessera/math/functions.hpp>
#include <tessera/math/mat.hpp>
#include <tessera/math/transform.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/pipeline/renderer.hpp>
#include <tessera/pipeline/shader.hpp>
#include <tessera/pipeline/state.hpp>
#include <tessera/texture/sample.hpp>
#include <tessera/texture/sampler.hpp>
#include <tessera/texture/texture.hpp>

namespace tessera::bench {

Workload::Workload(std::string id, std::string name, std::string unit, double workPerFrame, int width,
                   int height, int samples)
    : color_(width, height, ColorFormat::RGBA8_UNorm),
      depth_(width, height, DepthFormat::D32_Float, samples),
      id_(std::move(id)),
      name_(std::move(name)),
      unit_(std::move(unit)),
      workPerFrame_(workPerFrame) {
  // Workload is neither copyable nor movable, so these pointers stay valid for its lifetime.
  if (samples > 1)
    multisampleColor_ = std::make_unique<ColorTarget>(width, height, ColorFormat::RGBA8_UNorm, samples);
  framebuffer_.colors = {multisampleColor_ ? multisampleColor_.get() : &color_};
  framebuffer_.depthStencil = &depth_;
}

void Workload::renderFrame() {
  renderer_.resetStats();
  ColorTarget& target = multisampleColor_ ? *multisampleColor_ : color_;
  target.clear(kClearColor);
  depth_.clear(1.0f);
  draw();
  if (multisampleColor_) multisampleColor_->resolveTo(color_);
}

namespace {

// ---- W1 / W2: 16 full-viewport quads in clip space ---------------------------------------------------

constexpr int kQuadCount = 16;
constexpr int kVerticesPerQuad = 6;

// One vertex of a quad: clip-space position and colour, as glpeer's interleaved buffer.
struct QuadVertex {
  float position[4];
  float color[4];
};

// Passes the colour through as 4 flat varyings: the colour is the same at every vertex of a quad, and
// glpeer's shaders declare it flat too, so no interpolation can change its bits.
struct FlatColorVertexShader {
  static constexpr int kVaryingCount = 4;
  static constexpr std::array<Interpolation, 4> kInterpolation{Interpolation::Flat, Interpolation::Flat,
                                                               Interpolation::Flat, Interpolation::Flat};
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    out.position = in.attributes[0];
    for (int i = 0; i < 4; ++i) out.varyings[i] = in.attributes[1][i];
  }
};

// The workloads' fragment shaders read varyings only: none needs fragCoord computed.
struct FlatColorFragmentShader {
  static constexpr bool kReadsFragCoord = false;
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    out.colors[0] = Vec4<F>(in.varyings[0], in.varyings[1], in.varyings[2], in.varyings[3]);
  }
};

// Quads in drawing order: W1 i = 0..15 (nearest first), W2 i = 15..0 (back to front). Quad i has clip
// z = i / 16 and colour (i / 16, 0.5, 1 - i / 16, alpha); its triangles ((-1, -1), (1, -1), (1, 1)) and
// ((-1, -1), (1, 1), (-1, 1)) are both counter-clockwise.
std::vector<QuadVertex> makeQuads(bool backToFront, float alpha) {
  constexpr float kCorners[kVerticesPerQuad][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, -1}, {1, 1}, {-1, 1}};
  std::vector<QuadVertex> vertices;
  vertices.reserve(kQuadCount * kVerticesPerQuad);
  for (int k = 0; k < kQuadCount; ++k) {
    const int i = backToFront ? kQuadCount - 1 - k : k;
    const float f = float(i) / float(kQuadCount);
    for (const auto& c : kCorners) vertices.push_back({{c[0], c[1], f, 1.0f}, {f, 0.5f, 1.0f - f, alpha}});
  }
  return vertices;
}

class OverdrawWorkload final : public Workload {
 public:
  OverdrawWorkload(bool blend, int width, int height)
      : Workload(blend ? "W2" : "W1", blend ? "overdraw-blend" : "overdraw-opaque", "Mfrag/s",
                 double(kQuadCount) * double(width) * double(height), width, height),
        vertices_(Buffer::from(makeQuads(blend, blend ? 0.25f : 1.0f))) {
    inputs_.bindings = {VertexBinding{sizeof(QuadVertex)}};
    inputs_.buffers = {&vertices_};
    inputs_.attributes = {
        VertexAttribute{0, 0, VertexFormat::Float4, offsetof(QuadVertex, position)},
        VertexAttribute{1, 0, VertexFormat::Float4, offsetof(QuadVertex, color)},
    };
    state_.topology = Topology::TriangleList;
    state_.raster.cullMode = CullMode::None;
    if (blend) {
      state_.depth.testEnable = false;
      BlendTargetState& b = state_.blend.targets[0];
      b.enable = true;
      b.srcColor = b.srcAlpha = BlendFactor::SrcAlpha;
      b.dstColor = b.dstAlpha = BlendFactor::OneMinusSrcAlpha;
      b.colorOp = b.alphaOp = BlendOp::Add;
    } else {
      state_.depth.testEnable = true;
      state_.depth.writeEnable = true;
      state_.depth.compare = CompareOp::Less;
    }
    shaders_ = bindShaders(vertexShader_, fragmentShader_);
  }

 protected:
  void draw() override {
    DrawArgs args;
    args.count = kQuadCount * kVerticesPerQuad;  // one batch of 32 triangles, as glpeer draws them
    renderer_.draw(framebuffer_, state_, inputs_, shaders_, args);
  }

 private:
  Buffer vertices_;
  VertexInputs inputs_;
  PipelineState state_;
  FlatColorVertexShader vertexShader_;
  FlatColorFragmentShader fragmentShader_;
  ShaderSet shaders_;
};

// ---- W4: a 512 x 1024 UV sphere, per-pixel Blinn-Phong ------------------------------------------------

struct SphereVertex {
  float position[3];
  float normal[3];
};

// Passes the world-space position and normal on (the sphere's model matrix is the identity).
struct PhongVertexShader {
  static constexpr int kVaryingCount = 6;
  Mat4<float> mvp;
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    const Vec4<F>& p = in.attributes[0];
    const Vec4<F>& n = in.attributes[1];
    out.position = mvp * Vec4<F>(p.x, p.y, p.z, F(1.0f));
    out.varyings[0] = p.x;
    out.varyings[1] = p.y;
    out.varyings[2] = p.z;
    out.varyings[3] = n.x;
    out.varyings[4] = n.y;
    out.varyings[5] = n.z;
  }
};

// WORKLOADS.md's W4 shading, written in the order of glpeer's GLSL (FS_PHONG) so that the float
// operations are the same ones, but for the power of 32, taken by squaring (llvmpipe's pow is
// its own approximation either way).
struct PhongFragmentShader {
  static constexpr bool kReadsFragCoord = false;
  Vec3f eye;    // world space
  Vec3f light;  // normalised, towards the light
  Vec3f base;
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    const Vec3<F> p(in.varyings[0], in.varyings[1], in.varyings[2]);
    const Vec3<F> n = normalize(Vec3<F>(in.varyings[3], in.varyings[4], in.varyings[5]));
    const Vec3<F> l(F(light.x), F(light.y), F(light.z));
    const Vec3<F> v = normalize(Vec3<F>(F(eye.x), F(eye.y), F(eye.z)) - p);
    const Vec3<F> h = normalize(l + v);
    const F zero(0.0f), one(1.0f);
    const F diffuse = F(0.1f) + F(0.9f) * max(dot(n, l), zero);
    // x^32 by five squarings: the same power without the general pow's log
    // and exp, which took a tenth of the frame at one thread.
    F x32 = max(dot(n, h), zero);
    for (int i = 0; i < 5; ++i) x32 = x32 * x32;
    const F specular = F(0.5f) * x32;
    const Vec3<F> c = Vec3<F>(F(base.x), F(base.y), F(base.z)) * diffuse + Vec3<F>(specular);
    out.colors[0] = Vec4<F>(clamp(c.x, zero, one), clamp(c.y, zero, one), clamp(c.z, zero, one), one);
  }
};

// Vertex (s, t) at polar angle pi s / stacks and azimuth 2 pi t / slices, computed in double and stored as
// float, normal = position; index s * (slices + 1) + t. The expressions are glpeer's (make_sphere), so that
// the double results, and so the floats, are the same.
std::vector<SphereVertex> makeSphereVertices(int stacks, int slices) {
  std::vector<SphereVertex> vertices;
  vertices.reserve(size_t(stacks + 1) * size_t(slices + 1));
  for (int s = 0; s <= stacks; ++s) {
    for (int t = 0; t <= slices; ++t) {
      const double polar = std::numbers::pi * s / stacks;
      const double azimuth = 2 * std::numbers::pi * t / slices;
      const float x = float(std::sin(polar) * std::cos(azimuth));
      const float y = float(std::cos(polar));
      const float z = float(std::sin(polar) * std::sin(azimuth));
      vertices.push_back({{x, y, z}, {x, y, z}});
    }
  }
  return vertices;
}

// Two triangles per cell, (v00, v11, v10) and (v00, v01, v11), cells in order of s, then t: both are
// counter-clockwise seen from outside.
std::vector<uint32_t> makeSphereIndices(int stacks, int slices) {
  std::vector<uint32_t> indices;
  indices.reserve(size_t(stacks) * size_t(slices) * 6);
  const auto id = [slices](int s, int t) { return uint32_t(s * (slices + 1) + t); };
  for (int s = 0; s < stacks; ++s) {
    for (int t = 0; t < slices; ++t) {
      const uint32_t v00 = id(s, t), v10 = id(s + 1, t), v01 = id(s, t + 1), v11 = id(s + 1, t + 1);
      indices.insert(indices.end(), {v00, v11, v10, v00, v01, v11});
    }
  }
  return indices;
}

int checkedSphereSize(int stacks, int slices) {
  // 2 * stacks * slices triangles must fit DrawArgs::count (3 indices each) and the indices uint32.
  if (stacks < 1 || slices < 1 || int64_t{stacks} * slices > (int64_t{1} << 28)) {
    throw Error(ErrorCode::InvalidArgument, "W4 sphere: " + std::to_string(stacks) + " stacks x " +
                                                std::to_string(slices) +
                                                " slices; each must be >= 1 and their product <= 2^28");
  }
  return 2 * stacks * slices;
}

class SphereWorkload final : public Workload {
 public:
  SphereWorkload(int width, int height, int stacks, int slices, int samples = 1)
      : Workload(samples == 1 ? "W4" : "W4-MSAA" + std::to_string(samples),
                 samples == 1 ? "triangles-1M" : "triangles-1M-msaa" + std::to_string(samples), "Mtri/s",
                 double(checkedSphereSize(stacks, slices)), width, height, samples),
        vertices_(Buffer::from(makeSphereVertices(stacks, slices))),
        indices_(Buffer::from(makeSphereIndices(stacks, slices))),
        indexCount_(uint32_t(checkedSphereSize(stacks, slices)) * 3u) {
    inputs_.bindings = {VertexBinding{sizeof(SphereVertex)}};
    inputs_.buffers = {&vertices_};
    inputs_.attributes = {
        VertexAttribute{0, 0, VertexFormat::Float3, offsetof(SphereVertex, position)},
        VertexAttribute{1, 0, VertexFormat::Float3, offsetof(SphereVertex, normal)},
    };
    inputs_.indexBuffer = &indices_;
    inputs_.indexType = IndexType::UInt32;

    state_.topology = Topology::TriangleList;
    state_.raster.cullMode = CullMode::Back;
    state_.raster.frontFace = FrontFace::CounterClockwise;
    state_.depth.testEnable = true;
    state_.depth.writeEnable = true;
    state_.depth.compare = CompareOp::Less;

    // The camera is built in double and rounded to float once, as the product proj * view: that is what
    // glpeer uploads as u_mvp. The aspect is the target's, so that smaller test versions show the same
    // round sphere; 1920.0 / 1080.0 and 16.0 / 9.0 are the same double.
    const Vec3d eye{0, 0, 3};
    const double fovy = 60.0 * std::numbers::pi / 180.0;  // perspective() takes radians
    const Mat4<double> projection = perspective(fovy, double(width) / double(height), 0.1, 100.0);
    const Mat4<double> view = lookAt(eye, Vec3d{0, 0, 0}, Vec3d{0, 1, 0});
    vertexShader_.mvp = Mat4<float>(projection * view);
    fragmentShader_.eye = Vec3f(eye);
    fragmentShader_.light = Vec3f(normalize(Vec3d{1, 1, 1}));
    fragmentShader_.base = Vec3f{0.8f, 0.3f, 0.2f};
    shaders_ = bindShaders(vertexShader_, fragmentShader_);
  }

 protected:
  void draw() override {
    DrawArgs args;
    args.count = indexCount_;
    args.indexed = true;
    renderer_.draw(framebuffer_, state_, inputs_, shaders_, args);
  }

 private:
  Buffer vertices_;
  Buffer indices_;
  uint32_t indexCount_;
  VertexInputs inputs_;
  PipelineState state_;
  PhongVertexShader vertexShader_;
  PhongFragmentShader fragmentShader_;
  ShaderSet shaders_;
};

// ---- W3: two textured planes, trilinear filtering -----------------------------------------------------

// Fragments WORKLOADS.md counts at 1920x1080 (glpeer's occlusion query): 98.3 % of the screen.
constexpr double kW3Fragments = 2039000.0;

// The world position's xz, halved, is the texture coordinate: glpeer's VS_TEX (v_uv = a_pos.xz * 0.5).
struct TexturedVertexShader {
  static constexpr int kVaryingCount = 2;
  Mat4<float> mvp;
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    const Vec4<F>& p = in.attributes[0];
    out.position = mvp * Vec4<F>(p.x, p.y, p.z, F(1.0f));
    out.varyings[0] = p.x * F(0.5f);
    out.varyings[1] = p.z * F(0.5f);
  }
};

// The fragment colour is the filtered texel (glpeer's FS_TEX: texture(u_tex, v_uv)); the texture and its
// sampler are bound once, as a descriptor is. The texel goes to the RGBA8 target as the RGBA8 word it is
// filtered in (sampleUnorm8, kColor0Unorm8): the same bytes as sample()'s floats stored, without the
// conversion to float and back.
struct TexturedFragmentShader {
  static constexpr bool kReadsFragCoord = false;
  static constexpr bool kColor0Unorm8 = true;
  SampledTexture texture;
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    out.color0Unorm8 = sampleUnorm8(texture, Vec2<F>(in.varyings[0], in.varyings[1]), in);
  }
};

// glpeer's plane(): corners a = (x0, z1), b = (x1, z1), c = (x1, z0), d = (x0, z0) at height y, as the
// triangles (a, b, c), (a, c, d) (normal +y) or (a, c, b), (a, d, c) (normal -y): both split along the
// diagonal from (x0, y, z1) to (x1, y, z0).
void appendPlane(std::vector<float>& v, float y, float x0, float x1, float z0, float z1, bool facingUp) {
  const float corners[4][3] = {{x0, y, z1}, {x1, y, z1}, {x1, y, z0}, {x0, y, z0}};
  constexpr int kUp[6] = {0, 1, 2, 0, 2, 3}, kDown[6] = {0, 2, 1, 0, 3, 2};
  for (int i = 0; i < 6; ++i) {
    const float* c = corners[facingUp ? kUp[i] : kDown[i]];
    v.insert(v.end(), {c[0], c[1], c[2]});
  }
}

class TexturedPlanesWorkload final : public Workload {
 public:
  TexturedPlanesWorkload(int width, int height)
      : Workload("W3", "texture-trilinear", "Mfrag/s",
                 kW3Fragments * (double(width) * double(height)) / (double(kDefaultWidth) * kDefaultHeight),
                 width, height),
        texture_(makeW3Texture()),
        // LINEAR_MIPMAP_LINEAR, LINEAR, REPEAT, no anisotropy.
        fragmentShader_{SampledTexture(texture_, Sampler::trilinear(AddressMode::Repeat))} {
    std::vector<float> positions;
    appendPlane(positions, -1.0f, -100.0f, 100.0f, -200.0f, 0.5f, true);   // floor, faces +y
    appendPlane(positions, +1.0f, -100.0f, 100.0f, -200.0f, 0.5f, false);  // ceiling, faces -y
    vertices_ = Buffer::from(positions);
    inputs_.bindings = {VertexBinding{3 * sizeof(float)}};
    inputs_.buffers = {&vertices_};
    inputs_.attributes = {VertexAttribute{0, 0, VertexFormat::Float3, 0}};

    state_.topology = Topology::TriangleList;
    state_.raster.cullMode = CullMode::None;
    state_.depth.testEnable = true;
    state_.depth.writeEnable = true;
    state_.depth.compare = CompareOp::Less;

    // As W4: proj * view built in double, rounded to float once (glpeer's u_mvp).
    const double fovy = 60.0 * std::numbers::pi / 180.0;
    const Mat4<double> projection = perspective(fovy, double(width) / double(height), 0.1, 100.0);
    const Mat4<double> view = lookAt(Vec3d{0, 0, 0}, Vec3d{0, 0, -1}, Vec3d{0, 1, 0});
    vertexShader_.mvp = Mat4<float>(projection * view);
    shaders_ = bindShaders(vertexShader_, fragmentShader_);
  }

 protected:
  void draw() override {
    DrawArgs args;
    args.count = 12;  // 4 triangles in one batch, as glpeer draws them
    renderer_.draw(framebuffer_, state_, inputs_, shaders_, args);
  }

 private:
  Texture texture_;
  TexturedFragmentShader fragmentShader_;  // after texture_, which it refers to
  Buffer vertices_;
  VertexInputs inputs_;
  PipelineState state_;
  TexturedVertexShader vertexShader_;
  ShaderSet shaders_;
};

}  // namespace

Texture makeW3Texture() {
  constexpr int kSize = 1024;
  Texture texture = Texture::make2D(TextureFormat::RGBA8_UNorm, kSize, kSize, 0);  // 11 levels
  std::vector<uint8_t> texels(size_t(kSize) * kSize * 4);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      uint8_t* p = &texels[(size_t(y) * kSize + size_t(x)) * 4];
      p[0] = (((x >> 3) ^ (y >> 3)) & 1) ? 230 : 40;
      p[1] = uint8_t((x * 7 + y * 13) & 255);
      p[2] = uint8_t((x ^ y) & 255);
      p[3] = 255;
    }
  }
  texture.upload(0, texels.data(), texels.size());        // row y = 0 is the t = 0 row
  texture.generateMipmaps(MipmapFilter::TruncatingBox8);  // (a + b + c + d) >> 2 per channel
  return texture;
}

std::vector<std::string> workloadIds() { return {"W1", "W2", "W3", "W4", "W4-MSAA4"}; }

std::unique_ptr<Workload> makeOverdrawOpaque(int width, int height) {
  return std::make_unique<OverdrawWorkload>(false, width, height);
}

std::unique_ptr<Workload> makeOverdrawBlend(int width, int height) {
  return std::make_unique<OverdrawWorkload>(true, width, height);
}

std::unique_ptr<Workload> makeTexturedPlanes(int width, int height) {
  return std::make_unique<TexturedPlanesWorkload>(width, height);
}

std::unique_ptr<Workload> makeTriangles1M(int width, int height, int stacks, int slices) {
  return std::make_unique<SphereWorkload>(width, height, stacks, slices);
}

std::unique_ptr<Workload> makeTriangles1MMsaa4(int width, int height, int stacks, int slices) {
  return std::make_unique<SphereWorkload>(width, height, stacks, slices, 4);
}

std::unique_ptr<Workload> makeWorkload(std::string_view id, const WorkloadOptions& options) {
  if (id == "W1") return makeOverdrawOpaque(options.width, options.height);
  if (id == "W2") return makeOverdrawBlend(options.width, options.height);
  if (id == "W3") return makeTexturedPlanes(options.width, options.height);
  if (id == "W4") return makeTriangles1M(options.width, options.height, options.stacks, options.slices);
  if (id == "W4-MSAA4")
    return makeTriangles1MMsaa4(options.width, options.height, options.stacks, options.slices);
  return nullptr;
}

}  // namespace tessera::bench
