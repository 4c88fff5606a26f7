// BaseController over the real AgileX driver and the simulated base on the loopback bus:
// limits, the command / feedback / pose watchdogs (deadlines measured on the sim clock),
// e-stop latching, driver faults, and waypoint mode through the SDK's follower.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "intentnav/can/agilex_base_driver.h"
#include "intentnav/can/base_controller.h"
#include "intentnav/can/loopback_transport.h"
#include "intentnav/sim/can/simulated_agilex_base.h"
#include "support/navigator_rig.h"

namespace intentnav::can {
namespace {

class BaseControllerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    host_ = bus_.Connect();
    base_end_ = bus_.Connect();
    SimulatedAgilexOptions so;
    so.max_linear_accel = 100.0;  // the base follows commands at once: limits are ours
    so.max_angular_accel = 100.0;
    base_ = std::make_unique<SimulatedAgilexBase>(base_end_.get(), so);
    driver_ = std::make_unique<AgilexBaseDriver>(host_.get());
    options_.limits.max_vx = 0.5;
    options_.limits.max_wz = 1.0;
    options_.limits.max_ax = 1.0;
    options_.limits.max_aw = 2.0;
    ASSERT_TRUE(BaseController::Create(driver_.get(), options_, &ctl_).ok());
    ASSERT_TRUE(driver_->Enable(now_).ok());
    Run(0.1);
    ASSERT_EQ(driver_->status().state, DriverState::kReady);
  }
  // 10 ms steps: the base, then the controller; `command` (when set) is refreshed each step.
  void Run(double seconds, const BodyTwist* command = nullptr, bool step_base = true) {
    const int steps = static_cast<int>(std::lround(seconds / 0.01));
    for (int i = 0; i < steps; ++i) {
      now_ += 0.01;
      if (step_base) ASSERT_TRUE(base_->Step(now_, 0.01).ok());
      if (command != nullptr) ASSERT_TRUE(ctl_->SetVelocity(*command, now_).ok());
      (void)ctl_->Tick(now_);
    }
  }

  LoopbackBus bus_;
  std::unique_ptr<FrameTransport> host_, base_end_;
  std::unique_ptr<SimulatedAgilexBase> base_;
  std::unique_ptr<AgilexBaseDriver> driver_;
  BaseControllerOptions options_;
  std::unique_ptr<BaseController> ctl_;
  double now_ = 0.0;
};

TEST_F(BaseControllerTest, IdleUntilTheFirstCommandThenDrivesWithinLimits) {
  EXPECT_EQ(ctl_->status().stop, SafetyStop::kIdle);
  const BodyTwist fast{2.0, 0.0, -3.0};
  Run(0.1, &fast);
  // Acceleration limit: after 0.1 s at 1 m/s^2 the command is at most 0.1 m/s (+1 period).
  EXPECT_LE(ctl_->status().commanded.vx, 0.1 + 0.02 + 1e-9);
  EXPECT_GT(ctl_->status().commanded.vx, 0.05);
  Run(1.0, &fast);
  EXPECT_EQ(ctl_->status().stop, SafetyStop::kNone);
  EXPECT_NEAR(ctl_->status().commanded.vx, 0.5, 1e-9);   // clamped to max_vx
  EXPECT_NEAR(ctl_->status().commanded.wz, -1.0, 1e-9);  // clamped to max_wz
  EXPECT_NEAR(base_->commanded().linear, 0.5, 1e-3);
  EXPECT_NEAR(base_->commanded().angular, -1.0, 1e-3);
  EXPECT_NEAR(ctl_->status().requested.vx, 2.0, 1e-12);
}

TEST_F(BaseControllerTest, CommandsGoOutAtTheProtocolRate) {
  const BodyTwist cmd{0.2, 0.0, 0.0};
  Run(0.1, &cmd);
  const uint64_t before = ctl_->status().commands_sent;
  Run(1.0, &cmd);
  // 10 ms ticks, 20 ms period (50 Hz) -> 50 commands per second.
  EXPECT_EQ(ctl_->status().commands_sent - before, 50u);
}

TEST_F(BaseControllerTest, CommandWatchdogStopsTheBaseBeforeItsOwnProtection) {
  const BodyTwist cmd{0.4, 0.0, 0.0};
  Run(1.0, &cmd);
  ASSERT_NEAR(base_->commanded().linear, 0.4, 1e-3);
  const double last_command = now_;
  double stopped_at = -1.0;
  for (int i = 0; i < 100 && stopped_at < 0.0; ++i) {
    Run(0.01);
    if (base_->commanded().linear == 0.0) stopped_at = now_;
  }
  ASSERT_GT(stopped_at, 0.0);
  const double latency = stopped_at - last_command;
  RecordProperty("watchdog_stop_latency_s", std::to_string(latency));
  // Deadline 0.3 s + one command period + one bus step; the base's own 0.5 s protection
  // must not have been needed.
  EXPECT_GT(latency, 0.3 - 1e-9);
  EXPECT_LE(latency, 0.3 + 0.02 + 0.01 + 1e-9);
  EXPECT_FALSE(base_->communication_lost());
  EXPECT_EQ(ctl_->status().stop, SafetyStop::kCommandStale);
  EXPECT_EQ(ctl_->status().watchdog_trips, 1u);
  EXPECT_NEAR(ctl_->status().last_trip_time, last_command + 0.31, 0.011);
  // Zero commands keep flowing, so the base never enters communication protection.
  Run(1.0);
  EXPECT_FALSE(base_->communication_lost());
  // A fresh command resumes motion.
  Run(0.5, &cmd);
  EXPECT_EQ(ctl_->status().stop, SafetyStop::kNone);
  EXPECT_GT(base_->commanded().linear, 0.3);
}

TEST_F(BaseControllerTest, FeedbackWatchdogStopsWhenTheBaseGoesSilent) {
  const BodyTwist cmd{0.3, 0.0, 0.0};
  Run(0.5, &cmd);
  const double last_feedback = ctl_->status().driver.feedback.stamp;
  Run(0.4, &cmd, /*step_base=*/false);  // the base sends nothing any more
  EXPECT_EQ(ctl_->status().stop, SafetyStop::kFeedbackStale);
  EXPECT_LE(ctl_->status().last_trip_time - last_feedback, 0.3 + 0.01 + 1e-9);
  EXPECT_EQ(ctl_->status().commanded.vx, 0.0);
}

TEST_F(BaseControllerTest, EstopLatchesZeroUntilReleased) {
  const BodyTwist cmd{0.3, 0.0, 0.5};
  Run(0.5, &cmd);
  ASSERT_TRUE(ctl_->Estop(true, now_).ok());
  EXPECT_EQ(ctl_->status().stop, SafetyStop::kEstop);
  Run(0.01);  // the stop frame went out at once; the base applies it on its next step
  EXPECT_EQ(base_->commanded().linear, 0.0);
  EXPECT_EQ(base_->commanded().angular, 0.0);
  Run(0.5, &cmd);  // fresh commands do not release it
  EXPECT_EQ(base_->commanded().linear, 0.0);
  ASSERT_TRUE(ctl_->Estop(false, now_).ok());
  Run(0.5, &cmd);
  EXPECT_EQ(ctl_->status().stop, SafetyStop::kNone);
  EXPECT_GT(base_->commanded().linear, 0.2);
}

TEST_F(BaseControllerTest, DriverFaultStopsAndIsReported) {
  const BodyTwist cmd{0.3, 0.0, 0.0};
  Run(0.5, &cmd);
  base_->SetRcOverride(true);
  Run(0.1, &cmd);
  EXPECT_EQ(ctl_->status().stop, SafetyStop::kDriverNotReady);
  EXPECT_EQ(ctl_->status().driver.state, DriverState::kOverridden);
  EXPECT_EQ(ctl_->status().commanded.vx, 0.0);
  base_->SetRcOverride(false);
  Run(0.1, &cmd);
  EXPECT_EQ(ctl_->status().stop, SafetyStop::kDriverNotReady);  // latched
  ASSERT_TRUE(driver_->ClearFault(now_).ok());
  Run(0.1, &cmd);
  EXPECT_EQ(ctl_->status().stop, SafetyStop::kNone);
}

TEST_F(BaseControllerTest, BadInputIsRejectedAndChangesNothing) {
  const BodyTwist cmd{0.3, 0.0, 0.0};
  Run(0.2, &cmd);
  const BaseControllerStatus before = ctl_->status();
  EXPECT_EQ(ctl_->SetVelocity({NAN, 0, 0}, now_).code(), StatusCode::kNonFinite);
  EXPECT_EQ(ctl_->SetVelocity(cmd, now_ - 1.0).code(), StatusCode::kTimeBackwards);
  EXPECT_EQ(ctl_->Tick(now_ - 1.0).code(), StatusCode::kTimeBackwards);
  EXPECT_EQ(ctl_->Tick(INFINITY).code(), StatusCode::kNonFinite);
  EXPECT_EQ(ctl_->status().requested.vx, before.requested.vx);
  EXPECT_EQ(ctl_->status().commands_sent, before.commands_sent);
  EXPECT_EQ(ctl_->SetUpdate({}, now_).code(), StatusCode::kNotReady);
  EXPECT_EQ(ctl_->FollowNavigator(nullptr).code(), StatusCode::kNullArgument);

  BaseControllerOptions o;
  o.limits.max_vx = -1.0;
  Status s = BaseController::ValidateOptions(o);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("limits.max_vx"), std::string::npos);
  o = {};
  o.command_timeout = 0.0;
  EXPECT_NE(BaseController::ValidateOptions(o).message().find("command_timeout"),
            std::string::npos);
  std::unique_ptr<BaseController> none;
  EXPECT_EQ(BaseController::Create(nullptr, {}, &none).code(), StatusCode::kNullArgument);
}

TEST_F(BaseControllerTest, WaypointModeNeedsFreshPosesAndUpdates) {
  std::unique_ptr<runtime::Navigator> nav;
  ASSERT_TRUE(runtime::Navigator::Create({}, &nav).ok());
  ASSERT_TRUE(ctl_->FollowNavigator(nav.get()).ok());
  EXPECT_EQ(ctl_->SetVelocity({0.1, 0, 0}, now_).code(), StatusCode::kNotReady);
  Run(0.05);
  EXPECT_EQ(ctl_->status().stop, SafetyStop::kIdle);
  runtime::UpdateResult idle;  // no goal: the follower stops in place
  for (int i = 0; i < 20; ++i) {
    now_ += 0.01;
    ASSERT_TRUE(base_->Step(now_, 0.01).ok());
    ASSERT_TRUE(ctl_->SetUpdate(idle, now_).ok());
    ASSERT_TRUE(ctl_->SetPose({0.0, 0.0}, 0.0, now_).ok());
    (void)ctl_->Tick(now_);
  }
  EXPECT_EQ(ctl_->status().stop, SafetyStop::kNone);
  EXPECT_EQ(ctl_->status().commanded.vx, 0.0);
  // Poses stop (localisation lost) while updates continue: stop within pose_timeout.
  const double last_pose = now_;
  for (int i = 0; i < 40; ++i) {
    now_ += 0.01;
    ASSERT_TRUE(base_->Step(now_, 0.01).ok());
    ASSERT_TRUE(ctl_->SetUpdate(idle, now_).ok());
    (void)ctl_->Tick(now_);
  }
  EXPECT_EQ(ctl_->status().stop, SafetyStop::kPoseStale);
  EXPECT_LE(ctl_->status().last_trip_time - last_pose, 0.3 + 0.01 + 1e-9);
  EXPECT_EQ(ctl_->SetPose({NAN, 0.0}, 0.0, now_).code(), StatusCode::kNonFinite);
}

// A robot held in place (something the depth camera cannot see stops it; it can still turn)
// presses toward its frontier: the follower marks the stalls until no plan is left and gives
// the waypoint up, and the controller itself, not the integrator, asks the navigator for a
// new decision with that frontier blacklisted.
TEST_F(BaseControllerTest, WaypointModeHandsAGivenUpWaypointBackToTheNavigator) {
  intentnav::testing::Rig rig;
  rig.Sweep(0.0, 0.0);
  ASSERT_TRUE(ctl_->FollowNavigator(&rig.nav()).ok());
  runtime::UpdateResult r = rig.Step();
  ASSERT_TRUE(r.has_waypoint);
  const Eigen::Vector2d first = r.waypoint.position;
  double yaw = 0.0;
  int forward_ticks = 0, gave_up_at = -1, requested_at = -1;
  for (int tick = 0; tick < 50 * 150 && requested_at < 0; ++tick) {
    now_ += 0.02;
    ASSERT_TRUE(base_->Step(now_, 0.02).ok());
    if (tick % 25 == 0) {  // depth at 2 Hz is plenty for a robot that stays put
      rig.Observe(0.0, 0.0, yaw);
      r = rig.Step();
      runtime::DecisionRecord last;
      if (gave_up_at >= 0 && rig.nav().LastDecision(&last).ok() &&
          last.trigger == runtime::Trigger::kRequested)
        requested_at = tick;
    }
    if (tick % 10 == 0) ASSERT_TRUE(ctl_->SetUpdate(r, now_).ok());
    ASSERT_TRUE(ctl_->SetPose({0.0, 0.0}, yaw, now_).ok());
    (void)ctl_->Tick(now_);
    yaw += ctl_->status().commanded.wz * 0.02;
    forward_ticks += ctl_->status().commanded.vx > 0.05;
    if (gave_up_at < 0 && ctl_->follower()->wants_new_decision()) gave_up_at = tick;
  }
  EXPECT_GT(forward_ticks, 50);  // it did press forward, long enough to count stalls
  ASSERT_GE(gave_up_at, 0);
  ASSERT_GE(requested_at, gave_up_at);  // the navigator was asked, by the controller
  // The frontier went onto the blacklist; in this scene it is the only one, so the search
  // recovered (forgot the blacklist and the bump marks) to offer it again.
  runtime::SearchDiagnostics d;
  ASSERT_TRUE(rig.nav().Diagnose(&d).ok());
  EXPECT_EQ(d.recoveries, 1);
  EXPECT_EQ(d.bump_cells, 0);  // forgotten with the blacklist
}

}  // namespace
}  // namespace intentnav::can

namespace intentnav::can {
namespace {

// The deadline measured at 1 ms resolution across 20 phases of the 20 ms command period:
// from the last velocity command to the first zero command on the wire, and to the simulated
// base's wheels stopping (its 20 ms slew at 100 m/s^2 is immediate here).
TEST(BaseControllerDeadline, CommandWatchdogAcrossPhases) {
  double worst_wire = 0.0, best_wire = 1.0;
  for (int phase = 0; phase < 20; ++phase) {
    LoopbackBus bus;
    auto host = bus.Connect();
    auto robot = bus.Connect();
    auto sniffer = bus.Connect();
    SimulatedAgilexOptions so;
    so.max_linear_accel = 100.0;
    SimulatedAgilexBase base(robot.get(), so);
    AgilexBaseDriver driver(host.get());
    std::unique_ptr<BaseController> ctl;
    ASSERT_TRUE(BaseController::Create(&driver, {}, &ctl).ok());
    double now = 0.0;
    ASSERT_TRUE(driver.Enable(now).ok());
    const double stop_commands = 1.0 + phase * 0.001;
    double last_command = 0.0, zero_on_wire = -1.0;
    std::vector<CanFrame> seen;
    for (int ms = 1; ms <= 2000 && zero_on_wire < 0.0; ++ms) {
      now = ms * 0.001;
      ASSERT_TRUE(base.Step(now, 0.001).ok());
      if (now <= stop_commands + 1e-9) {
        ASSERT_TRUE(ctl->SetVelocity({0.3, 0.0, 0.0}, now).ok());
        last_command = now;
      }
      (void)ctl->Tick(now);
      seen.clear();
      ASSERT_TRUE(sniffer->Receive(&seen).ok());
      for (const CanFrame& f : seen) {
        const bool zero = f.id == agilex::kMotionCommandId && f.data[0] == 0 && f.data[1] == 0;
        if (zero && now > stop_commands) zero_on_wire = now;
      }
    }
    ASSERT_GT(zero_on_wire, 0.0) << phase;
    const double latency = zero_on_wire - last_command;
    worst_wire = std::max(worst_wire, latency);
    best_wire = std::min(best_wire, latency);
    EXPECT_GT(latency, 0.3 - 1e-9) << phase;
    EXPECT_LE(latency, 0.3 + 0.02 + 0.001 + 1e-9) << phase;  // deadline + one period + tick
    EXPECT_FALSE(base.communication_lost()) << phase;        // the base's 0.5 s never needed
  }
  std::printf("command watchdog: zero velocity on the wire %.3f-%.3f s after the last command\n",
              best_wire, worst_wire);
  RecordProperty("watchdog_latency_min_s", std::to_string(best_wire));
  RecordProperty("watchdog_latency_max_s", std::to_string(worst_wire));
}

}  // namespace
}  // namespace intentnav::can
