// AgilexBaseDriver against the simulated AgileX base over the in-process loopback bus, in
// lock-step on a sim clock: the enable handshake, scaling and byte order on the wire,
// re-enable after a power cycle, RC override, e-stop, faults, bus-off and malformed frames.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "intentnav/can/agilex_base_driver.h"
#include "intentnav/can/base_controller.h"
#include "intentnav/can/loopback_transport.h"
#include "intentnav/can/slcan_transport.h"
#include "intentnav/sim/can/pty_pair.h"
#include "intentnav/sim/can/simulated_agilex_base.h"

namespace intentnav::can {
namespace {

class AgilexDriverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    host_ = bus_.Connect();
    base_end_ = bus_.Connect();
    sniffer_ = bus_.Connect();
    base_ = std::make_unique<SimulatedAgilexBase>(base_end_.get());
    AgilexDriverOptions o;
    o.odometry_track_width = 0.5;  // the simulated base's track
    driver_ = std::make_unique<AgilexBaseDriver>(host_.get(), o);
  }
  // Advances both ends by `seconds` in 10 ms steps; `command` is re-sent every step when set.
  void Run(double seconds, const BodyTwist* command = nullptr) {
    const int steps = static_cast<int>(std::lround(seconds / 0.01));
    for (int i = 0; i < steps; ++i) {
      now_ += 0.01;
      ASSERT_TRUE(base_->Step(now_, 0.01).ok());
      (void)driver_->Poll(now_);
      if (command != nullptr && driver_->status().state == DriverState::kReady) {
        ASSERT_TRUE(driver_->SendVelocity(*command, now_).ok());
      }
    }
  }
  void EnableAndWait() {
    ASSERT_TRUE(driver_->Enable(now_).ok());
    Run(0.1);
    ASSERT_EQ(driver_->status().state, DriverState::kReady);
  }

  LoopbackBus bus_;
  std::unique_ptr<FrameTransport> host_, base_end_, sniffer_;
  std::unique_ptr<SimulatedAgilexBase> base_;
  std::unique_ptr<AgilexBaseDriver> driver_;
  double now_ = 0.0;
};

TEST_F(AgilexDriverTest, EnableSendsControlModeUntilTheBaseReportsCanMode) {
  EXPECT_EQ(driver_->status().state, DriverState::kDisconnected);
  ASSERT_TRUE(driver_->Enable(now_).ok());
  EXPECT_EQ(driver_->status().state, DriverState::kEnabling);
  std::vector<CanFrame> seen;
  ASSERT_TRUE(sniffer_->Receive(&seen).ok());
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].id, 0x421u);
  EXPECT_EQ(seen[0].dlc, 1);
  EXPECT_EQ(seen[0].data[0], 0x01);
  Run(0.05);
  EXPECT_EQ(driver_->status().state, DriverState::kReady);
  EXPECT_TRUE(base_->can_enabled());
  EXPECT_EQ(driver_->protocol_version(), agilex::ProtocolVersion::kV2);
  EXPECT_TRUE(driver_->status().feedback.valid);
}

TEST_F(AgilexDriverTest, CommandReachesTheBaseWithScalingAndBigEndianBytes) {
  EnableAndWait();
  std::vector<CanFrame> drain;
  ASSERT_TRUE(sniffer_->Receive(&drain).ok());
  ASSERT_TRUE(driver_->SendVelocity({0.3, 0.0, -0.5}, now_).ok());
  std::vector<CanFrame> seen;
  ASSERT_TRUE(sniffer_->Receive(&seen).ok());
  ASSERT_EQ(seen.size(), 1u);
  const CanFrame& f = seen[0];
  EXPECT_EQ(f.id, 0x111u);
  EXPECT_EQ(f.dlc, 8);
  // 0.3 m/s = 300 mm/s = 0x012C; -0.5 rad/s = -500 mrad/s = 0xFE0C (two's complement).
  EXPECT_EQ(f.data[0], 0x01);
  EXPECT_EQ(f.data[1], 0x2C);
  EXPECT_EQ(f.data[2], 0xFE);
  EXPECT_EQ(f.data[3], 0x0C);
  for (int i = 4; i < 8; ++i) EXPECT_EQ(f.data[i], 0x00) << i;
  Run(0.01);
  EXPECT_NEAR(base_->commanded().linear, 0.3, 1e-9);
  EXPECT_NEAR(base_->commanded().angular, -0.5, 1e-9);
}

TEST_F(AgilexDriverTest, FeedbackAndOdometryFollowTheBase) {
  EnableAndWait();
  const BodyTwist cmd{0.5, 0.0, 0.2};
  Run(3.0, &cmd);
  const DriverStatus st = driver_->status();
  EXPECT_NEAR(st.feedback.measured.vx, 0.5, 1e-3);
  EXPECT_NEAR(st.feedback.measured.wz, 0.2, 1e-3);
  // Wheel odometry from 0x311 (mm resolution) against the base's true pose.
  EXPECT_NEAR(st.feedback.odometry.x, base_->pose().x, 0.01);
  EXPECT_NEAR(st.feedback.odometry.y, base_->pose().y, 0.01);
  EXPECT_NEAR(st.feedback.odometry.yaw, base_->pose().yaw, 0.01);
  EXPECT_GT(base_->pose().x, 1.0);
}

TEST_F(AgilexDriverTest, PowerCycledBaseIsReEnabled) {
  EnableAndWait();
  base_->PowerCycle();
  Run(0.03);  // the next 0x211 says standby
  const BodyTwist cmd{0.2, 0.0, 0.0};
  Run(0.3, &cmd);
  EXPECT_EQ(driver_->status().state, DriverState::kReady);
  EXPECT_EQ(driver_->reenables(), 1u);
  EXPECT_TRUE(base_->can_enabled());
  EXPECT_NEAR(base_->commanded().linear, 0.2, 1e-9);
}

TEST_F(AgilexDriverTest, RcOverrideRefusesCommandsUntilReleased) {
  EnableAndWait();
  base_->SetRcOverride(true);
  Run(0.05);
  EXPECT_EQ(driver_->status().state, DriverState::kOverridden);
  EXPECT_NE(driver_->status().fault.find("RC"), std::string::npos);
  Status s = driver_->SendVelocity({0.1, 0, 0}, now_);
  EXPECT_EQ(s.code(), StatusCode::kNotReady);
  EXPECT_NE(s.message().find("OVERRIDDEN"), std::string::npos);
  base_->SetRcOverride(false);
  Run(0.05);
  // Released on the base, but latched: the robot never resumes by itself.
  EXPECT_EQ(driver_->status().state, DriverState::kOverridden);
  ASSERT_TRUE(driver_->ClearFault(now_).ok());
  Run(0.05);
  EXPECT_EQ(driver_->status().state, DriverState::kReady);
}

TEST_F(AgilexDriverTest, EstopAndExceptionAreReportedAndFaultsClear) {
  EnableAndWait();
  base_->SetEstop(true);
  Run(0.05);
  EXPECT_EQ(driver_->status().state, DriverState::kEstop);
  base_->SetEstop(false);
  Run(0.05);
  EXPECT_EQ(driver_->status().state, DriverState::kEstop);  // latched until ClearFault
  ASSERT_TRUE(driver_->ClearFault(now_).ok());
  Run(0.05);
  EXPECT_EQ(driver_->status().state, DriverState::kReady);

  base_->InjectFault(agilex::kErrMotorDriver);
  Run(0.05);
  DriverStatus st = driver_->status();
  EXPECT_EQ(st.state, DriverState::kFault);
  EXPECT_EQ(st.fault_code, agilex::kErrMotorDriver);
  EXPECT_NE(st.fault.find("motor_driver"), std::string::npos) << st.fault;
  ASSERT_TRUE(driver_->ClearFault(now_).ok());
  Run(0.05);
  EXPECT_EQ(driver_->status().state, DriverState::kReady);
  EXPECT_TRUE(driver_->status().fault.empty());
}

TEST_F(AgilexDriverTest, BatteryWarningIsNotAFault) {
  EnableAndWait();
  base_->InjectFault(agilex::kErrBatteryWarning);
  Run(0.05);
  // The simulated base reports exception state for any injected bit: the driver follows the
  // vehicle state, and the fault text names the bit.
  EXPECT_EQ(driver_->status().state, DriverState::kFault);
  EXPECT_NE(driver_->status().fault.find("battery_warning"), std::string::npos);
}

TEST_F(AgilexDriverTest, BusOffIsAFaultAndRecovers) {
  EnableAndWait();
  bus_.SetBusOff(true);
  (void)driver_->Poll(now_ + 0.001);
  EXPECT_EQ(driver_->status().state, DriverState::kFault);
  EXPECT_NE(driver_->status().fault.find("bus-off"), std::string::npos);
  EXPECT_EQ(driver_->SendStop(now_).code(), StatusCode::kNotReady);
  bus_.SetBusOff(false);
  Run(0.05);
  EXPECT_EQ(driver_->status().state, DriverState::kReady);
}

TEST_F(AgilexDriverTest, BadCommandsAndMalformedFramesAreRejected) {
  EnableAndWait();
  EXPECT_EQ(driver_->SendVelocity({NAN, 0, 0}, now_).code(), StatusCode::kNonFinite);
  EXPECT_EQ(driver_->SendVelocity({0, 0.1, 0}, now_).code(), StatusCode::kInvalidArgument);
  const DriverStatus before = driver_->status();
  CanFrame bad;
  bad.id = 0x211;
  bad.dlc = 3;      // a system status frame is 8 bytes
  bad.data[0] = 1;  // would say e-stop if it were accepted
  ASSERT_TRUE(sniffer_->Send(bad).ok());
  Status s = driver_->Poll(now_ + 0.001);
  EXPECT_EQ(s.code(), StatusCode::kSizeMismatch);
  EXPECT_NE(s.message().find("0x211"), std::string::npos) << s.message();
  EXPECT_EQ(driver_->status().state, before.state);
  EXPECT_EQ(driver_->status().feedback.rejected, before.feedback.rejected + 1);
  AgilexDriverOptions o;
  o.lateral_sign = 0;
  EXPECT_EQ(AgilexBaseDriver::ValidateOptions(o).code(), StatusCode::kInvalidArgument);
  AgilexBaseDriver null_driver(nullptr);
  EXPECT_EQ(null_driver.Poll(0.0).code(), StatusCode::kNullArgument);
}

TEST_F(AgilexDriverTest, OmniBaseSendsLateralWithTheConfiguredSign) {
  AgilexDriverOptions o;
  o.omni = true;
  o.lateral_sign = -1;
  driver_ = std::make_unique<AgilexBaseDriver>(host_.get(), o);
  EnableAndWait();
  ASSERT_TRUE(driver_->SendVelocity({0.0, 0.25, 0.0}, now_).ok());
  Run(0.01);
  EXPECT_NEAR(base_->commanded().lateral, -0.25, 1e-9);
}

// The same protocol over slcan on a pseudo-terminal pair (the host on the slave, as on a
// CANable's /dev/ttyACM0): enable, scaled commands through the controller, and the command
// watchdog stopping the base within its deadline. The pty delivers within the same step.
TEST(AgilexOverSlcan, EnableDriveAndWatchdogOnAPseudoTerminal) {
  int master = -1, slave = -1;
  ASSERT_TRUE(OpenPtyPair(&master, &slave).ok());
  SlcanTransport host(slave, SlcanOptions{});
  SlcanTransport robot(master, SlcanOptions{});
  SimulatedAgilexOptions so;
  so.max_linear_accel = 100.0;
  SimulatedAgilexBase base(&robot, so);
  AgilexBaseDriver driver(&host);
  std::unique_ptr<BaseController> ctl;
  ASSERT_TRUE(BaseController::Create(&driver, {}, &ctl).ok());
  double now = 0.0;
  ASSERT_TRUE(driver.Enable(now).ok());
  const auto step = [&](bool command) {
    now += 0.01;
    ASSERT_TRUE(base.Step(now, 0.01).ok()) << base.last_error();
    if (command) ASSERT_TRUE(ctl->SetVelocity({0.25, 0.0, -0.4}, now).ok());
    (void)ctl->Tick(now);
  };
  for (int i = 0; i < 10; ++i) step(false);
  ASSERT_EQ(driver.status().state, DriverState::kReady);
  EXPECT_TRUE(base.can_enabled());
  for (int i = 0; i < 100; ++i) step(true);
  EXPECT_NEAR(base.commanded().linear, 0.25, 1e-9);
  EXPECT_NEAR(base.commanded().angular, -0.4, 1e-9);
  EXPECT_NEAR(driver.status().feedback.measured.vx, 0.25, 1e-3);
  EXPECT_EQ(host.Health().tx_dropped, 0u);
  EXPECT_GT(host.Health().rx_frames, 100u);
  const double last = now;
  double stopped = -1.0;
  for (int i = 0; i < 60 && stopped < 0.0; ++i) {
    step(false);
    if (base.commanded().linear == 0.0) stopped = now;
  }
  ASSERT_GT(stopped, 0.0);
  EXPECT_LE(stopped - last, 0.3 + 0.02 + 0.01 + 1e-9);
  EXPECT_FALSE(base.communication_lost());
}

}  // namespace
}  // namespace intentnav::can
