// The README's API example, kept compiling and checked: if this test has to
// change, the README changes with it.
#include <filesystem>

#include <gtest/gtest.h>

#include <tessera/tessera.hpp>

namespace {

using namespace tessera;

struct VertexShader {
  static constexpr int kVaryingCount = 3;
  Mat4f mvp;
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    out.position = mvp * in.attributes[0];
    for (int i = 0; i < 3; ++i) out.varyings[i] = in.attributes[1][i];
  }
};
struct FragmentShader {
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    out.colors[0] = Vec4<F>(in.varyings[0], in.varyings[1], in.varyings[2], F(1.0f));
  }
};

TEST(ReadmeExample, DrawsTheGouraudTriangleAndWritesAPng) {
  struct Vertex {
    float position[4], color[4];
  };
  std::vector<Vertex> vertices = {
      {{-1, -1, 0, 1}, {1, 0, 0, 1}}, {{1, -1, 0, 1}, {0, 1, 0, 1}}, {{0, 1, 0, 1}, {0, 0, 1, 1}}};
  Buffer buffer = Buffer::from(vertices);
  VertexInputs inputs;
  inputs.bindings = {VertexBinding{sizeof(Vertex)}};
  inputs.buffers = {&buffer};
  inputs.attributes = {{0, 0, VertexFormat::Float4, 0}, {1, 0, VertexFormat::Float4, 16}};

  ColorTarget color(640, 480);
  DepthStencilTarget depth(640, 480);
  color.clear({0.1f, 0.1f, 0.15f, 1.0f});
  depth.clear(1.0f);

  PipelineState state;
  state.depth.testEnable = true;
  VertexShader vs{Mat4f::identity()};
  FragmentShader fs;
  Renderer renderer;
  renderer.draw({{&color}, &depth}, state, inputs, bindShaders(vs, fs), DrawArgs{.count = 3});

  const std::string path = (std::filesystem::temp_directory_path() / "tessera_readme_triangle.png").string();
  Image8 image(640, 480);
  image.rgba = color.toRGBA8();
  writePng(path, image);

  const Image8 back = readPng(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back, image);
  // Top corners are the clear colour; the bottom-left pixel is almost pure red
  // (the red vertex is at the bottom-left), the top-centre pixel almost blue.
  EXPECT_EQ(back.at(0, 0)[0], 26);
  EXPECT_EQ(back.at(0, 0)[2], 38);
  EXPECT_GT(back.at(0, 479)[0], 250);
  EXPECT_GT(back.at(320, 1)[2], 245);
  EXPECT_EQ(renderer.stats().fragmentsPassed, 640u * 480u / 2u);
}

}  // namespace
