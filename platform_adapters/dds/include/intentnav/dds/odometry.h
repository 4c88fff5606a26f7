// Odometry: the fields of nav_msgs/Odometry the adapters exchange, in SI units. The pose
// is in frame_id (the CMU stack: "map"), the twist in child_frame_id ("sensor"), as ROS
// defines it.
#pragma once

#include <array>
#include <string>

#include "intentnav/dds/ros_conversions.h"

namespace intentnav::dds {

struct Twist3 {
  double vx = 0.0, vy = 0.0, vz = 0.0;  // m/s
  double wx = 0.0, wy = 0.0, wz = 0.0;  // rad/s
};

struct Odometry {
  double stamp = 0.0;  // seconds (header.stamp)
  std::string frame_id = "map";
  std::string child_frame_id = "sensor";
  double x = 0.0, y = 0.0, z = 0.0;
  Quaternion orientation;
  Twist3 twist;
  std::array<double, 36> pose_covariance{};
  std::array<double, 36> twist_covariance{};
};

// What Ros2OdometrySubscriber hands the navigator: planar pose plus height and twist.
struct PlanarOdometry {
  double stamp = 0.0;
  std::string frame_id;
  std::string child_frame_id;
  double x = 0.0, y = 0.0, z = 0.0;
  double yaw = 0.0;        // from the orientation quaternion, CCW from +x
  Quaternion orientation;  // as received (unit within the subscriber's tolerance)
  Twist3 twist;
};

}  // namespace intentnav::dds
