#include "intentnav/runtime/pose_history.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace intentnav::runtime {

Status StampJumpGuard::Check(double stamp, double latest, double max_jump, const char* stream) {
  if (stamp - latest <= max_jump) return Status::Ok();
  if (has_refused_ && stamp > refused_ && stamp - refused_ <= max_jump) return Status::Ok();
  has_refused_ = true;
  refused_ = stamp;
  return Status(StatusCode::kTimeJump, std::string(stream) + " stamp " + std::to_string(stamp) +
                                           " s is more than " + std::to_string(max_jump) +
                                           " s (pose_history.max_time_jump) after the latest (" +
                                           std::to_string(latest) +
                                           " s); a second stamp close after it is accepted");
}

PoseHistory::PoseHistory(const PoseHistoryOptions& options) : options_(options) {}

Status PoseHistory::Push(double stamp, const Pose3& pose) {
  if (!std::isfinite(stamp)) return Status(StatusCode::kNonFinite, "pose stamp is not finite");
  if (!IsFinite(pose)) return Status(StatusCode::kNonFinite, "pose contains NaN or inf");
  const Eigen::Matrix3d r = pose.linear();
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      r.determinant() < 0.0) {
    return Status(StatusCode::kInvalidArgument, "pose rotation is not a proper rotation");
  }
  if (!poses_.empty() && stamp <= poses_.back().stamp) {
    return Status(StatusCode::kTimeBackwards, "pose stamp " + std::to_string(stamp) +
                                                  " s is not after the newest pose (" +
                                                  std::to_string(poses_.back().stamp) + " s)");
  }
  if (!poses_.empty()) {
    INTENTNAV_RETURN_IF_ERROR(
        jump_guard_.Check(stamp, poses_.back().stamp, options_.max_time_jump, "pose"));
  }
  jump_guard_.Accepted();
  if (poses_.size() >= std::max<std::size_t>(options_.capacity, 2)) poses_.pop_front();
  poses_.push_back({stamp, pose});
  return Status::Ok();
}

Status PoseHistory::Lookup(double stamp, Pose3* pose) const {
  if (!std::isfinite(stamp)) return Status(StatusCode::kNonFinite, "lookup stamp is not finite");
  if (poses_.empty()) return Status(StatusCode::kPoseUnavailable, "no pose received yet");
  if (stamp >= poses_.back().stamp) {
    if (stamp - poses_.back().stamp > options_.max_extrapolation) {
      return Status(StatusCode::kPoseUnavailable, "stamp " + std::to_string(stamp) +
                                                      " s is newer than the newest pose by more " +
                                                      "than max_extrapolation");
    }
    *pose = poses_.back().pose;
    return Status::Ok();
  }
  if (stamp < poses_.front().stamp) {
    return Status(StatusCode::kPoseUnavailable,
                  "stamp " + std::to_string(stamp) + " s is older than the pose history");
  }
  const auto after = std::upper_bound(poses_.begin(), poses_.end(), stamp,
                                      [](double s, const StampedPose& p) { return s < p.stamp; });
  const StampedPose& b = *after;
  const StampedPose& a = *(after - 1);
  if (std::min(stamp - a.stamp, b.stamp - stamp) > options_.max_interpolation_gap) {
    return Status(StatusCode::kPoseUnavailable,
                  "stamp " + std::to_string(stamp) + " s lies in a gap of the pose history (" +
                      std::to_string(a.stamp) + " .. " + std::to_string(b.stamp) +
                      " s) wider than max_interpolation_gap on both sides");
  }
  const double t = (stamp - a.stamp) / (b.stamp - a.stamp);
  const Eigen::Quaterniond qa(a.pose.linear());
  const Eigen::Quaterniond qb(b.pose.linear());
  Pose3 out = Pose3::Identity();
  out.linear() = qa.slerp(t, qb).toRotationMatrix();
  out.translation() = (1.0 - t) * a.pose.translation() + t * b.pose.translation();
  *pose = out;
  return Status::Ok();
}

}  // namespace intentnav::runtime
