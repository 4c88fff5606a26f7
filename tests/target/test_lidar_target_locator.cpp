#include <gtest/gtest.h>

#include <cmath>

#include "intentnav/map/cell_flags.h"
#include "intentnav/target/lidar_target_locator.h"
#include "support/test_scenes.h"

namespace intentnav::target {
namespace {

TEST(LidarTargetLocator, FirstOccupiedCellAlongTheBoxBearing) {
  map::BevMap m;
  // An obstacle 3 m ahead and 1 m to the left; another further along the same bearing.
  m.grid().Set(m.geometry().WorldToCell(3.0, 1.0), map::kOccupied | map::kExplored);
  m.grid().Set(m.geometry().WorldToCell(6.0, 2.0), map::kOccupied | map::kExplored);
  const map::PinholeIntrinsics k = testing::DefaultIntrinsics();
  const Pose3 cam = testing::CameraPose(testing::BodyPose(0, 0, 0));
  // The column whose ray passes through the obstacle cell's centre: bearing beta = atan2(y, x),
  // u = cx + fx * tan(yaw - beta) for a camera at yaw.
  const Eigen::Vector2d c = m.geometry().CellCentre(m.geometry().WorldToCell(3.0, 1.0));
  const double beta = std::atan2(c.y(), c.x());
  const double u = k.cx + k.fx * std::tan(0.0 - beta);
  Eigen::Vector2d hit;
  bool found = false;
  ASSERT_TRUE(LocateByRayCast(m, k, cam, u, {}, &hit, &found).ok());
  ASSERT_TRUE(found);
  EXPECT_NEAR(hit.x(), 3.0, 0.05);
  EXPECT_NEAR(hit.y(), 1.0, 0.05);
  // The centre column meets nothing within range: no target.
  ASSERT_TRUE(LocateByRayCast(m, k, cam, k.cx, {}, &hit, &found).ok());
  EXPECT_FALSE(found);
  // Turned 90 deg left, the same obstacle is to the right of the view.
  const Pose3 left = testing::CameraPose(testing::BodyPose(0, 0, M_PI / 2));
  ASSERT_TRUE(
      LocateByRayCast(m, k, left, k.cx + k.fx * std::tan(M_PI / 2 - beta), {}, &hit, &found).ok());
  ASSERT_TRUE(found);
  EXPECT_NEAR(hit.x(), 3.0, 0.05);
  EXPECT_NEAR(hit.y(), 1.0, 0.05);
  EXPECT_EQ(LocateByRayCast(m, k, cam, NAN, {}, &hit, &found).code(), StatusCode::kNonFinite);
}

}  // namespace
}  // namespace intentnav::target
