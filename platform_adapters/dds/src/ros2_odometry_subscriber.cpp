#include "intentnav/dds/ros2_odometry_subscriber.h"

#include <cmath>

#include "dds_util.h"
#include "intentnav/dds/ros_names.h"
#include "ros2_msgs.h"

namespace intentnav::dds {
namespace {

bool AllFinite(const nav_msgs_msg_dds__Odometry_& m) {
  const auto& p = m.pose.pose;
  const auto& t = m.twist.twist;
  const double v[] = {p.position.x,    p.position.y,    p.position.z,    p.orientation.x,
                      p.orientation.y, p.orientation.z, p.orientation.w, t.linear.x,
                      t.linear.y,      t.linear.z,      t.angular.x,     t.angular.y,
                      t.angular.z};
  for (double d : v) {
    if (!std::isfinite(d)) return false;
  }
  return true;
}

}  // namespace

Status Ros2OdometrySubscriber::Open(const Participant& participant,
                                    const Ros2OdometrySubscriberOptions& options) {
  if (!participant.is_open()) return Status(StatusCode::kNotReady, "participant is not open");
  if (!(options.quaternion_norm_tolerance > 0.0)) {
    return Status(StatusCode::kInvalidArgument, "quaternion_norm_tolerance must be > 0");
  }
  if (options.depth == 0) return Status(StatusCode::kInvalidArgument, "depth must be > 0");
  std::string name;
  INTENTNAV_RETURN_IF_ERROR(RosTopicToDds(options.topic, &name));
  Entity topic, reader;
  INTENTNAV_RETURN_IF_ERROR(
      internal::CreateTopic(participant.handle(), &nav_msgs_msg_dds__Odometry__desc, name, &topic));
  INTENTNAV_RETURN_IF_ERROR(
      internal::CreateReader(participant.handle(), topic,
                             internal::EndpointQos{options.reliable, options.depth}, &reader));
  reader_ = Entity();
  topic_ = std::move(topic);
  reader_ = std::move(reader);
  options_ = options;
  dds_topic_ = name;
  stats_ = OdometryStats{};
  have_latest_ = false;
  return Status::Ok();
}

Status Ros2OdometrySubscriber::Poll(std::size_t* accepted) {
  if (accepted != nullptr) *accepted = 0;
  if (!reader_.valid()) return Status(StatusCode::kNotReady, "subscriber is not open");
  stats_.unmatched_publications +=
      internal::TakeUnmatched(reader_.get(), true, topic_.get(), dds_topic_);
  Status result;
  INTENTNAV_RETURN_IF_ERROR(internal::TakeAll<nav_msgs_msg_dds__Odometry_>(
      reader_.get(), "Odometry", [&](const nav_msgs_msg_dds__Odometry_& m) {
        ++stats_.received;
        if (!AllFinite(m)) {
          ++stats_.rejected_non_finite;
          result = Status(StatusCode::kNonFinite, "odometry sample has a non-finite field");
          return;
        }
        const auto& o = m.pose.pose.orientation;
        const double norm = std::sqrt(o.x * o.x + o.y * o.y + o.z * o.z + o.w * o.w);
        if (std::fabs(norm - 1.0) > options_.quaternion_norm_tolerance) {
          ++stats_.rejected_quaternion;
          result = Status(
              StatusCode::kInvalidArgument,
              "odometry orientation is not a unit quaternion (|q| = " + std::to_string(norm) + ")");
          return;
        }
        const double stamp = RosTimeToSeconds(m.header.stamp.sec, m.header.stamp.nanosec);
        if (have_latest_ && stamp < latest_.stamp) {
          ++stats_.rejected_time_backwards;
          result = Status(StatusCode::kTimeBackwards, "odometry stamp " + std::to_string(stamp) +
                                                          " s before the last " +
                                                          std::to_string(latest_.stamp) + " s");
          return;
        }
        PlanarOdometry p;
        p.stamp = stamp;
        p.frame_id = m.header.frame_id != nullptr ? m.header.frame_id : "";
        p.child_frame_id = m.child_frame_id != nullptr ? m.child_frame_id : "";
        p.x = m.pose.pose.position.x;
        p.y = m.pose.pose.position.y;
        p.z = m.pose.pose.position.z;
        p.orientation = Quaternion{o.x, o.y, o.z, o.w};
        p.yaw = QuaternionToYaw(p.orientation);
        const auto& t = m.twist.twist;
        p.twist = Twist3{t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z};
        latest_ = std::move(p);
        have_latest_ = true;
        ++stats_.accepted;
        if (accepted != nullptr) ++*accepted;
      }));
  return result;
}

uint32_t Ros2OdometrySubscriber::matched_publishers() const {
  if (!reader_.valid()) return 0;
  dds_subscription_matched_status_t st;
  if (dds_get_subscription_matched_status(reader_.get(), &st) < 0) return 0;
  return st.current_count;
}

Status Ros2OdometrySubscriber::Latest(PlanarOdometry* out) const {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "out is null");
  if (!have_latest_) return Status(StatusCode::kNotReady, "no valid odometry received yet");
  *out = latest_;
  return Status::Ok();
}

Status Ros2OdometrySubscriber::TakeLatest(PlanarOdometry* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "out is null");
  const Status polled = Poll();
  const Status latest = Latest(out);
  return polled.ok() ? latest : polled;
}

}  // namespace intentnav::dds
