#include <gtest/gtest.h>

#include <cmath>

#include "dds_test_util.h"
#include "intentnav/dds/participant.h"
#include "intentnav/dds/ros2_odometry_publisher.h"
#include "intentnav/dds/ros2_odometry_subscriber.h"
#include "ros2_msgs.h"

namespace intentnav::dds {
namespace {

class OdometryTest : public ::testing::Test {
 protected:
  void OpenOn(uint32_t n) {
    ASSERT_TRUE(pub_p_.Open(test::TestDomain(n)).ok());
    ASSERT_TRUE(sub_p_.Open(test::TestDomain(n)).ok());
    ASSERT_TRUE(sub_.Open(sub_p_).ok());
    ASSERT_TRUE(pub_.Open(pub_p_).ok());
    ASSERT_TRUE(test::WaitUntil([&] { return pub_.matched_readers() > 0; }));
  }
  static Odometry Sample(double stamp, double x, double y, double yaw) {
    Odometry o;
    o.stamp = stamp;
    o.x = x;
    o.y = y;
    o.z = 0.3;
    o.orientation = YawToQuaternion(yaw);
    o.twist = Twist3{0.4, 0.1, 0.0, 0.0, 0.0, -0.2};
    return o;
  }
  // Polls until `n` more samples have been received (accepted or rejected).
  Status PollUntilReceived(uint64_t n) {
    const uint64_t target = sub_.stats().received + n;
    Status last;
    test::WaitUntil([&] {
      Status s = sub_.Poll();
      if (!s.ok()) last = s;
      return sub_.stats().received >= target;
    });
    return last;
  }

  Participant pub_p_, sub_p_;
  Ros2OdometryPublisher pub_;
  Ros2OdometrySubscriber sub_;
};

TEST_F(OdometryTest, RoundTripGivesPlanarPoseWithYawFromQuaternion) {
  OpenOn(30);
  PlanarOdometry out;
  EXPECT_EQ(sub_.Latest(&out).code(), StatusCode::kNotReady);
  EXPECT_TRUE(sub_.Poll().ok());  // nothing pending is not an error
  ASSERT_TRUE(pub_.Publish(Sample(10.5, 1.25, -0.5, 2.5)).ok());
  ASSERT_TRUE(PollUntilReceived(1).ok());
  ASSERT_TRUE(sub_.Latest(&out).ok());
  EXPECT_DOUBLE_EQ(out.stamp, 10.5);
  EXPECT_EQ(out.x, 1.25);
  EXPECT_EQ(out.y, -0.5);
  EXPECT_EQ(out.z, 0.3);
  EXPECT_NEAR(out.yaw, 2.5, 1e-12);
  EXPECT_EQ(out.frame_id, "map");
  EXPECT_EQ(out.child_frame_id, "sensor");
  EXPECT_EQ(out.twist.vx, 0.4);
  EXPECT_EQ(out.twist.vy, 0.1);
  EXPECT_EQ(out.twist.wz, -0.2);
  // Negative yaw through the same path.
  ASSERT_TRUE(pub_.Publish(Sample(11.0, 0, 0, -2.0)).ok());
  ASSERT_TRUE(PollUntilReceived(1).ok());
  ASSERT_TRUE(sub_.TakeLatest(&out).ok());
  EXPECT_NEAR(out.yaw, -2.0, 1e-12);
  EXPECT_EQ(sub_.stats().accepted, 2u);
}

TEST_F(OdometryTest, RejectsNonFiniteAndNonUnitQuaternionKeepsLastGood) {
  OpenOn(31);
  ASSERT_TRUE(pub_.Publish(Sample(1.0, 5.0, 6.0, 0.5)).ok());
  ASSERT_TRUE(PollUntilReceived(1).ok());

  Odometry nan_pose = Sample(2.0, std::nan(""), 0, 0);
  ASSERT_TRUE(pub_.Publish(nan_pose).ok());
  EXPECT_EQ(PollUntilReceived(1).code(), StatusCode::kNonFinite);
  Odometry nan_twist = Sample(2.0, 0, 0, 0);
  nan_twist.twist.wz = INFINITY;
  ASSERT_TRUE(pub_.Publish(nan_twist).ok());
  EXPECT_EQ(PollUntilReceived(1).code(), StatusCode::kNonFinite);
  Odometry bad_q = Sample(2.0, 0, 0, 0);
  bad_q.orientation = {0.0, 0.0, 0.0, 0.0};
  ASSERT_TRUE(pub_.Publish(bad_q).ok());
  EXPECT_EQ(PollUntilReceived(1).code(), StatusCode::kInvalidArgument);
  bad_q.orientation = {0.0, 0.0, 0.5, 0.9};  // |q| = 1.0296
  ASSERT_TRUE(pub_.Publish(bad_q).ok());
  EXPECT_EQ(PollUntilReceived(1).code(), StatusCode::kInvalidArgument);

  PlanarOdometry out;
  ASSERT_TRUE(sub_.Latest(&out).ok());
  EXPECT_EQ(out.x, 5.0);
  EXPECT_EQ(out.stamp, 1.0);
  EXPECT_EQ(sub_.stats().received, 5u);
  EXPECT_EQ(sub_.stats().accepted, 1u);
  EXPECT_EQ(sub_.stats().rejected_non_finite, 2u);
  EXPECT_EQ(sub_.stats().rejected_quaternion, 2u);
}

TEST_F(OdometryTest, TimeGoingBackwardsIsReportedAndDropped) {
  OpenOn(32);
  ASSERT_TRUE(pub_.Publish(Sample(5.0, 1.0, 0, 0)).ok());
  ASSERT_TRUE(PollUntilReceived(1).ok());
  ASSERT_TRUE(pub_.Publish(Sample(4.999, 2.0, 0, 0)).ok());
  EXPECT_EQ(PollUntilReceived(1).code(), StatusCode::kTimeBackwards);
  PlanarOdometry out;
  ASSERT_TRUE(sub_.Latest(&out).ok());
  EXPECT_EQ(out.x, 1.0);
  EXPECT_EQ(sub_.stats().rejected_time_backwards, 1u);
  // An equal stamp is not backwards; a later one is accepted.
  ASSERT_TRUE(pub_.Publish(Sample(5.0, 3.0, 0, 0)).ok());
  ASSERT_TRUE(pub_.Publish(Sample(6.0, 4.0, 0, 0)).ok());
  EXPECT_TRUE(PollUntilReceived(2).ok());
  ASSERT_TRUE(sub_.Latest(&out).ok());
  EXPECT_EQ(out.x, 4.0);
  EXPECT_EQ(sub_.stats().accepted, 3u);
}

TEST(Ros2OdometrySubscriber, DefaultBestEffortMatchesSensorDataPublishers) {
  Participant pub_p, sub_p;
  ASSERT_TRUE(pub_p.Open(test::TestDomain(34)).ok());
  ASSERT_TRUE(sub_p.Open(test::TestDomain(34)).ok());
  Ros2OdometrySubscriber reliable_sub, best_effort_sub;
  Ros2OdometrySubscriberOptions o;
  EXPECT_FALSE(o.reliable);
  ASSERT_TRUE(best_effort_sub.Open(sub_p, o).ok());
  o.reliable = true;
  ASSERT_TRUE(reliable_sub.Open(sub_p, o).ok());
  // A best-effort writer, as with ROS 2's sensor-data QoS profile.
  const dds_entity_t topic = dds_create_topic(pub_p.handle(), &nav_msgs_msg_dds__Odometry__desc,
                                              "rt/state_estimation", nullptr, nullptr);
  ASSERT_GT(topic, 0);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  const dds_entity_t writer = dds_create_writer(pub_p.handle(), topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(writer, 0);
  ASSERT_TRUE(test::WaitUntil([&] {
    dds_publication_matched_status_t st;
    return dds_get_publication_matched_status(writer, &st) == 0 && st.current_count >= 1;
  }));
  nav_msgs_msg_dds__Odometry_ msg{};
  msg.header.frame_id = const_cast<char*>("map");
  msg.child_frame_id = const_cast<char*>("sensor");
  msg.header.stamp.sec = 3;
  msg.pose.pose.orientation.w = 1.0;
  msg.pose.pose.position.x = 9.0;
  ASSERT_EQ(dds_write(writer, &msg), 0);
  PlanarOdometry out;
  ASSERT_TRUE(test::WaitUntil([&] { return best_effort_sub.TakeLatest(&out).ok(); }));
  EXPECT_EQ(out.x, 9.0);
  ASSERT_TRUE(reliable_sub.Poll().ok());
  EXPECT_EQ(reliable_sub.stats().received, 0u);  // QoS mismatch: never matched, but seen
  EXPECT_EQ(reliable_sub.stats().unmatched_publications, 1u);
  EXPECT_EQ(best_effort_sub.stats().unmatched_publications, 0u);
}

TEST(Ros2OdometrySubscriber, RejectsBadOptions) {
  Participant p;
  ASSERT_TRUE(p.Open(test::TestDomain(33)).ok());
  Ros2OdometrySubscriber sub;
  EXPECT_EQ(sub.Poll().code(), StatusCode::kNotReady);
  Ros2OdometrySubscriberOptions o;
  o.topic = "state_estimation";
  EXPECT_EQ(sub.Open(p, o).code(), StatusCode::kInvalidArgument);
  o = {};
  o.quaternion_norm_tolerance = 0.0;
  EXPECT_EQ(sub.Open(p, o).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(sub.TakeLatest(nullptr).code(), StatusCode::kNullArgument);
}

}  // namespace
}  // namespace intentnav::dds
