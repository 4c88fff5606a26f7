#include <gtest/gtest.h>

#include <vector>

#include "intentnav/map/bev_map.h"

namespace intentnav::map {
namespace {

TEST(GridGeometry, RowsGrowSouthColsGrowEast) {
  GridGeometry g(0.05);
  EXPECT_EQ(g.WorldToCell(0.01, -0.01), (CellIndex{0, 0}));
  EXPECT_EQ(g.WorldToCell(0.01, 0.01), (CellIndex{-1, 0}));
  EXPECT_EQ(g.WorldToCell(-0.01, -0.01), (CellIndex{0, -1}));
  EXPECT_EQ(g.WorldToCell(1.0, -2.0), (CellIndex{40, 20}));
  const Eigen::Vector2d c = g.CellCentre({40, 20});
  EXPECT_NEAR(c.x(), 1.025, 1e-12);
  EXPECT_NEAR(c.y(), -2.025, 1e-12);
  // atan2(-drow, dcol) is the world bearing: a cell north-east of the origin is at +45 deg.
  const CellIndex a = g.WorldToCell(0.0, 0.0), b = g.WorldToCell(1.0, 1.0);
  EXPECT_NEAR(std::atan2(-(b.row - a.row), b.col - a.col), M_PI / 4, 1e-9);
}

TEST(BevMap, FootprintAndTrajectoryLayers) {
  BevMap m;
  m.UpdateAgent(PoseFromXyzRpy(0, 0, 0, 0, 0, 0));
  m.UpdateAgent(PoseFromXyzRpy(1, 0, 0, 0, 0, 0));
  const CellRect w = m.LocalWindow();
  EXPECT_EQ(w.rows, 448);
  EXPECT_EQ(w.row0 + 224, m.agent_cell().row);
  EXPECT_EQ(w.col0 + 224, m.agent_cell().col);
  std::vector<uint8_t> foot(w.area()), traj(w.area()), expl(w.area());
  m.ReadLayer(w, Layer::kFootprint, foot.data(), w.cols);
  m.ReadLayer(w, Layer::kTrajectory, traj.data(), w.cols);
  m.ReadLayer(w, Layer::kExplored, expl.data(), w.cols);
  const GridGeometry& g = m.geometry();
  auto at = [&](const std::vector<uint8_t>& img, double x, double y) {
    const CellIndex c = g.WorldToCell(x, y);
    return img[(c.row - w.row0) * w.cols + (c.col - w.col0)];
  };
  // Footprint: disc of radius 0.18 m around (1, 0) only.
  EXPECT_EQ(at(foot, 1.0, 0.0), 255);
  EXPECT_EQ(at(foot, 1.12, 0.0), 255);
  EXPECT_EQ(at(foot, 1.3, 0.0), 0);
  EXPECT_EQ(at(foot, 0.0, 0.0), 0);
  // Trajectory: the swept corridor from (0, 0) to (1, 0), gap-free, 0.36 m wide.
  for (double x = 0.0; x <= 1.0; x += 0.05) {
    EXPECT_EQ(at(traj, x, 0.0), 255) << x;
    EXPECT_EQ(at(traj, x, 0.12), 255) << x;
    EXPECT_EQ(at(traj, x, 0.3), 0) << x;
  }
  EXPECT_EQ(at(expl, 0.5, 0.0), 255);  // footprint_marks_explored
  // Footprint area matches pi r^2 within a cell ring.
  int n = 0;
  for (uint8_t v : foot) n += v ? 1 : 0;
  EXPECT_NEAR(n * 0.0025, M_PI * 0.18 * 0.18, 0.03);
}

TEST(BevMap, TrajectoryGapNotJoined) {
  BevMap m;
  m.UpdateAgent(PoseFromXyzRpy(0, 0, 0, 0, 0, 0));
  m.UpdateAgent(PoseFromXyzRpy(5, 0, 0, 0, 0, 0));  // a relocalisation jump
  EXPECT_EQ(m.grid().Get(m.geometry().WorldToCell(2.5, 0)), 0);
  EXPECT_NE(m.grid().Get(m.geometry().WorldToCell(5, 0)) & kTrajectory, 0);
}

TEST(BevMap, GlobalWindowIsStableAndContainsTheAgent) {
  BevMap m;
  m.UpdateAgent(PoseFromXyzRpy(0.3, 0.2, 0, 0, 0, 0));
  const CellRect first = m.GlobalWindow();
  EXPECT_EQ(first.rows, 1344);
  EXPECT_TRUE(first.Contains(m.agent_cell()));
  m.UpdateAgent(PoseFromXyzRpy(0.9, 0.2, 0, 0, 0, 0));
  const CellRect second = m.GlobalWindow();
  EXPECT_EQ(first.row0, second.row0);  // small moves do not shift the window
  EXPECT_EQ(first.col0, second.col0);
  // Far away (drive there in steps below the trajectory gap): still inside, with margin.
  BevMap far;
  for (double x = 0; x <= 250.0; x += 0.5) far.UpdateAgent(PoseFromXyzRpy(x, -0.4 * x, 0, 0, 0, 0));
  const CellRect w = far.GlobalWindow();
  const CellIndex a = far.agent_cell();
  EXPECT_TRUE(w.Contains(a));
  EXPECT_GE(a.col - w.col0, 448);
  EXPECT_GE(w.col0 + w.cols - a.col, 448);
  EXPECT_GE(a.row - w.row0, 448);
  EXPECT_GE(w.row0 + w.rows - a.row, 448);
  // Memory follows the swept area (a 0.36 m wide, ~270 m long corridor), not the distance^2.
  const double swept_tiles = 270.0 / 3.2 * 2.0;
  EXPECT_LT(static_cast<double>(far.grid().tile_count()), 2.0 * swept_tiles);
}

}  // namespace
}  // namespace intentnav::map
