#include <gtest/gtest.h>

#include <vector>

#include "intentnav/map/tiled_grid.h"

namespace intentnav::map {
namespace {

TEST(TiledGrid, ReadsZeroWhereNothingWasWritten) {
  TiledGrid g;
  std::vector<uint8_t> out(100 * 100, 7);
  g.Read({-50, -50, 100, 100}, out.data(), 100);
  for (uint8_t v : out) EXPECT_EQ(v, 0);
  EXPECT_EQ(g.tile_count(), 0u);
}

TEST(TiledGrid, MergeOrAcrossTileBoundariesAndNegativeIndices) {
  TiledGrid g;
  // A 130 x 130 block straddling the origin: rows and columns -65..64 span tiles -2..1.
  const CellRect rect{-65, -65, 130, 130};
  std::vector<uint8_t> in(rect.area(), 0);
  for (int i = 0; i < rect.rows; ++i) {
    for (int j = 0; j < rect.cols; ++j)
      in[i * rect.cols + j] = static_cast<uint8_t>((i + j) % 3 + 1);
  }
  g.MergeOr(rect, in.data(), rect.cols);
  std::vector<uint8_t> out(rect.area(), 0);
  g.Read(rect, out.data(), rect.cols);
  EXPECT_EQ(in, out);
  EXPECT_EQ(g.tile_count(), 16u);  // tiles -2..1 in both axes
  EXPECT_EQ(g.Get({-65, -65}), 1);
  EXPECT_EQ(g.Get({-65, -64}), 2);
  EXPECT_EQ(g.Get({-66, -65}), 0);  // outside the block, inside an allocated tile
  g.Set({-65, -65}, 4);
  EXPECT_EQ(g.Get({-65, -65}), 5);  // OR semantics
  g.Unset({-65, -65}, 1);
  EXPECT_EQ(g.Get({-65, -65}), 4);  // only the named bit is cleared
  EXPECT_EQ(g.Get({-65, -64}), 2);
  g.Unset({1000, 1000}, 0xff);  // an unallocated tile stays unallocated
  EXPECT_EQ(g.tile_count(), 16u);
}

TEST(TiledGrid, ZeroSpansAllocateNothing) {
  TiledGrid g;
  std::vector<uint8_t> zeros(300 * 300, 0);
  g.MergeOr({0, 0, 300, 300}, zeros.data(), 300);
  EXPECT_EQ(g.tile_count(), 0u);
  zeros[150 * 300 + 150] = 2;
  g.MergeOr({0, 0, 300, 300}, zeros.data(), 300);
  EXPECT_EQ(g.tile_count(), 1u);
  CellRect b;
  ASSERT_TRUE(g.AllocatedBounds(&b));
  EXPECT_TRUE(b.Contains({150, 150}));
  EXPECT_EQ(b.rows, TiledGrid::kTileSize);
}

TEST(TiledGrid, FarFromOriginWorks) {
  TiledGrid g;
  // 200 km away in both axes: still exact, still one tile.
  const CellIndex far{-4000000, 4000000};
  g.Set(far, 2);
  EXPECT_EQ(g.Get(far), 2);
  EXPECT_EQ(g.Get({far.row, far.col + 1}), 0);
  EXPECT_EQ(g.tile_count(), 1u);
}

}  // namespace
}  // namespace intentnav::map
