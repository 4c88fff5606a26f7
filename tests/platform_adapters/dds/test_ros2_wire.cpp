// Byte-for-byte checks of what goes on the wire against the ROS 2 / Unitree IDL types:
// raw serialized samples (dds_takecdr) compared with bytes built by hand from XCDR1.
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

#include "dds_test_util.h"
#include "intentnav/dds/participant.h"
#include "intentnav/dds/request_client.h"
#include "intentnav/dds/ros2_odometry_publisher.h"
#include "intentnav/dds/ros2_waypoint_publisher.h"
#include "intentnav/sim/dds_robots/simulated_unitree_robot.h"
#include "ros2_msgs.h"
#include "unitree_api.h"

namespace intentnav::dds {
namespace {

using test::CdrLe;
using test::Hex;

// A raw reader on its own participant, as a ROS 2 node would be.
struct RawReader {
  dds_entity_t topic = 0, reader = 0;
  bool Open(const Participant& p, const dds_topic_descriptor_t* desc, const char* name) {
    topic = dds_create_topic(p.handle(), desc, name, nullptr, nullptr);
    if (topic < 0) return false;
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    reader = dds_create_reader(p.handle(), topic, qos, nullptr);
    dds_delete_qos(qos);
    return reader > 0;
  }
  bool Take(std::vector<uint8_t>* bytes) {
    return test::WaitUntil([&] { return test::TakeRawSample(reader, bytes); });
  }
};

TEST(Ros2Wire, PointStampedMatchesHandWrittenXcdr1) {
  Participant pub_p, sub_p;
  ASSERT_TRUE(pub_p.Open(test::TestDomain(10)).ok());
  ASSERT_TRUE(sub_p.Open(test::TestDomain(10)).ok());
  RawReader raw;
  ASSERT_TRUE(raw.Open(sub_p, &geometry_msgs_msg_dds__PointStamped__desc, "rt/way_point"));
  Ros2WaypointPublisher pub;
  ASSERT_TRUE(pub.Open(pub_p).ok());
  ASSERT_TRUE(test::WaitUntil([&] { return pub.waypoint_matched_readers() > 0; }));
  ASSERT_TRUE(pub.PublishWaypoint(1.5, -2.25, 0.0, 12.5).ok());

  std::vector<uint8_t> got;
  ASSERT_TRUE(raw.Take(&got));
  const std::vector<uint8_t> expected = {
      0x00, 0x01, 0x00, 0x00,                          // XCDR1 little endian, no padding
      0x0c, 0x00, 0x00, 0x00,                          // stamp.sec = 12
      0x00, 0x65, 0xcd, 0x1d,                          // stamp.nanosec = 500000000
      0x04, 0x00, 0x00, 0x00, 'm',  'a',  'p',  0x00,  // frame_id: length 4 incl. NUL
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf8, 0x3f,  // x = 1.5 (offset 16, 8-aligned)
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x02, 0xc0,  // y = -2.25
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // z = 0
  };
  EXPECT_EQ(got, expected) << "got:\n" << Hex(got) << "\nexpected:\n" << Hex(expected);
}

TEST(Ros2Wire, TargetReachedBoolFlavour) {
  Participant pub_p, sub_p;
  ASSERT_TRUE(pub_p.Open(test::TestDomain(11)).ok());
  ASSERT_TRUE(sub_p.Open(test::TestDomain(11)).ok());
  RawReader raw;
  ASSERT_TRUE(raw.Open(sub_p, &std_msgs_msg_dds__Bool__desc, "rt/vlm_target_reached"));
  Ros2WaypointPublisherOptions o;
  o.target_reached_type = TargetReachedType::kBool;
  Ros2WaypointPublisher pub;
  ASSERT_TRUE(pub.Open(pub_p, o).ok());
  ASSERT_TRUE(test::WaitUntil([&] { return pub.target_reached_matched_readers() > 0; }));
  ASSERT_TRUE(pub.PublishTargetReached(1.0, 2.0, 0.0, 3.0).ok());
  std::vector<uint8_t> got;
  ASSERT_TRUE(raw.Take(&got));
  // One byte of payload, padded to 4 with the pad count (3) in the options field.
  const std::vector<uint8_t> expected = {0x00, 0x01, 0x00, 0x03, 0x01, 0x00, 0x00, 0x00};
  EXPECT_EQ(got, expected) << Hex(got);
}

TEST(Ros2Wire, OdometryMatchesHandWrittenXcdr1) {
  Participant pub_p, sub_p;
  ASSERT_TRUE(pub_p.Open(test::TestDomain(12)).ok());
  ASSERT_TRUE(sub_p.Open(test::TestDomain(12)).ok());
  RawReader raw;
  ASSERT_TRUE(raw.Open(sub_p, &nav_msgs_msg_dds__Odometry__desc, "rt/state_estimation"));
  Ros2OdometryPublisher pub;
  ASSERT_TRUE(pub.Open(pub_p).ok());
  ASSERT_TRUE(test::WaitUntil([&] { return pub.matched_readers() > 0; }));
  Odometry o;
  o.stamp = 100.25;
  o.x = 1.0;
  o.y = 2.0;
  o.z = 0.5;
  o.orientation = {0.0, 0.0, 0.6, 0.8};
  for (int i = 0; i < 36; ++i) {
    o.pose_covariance[i] = i * 0.5;
    o.twist_covariance[i] = -i * 0.25;
  }
  o.twist = Twist3{0.3, -0.1, 0.0, 0.0, 0.0, 0.2};
  ASSERT_TRUE(pub.Publish(o).ok());
  std::vector<uint8_t> got;
  ASSERT_TRUE(raw.Take(&got));

  CdrLe e;
  e.I32(100).U32(250000000u).Str("map").Str("sensor");
  e.F64(1.0).F64(2.0).F64(0.5).F64(0.0).F64(0.0).F64(0.6).F64(0.8);
  for (int i = 0; i < 36; ++i) e.F64(i * 0.5);
  e.F64(0.3).F64(-0.1).F64(0.0).F64(0.0).F64(0.0).F64(0.2);
  for (int i = 0; i < 36; ++i) e.F64(-i * 0.25);
  // header 16 B, "sensor" ends at 27, position starts 8-aligned at 32; 712 B in all.
  ASSERT_EQ(e.payload_size(), 712u);
  const std::vector<uint8_t> expected = e.Finish();
  EXPECT_EQ(got, expected) << "got:\n" << Hex(got) << "\nexpected:\n" << Hex(expected);
  ASSERT_GE(got.size(), 40u);
  EXPECT_EQ(got[4 + 16], 7);                                    // child_frame_id length incl. NUL
  for (int i = 27; i < 32; ++i) EXPECT_EQ(got[4 + i], 0) << i;  // alignment padding
}

TEST(Ros2Wire, UnitreeRequestMatchesHandWrittenXcdr1) {
  Participant pub_p, sub_p;
  ASSERT_TRUE(pub_p.Open(test::TestDomain(13)).ok());
  ASSERT_TRUE(sub_p.Open(test::TestDomain(13)).ok());
  RawReader raw;
  ASSERT_TRUE(raw.Open(sub_p, &unitree_api_msg_dds__Request__desc, "rt/api/sport/request"));
  RequestClientOptions o;
  o.first_id = 42;
  o.lease_id = 7;
  o.priority = 3;
  RequestClient client;
  ASSERT_TRUE(client.Open(pub_p, o).ok());
  ASSERT_TRUE(client.WaitForMatchedReader(2.0).ok());
  int64_t id = 0;
  const std::string json = "{\"x\":0.5,\"y\":0.0,\"z\":0.0}";  // 25 chars
  ASSERT_TRUE(client.Send(1008, json, true, &id, {0xab, 0xcd}).ok());
  EXPECT_EQ(id, 42);
  std::vector<uint8_t> got;
  ASSERT_TRUE(raw.Take(&got));

  CdrLe e;
  e.I64(42).I64(1008).I64(7).I32(3).Bool(true).Str(json).Bytes({0xab, 0xcd});
  const std::vector<uint8_t> expected = e.Finish();
  EXPECT_EQ(got, expected) << "got:\n" << Hex(got) << "\nexpected:\n" << Hex(expected);
  // Hand-checked offsets: noreply at 28, string length at 32 (after 3 pad bytes).
  ASSERT_GE(got.size(), 40u);
  EXPECT_EQ(got[4 + 28], 1);
  EXPECT_EQ(got[4 + 32], 26);  // 25 chars + NUL
}

TEST(Ros2Wire, UnitreeResponseMatchesHandWrittenXcdr1) {
  Participant client_p, robot_p, tap_p;
  ASSERT_TRUE(client_p.Open(test::TestDomain(15)).ok());
  ASSERT_TRUE(robot_p.Open(test::TestDomain(15)).ok());
  ASSERT_TRUE(tap_p.Open(test::TestDomain(15)).ok());
  RawReader raw;
  ASSERT_TRUE(raw.Open(tap_p, &unitree_api_msg_dds__Response__desc, "rt/api/sport/response"));
  SimulatedUnitreeRobot robot;
  ASSERT_TRUE(robot.Open(robot_p).ok());
  RequestClientOptions o;
  o.first_id = 0x0102030405060708;
  RequestClient client;
  ASSERT_TRUE(client.Open(client_p, o).ok());
  ASSERT_TRUE(client.WaitForMatchedReader(2.0).ok());
  ASSERT_TRUE(test::WaitUntil([&] { return robot.response_matched_readers() >= 2; }));
  ASSERT_TRUE(client.Send(9999, "", false).ok());  // unknown api: error reply with text
  ASSERT_TRUE(test::WaitUntil([&] {
    (void)robot.Poll(0.0);
    return robot.state().replies_sent == 1;
  }));
  std::vector<uint8_t> got;
  ASSERT_TRUE(raw.Take(&got));
  CdrLe e;
  e.I64(0x0102030405060708).I64(9999).I32(3203).Str("rejected api 9999").Bytes({});
  const std::vector<uint8_t> expected = e.Finish();
  EXPECT_EQ(got, expected) << "got:\n" << Hex(got) << "\nexpected:\n" << Hex(expected);
  ASSERT_GE(got.size(), 28u);
  EXPECT_EQ(got[4], 0x08);       // int64 little endian
  EXPECT_EQ(got[4 + 16], 0x83);  // 3203 = 0x0c83 at offset 16
  EXPECT_EQ(got[4 + 20], 18);    // 17 chars + NUL at offset 20
}

// The peer half of the cross-process test below; only runs when spawned by it.
TEST(CrossProcessPeer, DISABLED_DumpOnePointStamped) {
  const char* out = std::getenv("INTENTNAV_DDS_PEER_OUT");
  if (out == nullptr) GTEST_SKIP() << "spawned by Ros2Wire.PointStampedOverUdpToAnotherProcess";
  Participant p;
  ASSERT_TRUE(p.Open(test::TestDomain(14)).ok());
  RawReader raw;
  ASSERT_TRUE(raw.Open(p, &geometry_msgs_msg_dds__PointStamped__desc, "rt/way_point"));
  std::vector<uint8_t> got;
  ASSERT_TRUE(test::WaitUntil([&] { return test::TakeRawSample(raw.reader, &got); }, 10.0));
  std::ofstream f(out, std::ios::binary);
  f.write(reinterpret_cast<const char*>(got.data()), static_cast<std::streamsize>(got.size()));
}

// Two processes on lo with multicast off and peer 127.0.0.1: discovery and data go over
// real UDP, as to a ROS 2 node on the same host; the bytes must be the same.
TEST(Ros2Wire, PointStampedOverUdpToAnotherProcess) {
  const std::string path =
      ::testing::TempDir() + "intentnav_dds_peer_" + std::to_string(getpid()) + ".bin";
  std::remove(path.c_str());
  setenv("INTENTNAV_DDS_PEER_OUT", path.c_str(), 1);
  (void)test::TestTag();  // exported to the child through the environment
  std::string filter = "--gtest_filter=CrossProcessPeer.DISABLED_DumpOnePointStamped";
  std::string also = "--gtest_also_run_disabled_tests";
  std::string exe = "/proc/self/exe";
  char* argv[] = {exe.data(), filter.data(), also.data(), nullptr};
  pid_t child = 0;
  const int rc = posix_spawn(&child, exe.c_str(), nullptr, nullptr, argv,
                             ::environ);  // glibc declares environ in unistd.h
  unsetenv("INTENTNAV_DDS_PEER_OUT");
  ASSERT_EQ(rc, 0);

  Participant p;
  ASSERT_TRUE(p.Open(test::TestDomain(14)).ok());
  Ros2WaypointPublisher pub;
  ASSERT_TRUE(pub.Open(p).ok());
  const bool matched = test::WaitUntil([&] { return pub.waypoint_matched_readers() > 0; }, 10.0);
  if (matched) {
    EXPECT_TRUE(pub.PublishWaypoint(1.5, -2.25, 0.0, 12.5).ok());
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(matched) << "the peer process was not discovered over lo";
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::ifstream f(path, std::ios::binary);
  const std::vector<uint8_t> got{std::istreambuf_iterator<char>(f), {}};
  std::remove(path.c_str());
  CdrLe e;
  e.I32(12).U32(500000000u).Str("map").F64(1.5).F64(-2.25).F64(0.0);
  EXPECT_EQ(got, e.Finish()) << Hex(got);
}

}  // namespace
}  // namespace intentnav::dds
