// The SDK's odometry reader and writer against independent peer processes: raw Cyclone DDS
// applications whose nav_msgs/Odometry was compiled by idlc, with XTypes type information,
// from rosidl-style IDL (typedef double double__36[36]) and from IDL with inline arrays,
// publishing reliable or best effort (ROS 2's default and sensor-data profiles).
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <string>
#include <vector>

#include "dds_test_util.h"
#include "intentnav/core/log.h"
#include "intentnav/dds/participant.h"
#include "intentnav/dds/ros2_odometry_publisher.h"
#include "intentnav/dds/ros2_odometry_subscriber.h"

namespace intentnav::dds {
namespace {

constexpr uint32_t kDomain = 70;

// A peer process (exe) on this test's domain and discovery tag: argv = exe, mode, domain,
// tag, rest. -1 when it could not be started.
pid_t SpawnPeer(const char* exe, const std::string& mode, const std::vector<std::string>& rest) {
  std::vector<std::string> args = {exe, mode, std::to_string(test::TestDomain(kDomain).domain_id),
                                   test::TestTag()};
  args.insert(args.end(), rest.begin(), rest.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t child = -1;
  if (posix_spawn(&child, exe, nullptr, nullptr, argv.data(), ::environ) != 0) return -1;
  return child;
}

int WaitExit(pid_t child) {
  int status = 0;
  if (waitpid(child, &status, 0) != child) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Both IDL forms of the same wire type: rosidl's typedef'd arrays and inline arrays.
class OdometryPeer : public ::testing::TestWithParam<const char*> {};
INSTANTIATE_TEST_SUITE_P(IdlForms, OdometryPeer,
                         ::testing::Values(INTENTNAV_ROSIDL_PEER, INTENTNAV_INLINE_PEER),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return std::string(info.index == 0 ? "RosidlTypedefArrays"
                                                              : "InlineArrays");
                         });

void ExpectTakesPeerOdometry(const char* exe, const char* reliability) {
  Participant p;
  ASSERT_TRUE(p.Open(test::TestDomain(kDomain)).ok());
  Ros2OdometrySubscriber sub;
  ASSERT_TRUE(sub.Open(p).ok());  // the default options
  const pid_t peer = SpawnPeer(exe, "publish", {reliability, "4.0"});
  ASSERT_GT(peer, 0);
  PlanarOdometry out;
  const bool got = test::WaitUntil([&] { return sub.TakeLatest(&out).ok(); }, 4.0);
  kill(peer, SIGTERM);
  (void)WaitExit(peer);
  ASSERT_TRUE(got) << "no odometry from a " << reliability << " writer";
  EXPECT_EQ(out.x, 1.5);
  EXPECT_EQ(out.y, -2.25);
  EXPECT_NEAR(out.yaw, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(out.stamp, 7.5);
  EXPECT_EQ(out.frame_id, "map");
  EXPECT_EQ(out.child_frame_id, "sensor");
  EXPECT_EQ(out.twist.vx, 0.4);
}

TEST_P(OdometryPeer, ReaderTakesOdometryFromAReliableWriter) {
  ExpectTakesPeerOdometry(GetParam(), "reliable");
}

TEST_P(OdometryPeer, ReaderTakesOdometryFromABestEffortWriter) {
  ExpectTakesPeerOdometry(GetParam(), "best_effort");
}

TEST_P(OdometryPeer, ReaderTakesTheSdkOdometry) {
  Participant p;
  ASSERT_TRUE(p.Open(test::TestDomain(kDomain)).ok());
  Ros2OdometryPublisher pub;
  ASSERT_TRUE(pub.Open(p).ok());
  const pid_t peer = SpawnPeer(GetParam(), "subscribe", {"4.0"});
  ASSERT_GT(peer, 0);
  Odometry o;
  o.stamp = 3.0;
  o.x = 3.0;
  o.y = 4.0;
  o.orientation = YawToQuaternion(0.0);
  int status = -1;
  // Publish until the peer has taken a sample and exited (at most its 4 s).
  for (int i = 0; i < 500; ++i) {
    ASSERT_TRUE(pub.Publish(o).ok());
    int st = 0;
    if (waitpid(peer, &st, WNOHANG) == peer) {
      status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      break;
    }
    usleep(10000);
  }
  if (status == -1) status = WaitExit(peer);
  EXPECT_EQ(status, 0) << "the peer's reader took no odometry from the SDK";
}

TEST(RosidlPeer, AnIncompatiblePublicationIsLoggedAndCounted) {
  std::vector<std::string> lines;
  SetLogSink([&](LogLevel, const std::string& line) { lines.push_back(line); }, LogLevel::kWarn);
  Participant p;
  ASSERT_TRUE(p.Open(test::TestDomain(kDomain)).ok());
  Ros2OdometrySubscriberOptions o;
  o.reliable = true;  // a reliable reader cannot match a best-effort writer
  Ros2OdometrySubscriber sub;
  ASSERT_TRUE(sub.Open(p, o).ok());
  const pid_t peer = SpawnPeer(INTENTNAV_ROSIDL_PEER, "publish", {"best_effort", "4.0"});
  ASSERT_GT(peer, 0);
  const bool seen = test::WaitUntil(
      [&] {
        (void)sub.Poll();
        return sub.stats().unmatched_publications > 0;
      },
      4.0);
  kill(peer, SIGTERM);
  (void)WaitExit(peer);
  SetLogSink(nullptr, LogLevel::kInfo);
  ASSERT_TRUE(seen);
  EXPECT_EQ(sub.stats().accepted, 0u);
  bool logged = false;
  for (const std::string& l : lines) {
    logged = logged || (l.find("rt/state_estimation") != std::string::npos &&
                        l.find("RELIABILITY") != std::string::npos);
  }
  EXPECT_TRUE(logged);
}

}  // namespace
}  // namespace intentnav::dds
