// Blending (R8): OpenGL's blend equations and factors over any lane type.
//
//   result.rgb = op(src.rgb * srcFactor.rgb, dst.rgb * dstFactor.rgb)
//   result.a   = op(src.a * srcFactor.a, dst.a * dstFactor.a)
// Min and Max ignore the factors. For normalised targets the caller clamps
// src, src1 and the constant to [0, 1] first (OpenGL 4.6, 17.3.6.1).
#pragma once

#include <tessera/math/vec.hpp>
#include <tessera/pipeline/state.hpp>
#include <tessera/simd/lanes.hpp>

namespace tessera::output {

template <class F> struct BlendSources { Vec4<F> src, src1, dst, constant; };

// The factor for the colour channels (alpha = false) or the alpha channel.
// Always inlined: at 8 or 16 lanes a call passes several vectors through memory per span.
template <class F>
[[gnu::always_inline]] inline Vec4<F> blendFactor(BlendFactor f, const BlendSources<F>& s, bool alpha) {
  const F one(1.0f);
  auto all = [](F v) { return Vec4<F>(v, v, v, v); };
  switch (f) {
    case BlendFactor::Zero: return all(F(0.0f));
    case BlendFactor::One: return all(one);
    case BlendFactor::SrcColor: return s.src;
    case BlendFactor::OneMinusSrcColor: return Vec4<F>(one) - s.src;
    case BlendFactor::DstColor: return s.dst;
    case BlendFactor::OneMinusDstColor: return Vec4<F>(one) - s.dst;
    case BlendFactor::SrcAlpha: return all(s.src.w);
    case BlendFactor::OneMinusSrcAlpha: return all(one - s.src.w);
    case BlendFactor::DstAlpha: return all(s.dst.w);
    case BlendFactor::OneMinusDstAlpha: return all(one - s.dst.w);
    case BlendFactor::ConstantColor: return s.constant;
    case BlendFactor::OneMinusConstantColor: return Vec4<F>(one) - s.constant;
    case BlendFactor::ConstantAlpha: return all(s.constant.w);
    case BlendFactor::OneMinusConstantAlpha: return all(one - s.constant.w);
    case BlendFactor::SrcAlphaSaturate:
      // (f, f, f, 1) with f = min(As, 1 - Ad).
      return alpha ? all(one) : all(simd::min(s.src.w, one - s.dst.w));
    case BlendFactor::Src1Color: return s.src1;
    case BlendFactor::OneMinusSrc1Color: return Vec4<F>(one) - s.src1;
    case BlendFactor::Src1Alpha: return all(s.src1.w);
    case BlendFactor::OneMinusSrc1Alpha: return all(one - s.src1.w);
  }
  return all(F(0.0f));
}

// Whether any of b's factors reads the second source colour / the blend
// constant (so that the back end prepares them only then).
inline bool readsFactor(const BlendTargetState& b, bool (*is)(BlendFactor)) {
  return is(b.srcColor) || is(b.dstColor) || is(b.srcAlpha) || is(b.dstAlpha);
}
inline bool isSrc1Factor(BlendFactor f) {
  return f == BlendFactor::Src1Color || f == BlendFactor::OneMinusSrc1Color || f == BlendFactor::Src1Alpha ||
         f == BlendFactor::OneMinusSrc1Alpha;
}
inline bool isConstantFactor(BlendFactor f) {
  return f == BlendFactor::ConstantColor || f == BlendFactor::OneMinusConstantColor ||
         f == BlendFactor::ConstantAlpha || f == BlendFactor::OneMinusConstantAlpha;
}

template <class F> [[gnu::always_inline]] inline F blendOp(BlendOp op, F s, F sf, F d, F df) {
  switch (op) {
    case BlendOp::Add: return s * sf + d * df;
    case BlendOp::Subtract: return s * sf - d * df;
    case BlendOp::ReverseSubtract: return d * df - s * sf;
    case BlendOp::Min: return simd::min(s, d);
    case BlendOp::Max: return simd::max(s, d);
  }
  return s;
}

template <class F>
[[gnu::always_inline]] inline Vec4<F> blend(const BlendTargetState& b, const BlendSources<F>& s) {
  const Vec4<F> sc = blendFactor(b.srcColor, s, false), dc = blendFactor(b.dstColor, s, false);
  const Vec4<F> sa = blendFactor(b.srcAlpha, s, true), da = blendFactor(b.dstAlpha, s, true);
  return {blendOp(b.colorOp, s.src.x, sc.x, s.dst.x, dc.x), blendOp(b.colorOp, s.src.y, sc.y, s.dst.y, dc.y),
          blendOp(b.colorOp, s.src.z, sc.z, s.dst.z, dc.z), blendOp(b.alphaOp, s.src.w, sa.w, s.dst.w, da.w)};
}

}  // namespace tessera::output
