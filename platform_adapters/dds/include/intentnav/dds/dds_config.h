// DdsConfig: the configuration of the DDS adapters' C API objects (libintentnav-dds), read
// from YAML (sections dds:, ros2_waypoints:, ros2_odometry:, unitree:) or filled from the C
// structs, and validated with the key names of the YAML either way. Strict like every SDK
// loader: unknown keys are kConfigUnknownKey, wrong types and ranges kConfigInvalidValue,
// each naming the key.
#pragma once

#include <cstdint>
#include <string>

#include "intentnav/core/status.h"
#include "intentnav/dds/domain_options.h"
#include "intentnav/dds/motion_streamer.h"
#include "intentnav/dds/ros2_odometry_subscriber.h"
#include "intentnav/dds/ros2_waypoint_publisher.h"

namespace intentnav::dds {

enum class UnitreeRobot { kGo2 = 0, kG1 = 1 };

struct UnitreeOptions {
  UnitreeRobot robot = UnitreeRobot::kGo2;
  std::string service = "sport";
  MotionStreamerOptions streamer;
  bool require_matched_reader = true;
  double request_timeout = 1.0;       // s, replies of one-shot calls
  double g1_velocity_duration = 1.0;  // s each G1 SetVelocity holds
};

struct DdsConfig {
  DomainOptions domain;
  Ros2WaypointPublisherOptions waypoints;
  Ros2OdometrySubscriberOptions odometry;
  UnitreeOptions unitree;
};

// Upper bound of every history depth.
constexpr uint32_t kMaxDepth = 1000;

// Parses YAML text (empty: the defaults) into *out (unchanged on error), then validates.
Status ParseDdsConfig(const std::string& yaml_text, DdsConfig* out);
// Range checks of every field, as kConfigInvalidValue naming the YAML key ("dds.domain_id",
// "ros2_waypoints.frame_id", "unitree.rate_hz", ...). The C structs go through it too.
Status ValidateDdsConfig(const DdsConfig& config);

}  // namespace intentnav::dds
