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
  // s from a looked-up stamp to the nearer of the two poses around it: a frame in a gap of
  // the pose stream is refused rather than placed at a pose interpolated across the gap.
  double max_interpolation_gap = 1.0;
  // s a stamp may lie after the newest accepted one of its stream (poses here; the
  // navigator applies it to every sensor stream and to Update's now): one far-future stamp
  // would otherwise make every later real one TIME_BACKWARDS.
  double max_time_jump = 60.0;
};

struct StampedPose {
  double stamp = 0.0;
  Pose3 pose = Pose3::Identity();
};

// Refuses a stamp more than `max_jump` s after the latest accepted one of its stream
// (kTimeJump), unless it confirms the stamp refused just before it (later than that one by
// at most max_jump): a real pause of a stream costs one refused stamp, while one far-future
// stamp (a clock glitch, 1e12) is refused and leaves the stream as it was.
class StampJumpGuard {
 public:
  Status Check(double stamp, double latest, double max_jump, const char* stream);
  void Accepted() { has_refused_ = false; }

 private:
  bool has_refused_ = false;
  double refused_ = 0.0;
};

class PoseHistory {
 public:
  explicit PoseHistory(const PoseHistoryOptions& options = {});

  // Rejects non-finite values, non-orthonormal rotations, stamps that do not increase
  // (kTimeBackwards) and stamps more than max_time_jump after the newest (kTimeJump).
  Status Push(double stamp, const Pose3& pose);

  // Interpolated pose at `stamp`: kPoseUnavailable when the history is empty, the stamp is
  // older than the oldest pose, newer than the newest by more than max_extrapolation, or
  // farther than max_interpolation_gap from both poses around it.
  Status Lookup(double stamp, Pose3* pose) const;

  bool empty() const { return poses_.empty(); }
  std::size_t size() const { return poses_.size(); }
  const StampedPose& newest() const { return poses_.back(); }
  const StampedPose& oldest() const { return poses_.front(); }

 private:
  PoseHistoryOptions options_;
  std::deque<StampedPose> poses_;
  StampJumpGuard jump_guard_;
};

}  // namespace intentnav::runtime
