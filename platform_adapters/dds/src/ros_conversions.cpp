#include "intentnav/dds/ros_conversions.h"

#include <cmath>
#include <limits>

namespace intentnav::dds {

Status SecondsToRosTime(double seconds, int32_t* sec, uint32_t* nanosec) {
  if (sec == nullptr || nanosec == nullptr) {
    return Status(StatusCode::kNullArgument, "sec or nanosec is null");
  }
  if (!std::isfinite(seconds)) return Status(StatusCode::kNonFinite, "stamp is not finite");
  if (seconds < 0.0 || seconds > static_cast<double>(std::numeric_limits<int32_t>::max())) {
    return Status(StatusCode::kInvalidArgument,
                  "stamp " + std::to_string(seconds) + " s outside [0, 2^31) s");
  }
  double whole = std::floor(seconds);
  double ns = std::round((seconds - whole) * 1e9);
  if (ns >= 1e9) {
    whole += 1.0;
    ns -= 1e9;
  }
  *sec = static_cast<int32_t>(whole);
  *nanosec = static_cast<uint32_t>(ns);
  return Status::Ok();
}

double RosTimeToSeconds(int32_t sec, uint32_t nanosec) {
  return static_cast<double>(sec) + static_cast<double>(nanosec) * 1e-9;
}

Quaternion YawToQuaternion(double yaw) {
  Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

double QuaternionToYaw(const Quaternion& q) {
  // Homogeneous form: independent of the quaternion's norm.
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z);
}

}  // namespace intentnav::dds
