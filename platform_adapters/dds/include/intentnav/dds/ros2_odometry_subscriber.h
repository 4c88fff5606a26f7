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
  // Best effort by default: it matches both ROS 2's default (reliable) publishers and the
  // sensor-data (best effort) profile odometry and state estimators commonly use; a
  // reliable reader never matches a best-effort publisher. true asks for reliable delivery.
  bool reliable = false;
};

struct OdometryStats {
  uint64_t received = 0;
  uint64_t accepted = 0;
  uint64_t rejected_non_finite = 0;
  uint64_t rejected_quaternion = 0;
  uint64_t rejected_time_backwards = 0;
  // Publications seen on the topic that did not match (incompatible QoS, another type);
  // each is also logged as a warning.
  uint64_t unmatched_publications = 0;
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
  // Publications matched with the reader now (0 when not open).
  uint32_t matched_publishers() const;

 private:
  Ros2OdometrySubscriberOptions options_;
  Entity topic_, reader_;
  std::string dds_topic_;
  OdometryStats stats_;
  bool have_latest_ = false;
  PlanarOdometry latest_;
};

}  // namespace intentnav::dds
