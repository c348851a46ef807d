// The triangles of one part of a batch, by screen tile.
//
// Each part of the parallel front end bins the triangles it sets up itself,
// on its own thread, while they are still in its cache; a tile then takes its
// triangles part by part, in part order, which is submission order. A bin per
// tile and part would be 65,536 vectors a part for the largest target, so the
// bins are lists threaded through one array of entries, with a head and a tail
// per tile, and only the tiles used are reset.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace tessera::pipeline {

class TileBins {
 public:
  // Room for tiles 0 .. tiles - 1. Every bin is empty after it, as after clear().
  void resize(std::size_t tiles) {
    if (ends_.size() < tiles) ends_.resize(tiles, End{kNone, kNone, 0});
  }

  // Appends `triangle` to the bin of `tile`, whose pixels it may cover `coverage` of (those of its
  // bounding box), adding them to the tile's sum.
  void add(uint32_t tile, uint32_t triangle, uint32_t coverage) {
    const uint32_t entry = uint32_t(entries_.size());
    entries_.push_back({triangle, kNone});
    End& end = ends_[tile];
    end.coverage += std::min(coverage, std::numeric_limits<uint32_t>::max() - end.coverage);  // saturating
    if (end.head == kNone) {
      end.head = entry;
      tiles_.push_back(tile);
    } else {
      entries_[end.tail].next = entry;
    }
    end.tail = entry;
  }

  // Empties every bin: only the tiles used are touched.
  void clear() {
    for (const uint32_t tile : tiles_) ends_[tile] = End{kNone, kNone, 0};
    tiles_.clear();
    entries_.clear();
  }

  // The tiles whose bins hold a triangle, in the order of their first.
  const std::vector<uint32_t>& tiles() const { return tiles_; }
  // The sum of the coverage of the triangles in `tile`'s bin: the back end learns how much of a tile
  // its triangles' bounding boxes cover without reading them.
  uint64_t coverage(uint32_t tile) const { return tile < ends_.size() ? ends_[tile].coverage : 0; }

  // fn(triangle) for the triangles of `tile`'s bin, in the order they were added. With `ahead`,
  // ahead(next) comes before each fn(triangle) that has a next triangle in the bin, so that the caller
  // can ask for the memory the next fn reads (a list gives the prefetchers nothing to follow).
  template <class Fn> void forEach(uint32_t tile, Fn&& fn) const {
    forEach(tile, fn, [](uint32_t) {});
  }
  template <class Fn, class Ahead> void forEach(uint32_t tile, Fn&& fn, Ahead&& ahead) const {
    if (tile >= ends_.size()) return;
    for (uint32_t e = ends_[tile].head; e != kNone;) {
      const uint32_t next = entries_[e].next;
      if (next != kNone) ahead(entries_[next].triangle);
      fn(entries_[e].triangle);
      e = next;
    }
  }

 private:
  static constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
  struct End {
    uint32_t head, tail;  // first and last entry of a tile's list, kNone when it is empty
    uint32_t coverage;    // the sum of its triangles' coverage, at most 2^32 - 1 (over 100,000 tiles' pixels)
  };
  struct Entry {
    uint32_t triangle, next;  // next: the tile's next entry, or kNone
  };
  std::vector<End> ends_;
  std::vector<Entry> entries_;
  std::vector<uint32_t> tiles_;
};

}  // namespace tessera::pipeline
