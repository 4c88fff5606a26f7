#include <gtest/gtest.h>

#include <cmath>

#include "intentnav/core/pose.h"
#include "intentnav/planning/path_follower.h"

namespace intentnav::planning {
namespace {

std::vector<Eigen::Vector2d> LPath() {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i <= 60; ++i) p.emplace_back(0.05 * i, 0.0);  // 3 m east
  for (int i = 1; i <= 40; ++i) p.emplace_back(3.0, 0.05 * i);  // then 2 m north
  return p;
}

TEST(PathFollower, DiscreteActionsDriveAnIdealAgentToTheEnd) {
  PathFollower f;
  ASSERT_TRUE(f.SetPath(LPath()).ok());
  Eigen::Vector2d p(0, 0);
  double yaw = M_PI;  // facing away: must turn around first
  int steps = 0, turns = 0;
  DiscreteAction a = DiscreteAction::kMoveForward;
  for (; steps < 100; ++steps) {
    ASSERT_TRUE(f.NextAction(p, yaw, &a).ok());
    if (a == DiscreteAction::kStop) break;
    if (a == DiscreteAction::kMoveForward)
      p += 0.25 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    if (a == DiscreteAction::kTurnLeft) yaw = WrapAngle(yaw + M_PI / 6), ++turns;
    if (a == DiscreteAction::kTurnRight) yaw = WrapAngle(yaw - M_PI / 6), ++turns;
  }
  EXPECT_EQ(a, DiscreteAction::kStop);
  EXPECT_TRUE(f.reached());
  EXPECT_LE((p - Eigen::Vector2d(3.0, 2.0)).norm(), 0.25);
  EXPECT_GE(turns, 6 + 3);  // 180 deg, then 90 deg at the corner
  EXPECT_LE(steps, 40);     // 5 m / 0.25 m = 20 moves + turns
}

TEST(PathFollower, VelocityModeAndStuckDetection) {
  PathFollower f;
  ASSERT_TRUE(f.SetPath(LPath()).ok());
  VelocityCommand c;
  ASSERT_TRUE(f.NextVelocity({0, 0}, 0.0, &c).ok());
  EXPECT_NEAR(c.vx, 0.5, 1e-9);  // aligned: full speed, no turn
  EXPECT_NEAR(c.wz, 0.0, 1e-9);
  ASSERT_TRUE(f.NextVelocity({0, 0}, M_PI, &c).ok());
  EXPECT_EQ(c.vx, 0.0);  // facing away: turn in place
  EXPECT_NEAR(std::fabs(c.wz), 1.0, 1e-9);
  // The agent never moves: stuck after 8 updates.
  PathFollower g;
  ASSERT_TRUE(g.SetPath(LPath()).ok());
  DiscreteAction a;
  for (int i = 0; i < 7; ++i) ASSERT_TRUE(g.NextAction({0, 0}, 0.0, &a).ok());
  EXPECT_FALSE(g.stuck());
  ASSERT_TRUE(g.NextAction({0, 0}, 0.0, &a).ok());
  ASSERT_TRUE(g.NextAction({0, 0}, 0.0, &a).ok());
  EXPECT_TRUE(g.stuck());
}

TEST(PathFollower, BadInput) {
  PathFollower f;
  DiscreteAction a;
  EXPECT_EQ(f.NextAction({0, 0}, 0, &a).code(), StatusCode::kNotReady);
  EXPECT_EQ(f.SetPath({}).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(f.SetPath({{NAN, 0}}).code(), StatusCode::kNonFinite);
  ASSERT_TRUE(f.SetPath({{1, 1}}).ok());
  EXPECT_EQ(f.NextAction({NAN, 0}, 0, &a).code(), StatusCode::kNonFinite);
  EXPECT_EQ(f.NextAction({0, 0}, 0, nullptr).code(), StatusCode::kNullArgument);
}

}  // namespace
}  // namespace intentnav::planning
