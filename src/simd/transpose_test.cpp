#include "simd/transpose.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace tessera::simd {
namespace {

TEST(Transpose, EachLaneOfEightRowsBecomesARecord) {
  Float<8> rows[8];
  for (int k = 0; k < 8; ++k) {
    for (int i = 0; i < 8; ++i) rows[k].set(i, float(10 * k + i));
  }
  // The rows in another order than in memory, as the vertex stage gathers them from its outputs.
  const Float<8>* order[8] = {&rows[3], &rows[0], &rows[7], &rows[1], &rows[6], &rows[2], &rows[5], &rows[4]};
  for (const int count : {8, 3}) {
    // Records of 10 floats, as a vertex with six varyings: the two after each record's eight are kept.
    std::vector<float> store(8 * 10, -1.0f);
    float* records[8];
    for (int i = 0; i < 8; ++i) records[i] = store.data() + 10 * ((i * 5) % 8);
    storeLanesAsRecords(order, records, count);
    for (int i = 0; i < 8; ++i) {
      for (int k = 0; k < 10; ++k) {
        const float want = i < count && k < 8 ? float(10 * int(order[k] - rows) + i) : -1.0f;
        EXPECT_EQ(records[i][k], want) << "record " << i << ", float " << k << ", count " << count;
      }
    }
  }
}

TEST(Transpose, EachWordOfSixteenRecordsOfThreeBecomesALane) {
  // Distinct words, none equal to its position, so that a shuffle that picks the wrong element shows.
  uint32_t records[48];
  for (int i = 0; i < 48; ++i) records[i] = 0x9E3779B9u * uint32_t(i + 1);
  uint32_t lanes[3][16];
  recordsOfThreeAsLanes(records, lanes);
  for (int k = 0; k < 3; ++k) {
    for (int g = 0; g < 16; ++g) EXPECT_EQ(lanes[k][g], records[3 * g + k]) << "word " << k << ", lane " << g;
  }
}

}  // namespace
}  // namespace tessera::simd
