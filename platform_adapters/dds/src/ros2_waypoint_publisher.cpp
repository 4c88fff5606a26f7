#include "intentnav/dds/ros2_waypoint_publisher.h"

#include <cmath>

#include "dds_util.h"
#include "intentnav/dds/ros_conversions.h"
#include "intentnav/dds/ros_names.h"
#include "ros2_msgs.h"

namespace intentnav::dds {

Status Ros2WaypointPublisher::Open(const Participant& participant,
                                   const Ros2WaypointPublisherOptions& options) {
  if (!participant.is_open()) return Status(StatusCode::kNotReady, "participant is not open");
  if (options.frame_id.empty()) return Status(StatusCode::kInvalidArgument, "frame_id is empty");
  if (options.depth == 0) return Status(StatusCode::kInvalidArgument, "depth must be > 0");
  std::string wp_name, reached_name;
  INTENTNAV_RETURN_IF_ERROR(RosTopicToDds(options.waypoint_topic, &wp_name));
  INTENTNAV_RETURN_IF_ERROR(RosTopicToDds(options.target_reached_topic, &reached_name));
  const internal::EndpointQos qos{true, options.depth};
  Entity wp_topic, wp_writer, r_topic, r_writer;
  INTENTNAV_RETURN_IF_ERROR(internal::CreateTopic(
      participant.handle(), &geometry_msgs_msg_dds__PointStamped__desc, wp_name, &wp_topic));
  INTENTNAV_RETURN_IF_ERROR(
      internal::CreateWriter(participant.handle(), wp_topic, qos, &wp_writer));
  const dds_topic_descriptor_t* reached_desc =
      options.target_reached_type == TargetReachedType::kBool
          ? &std_msgs_msg_dds__Bool__desc
          : &geometry_msgs_msg_dds__PointStamped__desc;
  INTENTNAV_RETURN_IF_ERROR(
      internal::CreateTopic(participant.handle(), reached_desc, reached_name, &r_topic));
  INTENTNAV_RETURN_IF_ERROR(internal::CreateWriter(participant.handle(), r_topic, qos, &r_writer));
  options_ = options;
  // Writers before topics: members are destroyed in reverse order of declaration.
  waypoint_writer_ = Entity();
  reached_writer_ = Entity();
  waypoint_topic_ = std::move(wp_topic);
  waypoint_writer_ = std::move(wp_writer);
  reached_topic_ = std::move(r_topic);
  reached_writer_ = std::move(r_writer);
  return Status::Ok();
}

Status Ros2WaypointPublisher::WritePoint(const Entity& writer, double x, double y, double z,
                                         double stamp) {
  if (!writer.valid()) return Status(StatusCode::kNotReady, "publisher is not open");
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
    return Status(StatusCode::kNonFinite, "waypoint coordinate is not finite");
  }
  geometry_msgs_msg_dds__PointStamped_ msg{};
  INTENTNAV_RETURN_IF_ERROR(
      SecondsToRosTime(stamp, &msg.header.stamp.sec, &msg.header.stamp.nanosec));
  msg.header.frame_id = const_cast<char*>(options_.frame_id.c_str());  // read-only by dds_write
  msg.point.x = x;
  msg.point.y = y;
  msg.point.z = z;
  const dds_return_t rc = dds_write(writer.get(), &msg);
  if (rc < 0) return internal::DdsError(rc, "dds_write(PointStamped)");
  return Status::Ok();
}

Status Ros2WaypointPublisher::PublishWaypoint(double x, double y, double z, double stamp) {
  INTENTNAV_RETURN_IF_ERROR(WritePoint(waypoint_writer_, x, y, z, stamp));
  ++waypoints_published_;
  return Status::Ok();
}

Status Ros2WaypointPublisher::PublishTargetReached(double x, double y, double z, double stamp) {
  if (options_.target_reached_type == TargetReachedType::kPointStamped) {
    return WritePoint(reached_writer_, x, y, z, stamp);
  }
  if (!reached_writer_.valid()) return Status(StatusCode::kNotReady, "publisher is not open");
  // Same validation as the PointStamped flavour so callers see one contract.
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || !std::isfinite(stamp)) {
    return Status(StatusCode::kNonFinite, "target position or stamp is not finite");
  }
  std_msgs_msg_dds__Bool_ msg{};
  msg.data = true;
  const dds_return_t rc = dds_write(reached_writer_.get(), &msg);
  if (rc < 0) return internal::DdsError(rc, "dds_write(Bool)");
  return Status::Ok();
}

uint32_t Ros2WaypointPublisher::waypoint_matched_readers() const {
  return internal::MatchedReaders(waypoint_writer_.get());
}

uint32_t Ros2WaypointPublisher::target_reached_matched_readers() const {
  return internal::MatchedReaders(reached_writer_.get());
}

}  // namespace intentnav::dds
