// Field conversions between SI values and ROS 2 message fields: builtin_interfaces/Time
// (sec + nanosec) and the planar yaw of a geometry_msgs/Quaternion.
#pragma once

#include <cstdint>

#include "intentnav/core/status.h"

namespace intentnav::dds {

// kNonFinite for NaN/inf, kInvalidArgument outside [0, INT32_MAX] s. Nanoseconds round
// to nearest and carry into seconds.
Status SecondsToRosTime(double seconds, int32_t* sec, uint32_t* nanosec);
double RosTimeToSeconds(int32_t sec, uint32_t nanosec);

struct Quaternion {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};

// Rotation about +z by yaw (REP-103: counter-clockwise from +x).
Quaternion YawToQuaternion(double yaw);
// Heading of the rotated x axis projected on the ground plane; q need not be unit.
double QuaternionToYaw(const Quaternion& q);

}  // namespace intentnav::dds
