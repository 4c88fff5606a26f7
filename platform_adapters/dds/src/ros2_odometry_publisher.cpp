#include "intentnav/dds/ros2_odometry_publisher.h"

#include <cmath>

#include "dds_util.h"
#include "intentnav/dds/ros_names.h"
#include "ros2_msgs.h"

namespace intentnav::dds {

Status Ros2OdometryPublisher::Open(const Participant& participant, const std::string& ros_topic,
                                   uint32_t depth) {
  if (!participant.is_open()) return Status(StatusCode::kNotReady, "participant is not open");
  if (depth == 0) return Status(StatusCode::kInvalidArgument, "depth must be > 0");
  std::string name;
  INTENTNAV_RETURN_IF_ERROR(RosTopicToDds(ros_topic, &name));
  Entity topic, writer;
  INTENTNAV_RETURN_IF_ERROR(
      internal::CreateTopic(participant.handle(), &nav_msgs_msg_dds__Odometry__desc, name, &topic));
  INTENTNAV_RETURN_IF_ERROR(internal::CreateWriter(participant.handle(), topic,
                                                   internal::EndpointQos{true, depth}, &writer));
  writer_ = Entity();
  topic_ = std::move(topic);
  writer_ = std::move(writer);
  dds_topic_ = name;
  unmatched_ = 0;
  return Status::Ok();
}

Status Ros2OdometryPublisher::Publish(const Odometry& o) {
  if (!writer_.valid()) return Status(StatusCode::kNotReady, "publisher is not open");
  unmatched_ += internal::TakeUnmatched(writer_.get(), false, topic_.get(), dds_topic_);
  nav_msgs_msg_dds__Odometry_ msg{};
  // Stamps outside the ROS range are clamped rather than refused (test garbage is allowed);
  // NaN becomes 0.
  const double s = std::isfinite(o.stamp) ? std::fmax(0.0, o.stamp) : 0.0;
  msg.header.stamp.sec = static_cast<int32_t>(std::floor(s));
  msg.header.stamp.nanosec =
      static_cast<uint32_t>(std::fmin(999999999.0, std::round((s - std::floor(s)) * 1e9)));
  msg.header.frame_id = const_cast<char*>(o.frame_id.c_str());  // read-only by dds_write
  msg.child_frame_id = const_cast<char*>(o.child_frame_id.c_str());
  msg.pose.pose.position.x = o.x;
  msg.pose.pose.position.y = o.y;
  msg.pose.pose.position.z = o.z;
  msg.pose.pose.orientation.x = o.orientation.x;
  msg.pose.pose.orientation.y = o.orientation.y;
  msg.pose.pose.orientation.z = o.orientation.z;
  msg.pose.pose.orientation.w = o.orientation.w;
  for (int i = 0; i < 36; ++i) {
    msg.pose.covariance[i] = o.pose_covariance[i];
    msg.twist.covariance[i] = o.twist_covariance[i];
  }
  msg.twist.twist.linear.x = o.twist.vx;
  msg.twist.twist.linear.y = o.twist.vy;
  msg.twist.twist.linear.z = o.twist.vz;
  msg.twist.twist.angular.x = o.twist.wx;
  msg.twist.twist.angular.y = o.twist.wy;
  msg.twist.twist.angular.z = o.twist.wz;
  const dds_return_t rc = dds_write(writer_.get(), &msg);
  if (rc < 0) return internal::DdsError(rc, "dds_write(Odometry)");
  return Status::Ok();
}

uint32_t Ros2OdometryPublisher::matched_readers() const {
  return internal::MatchedReaders(writer_.get());
}

}  // namespace intentnav::dds
