// Lanes back to records and records to lanes: the vertex stage computes a
// value for eight vertices per vector (a row per value), and the stages after
// it read each vertex's values side by side (a record per vertex); a triangle
// list holds each triangle's three indices side by side, and the front of
// setup takes each of the three for 16 triangles per vector.
#pragma once

#include <cstring>
#include <utility>

#include <tessera/simd/lanes.hpp>

namespace tessera::simd {

// Stores lane i of rows[0..7] as the eight floats records[i][0..7], for each i < count: an 8x8 transpose
// in 24 shuffles, where a float at a time is 64 loads and 64 stores.
inline void storeLanesAsRecords(const Float<8>* const rows[8], float* const records[], int count) {
  using V = detail::VectorOf<float, 8>;
  V r[8];
  for (int k = 0; k < 8; ++k) r[k] = rows[k]->v;
  // Pairs of rows interleaved, within each half of the vector.
  V t[8];
  for (int k = 0; k < 8; k += 2) {
    t[k] = __builtin_shufflevector(r[k], r[k + 1], 0, 8, 1, 9, 4, 12, 5, 13);
    t[k + 1] = __builtin_shufflevector(r[k], r[k + 1], 2, 10, 3, 11, 6, 14, 7, 15);
  }
  // Four rows' lanes j and j + 4 side by side: u[4h + m] holds lanes m and m + 4 of rows 4h..4h+3.
  V u[8];
  for (int h = 0; h < 2; ++h) {
    const V* p = t + 4 * h;
    u[4 * h + 0] = __builtin_shufflevector(p[0], p[2], 0, 1, 8, 9, 4, 5, 12, 13);
    u[4 * h + 1] = __builtin_shufflevector(p[0], p[2], 2, 3, 10, 11, 6, 7, 14, 15);
    u[4 * h + 2] = __builtin_shufflevector(p[1], p[3], 0, 1, 8, 9, 4, 5, 12, 13);
    u[4 * h + 3] = __builtin_shufflevector(p[1], p[3], 2, 3, 10, 11, 6, 7, 14, 15);
  }
  V lane[8];
  for (int m = 0; m < 4; ++m) {
    lane[m] = __builtin_shufflevector(u[m], u[m + 4], 0, 1, 2, 3, 8, 9, 10, 11);
    lane[m + 4] = __builtin_shufflevector(u[m], u[m + 4], 4, 5, 6, 7, 12, 13, 14, 15);
  }
  for (int i = 0; i < count; ++i) std::memcpy(records[i], &lane[i], sizeof(V));
}

namespace detail {
// Element 3g + k of the 48 words (a, b, c), for g = 0..15: those of a and b in
// one shuffle, then those of c in a second.
template <int K, size_t... G>
VectorOf<uint32_t, 16> recordColumn(VectorOf<uint32_t, 16> a, VectorOf<uint32_t, 16> b,
                                    VectorOf<uint32_t, 16> c, std::index_sequence<G...>) {
  const VectorOf<uint32_t, 16> ab =
      __builtin_shufflevector(a, b, (3 * int(G) + K < 32 ? 3 * int(G) + K : 0)...);
  return __builtin_shufflevector(ab, c, (3 * int(G) + K < 32 ? int(G) : 3 * int(G) + K - 16)...);
}
}  // namespace detail

// Word k of the 16 records of three words at records[0..47] as lanes[k][0..15]: six shuffles, where a
// word at a time is 48 loads and 48 stores.
inline void recordsOfThreeAsLanes(const uint32_t* records, uint32_t lanes[3][16]) {
  using V = detail::VectorOf<uint32_t, 16>;
  V a, b, c;
  std::memcpy(&a, records, sizeof(V));
  std::memcpy(&b, records + 16, sizeof(V));
  std::memcpy(&c, records + 32, sizeof(V));
  const V column[3] = {detail::recordColumn<0>(a, b, c, std::make_index_sequence<16>{}),
                       detail::recordColumn<1>(a, b, c, std::make_index_sequence<16>{}),
                       detail::recordColumn<2>(a, b, c, std::make_index_sequence<16>{})};
  for (int k = 0; k < 3; ++k) std::memcpy(lanes[k], &column[k], sizeof(V));
}

}  // namespace tessera::simd
