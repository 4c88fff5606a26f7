#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <memory>

#include "intentnav/can/agilex_protocol.h"
#include "intentnav/can/loopback_transport.h"
#include "intentnav/sim/can/simulated_agilex_base.h"

namespace intentnav::can {
namespace {

// A minimal two-ended in-process transport, local to this test so it does not depend on the
// production loopback transport: what one end sends, the other end receives.
struct Wire {
  std::deque<CanFrame> to_a, to_b;
};

class TestEnd : public FrameTransport {
 public:
  TestEnd(std::shared_ptr<Wire> wire, bool is_a) : wire_(std::move(wire)), is_a_(is_a) {}
  const char* name() const override { return "test-wire"; }
  Status Send(const CanFrame& f) override {
    if (!IsValid(f)) return Status(StatusCode::kInvalidArgument, "invalid " + ToString(f));
    (is_a_ ? wire_->to_b : wire_->to_a).push_back(f);
    sent.push_back(f);
    return Status::Ok();
  }
  Status Receive(std::vector<CanFrame>* frames, std::size_t max_frames) override {
    auto& q = is_a_ ? wire_->to_a : wire_->to_b;
    std::size_t n = 0;
    while (!q.empty() && n < max_frames) {
      frames->push_back(q.front());
      q.pop_front();
      ++n;
    }
    return Status::Ok();
  }
  BusHealth Health() const override { return {}; }
  void Close() override {}
  std::vector<CanFrame> sent;

 private:
  std::shared_ptr<Wire> wire_;
  bool is_a_;
};

class SimulatedAgilexTest : public ::testing::Test {
 protected:
  SimulatedAgilexTest()
      : wire_(std::make_shared<Wire>()),
        host_(wire_, true),
        chassis_(wire_, false),
        base_(&chassis_) {}

  void SendMotion(double vx, double wz, double vy = 0.0) {
    CanFrame f;
    ASSERT_TRUE(agilex::EncodeMotion(vx, wz, vy, 0.0, &f).ok());
    ASSERT_TRUE(host_.Send(f).ok());
  }
  // Steps the base for `duration` seconds at 10 ms, resending the command at 50 Hz.
  void Drive(double vx, double wz, double vy, double duration) {
    const int n = static_cast<int>(std::lround(duration / kDt));
    for (int i = 0; i < n; ++i) {
      if (i % 2 == 0) SendMotion(vx, wz, vy);
      ASSERT_TRUE(base_.Step(now_, kDt).ok()) << base_.last_error();
      now_ += kDt;
    }
  }
  void Idle(double duration) {
    const int n = static_cast<int>(std::lround(duration / kDt));
    for (int i = 0; i < n; ++i) {
      ASSERT_TRUE(base_.Step(now_, kDt).ok());
      now_ += kDt;
    }
  }
  void Enable() {
    ASSERT_TRUE(host_.Send(agilex::EncodeControlMode(true)).ok());
    ASSERT_TRUE(base_.Step(now_, kDt).ok());
    now_ += kDt;
  }
  agilex::Feedback ReadFeedback() {
    std::vector<CanFrame> frames;
    EXPECT_TRUE(host_.Receive(&frames, 1024).ok());
    for (const CanFrame& f : frames) EXPECT_TRUE(agilex::Decode(f, &fb_).ok()) << ToString(f);
    last_frames_ = frames;
    return fb_;
  }

  static constexpr double kDt = 0.01;
  std::shared_ptr<Wire> wire_;
  TestEnd host_, chassis_;
  SimulatedAgilexBase base_;
  double now_ = 0.0;
  agilex::Feedback fb_;
  std::vector<CanFrame> last_frames_;
};

TEST_F(SimulatedAgilexTest, IgnoresCommandsUntilCanModeEnabled) {
  Drive(0.5, 0.0, 0.0, 0.5);
  EXPECT_EQ(base_.control_mode(), agilex::ControlMode::kStandby);
  EXPECT_GT(base_.ignored_commands(), 0u);
  EXPECT_DOUBLE_EQ(base_.pose().x, 0.0);
  EXPECT_DOUBLE_EQ(base_.velocity().vx, 0.0);
  EXPECT_EQ(ReadFeedback().status.control_mode, agilex::ControlMode::kStandby);

  Enable();
  EXPECT_EQ(base_.control_mode(), agilex::ControlMode::kCan);
  Drive(0.5, 0.0, 0.0, 2.0);
  EXPECT_NEAR(base_.velocity().vx, 0.5, 1e-9);
  // Ramp at 2 m/s^2 to 0.5 m/s takes 0.25 s: x = 0.5*2 - 0.5*0.5*0.25 (+ step discretisation).
  EXPECT_NEAR(base_.pose().x, 0.9375, 0.01);
  EXPECT_EQ(ReadFeedback().status.control_mode, agilex::ControlMode::kCan);
}

TEST_F(SimulatedAgilexTest, CommandScalingAndByteOrderOnTheWire) {
  Enable();
  SendMotion(1.2, -0.75, 0.0);
  ASSERT_FALSE(host_.sent.empty());
  const CanFrame& raw = host_.sent.back();
  EXPECT_EQ(raw.id, 0x111u);
  EXPECT_EQ(raw.dlc, 8);
  // 1200 mm/s = 0x04B0, -750 mrad/s = 0xFD12, high byte first.
  EXPECT_EQ(raw.data[0], 0x04);
  EXPECT_EQ(raw.data[1], 0xB0);
  EXPECT_EQ(raw.data[2], 0xFD);
  EXPECT_EQ(raw.data[3], 0x12);
  ASSERT_TRUE(base_.Step(now_, kDt).ok());
  EXPECT_DOUBLE_EQ(base_.commanded().linear, 1.2);
  EXPECT_DOUBLE_EQ(base_.commanded().angular, -0.75);
}

TEST_F(SimulatedAgilexTest, SpeedAndAccelerationLimits) {
  Enable();
  Drive(5.0, 10.0, 0.0, 0.1);
  // After 0.1 s the ramp limits apply (2 m/s^2, 4 rad/s^2).
  EXPECT_NEAR(base_.velocity().vx, 0.2, 1e-9);
  EXPECT_NEAR(base_.velocity().wz, 0.4, 1e-9);
  Drive(5.0, 10.0, 0.0, 2.0);
  EXPECT_NEAR(base_.velocity().vx, 1.5, 1e-9);  // max_linear
  EXPECT_NEAR(base_.velocity().wz, 2.0, 1e-9);  // max_angular
}

TEST_F(SimulatedAgilexTest, WatchdogStopsBaseWhenCommandsCease) {
  Enable();
  Drive(0.5, 0.2, 0.0, 1.0);
  ASSERT_GT(base_.velocity().vx, 0.4);
  const double last_command = now_ - 2 * kDt;  // Drive sent its last command two steps ago
  double stopped_at = -1.0;
  for (int i = 0; i < 100 && stopped_at < 0.0; ++i) {
    ASSERT_TRUE(base_.Step(now_, kDt).ok());
    if (base_.communication_lost()) stopped_at = now_;
    now_ += kDt;
  }
  ASSERT_GE(stopped_at, 0.0);
  EXPECT_LE(stopped_at - last_command, 0.5 + kDt + 1e-9);
  EXPECT_GT(stopped_at - last_command, 0.5 - 1e-9);  // not before the timeout
  EXPECT_DOUBLE_EQ(base_.velocity().vx, 0.0);
  EXPECT_DOUBLE_EQ(base_.velocity().wz, 0.0);
  Idle(0.05);
  const agilex::Feedback fb = ReadFeedback();
  EXPECT_TRUE(fb.status.error_bits & agilex::kErrHighLevelComm);
  EXPECT_DOUBLE_EQ(fb.motion.linear, 0.0);
  // Commands resume -> protection clears.
  Drive(0.3, 0.0, 0.0, 0.5);
  EXPECT_FALSE(base_.communication_lost());
  EXPECT_NEAR(base_.velocity().vx, 0.3, 1e-9);
}

TEST_F(SimulatedAgilexTest, PowerCycleRequiresReEnable) {
  Enable();
  Drive(0.5, 0.0, 0.0, 0.5);
  base_.PowerCycle();
  EXPECT_EQ(base_.control_mode(), agilex::ControlMode::kStandby);
  const double x = base_.pose().x;
  Drive(0.5, 0.0, 0.0, 0.5);
  EXPECT_DOUBLE_EQ(base_.pose().x, x);
  EXPECT_DOUBLE_EQ(base_.velocity().vx, 0.0);
  Enable();
  Drive(0.5, 0.0, 0.0, 0.5);
  EXPECT_GT(base_.pose().x, x + 0.1);
}

TEST_F(SimulatedAgilexTest, RcOverrideAndEstop) {
  Enable();
  base_.SetRcOverride(true);
  Drive(0.5, 0.0, 0.0, 0.5);
  EXPECT_DOUBLE_EQ(base_.velocity().vx, 0.0);
  EXPECT_TRUE(agilex::RcOverride(ReadFeedback().status));
  base_.SetRcOverride(false);
  Drive(0.5, 0.0, 0.0, 0.5);
  EXPECT_NEAR(base_.velocity().vx, 0.5, 1e-9);
  base_.SetEstop(true);
  Drive(0.5, 0.0, 0.0, 0.05);
  EXPECT_DOUBLE_EQ(base_.velocity().vx, 0.0);
  EXPECT_EQ(ReadFeedback().status.vehicle_state, agilex::VehicleState::kEstop);
}

TEST_F(SimulatedAgilexTest, FeedbackMatchesTrueStateAt50Hz) {
  Enable();
  ReadFeedback();
  Drive(0.4, 0.3, 0.1, 1.0);
  const agilex::Feedback fb = ReadFeedback();
  int status_frames = 0;
  uint8_t prev = 0;
  for (const CanFrame& f : last_frames_) {
    if (f.id != agilex::kSystemStatusId) continue;
    if (status_frames > 0) {
      EXPECT_EQ(f.data[7], static_cast<uint8_t>(prev + 1));
    }
    prev = f.data[7];
    ++status_frames;
  }
  EXPECT_EQ(status_frames, 50);  // 1 s of 20 ms feedback
  ASSERT_TRUE(fb.has_status && fb.has_motion && fb.has_odometry);
  EXPECT_NEAR(fb.motion.linear, base_.velocity().vx, 1e-3);
  EXPECT_NEAR(fb.motion.angular, base_.velocity().wz, 1e-3);
  EXPECT_NEAR(fb.motion.lateral, base_.velocity().vy, 1e-3);
  EXPECT_NEAR(fb.status.battery_voltage, 26.4, 0.05);
  EXPECT_EQ(fb.status.error_bits, 0);
  // The odometry frame is sent at the last feedback instant, at most one period stale.
  const double track = SimulatedAgilexOptions{}.track_width;
  const double period = SimulatedAgilexOptions{}.feedback_period;
  EXPECT_NEAR(fb.odometry.left, base_.wheel_odometry().left, 0.5 * period + 1e-3);
  EXPECT_NEAR(fb.odometry.right, base_.wheel_odometry().right, 0.5 * period + 1e-3);
  // Reconstructing the heading from the wheel distances matches the true yaw.
  EXPECT_NEAR((fb.odometry.right - fb.odometry.left) / track, base_.pose().yaw, 0.02);
}

TEST_F(SimulatedAgilexTest, MalformedCommandIsRejectedAndDoesNotMove) {
  Enable();
  CanFrame bad;
  ASSERT_TRUE(agilex::EncodeMotion(0.5, 0.0, 0.0, 0.0, &bad).ok());
  bad.dlc = 6;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(host_.Send(bad).ok());
    Status s = base_.Step(now_, kDt);
    now_ += kDt;
    EXPECT_EQ(s.code(), StatusCode::kSizeMismatch);
    EXPECT_NE(s.message().find("0x111"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("DLC 8"), std::string::npos) << s.message();
  }
  EXPECT_EQ(base_.rejected_frames(), 20u);
  EXPECT_DOUBLE_EQ(base_.commanded().linear, 0.0);
  EXPECT_DOUBLE_EQ(base_.pose().x, 0.0);
}

TEST_F(SimulatedAgilexTest, BadStepArguments) {
  EXPECT_EQ(base_.Step(0.0, -1.0).code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(base_.Step(1.0, kDt).ok());
  EXPECT_EQ(base_.Step(0.5, kDt).code(), StatusCode::kTimeBackwards);
  SimulatedAgilexBase orphan(nullptr);
  EXPECT_EQ(orphan.Step(0.0, kDt).code(), StatusCode::kNullArgument);
}

// The same handshake over the production in-process bus, as samples will use it.
TEST(SimulatedAgilexLoopback, DrivesOverLoopbackBus) {
  LoopbackBus bus;
  std::unique_ptr<FrameTransport> host = bus.Connect();
  std::unique_ptr<FrameTransport> chassis = bus.Connect();
  SimulatedAgilexBase base(chassis.get());
  ASSERT_TRUE(host->Send(agilex::EncodeControlMode(true)).ok());
  double now = 0.0;
  for (int i = 0; i < 100; ++i, now += 0.01) {
    CanFrame cmd;
    ASSERT_TRUE(agilex::EncodeMotion(0.4, 0.0, 0.0, 0.0, &cmd).ok());
    if (i % 2 == 0) {
      ASSERT_TRUE(host->Send(cmd).ok());
    }
    ASSERT_TRUE(base.Step(now, 0.01).ok()) << base.last_error();
  }
  std::vector<CanFrame> frames;
  ASSERT_TRUE(host->Receive(&frames, 1024).ok());
  agilex::Feedback fb;
  agilex::ProtocolDetector detector;
  for (const CanFrame& f : frames) {
    detector.Observe(f);
    ASSERT_TRUE(agilex::Decode(f, &fb).ok());
  }
  EXPECT_TRUE(detector.Check().ok());
  EXPECT_EQ(fb.status.control_mode, agilex::ControlMode::kCan);
  EXPECT_NEAR(fb.motion.linear, 0.4, 1e-3);
  EXPECT_GT(base.pose().x, 0.3);
}

}  // namespace
}  // namespace intentnav::can
