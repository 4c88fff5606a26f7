#include <gtest/gtest.h>

#include <cmath>

#include <chrono>
#include <cstdio>
#include <thread>

#include "dds_test_util.h"
#include "intentnav/dds/g1_loco_client.h"
#include "intentnav/dds/go2_sport_client.h"
#include "intentnav/dds/motion_streamer.h"
#include "intentnav/dds/participant.h"
#include "intentnav/sim/dds_robots/simulated_unitree_robot.h"

namespace intentnav::dds {
namespace {

// Streamer → Go2 client → DDS → simulated robot, on the caller's (virtual) clock: after
// every tick that sent something the test waits (real time, bounded) for delivery, then
// polls the robot with the same virtual time, so arrival times are deterministic.
class StreamerTest : public ::testing::Test {
 protected:
  void OpenOn(uint32_t n, MotionStreamerOptions o = {},
              UnitreeFlavor flavor = UnitreeFlavor::kGo2) {
    ASSERT_TRUE(client_p_.Open(test::TestDomain(n)).ok());
    ASSERT_TRUE(robot_p_.Open(test::TestDomain(n)).ok());
    SimulatedUnitreeRobotOptions ro;
    ro.flavor = flavor;
    ASSERT_TRUE(robot_.Open(robot_p_, ro).ok());
    std::unique_ptr<VelocityClient> client;
    if (flavor == UnitreeFlavor::kGo2) {
      auto go2 = std::make_unique<Go2SportClient>();
      ASSERT_TRUE(go2->Open(client_p_).ok());
      ASSERT_TRUE(go2->client().WaitForMatchedReader(2.0).ok());
      client = std::move(go2);
    } else {
      auto g1 = std::make_unique<G1LocoClient>();
      ASSERT_TRUE(g1->Open(client_p_).ok());
      ASSERT_TRUE(g1->client().WaitForMatchedReader(2.0).ok());
      client = std::move(g1);
    }
    ASSERT_TRUE(streamer_.Init(std::move(client), o).ok());
  }
  uint64_t Sent() const { return streamer_.stats().velocity_sent + streamer_.stats().stops_sent; }
  void TickAndDeliver(double t) {
    const uint64_t before = Sent();
    ASSERT_TRUE(streamer_.Tick(t).ok());
    const uint64_t sent = Sent();
    if (sent != before) {
      ASSERT_TRUE(test::WaitUntil([&] {
        (void)robot_.Poll(t);
        return robot_.state().requests >= sent;
      }));
    }
    ASSERT_TRUE(robot_.Poll(t).ok());
  }

  Participant client_p_, robot_p_;
  SimulatedUnitreeRobot robot_;
  MotionStreamer streamer_;
};

TEST_F(StreamerTest, ResendsAtTheConfiguredRateWhileTargetIsNonZero) {
  OpenOn(50);
  const double dt = 0.001;
  for (int i = 0; i < 1000; ++i) {  // t in [0, 1) s
    const double t = i * dt;
    if (i % 100 == 0) {
      ASSERT_TRUE(streamer_.SetTarget(0.4, 0.0, 0.1, t).ok());
    }
    TickAndDeliver(t);
  }
  const auto log = robot_.requests();
  std::vector<double> times;
  for (const auto& r : log) {
    if (r.api_id == 1008) times.push_back(r.received_time);
  }
  ASSERT_EQ(times.size(), 20u);  // 20 Hz for 1 s: t = 0, 0.05, ..., 0.95
  EXPECT_EQ(streamer_.stats().velocity_sent, 20u);
  EXPECT_EQ(streamer_.stats().stops_sent, 0u);
  const double rate = (times.size() - 1) / (times.back() - times.front());
  std::printf("measured resend rate at the robot: %.3f Hz (virtual clock, 1 ms ticks)\n", rate);
  EXPECT_NEAR(rate, 20.0, 0.5);
  for (std::size_t i = 1; i < times.size(); ++i) {
    EXPECT_NEAR(times[i] - times[i - 1], 0.05, 0.0015) << i;
  }
  EXPECT_EQ(log.front().parameter, "{\"x\":0.4,\"y\":0.0,\"z\":0.1}");
}

TEST_F(StreamerTest, WatchdogSendsOneStopWithinWatchdogPlusOnePeriod) {
  MotionStreamerOptions o;
  o.watchdog_s = 0.3;
  OpenOn(51, o);
  const double dt = 0.005;
  ASSERT_TRUE(streamer_.SetTarget(0.5, 0.0, 0.0, 0.0).ok());
  for (int i = 0; i <= 200; ++i) TickAndDeliver(i * dt);  // 1 s, no further SetTarget
  const auto& st = streamer_.stats();
  EXPECT_EQ(st.stops_sent, 1u);
  EXPECT_EQ(st.watchdog_stops, 1u);
  EXPECT_FALSE(streamer_.streaming());
  const double period = 1.0 / o.rate_hz;
  const double latency = robot_.state().last_stop_time - st.last_target_time;
  std::printf(
      "watchdog stop: sent %.3f s, arrived at robot %.3f s after the last SetTarget "
      "(watchdog %.2f s, period %.2f s)\n",
      st.last_stop_sent_time - st.last_target_time, latency, o.watchdog_s, period);
  EXPECT_GT(latency, o.watchdog_s);
  EXPECT_LE(latency, o.watchdog_s + period);
  EXPECT_EQ(robot_.state().stop_requests, 1u);
  // Moves went out only until the watchdog fired: t = 0, 0.05, ..., 0.3.
  EXPECT_EQ(st.velocity_sent, 7u);
  EXPECT_EQ(robot_.state().vx, 0.0);
}

TEST_F(StreamerTest, ZeroTargetSendsOneStopAndLimitsClamp) {
  MotionStreamerOptions o;
  o.max_vx = 0.8;
  o.max_vy = 0.3;
  o.max_wz = 1.0;
  OpenOn(52, o, UnitreeFlavor::kG1);
  ASSERT_TRUE(streamer_.SetTarget(5.0, -3.0, 9.0, 0.0).ok());
  EXPECT_EQ(streamer_.target_vx(), 0.8);
  EXPECT_EQ(streamer_.target_vy(), -0.3);
  EXPECT_EQ(streamer_.target_wz(), 1.0);
  TickAndDeliver(0.0);
  TickAndDeliver(0.01);  // not due yet
  ASSERT_TRUE(streamer_.SetTarget(0.0, 0.0, 0.0, 0.02).ok());
  TickAndDeliver(0.02);
  TickAndDeliver(0.2);
  TickAndDeliver(0.6);  // idle: no watchdog stop either
  const auto log = robot_.requests();
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0].parameter, "{\"velocity\":[0.8,-0.3,1.0],\"duration\":1.0}");
  EXPECT_EQ(log[1].parameter, "{\"velocity\":[0.0,0.0,0.0],\"duration\":1.0}");
  EXPECT_EQ(streamer_.stats().stops_sent, 1u);
  EXPECT_EQ(streamer_.stats().watchdog_stops, 0u);
}

TEST_F(StreamerTest, RejectsBadInput) {
  OpenOn(53);
  EXPECT_EQ(streamer_.SetTarget(std::nan(""), 0, 0, 1.0).code(), StatusCode::kNonFinite);
  ASSERT_TRUE(streamer_.SetTarget(0.1, 0, 0, 1.0).ok());
  EXPECT_EQ(streamer_.SetTarget(0.2, 0, 0, 0.5).code(), StatusCode::kTimeBackwards);
  EXPECT_EQ(streamer_.Tick(0.9).code(), StatusCode::kTimeBackwards);
  EXPECT_EQ(streamer_.target_vx(), 0.1);
  MotionStreamer other;
  EXPECT_EQ(other.Init(nullptr).code(), StatusCode::kNullArgument);
  MotionStreamerOptions bad;
  bad.rate_hz = 0.0;
  EXPECT_EQ(other.Init(std::make_unique<Go2SportClient>(), bad).code(),
            StatusCode::kInvalidArgument);
  bad = {};
  bad.watchdog_s = std::nan("");
  EXPECT_EQ(other.Init(std::make_unique<Go2SportClient>(), bad).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(other.Tick(0.0).code(), StatusCode::kNotReady);
}

TEST(MotionStreamerNoRobot, FailedStopIsRetriedEveryPeriod) {
  Participant p;
  ASSERT_TRUE(p.Open(test::TestDomain(55)).ok());
  auto go2 = std::make_unique<Go2SportClient>();
  ASSERT_TRUE(go2->Open(p).ok());  // nobody serves "sport": every send fails with 3102
  MotionStreamer streamer;
  ASSERT_TRUE(streamer.Init(std::move(go2)).ok());
  ASSERT_TRUE(streamer.SetTarget(0.2, 0, 0, 0.0).ok());
  EXPECT_EQ(streamer.Tick(0.0).code(), StatusCode::kNotReady);  // the Move
  int failures = 0;
  for (int i = 1; i <= 60; ++i) {  // to 0.6 s in 10 ms steps
    if (!streamer.Tick(i * 0.01).ok()) ++failures;
  }
  // Moves at 0.05 ... 0.30 (6), the watchdog stop at 0.31, retries at 0.36 ... 0.56 (5).
  EXPECT_EQ(streamer.stats().velocity_sent, 7u);
  EXPECT_EQ(streamer.stats().stops_sent, 0u);
  EXPECT_EQ(failures, 6 + 1 + 5);
  EXPECT_EQ(streamer.stats().send_errors, 7u + 6u);
  EXPECT_EQ(streamer.stats().last_stop_sent_time, -1.0);
  // A new target cancels the pending stop and streams again.
  ASSERT_TRUE(streamer.SetTarget(0.1, 0, 0, 0.6).ok());
  EXPECT_TRUE(streamer.streaming());
}

// Same loop on the real steady clock with the robot on its own thread: reports the rate
// and stop latency a host would see (bounds are loose; timing is measured in bench/).
TEST(MotionStreamerRealTime, MeasuredRateAndWatchdogLatency) {
  Participant client_p, robot_p;
  ASSERT_TRUE(client_p.Open(test::TestDomain(54)).ok());
  ASSERT_TRUE(robot_p.Open(test::TestDomain(54)).ok());
  SimulatedUnitreeRobot robot;
  ASSERT_TRUE(robot.Open(robot_p).ok());
  auto go2 = std::make_unique<Go2SportClient>();
  ASSERT_TRUE(go2->Open(client_p).ok());
  ASSERT_TRUE(go2->client().WaitForMatchedReader(2.0).ok());
  MotionStreamer streamer;
  ASSERT_TRUE(streamer.Init(std::move(go2)).ok());
  const auto t0 = std::chrono::steady_clock::now();
  auto now = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  ASSERT_TRUE(robot.Start(0.001, t0).ok());  // the robot stamps with this clock
  // 0.5 s of targets, then silence until the watchdog stops the robot.
  while (now() < 0.9) {
    const double t = now();
    if (t < 0.5) {
      ASSERT_TRUE(streamer.SetTarget(0.3, 0, 0, t).ok());
    }
    ASSERT_TRUE(streamer.Tick(t).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(test::WaitUntil([&] { return robot.state().stop_requests >= 1; }));
  robot.Stop();
  std::vector<double> times;
  for (const auto& r : robot.requests()) {
    if (r.api_id == 1008) times.push_back(r.received_time);
  }
  ASSERT_GE(times.size(), 5u);
  const double rate = (times.size() - 1) / (times.back() - times.front());
  const auto& st = streamer.stats();
  const double arrival = robot.state().last_stop_time - st.last_target_time;
  std::printf(
      "real time: %zu Moves, resend rate %.2f Hz at the robot; stop sent %.4f s and arrived "
      "%.4f s after the last SetTarget\n",
      times.size(), rate, st.last_stop_sent_time - st.last_target_time, arrival);
  EXPECT_NEAR(rate, 20.0, 3.0);
  EXPECT_EQ(st.stops_sent, 1u);
  EXPECT_LE(st.last_stop_sent_time - st.last_target_time, 0.3 + 0.05 + 0.02);
  EXPECT_LE(arrival, 0.3 + 0.05 + 0.05);
}

}  // namespace
}  // namespace intentnav::dds
