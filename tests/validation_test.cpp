// API misuse: every bad input throws tessera::Error with the documented code and
// a message naming the problem, and nothing is drawn when a draw throws.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/tessera.hpp>

#include "render_test_util.hpp"

namespace tessera {
namespace {

constexpr int kS = 16;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// Runs f, which must throw Error with `code` and a message mentioning every one of
// `words` (case-insensitive).
void expectError(const std::function<void()>& f, ErrorCode code, std::initializer_list<const char*> words,
                 const std::string& what) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(int(e.code()), int(code))
        << what << ": code " << toString(e.code()) << ", message: " << e.what();
    const std::string m = lower(e.what());
    for (const char* w : words)
      EXPECT_NE(m.find(lower(w)), std::string::npos)
          << what << ": message '" << e.what() << "' does not mention '" << w << "'";
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": threw a non-tessera exception: " << e.what();
    return;
  }
  ADD_FAILURE() << what << ": did not throw";
}

// A valid draw of a full-target quad (6 vertices, attribute 0 at binding 0) into a colour
// target cleared to a sentinel and a depth/stencil target; each case breaks one thing.
struct Fixture {
  ColorTarget color{kS, kS};
  DepthStencilTarget ds{kS, kS, DepthFormat::D24_UNorm_S8_UInt};
  Framebuffer fb{{&color}, &ds};
  PipelineState state;
  std::vector<Vec4f> quad = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1},
                             {-1, -1, 0, 1}, {1, 1, 0, 1},  {-1, 1, 0, 1}};
  Buffer vertices = test::makeBuffer(quad);
  Buffer indices = Buffer::from(std::vector<uint32_t>{0, 1, 2, 3, 4, 5});
  VertexInputs inputs;
  DrawArgs args;
  test::PassThroughVs<0> vs;
  test::ConstantColorFs fs{{1, 0, 0, 1}};
  ShaderSet shaders = bindShaders(vs, fs);
  Renderer renderer;

  Fixture() {
    color.clear({0.2f, 0.4f, 0.6f, 0.8f});
    ds.clear(0.5f, 3);
    inputs.bindings = {{16, VertexRate::PerVertex, 1}};
    inputs.buffers = {&vertices};
    inputs.attributes = {{0, 0, VertexFormat::Float4, 0}};
    state.depth.testEnable = true;
    state.depth.compare = CompareOp::Always;
    state.stencil.enable = true;
    state.stencil.front.passOp = state.stencil.back.passOp = StencilOp::Replace;
    state.stencil.front.reference = state.stencil.back.reference = 9;
    args.count = 6;
  }
  void draw() { renderer.draw(fb, state, inputs, shaders, args); }
  void expectUntouched(const std::string& what) {
    const std::vector<uint8_t> rgba = color.toRGBA8();
    int changed = 0;
    for (int y = 0; y < kS; ++y)
      for (int x = 0; x < kS; ++x) {
        const uint8_t* p = &rgba[size_t(y * kS + x) * 4];
        changed += p[0] != 51 || p[1] != 102 || p[2] != 153 || p[3] != 204 || ds.stencil(x, y) != 3 ||
                   ds.depthRow(y)[x] != ds.encodeDepth(0.5f);
      }
    EXPECT_EQ(changed, 0) << what << ": pixels changed by a draw that threw";
  }
};

// Applies `breakIt` to a fresh fixture, expects the draw to throw, and that no pixel changed.
void expectDrawError(const std::function<void(Fixture&)>& breakIt, ErrorCode code,
                     std::initializer_list<const char*> words, const std::string& what) {
  Fixture f;
  breakIt(f);
  expectError([&] { f.draw(); }, code, words, what);
  f.expectUntouched(what);
}

TEST(ValidationTest, TheUnbrokenFixtureDraws) {
  // Guards every case below: without the breakage, the same draw succeeds and writes pixels.
  Fixture f;
  f.draw();
  EXPECT_EQ(test::red8(f.color, 5, 5), 255);
  EXPECT_EQ(f.ds.stencil(5, 5), 9);
}

TEST(ValidationTest, IndexedDrawPastTheEndOfTheIndexBufferThrowsOutOfRange) {
  expectDrawError(
      [](Fixture& f) {
        f.inputs.indexBuffer = &f.indices;
        f.args.indexed = true;
        f.args.count = 9;
      },
      ErrorCode::OutOfRange, {"index"}, "9 indices of 6");
  expectDrawError(
      [](Fixture& f) {
        f.inputs.indexBuffer = &f.indices;
        f.args.indexed = true;
        f.args.first = 4;
        f.args.count = 3;
      },
      ErrorCode::OutOfRange, {"index"}, "indices 4..6 of 6");
  expectDrawError(
      [](Fixture& f) {
        f.inputs.indexBuffer = &f.indices;
        f.inputs.indexOffset = 8;
        f.args.indexed = true;
      },
      ErrorCode::OutOfRange, {"index"}, "6 indices after an 8-byte offset");
}

// Index lists long enough for the eight-at-a-time range scan, in each type: a
// restart index among them is left out of the range (and without restart it is
// an index past the end), the greatest index decides the range wherever it
// lies, and a negative vertex number is reported at its position.
TEST(ValidationTest, LongIndexListsOfEveryTypeAreRangeChecked) {
  for (const IndexType type : {IndexType::UInt8, IndexType::UInt16, IndexType::UInt32}) {
    const uint32_t restart = type == IndexType::UInt8    ? 0xffu
                             : type == IndexType::UInt16 ? 0xffffu
                                                         : 0xffffffffu;
    const size_t size = type == IndexType::UInt8 ? 1 : type == IndexType::UInt16 ? 2 : 4;
    auto bytes = [&](const std::vector<uint32_t>& indices) {
      std::vector<std::byte> b;
      for (const uint32_t i : indices) {
        const auto* p = reinterpret_cast<const std::byte*>(&i);
        b.insert(b.end(), p, p + size);  // little endian
      }
      return Buffer::from(b);
    };
    // 27 indices: triangles of the quad's 6 vertices, a restart in the middle of a group of eight.
    std::vector<uint32_t> list;
    for (int i = 0; i < 24; ++i) list.push_back(uint32_t(i % 6));
    list.insert(list.begin() + 10, restart);
    list.insert(list.begin() + 11, {1, 2});
    const std::string what = "index type " + std::to_string(int(type));
    {
      Fixture f;
      const Buffer b = bytes(list);
      f.inputs.indexBuffer = &b;
      f.inputs.indexType = type;
      f.state.primitiveRestart = true;
      f.args.indexed = true;
      f.args.count = uint32_t(list.size());
      EXPECT_NO_THROW(f.draw()) << what;
      EXPECT_EQ(test::red8(f.color, 5, 5), 255) << what;
    }
    // Breaks the fixture into an indexed draw of `indices` (the buffer outlives the draw).
    Buffer indexBuffer;
    auto indexed = [&](const std::vector<uint32_t>& indices, bool restartOn, int32_t baseVertex) {
      indexBuffer = bytes(indices);
      return [&, count = uint32_t(indices.size()), restartOn, baseVertex](Fixture& f) {
        f.inputs.indexBuffer = &indexBuffer;
        f.inputs.indexType = type;
        f.state.primitiveRestart = restartOn;
        f.args.indexed = true;
        f.args.count = count;
        f.args.baseVertex = baseVertex;
      };
    };
    expectDrawError(indexed(list, false, 0), ErrorCode::OutOfRange, {"buffer"},
                    what + ": the restart index as a vertex");
    for (const size_t at : {size_t(3), size_t(17), size_t(25)}) {
      std::vector<uint32_t> bad = list;
      bad[at] = 6;  // one past the last vertex
      expectDrawError(indexed(bad, true, 0), ErrorCode::OutOfRange, {"buffer"},
                      what + ": index 6 at " + std::to_string(at));
    }
    std::vector<uint32_t> low = list;
    for (uint32_t& i : low) i = i == restart ? i : i + 2;
    low[19] = 1;  // 1 - 2: negative
    expectDrawError(indexed(low, true, -2), ErrorCode::OutOfRange,
                    {"index 1 at position 19", "baseVertex -2"}, what + ": negative vertex");
  }
}

// A list of more than two of validation's chunks of 2^18 indices is range-checked in chunks over the
// threads: a bad index is found in the first, a middle or the last chunk, the least and greatest indices
// set the range from whichever chunk holds them, and restart indices in any chunk are left out. Mostly
// restarts, so that the draws that pass validation draw a few triangles: the quad's first triangle in the
// first chunk and its second in the last, the first again in between.
TEST(ValidationTest, IndexListsOfManyChunksAreRangeCheckedOnEveryThreadCount) {
  constexpr uint32_t kRestart = 0xffffffffu;
  std::vector<uint32_t> list(600'000, kRestart);
  auto put = [&](size_t at, std::initializer_list<uint32_t> triangle) {
    std::copy(triangle.begin(), triangle.end(), list.begin() + std::ptrdiff_t(at));
  };
  put(10, {0, 1, 2});
  for (size_t at = 1'000; at < 590'000; at += 9'000) put(at, {1, 2, 0});
  put(599'100, {3, 4, 5});
  for (const int threads : {1, 2, 3}) {
    const std::string what = std::to_string(threads) + " threads";
    // The fixture as an indexed draw of `indices` with restarts (the buffer outlives the draw).
    auto indexed = [threads](const Buffer& indices, uint32_t count, int32_t baseVertex) {
      return [&indices, threads, count, baseVertex](Fixture& f) {
        f.renderer.setThreadCount(threads);
        f.inputs.indexBuffer = &indices;
        f.inputs.indexType = IndexType::UInt32;
        f.state.primitiveRestart = true;
        f.args.indexed = true;
        f.args.count = count;
        f.args.baseVertex = baseVertex;
      };
    };
    {
      Fixture f;
      const Buffer b = Buffer::from(list);
      indexed(b, uint32_t(list.size()), 0)(f);
      EXPECT_NO_THROW(f.draw()) << what;
      EXPECT_EQ(test::red8(f.color, 5, 5), 255) << what;
    }
    for (const size_t at : {size_t(5), size_t(300'001), size_t(599'999)}) {
      std::vector<uint32_t> bad = list;
      bad[at] = 6;  // one past the last vertex
      const Buffer b = Buffer::from(bad);
      expectDrawError(indexed(b, uint32_t(bad.size()), 0), ErrorCode::OutOfRange, {"buffer"},
                      what + ": index 6 at " + std::to_string(at));
    }
    // The least index, in the last chunk, below -baseVertex.
    std::vector<uint32_t> low = list;
    for (uint32_t& i : low) i = i == kRestart ? i : i + 2;
    low[598'765] = 1;
    const Buffer b = Buffer::from(low);
    expectDrawError(indexed(b, uint32_t(low.size()), -2), ErrorCode::OutOfRange,
                    {"index 1 at position 598765", "baseVertex -2"}, what + ": negative vertex");
  }
}

TEST(ValidationTest, IndexThatReadsAVertexPastTheEndOfItsBufferThrowsOutOfRange) {
  static const Buffer bad = Buffer::from(std::vector<uint32_t>{0, 1, 2, 3, 4, 6});
  expectDrawError(
      [](Fixture& f) {
        f.inputs.indexBuffer = &bad;
        f.args.indexed = true;
      },
      ErrorCode::OutOfRange, {"buffer"}, "index 6 of 6 vertices");
  expectDrawError(
      [](Fixture& f) {
        f.inputs.indexBuffer = &f.indices;
        f.args.indexed = true;
        f.args.baseVertex = 1;
      },
      ErrorCode::OutOfRange, {"buffer"}, "baseVertex 1 moves index 5 past the end");
  expectDrawError(
      [](Fixture& f) {
        f.inputs.indexBuffer = &f.indices;
        f.args.indexed = true;
        f.args.baseVertex = -1;
      },
      ErrorCode::OutOfRange, {"baseVertex"}, "baseVertex -1 makes index 0 negative");
  expectDrawError([](Fixture& f) { f.args.count = 7; }, ErrorCode::OutOfRange, {"buffer"}, "7 vertices of 6");
  expectDrawError([](Fixture& f) { f.args.first = 3; }, ErrorCode::OutOfRange, {"buffer"},
                  "vertices 3..8 of 6");
}

TEST(ValidationTest, PerInstanceAttributePastTheEndOfItsBufferThrowsOutOfRange) {
  static const Buffer two = test::makeBuffer({{0, 0, 0, 0}, {0, 0, 0, 0}});
  expectDrawError(
      [](Fixture& f) {
        f.inputs.bindings.push_back({16, VertexRate::PerInstance, 1});
        f.inputs.buffers.push_back(&two);
        f.inputs.attributes.push_back({1, 1, VertexFormat::Float4, 0});
        f.args.instanceCount = 3;
      },
      ErrorCode::OutOfRange, {"buffer"}, "instance 2 of 2 elements");
  // firstInstance is added after the divide: instance 0 of firstInstance 2 reads element 2.
  expectDrawError(
      [](Fixture& f) {
        f.inputs.bindings.push_back({16, VertexRate::PerInstance, 2});
        f.inputs.buffers.push_back(&two);
        f.inputs.attributes.push_back({1, 1, VertexFormat::Float4, 0});
        f.args.firstInstance = 2;
      },
      ErrorCode::OutOfRange, {"buffer"}, "firstInstance 2 with divisor 2 reads element 2 of 2");
}

TEST(ValidationTest, AttributeOffsetPlusSizePastTheStrideThrows) {
  Fixture f;
  f.inputs.attributes[0].offset = 8;  // 8 + 16 bytes of Float4 > stride 16
  expectError([&] { f.draw(); }, ErrorCode::OutOfRange, {"offset", "stride"}, "offset 8 + 16 > 16");
  f.expectUntouched("offset past stride");
}

TEST(ValidationTest, BadVertexLayoutsThrowInvalidArgument) {
  expectDrawError(
      [](Fixture& f) {
        f.inputs.bindings[0].rate = VertexRate::PerInstance, f.inputs.bindings[0].divisor = 0;
      },
      ErrorCode::InvalidArgument, {"divisor"}, "divisor 0");
  expectDrawError([](Fixture& f) { f.inputs.buffers[0] = nullptr; }, ErrorCode::InvalidArgument, {"null"},
                  "null buffer");
  expectDrawError(
      [](Fixture& f) {
        f.inputs.attributes.push_back({0, 0, VertexFormat::Float2, 0});
      },
      ErrorCode::InvalidArgument, {"location"}, "location used twice");
  expectDrawError([](Fixture& f) { f.inputs.attributes[0].location = kMaxVertexAttributes; },
                  ErrorCode::InvalidArgument, {"location"}, "location 16");
  expectDrawError([](Fixture& f) { f.args.indexed = true; }, ErrorCode::InvalidArgument, {"index buffer"},
                  "indexed draw without an index buffer");
  expectDrawError([](Fixture& f) { f.shaders = ShaderSet{}; }, ErrorCode::InvalidArgument, {"shader"},
                  "no shaders");
}

TEST(ValidationTest, MismatchedTargetSizesThrowMismatch) {
  {
    Fixture f;
    DepthStencilTarget small(kS / 2, kS, DepthFormat::D24_UNorm_S8_UInt);
    f.fb.depthStencil = &small;
    expectError([&] { f.draw(); }, ErrorCode::Mismatch, {"framebuffer"}, "depth 8x16 with colour 16x16");
    f.expectUntouched("depth size mismatch");
  }
  {
    Fixture f;
    ColorTarget other(kS, kS + 1);
    other.clear({0, 0, 0, 0});
    f.fb.colors.push_back(&other);
    expectError([&] { f.draw(); }, ErrorCode::Mismatch, {"framebuffer"}, "colour 16x17 with colour 16x16");
    f.expectUntouched("colour size mismatch");
    EXPECT_EQ(test::red8(other, 1, 1), 0);
  }
}

TEST(ValidationTest, OutOfRangeEnumValuesThrowInvalidArgumentNamingTheField) {
  struct Case {
    const char* word;
    std::function<void(Fixture&)> breakIt;
  };
  const Case cases[] = {
      {"topology", [](Fixture& f) { f.state.topology = Topology(200); }},
      {"convention", [](Fixture& f) { f.state.raster.convention = Convention(9); }},
      {"cullMode", [](Fixture& f) { f.state.raster.cullMode = CullMode(7); }},
      {"frontFace", [](Fixture& f) { f.state.raster.frontFace = FrontFace(5); }},
      {"provokingVertex", [](Fixture& f) { f.state.raster.provokingVertex = ProvokingVertex(4); }},
      {"compare", [](Fixture& f) { f.state.depth.compare = CompareOp(99); }},
      {"passOp", [](Fixture& f) { f.state.stencil.back.passOp = StencilOp(42); }},
      {"compare", [](Fixture& f) { f.state.stencil.front.compare = CompareOp(8); }},
      {"srcColor",
       [](Fixture& f) {
         f.state.blend.targets[0].enable = true;
         f.state.blend.targets[0].srcColor = BlendFactor(77);
       }},
      {"alphaOp",
       [](Fixture& f) {
         f.state.blend.targets[0].enable = true;
         f.state.blend.targets[0].alphaOp = BlendOp(5);
       }},
      {"format", [](Fixture& f) { f.inputs.attributes[0].format = VertexFormat(250); }},
      {"rate", [](Fixture& f) { f.inputs.bindings[0].rate = VertexRate(3); }},
      {"indexType",
       [](Fixture& f) {
         f.inputs.indexBuffer = &f.indices;
         f.inputs.indexType = IndexType(9);
         f.args.indexed = true;
       }},
  };
  for (const Case& c : cases) expectDrawError(c.breakIt, ErrorCode::InvalidArgument, {c.word}, c.word);
}

TEST(ValidationTest, ZeroSizedOrNonFiniteViewportThrowsInvalidArgument) {
  expectDrawError([](Fixture& f) { f.state.viewport = Viewport{0, 0, 0, kS, 0, 1}; },
                  ErrorCode::InvalidArgument, {"viewport"}, "viewport width 0");
  expectDrawError([](Fixture& f) { f.state.viewport = Viewport{0, 0, kS, 0, 0, 1}; },
                  ErrorCode::InvalidArgument, {"viewport"}, "viewport height 0");
  expectDrawError([](Fixture& f) { f.state.viewport = Viewport{0, 0, -4, kS, 0, 1}; },
                  ErrorCode::InvalidArgument, {"viewport"}, "negative viewport width");
  expectDrawError([](Fixture& f) { f.state.viewport = Viewport{0, 0, kS, kS, 0, 1.5f}; },
                  ErrorCode::InvalidArgument, {"depth"}, "depth range beyond 1");
}

TEST(ValidationTest, TargetsOfZeroNegativeOrTooLargeSizeThrow) {
  expectError([] { ColorTarget t(0, 10); }, ErrorCode::InvalidArgument, {"0"}, "ColorTarget(0, 10)");
  expectError([] { ColorTarget t(10, 0); }, ErrorCode::InvalidArgument, {"0"}, "ColorTarget(10, 0)");
  expectError([] { ColorTarget t(-3, 10); }, ErrorCode::InvalidArgument, {"-3"}, "ColorTarget(-3, 10)");
  expectError([] { ColorTarget t(kMaxTargetSize + 1, 1); }, ErrorCode::LimitExceeded, {"16385"},
              "ColorTarget too wide");
  expectError([] { ColorTarget t(1, kMaxTargetSize + 1); }, ErrorCode::LimitExceeded, {"16385"},
              "ColorTarget too tall");
  expectError([] { ColorTarget t(4, 4, ColorFormat(17)); }, ErrorCode::InvalidArgument, {"format"},
              "ColorFormat 17");
  expectError([] { DepthStencilTarget t(10, 0); }, ErrorCode::InvalidArgument, {"0"},
              "DepthStencilTarget(10, 0)");
  expectError([] { DepthStencilTarget t(kMaxTargetSize + 1, 2); }, ErrorCode::LimitExceeded, {"16385"},
              "DepthStencilTarget too wide");
  expectError([] { DepthStencilTarget t(4, 4, DepthFormat(6)); }, ErrorCode::InvalidArgument, {"format"},
              "DepthFormat 6");
  // The limit itself is allowed.
  EXPECT_NO_THROW(ColorTarget(kMaxTargetSize, 1));
}

}  // namespace
}  // namespace tessera
