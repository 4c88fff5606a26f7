#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "intentnav/map/cell_flags.h"
#include "intentnav/planning/grid_planner.h"

namespace intentnav::planning {
namespace {

using map::CellIndex;
using map::CellRect;

// 100 x 100 cells (5 m), all explored free, with optional walls.
struct Map {
  CellRect window{0, 0, 100, 100};
  std::vector<uint8_t> flags = std::vector<uint8_t>(100 * 100, map::kExplored);
  void Wall(int r0, int c0, int r1, int c1) {
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) flags[r * 100 + c] |= map::kOccupied;
    }
  }
};

TEST(GridPlanner, StraightAndDiagonalPathsHaveOctileLength) {
  Map m;
  GridPlanner p;
  ASSERT_TRUE(p.SetMap(m.flags.data(), m.window, 0.05).ok());
  std::vector<CellIndex> path;
  double len = 0;
  ASSERT_TRUE(p.PlanPath({50, 10}, {50, 90}, &path, &len).ok());
  EXPECT_NEAR(len, 80 * 0.05, 1e-9);
  EXPECT_EQ(path.front(), (CellIndex{50, 10}));
  EXPECT_EQ(path.back(), (CellIndex{50, 90}));
  ASSERT_TRUE(p.PlanPath({10, 10}, {40, 70}, &path, &len).ok());
  EXPECT_NEAR(len, 0.05 * (30 * std::sqrt(2.0) + 30), 1e-9);
  // Consecutive cells are 8-neighbours.
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_LE(std::abs(path[i].row - path[i - 1].row), 1);
    EXPECT_LE(std::abs(path[i].col - path[i - 1].col), 1);
  }
}

// A wall along row 0: a path between two points 0.25 m from it hugs the wall when only
// length counts, and keeps clear of it (most of the way) with a clearance cost.
TEST(GridPlanner, ClearanceKeepsPathsOffWallsWhereThereIsRoom) {
  Map m;
  m.Wall(0, 0, 0, 99);
  const auto farthest_from_wall = [](const std::vector<CellIndex>& path) {
    int far = 0;
    for (const CellIndex& c : path) far = std::max(far, c.row);
    return far * 0.05;  // m from the wall's row
  };
  std::vector<CellIndex> path;
  double len = 0;
  GridPlanner shortest;
  ASSERT_TRUE(shortest.SetMap(m.flags.data(), m.window, 0.05).ok());
  ASSERT_TRUE(shortest.PlanPath({5, 10}, {5, 90}, &path, &len).ok());
  EXPECT_LE(farthest_from_wall(path), 0.25 + 1e-9);
  EXPECT_NEAR(len, 80 * 0.05, 1e-9);
  PlannerOptions o;
  o.clearance = 0.3;  // room up to 0.48 m from the wall
  o.clearance_weight = 4.0;
  GridPlanner clear(o);
  ASSERT_TRUE(clear.SetMap(m.flags.data(), m.window, 0.05).ok());
  ASSERT_TRUE(clear.PlanPath({5, 10}, {5, 90}, &path, &len).ok());
  EXPECT_GE(farthest_from_wall(path), 0.45);
  // The reported length is metres along the path, not its cost.
  double metres = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const bool diagonal = path[i].row != path[i - 1].row && path[i].col != path[i - 1].col;
    metres += diagonal ? 0.05 * std::sqrt(2.0) : 0.05;
  }
  EXPECT_NEAR(len, metres, 1e-9);
  EXPECT_GT(len, 80 * 0.05);
  EXPECT_LT(len, 80 * 0.05 + 1.0);
  // Start and goal stay where they were asked.
  EXPECT_EQ(path.front(), (CellIndex{5, 10}));
  EXPECT_EQ(path.back(), (CellIndex{5, 90}));
}

TEST(GridPlanner, DetoursAroundInflatedWallsAndMatchesTheDistanceField) {
  Map m;
  m.Wall(0, 50, 79, 50);  // wall from the top down to row 79; the gap is rows 80..99
  GridPlanner p;
  ASSERT_TRUE(p.SetMap(m.flags.data(), m.window, 0.05).ok());
  // Cells within the 0.18 m radius of the wall are not traversable.
  EXPECT_FALSE(p.Traversable({40, 47}));
  EXPECT_TRUE(p.Traversable({40, 45}));
  std::vector<CellIndex> path;
  double len = 0;
  ASSERT_TRUE(p.PlanPath({20, 20}, {20, 80}, &path, &len).ok());
  for (const CellIndex& c : path) EXPECT_TRUE(p.Traversable(c));
  bool below = false;
  for (const CellIndex& c : path) below |= c.col == 50 && c.row >= 84;
  EXPECT_TRUE(below);  // went through the gap, clear of the wall's end by the radius
  planning::GeodesicField field;
  ASSERT_TRUE(p.DistanceField({20, 20}, &field).ok());
  EXPECT_NEAR(field.DistanceAtCell({20, 80}), len, 1e-9);
}

TEST(GridPlanner, NarrowGapsAndUnknownSpaceBlock) {
  Map m;
  m.Wall(0, 50, 44, 50);
  m.Wall(51, 50, 99, 50);  // a 6-cell (0.3 m) gap: too narrow for a 0.36 m robot
  GridPlanner p;
  ASSERT_TRUE(p.SetMap(m.flags.data(), m.window, 0.05).ok());
  std::vector<CellIndex> path;
  EXPECT_EQ(p.PlanPath({20, 20}, {20, 80}, &path, nullptr).code(), StatusCode::kNotReady);
  PlannerOptions thin;
  thin.robot_radius = 0.05;
  GridPlanner q(thin);
  ASSERT_TRUE(q.SetMap(m.flags.data(), m.window, 0.05).ok());
  EXPECT_TRUE(q.PlanPath({20, 20}, {20, 80}, &path, nullptr).ok());
  // Unexplored band across the map: blocked by default, allowed by option.
  Map u;
  for (int r = 0; r < 100; ++r) {
    for (int c = 45; c < 55; ++c) u.flags[r * 100 + c] = 0;
  }
  ASSERT_TRUE(p.SetMap(u.flags.data(), u.window, 0.05).ok());
  EXPECT_EQ(p.PlanPath({20, 20}, {20, 80}, &path, nullptr).code(), StatusCode::kNotReady);
  PlannerOptions open;
  open.unknown_traversable = true;
  GridPlanner o(open);
  ASSERT_TRUE(o.SetMap(u.flags.data(), u.window, 0.05).ok());
  EXPECT_TRUE(o.PlanPath({20, 20}, {20, 80}, &path, nullptr).ok());
}

TEST(GridPlanner, SnappingAndBadInput) {
  Map m;
  m.Wall(40, 40, 60, 60);
  GridPlanner p;
  EXPECT_EQ(p.PlanPath({0, 0}, {1, 1}, nullptr, nullptr).code(), StatusCode::kNullArgument);
  std::vector<CellIndex> path;
  EXPECT_EQ(p.PlanPath({0, 0}, {1, 1}, &path, nullptr).code(), StatusCode::kNotReady);  // no map
  ASSERT_TRUE(p.SetMap(m.flags.data(), m.window, 0.05).ok());
  CellIndex s;
  ASSERT_TRUE(p.Snap({50, 62}, &s).ok());  // next to the block: moved out of the inflation
  EXPECT_TRUE(p.Traversable(s));
  EXPECT_EQ(p.Snap({50, 50}, &s).code(), StatusCode::kNotReady);  // deep inside: > 0.5 m
  EXPECT_EQ(p.SetMap(nullptr, m.window, 0.05).code(), StatusCode::kNullArgument);
  EXPECT_EQ(p.SetMap(m.flags.data(), CellRect{0, 0, 0, 5}, 0.05).code(), StatusCode::kSizeMismatch);
  EXPECT_EQ(p.SetMap(m.flags.data(), m.window, -1.0).code(), StatusCode::kInvalidArgument);
}

// A closed 1-cell ring (rows and cols 44 and 56) leaves, after the 0.18 m inflation, a 3 x 3
// pocket of traversable cells (rows and cols 49..51) inside; outside, col 61 is the first
// traversable column on row 50.
TEST(GridPlanner, SnappingSkipsPocketsWhenALargerRegionIsInReach) {
  Map m;
  m.Wall(44, 44, 44, 56);
  m.Wall(56, 44, 56, 56);
  m.Wall(44, 44, 56, 44);
  m.Wall(44, 56, 56, 56);
  GridPlanner p;
  ASSERT_TRUE(p.SetMap(m.flags.data(), m.window, 0.05).ok());
  ASSERT_TRUE(p.Traversable({50, 51}));
  ASSERT_FALSE(p.Traversable({50, 52}));
  ASSERT_FALSE(p.Traversable({50, 60}));
  ASSERT_TRUE(p.Traversable({50, 61}));
  CellIndex s;
  // (50, 53): the pocket is 2 cells away, the open floor 8 (inside the 10-cell snap radius).
  ASSERT_TRUE(p.Snap({50, 53}, &s).ok());
  EXPECT_EQ(s, (CellIndex{50, 61}));
  std::vector<CellIndex> path;
  double len = 0;
  EXPECT_TRUE(p.PlanPath({50, 53}, {90, 90}, &path, &len).ok());
  // Only the pocket within reach: it is where the robot is.
  ASSERT_TRUE(p.Snap({50, 50}, &s).ok());
  EXPECT_EQ(s, (CellIndex{50, 50}));
  EXPECT_EQ(p.PlanPath({50, 50}, {90, 90}, &path, &len).code(), StatusCode::kNotReady);
  // min_region_area 0 restores plain nearest-cell snapping.
  PlannerOptions plain;
  plain.min_region_area = 0.0;
  GridPlanner q(plain);
  ASSERT_TRUE(q.SetMap(m.flags.data(), m.window, 0.05).ok());
  ASSERT_TRUE(q.Snap({50, 53}, &s).ok());
  EXPECT_EQ(s, (CellIndex{50, 51}));
}

}  // namespace
}  // namespace intentnav::planning
