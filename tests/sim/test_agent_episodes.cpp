#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "intentnav/sim/episodes/agent.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/episodes/world_grid.h"
#include "intentnav/sim/world/house.h"
#include "support/test_scenes.h"

namespace intentnav::sim {
namespace {

// Room with inner faces x in [0, 4], y in [0, 3].
WorldGrid RoomGrid(BoxScene* s) {
  testing::AddRoom(s, 0, 0, 4, 3);
  WorldGrid g;
  EXPECT_TRUE(BuildWorldGrid(*s, {-0.2, -0.2}, {4.2, 3.2}, AgentBody{}, &g).ok());
  return g;
}

TEST(WorldGrid, ErodedByTheRadiusAndHeightAware) {
  BoxScene s;
  s.AddBox({1.0, 1.0, 0.72}, {1.8, 1.6, 0.76}, "table");  // blocks a 0.88 m agent
  s.AddBox({3.0, 2.0, 1.6}, {3.5, 2.5, 2.6}, "shelf");    // above the agent: does not
  const WorldGrid g = RoomGrid(&s);
  EXPECT_TRUE(g.Navigable(2.0, 0.5));
  EXPECT_TRUE(g.Navigable(0.25, 1.5));   // 0.25 m from the wall face: the 0.18 m disc fits
  EXPECT_FALSE(g.Navigable(0.1, 1.5));   // 0.1 m from the wall: it does not
  EXPECT_FALSE(g.Navigable(1.4, 1.3));   // under the table
  EXPECT_FALSE(g.Navigable(1.9, 1.3));   // 0.1 m from the table edge
  EXPECT_TRUE(g.Navigable(3.25, 2.25));  // under the shelf
  EXPECT_FALSE(g.Navigable(-1.0, 1.0));  // outside
}

TEST(Agent, DiscreteActionsWithoutSliding) {
  BoxScene s;
  const WorldGrid g = RoomGrid(&s);
  Agent agent(&g);
  AgentState st{{1.0, 1.5}, 0.0};
  bool hit = true;
  ASSERT_TRUE(agent.Step(Action::kMoveForward, &st, &hit).ok());
  EXPECT_FALSE(hit);
  EXPECT_NEAR(st.position.x(), 1.25, 1e-12);
  ASSERT_TRUE(agent.Step(Action::kTurnLeft, &st).ok());
  EXPECT_NEAR(st.yaw, M_PI / 6, 1e-12);
  ASSERT_TRUE(agent.Step(Action::kTurnRight, &st).ok());
  ASSERT_TRUE(agent.Step(Action::kTurnRight, &st).ok());
  EXPECT_NEAR(st.yaw, -M_PI / 6, 1e-12);
  // Walk into the east wall at a slant: moves until blocked, then stays exactly in place.
  // From x = 3.7 a 0.25 m step would put the 0.18 m disc through the face at x = 4.
  st = AgentState{{3.7, 1.5}, 0.3};
  ASSERT_TRUE(agent.Step(Action::kMoveForward, &st, &hit).ok());
  EXPECT_TRUE(hit);
  EXPECT_NEAR(st.position.x(), 3.7, 1e-12);
  EXPECT_NEAR(st.position.y(), 1.5, 1e-12);
  ASSERT_TRUE(agent.Step(Action::kStop, &st).ok());
  EXPECT_NEAR(st.position.x(), 3.7, 1e-12);
  EXPECT_EQ(agent.Step(static_cast<Action>(42), &st).code(), StatusCode::kInvalidArgument);
  AgentState bad{{NAN, 0}, 0};
  EXPECT_EQ(agent.Step(Action::kMoveForward, &bad).code(), StatusCode::kNonFinite);
}

TEST(Agent, ContinuousModeIntegratesAndClampsToTheProfile) {
  BoxScene s;
  const WorldGrid g = RoomGrid(&s);
  Agent agent(&g);
  const MotionProfile p = WheeledMecanumProfile();
  AgentState st{{1.0, 1.5}, 0.0};
  ASSERT_TRUE(agent.StepVelocity(p, 0.5, 0.0, 0.0, 1.0, &st).ok());
  EXPECT_NEAR(st.position.x(), 1.5, 1e-9);
  ASSERT_TRUE(agent.StepVelocity(p, 0.0, 0.4, 0.0, 1.0, &st).ok());  // holonomic sideways
  EXPECT_NEAR(st.position.y(), 1.9, 1e-9);
  ASSERT_TRUE(agent.StepVelocity(p, 0.0, 0.0, 9.0, 1.0, &st).ok());  // clamped to 1.5 rad/s
  EXPECT_NEAR(st.yaw, 1.5, 1e-9);
  // Driving an arc: v = 0.5 m/s, w = 0.5 rad/s for pi s is a quarter circle of radius 1 m.
  st = AgentState{{2.0, 0.6}, 0.0};
  ASSERT_TRUE(agent.StepVelocity(p, 0.5, 0.0, 0.5, M_PI, &st).ok());
  EXPECT_NEAR(st.position.x(), 3.0, 0.01);
  EXPECT_NEAR(st.position.y(), 1.6, 0.01);
  EXPECT_NEAR(st.yaw, M_PI / 2, 0.02);
  // Into the wall: stops before it, collided.
  st = AgentState{{3.0, 1.5}, 0.0};
  bool hit = false;
  ASSERT_TRUE(agent.StepVelocity(p, 0.8, 0.0, 0.0, 5.0, &st, &hit).ok());
  EXPECT_TRUE(hit);
  EXPECT_LT(st.position.x(), 4.0 - 0.18 + 0.05);
  EXPECT_GT(st.position.x(), 3.6);
  // Pressed against the wall it still turns in place (the disc can always rotate).
  const AgentState pressed = st;
  ASSERT_TRUE(agent.StepVelocity(p, 0.8, 0.0, 1.0, 0.5, &st, &hit).ok());
  EXPECT_TRUE(hit);
  EXPECT_NEAR(st.yaw, 0.5, 0.03);
  EXPECT_LT((st.position - pressed.position).norm(), 0.3);
  EXPECT_EQ(agent.StepVelocity(p, NAN, 0, 0, 1, &st).code(), StatusCode::kNonFinite);
  EXPECT_EQ(agent.StepVelocity(p, 0, 0, 0, -1, &st).code(), StatusCode::kInvalidArgument);
  EXPECT_LT(HumanoidG1Profile().max_vx, QuadrupedGo2Profile().max_vx);
}

TEST(Episodes, GoalsReachableViewPointsValidDeterministicAndSaved) {
  int episodes_seen = 0;
  for (uint32_t seed : {100000u, 100001u, 100002u, 100003u, 100004u}) {
    const House house = GenerateHouse(seed);
    std::vector<Episode> eps;
    ASSERT_TRUE(GenerateEpisodes(house, 5, 1, EpisodeOptions{}, &eps).ok());
    std::vector<Episode> again;
    ASSERT_TRUE(GenerateEpisodes(house, 5, 1, EpisodeOptions{}, &again).ok());
    ASSERT_EQ(eps.size(), again.size());
    WorldGrid grid;
    ASSERT_TRUE(
        BuildWorldGrid(house.scene, house.bounds_min, house.bounds_max, AgentBody{}, &grid).ok());
    for (std::size_t i = 0; i < eps.size(); ++i) {
      const Episode& e = eps[i];
      ++episodes_seen;
      EXPECT_EQ(e.start_position, again[i].start_position);
      EXPECT_EQ(e.object_category, again[i].object_category);
      EXPECT_TRUE(grid.Navigable(e.start_position.x(), e.start_position.y()));
      EXPECT_TRUE(std::isfinite(e.geodesic_distance));
      EXPECT_GE(e.geodesic_distance, 1.0);
      ASSERT_FALSE(e.goals.empty());
      double nearest = 1e9;
      for (const GoalInstance& g : e.goals) {
        EXPECT_EQ(g.category, e.object_category);
        ASSERT_FALSE(g.view_points.empty());
        for (const Eigen::Vector2d& v : g.view_points) {
          EXPECT_TRUE(grid.Navigable(v.x(), v.y()));
          const Eigen::Vector2d q = v.cwiseMax(g.min).cwiseMin(g.max);
          EXPECT_LE((q - v).norm(), 1.0 + 1e-9);
          nearest = std::min(nearest, (v - e.start_position).norm());
        }
      }
      // Geodesic >= straight line, minus a cell of quantisation.
      EXPECT_GE(e.geodesic_distance, nearest - 0.08);
    }
    // Round trip through JSON.
    const std::string path = "/tmp/intentnav_episodes_" + std::to_string(seed) + ".json";
    ASSERT_TRUE(SaveEpisodes(path, eps).ok());
    std::vector<Episode> loaded;
    ASSERT_TRUE(LoadEpisodes(path, &loaded).ok());
    ASSERT_EQ(loaded.size(), eps.size());
    for (std::size_t i = 0; i < eps.size(); ++i) {
      EXPECT_EQ(loaded[i].episode_id, eps[i].episode_id);
      EXPECT_NEAR(loaded[i].start_yaw, eps[i].start_yaw, 1e-9);
      EXPECT_EQ(loaded[i].goals.size(), eps[i].goals.size());
      EXPECT_DOUBLE_EQ(loaded[i].geodesic_distance, eps[i].geodesic_distance);
    }
    std::remove(path.c_str());
  }
  EXPECT_GE(episodes_seen, 20);
}

TEST(Episodes, BadFilesAreRejected) {
  std::vector<Episode> eps;
  EXPECT_EQ(LoadEpisodes("/nonexistent/episodes.json", &eps).code(), StatusCode::kIo);
  const std::string path = "/tmp/intentnav_bad_episodes.json";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("{\"episodes\": [{\"episode_id\": 3}]}", f);
  std::fclose(f);
  EXPECT_EQ(LoadEpisodes(path, &eps).code(), StatusCode::kInvalidArgument);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace intentnav::sim
