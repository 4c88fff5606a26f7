#include <gtest/gtest.h>

#include <cmath>

#include "dds_test_util.h"
#include "intentnav/dds/participant.h"
#include "intentnav/dds/ros2_waypoint_publisher.h"
#include "ros2_msgs.h"

namespace intentnav::dds {
namespace {

// A typed ROS-side subscriber for PointStamped.
struct PointReader {
  dds_entity_t reader = 0;
  bool Open(const Participant& p, const char* name) {
    const dds_entity_t t = dds_create_topic(p.handle(), &geometry_msgs_msg_dds__PointStamped__desc,
                                            name, nullptr, nullptr);
    if (t < 0) return false;
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
    reader = dds_create_reader(p.handle(), t, qos, nullptr);
    dds_delete_qos(qos);
    return reader > 0;
  }
  // Takes every sample available within `timeout_s`.
  std::vector<geometry_msgs_msg_dds__PointStamped_> TakeAll(std::size_t expected,
                                                            double timeout_s = 2.0) {
    std::vector<geometry_msgs_msg_dds__PointStamped_> out;
    std::vector<std::string> frames;
    test::WaitUntil(
        [&] {
          geometry_msgs_msg_dds__PointStamped_ msg{};
          void* ptr = &msg;
          dds_sample_info_t info;
          while (dds_take(reader, &ptr, &info, 1, 1) == 1) {
            if (info.valid_data) {
              frames.push_back(msg.header.frame_id);
              out.push_back(msg);
              out.back().header.frame_id = nullptr;
            }
            dds_sample_free(&msg, &geometry_msgs_msg_dds__PointStamped__desc, DDS_FREE_CONTENTS);
            msg = {};
          }
          return out.size() >= expected;
        },
        timeout_s);
    last_frames = frames;
    return out;
  }
  std::vector<std::string> last_frames;
};

TEST(Ros2WaypointPublisher, SubscriberReceivesExactlyThePublishedWaypoint) {
  Participant pub_p, sub_p;
  ASSERT_TRUE(pub_p.Open(test::TestDomain(20)).ok());
  ASSERT_TRUE(sub_p.Open(test::TestDomain(20)).ok());
  PointReader sub;
  ASSERT_TRUE(sub.Open(sub_p, "rt/way_point"));
  Ros2WaypointPublisher pub;
  ASSERT_TRUE(pub.Open(pub_p).ok());
  ASSERT_TRUE(test::WaitUntil([&] { return pub.waypoint_matched_readers() > 0; }));
  ASSERT_TRUE(pub.PublishWaypoint(3.25, -1.75, 0.1, 1700.000000001).ok());
  const auto got = sub.TakeAll(1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].point.x, 3.25);
  EXPECT_EQ(got[0].point.y, -1.75);
  EXPECT_EQ(got[0].point.z, 0.1);
  EXPECT_EQ(got[0].header.stamp.sec, 1700);
  EXPECT_EQ(got[0].header.stamp.nanosec, 1u);
  EXPECT_EQ(sub.last_frames[0], "map");
  EXPECT_EQ(pub.waypoints_published(), 1u);
  // Exactly one: nothing else arrives.
  EXPECT_TRUE(sub.TakeAll(1, 0.05).empty());
}

TEST(Ros2WaypointPublisher, TopicsAndFrameAreConfigurable) {
  Participant pub_p, sub_p;
  ASSERT_TRUE(pub_p.Open(test::TestDomain(21)).ok());
  ASSERT_TRUE(sub_p.Open(test::TestDomain(21)).ok());
  PointReader wp, reached;
  ASSERT_TRUE(wp.Open(sub_p, "rt/robot2/way_point"));
  ASSERT_TRUE(reached.Open(sub_p, "rt/robot2/vlm_target_reached"));
  Ros2WaypointPublisherOptions o;
  o.waypoint_topic = "/robot2/way_point";
  o.target_reached_topic = "/robot2/vlm_target_reached";
  o.frame_id = "odom";
  Ros2WaypointPublisher pub;
  ASSERT_TRUE(pub.Open(pub_p, o).ok());
  ASSERT_TRUE(test::WaitUntil([&] {
    return pub.waypoint_matched_readers() > 0 && pub.target_reached_matched_readers() > 0;
  }));
  ASSERT_TRUE(pub.PublishWaypoint(1, 2, 0, 5.0).ok());
  ASSERT_TRUE(pub.PublishTargetReached(4.5, 6.5, 0.25, 6.0).ok());
  auto w = wp.TakeAll(1);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(wp.last_frames[0], "odom");
  auto r = reached.TakeAll(1);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].point.x, 4.5);
  EXPECT_EQ(r[0].point.y, 6.5);
  EXPECT_EQ(r[0].point.z, 0.25);
  EXPECT_EQ(r[0].header.stamp.sec, 6);
  EXPECT_EQ(reached.last_frames[0], "odom");
}

TEST(Ros2WaypointPublisher, RejectsNonFiniteAndBadConfiguration) {
  Participant p, sub_p;
  ASSERT_TRUE(p.Open(test::TestDomain(22)).ok());
  ASSERT_TRUE(sub_p.Open(test::TestDomain(22)).ok());
  PointReader sub;
  ASSERT_TRUE(sub.Open(sub_p, "rt/way_point"));
  Ros2WaypointPublisher pub;
  EXPECT_EQ(pub.PublishWaypoint(0, 0, 0, 0).code(), StatusCode::kNotReady);
  Ros2WaypointPublisherOptions bad;
  bad.waypoint_topic = "way_point";
  EXPECT_EQ(pub.Open(p, bad).code(), StatusCode::kInvalidArgument);
  bad = {};
  bad.frame_id = "";
  EXPECT_EQ(pub.Open(p, bad).code(), StatusCode::kInvalidArgument);
  Participant closed;
  EXPECT_EQ(pub.Open(closed).code(), StatusCode::kNotReady);

  ASSERT_TRUE(pub.Open(p).ok());
  ASSERT_TRUE(test::WaitUntil([&] { return pub.waypoint_matched_readers() > 0; }));
  EXPECT_EQ(pub.PublishWaypoint(std::nan(""), 0, 0, 1).code(), StatusCode::kNonFinite);
  EXPECT_EQ(pub.PublishWaypoint(0, INFINITY, 0, 1).code(), StatusCode::kNonFinite);
  EXPECT_EQ(pub.PublishWaypoint(0, 0, std::nan(""), 1).code(), StatusCode::kNonFinite);
  EXPECT_EQ(pub.PublishWaypoint(0, 0, 0, std::nan("")).code(), StatusCode::kNonFinite);
  EXPECT_EQ(pub.PublishWaypoint(0, 0, 0, -5.0).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(pub.PublishTargetReached(std::nan(""), 0, 0, 1).code(), StatusCode::kNonFinite);
  EXPECT_EQ(pub.waypoints_published(), 0u);
  EXPECT_TRUE(sub.TakeAll(1, 0.05).empty());  // nothing reached the wire
}

}  // namespace
}  // namespace intentnav::dds
