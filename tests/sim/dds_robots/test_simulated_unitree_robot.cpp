#include <gtest/gtest.h>

#include <cmath>

#include "dds_test_util.h"
#include "intentnav/dds/g1_loco_client.h"
#include "intentnav/dds/go2_sport_client.h"
#include "intentnav/dds/participant.h"
#include "intentnav/dds/ros2_odometry_subscriber.h"
#include "intentnav/sim/dds_robots/simulated_unitree_robot.h"

namespace intentnav::dds {
namespace {

class SimRobotTest : public ::testing::Test {
 protected:
  void OpenOn(uint32_t n, const SimulatedUnitreeRobotOptions& ro) {
    ASSERT_TRUE(client_p_.Open(test::TestDomain(n)).ok());
    ASSERT_TRUE(robot_p_.Open(test::TestDomain(n)).ok());
    ASSERT_TRUE(robot_.Open(robot_p_, ro).ok());
    ASSERT_TRUE(robot_.Poll(0.0).ok());
  }
  void Deliver(uint64_t requests, double t) {
    ASSERT_TRUE(test::WaitUntil([&] {
      (void)robot_.Poll(t);
      return robot_.state().requests >= requests;
    }));
  }

  Participant client_p_, robot_p_;
  SimulatedUnitreeRobot robot_;
};

TEST_F(SimRobotTest, Go2MoveStreamedForOneSecondGivesExactDisplacement) {
  OpenOn(60, {});
  Go2SportClient go2;
  ASSERT_TRUE(go2.Open(client_p_).ok());
  ASSERT_TRUE(go2.client().WaitForMatchedReader(2.0).ok());
  for (int i = 0; i < 10; ++i) {  // a Move every 0.1 s, as a controller would
    ASSERT_TRUE(go2.Move(0.5, 0.2, 0.0).ok());
    Deliver(i + 1, i * 0.1);
  }
  ASSERT_TRUE(robot_.Poll(1.0).ok());
  SimulatedRobotState s = robot_.state();
  EXPECT_NEAR(s.x, 0.5, 1e-9);
  EXPECT_NEAR(s.y, 0.2, 1e-9);
  EXPECT_EQ(s.vx, 0.5);  // last Move still holding (until 1.4 s)
  // No further Move: the robot stops by itself 0.5 s after the last one.
  ASSERT_TRUE(robot_.Poll(3.0).ok());
  s = robot_.state();
  EXPECT_NEAR(s.x, 0.5 + 0.5 * 0.4, 1e-9);
  EXPECT_EQ(s.vx, 0.0);
  EXPECT_EQ(s.cmd_vx, 0.5);  // commanded stays visible
  EXPECT_EQ(s.move_requests, 10u);
}

TEST_F(SimRobotTest, Go2MoveWithYawRateFollowsTheArc) {
  SimulatedUnitreeRobotOptions ro;
  ro.go2_move_hold_s = 0.0;  // hold until StopMove
  OpenOn(61, ro);
  Go2SportClient go2;
  ASSERT_TRUE(go2.Open(client_p_).ok());
  ASSERT_TRUE(go2.client().WaitForMatchedReader(2.0).ok());
  ASSERT_TRUE(go2.Move(0.5, 0.0, 0.5).ok());
  Deliver(1, 0.0);
  ASSERT_TRUE(robot_.Poll(0.4).ok());  // integration splits anywhere: exact per interval
  ASSERT_TRUE(robot_.Poll(1.0).ok());
  const SimulatedRobotState s = robot_.state();
  EXPECT_NEAR(s.x, std::sin(0.5), 1e-9);  // r = v / w = 1 m, angle 0.5 rad
  EXPECT_NEAR(s.y, 1.0 - std::cos(0.5), 1e-9);
  EXPECT_NEAR(s.yaw, 0.5, 1e-12);
  ASSERT_TRUE(go2.client().Send(1003, "", true).ok());  // StopMove, no reply
  Deliver(2, 1.0);
  ASSERT_TRUE(robot_.Poll(2.0).ok());
  EXPECT_NEAR(robot_.state().x, std::sin(0.5), 1e-9);
  EXPECT_EQ(robot_.state().stop_requests, 1u);
  EXPECT_EQ(robot_.Poll(1.5).code(), StatusCode::kTimeBackwards);
}

TEST_F(SimRobotTest, G1SetVelocityHoldsForItsDuration) {
  SimulatedUnitreeRobotOptions ro;
  ro.flavor = UnitreeFlavor::kG1;
  OpenOn(62, ro);
  G1LocoClient g1;
  ASSERT_TRUE(g1.Open(client_p_).ok());
  ASSERT_TRUE(g1.client().WaitForMatchedReader(2.0).ok());
  ASSERT_TRUE(g1.SetVelocity(0.3, 0.0, 0.0, 2.0).ok());
  Deliver(1, 0.0);
  ASSERT_TRUE(robot_.Poll(1.0).ok());
  EXPECT_EQ(robot_.state().vx, 0.3);
  ASSERT_TRUE(robot_.Poll(5.0).ok());
  EXPECT_NEAR(robot_.state().x, 0.6, 1e-9);
  EXPECT_EQ(robot_.state().vx, 0.0);
}

TEST_F(SimRobotTest, PublishesOdometryThatClosesTheRosPath) {
  SimulatedUnitreeRobotOptions ro;
  ro.publish_odometry = true;
  ro.x0 = 2.0;
  ro.y0 = -1.0;
  ro.yaw0 = M_PI / 2;
  Participant ros_p;
  ASSERT_TRUE(ros_p.Open(test::TestDomain(63)).ok());
  Ros2OdometrySubscriber odom;
  ASSERT_TRUE(odom.Open(ros_p).ok());
  OpenOn(63, ro);
  Go2SportClient go2;
  ASSERT_TRUE(go2.Open(client_p_).ok());
  ASSERT_TRUE(go2.client().WaitForMatchedReader(2.0).ok());
  ASSERT_TRUE(go2.Move(0.4, 0.0, 0.0).ok());  // forward = +y in the map (yaw 90 deg)
  Deliver(1, 0.1);
  ASSERT_TRUE(robot_.Poll(0.5).ok());
  PlanarOdometry out;
  ASSERT_TRUE(test::WaitUntil([&] {
    (void)odom.Poll();
    return odom.Latest(&out).ok() && out.stamp == 0.5;
  }));
  EXPECT_NEAR(out.x, 2.0, 1e-9);
  EXPECT_NEAR(out.y, -1.0 + 0.4 * 0.4, 1e-9);
  EXPECT_NEAR(out.yaw, M_PI / 2, 1e-9);
  EXPECT_EQ(out.twist.vx, 0.4);
  EXPECT_EQ(out.frame_id, "map");
  EXPECT_EQ(out.child_frame_id, "sensor");
}

TEST_F(SimRobotTest, RequestLogIsBounded) {
  SimulatedUnitreeRobotOptions ro;
  ro.request_log_capacity = 4;
  OpenOn(65, ro);
  Go2SportClient go2;
  ASSERT_TRUE(go2.Open(client_p_).ok());
  ASSERT_TRUE(go2.client().WaitForMatchedReader(2.0).ok());
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(go2.Move(0.1, 0, 0).ok());
  Deliver(10, 0.1);
  const auto log = robot_.requests();
  EXPECT_LE(log.size(), 4u);
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back().id, 10);  // the newest are kept
  EXPECT_EQ(robot_.state().requests, 10u);
}

TEST(SimulatedUnitreeRobot, RejectsBadOptions) {
  Participant p;
  ASSERT_TRUE(p.Open(test::TestDomain(64)).ok());
  SimulatedUnitreeRobot robot;
  EXPECT_EQ(robot.Poll(0.0).code(), StatusCode::kNotReady);
  EXPECT_EQ(robot.Start().code(), StatusCode::kNotReady);
  SimulatedUnitreeRobotOptions o;
  o.service = "";
  EXPECT_EQ(robot.Open(p, o).code(), StatusCode::kInvalidArgument);
  o = {};
  o.x0 = std::nan("");
  EXPECT_EQ(robot.Open(p, o).code(), StatusCode::kNonFinite);
  o = {};
  o.request_log_capacity = 0;
  EXPECT_EQ(robot.Open(p, o).code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(robot.Open(p).ok());
  EXPECT_EQ(robot.Poll(std::nan("")).code(), StatusCode::kNonFinite);
}

}  // namespace
}  // namespace intentnav::dds
