// The draw loop: validation, then per instance vertex shading (each vertex
// once, through a cache keyed by vertex number), primitive assembly, clipping
// and setup, one primitive at a time in submission order. Set-up triangles go
// either straight to the reference rasterizer or, on the fast path, into
// batches binned to tiles that render one after another or in parallel.
#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include <tessera/core/cache_line_allocator.hpp>
#include <tessera/core/error.hpp>
#include <tessera/pipeline/renderer.hpp>
#include <tessera/simd/gather.hpp>

#include "geometry/clipper.hpp"
#include "geometry/primitive_assembly.hpp"
#include "geometry/vertex_fetch.hpp"
#include "output/fragment_backend.hpp"
#include "pipeline/prefetch.hpp"
#include "pipeline/thread_pool.hpp"
#include "pipeline/tile_bins.hpp"
#include "pipeline/validate.hpp"
#include "raster/rasterizer.hpp"
#include "setup/triangle_cull.hpp"
#include "setup/triangle_setup.hpp"
#include "simd/transpose.hpp"

namespace tessera {

namespace {

using geometry::ClipVertex;

// The pixels a draw may touch, in image space: the target, the viewport's
// pixel centres and the scissor rectangle intersected.
setup::PixelRect drawRect(const PipelineState& s, const Viewport& vp, int width, int height) {
  const bool openGL = s.raster.convention == Convention::OpenGL;
  setup::PixelRect r{0, 0, width, height};
  auto intersect = [&r](int x0, int y0, int x1, int y1) {
    r.x0 = std::max(r.x0, x0);
    r.y0 = std::max(r.y0, y0);
    r.x1 = std::min(r.x1, x1);
    r.y1 = std::min(r.y1, y1);
  };
  // Pixels whose centres lie inside the viewport rectangle.
  const float top = openGL ? float(height) - (vp.y + vp.height) : vp.y;
  intersect(int(std::ceil(vp.x - 0.5f)), int(std::ceil(top - 0.5f)), int(std::ceil(vp.x + vp.width - 0.5f)),
            int(std::ceil(top + vp.height - 0.5f)));
  if (s.scissor) {
    const Scissor& sc = *s.scissor;
    const int sy = openGL ? height - (sc.y + sc.height) : sc.y;
    intersect(sc.x, sy, sc.x + sc.width, sy + sc.height);
  }
  if (r.x1 < r.x0) r.x1 = r.x0;
  if (r.y1 < r.y0) r.y1 = r.y0;
  return r;
}

// How a part keeps a set-up triangle for the threaded back end: the first
// bytes of its TriangleSetup, up to its last varying, then its primitive id
// and, where the draw has flat varyings, the provoking vertex's values of all
// its varyings (interpolation reads them from elsewhere in the
// single-threaded path). Set up on one thread and rasterized on another, a
// record's bytes cross between the cores' caches, so it takes as few whole
// cache lines as the draw's varyings allow: three for W4's six, where a
// whole TriangleSetup takes eight.
struct BinnedLayout {
  size_t setupBytes = 0;  // of the TriangleSetup
  size_t flatBytes = 0;
  BinnedLayout() = default;
  BinnedLayout(int varyings, bool flat)
      : setupBytes(offsetof(setup::TriangleSetup, varyings) + size_t(varyings) * sizeof(float[3])),
        flatBytes(flat ? size_t(varyings) * sizeof(float) : 0) {}
  size_t bytes() const { return setupBytes + sizeof(uint32_t) + flatBytes; }
  static size_t lines(size_t n) { return (n + pipeline::kCacheLine - 1) / pipeline::kCacheLine; }
  size_t stride() const { return lines(bytes()) * pipeline::kCacheLine; }
};

// Copies n cache lines, each by a fixed-size copy the compiler inlines (a call
// per triangle to copy a size known only at run time cost more than the copy).
void copyLines(std::byte* to, const std::byte* from, size_t n) {
  for (size_t i = 0; i < n; ++i)
    std::memcpy(to + i * pipeline::kCacheLine, from + i * pipeline::kCacheLine, pipeline::kCacheLine);
}

// fn(i, worker) for every i in [0, n): on the pool where there is one, else in order on the calling
// thread (worker 0).
template <class Fn> void forEachItem(pipeline::ThreadPool* pool, uint32_t n, Fn&& fn) {
  if (pool) {
    pool->parallelFor(n, fn);
  } else {
    for (uint32_t i = 0; i < n; ++i) fn(i, 0);
  }
}

static_assert(sizeof(setup::TriangleSetup) % pipeline::kCacheLine == 0 &&
                  alignof(setup::TriangleSetup) == pipeline::kCacheLine,
              "a record's lines are copied whole to and from a TriangleSetup");

bool isTriangleTopology(Topology t) {
  return t == Topology::TriangleList || t == Topology::TriangleStrip || t == Topology::TriangleFan;
}

}  // namespace

// A triangle whose vertices are shaded, waiting for the parallel front end.
struct PendingTriangle {
  uint32_t slot[3];
  uint32_t provoking;  // slot of the provoking vertex
  uint32_t primitiveId;
};

// Up to 16 consecutive triangles of a window, a lane each: what the front of
// setup takes at once. Lanes past the group's count repeat lane 0's slots, so
// that every lane reads a shaded vertex.
constexpr int kGroupLanes = 16;
struct TriangleGroup {
  uint32_t slot[3][kGroupLanes];    // vertex k of lane g's triangle
  uint32_t provoking[kGroupLanes];  // the slot of its provoking vertex
  uint32_t primitiveId[kGroupLanes];
};

// One part's set-up triangles, in order (BinnedLayout records a whole number
// of cache lines apart), and their bins: the part bins each triangle as it
// sets it up. Grows and is kept: after the first frames no record is
// allocated or cleared, and it grows a record at a time (the storage's
// capacity still doubles), so that no memory that no window fills is made
// resident.
class alignas(pipeline::kCacheLine) SetupPart {
 public:
  // Empties the part for records of `layout`.
  void clear(const BinnedLayout& layout) {
    size_ = 0;
    layout_ = layout;
    stride_ = layout.stride();
    bins.clear();
  }
  // Room for n triangles before the first is set up, so that the storage does not grow by copying (the
  // copies' old storage would stay resident); it stays untouched until used.
  void reserve(size_t n) { bytes_.reserve(n * stride_); }
  // Keeps triangle t, its primitive id and the provoking vertex's varyings `flat` (read only where the
  // draw has flat varyings) as triangle size(); returns its number.
  uint32_t add(const setup::TriangleSetup& t, uint32_t primitiveId, const float* flat) {
    const size_t at = size_ * stride_;
    // The record a few triangles on was last read by the back end, maybe on the other core.
    if (at + (kWriteAhead + 1) * stride_ <= bytes_.size())
      pipeline::prefetchForWrite(bytes_.data() + at + kWriteAhead * stride_, layout_.bytes());
    if (bytes_.size() < at + stride_) bytes_.resize(at + stride_);
    std::byte* record = bytes_.data() + at;
    copyLines(record, reinterpret_cast<const std::byte*>(&t), layout_.lines(layout_.setupBytes));
    std::memcpy(record + layout_.setupBytes, &primitiveId, sizeof primitiveId);
    if (layout_.flatBytes)
      std::memcpy(record + layout_.setupBytes + sizeof primitiveId, flat, layout_.flatBytes);
    return uint32_t(size_++);
  }
  // Triangle i: its TriangleSetup (the varyings past the draw's are left undefined), primitive id and,
  // where the draw has flat varyings, the provoking vertex's varyings into flat[0 ..].
  void load(size_t i, setup::TriangleSetup& t, uint32_t& primitiveId, float* flat) const {
    const std::byte* record = bytes_.data() + i * stride_;
    copyLines(reinterpret_cast<std::byte*>(&t), record, layout_.lines(layout_.setupBytes));
    std::memcpy(&primitiveId, record + layout_.setupBytes, sizeof primitiveId);
    if (layout_.flatBytes)
      std::memcpy(flat, record + layout_.setupBytes + sizeof primitiveId, layout_.flatBytes);
  }
  size_t size() const { return size_; }
  // Asks for the record of triangle i, set up maybe on the other core.
  void prefetch(size_t i) const { pipeline::prefetchForRead(bytes_.data() + i * stride_, layout_.bytes()); }

  pipeline::TileBins bins;  // of triangles 0 .. size() - 1

 private:
  // Triangles: without it W4 took 1.11x the time at two threads (16 and 32 no less than 8).
  static constexpr size_t kWriteAhead = 8;
  std::vector<std::byte, CacheLineAllocator<std::byte>> bytes_;
  BinnedLayout layout_;
  size_t stride_ = 0;
  size_t size_ = 0;
};

// Storage that outlives a draw, so that consecutive draws reuse it instead of
// allocating (and page-faulting in) tens of megabytes each time.
struct DrawScratch {
  std::vector<float> shaded;                       // post-transform vertices, ClipVertex layout, by slot
  std::vector<uint32_t> codes;                     // per slot: outside and clip code (geometry/clipper.hpp)
  std::vector<uint8_t> state;                      // per slot: kUnused, kNeeded, kShaded
  std::vector<raster::BlockRasterScratch> raster;  // per worker
  std::vector<output::TileMemory> tileMemory;      // per worker
  std::vector<PendingTriangle> pending;
  std::vector<uint32_t> busyTiles;  // the tiles of a batch with triangles in their bins
  std::vector<uint8_t> tileBusy;    // per tile: whether busyTiles has it (all 0 between batches)
  std::vector<SetupPart> parts;     // two sets of kSetupParts: a window's, and the batch's before it
  SetupPart serial;  // the batch of the calling thread's set-up (binned, without parallel set-up)
};

namespace {

enum : uint8_t { kUnused = 0, kNeeded = 1, kShaded = 2 };
// A vertex's two clip codes in 16 bits each, one word: the outside code in the low half, the clip code
// in the high half. Every plane has a bit, and W4's 525,825 vertices keep 2 MB less than in two words;
// one word per slot is one gather for 16 vertices. The stored outside code also has kNotFinite where the
// vertex's position is not finite, so that assembly finds invalid triangles in the codes it reads anyway.
constexpr uint16_t kPlaneBits = uint16_t((1u << geometry::kPlaneCount) - 1u);
constexpr uint16_t kNotFinite = uint16_t(1u << geometry::kPlaneCount);
constexpr int kClipCodeShift = 16;  // where the clip code starts in a slot's word
static_assert(geometry::kPlaneCount + 1 <= kClipCodeShift,
              "clip codes and the finiteness flag take 16 bits each");

// What one thread writes all the time (its counters, its hierarchical-Z
// bounds), a cache line apart from the next thread's: neighbours in a plain
// vector would share the line at their boundary and pass it back and forth.
template <class T> struct alignas(64) PerThread { T value{}; };
// Triangles the parallel front end sets up at once. Each window ends in two rounds of the pool (its
// parts, then the tiles of its batch), whose joins leave a thread waiting: 16384 gave W4 (a million
// triangles) 0.91x-0.94x the time of 4096 at two threads, 65536 no more than 16384.
constexpr size_t kSetupWindow = 16384;
constexpr uint32_t kSetupParts = 16;     // in this many parts (any thread count gives the same result)
constexpr uint32_t kVertexChunk = 2048;  // vertices per parallel vertex-shading task
constexpr uint32_t kIndexChunk = 65536;  // indices per parallel marking task

// Draw position -> vertex slot of an indexed draw's direct-mapped vertex cache,
// for one index type: the loops that read millions of indices resolve the type
// once, where vertexAt reads it per index. A copy, not the draw's members: a
// byte store may alias anything, and after each one a member would be loaded
// again through `this`.
template <class Index> struct IndexSlots {
  const std::byte* indices;  // at draw position 0
  int64_t offset;            // baseVertex - the draw's least vertex number
  uint32_t operator()(uint32_t pos) const {
    Index v;
    std::memcpy(&v, indices + uint64_t(pos) * sizeof(Index), sizeof(Index));
    return uint32_t(int64_t(v) + offset);
  }
  // The slots of positions pos .. pos + n - 1 into out[0 .. n - 1]: from one
  // pointer (positions apart might wrap), in adds that vectorize (int64(v) +
  // offset is a slot, below 2^32: the same low 32 bits).
  void slots(uint32_t pos, int n, uint32_t* out) const {
    const std::byte* p = indices + uint64_t(pos) * sizeof(Index);
    for (int i = 0; i < n; ++i) {
      Index v;
      std::memcpy(&v, p + size_t(i) * sizeof(Index), sizeof(Index));
      out[i] = uint32_t(v) + uint32_t(offset);
    }
  }
};
// The same for a draw without indices: a position is its slot.
struct SequentialSlots {
  uint32_t operator()(uint32_t pos) const { return pos; }
  void slots(uint32_t pos, int n, uint32_t* out) const {
    for (int i = 0; i < n; ++i) out[i] = pos + uint32_t(i);
  }
};

// slot[k][g] = the slot of vertex k of the triangle list's triangle g of a
// group, for g < count, the group's first triangle at draw position pos.
template <class SlotOf>
void slotsOfGroup(const SlotOf& slotOf, uint32_t pos, int count, uint32_t slot[3][kGroupLanes]) {
  if (count == kGroupLanes) {
    uint32_t records[3 * kGroupLanes];
    slotOf.slots(pos, 3 * kGroupLanes, records);
    simd::recordsOfThreeAsLanes(records, slot);
    return;
  }
  for (int g = 0; g < count; ++g) {
    for (int k = 0; k < 3; ++k) slot[k][g] = slotOf(pos + 3 * uint32_t(g) + uint32_t(k));
  }
}

// Everything one draw needs, set up once.
// The pending fast clears a draw applies tile by tile, just before it renders
// a tile (Renderer::draw fills these in: it alone reaches the targets'
// pending tiles). Tiles are numbered row by row in kTileSize squares.
struct TileClears {
  std::function<void(size_t tile)> colors;
  // Takes the clear of the tile of colour target `target` if it is pending
  // (without writing it); then true, with the RGBA8 word it leaves.
  std::function<bool(size_t tile, const ColorTarget* target, uint32_t& word)> takeColor;
  // Writes the depth/stencil clear of the tile if it is pending; then true,
  // with the depth word the tile now holds everywhere. With `take`, the
  // depth words are left for the caller to write.
  std::function<bool(size_t tile, uint32_t& word, bool take)> depthStencil;
  // Whether every target of the draw has its clear of the tile pending.
  std::function<bool(size_t tile)> allPending;
};

class DrawContext {
 public:
  DrawContext(const Framebuffer& fb, const PipelineState& state, const VertexInputs& inputs,
              const ShaderSet& shaders, const DrawArgs& args, const pipeline::DrawExtent& extent,
              PipelineStats& stats, pipeline::ThreadPool* pool, bool fast, int laneWidth,
              DrawScratch& scratch, const TileClears* clears, TileMemoryMode tileMemory)
      : fb_(fb),
        state_(state),
        inputs_(inputs),
        shaders_(shaders),
        args_(args),
        extent_(extent),
        stats_(stats),
        // Only points with a programmed size read the point size (drawPoint).
        layout_(shaders.table->varyingCount, state.raster.clipDistanceMask,
                state.topology == Topology::PointList && state.raster.programPointSize),
        viewport_(state.viewport.value_or(Viewport{0, 0, float(extent.width), float(extent.height), 0, 1})),
        transform_(viewport_, state.raster.convention, extent.height),
        rect_(drawRect(state, viewport_, extent.width, extent.height)),
        fetcher_(inputs),
        backend_(fb, state, shaders, transform_.minDepth, transform_.maxDepth, stats, fast),
        varyingGroups_(layout_.varyingCount, shaders.table->interpolation.data()),
        laneWidth_(laneWidth),
        tileMemory_(tileMemory),
        scratch_(scratch) {
    clears_ = clears;
    const Convention conv = state.raster.convention;
    provoking_ = state.raster.provokingVertex.value_or(conv == Convention::OpenGL ? ProvokingVertex::Last
                                                                                  : ProvokingVertex::First);
    planes_.guardX = std::max(1.0f, kGuardBandPixels / (viewport_.width * 0.5f));
    planes_.guardY = std::max(1.0f, kGuardBandPixels / (viewport_.height * 0.5f));
    planes_.zeroToOneDepth = conv == Convention::Direct3D;
    planes_.clipDepth = !state.raster.depthClamp;
    planes_.userMask = state.raster.clipDistanceMask;
    planes_.clipDistanceOffset = layout_.clipDistanceOffset();
    planes_.floatCount = layout_.floatCount;

    setup_.viewport = transform_;
    setup_.scissor = rect_;
    setup_.cullMode = state.raster.cullMode;
    setup_.frontFace = state.raster.frontFace;
    setup_.biasConstant = state.depth.biasConstant;
    setup_.biasSlope = state.depth.biasSlope;
    setup_.biasClamp = state.depth.biasClamp;
    if (fb.depthStencil) {
      setup_.depthBits = depthBits(fb.depthStencil->format());
      setup_.floatDepth = setup_.depthBits == 32;
    }
    setup_.varyingCount = layout_.varyingCount;
    setup_.samples = backend_.samples();
    interp_.varyingCount = layout_.varyingCount;
    interp_.modes = shaders.table->interpolation.data();
    interp_.groups = &varyingGroups_;
    if (fast && isTriangleTopology(state.topology)) {
      binned_ = true;
      tilesX_ = (extent.width + kTileSize - 1) / kTileSize;
      tilesY_ = (extent.height + kTileSize - 1) / kTileSize;
      if (pool && pool->threadCount() > 1) pool_ = pool;
    }
    if (fast && pool && pool->threadCount() > 1) vertexPool_ = pool;
    shadeAhead_ = fast;
  }

  void run() {
    for (uint32_t instance = 0; instance < args_.instanceCount; ++instance) {
      beginInstance(args_.firstInstance + instance);
      if (shadeAhead_ && direct_) {
        // The fast path shades the vertices the primitives will use up front,
        // 8 lanes wide and in parallel: a first pass of primitive assembly
        // marks them (so that exactly the vertices the reference path shades
        // are shaded).
        forEachSegment([this](uint32_t begin, uint32_t count) { markSegment(begin, count); });
        shadeMarked();
      }
      // Also with one thread, so that batches (and with them the per-batch
      // tile and hierarchical-Z counters) break at the same triangles at
      // every thread count.
      parallelSetup_ = binned_ && direct_;
      const bool listAhead = parallelSetup_ && shadeAhead_ && state_.topology == Topology::TriangleList;
      forEachSegment([this, listAhead](uint32_t begin, uint32_t count) {
        if (listAhead) {
          runTriangleList(begin, count);
        } else {
          runSegment(begin, count);
        }
      });
      // The next instance overwrites the shaded vertices these read.
      if (parallelSetup_) setUpPending();
    }
    renderPending();
  }

 private:
  // Calls fn(begin, count) for each run of the draw between primitive-restart indices.
  template <class Fn> void forEachSegment(Fn&& fn) {
    if (!args_.indexed) {
      fn(0, args_.count);
      return;
    }
    const uint32_t restart = pipeline::restartIndex(inputs_.indexType);
    uint32_t begin = 0;
    if (state_.primitiveRestart) {
      for (uint32_t i = 0; i < args_.count; ++i) {
        if (pipeline::readIndex(inputs_, uint64_t(args_.first) + i) == restart) {
          fn(begin, i - begin);
          begin = i + 1;
        }
      }
    }
    fn(begin, args_.count - begin);
  }

  void beginInstance(uint32_t instance) {
    instance_ = instance;
    primitiveId_ = 0;
    const size_t stride = size_t(layout_.floatCount);
    // A direct-mapped cache over the vertex numbers the draw reads when that
    // range is small (all of them when not indexed), else a hash map from
    // vertex number to slot. Slots are never read before they are shaded, so
    // the storage is not cleared, only the per-slot state.
    const uint64_t range =
        args_.indexed ? uint64_t(extent_.maxVertex) - extent_.minVertex + 1 : uint64_t(args_.count);
    direct_ = !args_.indexed || range <= uint64_t(args_.count) * 4 + 1024;
    slots_.clear();
    const size_t slots = direct_ ? size_t(range) : 0;
    if (scratch_.shaded.size() < slots * stride) scratch_.shaded.resize(slots * stride);
    if (scratch_.codes.size() < slots) scratch_.codes.resize(slots);
    scratch_.state.assign(slots, kUnused);
  }

  // The vertex number and the slot of position `pos` (0..count-1) of the draw.
  std::pair<uint32_t, size_t> vertexAt(uint32_t pos) const {
    if (!args_.indexed) return {args_.first + pos, pos};
    const uint32_t vertex =
        uint32_t(int64_t(pipeline::readIndex(inputs_, uint64_t(args_.first) + pos)) + args_.baseVertex);
    return {vertex, direct_ ? size_t(vertex - extent_.minVertex) : 0};
  }

  // fn(slotOf) with slotOf(pos) the slot of draw position pos, the index type resolved once (a direct-
  // mapped cache only).
  template <class Fn> void withSlots(Fn&& fn) const {
    if (!args_.indexed) return fn(SequentialSlots{});
    const std::byte* base = inputs_.indexBuffer->bytes().data() + inputs_.indexOffset;
    const uint64_t first = args_.first;
    const int64_t offset = args_.baseVertex - int64_t(extent_.minVertex);
    switch (inputs_.indexType) {
      case IndexType::UInt8: return fn(IndexSlots<uint8_t>{base + first, offset});
      case IndexType::UInt16: return fn(IndexSlots<uint16_t>{base + first * 2, offset});
      case IndexType::UInt32: return fn(IndexSlots<uint32_t>{base + first * 4, offset});
    }
  }

  void markSegment(uint32_t begin, uint32_t count) {
    if (state_.topology == Topology::TriangleList) {
      // Every position of the segment up to the last whole triangle is a
      // vertex of a triangle: no assembly needed to find them.
      markPositions(begin, count / 3 * 3);
      return;
    }
    geometry::assemblePrimitives(state_.topology, count, provoking_,
                                 [&](const geometry::AssembledPrimitive& p) {
                                   for (int i = 0; i < p.vertexCount; ++i)
                                     scratch_.state[vertexAt(begin + p.v[i]).second] = kNeeded;
                                 });
  }

  // Marks the slots of draw positions begin .. begin + count - 1, reading the
  // indices with the index type resolved once (vertexAt per position).
  void markPositions(uint32_t begin, uint32_t count) {
    uint8_t* state = scratch_.state.data();
    if (!args_.indexed) {
      std::fill(state + begin, state + begin + count, uint8_t(kNeeded));
      return;
    }
    // In chunks spread over the threads: a million-triangle draw has 3 M
    // indices. Chunks mark shared vertices alike, as relaxed atomic stores of
    // the same value (plain byte stores on x86-64).
    auto markChunk = [&](uint32_t chunk, int) {
      const uint32_t from = begin + chunk * kIndexChunk,
                     to = begin + std::min(count, chunk * kIndexChunk + kIndexChunk);
      withSlots([from, to, state](auto slotOf) {
        for (uint32_t pos = from; pos < to; ++pos)
          std::atomic_ref<uint8_t>(state[slotOf(pos)]).store(kNeeded, std::memory_order_relaxed);
      });
    };
    const uint32_t chunks = (count + kIndexChunk - 1) / kIndexChunk;
    forEachItem(vertexPool_, chunks, markChunk);
  }

  // Shades every slot marked kNeeded, in chunks spread over the threads, 8
  // vertices at a time. Each vertex's result depends on its inputs only (and a
  // lane computes the same bits at every width), so neither the order nor the
  // grouping matters.
  void shadeMarked() {
    const uint32_t slots = uint32_t(scratch_.state.size());
    const uint32_t chunks = (slots + kVertexChunk - 1) / kVertexChunk;
    std::vector<uint64_t> shadedPerChunk(chunks, 0);
    const uint32_t base = args_.indexed ? extent_.minVertex : args_.first;
    const size_t stride = size_t(layout_.floatCount);
    auto shadeChunk = [&](uint32_t chunk, int) {
      const uint32_t end = std::min(slots, (chunk + 1) * kVertexChunk);
      uint32_t group[8];
      int n = 0;
      for (uint32_t first = chunk * kVertexChunk; first < end; first += 8) {
        // The slots two rounds on were last read by the front of setup, maybe on the other core.
        const uint32_t aheadBegin = std::min(end, first + 16), aheadEnd = std::min(end, first + 24);
        pipeline::prefetchForWrite(scratch_.shaded.data() + aheadBegin * stride,
                                   (aheadEnd - aheadBegin) * stride * sizeof(float));
        pipeline::prefetchForWrite(scratch_.codes.data() + aheadBegin,
                                   (aheadEnd - aheadBegin) * sizeof(uint32_t));
        for (uint32_t slot = first; slot < std::min(end, first + 8); ++slot) {
          if (scratch_.state[slot] != kNeeded) continue;
          group[n++] = slot;
          scratch_.state[slot] = kShaded;
          if (n == 8) {
            shadeVertices(base, group, n);
            n = 0;
          }
        }
      }
      if (n) shadeVertices(base, group, n);
      uint64_t count = 0;
      for (uint32_t slot = chunk * kVertexChunk; slot < end; ++slot) count += scratch_.state[slot] == kShaded;
      shadedPerChunk[chunk] = count;
    };
    forEachItem(vertexPool_, chunks, shadeChunk);
    for (const uint64_t n : shadedPerChunk) stats_.verticesShaded += n;
  }

  // The vertex shader on up to 8 slots at once (vertex number = base + slot).
  void shadeVertices(uint32_t base, const uint32_t* slots, int count) const {
    uint32_t vertices[8];
    for (int i = 0; i < count; ++i) vertices[i] = base + slots[i];
    VertexInput<Float<8>> in;
    fetcher_.fetchLanes<8>(vertices, count, instance_, args_.firstInstance, in);
    VertexOutput<Float<8>> o;
    shaders_.table->vertex8(shaders_.vertexShader, in, o);
    // The outputs the layout keeps, in its order (a row of 8 lanes each), to each lane's slot: eight rows
    // at a time transposed, the rest a float at a time.
    const Float<8>* rows[geometry::kMaxVertexFloats];
    int n = 0;
    for (const Float<8>* p : {&o.position.x, &o.position.y, &o.position.z, &o.position.w}) rows[n++] = p;
    for (int k = 0; k < layout_.varyingCount; ++k) rows[n++] = &o.varyings[size_t(k)];
    for (int k = 0; k < layout_.clipDistanceCount; ++k) rows[n++] = &o.clipDistances[size_t(k)];
    if (layout_.pointSize) rows[n++] = &o.pointSize;
    float* records[8];
    for (int i = 0; i < count; ++i) records[i] = scratch_.shaded.data() + size_t(slots[i]) * size_t(n);
    int r = 0;
    for (; r + 8 <= n; r += 8) {
      simd::storeLanesAsRecords(rows + r, records, count);
      for (int i = 0; i < count; ++i) records[i] += 8;
    }
    for (int i = 0; i < count; ++i) {
      for (int k = r; k < n; ++k) records[i][k - r] = (*rows[k])[i];
    }
    storeCodes(o, slots, count);
  }

  // The clip codes of the shaded vertices o (lanes 0..count - 1) into slots[i], computed on all the
  // lanes at once from the values just stored.
  template <int N> void storeCodes(const VertexOutput<Float<N>>& o, const uint32_t* slots, int count) const {
    const Vec4<Float<N>>& p = o.position;
    const simd::Int<N> outside = planes_.outsideCodes(p, o.clipDistances.data());
    const simd::Int<N> clip = planes_.clipCodes(p, o.clipDistances.data());
    const auto finite = simd::isFinite(p.x) & simd::isFinite(p.y) & simd::isFinite(p.z) & simd::isFinite(p.w);
    const simd::Int<N> flagged = outside | simd::select(finite, simd::Int<N>(0), simd::Int<N>(kNotFinite));
    const simd::Int<N> words = (flagged & simd::Int<N>((1 << kClipCodeShift) - 1)) | (clip << kClipCodeShift);
    for (int i = 0; i < count; ++i) scratch_.codes[slots[i]] = uint32_t(words[i]);
  }

  // The slot of the shaded vertex at position `pos` of the draw, shading it
  // on first use. (Slots, not pointers: the hash-map cache grows.)
  size_t slotAt(uint32_t pos) {
    auto [vertex, slot] = vertexAt(pos);
    if (!direct_) {
      auto [it, inserted] = slots_.try_emplace(vertex, scratch_.state.size());
      slot = it->second;
      if (inserted) {
        scratch_.state.push_back(kUnused);
        scratch_.shaded.resize(std::max(scratch_.shaded.size(), (slot + 1) * size_t(layout_.floatCount)));
        scratch_.codes.resize(std::max(scratch_.codes.size(), slot + 1));
      }
    }
    if (scratch_.state[slot] != kShaded) {
      shadeVertex(vertex, slot);
      scratch_.state[slot] = kShaded;
      ++stats_.verticesShaded;
    }
    return slot;
  }

  // Runs the vertex shader for `vertex` into `slot`, with its clip codes.
  void shadeVertex(uint32_t vertex, size_t slot) const {
    VertexInput<VertexLanes> in;
    fetcher_.fetch(vertex, instance_, args_.firstInstance, in);
    VertexOutput<VertexLanes> o;
    shaders_.table->vertex(shaders_.vertexShader, in, o);
    float* out = scratch_.shaded.data() + slot * size_t(layout_.floatCount);
    out[0] = o.position.x[0];
    out[1] = o.position.y[0];
    out[2] = o.position.z[0];
    out[3] = o.position.w[0];
    for (int k = 0; k < layout_.varyingCount; ++k)
      out[layout_.varyingOffset() + k] = o.varyings[size_t(k)][0];
    for (int k = 0; k < layout_.clipDistanceCount; ++k) {
      out[layout_.clipDistanceOffset() + k] = o.clipDistances[size_t(k)][0];
    }
    if (layout_.pointSize) out[layout_.pointSizeOffset()] = o.pointSize[0];
    const uint32_t slots[1] = {uint32_t(slot)};
    storeCodes(o, slots, 1);
  }

  void runSegment(uint32_t begin, uint32_t count) {
    geometry::assemblePrimitives(state_.topology, count, provoking_,
                                 [&](const geometry::AssembledPrimitive& p) {
                                   size_t slot[3];
                                   for (int i = 0; i < p.vertexCount; ++i) slot[i] = slotAt(begin + p.v[i]);
                                   const float* v[3];
                                   for (int i = 0; i < p.vertexCount; ++i)
                                     v[i] = scratch_.shaded.data() + slot[i] * size_t(layout_.floatCount);
                                   ++stats_.primitivesAssembled;
                                   stats_.verticesReferenced += uint64_t(p.vertexCount);
                                   interp_.primitiveId = primitiveId_++;
                                   interp_.flat = v[p.provoking] + layout_.varyingOffset();
                                   if (!codesOf(slot, p.vertexCount).finite()) {
                                     ++stats_.primitivesInvalid;
                                     return;
                                   }
                                   if (p.vertexCount == 3 && parallelSetup_) {
                                     deferTriangle(slot, slot[p.provoking]);
                                   } else if (p.vertexCount == 3) {
                                     TriangleSink sink{*this, stats_, binned_ ? serialPart() : nullptr};
                                     drawTriangle(v, slot, interp_.primitiveId, interp_.flat, sink);
                                     // A batch of at least kTriangleBatch (a clipped triangle's pieces stay
                                     // in one).
                                     if (sink.part && sink.part->size() >= size_t(kTriangleBatch))
                                       renderPending();
                                   } else if (p.vertexCount == 2)
                                     drawLine(v);
                                   else
                                     drawPoint(v[0]);
                                 });
  }

  // Where set-up triangles go: the reference rasterizer or a part of a batch
  // (one of the parallel front end's, or the calling thread's); with the
  // counters to use.
  struct TriangleSink {
    DrawContext& draw;
    PipelineStats& stats;
    SetupPart* part;  // null: the reference rasterizer
  };

  // The calling thread's part of the batch, which then waits for the back end.
  SetupPart* serialPart() {
    SetupPart& part = scratch_.serial;
    if (pending_.empty() || pending_.back() != &part) {
      part.clear(binnedLayout());
      part.bins.resize(size_t(tilesX_) * size_t(tilesY_));
      pending_.push_back(&part);
    }
    return &part;
  }

  // The clip codes of a primitive's n vertices (storeCodes), read once and
  // combined: whether their positions are all finite, whether the frustum
  // rejects the primitive (all of them outside one plane), and the planes it
  // must be clipped against.
  // The code words of a primitive's vertices, and-ed and or-ed.
  struct PrimitiveCodes {
    uint32_t all = ~0u, any = 0;
    bool finite() const { return (any & kNotFinite) == 0; }
    bool rejected() const { return (all & kPlaneBits) != 0; }
    uint32_t clip() const { return any >> kClipCodeShift; }  // the planes to clip against
  };
  template <class Slot> PrimitiveCodes codesOf(const Slot* slot, int n) const {
    PrimitiveCodes p;
    for (int i = 0; i < n; ++i) {
      const uint32_t word = scratch_.codes[size_t(slot[i])];
      p.all &= word, p.any |= word;
    }
    return p;
  }
  // Only a degenerate cut can leave w <= 0 after clipping: nothing to draw.
  static bool positiveW(const float* const v[3]) {
    return v[0][3] > 0.0f && v[1][3] > 0.0f && v[2][3] > 0.0f;
  }

  // Trivial reject, clipping and setup of one triangle. Reads only shared
  // draw state and writes only `sink`, so parts of a draw can run in parallel.
  void drawTriangle(const float* const v[3], const size_t slot[3], uint32_t primitiveId, const float* flat,
                    TriangleSink& sink) {
    const PrimitiveCodes codes = codesOf(slot, 3);
    if (codes.rejected()) {
      ++sink.stats.primitivesRejected;
      return;
    }
    const uint32_t clip = codes.clip();
    if (!clip) {
      rasterTriangle(v, primitiveId, flat, sink);
      return;
    }
    ++sink.stats.primitivesClipped;
    ClipVertex poly[geometry::kMaxClippedVertices]{};
    ClipVertex scratch[geometry::kMaxClippedVertices];
    for (int i = 0; i < 3; ++i) std::copy(v[i], v[i] + layout_.floatCount, poly[i].f);
    const int n = geometry::clipPolygon(planes_, clip, poly, 3, scratch);
    for (int i = 1; i + 1 < n; ++i) {
      const float* tri[3] = {poly[0].f, poly[i].f, poly[i + 1].f};
      rasterTriangle(tri, primitiveId, flat, sink);
    }
  }

  // `snapped`: the front of setup has run already (cullGroup) and kept the
  // triangle.
  void rasterTriangle(const float* const v[3], uint32_t primitiveId, const float* flat, TriangleSink& sink,
                      const setup::SnappedTriangle* snapped = nullptr) {
    if (!snapped && !positiveW(v)) {
      ++sink.stats.primitivesCulledArea;
      return;
    }
    setup::TriangleSetup t;
    const setup::SetupResult result =
        snapped ? (setup::completeSetup(setup_, v, *snapped, t), setup::SetupResult::Ok)
                : setup::setupTriangle(setup_, v, t);
    switch (result) {
      case setup::SetupResult::CulledFace: ++sink.stats.primitivesCulledFace; return;
      case setup::SetupResult::CulledArea: ++sink.stats.primitivesCulledArea; return;
      case setup::SetupResult::Ok: break;
    }
    ++sink.stats.primitivesRasterized;
    if (!sink.part) {
      raster::rasterizeTriangle(t, interp_, rect_, backend_);
      return;
    }
    binTriangle(t, sink.part->add(t, primitiveId, flat), sink.part->bins);
  }

  // The records of this draw's set-up triangles.
  BinnedLayout binnedLayout() const { return {layout_.varyingCount, varyingGroups_.flatCount > 0}; }

  // Adds triangle `index` of a part to the bins of the tiles it may cover,
  // skipping the tiles of its bounding box that lie outside one of its edges:
  // binned, each would cost a walk over its blocks (half of them for a
  // full-screen triangle).
  void binTriangle(const setup::TriangleSetup& t, uint32_t index, pipeline::TileBins& bins) const {
    const setup::PixelRect& r = t.bounds;
    const int tx0 = r.x0 / kTileSize, tx1 = (r.x1 - 1) / kTileSize;
    const int ty0 = r.y0 / kTileSize, ty1 = (r.y1 - 1) / kTileSize;
    if (tx0 == tx1 && ty0 == ty1) {
      bins.add(uint32_t(ty0 * tilesX_ + tx0), index, uint32_t((r.x1 - r.x0) * (r.y1 - r.y0)));
      return;
    }
    // Single-sampled coverage is decided at pixel centres (multisampled at
    // sample positions, which the centres' edge test does not bound).
    const bool centreCoverage = setup_.samples == 1;
    for (int ty = ty0; ty <= ty1; ++ty) {
      for (int tx = tx0; tx <= tx1; ++tx) {
        const setup::PixelRect tileRect{std::max(r.x0, tx * kTileSize), std::max(r.y0, ty * kTileSize),
                                        std::min(r.x1, (tx + 1) * kTileSize),
                                        std::min(r.y1, (ty + 1) * kTileSize)};
        if (centreCoverage && t.missesRect(tileRect)) continue;
        bins.add(uint32_t(ty * tilesX_ + tx), index,
                 uint32_t((tileRect.x1 - tileRect.x0) * (tileRect.y1 - tileRect.y0)));
      }
    }
  }

  // The parallel front end: triangles wait here (their vertices are already
  // shaded) until a window is full, then are set up in parts in parallel and
  // go to the batch in submission order.
  void deferTriangle(const size_t slot[3], size_t provoking) {
    scratch_.pending.push_back({{uint32_t(slot[0]), uint32_t(slot[1]), uint32_t(slot[2])},
                                uint32_t(provoking),
                                interp_.primitiveId});
    if (scratch_.pending.size() == kSetupWindow) setUpPending();
  }

  void setUpPending() {
    std::vector<PendingTriangle>& pending = scratch_.pending;
    if (pending.empty()) return;
    setUpTriangles(pending.size(), [&](size_t first, int count, TriangleGroup& group) {
      for (int g = 0; g < count; ++g) {
        const PendingTriangle& p = pending[first + size_t(g)];
        for (int k = 0; k < 3; ++k) group.slot[k][g] = p.slot[k];
        group.provoking[g] = p.provoking;
        group.primitiveId[g] = p.primitiveId;
      }
    });
    pending.clear();
  }

  // A segment of a triangle list whose vertices are all shaded already: the
  // whole front end, assembly included, runs in the parallel parts, window
  // by window. Primitive ids, counters and the order of the batch are those
  // of runSegment + deferTriangle.
  void runTriangleList(uint32_t begin, uint32_t count) {
    setUpPending();  // earlier segments' triangles go first
    const uint32_t triangles = count / 3;
    const int provoking = provoking_ == ProvokingVertex::First ? 0 : 2;
    withSlots([&](auto slotOf) {
      for (uint32_t t0 = 0; t0 < triangles; t0 += uint32_t(kSetupWindow)) {
        const uint32_t n = std::min(uint32_t(kSetupWindow), triangles - t0);
        const uint32_t firstId = primitiveId_;
        primitiveId_ += n;
        setUpTriangles(n, [&](size_t first, int count, TriangleGroup& group) {
          slotsOfGroup(slotOf, begin + 3 * (t0 + uint32_t(first)), count, group.slot);
          std::memcpy(group.provoking, group.slot[provoking], sizeof(group.provoking));
          for (int g = 0; g < kGroupLanes; ++g)
            group.primitiveId[g] = firstId + uint32_t(first) + uint32_t(g);
        });
        stats_.primitivesAssembled += n;
        stats_.verticesReferenced += 3 * uint64_t(n);
      }
    });
  }

  // Sets up n triangles in kSetupParts parts (in parallel where there is a
  // pool), each binning its own as it sets them up, and makes them the batch
  // that waits for the back end. fill(first, count, group) puts triangles
  // first .. first + count - 1 of the n into lanes 0 .. count - 1 of group.
  // The batch that waits renders in the same parallel loop, first: the parts
  // go to the other set, and a thread that finds no tile left sets up a part
  // instead of waiting for the last tiles.
  template <class Fill> void setUpTriangles(size_t n, Fill&& fill) {
    const uint32_t parts = kSetupParts;
    if (scratch_.parts.size() < 2 * parts) scratch_.parts.resize(2 * parts);
    SetupPart* const set = &scratch_.parts[partSet_ * parts];
    partSet_ ^= 1;
    std::vector<PerThread<PipelineStats>> partStats(parts);
    // Whole groups per part, so that only the window's last group is short.
    const size_t groups = (n + kGroupLanes - 1) / kGroupLanes;
    const size_t per = (groups + parts - 1) / parts * kGroupLanes;
    const size_t stride = size_t(layout_.floatCount);
    const size_t tiles = size_t(tilesX_) * size_t(tilesY_);
    // Every slot's offset into the shaded vertices (and so into the codes) is a
    // signed 32-bit lane, as the groups' gathers and offsets take them, but in
    // draws of more than 2^31 floats of vertices.
    const bool offsetsFit = scratch_.shaded.size() <= size_t(INT32_MAX);
    auto setUpPart = [&](uint32_t part, int) {
      SetupPart& out = set[part];
      out.clear(binnedLayout());
      out.bins.resize(tiles);
      const size_t begin = std::min(n, part * per), end = std::min(n, (part + 1) * per);
      out.reserve(end - begin);  // a triangle per triangle, more only where clipping cuts one into several
      PipelineStats& stats = partStats[part].value;
      TriangleSink sink{*this, stats, &out};
      TriangleGroup group;
      for (size_t i = begin; i < end; i += kGroupLanes) {
        const int count = int(std::min<size_t>(kGroupLanes, end - i));
        fill(i, count, group);
        for (int g = count; g < kGroupLanes; ++g) {
          for (int k = 0; k < 3; ++k) group.slot[k][g] = group.slot[k][0];
        }
        const GroupCodes codes = groupCodes(group, offsetsFit);
        const uint32_t lanes = (1u << count) - 1u;
        const uint32_t valid = codes.finite & lanes;
        stats.primitivesInvalid += uint64_t(std::popcount(lanes & ~valid));
        const CulledGroup c = cullGroup(group, valid & ~codes.toDrawTriangle, offsetsFit, stats);
        for (uint32_t left = valid & ~c.culled; left; left &= left - 1) {
          const int g = std::countr_zero(left);
          const size_t slot[3] = {group.slot[0][g], group.slot[1][g], group.slot[2][g]};
          const float* v[3];
          for (int k = 0; k < 3; ++k) v[k] = scratch_.shaded.data() + slot[k] * stride;
          const float* flat =
              scratch_.shaded.data() + size_t(group.provoking[g]) * stride + layout_.varyingOffset();
          if ((c.kept >> g) & 1u) {
            // Neither rejected nor clipped (drawTriangle's tests), and set up halfway.
            const setup::SnappedTriangle snapped = setup::snappedLane(c.snapped, g);
            rasterTriangle(v, group.primitiveId[g], flat, sink, &snapped);
          } else {
            drawTriangle(v, slot, group.primitiveId[g], flat, sink);
          }
        }
      }
    };
    renderPending(parts, setUpPart);
    for (uint32_t part = 0; part < parts; ++part) {
      stats_ += partStats[part].value;
      if (set[part].size()) pending_.push_back(&set[part]);
    }
  }

  using GroupInt = simd::Int<kGroupLanes>;
  static GroupInt groupLanes(const uint32_t* words) {
    GroupInt v;
    std::memcpy(&v.v, words, sizeof(v.v));
    return v;
  }

  // The clip codes of a group's vertices, read once for assembly and the
  // front of setup (a gather of 16 words per vertex of the triangles where
  // the slots fit the gather's lanes, else a lane at a time).
  struct GroupCodes {
    uint32_t finite;          // lanes whose three positions are finite (the others are invalid)
    uint32_t toDrawTriangle;  // lanes the frustum rejects or that cross a plane they are clipped against
  };
  GroupCodes groupCodes(const TriangleGroup& group, bool offsetsFit) const {
    const auto* words = reinterpret_cast<const uint8_t*>(scratch_.codes.data());
    GroupInt all(-1), any(0);
    for (int k = 0; k < 3; ++k) {
      GroupInt c;
      if (offsetsFit) {
        c = simd::gatherWords<kGroupLanes>(words, groupLanes(group.slot[k]));
      } else {
        for (int g = 0; g < kGroupLanes; ++g) c.v[g] = int32_t(scratch_.codes[group.slot[k][g]]);
      }
      all = all & c, any = any | c;
    }
    const GroupInt none(0);
    const uint32_t rejected = ~simd::bits((all & GroupInt(kPlaneBits)) == none);
    const uint32_t clipped = ~simd::bits((any >> kClipCodeShift) == none);
    return {simd::bits((any & GroupInt(kNotFinite)) == none), rejected | clipped};
  }

  // The front of setup (setup/triangle_cull.hpp) for the group's lanes in
  // `candidates` (drawTriangle would neither reject nor clip them): the lanes
  // of those it culls, counted as setupTriangle's results would be, and of
  // those it keeps. Lanes whose w is not positive are left to drawTriangle.
  struct CulledGroup {
    uint32_t culled = 0;  // lanes culled (and counted)
    uint32_t kept = 0;    // lanes the front of setup kept: `snapped` holds them
    setup::SnappedTriangles<kGroupLanes> snapped;
  };
  CulledGroup cullGroup(const TriangleGroup& group, uint32_t candidates, bool offsetsFit,
                        PipelineStats& stats) const {
    CulledGroup out;
    if (!candidates) return out;
    using F = Float<kGroupLanes>;
    using M = simd::Mask<kGroupLanes>;
    static_assert(kGroupLanes == 16, "the shuffles below take 16 lanes");
    using V4 = simd::detail::VectorOf<float, 4>;
    using V8 = simd::detail::VectorOf<float, 8>;
    const float* shaded = scratch_.shaded.data();
    const uint32_t stride = uint32_t(layout_.floatCount);
    setup::ClipTriangles<kGroupLanes> lanes;
    for (int k = 0; k < 3; ++k) {
      // Each vertex's (x, y, z, w) as one 16-byte load, four triangles to a vector, then shuffled into
      // one vector per coordinate: fewer operations than a float at a time, and no store to reload.
      V4 q[kGroupLanes];
      if (offsetsFit) {
        uint32_t offset[kGroupLanes];
        const GroupInt offsets = groupLanes(group.slot[k]) * GroupInt(int32_t(stride));
        std::memcpy(offset, &offsets.v, sizeof(offset));
        for (int g = 0; g < kGroupLanes; ++g) std::memcpy(&q[g], shaded + offset[g], sizeof(V4));
      } else {
        for (int g = 0; g < kGroupLanes; ++g)
          std::memcpy(&q[g], shaded + size_t(group.slot[k][g]) * stride, sizeof(V4));
      }
      F::Vec quads[4];
      for (int j = 0; j < 4; ++j) {
        const V8 lo = __builtin_shufflevector(q[4 * j], q[4 * j + 1], 0, 1, 2, 3, 4, 5, 6, 7);
        const V8 hi = __builtin_shufflevector(q[4 * j + 2], q[4 * j + 3], 0, 1, 2, 3, 4, 5, 6, 7);
        quads[j] = __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
      }
      // Triangles 0-7 and 8-15 as x and y, z and w; then each coordinate of all 16.
      const F::Vec xyA = __builtin_shufflevector(quads[0], quads[1], 0, 4, 8, 12, 16, 20, 24, 28, 1, 5, 9, 13,
                                                 17, 21, 25, 29);
      const F::Vec zwA = __builtin_shufflevector(quads[0], quads[1], 2, 6, 10, 14, 18, 22, 26, 30, 3, 7, 11,
                                                 15, 19, 23, 27, 31);
      const F::Vec xyB = __builtin_shufflevector(quads[2], quads[3], 0, 4, 8, 12, 16, 20, 24, 28, 1, 5, 9, 13,
                                                 17, 21, 25, 29);
      const F::Vec zwB = __builtin_shufflevector(quads[2], quads[3], 2, 6, 10, 14, 18, 22, 26, 30, 3, 7, 11,
                                                 15, 19, 23, 27, 31);
      lanes.x[k] = F::fromVector(
          __builtin_shufflevector(xyA, xyB, 0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23));
      lanes.y[k] = F::fromVector(
          __builtin_shufflevector(xyA, xyB, 8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26, 27, 28, 29, 30, 31));
      lanes.z[k] = F::fromVector(
          __builtin_shufflevector(zwA, zwB, 0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23));
      lanes.w[k] = F::fromVector(
          __builtin_shufflevector(zwA, zwB, 8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26, 27, 28, 29, 30, 31));
    }
    const F zero(0.0f);
    const uint32_t eligible =
        candidates & simd::bits((lanes.w[0] > zero) & (lanes.w[1] > zero) & (lanes.w[2] > zero));
    if (!eligible) return out;
    if (eligible != (1u << kGroupLanes) - 1u) {
      // The other lanes (invalid, left to drawTriangle, or past the count) compute the first one's again.
      const int first = std::countr_zero(eligible);
      const M keep = M::fromBits(eligible);
      for (int k = 0; k < 3; ++k) {
        lanes.x[k] = simd::select(keep, lanes.x[k], F(lanes.x[k][first]));
        lanes.y[k] = simd::select(keep, lanes.y[k], F(lanes.y[k][first]));
        lanes.z[k] = simd::select(keep, lanes.z[k], F(lanes.z[k][first]));
        lanes.w[k] = simd::select(keep, lanes.w[k], F(lanes.w[k][first]));
      }
    }
    setup::snapTriangles(setup_, lanes, out.snapped);
    const GroupInt result = out.snapped.result;
    const uint32_t face = simd::bits(result == GroupInt(int32_t(setup::SetupResult::CulledFace))) & eligible;
    const uint32_t area = simd::bits(result == GroupInt(int32_t(setup::SetupResult::CulledArea))) & eligible;
    stats.primitivesCulledFace += uint64_t(std::popcount(face));
    stats.primitivesCulledArea += uint64_t(std::popcount(area));
    out.culled = face | area;
    out.kept = eligible & ~out.culled;
    return out;
  }

  // Renders the batch that waits (pending_, binned by its parts): its tiles,
  // in parallel when there is a pool, each with its worker's back end,
  // counters and hierarchical-Z bounds. In the same loop, after the tiles,
  // also(i, worker) for i in [0, alsoCount): work that neither reads nor
  // writes the batch or its targets.
  void renderPending() {
    renderPending(0, [](uint32_t, int) {});
  }
  // (Binned draws only: their pool_ also shades and sets up, as vertexPool_.)
  template <class Also> void renderPending(uint32_t alsoCount, Also&& also) {
    // The tiles with triangles, each once: only they become items (a batch of small triangles meets few).
    const size_t tileCount = size_t(tilesX_) * size_t(tilesY_);
    std::vector<uint32_t>& busy = scratch_.busyTiles;
    std::vector<uint8_t>& listed = scratch_.tileBusy;
    busy.clear();
    if (listed.size() < tileCount) listed.resize(tileCount, 0);
    for (const SetupPart* part : pending_) {
      for (const uint32_t tile : part->bins.tiles()) {
        if (!listed[tile]) listed[tile] = 1, busy.push_back(tile);
      }
    }
    for (const uint32_t tile : busy) listed[tile] = 0;
    if (busy.empty()) {
      // Nothing to draw (its triangles binned to no tile): the batch is done, and its parts may be reused.
      pending_.clear();
      forEachItem(pool_, alsoCount, also);
      return;
    }
    const int workers = pool_ ? pool_->threadCount() : 1;
    std::vector<PerThread<PipelineStats>> workerStats(static_cast<size_t>(workers));
    std::vector<output::FragmentBackend> backends;
    backends.reserve(size_t(workers));
    for (int w = 0; w < workers; ++w) {
      backends.emplace_back(fb_, state_, shaders_, transform_.minDepth, transform_.maxDepth,
                            workerStats[size_t(w)].value, true);
    }
    std::vector<PerThread<output::TileDepthBounds>> hiz(static_cast<size_t>(workers));
    if (scratch_.raster.size() < size_t(workers)) scratch_.raster.resize(size_t(workers));
    if (scratch_.tileMemory.size() < size_t(workers)) scratch_.tileMemory.resize(size_t(workers));
    auto renderTile = [&](uint32_t tile, int worker) {
      const int tx = int(tile) % tilesX_, ty = int(tile) / tilesX_;
      const setup::PixelRect clip{tx * kTileSize, ty * kTileSize, (tx + 1) * kTileSize, (ty + 1) * kTileSize};
      PipelineStats& stats = workerStats[size_t(worker)].value;
      ++stats.tilesTouched;
      output::FragmentBackend& backend = backends[size_t(worker)];
      output::TileDepthBounds& bounds = hiz[size_t(worker)].value;
      const setup::PixelRect inTarget{clip.x0, clip.y0, std::min(clip.x1, extent_.width),
                                      std::min(clip.y1, extent_.height)};
      const bool local = useTileMemory(tile, inTarget, backend, clears_ && clears_->allPending(tile));
      output::FragmentBackend::TileStart start;
      if (clears_) {
        if (local) {
          for (uint32_t m = backend.tileColorSlots(); m; m &= m - 1) {
            const int t = std::countr_zero(m);
            if (clears_->takeColor(tile, fb_.colors[size_t(t)], start.colorWords[t]))
              start.clearedColors |= 1u << t;
          }
        }
        clears_->colors(tile);  // the targets not in tile memory
        // A draw that neither tests nor writes depth or stencil leaves their
        // clear pending (W2 would otherwise write a whole depth buffer it
        // never reads).
        if (backend.tileDepth()) start.depthCleared = clears_->depthStencil(tile, start.depthWord, local);
      }
      if (local) {
        backend.beginTileMemory(scratch_.tileMemory[size_t(worker)], inTarget.x0, inTarget.y0, inTarget.x1,
                                inTarget.y1, start);
        ++stats.tilesInTileMemory;
      }
      if (fb_.depthStencil) {
        const DepthStencilTarget& ds = *fb_.depthStencil;
        if (start.depthCleared) {
          bounds.resetUniform(backend.depthWindow(), ds.width(), ds.height(), clip.x0, clip.y0,
                              start.depthWord);
        } else {
          bounds.reset(backend.depthWindow(), ds.width(), ds.height(), clip.x0, clip.y0);
        }
      }
      raster::InterpolationInfo info = interp_;
      setup::TriangleSetup t;
      std::array<float, kMaxVaryings> flat;
      info.flat = flat.data();
      for (const SetupPart* part : pending_) {
        part->bins.forEach(
            tile,
            [&](uint32_t i) {
              part->load(i, t, info.primitiveId, flat.data());
              if (backend.samples() > 1) {
                // Multisampling runs the reference rasterizer's per-sample coverage, tile by tile.
                raster::rasterizeTriangle(t, info, clip, backend);
              } else {
                raster::rasterizeTriangleBlocks(t, info, clip, backend, fb_.depthStencil ? &bounds : nullptr,
                                                laneWidth_, scratch_.raster[size_t(worker)], stats);
              }
            },
            [part](uint32_t next) { part->prefetch(next); });
      }
      if (local) backend.endTileMemory();
    };
    const uint32_t tiles = uint32_t(busy.size());
    auto item = [&](uint32_t i, int worker) {
      if (i < tiles) {
        renderTile(busy[i], worker);
      } else {
        also(i - tiles, worker);
      }
    };
    forEachItem(pool_, tiles + alsoCount, item);
    for (const PerThread<PipelineStats>& s : workerStats) stats_ += s.value;
    pending_.clear();
  }

  // Whether the tile `r` (in the target) renders in tile memory: where the
  // back end allows it, and in the Auto mode where its targets all wait for a
  // clear or its triangles' bounding boxes cover it at least twice (summed as
  // the front end bins them, so that no triangle is read for it). Loading
  // and writing out the tile is two passes over its words, which in-place
  // rendering saves where a few small triangles touch only some of them. A
  // tile that waits for its clears needs no load: in tile memory it is filled
  // in cache and written once, where in place it is cleared (a pass over all
  // its words) and its spans then read and write the targets again.
  bool useTileMemory(uint32_t tile, const setup::PixelRect& r, const output::FragmentBackend& backend,
                     bool clearsPending) const {
    if (tileMemory_ == TileMemoryMode::Never || !backend.tileMemoryAllowed(r.x0, r.y0, r.x1, r.y1))
      return false;
    if (tileMemory_ == TileMemoryMode::Always || clearsPending) return true;
    uint64_t covered = 0;
    for (const SetupPart* part : pending_) covered += part->bins.coverage(tile);
    return covered >= 2 * uint64_t(r.x1 - r.x0) * uint64_t(r.y1 - r.y0);
  }

  void drawLine(const float* const v[2]) {
    if (planes_.outsideCode(v[0]) & planes_.outsideCode(v[1])) {
      ++stats_.primitivesRejected;
      return;
    }
    ClipVertex a{}, b{};
    std::copy(v[0], v[0] + layout_.floatCount, a.f);
    std::copy(v[1], v[1] + layout_.floatCount, b.f);
    const uint32_t clip = planes_.clipCode(a.f) | planes_.clipCode(b.f);
    if (clip) {
      ++stats_.primitivesClipped;
      if (!geometry::clipLine(planes_, clip, a, b)) return;
    }
    if (!(a.f[3] > 0.0f && b.f[3] > 0.0f)) return;
    raster::LineContext ctx{transform_, rect_, std::max(1, int(std::lround(state_.raster.lineWidth)))};
    ++stats_.primitivesRasterized;
    if (!raster::rasterizeLine(ctx, a.f, b.f, interp_, backend_)) ++stats_.primitivesCulledArea;
  }

  void drawPoint(const float* v) {
    // Points are clipped by their centre only (OpenGL 4.6, 13.7).
    if (planes_.outsideCode(v) != 0) {
      ++stats_.primitivesRejected;
      return;
    }
    float size = state_.raster.pointSize;
    if (state_.raster.programPointSize) {
      const float s = v[layout_.pointSizeOffset()];  // in the layout: programPointSize on a point list
      size = std::isfinite(s) ? std::clamp(s, 1.0f, 4096.0f) : 1.0f;
    }
    raster::PointContext ctx{transform_, rect_, size};
    ++stats_.primitivesRasterized;
    if (!raster::rasterizePoint(ctx, v, interp_, backend_)) ++stats_.primitivesCulledArea;
  }

  const Framebuffer& fb_;
  const PipelineState& state_;
  const VertexInputs& inputs_;
  const ShaderSet& shaders_;
  const DrawArgs& args_;
  const pipeline::DrawExtent extent_;
  PipelineStats& stats_;
  geometry::VertexLayoutInfo layout_;
  Viewport viewport_;
  setup::ViewportTransform transform_;
  setup::PixelRect rect_;
  geometry::VertexFetcher fetcher_;
  output::FragmentBackend backend_;
  geometry::ClipPlanes planes_;
  setup::TriangleSetupContext setup_;
  setup::VaryingGroups varyingGroups_;
  raster::InterpolationInfo interp_;
  int laneWidth_ = 4;
  TileMemoryMode tileMemory_ = TileMemoryMode::Auto;
  ProvokingVertex provoking_ = ProvokingVertex::Last;

  DrawScratch& scratch_;
  uint32_t instance_ = 0;
  uint32_t primitiveId_ = 0;
  bool direct_ = true;
  std::unordered_map<uint32_t, size_t> slots_;
  pipeline::ThreadPool* vertexPool_ = nullptr;  // set when vertices are shaded in parallel
  bool shadeAhead_ = false;                     // vertices shaded 8 lanes wide before assembly (fast path)

  const TileClears* clears_ = nullptr;     // null: every pending clear was applied before the draw
  bool binned_ = false;                    // triangles go to the tiled back end (the fast path)
  pipeline::ThreadPool* pool_ = nullptr;   // set when the tiles render in parallel
  int tilesX_ = 0, tilesY_ = 0;            // screen tiles, kTileSize square (binned draws)
  std::vector<const SetupPart*> pending_;  // the batch the back end renders next, in submission order
  uint32_t partSet_ = 0;                   // the set of scratch_.parts the next window sets up into
  bool parallelSetup_ = false;             // triangles go through setUpPending
};

}  // namespace

int defaultThreadCount() {
  if (const char* env = std::getenv("TESSERA_THREADS"); env && *env) {
    char* end = nullptr;
    const long n = std::strtol(env, &end, 10);
    if (*end != '\0' || n < 1 || n > 256) {
      throw Error(ErrorCode::InvalidArgument,
                  std::string("TESSERA_THREADS='") + env + "' is not a thread count in 1..256");
    }
    return int(n);
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

namespace {
void checkLaneWidth(int lanes, const std::string& source) {
  if (lanes != 4 && lanes != 8 && lanes != 16) {
    throw Error(ErrorCode::InvalidArgument,
                source + " lane width " + std::to_string(lanes) + ": expected 4, 8 or 16");
  }
}
}  // namespace

Renderer::Renderer(int threads) {
#if defined(__AVX2__)
  // Built for x86-64-v3 (CMake TESSERA_ARCH): say so instead of dying on an
  // illegal instruction somewhere later.
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    throw Error(ErrorCode::Unsupported,
                "this build of tessera needs a CPU with AVX2 and FMA (x86-64-v3); rebuild with "
                "-DTESSERA_ARCH=x86-64 for older CPUs");
  }
#endif
#if defined(__AVX512F__)
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512bw") ||
      !__builtin_cpu_supports("avx512dq") || !__builtin_cpu_supports("avx512vl")) {
    throw Error(ErrorCode::Unsupported,
                "this build of tessera needs a CPU with AVX-512 (x86-64-v4); rebuild with "
                "-DTESSERA_ARCH=x86-64-v3 for CPUs with AVX2 only");
  }
  laneWidth_ = 16;  // a Float<16> is one AVX-512 register
#endif
  setThreadCount(threads);
  if (const char* env = std::getenv("TESSERA_PATH"); env && *env) {
    const std::string value = env;
    if (value == "reference") {
      path_ = RenderPath::Reference;
    } else if (value != "fast") {
      throw Error(ErrorCode::InvalidArgument, "TESSERA_PATH='" + value + "': expected 'fast' or 'reference'");
    }
  }
  if (const char* env = std::getenv("TESSERA_LANES"); env && *env) {
    char* end = nullptr;
    const long n = std::strtol(env, &end, 10);
    if (*end != '\0')
      throw Error(ErrorCode::InvalidArgument, std::string("TESSERA_LANES='") + env + "' is not a number");
    checkLaneWidth(int(n), "TESSERA_LANES:");
    laneWidth_ = int(n);
  }
}

void Renderer::setLaneWidth(int lanes) {
  checkLaneWidth(lanes, "Renderer::setLaneWidth:");
  laneWidth_ = lanes;
}

void Renderer::setThreadCount(int threads) {
  const int n = threads > 0 ? threads : defaultThreadCount();
  if (n > 256)
    throw Error(ErrorCode::InvalidArgument, "Renderer: " + std::to_string(n) + " threads, at most 256");
  pool_.reset();
  if (n > 1) pool_ = std::make_unique<pipeline::ThreadPool>(n);
}

Renderer::~Renderer() = default;

int Renderer::threadCount() const { return pool_ ? pool_->threadCount() : 1; }

void Renderer::draw(const Framebuffer& target, const PipelineState& state, const VertexInputs& inputs,
                    const ShaderSet& shaders, const DrawArgs& args) {
  const pipeline::DrawExtent extent =
      pipeline::validateDraw(target, state, inputs, shaders, args, pool_.get());
  if (args.count == 0 || args.instanceCount == 0) return;
  if (!scratch_) scratch_ = std::make_unique<DrawScratch>();
  const bool fast = path_ == RenderPath::Fast;

  // Fast clears: the tiled path (triangles on the fast path) writes pending
  // clears tile by tile as it renders; every other path applies them first.
  std::vector<ColorTarget*> colors;
  for (ColorTarget* c : target.colors) {
    if (c && std::find(colors.begin(), colors.end(), c) == colors.end()) colors.push_back(c);
  }
  DepthStencilTarget* const ds = target.depthStencil;
  if (!(fast && isTriangleTopology(state.topology))) {
    for (ColorTarget* c : colors) c->settle();
    if (ds) ds->settle();
    DrawContext(target, state, inputs, shaders, args, extent, stats_, pool_.get(), fast, laneWidth_,
                *scratch_, nullptr, tileMemory_)
        .run();
    return;
  }
  std::vector<detail::PendingTiles> colorTiles;
  for (ColorTarget* c : colors) colorTiles.push_back(c->clear_.take());
  detail::PendingTiles depthTiles = ds ? ds->clear_.take() : detail::PendingTiles{};
  // What the draw leaves pending goes back to the targets, also if it throws.
  struct GiveBack {
    std::vector<ColorTarget*>& colors;
    std::vector<detail::PendingTiles>& colorTiles;
    DepthStencilTarget* ds;
    detail::PendingTiles& depthTiles;
    ~GiveBack() {
      for (size_t i = 0; i < colors.size(); ++i) colors[i]->clear_.giveBack(std::move(colorTiles[i]));
      if (ds) ds->clear_.giveBack(std::move(depthTiles));
    }
  } giveBack{colors, colorTiles, ds, depthTiles};
  // Each tile is rendered by one worker: the flags of distinct tiles are
  // distinct bytes.
  TileClears clears;
  clears.colors = [&](size_t tile) {
    for (size_t i = 0; i < colors.size(); ++i) {
      std::vector<uint8_t>& pending = colorTiles[i].pending;
      if (tile < pending.size() && pending[tile]) {
        colors[i]->fillTile(tile);
        pending[tile] = 0;
      }
    }
  };
  clears.takeColor = [&](size_t tile, const ColorTarget* target, uint32_t& word) {
    for (size_t i = 0; i < colors.size(); ++i) {
      std::vector<uint8_t>& pending = colorTiles[i].pending;
      if (colors[i] != target || tile >= pending.size() || !pending[tile]) continue;
      std::memcpy(&word, colors[i]->clearPixel_.data(), sizeof(word));
      pending[tile] = 0;
      return true;
    }
    return false;
  };
  clears.depthStencil = [&](size_t tile, uint32_t& word, bool take) {
    std::vector<uint8_t>& pending = depthTiles.pending;
    if (!ds || tile >= pending.size() || !pending[tile]) return false;
    // Taken, the depth words are written with the tile; a stencil plane is
    // not in tile memory and takes its clear now.
    if (!take || hasStencil(ds->format())) ds->fillTile(tile);
    pending[tile] = 0;
    word = ds->clearWord();
    return true;
  };
  clears.allPending = [&](size_t tile) {
    const auto pendingIn = [tile](const detail::PendingTiles& t) {
      return tile < t.pending.size() && t.pending[tile] != 0;
    };
    return std::all_of(colorTiles.begin(), colorTiles.end(), pendingIn) && (!ds || pendingIn(depthTiles));
  };
  DrawContext(target, state, inputs, shaders, args, extent, stats_, pool_.get(), fast, laneWidth_, *scratch_,
              &clears, tileMemory_)
      .run();
}

}  // namespace tessera
