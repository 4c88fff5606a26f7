// Rigid-body poses in the world frame (REP-103: x forward/east, z up, yaw CCW from +x).
#pragma once

#include <Eigen/Geometry>

namespace intentnav {

using Pose3 = Eigen::Isometry3d;

// Heading of the body x axis projected on the floor plane.
inline double YawOf(const Pose3& pose) {
  const Eigen::Vector3d x = pose.linear().col(0);
  return std::atan2(x.y(), x.x());
}

// Heading of the camera optical axis (z) projected on the floor plane.
inline double OpticalYawOf(const Pose3& camera_optical) {
  const Eigen::Vector3d z = camera_optical.linear().col(2);
  return std::atan2(z.y(), z.x());
}

// Wraps an angle to (-pi, pi].
inline double WrapAngle(double a) {
  const double two_pi = 2.0 * M_PI;
  a = std::fmod(a + M_PI, two_pi);
  if (a <= 0.0) a += two_pi;
  return a - M_PI;
}

// Header-only so the simulator and samples share it without linking the core.

// Body frame from roll/pitch/yaw (extrinsic x-y-z, i.e. R = Rz(yaw) Ry(pitch) Rx(roll)).
inline Pose3 PoseFromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw) {
  Pose3 pose = Pose3::Identity();
  pose.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}

// Rotation from a camera body frame (x forward, y left, z up) to its optical frame
// (x right, y down, z forward): its columns are the optical axes in the body frame.
inline Eigen::Matrix3d BodyToOpticalRotation() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, -1, 0);  // optical x: right
  r.col(1) = Eigen::Vector3d(0, 0, -1);  // optical y: down
  r.col(2) = Eigen::Vector3d(1, 0, 0);   // optical z: forward
  return r;
}

// Optical-frame pose of a camera whose body frame (x forward, y left, z up) is `camera_body`.
inline Pose3 OpticalFrameOf(const Pose3& camera_body) {
  Pose3 optical = camera_body;
  optical.linear() = camera_body.linear() * BodyToOpticalRotation();
  return optical;
}

inline bool IsFinite(const Pose3& pose) { return pose.matrix().allFinite(); }

}  // namespace intentnav
