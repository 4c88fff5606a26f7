// Cia402MecanumDriver against two SimulatedCia402Drive nodes (front = node 1, rear = node 2)
// on a LoopbackBus in lock-step sim time, plus one run over slcan on a pseudo-terminal.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iterator>
#include <memory>
#include <thread>
#include <vector>

#include "intentnav/can/canopen_protocol.h"
#include "intentnav/can/cia402_mecanum_driver.h"
#include "intentnav/can/loopback_transport.h"
#include "intentnav/can/slcan_transport.h"
#include "intentnav/sim/can/simulated_cia402_drive.h"

namespace intentnav::can {
namespace {

using canopen::Cia402State;
using canopen::NmtState;

constexpr double kDt = 0.01;
constexpr double kRpmPerRadS = 60.0 / (2.0 * M_PI);

SimulatedCia402Options DriveOptions(uint8_t node) {
  SimulatedCia402Options o;
  o.node_id = node;
  return o;
}

// The reference formula, written out independently of MecanumKinematics.
std::array<double, 4> ReferenceWheelRpm(const BodyTwist& t, const MecanumParams& p) {
  const double k = p.lx + p.ly, r = p.wheel_radius;
  const double w[4] = {(t.vx - t.vy - k * t.wz) / r, (t.vx + t.vy + k * t.wz) / r,
                       (t.vx + t.vy - k * t.wz) / r, (t.vx - t.vy + k * t.wz) / r};
  std::array<double, 4> rpm{};
  for (int i = 0; i < 4; ++i) rpm[i] = p.signs[i] * w[i] * kRpmPerRadS;
  return rpm;
}

class Cia402MecanumTest : public ::testing::Test {
 protected:
  void SetUp() override { Build(Cia402MecanumOptions{}); }

  void Build(const Cia402MecanumOptions& opt,
             const SimulatedCia402Options& front_opt = DriveOptions(1),
             const SimulatedCia402Options& rear_opt = DriveOptions(2)) {
    driver_.reset();
    front_.reset();
    rear_.reset();
    host_ = bus_.Connect();
    front_t_ = bus_.Connect();
    rear_t_ = bus_.Connect();
    sniffer_ = bus_.Connect();
    opt_ = opt;
    driver_ = std::make_unique<Cia402MecanumDriver>(host_.get(), opt_);
    front_ = std::make_unique<SimulatedCia402Drive>(front_t_.get(), front_opt);
    rear_ = std::make_unique<SimulatedCia402Drive>(rear_t_.get(), rear_opt);
  }

  // One lock-step tick: host first, then both drives. Records the host's Poll errors.
  void Tick(bool step_rear = true) {
    Status s = driver_->Poll(now_);
    if (!s.ok()) poll_errors_.push_back(s);
    ASSERT_TRUE(front_->Step(now_, kDt).ok()) << front_->last_error();
    if (step_rear) {
      ASSERT_TRUE(rear_->Step(now_, kDt).ok()) << rear_->last_error();
    }
    std::vector<CanFrame> seen;
    ASSERT_TRUE(sniffer_->Receive(&seen).ok());
    wire_.insert(wire_.end(), seen.begin(), seen.end());
    now_ += kDt;
  }
  // Ticks until pred() or `limit` sim seconds; returns whether pred() held.
  bool RunUntil(const std::function<bool()>& pred, double limit, bool step_rear = true) {
    const double end = now_ + limit;
    while (now_ < end) {
      if (pred()) return true;
      Tick(step_rear);
      if (::testing::Test::HasFatalFailure()) return false;
    }
    return pred();
  }
  DriverState state() const { return driver_->status().state; }
  void EnableAndWait() {
    Tick();  // drives power on (boot-up messages)
    ASSERT_TRUE(driver_->Enable(now_).ok());
    ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kReady; }, 2.0))
        << DriverStateName(state()) << " " << driver_->status().fault << " "
        << driver_->last_error();
  }
  // Commands `t` every 20 ms for `duration`.
  void Drive(const BodyTwist& t, double duration) {
    const int n = static_cast<int>(std::lround(duration / kDt));
    for (int i = 0; i < n; ++i) {
      if (i % 2 == 0) {
        ASSERT_TRUE(driver_->SendVelocity(t, now_).ok());
      }
      Tick();
    }
  }
  std::vector<CanFrame> WireWithId(uint32_t id) const {
    std::vector<CanFrame> out;
    for (const CanFrame& f : wire_) {
      if (f.id == id) out.push_back(f);
    }
    return out;
  }

  LoopbackBus bus_;
  std::unique_ptr<FrameTransport> host_, front_t_, rear_t_, sniffer_;
  Cia402MecanumOptions opt_;
  std::unique_ptr<Cia402MecanumDriver> driver_;
  std::unique_ptr<SimulatedCia402Drive> front_, rear_;
  std::vector<CanFrame> wire_;  // every frame anyone sent
  std::vector<Status> poll_errors_;
  double now_ = 0.0;
};

TEST_F(Cia402MecanumTest, EnableReachesReadyWithBothDrivesOperationEnabled) {
  EXPECT_EQ(state(), DriverState::kDisconnected);
  EXPECT_EQ(driver_->SendVelocity(BodyTwist{0.1, 0, 0}, now_).code(), StatusCode::kNotReady);
  Tick();
  ASSERT_TRUE(driver_->Enable(now_).ok());
  EXPECT_EQ(state(), DriverState::kEnabling);
  const double start = now_;
  ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kReady; }, 2.0))
      << driver_->last_error();
  EXPECT_LT(now_ - start, 0.6);  // ~40 SDO round trips per drive at one per 10 ms tick
  EXPECT_TRUE(poll_errors_.empty()) << poll_errors_.front().message();
  for (SimulatedCia402Drive* d : {front_.get(), rear_.get()}) {
    EXPECT_EQ(d->cia402_state(), Cia402State::kOperationEnabled);
    EXPECT_EQ(d->nmt_state(), NmtState::kOperational);
    EXPECT_EQ(d->mode(), canopen::kModeProfileVelocity);
    EXPECT_EQ(d->accel_ms(0), 200u);
    EXPECT_EQ(d->accel_ms(1), 200u);
    EXPECT_EQ(d->decel_ms(0), 200u);
    EXPECT_EQ(d->decel_ms(1), 200u);
    EXPECT_EQ(d->heartbeat_ms(), 100);
    EXPECT_EQ(d->comm_loss_ms(), 0);  // 0 = not written
    EXPECT_EQ(d->object(canopen::kTpdo1Communication, 5), 20u);
    EXPECT_EQ(d->sdo_aborts(), 0u);
  }
  EXPECT_EQ(driver_->enables_completed(), 1u);
  // The drives' heartbeats and TPDOs keep it ready.
  ASSERT_FALSE(RunUntil([&] { return state() != DriverState::kReady; }, 2.0));
  EXPECT_TRUE(driver_->status().feedback.valid);
}

TEST_F(Cia402MecanumTest, EnableSequenceOnTheWireIsInOrder) {
  EnableAndWait();
  // Index of the first frame matching pred at or after `from`, or -1.
  auto find = [&](std::size_t from, const CanFrame& want) -> long {
    for (std::size_t i = from; i < wire_.size(); ++i) {
      if (wire_[i] == want) return static_cast<long>(i);
    }
    return -1;
  };
  auto F = [](uint32_t id, std::vector<uint8_t> b) {
    CanFrame f;
    f.id = id;
    f.dlc = static_cast<uint8_t>(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) f.data[i] = b[i];
    return f;
  };
  for (uint8_t n : {1, 2}) {
    const uint32_t req = 0x600 + n;
    const long preop = find(0, F(0x000, {0x80, n}));
    const long mode = find(0, F(req, {0x2F, 0x60, 0x60, 0x00, 0x03, 0, 0, 0}));
    const long accel = find(0, F(req, {0x23, 0x83, 0x60, 0x01, 200, 0, 0, 0}));
    const long hb = find(0, F(req, {0x2B, 0x17, 0x10, 0x00, 100, 0, 0, 0}));
    const long start = find(0, F(0x000, {0x01, n}));
    const long cw6 = find(0, F(req, {0x2B, 0x40, 0x60, 0x00, 0x06, 0, 0, 0}));
    const long sw1 = find(cw6, F(req, {0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0}));
    const long cw7 = find(0, F(req, {0x2B, 0x40, 0x60, 0x00, 0x07, 0, 0, 0}));
    const long sw2 = find(cw7, F(req, {0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0}));
    const long cwf = find(0, F(req, {0x2B, 0x40, 0x60, 0x00, 0x0F, 0, 0, 0}));
    const long sw3 = find(cwf, F(req, {0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0}));
    const long op_sw = find(sw3, F(0x580 + n, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x06, 0, 0}));
    SCOPED_TRACE("node " + std::to_string(n));
    ASSERT_GE(preop, 0);
    EXPECT_LT(preop, mode);
    EXPECT_LT(mode, accel);
    EXPECT_LT(accel, hb);
    EXPECT_LT(hb, start);
    EXPECT_LT(start, cw6);
    EXPECT_LT(cw6, sw1);
    EXPECT_LT(sw1, cw7);
    EXPECT_LT(cw7, sw2);
    EXPECT_LT(sw2, cwf);
    EXPECT_LT(cwf, sw3);
    EXPECT_GT(op_sw, sw3);  // the drive answered OperationEnabled | voltage | remote | reached
  }
}

TEST_F(Cia402MecanumTest, TwistReachesTheWheelsWithTheReferenceRpmSignsAndByteOrder) {
  Cia402MecanumOptions o;
  o.kinematics.lx = 0.2;
  o.kinematics.ly = 0.15;
  o.kinematics.wheel_radius = 0.05;
  o.kinematics.signs = {1, -1, 1, -1};  // right-side motors mirror-mounted
  Build(o);
  EnableAndWait();
  const BodyTwist t{0.3, 0.1, 0.5};
  wire_.clear();
  Drive(t, 0.6);  // past the 200 ms ramp
  const auto want = ReferenceWheelRpm(t, o.kinematics);
  // FL = front sub 1, FR = front sub 2, RL = rear sub 1, RR = rear sub 2 (defaults).
  EXPECT_EQ(front_->target_rpm(0), std::lround(want[0]));
  EXPECT_EQ(front_->target_rpm(1), std::lround(want[1]));
  EXPECT_EQ(rear_->target_rpm(0), std::lround(want[2]));
  EXPECT_EQ(rear_->target_rpm(1), std::lround(want[3]));
  EXPECT_LT(front_->target_rpm(1), 0);  // mirrored FR spins "backwards" to roll forward
  EXPECT_NEAR(front_->actual_rpm(0), want[0], 1.0);
  EXPECT_NEAR(rear_->actual_rpm(1), want[3], 1.0);
  // RPDO1 bytes: int32 little-endian, sub 1 then sub 2.
  const auto rpdo = WireWithId(0x201);
  ASSERT_FALSE(rpdo.empty());
  const CanFrame& f = rpdo.back();
  ASSERT_EQ(f.dlc, 8);
  const auto le = [&](int at) {
    return static_cast<int32_t>(f.data[at] | (f.data[at + 1] << 8) | (f.data[at + 2] << 16) |
                                (static_cast<uint32_t>(f.data[at + 3]) << 24));
  };
  EXPECT_EQ(le(0), std::lround(want[0]));
  EXPECT_EQ(le(4), std::lround(want[1]));
  EXPECT_EQ(driver_->last_command_rpm()[3], std::lround(want[3]));
}

TEST_F(Cia402MecanumTest, ChannelMappingIsConfigurable) {
  Cia402MecanumOptions o;
  o.front_left_channel = 2;
  o.front_right_channel = 1;
  Build(o);
  EnableAndWait();
  const BodyTwist t{0.0, 0.0, 1.0};  // pure rotation: left and right wheels differ in sign
  Drive(t, 0.1);
  const auto want = ReferenceWheelRpm(t, o.kinematics);
  EXPECT_EQ(front_->target_rpm(1), std::lround(want[0]));  // FL on sub 2
  EXPECT_EQ(front_->target_rpm(0), std::lround(want[1]));  // FR on sub 1
  EXPECT_EQ(rear_->target_rpm(0), std::lround(want[2]));

  o.front_right_channel = 2;  // both front wheels on sub 2
  Cia402MecanumDriver bad(host_.get(), o);
  Status st = bad.Enable(now_);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("FL and FR"), std::string::npos) << st.message();
  EXPECT_EQ(bad.status().state, DriverState::kDisconnected);
}

TEST_F(Cia402MecanumTest, WheelBeyondMaxRpmIsRejectedAndNothingSent) {
  EnableAndWait();
  Drive(BodyTwist{0.2, 0, 0}, 0.1);
  const int32_t before = front_->target_rpm(0);
  wire_.clear();
  // FL = (vx - vy)/r = 5.5/0.05 rad/s = 1050 rpm: past max_rpm, the first wheel checked.
  Status st = driver_->SendVelocity(BodyTwist{3.0, -2.5, 0.0}, now_);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("max_rpm 1000"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("wheel FL"), std::string::npos) << st.message();
  Tick();
  EXPECT_TRUE(WireWithId(0x201).empty());
  EXPECT_TRUE(WireWithId(0x202).empty());
  EXPECT_EQ(front_->target_rpm(0), before);
  EXPECT_EQ(driver_->SendVelocity(BodyTwist{NAN, 0, 0}, now_).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(state(), DriverState::kReady);
}

TEST_F(Cia402MecanumTest, FeedbackGivesMeasuredTwistAndOdometryThatAgreeWithTruth) {
  Cia402MecanumOptions o;
  o.kinematics.signs = {1, -1, 1, -1};
  Build(o);
  EnableAndWait();
  // Truth: integrate the simulated wheels' own speeds every tick.
  MecanumKinematics kin(o.kinematics);
  WheelOdometry truth;
  const Pose2 start = driver_->status().feedback.odometry;
  const BodyTwist t{0.2, 0.1, 0.3};
  const int n = static_cast<int>(std::lround(3.0 / kDt));
  for (int i = 0; i < n; ++i) {
    if (i % 2 == 0) {
      ASSERT_TRUE(driver_->SendVelocity(t, now_).ok());
    }
    Tick();
    const std::array<double, 4> w{front_->wheel_velocity(0), front_->wheel_velocity(1),
                                  rear_->wheel_velocity(0), rear_->wheel_velocity(1)};
    BodyTwist tw;
    ASSERT_TRUE(kin.Forward(w, &tw).ok());
    ASSERT_TRUE(truth.IntegrateTwist(tw, kDt).ok());
  }
  const DriverStatus s = driver_->status();
  ASSERT_TRUE(s.feedback.valid);
  EXPECT_GT(s.feedback.frames, 100u);
  // rpm rounding (~0.5 rpm of ~38 rpm) and 0.1 rpm feedback units bound the error.
  EXPECT_NEAR(s.feedback.measured.vx, t.vx, 0.005);
  EXPECT_NEAR(s.feedback.measured.vy, t.vy, 0.005);
  EXPECT_NEAR(s.feedback.measured.wz, t.wz, 0.01);
  const Pose2& p = s.feedback.odometry;
  EXPECT_NEAR(p.x - start.x, truth.pose().x, 0.02);
  EXPECT_NEAR(p.y - start.y, truth.pose().y, 0.02);
  EXPECT_NEAR(p.yaw - start.yaw, truth.pose().yaw, 0.02);
  EXPECT_GT(truth.pose().x, 0.3);  // it really moved
  EXPECT_NEAR(driver_->wheel_feedback()[1], front_->wheel_velocity(1), 0.01);
}

TEST_F(Cia402MecanumTest, DriveFaultGivesKFaultWithCodeAndClearFaultRecovers) {
  EnableAndWait();
  Drive(BodyTwist{0.2, 0, 0}, 0.3);
  rear_->InjectFault(0x2310);  // over-current
  ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kFault; }, 0.1));
  ASSERT_TRUE(
      RunUntil([&] { return driver_->status().fault.find("0x603F") != std::string::npos; }, 0.2));
  DriverStatus s = driver_->status();
  EXPECT_EQ(s.fault_code, 0x2310u);
  EXPECT_NE(s.fault.find("node 2 EMCY 0x2310"), std::string::npos) << s.fault;
  EXPECT_EQ(front_->target_rpm(0), 0);  // the healthy drive was stopped too
  EXPECT_EQ(driver_->SendVelocity(BodyTwist{0.1, 0, 0}, now_).code(), StatusCode::kNotReady);
  EXPECT_EQ(rear_->cia402_state(), Cia402State::kFault);

  ASSERT_TRUE(driver_->ClearFault(now_).ok());
  EXPECT_EQ(state(), DriverState::kEnabling);
  ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kReady; }, 2.0))
      << driver_->last_error() << " " << driver_->status().fault;
  EXPECT_EQ(rear_->cia402_state(), Cia402State::kOperationEnabled);
  EXPECT_EQ(rear_->error_code(), 0);
  EXPECT_EQ(driver_->status().fault_code, 0u);
  EXPECT_TRUE(driver_->status().fault.empty());
  Drive(BodyTwist{0.2, 0, 0}, 0.1);
  EXPECT_GT(rear_->target_rpm(0), 0);
}

TEST_F(Cia402MecanumTest, FaultOnlyVisibleInTheStatuswordIsFoundByPolling) {
  EnableAndWait();
  // The EMCY is lost on the way (dropped from the host's queue): the periodic 0x6041 read
  // must still find the fault and fetch 0x603F.
  rear_->InjectFault(0x7500);
  std::vector<CanFrame> drop;
  ASSERT_TRUE(host_->Receive(&drop).ok());  // the EMCY is lost
  ASSERT_TRUE(
      RunUntil([&] { return state() == DriverState::kFault; }, opt_.status_poll_period + 0.1));
  ASSERT_TRUE(RunUntil([&] { return driver_->status().fault_code != 0; }, 0.2));
  EXPECT_EQ(driver_->status().fault_code, 0x7500u);
  EXPECT_NE(driver_->status().fault.find("statusword"), std::string::npos)
      << driver_->status().fault;
}

TEST_F(Cia402MecanumTest, LostHeartbeatIsDetectedWithinTheConsumerTimeout) {
  // Power the front drive off at every phase of its 100 ms heartbeat (10 ms steps) and
  // measure, in sim time, from power-off to the Poll that reports kFault.
  const double timeout = 3 * 0.1;
  double worst = 0.0, best = 1e9;
  for (int phase = 0; phase < 10; ++phase) {
    SCOPED_TRACE("phase " + std::to_string(phase));
    // A powered-off drive's TPDOs stop too, which the 0.1 s feedback timeout would report
    // first: this measures the heartbeat consumer alone.
    Cia402MecanumOptions o;
    o.feedback_timeout = 1.0;
    Build(o);
    EnableAndWait();
    Drive(BodyTwist{0.2, 0, 0}, 0.5 + phase * kDt);
    const double off = now_;
    front_->SetPowered(false);
    ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kFault; }, 1.0));
    const double latency = (now_ - kDt) - off;  // the Poll that saw it ran at now_ - kDt
    worst = std::max(worst, latency);
    best = std::min(best, latency);
    // The last beat arrived at most one period before power-off; detection is the first Poll
    // more than `timeout` after it.
    EXPECT_LE(latency, timeout + kDt + 1e-6);
    EXPECT_GT(latency, timeout - 0.1 - 1e-6);
    const DriverStatus s = driver_->status();
    EXPECT_NE(s.fault.find("node 1 heartbeat lost"), std::string::npos) << s.fault;
    EXPECT_EQ(rear_->target_rpm(0), 0);  // the surviving drive is stopped
  }
  std::printf(
      "[ measured ] heartbeat-loss detection latency %.3f..%.3f s after power-off (consumer "
      "timeout %.3f s, heartbeat period 0.100 s, poll tick %.3f s)\n",
      best, worst, timeout, kDt);
  RecordProperty("heartbeat_loss_latency_max_ms", static_cast<int>(std::lround(worst * 1000)));

  // Back on: a boot-up does not un-latch the fault; ClearFault re-enables both.
  front_->SetPowered(true);
  Tick();
  Tick();
  EXPECT_EQ(state(), DriverState::kFault);
  ASSERT_TRUE(driver_->ClearFault(now_).ok());
  ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kReady; }, 2.0))
      << driver_->last_error();
  EXPECT_EQ(front_->cia402_state(), Cia402State::kOperationEnabled);
}

TEST_F(Cia402MecanumTest, PowerCycleIsDetectedAndTheDriveReEnabledAutomatically) {
  EnableAndWait();
  Drive(BodyTwist{0.2, 0, 0}, 0.5);
  ASSERT_GT(front_->target_rpm(0), 0);
  const double t0 = now_;
  rear_->PowerCycle();  // boot-up at its next Step, OD back to defaults (heartbeat off)
  ASSERT_TRUE(RunUntil([&] { return state() != DriverState::kReady; }, 0.05));
  EXPECT_EQ(state(), DriverState::kEnabling);
  EXPECT_EQ(driver_->power_cycles_detected(), 1u);
  EXPECT_NE(driver_->last_error().find("node 2 power-cycled (boot-up message)"), std::string::npos)
      << driver_->last_error();
  Tick();
  EXPECT_EQ(front_->target_rpm(0), 0);  // the other drive was stopped
  ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kReady; }, 1.0))
      << driver_->last_error();
  EXPECT_LT(now_ - t0, 0.6);
  EXPECT_EQ(rear_->cia402_state(), Cia402State::kOperationEnabled);
  EXPECT_EQ(rear_->heartbeat_ms(), 100);  // reconfigured
  EXPECT_EQ(rear_->accel_ms(1), 200u);
  EXPECT_EQ(driver_->enables_completed(), 2u);
  EXPECT_EQ(rear_->boot_count(), 2u);
  Drive(BodyTwist{0.2, 0, 0}, 0.3);
  EXPECT_GT(rear_->target_rpm(1), 0);
  // And it stays ready (the heartbeat consumer was re-armed, not left counting).
  ASSERT_FALSE(RunUntil([&] { return state() != DriverState::kReady; }, 1.0));
}

TEST_F(Cia402MecanumTest, PowerCycleWithoutAutoReenableReportsDisconnected) {
  Cia402MecanumOptions o;
  o.auto_reenable = false;
  Build(o);
  EnableAndWait();
  front_->PowerCycle();
  ASSERT_TRUE(RunUntil([&] { return state() != DriverState::kReady; }, 0.05));
  EXPECT_EQ(state(), DriverState::kDisconnected);
  ASSERT_FALSE(poll_errors_.empty());
  EXPECT_EQ(poll_errors_.back().code(), StatusCode::kNotReady);
  EXPECT_NE(poll_errors_.back().message().find("node 1 power-cycled"), std::string::npos);
  // Nothing is re-enabled behind the caller's back.
  ASSERT_FALSE(RunUntil([&] { return state() != DriverState::kDisconnected; }, 0.5));
  EXPECT_EQ(front_->cia402_state(), Cia402State::kSwitchOnDisabled);
  ASSERT_TRUE(driver_->Enable(now_).ok());
  ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kReady; }, 1.0));
}

TEST_F(Cia402MecanumTest, SdoAbortDuringEnableIsKFaultNamingTheAbort) {
  Cia402MecanumOptions o;
  o.ramp_subindices = {3};  // the drive has only sub 1 and 2
  Build(o);
  Tick();
  ASSERT_TRUE(driver_->Enable(now_).ok());
  ASSERT_TRUE(RunUntil([&] { return state() != DriverState::kEnabling; }, 1.0));
  EXPECT_EQ(state(), DriverState::kFault);
  ASSERT_FALSE(poll_errors_.empty());
  const Status& st = poll_errors_.front();
  EXPECT_EQ(st.code(), StatusCode::kIo);
  EXPECT_NE(st.message().find("0x6083:03"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("0x06090011 (sub-index does not exist)"), std::string::npos)
      << st.message();
  EXPECT_NE(driver_->status().fault.find("sub-index does not exist"), std::string::npos);
  EXPECT_NE(front_->cia402_state(), Cia402State::kOperationEnabled);
}

TEST_F(Cia402MecanumTest, MissingDriveTimesOutAsDisconnected) {
  Tick(false);
  ASSERT_TRUE(driver_->Enable(now_).ok());
  ASSERT_TRUE(RunUntil([&] { return state() != DriverState::kEnabling; }, 2.0, false));
  EXPECT_EQ(state(), DriverState::kDisconnected);
  ASSERT_FALSE(poll_errors_.empty());
  const Status& st = poll_errors_.front();
  EXPECT_EQ(st.code(), StatusCode::kTimeout);
  EXPECT_NE(st.message().find("node 2"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("no reply within 0.1 s (3 tries)"), std::string::npos)
      << st.message();
}

TEST_F(Cia402MecanumTest, MalformedFramesAreRejectedWithoutStateChange) {
  EnableAndWait();
  Drive(BodyTwist{0.1, 0, 0}, 0.3);
  auto rogue = bus_.Connect();
  auto F = [](uint32_t id, std::vector<uint8_t> b) {
    CanFrame f;
    f.id = id;
    f.dlc = static_cast<uint8_t>(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) f.data[i] = b[i];
    return f;
  };
  // To the host: short TPDO, long heartbeat, short EMCY.
  const BodyTwist before = driver_->status().feedback.measured;
  const uint64_t rejected = driver_->status().feedback.rejected;
  ASSERT_TRUE(rogue->Send(F(0x181, {1, 2, 3, 4})).ok());
  ASSERT_TRUE(rogue->Send(F(0x701, {0x05, 0x05})).ok());
  ASSERT_TRUE(rogue->Send(F(0x082, {0x10, 0x23})).ok());
  poll_errors_.clear();
  ASSERT_EQ(driver_->Poll(now_).code(), StatusCode::kSizeMismatch);
  EXPECT_EQ(driver_->status().feedback.rejected, rejected + 3);
  EXPECT_EQ(state(), DriverState::kReady);
  EXPECT_DOUBLE_EQ(driver_->status().feedback.measured.vx, before.vx);
  EXPECT_NE(driver_->last_error().find("0x082 [2]"), std::string::npos) << driver_->last_error();

  // To a drive: short RPDO, short SDO request, segmented-upload specifier.
  const int32_t target = front_->target_rpm(0);
  ASSERT_TRUE(rogue->Send(F(0x201, {0xFF, 0xFF})).ok());
  ASSERT_TRUE(rogue->Send(F(0x601, {0x2B, 0x40, 0x60})).ok());
  ASSERT_TRUE(rogue->Send(F(0x601, {0x21, 0x40, 0x60, 0x00, 0, 0, 0, 0})).ok());
  Status st = front_->Step(now_, kDt);
  EXPECT_EQ(st.code(), StatusCode::kSizeMismatch);
  EXPECT_EQ(front_->rejected_frames(), 3u);
  EXPECT_EQ(front_->target_rpm(0), target);
  EXPECT_EQ(front_->cia402_state(), Cia402State::kOperationEnabled);
  std::vector<CanFrame> got;
  ASSERT_TRUE(rogue->Receive(&got).ok());
  bool abort_seen = false;
  for (const CanFrame& f : got) {
    if (f == F(0x581, {0x80, 0x40, 0x60, 0x00, 0x01, 0x00, 0x04, 0x05})) abort_seen = true;
  }
  EXPECT_TRUE(abort_seen) << "expected abort 0x05040001 for the unknown specifier";
  Tick();  // the stray abort reaches the host too: at most a failed status read, no state change
  EXPECT_EQ(state(), DriverState::kReady);
}

TEST_F(Cia402MecanumTest, SdoVelocityPathWorksWithoutPdos) {
  Cia402MecanumOptions o;
  o.velocity_path = Cia402VelocityPath::kSdo;
  o.configure_pdo_mapping = false;
  Build(o);
  EnableAndWait();
  wire_.clear();
  const BodyTwist t{0.25, -0.1, 0.2};
  // Two acknowledged writes per drive need two ticks, so at 50 Hz plus status reads the
  // SDO path is saturated: queued-but-unsent setpoints are replaced, never piled up.
  Drive(BodyTwist{0.1, 0.0, 0.0}, 0.5);
  Drive(t, 0.5);
  EXPECT_TRUE(driver_->last_error().empty()) << driver_->last_error();
  const auto want = ReferenceWheelRpm(t, o.kinematics);
  EXPECT_EQ(front_->target_rpm(0), std::lround(want[0]));
  EXPECT_EQ(front_->target_rpm(1), std::lround(want[1]));
  EXPECT_EQ(rear_->target_rpm(0), std::lround(want[2]));
  EXPECT_EQ(rear_->target_rpm(1), std::lround(want[3]));
  EXPECT_TRUE(WireWithId(0x201).empty());
  EXPECT_TRUE(WireWithId(0x202).empty());
  EXPECT_EQ(front_->object(canopen::kRpdo1Mapping, 1),
            canopen::PdoMapEntry(canopen::kTargetVelocity, 1, 32));  // never touched
  EXPECT_TRUE(poll_errors_.empty()) << poll_errors_.front().message();
}

TEST_F(Cia402MecanumTest, CommLossProtectionIsConfiguredAndTripsOnSilence) {
  Cia402MecanumOptions o;
  o.comm_loss_ms = 200;
  Build(o);
  EnableAndWait();
  EXPECT_EQ(front_->comm_loss_ms(), 200);
  Drive(BodyTwist{0.1, 0, 0}, 0.5);  // commands every 20 ms: no trip
  EXPECT_EQ(state(), DriverState::kReady);
  ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kFault; }, 0.5));
  ASSERT_TRUE(
      RunUntil([&] { return driver_->status().fault.find("0x603F") != std::string::npos; }, 0.2));
  EXPECT_EQ(driver_->status().fault_code, 0x8130u);
  EXPECT_EQ(front_->actual_rpm(0), 0.0);
}

TEST_F(Cia402MecanumTest, DisableShutsDownAndLeavesPreOperational) {
  EnableAndWait();
  Drive(BodyTwist{0.2, 0, 0}, 0.3);
  ASSERT_TRUE(driver_->Disable(now_).ok());
  EXPECT_EQ(state(), DriverState::kDisconnected);
  Tick();
  Tick();
  ASSERT_FALSE(RunUntil(
      [&] {
        return front_->nmt_state() != NmtState::kPreOperational ||
               front_->cia402_state() != Cia402State::kReadyToSwitchOn;
      },
      0.3));
  EXPECT_EQ(rear_->cia402_state(), Cia402State::kReadyToSwitchOn);
  EXPECT_EQ(rear_->actual_rpm(0), 0.0);
  EXPECT_EQ(driver_->SendVelocity(BodyTwist{0.1, 0, 0}, now_).code(), StatusCode::kNotReady);
  // Heartbeats continue in pre-op without upsetting a disabled driver.
  ASSERT_FALSE(RunUntil([&] { return state() != DriverState::kDisconnected; }, 1.0));
  ASSERT_TRUE(driver_->Enable(now_).ok());
  ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kReady; }, 1.0));
}

TEST_F(Cia402MecanumTest, SimulatedDriveSdoServerAbortsCorrectly) {
  Tick();
  auto client = bus_.Connect();
  SdoClient sdo(client.get(), 1);
  struct Case {
    bool write;
    uint16_t index;
    uint8_t sub;
    uint32_t value;
    uint8_t size;
    uint32_t abort;
  };
  const Case cases[] = {
      {false, 0x1234, 0, 0, 0, canopen::kAbortNoObject},
      {false, 0x606C, 3, 0, 0, canopen::kAbortNoSubindex},
      {true, 0x6040, 0, 6, 4, canopen::kAbortLengthMismatch},
      {true, 0x6041, 0, 6, 2, canopen::kAbortReadOnly},
      {true, 0x60FF, 1, 1001, 4, canopen::kAbortValueRange},
      {true, 0x6060, 0, 9, 1, canopen::kAbortValueRange},
      {false, 0x1000, 0, 0, 0, 0},
  };
  for (const Case& c : cases) {
    ASSERT_TRUE(
        (c.write ? sdo.Write(c.index, c.sub, c.value, c.size) : sdo.Read(c.index, c.sub)).ok());
  }
  std::vector<SdoResult> results;
  for (int i = 0; i < 100 && results.size() < std::size(cases); ++i) {
    ASSERT_TRUE(sdo.Poll(now_).ok());
    ASSERT_TRUE(front_->Step(now_, kDt).ok());
    std::vector<CanFrame> got;
    ASSERT_TRUE(client->Receive(&got).ok());
    for (const CanFrame& f : got) (void)sdo.HandleFrame(f, now_);
    SdoResult r;
    while (sdo.PopResult(&r)) results.push_back(r);
    now_ += kDt;
  }
  ASSERT_EQ(results.size(), std::size(cases));
  for (std::size_t i = 0; i < results.size(); ++i) {
    SCOPED_TRACE(i);
    if (cases[i].abort == 0) {
      EXPECT_TRUE(results[i].status.ok());
      EXPECT_EQ(results[i].value, 0x00020192u);
    } else {
      EXPECT_EQ(results[i].status.code(), StatusCode::kIo);
      EXPECT_NE(results[i].status.message().find(canopen::DescribeAbort(cases[i].abort)),
                std::string::npos)
          << results[i].status.message();
    }
  }
}

TEST_F(Cia402MecanumTest, FaultLatchedBeforeEnableStopsTheChainWithTheCode) {
  Tick();
  front_->InjectFault(0x3210);  // DC-link over-voltage, before the host shows up
  Tick();
  ASSERT_TRUE(driver_->Enable(now_).ok());
  ASSERT_TRUE(RunUntil([&] { return driver_->status().fault_code != 0; }, 1.0));
  EXPECT_EQ(state(), DriverState::kFault);
  EXPECT_EQ(driver_->status().fault_code, 0x3210u);
  EXPECT_NE(driver_->status().fault.find(
                "node 1 statusword 0x0608 (Fault) during enable (0x603F = 0x3210)"),
            std::string::npos)
      << driver_->status().fault;
  EXPECT_NE(rear_->cia402_state(), Cia402State::kOperationEnabled);
  ASSERT_TRUE(driver_->ClearFault(now_).ok());
  ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kReady; }, 1.0))
      << driver_->last_error() << driver_->status().fault;
  EXPECT_EQ(front_->cia402_state(), Cia402State::kOperationEnabled);
}

TEST_F(Cia402MecanumTest, PowerCycleSeenOnlyAsPreOperationalHeartbeatIsAlsoDetected) {
  SimulatedCia402Options rear = DriveOptions(2);
  rear.default_heartbeat_ms = 50;  // this firmware keeps producing heartbeats after boot
  Build(Cia402MecanumOptions{}, DriveOptions(1), rear);
  EnableAndWait();
  Tick();
  rear_->PowerCycle();
  ASSERT_TRUE(rear_->Step(now_, 0.0).ok());  // boot-up goes out ...
  std::vector<CanFrame> lost;
  ASSERT_TRUE(host_->Receive(&lost).ok());  // ... and is lost on the way
  ASSERT_TRUE(RunUntil([&] { return driver_->power_cycles_detected() == 1; }, 0.2));
  EXPECT_NE(driver_->last_error().find("pre-operational heartbeat after operational"),
            std::string::npos)
      << driver_->last_error();
  ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kReady; }, 1.0))
      << driver_->last_error();
  EXPECT_EQ(rear_->cia402_state(), Cia402State::kOperationEnabled);
}

TEST_F(Cia402MecanumTest, NodeStoppedByAnotherMasterIsAFault) {
  EnableAndWait();
  auto other_master = bus_.Connect();
  CanFrame stop;
  ASSERT_TRUE(canopen::EncodeNmt(canopen::NmtCommand::kStop, 2, &stop).ok());
  ASSERT_TRUE(other_master->Send(stop).ok());
  ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kFault; }, 0.3));
  EXPECT_NE(driver_->status().fault.find("node 2 was NMT-stopped"), std::string::npos)
      << driver_->status().fault;
}

TEST_F(Cia402MecanumTest, FeedbackScaleAndGearRatioAreConfigurable) {
  // A drive reporting 0x606C in whole rpm behind a 2:1 gearbox.
  Cia402MecanumOptions o;
  o.feedback_rpm_per_unit = 1.0;
  o.gear_ratio = 2.0;
  SimulatedCia402Options f = DriveOptions(1), r = DriveOptions(2);
  f.velocity_units_per_rpm = r.velocity_units_per_rpm = 1.0;
  Build(o, f, r);
  EnableAndWait();
  const BodyTwist t{0.3, 0.0, 0.0};
  Drive(t, 0.6);
  // 0.3 m/s / 0.05 m = 6 rad/s at the wheel = 57.3 rpm; the motor turns twice as fast.
  EXPECT_EQ(front_->target_rpm(0), std::lround(2.0 * 6.0 * kRpmPerRadS));
  EXPECT_NEAR(driver_->status().feedback.measured.vx, 0.3, 0.005);
  EXPECT_NEAR(driver_->wheel_feedback()[0], 6.0, 0.1);
}

TEST_F(Cia402MecanumTest, BusOffIsAFaultAndEnableRefusesWhileDown) {
  EnableAndWait();
  bus_.SetBusOff(true);
  Tick();
  EXPECT_EQ(state(), DriverState::kFault);
  EXPECT_NE(driver_->status().fault.find("CAN bus down"), std::string::npos);
  EXPECT_EQ(driver_->Enable(now_).code(), StatusCode::kNotReady);
  bus_.SetBusOff(false);
  ASSERT_TRUE(driver_->Enable(now_).ok());
  ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kReady; }, 1.0))
      << driver_->last_error();
}

TEST_F(Cia402MecanumTest, SimulatedDriveRampsWithTheConfiguredTimes) {
  Cia402MecanumOptions o;
  o.acceleration_ms = 200;  // 0 -> 1000 rpm (the sim's rated speed) in 0.2 s: 50 rpm/tick
  o.deceleration_ms = 400;  // 25 rpm/tick
  Build(o);
  EnableAndWait();
  const double vx = 500.0 / kRpmPerRadS * o.kinematics.wheel_radius;  // 500 rpm on every wheel
  ASSERT_TRUE(driver_->SendVelocity(BodyTwist{vx, 0, 0}, now_).ok());
  for (int i = 1; i <= 12; ++i) {
    Tick();
    EXPECT_NEAR(front_->actual_rpm(0), std::min(500.0, 50.0 * i), 1e-6) << "tick " << i;
    EXPECT_NEAR(rear_->actual_rpm(1), std::min(500.0, 50.0 * i), 1e-6) << "tick " << i;
  }
  ASSERT_TRUE(driver_->SendStop(now_).ok());
  for (int i = 1; i <= 4; ++i) {
    Tick();
    EXPECT_NEAR(front_->actual_rpm(0), 500.0 - 25.0 * i, 1e-6) << "tick " << i;
  }
  // Angle truth integrates the ramp exactly (trapezoid).
  EXPECT_GT(front_->wheel_angle(0), 0.0);
}

TEST_F(Cia402MecanumTest, SimulatedDriveIgnoresPdosUntilOperationalAndEnabled) {
  Tick();
  auto host2 = bus_.Connect();
  CanFrame rpdo;
  ASSERT_TRUE(canopen::EncodeTargetVelocity(1, canopen::ChannelPair{100, 100}, &rpdo).ok());
  ASSERT_TRUE(host2->Send(rpdo).ok());
  Tick();
  EXPECT_EQ(front_->rpdo_ignored(), 1u);  // pre-operational
  EXPECT_EQ(front_->target_rpm(0), 0);
  CanFrame start;
  ASSERT_TRUE(canopen::EncodeNmt(canopen::NmtCommand::kStart, 0, &start).ok());
  ASSERT_TRUE(host2->Send(start).ok());
  Tick();
  EXPECT_EQ(front_->nmt_state(), NmtState::kOperational);
  ASSERT_TRUE(host2->Send(rpdo).ok());
  Tick();
  EXPECT_EQ(front_->rpdo_ignored(), 2u);  // operational but SwitchOnDisabled
  EXPECT_EQ(front_->target_rpm(0), 0);
  EXPECT_FALSE(WireWithId(0x181).empty());  // TPDO1 flows once operational
  // Heartbeats are off until 0x1017 is written (ZLAC default), so only boot-ups so far.
  for (const CanFrame& f : WireWithId(0x701)) EXPECT_EQ(f.data[0], 0x00);
}

TEST_F(Cia402MecanumTest, HeartbeatsFollowTheConfiguredPeriod) {
  EnableAndWait();
  wire_.clear();
  ASSERT_FALSE(RunUntil([&] { return state() != DriverState::kReady; }, 2.0));
  const auto beats = WireWithId(0x702);
  EXPECT_NEAR(static_cast<double>(beats.size()), 20.0, 1.0);               // 100 ms over 2 s
  for (const CanFrame& f : beats) EXPECT_EQ(f.data[0], 0x05);              // operational
  EXPECT_NEAR(static_cast<double>(WireWithId(0x181).size()), 100.0, 1.0);  // TPDO1 @ 20 ms
}

TEST_F(Cia402MecanumTest, ClearFaultWaitsForASlowFaultReset) {
  SimulatedCia402Options rear = DriveOptions(2);
  rear.fault_reset_delay = 0.08;  // statusword shows Fault for 80 ms after the reset edge
  Build(Cia402MecanumOptions{}, DriveOptions(1), rear);
  EnableAndWait();
  rear_->InjectFault(0x2310);
  ASSERT_TRUE(RunUntil([&] { return state() == DriverState::kFault; }, 0.1));
  ASSERT_TRUE(driver_->ClearFault(now_).ok());
  ASSERT_TRUE(RunUntil([&] { return state() != DriverState::kEnabling; }, 2.0));
  EXPECT_EQ(state(), DriverState::kReady) << driver_->status().fault << driver_->last_error();
  EXPECT_EQ(rear_->cia402_state(), Cia402State::kOperationEnabled);
}

TEST_F(Cia402MecanumTest, QuickStopByAnotherMasterIsSeenInTheStatusword) {
  EnableAndWait();
  auto other_master = bus_.Connect();
  CanFrame qs;
  ASSERT_TRUE(canopen::EncodeSdo(
                  canopen::SdoDirection::kRequest, 1,
                  canopen::SdoWrite(canopen::kControlword, 0, canopen::controlword::kQuickStop, 2),
                  &qs)
                  .ok());
  ASSERT_TRUE(other_master->Send(qs).ok());
  ASSERT_TRUE(
      RunUntil([&] { return state() == DriverState::kFault; }, opt_.status_poll_period + 0.05));
  EXPECT_NE(driver_->status().fault.find("node 1 left OperationEnabled"), std::string::npos)
      << driver_->status().fault;
  EXPECT_NE(driver_->status().fault.find("QuickStopActive"), std::string::npos);
}

TEST_F(Cia402MecanumTest, SimulatedDriveNmtResetAndStoppedState) {
  EnableAndWait();
  auto other_master = bus_.Connect();
  CanFrame f;
  ASSERT_TRUE(canopen::EncodeNmt(canopen::NmtCommand::kResetNode, 1, &f).ok());
  ASSERT_TRUE(other_master->Send(f).ok());
  Tick();  // reset: OD back to defaults
  EXPECT_EQ(front_->heartbeat_ms(), 0);
  EXPECT_EQ(front_->cia402_state(), Cia402State::kSwitchOnDisabled);
  Tick();  // boot-up, then pre-operational
  EXPECT_EQ(front_->nmt_state(), NmtState::kPreOperational);
  EXPECT_EQ(front_->boot_count(), 2u);
  ASSERT_TRUE(canopen::EncodeNmt(canopen::NmtCommand::kStop, 2, &f).ok());
  ASSERT_TRUE(other_master->Send(f).ok());
  Tick();
  EXPECT_EQ(rear_->nmt_state(), NmtState::kStopped);
  const uint64_t served = rear_->sdo_requests();
  SdoClient sdo(other_master.get(), 2);
  ASSERT_TRUE(sdo.Read(canopen::kDeviceType, 0).ok());
  ASSERT_TRUE(sdo.Poll(now_).ok());
  Tick();
  EXPECT_EQ(rear_->sdo_requests(), served);  // stopped nodes serve only NMT
}

// ---- slcan on a pseudo-terminal: the host side opens the slave as a serial adapter; the
// master side is the "adapter", bridged to a loopback bus on which the two drives live.

int OpenRaw(const char* path) {
  int fd = ::open(path, O_RDWR | O_NOCTTY);
  if (fd < 0) return -1;
  termios tio{};
  tcgetattr(fd, &tio);
  cfmakeraw(&tio);
  tcsetattr(fd, TCSANOW, &tio);
  return fd;
}

TEST(Cia402MecanumSlcan, EnableAndDriveOverAPseudoTerminal) {
  int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const char* slave_path = ptsname(master);
  ASSERT_NE(slave_path, nullptr);
  termios tio{};
  ASSERT_EQ(tcgetattr(master, &tio), 0);
  cfmakeraw(&tio);
  ASSERT_EQ(tcsetattr(master, TCSANOW, &tio), 0);
  const int slave = OpenRaw(slave_path);
  ASSERT_GE(slave, 0);
  SlcanTransport host(slave, SlcanOptions{});      // owns slave
  SlcanTransport adapter(master, SlcanOptions{});  // owns master: speaks slcan back

  LoopbackBus bus;
  auto gateway = bus.Connect();
  auto front_t = bus.Connect();
  auto rear_t = bus.Connect();
  SimulatedCia402Drive front(front_t.get(), DriveOptions(1));
  SimulatedCia402Drive rear(rear_t.get(), DriveOptions(2));

  Cia402MecanumOptions o;
  // The pty adds real latency to a sim clock that advances 10 ms per loop (about 1 ms of
  // wall time): give SDO replies and heartbeats hundreds of loops so a loaded CI machine
  // cannot flake. The wire format and the sequence are what this test is about.
  o.sdo.timeout = 2.0;
  o.heartbeat_timeout = 5.0;
  Cia402MecanumDriver driver(&host, o);

  double now = 0.0;
  std::vector<CanFrame> buf;
  auto pump = [&] {
    buf.clear();
    EXPECT_TRUE(adapter.Receive(&buf).ok());
    for (const CanFrame& f : buf) EXPECT_TRUE(gateway->Send(f).ok());
    buf.clear();
    EXPECT_TRUE(gateway->Receive(&buf).ok());
    for (const CanFrame& f : buf) EXPECT_TRUE(adapter.Send(f).ok());
  };
  auto tick = [&] {
    (void)driver.Poll(now);
    pump();
    EXPECT_TRUE(front.Step(now, kDt).ok()) << front.last_error();
    EXPECT_TRUE(rear.Step(now, kDt).ok()) << rear.last_error();
    pump();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // let the pty deliver
    now += kDt;
  };
  tick();
  ASSERT_TRUE(driver.Enable(now).ok());
  for (int i = 0; i < 1000 && driver.status().state != DriverState::kReady; ++i) tick();
  ASSERT_EQ(driver.status().state, DriverState::kReady)
      << driver.last_error() << " " << driver.status().fault;
  EXPECT_EQ(front.cia402_state(), Cia402State::kOperationEnabled);
  EXPECT_EQ(rear.cia402_state(), Cia402State::kOperationEnabled);

  const BodyTwist t{0.2, 0.0, 0.0};
  const auto want = ReferenceWheelRpm(t, o.kinematics);
  for (int i = 0; i < 1000 && rear.target_rpm(1) != std::lround(want[3]); ++i) {
    ASSERT_TRUE(driver.SendVelocity(t, now).ok());
    tick();
  }
  EXPECT_EQ(front.target_rpm(0), std::lround(want[0]));
  EXPECT_EQ(rear.target_rpm(1), std::lround(want[3]));
  for (int i = 0; i < 1000 && std::fabs(driver.status().feedback.measured.vx - 0.2) > 0.005; ++i) {
    if (i % 2 == 0) {
      ASSERT_TRUE(driver.SendVelocity(t, now).ok());
    }
    tick();
  }
  EXPECT_NEAR(driver.status().feedback.measured.vx, 0.2, 0.01);
  EXPECT_EQ(host.Health().error_frames, 0u);
}

}  // namespace
}  // namespace intentnav::can
