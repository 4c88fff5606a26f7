// Faults, e-stops and RC overrides the base reports latch until clear_fault (and, after an
// e-stop, a new command): the base written from the AgileX manual sets and clears each
// condition by itself, and the 0x111 frames it receives must stay zero until the host acts.
#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "intentnav/can/agilex_base_driver.h"
#include "intentnav/can/base_controller.h"
#include "intentnav/can/loopback_transport.h"
#include "manual_agilex_base.h"

namespace intentnav::can {
namespace {

class FaultLatching : public ::testing::Test {
 protected:
  void SetUp() override {
    host_ = bus_.Connect();
    robot_ = bus_.Connect();
    base_ = std::make_unique<test::ManualAgilexBase>(robot_.get());
    driver_ = std::make_unique<AgilexBaseDriver>(host_.get());
    ASSERT_TRUE(BaseController::Create(driver_.get(), {}, &ctl_).ok());
    ASSERT_TRUE(driver_->Enable(now_).ok());
    Run(0.5);
    ASSERT_EQ(ctl_->status().stop, SafetyStop::kNone);
  }
  // 10 ms ticks with a fresh command each (as a teleop or planner loop gives them).
  void Run(double seconds, bool command = true) {
    const double until = now_ + seconds;
    while (now_ < until - 1e-9) {
      now_ += 0.01;
      base_->Step(now_);
      if (command) (void)ctl_->SetVelocity({0.3, 0.0, 0.0}, now_);
      (void)ctl_->Tick(now_);
    }
  }
  // Non-zero 0x111 frames the base received since `from`.
  int MovingSince(double from) const {
    int n = 0;
    for (const auto& c : base_->commands) n += c.t >= from && c.linear_mm_s != 0 ? 1 : 0;
    return n;
  }
  void ExpectLatchedUntilClear(const std::function<void(bool)>& set, DriverState latched) {
    set(true);
    Run(0.2);
    EXPECT_EQ(driver_->status().state, latched);
    const double stopped = now_;
    set(false);  // the base clears it by itself
    Run(1.0);
    EXPECT_EQ(MovingSince(stopped), 0) << "resumed without clear_fault";
    EXPECT_EQ(driver_->status().state, latched);
    EXPECT_NE(driver_->status().fault.find("latched until clear_fault"), std::string::npos);
    ASSERT_TRUE(driver_->ClearFault(now_).ok());
    const double cleared = now_;
    Run(0.2);
    EXPECT_EQ(driver_->status().state, DriverState::kReady);
    EXPECT_GT(MovingSince(cleared), 0);
  }

  LoopbackBus bus_;
  std::unique_ptr<FrameTransport> host_, robot_;
  std::unique_ptr<test::ManualAgilexBase> base_;
  std::unique_ptr<AgilexBaseDriver> driver_;
  std::unique_ptr<BaseController> ctl_;
  double now_ = 0.0;
};

TEST_F(FaultLatching, BaseFaultHoldsUntilClearFault) {
  ExpectLatchedUntilClear(
      [&](bool on) {
        base_->vehicle_state = on ? 2 : 0;
        base_->error_bits = on ? 0x0100 : 0;
      },
      DriverState::kFault);
}

TEST_F(FaultLatching, BaseEstopHoldsUntilClearFault) {
  ExpectLatchedUntilClear([&](bool on) { base_->vehicle_state = on ? 1 : 0; }, DriverState::kEstop);
}

TEST_F(FaultLatching, RcOverrideHoldsUntilClearFault) {
  ExpectLatchedUntilClear([&](bool on) { base_->rc = on; }, DriverState::kOverridden);
}

TEST_F(FaultLatching, AfterABaseEstopOnlyANewCommandMoves) {
  base_->vehicle_state = 1;
  Run(0.2);
  base_->vehicle_state = 0;
  Run(0.2);
  ASSERT_TRUE(driver_->ClearFault(now_).ok());
  const double cleared = now_;
  Run(0.2, /*command=*/false);  // cleared, but the last command came before the e-stop
  EXPECT_EQ(MovingSince(cleared), 0);
  EXPECT_EQ(ctl_->status().stop, SafetyStop::kIdle);
  Run(0.2);
  EXPECT_GT(MovingSince(cleared), 0);
}

TEST_F(FaultLatching, HostEstopReleaseNeedsANewCommand) {
  ASSERT_TRUE(ctl_->Estop(true, now_).ok());
  Run(0.2);
  ASSERT_TRUE(ctl_->Estop(false, now_).ok());
  const double released = now_;
  Run(0.2, /*command=*/false);
  EXPECT_EQ(MovingSince(released), 0);
  Run(0.2);
  EXPECT_GT(MovingSince(released), 0);
}

TEST_F(FaultLatching, LatchingCanBeTurnedOffForABaseThatDocumentsIt) {
  AgilexDriverOptions o;
  o.latch_faults = false;
  driver_ = std::make_unique<AgilexBaseDriver>(host_.get(), o);
  ASSERT_TRUE(BaseController::Create(driver_.get(), {}, &ctl_).ok());
  ASSERT_TRUE(driver_->Enable(now_).ok());
  Run(0.3);
  base_->vehicle_state = 2;
  Run(0.2);
  EXPECT_EQ(driver_->status().state, DriverState::kFault);
  base_->vehicle_state = 0;
  Run(0.2);
  EXPECT_EQ(driver_->status().state, DriverState::kReady);
}

}  // namespace
}  // namespace intentnav::can
