// Shared helpers for the rendering tests: pass-through shaders, buffers from
// vectors of Vec4f, one-call draws, pixel readers and a reference coverage test
// (fixed point, top-left rule) to compare rasterized pixel sets against.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/tessera.hpp>

namespace tessera::test {

// Attribute 0 is the clip position; attributes 1, 2, ... are copied into the
// varyings, four floats each (varying i = attribute 1 + i / 4, component i % 4).
template <int kVaryings = 0> struct PassThroughVs {
  static constexpr int kVaryingCount = kVaryings;
  template <class F> void operator()(const VertexInput<F>& in, VertexOutput<F>& out) const {
    out.position = in.attributes[0];
    for (int i = 0; i < kVaryings; ++i) out.varyings[i] = in.attributes[1 + i / 4][i % 4];
  }
};

template <class F> Vec4<F> broadcast(const Vec4f& c) { return Vec4<F>(F(c.x), F(c.y), F(c.z), F(c.w)); }

struct ConstantColorFs {
  Vec4f color{1.0f, 1.0f, 1.0f, 1.0f};
  template <class F> void operator()(const FragmentInput<F>&, FragmentOutput<F>& out) const {
    out.colors[0] = broadcast<F>(color);
  }
};

// Colour = varyings 0..3 (needs a vertex shader with at least 4 varyings).
struct VaryingColorFs {
  template <class F> void operator()(const FragmentInput<F>& in, FragmentOutput<F>& out) const {
    out.colors[0] = Vec4<F>(in.varyings[0], in.varyings[1], in.varyings[2], in.varyings[3]);
  }
};

inline Buffer makeBuffer(const std::vector<Vec4f>& data) { return Buffer::from(data); }

// Vertex streams owning their buffers: stream i is binding i, location i, Float4, stride 16.
class Streams {
 public:
  explicit Streams(const std::vector<std::vector<Vec4f>>& streams) {
    for (const auto& s : streams) buffers_.push_back(std::make_unique<Buffer>(makeBuffer(s)));
    for (size_t i = 0; i < streams.size(); ++i) {
      inputs.bindings.push_back(VertexBinding{16, VertexRate::PerVertex, 1});
      inputs.buffers.push_back(buffers_[i].get());
      inputs.attributes.push_back(VertexAttribute{uint32_t(i), uint32_t(i), VertexFormat::Float4, 0});
    }
  }
  VertexInputs inputs;

 private:
  std::vector<std::unique_ptr<Buffer>> buffers_;
};

// Draws positions (attribute 0) plus extra per-vertex streams (attributes 1, 2, ...)
// non-indexed with state.topology.
inline void drawArrays(Renderer& renderer, const Framebuffer& fb, const PipelineState& state,
                       const ShaderSet& shaders, const std::vector<Vec4f>& positions,
                       const std::vector<std::vector<Vec4f>>& extra = {}) {
  std::vector<std::vector<Vec4f>> all{positions};
  for (const auto& e : extra) all.push_back(e);
  Streams streams(all);
  DrawArgs args;
  args.count = uint32_t(positions.size());
  renderer.draw(fb, state, streams.inputs, shaders, args);
}

// drawArrays with the topology forced to a triangle list.
inline void drawTriangleList(Renderer& renderer, const Framebuffer& fb, PipelineState state,
                             const ShaderSet& shaders, const std::vector<Vec4f>& positions,
                             const std::vector<std::vector<Vec4f>>& extra = {}) {
  state.topology = Topology::TriangleList;
  drawArrays(renderer, fb, state, shaders, positions, extra);
}

// Indexed draw of positions (attribute 0) with 32-bit indices and state.topology.
inline void drawIndexed(Renderer& renderer, const Framebuffer& fb, const PipelineState& state,
                        const ShaderSet& shaders, const std::vector<Vec4f>& positions,
                        const std::vector<uint32_t>& indices, int32_t baseVertex = 0) {
  Streams streams({positions});
  const Buffer indexBuffer = Buffer::from(indices);
  streams.inputs.indexBuffer = &indexBuffer;
  streams.inputs.indexType = IndexType::UInt32;
  DrawArgs args;
  args.count = uint32_t(indices.size());
  args.indexed = true;
  args.baseVertex = baseVertex;
  renderer.draw(fb, state, streams.inputs, shaders, args);
}

// Clip position of a point given in image space (pixels, y down) of a full-target
// viewport, the same in both conventions. Exact for power-of-two sizes and
// coordinates that are multiples of 1/256.
inline Vec4f imageToClip(double x, double y, int width, int height, float z = 0.0f, float w = 1.0f) {
  const float nx = float(2.0 * x / width - 1.0), ny = float(1.0 - 2.0 * y / height);
  return {nx * w, ny * w, z * w, w};
}

// ---- pixel readers -----------------------------------------------------------
inline const uint8_t* rgba8(const ColorTarget& t, int x, int y) {
  return reinterpret_cast<const uint8_t*>(t.pixel(x, y));
}
inline uint8_t red8(const ColorTarget& t, int x, int y) { return rgba8(t, x, y)[0]; }

// Per-pixel mask (row-major, image space) of pixels whose red channel != 0.
inline std::vector<uint8_t> redMask(const ColorTarget& t) {
  std::vector<uint8_t> m(size_t(t.width()) * t.height());
  for (int y = 0; y < t.height(); ++y)
    for (int x = 0; x < t.width(); ++x) m[size_t(y) * t.width() + x] = t.read(x, y).x != 0.0f ? 1 : 0;
  return m;
}

inline int countNonZeroRed(const ColorTarget& t) {
  int n = 0;
  for (uint8_t v : redMask(t)) n += v;
  return n;
}

// "x,y x,y ..." of up to `limit` pixels where the two masks differ, for failure messages.
inline std::string maskDiff(const std::vector<uint8_t>& got, const std::vector<uint8_t>& want, int width,
                            int limit = 20) {
  std::string s;
  int n = 0, total = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    if (got[i] == want[i]) continue;
    ++total;
    if (n++ < limit)
      s += std::to_string(i % width) + "," + std::to_string(i / width) + (got[i] ? "(extra) " : "(missing) ");
  }
  return std::to_string(total) + " differing pixels: " + s;
}

// ---- reference coverage -------------------------------------------------------
// Window coordinates in image space snapped to 1/256 pixel (round half away from
// zero; tests keep their vertices on the sub-pixel grid so the rounding mode is moot).
inline int64_t snap(double v) { return int64_t(std::llround(v * kSubpixelOne)); }

// Whether the centre of pixel (px, py) is covered by the triangle a, b, c (image
// space, pixels) under the top-left rule as the image is seen, either winding.
inline bool referenceCovers(Vec2d a, Vec2d b, Vec2d c, int px, int py) {
  int64_t x[3] = {snap(a.x), snap(b.x), snap(c.x)}, y[3] = {snap(a.y), snap(b.y), snap(c.y)};
  int64_t area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
  if (area == 0) return false;
  if (area < 0) {  // make the interior the positive side: E > 0 to the right of the edge (y down)
    std::swap(x[1], x[2]);
    std::swap(y[1], y[2]);
  }
  const int64_t sx = int64_t(px) * kSubpixelOne + kSubpixelOne / 2,
                sy = int64_t(py) * kSubpixelOne + kSubpixelOne / 2;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const int64_t dx = x[j] - x[i], dy = y[j] - y[i];
    const int64_t e = dx * (sy - y[i]) - dy * (sx - x[i]);
    if (e > 0) continue;
    if (e < 0) return false;
    // On the edge: with the interior at E > 0, a top edge runs in +x (dy == 0, dx > 0),
    // a left edge runs in -y (the interior, to its right as seen, has larger x).
    const bool top = dy == 0 && dx > 0, left = dy < 0;
    if (!(top || left)) return false;
  }
  return true;
}

inline std::vector<uint8_t> referenceMask(int width, int height, const std::vector<Vec2d>& tris) {
  std::vector<uint8_t> m(size_t(width) * height);
  for (size_t t = 0; t + 2 < tris.size(); t += 3)
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        if (referenceCovers(tris[t], tris[t + 1], tris[t + 2], x, y)) m[size_t(y) * width + x] = 1;
  return m;
}

inline const char* name(Convention c) { return c == Convention::OpenGL ? "OpenGL" : "Direct3D"; }

}  // namespace tessera::test
