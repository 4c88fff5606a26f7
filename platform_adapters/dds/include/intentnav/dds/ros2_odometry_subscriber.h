// Ros2OdometrySubscriber: reads nav_msgs/Odometry (default /state_estimation) without
// blocking. Every pending sample is validated in arrival order; rejected samples are
// counted and dropped, the last good one is kept. Not thread-safe: one thread per instance.
#pragma once

#include <cstdint>
#include <string>

#include "intentnav/core/status.h"
#include "intentnav/dds/entity.h"
#include "intentnav/dds/odometry.h"
#include "intentnav/dds/participant.h"

namespace intentnav::dds {

struct Ros2OdometrySubscriberOptions {
  std::string topic = "/state_estimation";
  double quaternion_norm_tolerance = 1e-3;  // | |q| - 1 | above this is rejected
  uint32_t depth = 10;
  // ROS 2's default profile. false: best effort, which also matches publishers using the
  // sensor-data profile (a reliable reader does not).
  bool reliable = true;
};

struct OdometryStats {
  uint64_t received = 0;
  uint64_t accepted = 0;
  uint64_t rejected_non_finite = 0;
  uint64_t rejected_quaternion = 0;
  uint64_t rejected_time_backwards = 0;
};

class Ros2OdometrySubscriber {
 public:
  Status Open(const Participant& participant, const Ros2OdometrySubscriberOptions& options = {});

  // Takes all pending samples. Ok when none was rejected; otherwise the status of the last
  // rejection in this batch (kNonFinite, kInvalidArgument for a non-unit quaternion,
  // kTimeBackwards for a stamp older than the last good one), good samples still applied.
  // `accepted` (optional) receives the number of good samples taken.
  Status Poll(std::size_t* accepted = nullptr);
  // The last good sample; kNotReady before the first.
  Status Latest(PlanarOdometry* out) const;
  // Poll(), then Latest(): Latest's result unless Poll rejected something.
  Status TakeLatest(PlanarOdometry* out);

  const OdometryStats& stats() const { return stats_; }

 private:
  Ros2OdometrySubscriberOptions options_;
  Entity topic_, reader_;
  OdometryStats stats_;
  bool have_latest_ = false;
  PlanarOdometry latest_;
};

}  // namespace intentnav::dds
