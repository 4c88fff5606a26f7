// AgileX 0x311 odometer counters that step farther than the wheels can travel (a counter
// restart or jump) re-reference odometry instead of moving the pose. The frames are packed
// here from the manual (int32 big-endian millimetres, left then right), not by the SDK.
#include <gtest/gtest.h>

#include <memory>

#include "intentnav/can/agilex_base_driver.h"
#include "intentnav/can/loopback_transport.h"

namespace intentnav::can {
namespace {

CanFrame Odometry311(int32_t left_mm, int32_t right_mm) {
  CanFrame f;
  f.id = 0x311;
  f.dlc = 8;
  const uint32_t v[2] = {static_cast<uint32_t>(left_mm), static_cast<uint32_t>(right_mm)};
  for (int w = 0; w < 2; ++w) {
    for (int b = 0; b < 4; ++b) f.data[4 * w + b] = static_cast<uint8_t>(v[w] >> (24 - 8 * b));
  }
  return f;
}

TEST(OdometryRereference, ImpossibleCounterStepMovesNothingAndIsReported) {
  LoopbackBus bus;
  auto host = bus.Connect();
  auto robot = bus.Connect();
  AgilexDriverOptions o;
  o.odometry_track_width = 0.5;
  o.odometry_max_wheel_speed = 1.0;
  AgilexBaseDriver driver(host.get(), o);
  double now = 0.0;
  int32_t mm = 0;
  auto drive = [&](int frames, int32_t step_mm) {
    for (int i = 0; i < frames; ++i) {
      now += 0.02;
      mm += step_mm;
      ASSERT_TRUE(robot->Send(Odometry311(mm, mm)).ok());
      ASSERT_TRUE(driver.Poll(now).ok());
    }
  };
  drive(51, 10);  // 0.5 m/s for 1 s (the first frame is the reference)
  EXPECT_NEAR(driver.status().feedback.odometry.x, 0.5, 1e-9);
  EXPECT_EQ(driver.status().feedback.odometry_rereferences, 0u);
  drive(1, -500000);  // the counters jump back 500 m in 20 ms
  EXPECT_NEAR(driver.status().feedback.odometry.x, 0.5, 1e-9);
  EXPECT_EQ(driver.status().feedback.odometry_rereferences, 1u);
  drive(50, 10);  // and the pose carries on from where it was
  EXPECT_NEAR(driver.status().feedback.odometry.x, 1.0, 1e-9);
  // A fast but possible step (0.9 m/s at a 1.0 m/s limit) is integrated.
  drive(1, 18);
  EXPECT_NEAR(driver.status().feedback.odometry.x, 1.018, 1e-9);
  EXPECT_EQ(driver.status().feedback.odometry_rereferences, 1u);
}

TEST(OdometryRereference, MaxWheelSpeedMustBePositive) {
  AgilexDriverOptions o;
  o.odometry_max_wheel_speed = 0.0;
  const Status s = AgilexBaseDriver::ValidateOptions(o);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("odometry_max_wheel_speed"), std::string::npos);
}

}  // namespace
}  // namespace intentnav::can
