#include "pipeline/validate.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <tessera/core/error.hpp>
#include <tessera/simd/lanes.hpp>

#include "pipeline/thread_pool.hpp"

namespace tessera::pipeline {

namespace {

// The least and greatest of n indices, restart indices left out (lo > hi
// when there are none), eight at a time: a draw of a million triangles has
// three million.
struct IndexRange {
  uint32_t lo = UINT32_MAX, hi = 0;
};
template <class Index>
IndexRange indexRangeOf(const std::byte* p, uint64_t n, bool skipRestart, uint32_t restart) {
  using Words = simd::detail::VectorOf<uint32_t, 8>;
  using Indices = simd::detail::VectorOf<Index, 8>;
  Words lo = Words{} + UINT32_MAX, hi = Words{};
  const Words restartWords = Words{} + restart;
  uint64_t i = 0;
  for (; i + 8 <= n; i += 8) {
    Indices raw;
    std::memcpy(&raw, p + i * sizeof(Index), sizeof(raw));
    const Words v = __builtin_convertvector(raw, Words);
    const Words keep = skipRestart ? Words(v != restartWords) : Words{} + UINT32_MAX;
    lo = (v < lo) & keep ? v : lo;
    hi = (v > hi) & keep ? v : hi;
  }
  IndexRange r;
  for (int k = 0; k < 8; ++k) r.lo = std::min(r.lo, lo[k]), r.hi = std::max(r.hi, hi[k]);
  for (; i < n; ++i) {
    Index x;
    std::memcpy(&x, p + i * sizeof(Index), sizeof(x));
    if (skipRestart && uint32_t(x) == restart) continue;
    r.lo = std::min(r.lo, uint32_t(x));
    r.hi = std::max(r.hi, uint32_t(x));
  }
  return r;
}
IndexRange indexRangeOfType(const std::byte* p, IndexType type, uint64_t n, bool skipRestart,
                            uint32_t restart) {
  switch (type) {
    case IndexType::UInt8: return indexRangeOf<uint8_t>(p, n, skipRestart, restart);
    case IndexType::UInt16: return indexRangeOf<uint16_t>(p, n, skipRestart, restart);
    case IndexType::UInt32: return indexRangeOf<uint32_t>(p, n, skipRestart, restart);
  }
  return {};
}
// Indices per task where the pool shares the pass: W4's 3 M indices in 12 tasks.
constexpr uint64_t kRangeChunk = uint64_t(1) << 18;
// The range in chunks over the pool's threads, where there is one and more than two chunks: the least and
// greatest of the chunks' are the same whatever thread took which.
IndexRange indexRange(const std::byte* p, IndexType type, uint64_t n, bool skipRestart, uint32_t restart,
                      ThreadPool* pool) {
  if (!pool || n <= 2 * kRangeChunk) return indexRangeOfType(p, type, n, skipRestart, restart);
  const uint64_t size = indexTypeSize(type);
  std::vector<IndexRange> parts(size_t((n + kRangeChunk - 1) / kRangeChunk));
  pool->parallelFor(uint32_t(parts.size()), [&](uint32_t c, int) {
    const uint64_t from = c * kRangeChunk;
    parts[c] = indexRangeOfType(p + from * size, type, std::min(kRangeChunk, n - from), skipRestart, restart);
  });
  IndexRange r;
  for (const IndexRange& part : parts) r.lo = std::min(r.lo, part.lo), r.hi = std::max(r.hi, part.hi);
  return r;
}
[[noreturn]] void fail(ErrorCode code, const std::string& message) { throw Error(code, message); }

template <class E> void checkEnum(const char* field, E value, E last) {
  if (uint32_t(value) > uint32_t(last)) {
    fail(ErrorCode::InvalidArgument,
         std::string(field) + ": invalid enum value " + std::to_string(uint32_t(value)));
  }
}

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

void checkFinite(const char* field, float v) {
  if (!std::isfinite(v)) fail(ErrorCode::InvalidArgument, std::string(field) + " is not finite");
}

void validateState(const PipelineState& s, int width, int height) {
  checkEnum("PipelineState::topology", s.topology, Topology::TriangleFan);
  const RasterState& r = s.raster;
  checkEnum("RasterState::convention", r.convention, Convention::Direct3D);
  checkEnum("RasterState::cullMode", r.cullMode, CullMode::FrontAndBack);
  checkEnum("RasterState::frontFace", r.frontFace, FrontFace::Clockwise);
  if (r.provokingVertex) checkEnum("RasterState::provokingVertex", *r.provokingVertex, ProvokingVertex::Last);
  if (!(r.lineWidth > 0.0f && r.lineWidth <= 1024.0f)) {
    fail(ErrorCode::InvalidArgument,
         "RasterState::lineWidth " + std::to_string(r.lineWidth) + " is not in (0, 1024]");
  }
  if (!(r.pointSize > 0.0f && r.pointSize <= 4096.0f)) {
    fail(ErrorCode::InvalidArgument,
         "RasterState::pointSize " + std::to_string(r.pointSize) + " is not in (0, 4096]");
  }
  if (r.clipDistanceMask >> kMaxClipDistances) {
    fail(ErrorCode::InvalidArgument, "RasterState::clipDistanceMask " + std::to_string(r.clipDistanceMask) +
                                         " enables more than " + std::to_string(kMaxClipDistances) +
                                         " clip distances");
  }
  if (s.viewport) {
    const Viewport& v = *s.viewport;
    checkFinite("Viewport::x", v.x);
    checkFinite("Viewport::y", v.y);
    checkFinite("Viewport::width", v.width);
    checkFinite("Viewport::height", v.height);
    if (!(v.width > 0.0f && v.height > 0.0f)) {
      fail(ErrorCode::InvalidArgument, "Viewport: size " + std::to_string(v.width) + "x" +
                                           std::to_string(v.height) +
                                           " is empty (width and height must be > 0)");
    }
    if (v.width > 2.0f * kMaxTargetSize || v.height > 2.0f * kMaxTargetSize) {
      fail(ErrorCode::LimitExceeded, "Viewport: size " + std::to_string(v.width) + "x" +
                                         std::to_string(v.height) + " exceeds the limit of " +
                                         std::to_string(2 * kMaxTargetSize));
    }
    if (std::fabs(v.x) > 2.0f * kMaxTargetSize || std::fabs(v.y) > 2.0f * kMaxTargetSize) {
      fail(ErrorCode::LimitExceeded, "Viewport: origin (" + std::to_string(v.x) + ", " + std::to_string(v.y) +
                                         ") is outside +-" + std::to_string(2 * kMaxTargetSize));
    }
    if (!(v.minDepth >= 0.0f && v.minDepth <= 1.0f && v.maxDepth >= 0.0f && v.maxDepth <= 1.0f)) {
      fail(ErrorCode::InvalidArgument, "Viewport: depth range [" + std::to_string(v.minDepth) + ", " +
                                           std::to_string(v.maxDepth) + "] is not within [0, 1]");
    }
  }
  if (s.scissor && (s.scissor->width < 0 || s.scissor->height < 0)) {
    fail(ErrorCode::InvalidArgument,
         "Scissor: negative size " + sizeText(s.scissor->width, s.scissor->height));
  }
  (void)width;
  (void)height;
  const DepthState& d = s.depth;
  checkEnum("DepthState::compare", d.compare, CompareOp::Always);
  checkFinite("DepthState::biasConstant", d.biasConstant);
  checkFinite("DepthState::biasSlope", d.biasSlope);
  checkFinite("DepthState::biasClamp", d.biasClamp);
  for (const StencilFaceState* f : {&s.stencil.front, &s.stencil.back}) {
    checkEnum("StencilFaceState::failOp", f->failOp, StencilOp::DecrementWrap);
    checkEnum("StencilFaceState::depthFailOp", f->depthFailOp, StencilOp::DecrementWrap);
    checkEnum("StencilFaceState::passOp", f->passOp, StencilOp::DecrementWrap);
    checkEnum("StencilFaceState::compare", f->compare, CompareOp::Always);
  }
  for (const BlendTargetState& b : s.blend.targets) {
    checkEnum("BlendTargetState::srcColor", b.srcColor, BlendFactor::OneMinusSrc1Alpha);
    checkEnum("BlendTargetState::dstColor", b.dstColor, BlendFactor::OneMinusSrc1Alpha);
    checkEnum("BlendTargetState::srcAlpha", b.srcAlpha, BlendFactor::OneMinusSrc1Alpha);
    checkEnum("BlendTargetState::dstAlpha", b.dstAlpha, BlendFactor::OneMinusSrc1Alpha);
    checkEnum("BlendTargetState::colorOp", b.colorOp, BlendOp::Max);
    checkEnum("BlendTargetState::alphaOp", b.alphaOp, BlendOp::Max);
    if (b.writeMask > kWriteAll) {
      fail(ErrorCode::InvalidArgument,
           "BlendTargetState::writeMask " + std::to_string(b.writeMask) + " has bits above 15");
    }
  }
}

void validateFramebuffer(const Framebuffer& fb, int& width, int& height) {
  if (fb.colors.size() > size_t(kMaxColorTargets)) {
    fail(ErrorCode::LimitExceeded, "Framebuffer: " + std::to_string(fb.colors.size()) +
                                       " colour targets, at most " + std::to_string(kMaxColorTargets));
  }
  width = height = 0;
  std::string first;
  auto check = [&](const std::string& name, int w, int h) {
    if (width == 0) {
      width = w;
      height = h;
      first = name;
    } else if (w != width || h != height) {
      fail(ErrorCode::Mismatch, "Framebuffer: " + name + " is " + sizeText(w, h) + " but " + first + " is " +
                                    sizeText(width, height));
    }
  };
  int samples = 0;
  std::string firstSampled;
  auto checkSamples = [&](const std::string& name, int s) {
    if (samples == 0) {
      samples = s;
      firstSampled = name;
    } else if (s != samples) {
      fail(ErrorCode::Mismatch, "Framebuffer: " + name + " has " + std::to_string(s) + " samples but " +
                                    firstSampled + " has " + std::to_string(samples));
    }
  };
  for (size_t i = 0; i < fb.colors.size(); ++i) {
    if (fb.colors[i]) {
      check("colour target " + std::to_string(i), fb.colors[i]->width(), fb.colors[i]->height());
      checkSamples("colour target " + std::to_string(i), fb.colors[i]->samples());
    }
  }
  if (fb.depthStencil) {
    check("the depth/stencil target", fb.depthStencil->width(), fb.depthStencil->height());
    checkSamples("the depth/stencil target", fb.depthStencil->samples());
  }
  if (width == 0) fail(ErrorCode::InvalidArgument, "Framebuffer: no colour or depth/stencil target is bound");
}

void validateLayout(const VertexInputs& in) {
  if (in.bindings.size() > size_t(kMaxVertexBindings)) {
    fail(ErrorCode::LimitExceeded, "VertexInputs: " + std::to_string(in.bindings.size()) +
                                       " bindings, at most " + std::to_string(kMaxVertexBindings));
  }
  if (in.buffers.size() != in.bindings.size()) {
    fail(ErrorCode::Mismatch, "VertexInputs: " + std::to_string(in.bindings.size()) + " bindings but " +
                                  std::to_string(in.buffers.size()) + " buffers");
  }
  for (size_t i = 0; i < in.bindings.size(); ++i) {
    if (!in.buffers[i])
      fail(ErrorCode::InvalidArgument, "VertexInputs: buffer " + std::to_string(i) + " is null");
    checkEnum("VertexBinding::rate", in.bindings[i].rate, VertexRate::PerInstance);
    if (in.bindings[i].divisor == 0) {
      fail(ErrorCode::InvalidArgument, "VertexBinding " + std::to_string(i) + ": divisor 0 (must be >= 1)");
    }
  }
  if (in.attributes.size() > size_t(kMaxVertexAttributes)) {
    fail(ErrorCode::LimitExceeded, "VertexInputs: " + std::to_string(in.attributes.size()) +
                                       " attributes, at most " + std::to_string(kMaxVertexAttributes));
  }
  uint32_t seen = 0;
  for (const VertexAttribute& a : in.attributes) {
    const std::string name = "VertexAttribute at location " + std::to_string(a.location);
    if (a.location >= uint32_t(kMaxVertexAttributes)) {
      fail(ErrorCode::InvalidArgument, name + ": location must be < " + std::to_string(kMaxVertexAttributes));
    }
    if (seen & (1u << a.location)) fail(ErrorCode::InvalidArgument, name + ": location used twice");
    seen |= 1u << a.location;
    if (a.binding >= in.bindings.size()) {
      fail(ErrorCode::OutOfRange, name + ": binding " + std::to_string(a.binding) + " does not exist (" +
                                      std::to_string(in.bindings.size()) + " bindings)");
    }
    const uint32_t size = vertexFormatSize(a.format);
    if (size == 0)
      fail(ErrorCode::InvalidArgument, name + ": invalid format value " + std::to_string(int(a.format)));
    const uint32_t stride = in.bindings[a.binding].stride;
    if (stride != 0 && uint64_t(a.offset) + size > stride) {
      fail(ErrorCode::OutOfRange, name + ": offset " + std::to_string(a.offset) + " + " +
                                      std::to_string(size) + " bytes of " + toString(a.format) +
                                      " reads past the stride of " + std::to_string(stride));
    }
  }
}

// The element `element` of attribute `a` must lie inside its buffer.
void checkElement(const VertexInputs& in, const VertexAttribute& a, uint64_t element, const char* what) {
  const VertexBinding& b = in.bindings[a.binding];
  const uint64_t end = element * b.stride + a.offset + vertexFormatSize(a.format);
  const uint64_t size = in.buffers[a.binding]->size();
  if (end > size) {
    fail(ErrorCode::OutOfRange, "VertexAttribute at location " + std::to_string(a.location) + ": " + what +
                                    " " + std::to_string(element) + " reads bytes up to " +
                                    std::to_string(end) + " of buffer " + std::to_string(a.binding) +
                                    ", which has " + std::to_string(size) + " bytes");
  }
}
}  // namespace

uint32_t restartIndex(IndexType type) {
  switch (type) {
    case IndexType::UInt8: return 0xFFu;
    case IndexType::UInt16: return 0xFFFFu;
    case IndexType::UInt32: return 0xFFFFFFFFu;
  }
  return 0xFFFFFFFFu;
}

DrawExtent validateDraw(const Framebuffer& fb, const PipelineState& state, const VertexInputs& inputs,
                        const ShaderSet& shaders, const DrawArgs& args, ThreadPool* pool) {
  if (!shaders.table || !shaders.vertexShader || !shaders.fragmentShader) {
    fail(ErrorCode::InvalidArgument, "ShaderSet: no shaders bound (use bindShaders(vs, fs))");
  }
  DrawExtent extent;
  validateFramebuffer(fb, extent.width, extent.height);
  validateState(state, extent.width, extent.height);
  validateLayout(inputs);
  if (args.count == 0 || args.instanceCount == 0) return extent;

  // The vertices the draw reads.
  int64_t lo = INT64_MAX, hi = INT64_MIN;
  if (args.indexed) {
    if (!inputs.indexBuffer)
      fail(ErrorCode::InvalidArgument, "DrawArgs: indexed draw without an index buffer");
    checkEnum("VertexInputs::indexType", inputs.indexType, IndexType::UInt32);
    const uint64_t isz = indexTypeSize(inputs.indexType);
    const uint64_t end = inputs.indexOffset + (uint64_t(args.first) + args.count) * isz;
    if (inputs.indexOffset % isz != 0) {
      fail(ErrorCode::InvalidArgument, "VertexInputs::indexOffset " + std::to_string(inputs.indexOffset) +
                                           " is not a multiple of the index size " + std::to_string(isz));
    }
    if (end > inputs.indexBuffer->size()) {
      fail(ErrorCode::OutOfRange, "DrawArgs: indices " + std::to_string(args.first) + ".." +
                                      std::to_string(uint64_t(args.first) + args.count - 1) +
                                      " read bytes up to " + std::to_string(end) + " of an index buffer of " +
                                      std::to_string(inputs.indexBuffer->size()) + " bytes");
    }
    const uint32_t restart = restartIndex(inputs.indexType);
    const std::byte* indices = inputs.indexBuffer->bytes().data() + inputs.indexOffset + args.first * isz;
    const IndexRange range =
        indexRange(indices, inputs.indexType, args.count, state.primitiveRestart, restart, pool);
    if (range.lo <= range.hi) {
      // Adding baseVertex keeps the order, so the least and greatest
      // vertex numbers come from the least and greatest indices.
      lo = int64_t(range.lo) + args.baseVertex;
      hi = int64_t(range.hi) + args.baseVertex;
      if (lo < 0 || hi > int64_t(UINT32_MAX)) {
        // The first index that gives no vertex number, for the message.
        for (uint64_t i = args.first; i < uint64_t(args.first) + args.count; ++i) {
          const uint32_t index = readIndex(inputs, i);
          if (state.primitiveRestart && index == restart) continue;
          const int64_t v = int64_t(index) + args.baseVertex;
          if (v < 0 || v > int64_t(UINT32_MAX)) {
            fail(ErrorCode::OutOfRange,
                 "DrawArgs: index " + std::to_string(index) + " at position " + std::to_string(i) +
                     " plus baseVertex " + std::to_string(args.baseVertex) + " is not a valid vertex number");
          }
        }
      }
    }
  } else {
    lo = int64_t(args.first);  // baseVertex applies to indexed draws only
    hi = lo + args.count - 1;
    if (lo < 0 || hi > int64_t(UINT32_MAX)) {
      fail(ErrorCode::OutOfRange, "DrawArgs: vertices " + std::to_string(lo) + ".." + std::to_string(hi) +
                                      " are not valid vertex numbers");
    }
  }
  const uint64_t lastInstance = uint64_t(args.firstInstance) + args.instanceCount - 1;
  if (lastInstance > UINT32_MAX) fail(ErrorCode::OutOfRange, "DrawArgs: instance numbers exceed 2^32 - 1");
  extent.anyVertex = lo <= hi;
  if (extent.anyVertex) {
    extent.minVertex = uint32_t(lo);
    extent.maxVertex = uint32_t(hi);
  }
  for (const VertexAttribute& a : inputs.attributes) {
    const VertexBinding& b = inputs.bindings[a.binding];
    if (b.rate == VertexRate::PerVertex) {
      if (extent.anyVertex) checkElement(inputs, a, extent.maxVertex, "vertex");
    } else {
      checkElement(inputs, a, uint64_t(args.firstInstance) + (args.instanceCount - 1) / b.divisor,
                   "instance element");
    }
  }
  return extent;
}

}  // namespace tessera::pipeline
