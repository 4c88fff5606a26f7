// Ros2OdometryPublisher: publishes nav_msgs/Odometry (default ROS topic /state_estimation).
// Used by the simulated robot and samples to close the ROS path without a ROS install.
// Not thread-safe: use one instance from one thread.
#pragma once

#include <cstdint>
#include <string>

#include "intentnav/core/status.h"
#include "intentnav/dds/entity.h"
#include "intentnav/dds/odometry.h"
#include "intentnav/dds/participant.h"

namespace intentnav::dds {

class Ros2OdometryPublisher {
 public:
  Status Open(const Participant& participant, const std::string& ros_topic = "/state_estimation",
              uint32_t depth = 10);
  // No validation beyond the stamp range: a publisher may need to emit test garbage.
  Status Publish(const Odometry& odometry);
  uint32_t matched_readers() const;
  // Subscriptions seen on the topic that did not match (incompatible QoS, another type), as
  // of the latest Publish(); each is also logged as a warning.
  uint64_t unmatched_subscriptions() const { return unmatched_; }

 private:
  Entity topic_, writer_;
  std::string dds_topic_;
  uint64_t unmatched_ = 0;
};

}  // namespace intentnav::dds
