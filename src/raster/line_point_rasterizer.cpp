#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "raster/rasterizer.hpp"

namespace tessera::raster {

namespace {
// Image-space position snapped to the sub-pixel grid, as triangles are.
setup::WindowPosition snapped(const setup::ViewportTransform& vp, const float* v) {
  setup::WindowPosition w = vp.apply(v);
  w.x = float(setup::toFixed(w.x)) / float(kSubpixelOne);
  w.y = float(setup::toFixed(w.y)) / float(kSubpixelOne);
  return w;
}

bool inside(const setup::PixelRect& r, int x, int y) {
  return x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;
}
}  // namespace

bool rasterizeLine(const LineContext& ctx, const float* a, const float* b, const InterpolationInfo& info,
                   output::FragmentBackend& backend) {
  const setup::WindowPosition p0 = snapped(ctx.viewport, a), p1 = snapped(ctx.viewport, b);
  const float dx = p1.x - p0.x, dy = p1.y - p0.y;
  if (dx == 0.0f && dy == 0.0f) return false;
  const bool xMajor = std::fabs(dx) >= std::fabs(dy);
  // Work in (major, minor) coordinates.
  const float m0 = xMajor ? p0.x : p0.y, m1 = xMajor ? p1.x : p1.y;
  const float n0 = xMajor ? p0.y : p0.x, dn = xMajor ? dy : dx, dm = xMajor ? dx : dy;
  // Major-axis pixels whose centre c satisfies m0 <= c < m1 (or m1 < c <= m0).
  int first, last;
  if (dm > 0) {
    first = int(std::ceil(m0 - 0.5f));
    last = int(std::ceil(m1 - 0.5f)) - 1;
  } else {
    first = int(std::floor(m1 - 0.5f)) + 1;
    last = int(std::floor(m0 - 0.5f));
  }
  const float halfWidth = float(ctx.width) * 0.5f;

  // Fragments grouped by quad, in scan order.
  std::map<std::pair<int, int>, uint32_t> quads;
  const setup::PixelRect& r = ctx.scissor;
  const int clampFirst = std::max(first, xMajor ? r.x0 : r.y0);
  const int clampLast = std::min(last, (xMajor ? r.x1 : r.y1) - 1);
  for (int m = clampFirst; m <= clampLast; ++m) {
    const float c = float(m) + 0.5f;
    const float n = n0 + (c - m0) * (dn / dm);
    const int lo = int(std::ceil(n - halfWidth - 0.5f)), hi = int(std::ceil(n + halfWidth - 0.5f)) - 1;
    for (int k = lo; k <= hi; ++k) {
      const int x = xMajor ? m : k, y = xMajor ? k : m;
      if (!inside(r, x, y)) continue;
      quads[{y & ~1, x & ~1}] |= 1u << ((x & 1) | ((y & 1) << 1));
    }
  }
  if (quads.empty()) return false;

  const float len2 = dx * dx + dy * dy;
  const int offset = 4;
  FragmentInput<FragmentLanes> in;
  in.primitiveId = info.primitiveId;
  for (const auto& [key, coverage] : quads) {
    const int qy = key.first, qx = key.second;
    FragmentLanes t;
    for (int lane = 0; lane < 4; ++lane) {
      const float cx = float(qx + (lane & 1)) + 0.5f, cy = float(qy + (lane >> 1)) + 0.5f;
      t.set(lane, ((cx - p0.x) * dx + (cy - p0.y) * dy) / len2);
    }
    const FragmentLanes s = FragmentLanes(1.0f) - t;
    const FragmentLanes w0 = s * FragmentLanes(p0.invW), w1 = t * FragmentLanes(p1.invW);
    const FragmentLanes invSum = FragmentLanes(1.0f) / (w0 + w1);
    for (int k = 0; k < info.varyingCount; ++k) {
      const FragmentLanes a0(a[offset + k]), a1(b[offset + k]);
      switch (info.modes[k]) {
        case Interpolation::Smooth: in.varyings[k] = (w0 * a0 + w1 * a1) * invSum; break;
        case Interpolation::NoPerspective: in.varyings[k] = s * a0 + t * a1; break;
        case Interpolation::Flat: in.varyings[k] = FragmentLanes(info.flat[k]); break;
      }
    }
    const FragmentLanes z = s * FragmentLanes(p0.z) + t * FragmentLanes(p1.z);
    if (backend.readsFragCoord()) {
      in.fragCoord.z = z;
      in.fragCoord.w = s * FragmentLanes(p0.invW) + t * FragmentLanes(p1.invW);
    }
    backend.shadeQuad(qx, qy, coverage, in, z);
  }
  return true;
}

bool rasterizePoint(const PointContext& ctx, const float* v, const InterpolationInfo& info,
                    output::FragmentBackend& backend) {
  const setup::WindowPosition p = snapped(ctx.viewport, v);
  const float half = ctx.size * 0.5f;
  const float left = p.x - half, top = p.y - half;
  const setup::PixelRect& r = ctx.scissor;
  const int x0 = std::max(int(std::ceil(left - 0.5f)), r.x0);
  const int x1 = std::min(int(std::ceil(p.x + half - 0.5f)), r.x1);
  const int y0 = std::max(int(std::ceil(top - 0.5f)), r.y0);
  const int y1 = std::min(int(std::ceil(p.y + half - 0.5f)), r.y1);
  if (x0 >= x1 || y0 >= y1) return false;

  FragmentInput<FragmentLanes> in;
  in.primitiveId = info.primitiveId;
  for (int k = 0; k < info.varyingCount; ++k) {
    in.varyings[k] = FragmentLanes(info.modes[k] == Interpolation::Flat ? info.flat[k] : v[4 + k]);
  }
  const FragmentLanes z(p.z);
  if (backend.readsFragCoord()) {
    in.fragCoord.z = z;
    in.fragCoord.w = FragmentLanes(p.invW);
  }
  for (int qy = y0 & ~1; qy < y1; qy += 2) {
    for (int qx = x0 & ~1; qx < x1; qx += 2) {
      uint32_t coverage = 0;
      for (int lane = 0; lane < 4; ++lane) {
        const int x = qx + (lane & 1), y = qy + (lane >> 1);
        if (x >= x0 && x < x1 && y >= y0 && y < y1) coverage |= 1u << lane;
        in.pointCoord.x.set(lane, (float(x) + 0.5f - left) / ctx.size);
        in.pointCoord.y.set(lane, (float(y) + 0.5f - top) / ctx.size);
      }
      if (coverage) backend.shadeQuad(qx, qy, coverage, in, z);
    }
  }
  return true;
}

}  // namespace tessera::raster
