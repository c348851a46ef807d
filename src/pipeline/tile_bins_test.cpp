#include "pipeline/tile_bins.hpp"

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
  bins.add(4, 0);
  bins.add(1, 0);
  bins.add(4, 1);
  bins.add(2, 2);
  bins.add(1, 3);
  bins.add(4, 3);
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
  bins.add(3, 7);
  bins.add(0, 8);
  bins.clear();
  EXPECT_TRUE(bins.tiles().empty());
  for (uint32_t tile = 0; tile < 4; ++tile) EXPECT_TRUE(binOf(bins, tile).empty()) << tile;
  // Reused: the old lists leave nothing behind, and a larger size keeps the bins empty.
  bins.resize(8);
  bins.add(3, 1);
  bins.add(7, 2);
  bins.add(3, 5);
  EXPECT_EQ(binOf(bins, 3), (std::vector<uint32_t>{1, 5}));
  EXPECT_EQ(binOf(bins, 7), (std::vector<uint32_t>{2}));
  EXPECT_TRUE(binOf(bins, 0).empty());
  EXPECT_EQ(bins.tiles(), (std::vector<uint32_t>{3, 7}));
}

TEST(TileBins, AnyOfStopsAtTheFirstMatch) {
  TileBins bins;
  bins.resize(2);
  for (uint32_t t = 0; t < 5; ++t) bins.add(1, t);
  std::vector<uint32_t> asked;
  EXPECT_TRUE(bins.anyOf(1, [&](uint32_t t) {
    asked.push_back(t);
    return t == 2;
  }));
  EXPECT_EQ(asked, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_FALSE(bins.anyOf(1, [](uint32_t t) { return t > 4; }));
  EXPECT_FALSE(bins.anyOf(0, [](uint32_t) { return true; }));
}

}  // namespace
}  // namespace tessera::pipeline
