#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "intentnav/frontier/frontier_extractor.h"
#include "intentnav/map/cell_flags.h"
#include "intentnav/map/depth_integrator.h"
#include "support/test_scenes.h"

namespace intentnav::frontier {
namespace {

using map::BevMap;
using map::CellIndex;
using map::kExplored;
using map::kOccupied;

// Paints an axis-aligned world rectangle [x0, x1) x [y0, y1) with flags.
void Paint(BevMap* m, double x0, double y0, double x1, double y1, uint8_t flags) {
  for (double x = x0 + 0.025; x < x1; x += 0.05) {
    for (double y = y0 + 0.025; y < y1; y += 0.05)
      m->grid().Set(m->geometry().WorldToCell(x, y), flags);
  }
}

// A fully explored 4 x 4 m room (inner area [0, 4] x [0, 4]) with 0.1 m walls, and a 1 m
// doorway in the east wall at y in [1.5, 2.5]. Outside is unknown.
BevMap DoorwayRoom() {
  BevMap m;
  m.UpdateAgent(PoseFromXyzRpy(1.0, 2.0, 0, 0, 0, 0));
  Paint(&m, 0, 0, 4, 4, kExplored);
  Paint(&m, -0.1, -0.1, 4.1, 0, kExplored | kOccupied);
  Paint(&m, -0.1, 4, 4.1, 4.1, kExplored | kOccupied);
  Paint(&m, -0.1, 0, 0, 4, kExplored | kOccupied);
  Paint(&m, 4, 0, 4.1, 1.5, kExplored | kOccupied);
  Paint(&m, 4, 2.5, 4.1, 4, kExplored | kOccupied);
  Paint(&m, 4, 1.5, 4.1, 2.5, kExplored);  // the doorway floor
  return m;
}

TEST(FrontierExtractor, OneFrontierAtTheDoorway) {
  BevMap m = DoorwayRoom();
  FrontierExtractor fx;
  std::vector<Frontier> out;
  ASSERT_TRUE(fx.Extract(m, m.GlobalWindow(), &out).ok());
  ASSERT_EQ(out.size(), 1u);
  const Frontier& f = out[0];
  // The representative is in the doorway, on the frontier, reachable.
  EXPECT_NEAR(f.position.x(), 4.075, 0.06);
  EXPECT_NEAR(f.position.y(), 2.0, 0.15);
  EXPECT_TRUE(std::find(f.cells.begin(), f.cells.end(), f.cell) != f.cells.end());
  const uint8_t rep = m.grid().Get(f.cell);
  EXPECT_TRUE(rep & kExplored);
  EXPECT_FALSE(rep & kOccupied);
  // Doorway 1 m wide, minus the 0.1 m obstacle dilation on each side: ~16 cells.
  EXPECT_GE(f.size, 12u);
  EXPECT_LE(f.size, 20u);
  EXPECT_EQ(f.size, f.cells.size());
  for (const CellIndex& c : f.cells) {
    const Eigen::Vector2d p = m.geometry().CellCentre(c);
    EXPECT_GT(p.x(), 4.0);
    EXPECT_GT(p.y(), 1.5);
    EXPECT_LT(p.y(), 2.5);
  }
}

TEST(FrontierExtractor, ClosedRoomHasNoFrontier) {
  BevMap m = DoorwayRoom();
  Paint(&m, 4, 1.5, 4.1, 2.5, kExplored | kOccupied);  // close the door
  FrontierExtractor fx;
  std::vector<Frontier> out;
  ASSERT_TRUE(fx.Extract(m, m.GlobalWindow(), &out).ok());
  EXPECT_TRUE(out.empty());
}

TEST(FrontierExtractor, OnlyTheRobotConnectedComponentCounts) {
  BevMap m = DoorwayRoom();
  Paint(&m, 4, 1.5, 4.1, 2.5, kExplored | kOccupied);
  // An explored island 10 m away, not connected to the robot: its edge is no frontier.
  Paint(&m, 12, 0, 14, 2, kExplored);
  FrontierExtractor fx;
  std::vector<Frontier> out;
  ASSERT_TRUE(fx.Extract(m, m.GlobalWindow(), &out).ok());
  EXPECT_TRUE(out.empty());
}

TEST(FrontierExtractor, NothingWithinMinRobotDistance) {
  BevMap m = DoorwayRoom();
  m.UpdateAgent(PoseFromXyzRpy(3.7, 2.0, 0, 0, 0, 0));  // 0.4 m from the doorway
  FrontierExtractor fx;
  std::vector<Frontier> out;
  ASSERT_TRUE(fx.Extract(m, m.GlobalWindow(), &out).ok());
  for (const Frontier& f : out) {
    for (const CellIndex& c : f.cells) {
      EXPECT_GE((m.geometry().CellCentre(c) - Eigen::Vector2d(3.7, 2.0)).norm(), 0.7 - 0.036);
    }
  }
  // With the default 0.7 m the doorway cells at distance 0.4-0.8 m are mostly cut; the
  // leftovers are too small, so nothing survives.
  EXPECT_TRUE(out.empty());
}

TEST(FrontierExtractor, TinyGapsAreRemovedAndSmallHolesClosed) {
  BevMap m = DoorwayRoom();
  Paint(&m, 4, 1.5, 4.1, 2.5, kExplored | kOccupied);
  Paint(&m, 4, 1.9, 4.1, 2.1, kExplored);  // 0.2 m gap: dilation closes it
  FrontierExtractor fx;
  std::vector<Frontier> out;
  ASSERT_TRUE(fx.Extract(m, m.GlobalWindow(), &out).ok());
  EXPECT_TRUE(out.empty());

  // A room explored everywhere but one cell at (2.5, 2.5): the closing fills the pinhole.
  BevMap h;
  h.UpdateAgent(PoseFromXyzRpy(1.0, 1.0, 0, 0, 0, 0));
  Paint(&h, 0, 0, 4, 2.5, kExplored);
  Paint(&h, 0, 2.55, 4, 4, kExplored);
  Paint(&h, 0, 2.5, 2.5, 2.55, kExplored);
  Paint(&h, 2.55, 2.5, 4, 2.55, kExplored);
  Paint(&h, -0.1, -0.1, 4.1, 0, kExplored | kOccupied);
  Paint(&h, -0.1, 4, 4.1, 4.1, kExplored | kOccupied);
  Paint(&h, -0.1, 0, 0, 4, kExplored | kOccupied);
  Paint(&h, 4, 0, 4.1, 4, kExplored | kOccupied);
  ASSERT_EQ(h.grid().Get(h.geometry().WorldToCell(2.52, 2.52)), 0);
  ASSERT_TRUE(fx.Extract(h, h.GlobalWindow(), &out).ok());
  EXPECT_TRUE(out.empty());
  FrontierOptions no_close;
  no_close.close_explored = false;
  no_close.min_cells = 1;
  FrontierExtractor raw(no_close);
  ASSERT_TRUE(raw.Extract(h, h.GlobalWindow(), &out).ok());
  EXPECT_EQ(out.size(), 1u);  // without the closing the pinhole is a (spurious) frontier
}

TEST(FrontierExtractor, MergesDuplicatesCapsAndOrders) {
  // A long explored corridor along x with many short openings into unknown space on its
  // north side, 0.6 m apart: neighbours merge (1.0 m), the rest are capped at max_count.
  BevMap m;
  m.UpdateAgent(PoseFromXyzRpy(0.5, 0.5, 0, 0, 0, 0));
  Paint(&m, 0, 0, 60, 1, kExplored);
  Paint(&m, 0, -0.1, 60, 0, kExplored | kOccupied);
  Paint(&m, -0.1, 0, 0, 1, kExplored | kOccupied);
  Paint(&m, 60, 0, 60.1, 1, kExplored | kOccupied);
  for (int i = 0; i < 100; ++i) {
    const double x = 0.5 * i;
    // Wall segments 0.2 m long with 0.3 m openings.
    Paint(&m, x, 1, x + 0.2, 1.1, kExplored | kOccupied);
  }
  FrontierOptions o;
  o.obstacle_dilation = 0.0;
  o.min_cells = 3;
  FrontierExtractor fx(o);
  std::vector<Frontier> out;
  ASSERT_TRUE(fx.Extract(m, m.GlobalWindow(), &out).ok());
  EXPECT_EQ(out.size(), 32u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (std::size_t j = i + 1; j < out.size(); ++j) {
      EXPECT_GE((out[i].position - out[j].position).norm(), 1.0);
    }
    if (i > 0) {
      EXPECT_GE(out[i - 1].size, out[i].size);
    }
  }
  // Deterministic: the same map gives the same list.
  std::vector<Frontier> again;
  ASSERT_TRUE(fx.Extract(m, m.GlobalWindow(), &again).ok());
  ASSERT_EQ(again.size(), out.size());
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(again[i].cell, out[i].cell);
}

TEST(FrontierExtractor, NoFrontierAtTheWindowBorder) {
  // Explored floor that runs past the local window's edge: the crop edge is not a frontier.
  BevMap m;
  m.UpdateAgent(PoseFromXyzRpy(0, 0, 0, 0, 0, 0));
  Paint(&m, -20, -1, 20, 1, kExplored);
  Paint(&m, -20, -1.1, 20, -1, kExplored | kOccupied);
  Paint(&m, -20, 1, 20, 1.1, kExplored | kOccupied);
  FrontierExtractor fx;
  std::vector<Frontier> out;
  ASSERT_TRUE(fx.Extract(m, m.LocalWindow(), &out).ok());
  EXPECT_TRUE(out.empty());
  // The global window contains both corridor ends: two frontiers, at x = -20 and x = 20.
  ASSERT_TRUE(fx.Extract(m, m.GlobalWindow(), &out).ok());
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(std::fabs(out[0].position.x()), 20.0, 0.1);
  EXPECT_NEAR(std::fabs(out[1].position.x()), 20.0, 0.1);
}

TEST(FrontierExtractor, FromDepthAfterAPanoramicSweep) {
  // The box room of the map tests with a doorway in its far wall: after the 12-step sweep
  // the doorway is a frontier and nothing is reported inside the closed walls.
  sim::BoxScene s;
  s.AddBox({-2.1, -2.1, 0}, {4.1, -2.0, 2.6});
  s.AddBox({-2.1, 2.0, 0}, {4.1, 2.1, 2.6});
  s.AddBox({-2.1, -2.0, 0}, {-2.0, 2.0, 2.6});
  s.AddBox({4.0, -2.0, 0}, {4.1, -0.5, 2.6});
  s.AddBox({4.0, 0.5, 0}, {4.1, 2.0, 2.6});
  BevMap m;
  map::DepthIntegrator d;
  for (int i = 0; i < 12; ++i)
    testing::IntegrateView(s, testing::BodyPose(0, 0, i * M_PI / 6), &d, &m);
  FrontierExtractor fx;
  std::vector<Frontier> out;
  ASSERT_TRUE(fx.Extract(m, m.GlobalWindow(), &out).ok());
  ASSERT_FALSE(out.empty());
  bool doorway = false;
  for (const Frontier& f : out) {
    EXPECT_GE(f.position.x(), 3.9)
        << "frontier inside the closed room at " << f.position.transpose();
    doorway |= f.position.x() > 3.9 && std::fabs(f.position.y()) < 1.0;
  }
  EXPECT_TRUE(doorway);
}

}  // namespace
}  // namespace intentnav::frontier
