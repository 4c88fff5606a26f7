// MotionStreamer: turns the controller's velocity target into the command stream a
// Unitree robot expects. Tick() re-sends the target at a fixed rate while it is non-zero;
// a zero target sends one stop. A watchdog stops the robot once when SetTarget() has not
// been called for `watchdog_s` (a stalled planner must not leave the robot walking).
// A stop that fails to send is retried once per period until it goes out.
// Time is the caller's clock (seconds), so behaviour is deterministic under test.
// Not thread-safe: call SetTarget/Tick from one thread (the control loop).
#pragma once

#include <cstdint>
#include <memory>

#include "intentnav/core/status.h"
#include "intentnav/dds/velocity_client.h"

namespace intentnav::dds {

struct MotionStreamerOptions {
  double rate_hz = 20.0;
  double watchdog_s = 0.3;
  double max_vx = 1.0;  // |vx| clamp, m/s
  double max_vy = 0.5;  // |vy| clamp, m/s
  double max_wz = 1.5;  // |wz| clamp, rad/s
};

struct MotionStreamerStats {
  uint64_t velocity_sent = 0;
  uint64_t stops_sent = 0;  // stops that went out (failed attempts count as send_errors)
  uint64_t watchdog_stops = 0;
  uint64_t send_errors = 0;
  double last_target_time = -1.0;     // caller time of the last SetTarget, -1 before any
  double last_stop_sent_time = -1.0;  // caller time the last stop went out, -1 before any
};

class MotionStreamer {
 public:
  // kNullArgument without a client; kInvalidArgument for a non-positive or non-finite
  // rate, watchdog or limit.
  Status Init(std::unique_ptr<VelocityClient> client, const MotionStreamerOptions& options = {});

  // Body-frame target, clamped per axis. kNonFinite (target unchanged) for NaN/inf,
  // kTimeBackwards when `now` is before the previous SetTarget/Tick time.
  Status SetTarget(double vx, double vy, double wz, double now);
  // Sends whatever is due at `now`; returns the client's error if a send failed.
  Status Tick(double now);
  // Sends one stop now and stays idle until the next non-zero SetTarget.
  Status Stop(double now);

  bool streaming() const { return streaming_; }
  double target_vx() const { return vx_; }
  double target_vy() const { return vy_; }
  double target_wz() const { return wz_; }
  const MotionStreamerStats& stats() const { return stats_; }
  const MotionStreamerOptions& options() const { return options_; }
  VelocityClient* client() { return client_.get(); }

 private:
  Status CheckTime(double now);
  Status SendStopNow(double now);

  std::unique_ptr<VelocityClient> client_;
  MotionStreamerOptions options_;
  MotionStreamerStats stats_;
  double vx_ = 0.0, vy_ = 0.0, wz_ = 0.0;
  double last_time_ = -1e300;
  double next_send_ = 0.0;
  bool streaming_ = false;     // a non-zero target is being re-sent
  bool stop_pending_ = false;  // a zero target arrived while streaming
};

}  // namespace intentnav::dds
