#include "intentnav/core/pose.h"

namespace intentnav {

Pose3 PoseFromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw) {
  Pose3 pose = Pose3::Identity();
  pose.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}

Eigen::Matrix3d BodyToOpticalRotation() {
  Eigen::Matrix3d r;
  // Columns are the optical axes expressed in the camera body frame.
  r.col(0) = Eigen::Vector3d(0, -1, 0);  // optical x: right
  r.col(1) = Eigen::Vector3d(0, 0, -1);  // optical y: down
  r.col(2) = Eigen::Vector3d(1, 0, 0);   // optical z: forward
  return r;
}

bool IsFinite(const Pose3& pose) { return pose.matrix().allFinite(); }

}  // namespace intentnav
