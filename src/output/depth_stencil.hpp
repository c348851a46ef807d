// Depth and stencil tests (R9, R10): the comparison and the stencil update
// rules of OpenGL / Direct3D, shared by every path.
#pragma once

#include <cstdint>

#include <tessera/pipeline/state.hpp>

namespace tessera::output {

// `a OP b`, e.g. Less: a < b (the incoming value is a).
template <class T> bool compare(CompareOp op, T a, T b) {
  switch (op) {
    case CompareOp::Never: return false;
    case CompareOp::Less: return a < b;
    case CompareOp::Equal: return a == b;
    case CompareOp::LessOrEqual: return a <= b;
    case CompareOp::Greater: return a > b;
    case CompareOp::NotEqual: return a != b;
    case CompareOp::GreaterOrEqual: return a >= b;
    case CompareOp::Always: return true;
  }
  return false;
}

// The stencil value after `op`; only the bits of writeMask change.
inline uint8_t applyStencilOp(StencilOp op, uint8_t stored, uint8_t reference, uint8_t writeMask) {
  uint8_t v = stored;
  switch (op) {
    case StencilOp::Keep: return stored;
    case StencilOp::Zero: v = 0; break;
    case StencilOp::Replace: v = reference; break;
    case StencilOp::IncrementClamp: v = stored == 255 ? 255 : uint8_t(stored + 1); break;
    case StencilOp::DecrementClamp: v = stored == 0 ? 0 : uint8_t(stored - 1); break;
    case StencilOp::Invert: v = uint8_t(~stored); break;
    case StencilOp::IncrementWrap: v = uint8_t(stored + 1); break;
    case StencilOp::DecrementWrap: v = uint8_t(stored - 1); break;
  }
  return uint8_t((stored & ~writeMask) | (v & writeMask));
}

// The stencil test: (reference & readMask) OP (stored & readMask).
inline bool stencilTest(const StencilFaceState& s, uint8_t stored) {
  return compare(s.compare, uint8_t(s.reference & s.readMask), uint8_t(stored & s.readMask));
}

}  // namespace tessera::output
