// The triangles of one part of a batch, by screen tile.
//
// Each part of the parallel front end bins the triangles it sets up itself,
// on its own thread, while they are still in its cache; a tile then takes its
// triangles part by part, in part order, which is submission order. A bin per
// tile and part would be 65,536 vectors a part for the largest target, so the
// bins are lists threaded through one array of entries, with a head and a tail
// per tile, and only the tiles used are reset.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace tessera::pipeline {

class TileBins {
 public:
  // Room for tiles 0 .. tiles - 1. Every bin is empty after it, as after clear().
  void resize(std::size_t tiles) {
    if (ends_.size() < tiles) ends_.resize(tiles, End{kNone, kNone});
  }

  // Appends `triangle` to the bin of `tile`.
  void add(uint32_t tile, uint32_t triangle) {
    const uint32_t entry = uint32_t(entries_.size());
    entries_.push_back({triangle, kNone});
    End& end = ends_[tile];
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
    for (const uint32_t tile : tiles_) ends_[tile] = End{kNone, kNone};
    tiles_.clear();
    entries_.clear();
  }

  // The tiles whose bins hold a triangle, in the order of their first.
  const std::vector<uint32_t>& tiles() const { return tiles_; }

  // fn(triangle) for the triangles of `tile`'s bin, in the order they were added.
  template <class Fn> void forEach(uint32_t tile, Fn&& fn) const {
    anyOf(tile, [&](uint32_t triangle) {
      fn(triangle);
      return false;
    });
  }
  // Whether pred(triangle) holds for one of them, asked in that order up to the first that it holds for.
  template <class Pred> bool anyOf(uint32_t tile, Pred&& pred) const {
    if (tile >= ends_.size()) return false;
    for (uint32_t e = ends_[tile].head; e != kNone; e = entries_[e].next) {
      if (pred(entries_[e].triangle)) return true;
    }
    return false;
  }

 private:
  static constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
  struct End {
    uint32_t head, tail;  // first and last entry of a tile's list, kNone when it is empty
  };
  struct Entry {
    uint32_t triangle, next;  // next: the tile's next entry, or kNone
  };
  std::vector<End> ends_;
  std::vector<Entry> entries_;
  std::vector<uint32_t> tiles_;
};

}  // namespace tessera::pipeline
