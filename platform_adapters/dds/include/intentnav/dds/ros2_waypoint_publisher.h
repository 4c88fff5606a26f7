// Ros2WaypointPublisher: hands the selected waypoint to a ROS 2 graph (e.g. the CMU
// autonomy stack's local planner) as geometry_msgs/PointStamped on /way_point, and
// announces arrival on /vlm_target_reached.
//
// /vlm_target_reached: the paper's robot publishes it on arrival but does not pin its type.
// Default: geometry_msgs/PointStamped carrying the reached target's position (same frame
// as /way_point), which a consumer can use as a plain event too. Option kBool publishes
// std_msgs/Bool{data: true} instead, for graphs that expect a flag.
// Not thread-safe: use one instance from one thread.
#pragma once

#include <cstdint>
#include <string>

#include "intentnav/core/status.h"
#include "intentnav/dds/entity.h"
#include "intentnav/dds/participant.h"

namespace intentnav::dds {

enum class TargetReachedType { kPointStamped, kBool };

struct Ros2WaypointPublisherOptions {
  std::string waypoint_topic = "/way_point";  // ROS names; DDS topic is "rt" + name
  std::string target_reached_topic = "/vlm_target_reached";
  std::string frame_id = "map";
  TargetReachedType target_reached_type = TargetReachedType::kPointStamped;
  uint32_t depth = 10;
};

class Ros2WaypointPublisher {
 public:
  // kInvalidArgument for bad topic names or an empty frame_id; DDS errors as Status.
  Status Open(const Participant& participant, const Ros2WaypointPublisherOptions& options = {});

  // Position in `frame_id` (metres), stamp in seconds of the caller's clock (ROS time).
  // kNonFinite for NaN/inf coordinates or stamp; nothing is published then.
  Status PublishWaypoint(double x, double y, double z, double stamp);
  Status PublishTargetReached(double x, double y, double z, double stamp);

  uint32_t waypoint_matched_readers() const;
  uint32_t target_reached_matched_readers() const;
  uint64_t waypoints_published() const { return waypoints_published_; }
  const Ros2WaypointPublisherOptions& options() const { return options_; }

 private:
  Status WritePoint(const Entity& writer, double x, double y, double z, double stamp);

  Ros2WaypointPublisherOptions options_;
  Entity waypoint_topic_, waypoint_writer_;
  Entity reached_topic_, reached_writer_;
  uint64_t waypoints_published_ = 0;
};

}  // namespace intentnav::dds
