// Shaders: plain C++ function objects, templates over a lane type.
//
// A vertex shader is a type with
//     static constexpr int kVaryingCount = N;                // floats it passes on, <= kMaxVaryings
//     template <class F> void operator()(const VertexInput<F>&, VertexOutput<F>&) const;
// and optionally `static constexpr std::array<Interpolation, N> kInterpolation`.
// A fragment shader is a type with
//     template <class F> void operator()(const FragmentInput<F>&, FragmentOutput<F>&) const;
// and optionally `kColorOutputs` (default 1), `kMayDiscard` and `kWritesDepth`
// (default false; a shader that discards or writes depth must say so, since
// that moves the depth test after shading), and `kReadsFragCoord` (default
// true; a shader that never reads FragmentInput::fragCoord may say false, and
// the pipeline then does not compute it: such a shader that reads it anyway
// sees NaN in every component and lane, on every path), and `kColor0Unorm8`
// (default false; a shader that says true writes colour 0 as RGBA8 words in
// FragmentOutput::color0Unorm8 instead of colors[0]).
//
// F is simd::Float<N>: the pipeline runs each shader on N invocations at once,
// with lanes that are inactive (outside the primitive, or 2x2-quad helpers)
// computed and ignored. Uniforms are the shader object's own members.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <limits>
#include <type_traits>

#include <tessera/core/limits.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/pipeline/state.hpp>
#include <tessera/simd/lanes.hpp>

namespace tessera {

enum class Interpolation : uint8_t {
  Smooth,         // perspective-correct (the default)
  NoPerspective,  // linear in window space
  Flat,           // the provoking vertex's value
};

template <class F> struct VertexInput {
  std::array<Vec4<F>, kMaxVertexAttributes> attributes;  // by location; unbound ones are (0, 0, 0, 1)
  simd::IntOf<F> vertexIndex;                            // index after baseVertex is added
  simd::IntOf<F> instanceIndex;  // from DrawArgs::firstInstance up (Vulkan InstanceIndex)
};

template <class F> struct VertexOutput {
  Vec4<F> position;  // clip space
  std::array<F, kMaxVaryings> varyings{};
  std::array<F, kMaxClipDistances> clipDistances{};  // read where RasterState::clipDistanceMask says
  F pointSize = F(1.0f);                             // read when RasterState::programPointSize
};

template <class F> struct FragmentInput {
  std::array<F, kMaxVaryings> varyings;
  // Window coordinates of the pixel centre in the draw's convention (OpenGL:
  // y up from the bottom), z the window depth, w = 1 / clip w.
  // NaN until the pipeline writes it (not at all for a shader whose
  // kReadsFragCoord is false).
  Vec4<F> fragCoord = Vec4<F>(F(std::numeric_limits<float>::quiet_NaN()));
  Vec2<F> pointCoord;  // points: (0, 0) top-left .. (1, 1) bottom-right of the point
  bool frontFacing = true;
  uint32_t primitiveId = 0;
  Convention convention = Convention::OpenGL;

  // Screen-space derivatives from the 2x2 quad (coarse: one value per quad),
  // in the convention's window axes.
  F dFdx(F v) const { return simd::ddx(v); }
  F dFdy(F v) const {
    const F d = simd::ddyImage(v);
    return convention == Convention::OpenGL ? -d : d;
  }
};

template <class F> struct FragmentOutput {
  std::array<Vec4<F>, kMaxColorTargets> colors{};
  // On entry the fragment's window depth where the draw reads depth (a depth or stencil test,
  // kWritesDepth, kReadsFragCoord), else NaN; read back when the shader declares kWritesDepth.
  F depth;
  simd::MaskOf<F> discarded{};  // lanes the shader killed
  void discard(simd::MaskOf<F> where) { discarded = discarded | where; }
  // Colour 0 as RGBA8 words (r in the low byte; pipeline/unorm8_color.hpp), read instead of colors[0]
  // when the shader declares kColor0Unorm8: the pipeline takes it as the colour unpackUnorm8(color0Unorm8).
  // An RGBA8 target without blending stores the words as they are, so a texel from sampleUnorm8 reaches
  // it without a conversion to float and back; blending and other formats see the unpacked floats.
  simd::IntOf<F> color0Unorm8{};
};

// ---- type-erased shader pairs ------------------------------------------------
// The pipeline calls shaders through a table of function pointers, one entry per
// lane width it runs; each entry is the shader template instantiated for that
// width, so the shader body is inlined into a loop over the batch.
using VertexLanes = Float<1>;    // the reference path shades one vertex at a time
using FragmentLanes = Float<4>;  // and one 2x2 quad at a time

template <int N>
using FragmentFunction = void (*)(const void* shader, const FragmentInput<Float<N>>& in,
                                  FragmentOutput<Float<N>>& out);

// The fast path's fragment entries shade a batch of spans (the back end
// passes up to four): in[s] into out[s] for each set bit s of `spans`. Each out[s] starts as the
// reference path's zeroed FragmentOutput in what the pipeline reads of it:
// colours [0, colors) (colour 0 as color0Unorm8 for a shader that declares
// kColor0Unorm8) and the discard mask; its depth is the caller's. One call per
// batch: a call per span would cost its setup and, as every vector register
// is caller-saved, the back end's constants reloaded after each. The resets
// are made here, next to the inlined shader, so that the compiler drops
// those the shader overwrites.
template <int N>
using FragmentSpansFunction = void (*)(const void* shader, const FragmentInput<Float<N>>* in,
                                       FragmentOutput<Float<N>>* out, uint32_t spans, int colors);

template <int N>
using VertexFunction = void (*)(const void* shader, const VertexInput<Float<N>>& in,
                                VertexOutput<Float<N>>& out);

struct ShaderTable {
  void (*vertex)(const void* shader, const VertexInput<VertexLanes>& in, VertexOutput<VertexLanes>& out);
  VertexFunction<8> vertex8;  // the fast path: 8 vertices at once
  FragmentFunction<4> fragment;
  // The fast path's wider entries: spans of 2 and 4 quads side by side, lanes
  // 4q..4q+3 being quad q (its pixels in quad lane order).
  FragmentSpansFunction<8> fragment8;
  FragmentSpansFunction<16> fragment16;
  int varyingCount;
  std::array<Interpolation, kMaxVaryings> interpolation;
  int colorOutputs;
  bool mayDiscard;
  bool writesDepth;
  bool readsFragCoord = true;
  bool color0Unorm8 = false;  // colour 0 comes in FragmentOutput::color0Unorm8
};

namespace detail {
template <class VS> constexpr std::array<Interpolation, kMaxVaryings> interpolationOf() {
  std::array<Interpolation, kMaxVaryings> r{};
  if constexpr (requires { VS::kInterpolation; }) {
    for (size_t i = 0; i < VS::kInterpolation.size(); ++i) r[i] = VS::kInterpolation[i];
  }
  return r;
}
template <class FS> constexpr int colorOutputsOf() {
  if constexpr (requires { FS::kColorOutputs; }) return FS::kColorOutputs;
  return 1;
}
template <class FS> constexpr bool mayDiscardOf() {
  if constexpr (requires { FS::kMayDiscard; }) return FS::kMayDiscard;
  return false;
}
template <class FS> constexpr bool writesDepthOf() {
  if constexpr (requires { FS::kWritesDepth; }) return FS::kWritesDepth;
  return false;
}
template <class FS> constexpr bool readsFragCoordOf() {
  if constexpr (requires { FS::kReadsFragCoord; }) return FS::kReadsFragCoord;
  return true;
}
template <class FS> constexpr bool color0Unorm8Of() {
  if constexpr (requires { FS::kColor0Unorm8; }) return FS::kColor0Unorm8;
  return false;
}

template <class VS, class FS> struct ShaderTableFor {
  static_assert(VS::kVaryingCount >= 0 && VS::kVaryingCount <= kMaxVaryings, "too many varyings");
  static_assert(colorOutputsOf<FS>() >= 0 && colorOutputsOf<FS>() <= kMaxColorTargets,
                "too many colour outputs");
  static_assert(!color0Unorm8Of<FS>() || colorOutputsOf<FS>() >= 1, "kColor0Unorm8 without a colour output");
  template <int N>
  static void vertexN(const void* s, const VertexInput<Float<N>>& in, VertexOutput<Float<N>>& out) {
    (*static_cast<const VS*>(s))(in, out);
  }
  template <int N>
  static void fragment(const void* s, const FragmentInput<Float<N>>& in, FragmentOutput<Float<N>>& out) {
    (*static_cast<const FS*>(s))(in, out);
  }
  template <int N>
  static void fragmentSpans(const void* s, const FragmentInput<Float<N>>* __restrict in,
                            FragmentOutput<Float<N>>* __restrict out, uint32_t spans, int colors) {
    const FS& shader = *static_cast<const FS*>(s);
    for (; spans; spans &= spans - 1) {
      const int k = std::countr_zero(spans);
      FragmentOutput<Float<N>>& o = out[k];
      for (int t = 1; t < colors; ++t) o.colors[size_t(t)] = Vec4<Float<N>>();
      o.discarded = simd::MaskOf<Float<N>>();
      // Colour 0 unconditionally, and last: a reset that the shader's own write to it follows is dropped.
      if constexpr (color0Unorm8Of<FS>()) {
        o.color0Unorm8 = simd::IntOf<Float<N>>(0);
      } else {
        o.colors[0] = Vec4<Float<N>>();
      }
      shader(in[k], o);
    }
  }
  static constexpr ShaderTable kTable{
      &vertexN<1>,        &vertexN<8>,         &fragment<4>,           &fragmentSpans<8>,
      &fragmentSpans<16>, VS::kVaryingCount,   interpolationOf<VS>(),  colorOutputsOf<FS>(),
      mayDiscardOf<FS>(), writesDepthOf<FS>(), readsFragCoordOf<FS>(), color0Unorm8Of<FS>()};
};
}  // namespace detail

// A vertex and a fragment shader bound for a draw. Non-owning: the shader
// objects must outlive the draw call.
struct ShaderSet {
  const ShaderTable* table = nullptr;
  const void* vertexShader = nullptr;
  const void* fragmentShader = nullptr;
};

template <class VS, class FS> ShaderSet bindShaders(const VS& vs, const FS& fs) {
  return ShaderSet{&detail::ShaderTableFor<VS, FS>::kTable, &vs, &fs};
}

}  // namespace tessera
