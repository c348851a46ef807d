#include "pipeline/tile_bins.hpp"

#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace tessera::pipeline {
namespace {

std::vector<uint32_t> binOf(const TileBins& bins, uint32_t tile) {
  std::vector<uint32_t> out;
  bins.forEach(tile, [&](uint32_t triangle) { out.push_back(triangle); });
  return out;
}

TEST(TileBins, KeepsEachTilesTrianglesInTheOrderAdded) {
  TileBins bins;
  bins.resize(6);
  bins.add(4, 0, 1);
  bins.add(1, 0, 1);
  bins.add(4, 1, 1);
  bins.add(2, 2, 1);
  bins.add(1, 3, 1);
  bins.add(4, 3, 1);
  EXPECT_EQ(binOf(bins, 4), (std::vector<uint32_t>{0, 1, 3}));
  EXPECT_EQ(binOf(bins, 1), (std::vector<uint32_t>{0, 3}));
  EXPECT_EQ(binOf(bins, 2), (std::vector<uint32_t>{2}));
  EXPECT_TRUE(binOf(bins, 0).empty());
  EXPECT_TRUE(binOf(bins, 5).empty());
  // Tiles in the order of their first triangle, each once.
  EXPECT_EQ(bins.tiles(), (std::vector<uint32_t>{4, 1, 2}));
  // Beyond the tiles it has room for, a bin is empty.
  EXPECT_TRUE(binOf(bins, 6).empty());
}

TEST(TileBins, ClearEmptiesEveryBinForTheNextBatch) {
  TileBins bins;
  bins.resize(4);
  bins.add(3, 7, 1);
  bins.add(0, 8, 1);
  bins.clear();
  EXPECT_TRUE(bins.tiles().empty());
  for (uint32_t tile = 0; tile < 4; ++tile) EXPECT_TRUE(binOf(bins, tile).empty()) << tile;
  // Reused: the old lists leave nothing behind, and a larger size keeps the bins empty.
  bins.resize(8);
  bins.add(3, 1, 1);
  bins.add(7, 2, 1);
  bins.add(3, 5, 1);
  EXPECT_EQ(binOf(bins, 3), (std::vector<uint32_t>{1, 5}));
  EXPECT_EQ(binOf(bins, 7), (std::vector<uint32_t>{2}));
  EXPECT_TRUE(binOf(bins, 0).empty());
  EXPECT_EQ(bins.tiles(), (std::vector<uint32_t>{3, 7}));
}

// forEach with `ahead` on one tile, as ('f', triangle) and ('a', next triangle) in call order.
std::vector<std::pair<char, uint32_t>> callsOf(const TileBins& bins, uint32_t tile) {
  std::vector<std::pair<char, uint32_t>> calls;
  bins.forEach(
      tile, [&](uint32_t t) { calls.emplace_back('f', t); }, [&](uint32_t t) { calls.emplace_back('a', t); });
  return calls;
}

TEST(TileBins, AheadNamesEachTrianglesSuccessorBeforeItsTurn) {
  TileBins bins;
  bins.resize(3);
  for (uint32_t t : {4u, 6u, 9u}) bins.add(1, t, 1);
  bins.add(2, 5, 1);
  EXPECT_EQ(callsOf(bins, 1),
            (std::vector<std::pair<char, uint32_t>>{{'a', 6}, {'f', 4}, {'a', 9}, {'f', 6}, {'f', 9}}));
  EXPECT_TRUE(callsOf(bins, 0).empty());
}

TEST(TileBins, SumsEachTilesCoverageUntilCleared) {
  TileBins bins;
  bins.resize(4);
  bins.add(2, 0, 4096);
  bins.add(3, 0, 100);
  bins.add(2, 1, 7);
  EXPECT_EQ(bins.coverage(2), 4103u);
  EXPECT_EQ(bins.coverage(3), 100u);
  EXPECT_EQ(bins.coverage(0), 0u);
  EXPECT_EQ(bins.coverage(9), 0u);  // beyond the tiles it has room for
  bins.clear();
  EXPECT_EQ(bins.coverage(2), 0u);
  bins.add(2, 0, 5);
  EXPECT_EQ(bins.coverage(2), 5u);
  // A sum past 32 bits stays at its greatest value instead of wrapping to a small one.
  bins.add(2, 1, 0xffffffffu);
  bins.add(2, 2, 0xffffffffu);
  EXPECT_EQ(bins.coverage(2), 0xffffffffu);
}

}  // namespace
}  // namespace tessera::pipeline
