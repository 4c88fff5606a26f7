// Short, bounded history of timestamped body poses. Sensor frames and detections are
// stamped between poses; looking them up by interpolation (lerp + slerp) keeps a late
// frame from being projected with the newest pose.
#pragma once

#include <cstddef>
#include <deque>

#include "intentnav/core/pose.h"
#include "intentnav/core/status.h"

namespace intentnav::runtime {

struct PoseHistoryOptions {
  std::size_t capacity = 256;       // poses kept; the oldest is dropped first
  double max_extrapolation = 0.10;  // s a stamp may lie past the newest pose (held, not predicted)
};

struct StampedPose {
  double stamp = 0.0;
  Pose3 pose = Pose3::Identity();
};

class PoseHistory {
 public:
  explicit PoseHistory(const PoseHistoryOptions& options = {});

  // Rejects non-finite values, non-orthonormal rotations and stamps that do not increase.
  Status Push(double stamp, const Pose3& pose);

  // Interpolated pose at `stamp`: kPoseUnavailable when the history is empty, the stamp is
  // older than the oldest pose, or newer than the newest by more than max_extrapolation.
  Status Lookup(double stamp, Pose3* pose) const;

  bool empty() const { return poses_.empty(); }
  std::size_t size() const { return poses_.size(); }
  const StampedPose& newest() const { return poses_.back(); }
  const StampedPose& oldest() const { return poses_.front(); }

 private:
  PoseHistoryOptions options_;
  std::deque<StampedPose> poses_;
};

}  // namespace intentnav::runtime
